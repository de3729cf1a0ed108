"""Sec 5.7 of docs/reproduction.md: the environment's numbers beside the thesis's.

The thesis gives, for its 2003–2018 environment, the range of the combined net primary
production (Sec 5.7, Fig 5.27: 0.0016 g C m⁻² d⁻¹ in the Weddell Sea east of the Antarctic
Peninsula to 0.6 near the coast) and the yearly share of the ocean south of 60°S whose
seabed gets more than the cost of living (Fig 5.30: lowest 2014 with about 6 %, highest
2010 with more than 9 %). The criteria below are fixed before any run; nothing is tuned.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NotRequired, TypedDict

import numpy as np
import xarray as xr

__all__ = ["THESIS_ENVIRONMENT", "environment_markdown", "environment_rows", "environment_why"]



class ThesisNumber(TypedDict):
    """One number of Sec 5.7: the thesis's value, the band ours must fall in, its label."""

    thesis: float
    band: NotRequired[tuple[float, float]]  # no band: ours must equal the thesis's value
    label: str


#: The thesis's numbers (Sec 5.7) and the band each of ours must fall in for a ✓.
THESIS_ENVIRONMENT: dict[str, ThesisNumber] = {
    "npp_max": {"thesis": 0.6, "band": (0.3, 0.9), "label": "largest NPP (map of the "
                "2003–2018 mean) [g C m⁻² d⁻¹]"},
    "share_min": {"thesis": 0.06, "band": (0.05, 0.07), "label": "leanest year's habitable "
                  "share south of 60°S (Fig 5.30: about 6 %)"},
    "share_max": {"thesis": 0.09, "band": (0.09, 0.11), "label": "richest year's habitable "
                  "share south of 60°S (Fig 5.30: more than 9 %)"},
    "year_min": {"thesis": 2014, "label": "leanest year (Fig 5.30)"},
    "year_max": {"thesis": 2010, "label": "richest year (Fig 5.30)"},
}


def _yearly(env: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    share = env["habitable_share_south_of_60"]
    return np.asarray(share["year"].values, int), np.asarray(share.values, float)


def environment_rows(env: xr.Dataset) -> list[dict]:
    """The Sec 5.7 comparison rows of one environment (thesis, ours, ✓/✗, why).

    Parameters
    ----------
    env : xarray.Dataset
        An ENV.nc with ``npp``, ``ocean`` and ``habitable_share_south_of_60`` (year).

    Returns
    -------
    list of dict
        ``key``, ``label``, ``thesis``, ``ours`` (numbers) and ``ok`` (bool).
    """
    ocean = np.asarray(env["ocean"].values, bool)
    npp = np.asarray(env["npp"].values, float)[ocean]
    years, share = _yearly(env)
    ours = {"npp_max": float(np.nanmax(npp)), "share_min": float(share.min()),
            "share_max": float(share.max()), "year_min": int(years[np.argmin(share)]),
            "year_max": int(years[np.argmax(share)])}
    rows = []
    for key, spec in THESIS_ENVIRONMENT.items():
        value = ours[key]
        if "band" in spec:
            lo, hi = spec["band"]
            ok = lo <= value <= hi
        else:
            ok = value == spec["thesis"]
        rows.append({"key": key, "label": spec["label"], "thesis": spec["thesis"],
                     "ours": value, "ok": ok})
    return rows


def _fmt(key: str, value: float) -> str:
    if key.startswith("year"):
        return str(int(value))
    if key.startswith("share"):
        return f"{100 * value:.1f} %"
    return f"{value:.3g}"


def environment_markdown(envs: Mapping[str, xr.Dataset], *,
                         why: Mapping[str, str] | None = None) -> str:
    """The Sec 5.7 block: the comparison table and the yearly shares of each environment.

    Parameters
    ----------
    envs : mapping
        Column label → environment (the first is the default one).
    why : mapping, optional
        Row key → the reason of a ✗ (shown under the table for every ✗ row).
    """
    labels = list(envs)
    rows = {label: environment_rows(env) for label, env in envs.items()}
    head = ["quantity", "thesis"] + [x for lab in labels for x in (f"ours, {lab}", "✓/✗")]
    lines = ["## Sec 5.7 — the environment (Fig 5.27, Fig 5.30)", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    first = rows[labels[0]]
    for k, row in enumerate(first):
        cells = [row["label"], _fmt(row["key"], row["thesis"])]
        for lab in labels:
            r = rows[lab][k]
            cells += [_fmt(r["key"], r["ours"]), "✓" if r["ok"] else "✗"]
        lines.append("| " + " | ".join(cells) + " |")
    bands = "; ".join(f"{s['label'].split(' (')[0]} {_fmt(k, s['band'][0])}–"
                      f"{_fmt(k, s['band'][1])}" for k, s in THESIS_ENVIRONMENT.items()
                      if "band" in s)
    lines += ["", f"A ✓ needs: {bands}; the years exactly. Criteria: "
              "`featherstar.report.environment_numbers` (fixed before any run).", ""]
    failed = sorted({r["key"] for lab in labels for r in rows[lab] if not r["ok"]},
                    key=list(THESIS_ENVIRONMENT).index)
    if failed and why:
        lines += ["Why each ✗:", ""]
        lines += [f"- {THESIS_ENVIRONMENT[k]['label']}: {why[k]}" for k in failed if k in why]
        lines.append("")
    years, _ = _yearly(envs[labels[0]])
    lines += ["Habitable share of the ocean south of 60°S per year (Fig 5.30):", "",
              "| year | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    shares = {lab: dict(zip(*_yearly(env), strict=True)) for lab, env in envs.items()}
    for y in years:
        lines.append(f"| {y} | " + " | ".join(
            f"{100 * shares[lab][y]:.2f} %" if y in shares[lab] else "–" for lab in labels)
            + " |")
    lines.append("")
    return "\n".join(lines)


def environment_why(env: xr.Dataset) -> dict[str, str]:
    """The reasons of the Sec 5.7 ✗ rows that the default environment's make-up explains."""
    from ..environment.observed import CHLOROPHYLL_YEARS_RULE, january_difference

    chl = str(env.attrs.get("provenance_chlorophyll", ""))
    if chl.startswith("observed"):
        years = (f"the default chlorophyll is {CHLOROPHYLL_YEARS_RULE} (only 2015-16 is "
                 "packaged): the lean and rich years of Fig 5.30 come from the sea ice alone, "
                 "while the two observed Januaries already differ by a median "
                 f"{100 * january_difference():.0f} % per pixel, so the real years spread "
                 "wider than ours")
    else:
        years = ("the parametric chlorophyll varies by the ±15 % of the Antarctic "
                 "Circumpolar Wave, not by observed years")
    return {"share_min": years, "share_max": years, "year_min": years, "year_max": years,
            "npp_max": "the NPP follows the chlorophyll of the map and the light of the "
                       "cloud climatology; see the share rows"}

