"""The comparison table of an ensemble: one row per scenario, raw and × ``time_scale`` times.

:func:`comparison_table` (a :class:`pandas.DataFrame`) and :func:`comparison_markdown` (its
Markdown rendering, times in years with the × 16 ones of the thesis in brackets).
"""

from __future__ import annotations

import json
import math
import re
from typing import Literal

import numpy as np
import pandas as pd
import xarray as xr

__all__ = ["SUMMARY_VARIABLES", "comparison_markdown", "comparison_table"]

#: Per-scenario summary variables of the ensemble Dataset (years; share dimensionless).
SUMMARY_VARIABLES: tuple[Literal["colonised_share", "years_to_50", "years_to_90",
                                 "years_to_all", "ring_closed_years"], ...] = (
    "colonised_share", "years_to_50", "years_to_90", "years_to_all", "ring_closed_years")



def comparison_table(ensemble: xr.Dataset) -> pd.DataFrame:
    """One row per scenario: share, years to 50/90/100 %, ring and sectors, raw and scaled.

    Parameters
    ----------
    ensemble : xarray.Dataset
        Result of :func:`ensemble_dataset`.

    Returns
    -------
    pandas.DataFrame
        Columns ``scenario``, ``origins``, ``swim``, ``swim_layer``, ``pelagic_days``,
        ``swim_speed``,
        ``colonised_share``, ``years_to_50``, ``years_to_90``, ``years_to_all``,
        ``ring_closed_years``, ``sector <name>`` (first arrival), each time column also as
        ``<column> x<scale>`` (× ``time_scale``, 16 in the thesis), ``converged``.
        ``attrs["swim_layer_notes"]`` holds the ensemble's notes on the swimmers' current.
    """
    scale = ensemble["time_scale"].values
    uniform = np.unique(scale).size == 1
    suffix = f" x{scale[0]:g}" if uniform else " scaled"
    rows = {"scenario": ensemble["scenario"].values.astype(str),
            "origins": ensemble["origins"].values.astype(str),
            "swim": ensemble["swim"].values.astype(bool),
            "swim_layer": (ensemble["swim_layer"].values.astype(str) if "swim_layer" in
                           ensemble.coords else np.full(ensemble.sizes["scenario"], "surface")),
            "pelagic_days": ensemble["pelagic_days"].values,
            "swim_speed": ensemble["swim_speed"].values,
            "colonised_share": ensemble["colonised_share"].values}
    times: dict[str, np.ndarray] = {v: ensemble[v].values for v in SUMMARY_VARIABLES[1:]}
    for k, sector in enumerate(ensemble["sector"].values.astype(str)):
        times[f"sector {sector}"] = ensemble["sector_arrival"].values[:, k]
    rows.update(times)
    rows.update({f"{name}{suffix}": values * scale for name, values in times.items()})
    rows["converged"] = ensemble["converged"].values.astype(bool)
    table = pd.DataFrame(rows)
    table.attrs["swim_layer_notes"] = json.loads(ensemble.attrs.get("swim_layer_notes", "[]"))
    return table


def _cell(value: object) -> str:
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, float | np.floating):
        return "never" if not math.isfinite(value) else f"{value:.4g}"
    return str(value)


def comparison_markdown(table: pd.DataFrame) -> str:
    """The comparison table as Markdown, times as ``raw (scaled)`` like the thesis's legends.

    Parameters
    ----------
    table : pandas.DataFrame
        Result of :func:`comparison_table`.

    Returns
    -------
    str
        A title line, a note on the units and one pipe table.
    """
    scaled = [c for c in table.columns if c.endswith((" scaled",)) or re.search(r" x[\d.]+$", c)]
    raw = [re.sub(r" (x[\d.]+|scaled)$", "", c) for c in scaled]
    # every scaled column ends with " scaled" or " x<factor>" (the filter above), so it matches
    unit = re.search(r"(x[\d.]+|scaled)$", scaled[0]) if scaled else None
    factor = unit.group(1) if unit is not None else ""
    head = ["scenario", "origins", "swim", "swim layer", "pelagic d", "colonised share",
            *[c.replace("years_to_", "years to ").replace("_", " ") for c in raw], "converged"]
    lines = ["# Dispersal scenarios: comparison", "",
             f"Times in simulated years since the start; in brackets {factor.replace('x', '×')}"
             " (the thesis's one rich year in sixteen, Sec 5.8). \"never\": not reached.", "",
             *[f"Note: {note}." for note in table.attrs.get("swim_layer_notes", [])],
             *([""] if table.attrs.get("swim_layer_notes") else []),
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, row in table.iterrows():
        cells = [_cell(row["scenario"]), _cell(row["origins"]), _cell(row["swim"]),
                 _cell(row.get("swim_layer", "surface")), _cell(float(row["pelagic_days"])),
                 _cell(float(row["colonised_share"]))]
        for r, s in zip(raw, scaled, strict=True):
            a, b = float(row[r]), float(row[s])
            cells.append("never" if not math.isfinite(a) else f"{a:.4g} ({b:.4g})")
        cells.append(_cell(row["converged"]))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
