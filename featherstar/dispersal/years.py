"""The years table of an ensemble: colonised share, sectors reached and ring closure per year.

A years sweep (``env_year = "each"``, issue 19) runs every scenario once per year of the
environment, each on that year's whole annual map. :func:`years_table` lists every run of an
ensemble that used one year's map (a named ``env_year``, the leanest or the richest year): the
year, the habitable share south of 60°S the environment gives for it, the colonised share,
the named sectors reached (:data:`~featherstar.dispersal.outputs.NAMED_SECTORS`) and the
closure of the circum-Antarctic ring, all taken from the ensemble's per-run summaries
(:func:`~featherstar.dispersal.outputs.summarise`). :func:`write_years_table` writes it as
``years.csv``, ``years.json`` and ``years.md`` beside ``ensemble.nc``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .._typing import PathLike
from ..io import atomic_path, write_json_atomic, write_text_atomic

__all__ = ["YEARS_FILES", "has_years", "write_years_table", "years_markdown", "years_table"]

#: Files of the years table, beside ensemble.nc.
YEARS_FILES = ("years.csv", "years.json", "years.md")


def has_years(ensemble: xr.Dataset) -> bool:
    """True when some run of *ensemble* used one year's annual map."""
    return "env_year" in ensemble.coords and bool((ensemble["env_year"].values >= 0).any())


def years_table(ensemble: xr.Dataset, env: xr.Dataset | None = None) -> pd.DataFrame:
    """One row per run on one year's map, in ensemble order.

    Parameters
    ----------
    ensemble : xarray.Dataset
        Result of :func:`~featherstar.dispersal.ensemble_dataset` (coordinate ``env_year``,
        −1 for runs on the max / mean / min / cycled maps, which are left out).
    env : xarray.Dataset, optional
        The environment: adds ``habitable_share_south_of_60`` of the year when it holds that
        variable (per year, as ``featherstar env build`` writes it).

    Returns
    -------
    pandas.DataFrame
        Columns ``scenario``, ``origins``, ``env_year``, (``habitable_share_south_of_60``),
        ``colonised_share``, ``n_colonised``, ``sectors_reached`` (count of the named
        sectors), ``sectors`` (their names, ``"; "``-separated), ``ring_closed`` (bool),
        ``ring_closed_years`` (NaN: never).
    """
    year = ensemble["env_year"].values if "env_year" in ensemble.coords else np.full(
        ensemble.sizes["scenario"], -1)
    pick = np.flatnonzero(year >= 0)
    sectors = ensemble["sector"].values.astype(str)
    reached = np.isfinite(ensemble["sector_arrival"].values[pick])
    rows: dict[str, np.ndarray | list[float] | list[str]] = {
        "scenario": ensemble["scenario"].values.astype(str)[pick],
        "origins": ensemble["origins"].values.astype(str)[pick],
        "env_year": year[pick].astype(np.int64)}
    if env is not None and "habitable_share_south_of_60" in env and \
            "year" in env["habitable_share_south_of_60"].dims:
        share = env["habitable_share_south_of_60"]
        known = {int(y): float(v) for y, v in zip(share["year"].values, share.values,
                                                  strict=True)}
        rows["habitable_share_south_of_60"] = [known.get(int(y), math.nan)
                                               for y in rows["env_year"]]
    ring = ensemble["ring_closed_years"].values[pick]
    rows.update({
        "colonised_share": ensemble["colonised_share"].values[pick],
        "n_colonised": ensemble["n_colonised"].values[pick],
        "sectors_reached": reached.sum(axis=1).astype(np.int64),
        "sectors": ["; ".join(sectors[r]) for r in reached],
        "ring_closed": np.isfinite(ring),
        "ring_closed_years": ring,
    })
    return pd.DataFrame(rows)


def years_markdown(table: pd.DataFrame) -> str:
    """The years table as Markdown (one pipe table, shares to 3 decimals)."""
    lean = "habitable_share_south_of_60" in table.columns
    head = ["scenario", "year", *(["habitable S of 60°S"] if lean else []),
            "colonised share", "sectors reached", "ring closed"]
    lines = ["# Dispersal scenarios: the years axis", "",
             "One run per year of the environment, each on that year's whole annual map "
             "(issue 19). Sectors: the five named Southern Ocean sectors; ring closed: every "
             "10° sector with habitat colonised (years since the start).", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, row in table.iterrows():
        ring = (f"yes, {row['ring_closed_years']:.4g} years" if row["ring_closed"]
                else "no")
        cells = [str(row["scenario"]), str(int(row["env_year"]))]
        if lean:
            v = float(row["habitable_share_south_of_60"])
            cells.append("?" if not math.isfinite(v) else f"{v:.3f}")
        cells += [f"{float(row['colonised_share']):.3f}",
                  f"{int(row['sectors_reached'])} ({row['sectors'] or 'none'})", ring]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_years_table(ensemble: xr.Dataset, out_dir: PathLike,
                      env: xr.Dataset | None = None) -> list[Path]:
    """Write ``years.csv``, ``years.json`` and ``years.md`` in *out_dir*, each atomically.

    Returns
    -------
    list of pathlib.Path
        The three files (nothing is written, and [] returned, when no run used one year).
    """
    if not has_years(ensemble):
        return []
    out_dir = Path(out_dir)
    table = years_table(ensemble, env)
    csv, js, md = (out_dir / name for name in YEARS_FILES)
    with atomic_path(csv, suffix=".csv") as tmp:
        table.to_csv(tmp, index=False)
    write_json_atomic(js, {"runs": table.to_dict(orient="records")})
    write_text_atomic(md, years_markdown(table))
    return [csv, js, md]
