"""The ensemble's writer: the gathered Dataset of the runs and its files (SPEC §9, Sec 5.8).

* :func:`ensemble_dataset` — the runs of :func:`~featherstar.dispersal.run_ensemble` gathered
  with a ``scenario`` dimension; :func:`write_ensemble` — ensemble.nc;
* :func:`write_ensemble_files` — ensemble.nc, comparison.csv/.md and the years table in the
  output folder, each atomically.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

import numpy as np
import xarray as xr

from .._typing import PathLike
from ..errors import InputError
from ..io import atomic_path, write_text_atomic
from .comparison import SUMMARY_VARIABLES, comparison_markdown, comparison_table
from .outputs import NAMED_SECTORS, summarise
from .scenario import Scenario

__all__ = ["ensemble_dataset", "write_ensemble", "write_ensemble_files"]


def write_ensemble_files(ensemble: xr.Dataset, out_dir: PathLike, env: xr.Dataset
                         ) -> None:
    """ensemble.nc, comparison.csv/.md and the years table in *out_dir*, each atomically.

    Parameters
    ----------
    ensemble : xarray.Dataset
        Result of :func:`ensemble_dataset`.
    out_dir : str or path
        Output folder.
    env : xarray.Dataset
        The environment of the runs (the years table, written when some run used one
        year's map, names its years).
    """
    out_dir = Path(out_dir)
    from .years import write_years_table

    write_ensemble(ensemble, out_dir / "ensemble.nc")
    table = comparison_table(ensemble)
    with atomic_path(out_dir / "comparison.csv", suffix=".csv") as tmp:
        table.to_csv(tmp, index=False)
    write_text_atomic(out_dir / "comparison.md", comparison_markdown(table))
    write_years_table(ensemble, out_dir, env)


def _nan(value: float | None) -> float:
    return np.nan if value is None else float(value)


def ensemble_dataset(runs: list[xr.Dataset], scenarios: list[Scenario]) -> xr.Dataset:
    """Gather runs into one Dataset with a ``scenario`` dimension.

    Parameters
    ----------
    runs : list of xarray.Dataset
        Results of :func:`~featherstar.dispersal.simulate` on the same grid.
    scenarios : list of Scenario
        Their scenarios (same order).

    Returns
    -------
    xarray.Dataset
        ``arrival_time`` (scenario, y, x; years, NaN never), ``mechanism`` (int8: 0 origin,
        1 swim, 2 drift, −1 never), ``habitable`` (bool); per scenario
        :data:`SUMMARY_VARIABLES` (years, NaN when undefined), ``time_scale``,
        ``n_habitable``, ``n_colonised``, ``converged``, ``stopped_year`` and
        ``sector_arrival`` (scenario, sector; first arrival, years); coordinates
        ``scenario`` (names), ``origins``, ``swim``, ``swim_speed``, ``pelagic_days``,
        ``productivity``, ``env_year`` (the year of a run on one year's map, −1 none),
        ``swim_layer``; attributes ``scenarios`` (JSON parameters), ``origins`` (JSON:
        snapped origins per scenario) and ``swim_layer_notes`` (JSON: the distinct notes of
        the runs on which current the swimmers used).
    """
    if len(runs) != len(scenarios):
        raise InputError(f"{len(runs)} runs for {len(scenarios)} scenarios", variable="runs")
    summaries = [summarise(r) for r in runs]
    names = [s.name for s in scenarios]
    first = runs[0]
    maps = xr.concat([r[["arrival_time", "mechanism", "habitable"]] for r in runs],
                     dim="scenario", coords="minimal", compat="override",
                     combine_attrs="drop_conflicts")
    ds = maps.assign_coords(scenario=("scenario", names))
    ds.attrs = {}
    ds["scenario"].attrs = {"long_name": "scenario name"}
    long = {"colonised_share": ("colonised / habitable cells", "1"),
            "years_to_50": ("time to 50 % of the reachable habitable cells", "year"),
            "years_to_90": ("time to 90 % of the reachable habitable cells", "year"),
            "years_to_all": ("time to all reachable habitable cells", "year"),
            "ring_closed_years": ("time to close the circum-Antarctic ring", "year")}
    for var in SUMMARY_VARIABLES:
        ds[var] = ("scenario", np.array([_nan(s[var]) for s in summaries]),
                   {"long_name": long[var][0], "units": long[var][1]})
    ds["time_scale"] = ("scenario", np.array([s.time_scale for s in scenarios]),
                        {"long_name": "factor of the scaled times (thesis: 16)", "units": "1"})
    counts: tuple[tuple[Literal["n_habitable", "n_colonised"], str], ...] = (
        ("n_habitable", "habitable cells"), ("n_colonised", "colonised cells"))
    for count, text in counts:
        ds[count] = ("scenario", np.array([s[count] for s in summaries], dtype=np.int64),
                   {"long_name": text})
    ds["converged"] = ("scenario", np.array([s["converged"] for s in summaries], np.int8),
                       {"long_name": "1 when nothing more could change"})
    ds["stopped_year"] = ("scenario", np.array([_nan(s["stopped_year"]) for s in summaries]),
                          {"long_name": "simulated years when the run stopped",
                           "units": "year"})
    sectors = list(NAMED_SECTORS)
    ds = ds.assign_coords(sector=("sector", sectors))
    ds["sector_arrival"] = (("scenario", "sector"), np.array(
        [[_nan(s["sectors"][k]) for k in sectors] for s in summaries]).reshape(
        len(names), len(sectors)), {"long_name": "first arrival in the sector",
                                    "units": "year"})
    ds = ds.assign_coords(
        origins=("scenario", ["+".join(o if isinstance(o, str) else f"{o[0]:g},{o[1]:g}"
                                       for o in s.origins) for s in scenarios]),
        swim=("scenario", np.array([s.swims for s in scenarios])),
        swim_speed=("scenario", np.array([s.swim_speed for s in scenarios])),
        pelagic_days=("scenario", np.array([s.pelagic_days for s in scenarios])),
        productivity=("scenario", [s.productivity for s in scenarios]),
        env_year=("scenario", np.array([int(r.attrs.get("environment_year", -1))
                                        for r in runs], dtype=np.int64)),
        swim_layer=("scenario", [s.swim_layer for s in scenarios]))
    ds["env_year"].attrs = {"long_name": "year of the environment whose annual map the run "
                                         "used", "comment": "-1: the max/mean/min/cycled maps"}
    ds["swim_speed"].attrs["units"] = "m s-1"
    ds["pelagic_days"].attrs["units"] = "d"
    ds.attrs.update({
        "title": "FeatherStar dispersal ensemble",
        "Conventions": "CF-1.8",
        "scenarios": json.dumps([s.to_dict() for s in scenarios]),
        "origins": json.dumps([json.loads(r.attrs.get("origins", "[]")) for r in runs]),
        "swim_layer_notes": json.dumps(list(dict.fromkeys(
            s["swim_layer_note"] for s in summaries if s["swim_layer_note"]))),
        "days_per_year": first.attrs.get("days_per_year", 365.25),
        "references": "thesis Sec 4.8, 5.8, Tab 5.9-5.10; SPEC section 9",
    })
    return ds


def write_ensemble(ensemble: xr.Dataset, path: PathLike) -> Path:
    """Write the ensemble Dataset as NetCDF atomically (bools as int8 flags).

    Parameters
    ----------
    ensemble : xarray.Dataset
        Result of :func:`ensemble_dataset`.
    path : str or path
        Output file (``ensemble.nc``).

    Returns
    -------
    pathlib.Path
    """
    ds = ensemble.copy()
    for name in ("habitable", "swim"):
        ds[name] = ds[name].astype("int8").assign_attrs(
            {**ensemble[name].attrs, "flag_values": np.array([0, 1], dtype=np.int8)})
    for variable in ds.variables:
        ds[variable].encoding = {}
    encoding: dict[str, dict[str, Any]] = {
        "arrival_time": {"dtype": "float64", "_FillValue": np.nan, "zlib": True},
        "mechanism": {"dtype": "int8", "_FillValue": None, "zlib": True},
        "habitable": {"dtype": "int8", "_FillValue": None, "zlib": True}}
    path = Path(path)
    with atomic_path(path, suffix=".nc") as tmp:
        ds.to_netcdf(tmp, encoding=encoding)
    return path
