"""Outputs of a dispersal run: RUN.nc, GeoTIFFs, the summary and the maps (SPEC §9, Fig 5.35-5.38).

* :func:`write_run` — RUN.nc (``arrival_time`` in years, NaN never; ``mechanism`` 0 origin,
  1 swim, 2 drift, −1 never; ``habitable``), CF attributes and provenance, written atomically;
* :func:`write_geotiff` — one GeoTIFF per map (EPSG:3031), atomically;
* :func:`summarise` — the ``--json`` summary;
* the maps of Fig 5.35-5.38 are drawn by :mod:`featherstar.report.dispersal_maps`.

Sectors (documented choices)
----------------------------
* **Ring**: the longitude circle is cut into :data:`RING_SECTORS` = 36 sectors of 10°
  (from 180°W); the circum-Antarctic ring is closed at the first time every sector that holds
  at least one habitable cell holds at least one colonised cell. 10° is about 200 km at 70°S,
  wider than the gaps of Fig 5.35 the thesis names, and still coarse enough that an 8 km grid
  has hundreds of shelf cells per sector.
* **Named sectors**: the five Southern Ocean sectors of Zwally et al. (1983) / Parkinson &
  Cavalieri (2012) — Weddell Sea 60°W-20°E, Indian Ocean 20°E-90°E, Western Pacific Ocean
  90°E-160°E, Ross Sea 160°E-130°W, Bellingshausen-Amundsen Seas 130°W-60°W
  (:data:`NAMED_SECTORS`); the summary gives each sector's first arrival, years.

References
----------
Zwally, H. J. et al. (1983) Antarctic sea ice 1973-1976. NASA SP-459.
Parkinson, C. L. & Cavalieri, D. J. (2012) Antarctic sea ice variability and trends,
1979-2010. The Cryosphere 6, 871-880.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TypedDict

import numpy as np
import xarray as xr

from .._typing import PathLike
from ..io import atomic_path, jsonable

__all__ = [
    "NAMED_SECTORS",
    "RING_SECTORS",
    "RunSummary",
    "summarise",
    "write_geotiff",
    "write_run",
]

#: Number of equal longitude sectors of the circum-Antarctic ring (10° each).
RING_SECTORS = 36
#: Named Southern Ocean sectors: (west, east) longitude bounds in degrees east, eastwards.
NAMED_SECTORS = {
    "Weddell Sea": (-60.0, 20.0),
    "Indian Ocean": (20.0, 90.0),
    "Western Pacific Ocean": (90.0, 160.0),
    "Ross Sea": (160.0, -130.0),
    "Bellingshausen-Amundsen Seas": (-130.0, -60.0),
}
_GRID_CRS = "EPSG:3031"


def _in_sector(lon: np.ndarray, west: float, east: float) -> np.ndarray:
    """Cells whose longitude lies eastwards from *west* to *east* (wrapping at 180°)."""
    width = (east - west) % 360.0
    return ((lon - west) % 360.0) < width


def _opt(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _scenario(run: xr.Dataset) -> dict:
    try:
        return json.loads(run.attrs.get("scenario", "{}"))
    except (TypeError, ValueError):
        return {}


class RunSummary(TypedDict):
    """The summary of a run (:func:`summarise`): a plain dict with these keys, in this order.

    Times are years after the first release, None when undefined (never reached).
    """

    #: Colonised / habitable cells (None without habitable cells).
    colonised_share: float | None
    #: Years until 50 / 90 / 100 % of the reachable habitable cells are colonised.
    years_to_50: float | None
    years_to_90: float | None
    years_to_all: float | None
    #: First time every ring sector with habitat holds a colonised cell.
    ring_closed_years: float | None
    #: First arrival in each named sector (:data:`NAMED_SECTORS`).
    sectors: dict[str, float | None]
    #: ``factor`` (the scenario's time scale) and the times above multiplied by it.
    scaled: dict[str, Any]
    #: ``years`` (whole years) and the ``colonised_share`` reached by then.
    share_over_time: dict[str, list[float]]
    n_habitable: int
    n_colonised: int
    #: Cells reached as origin, by swimming and by drift.
    mechanism_counts: dict[str, int]
    converged: bool
    stopped_year: float | None
    ring_sectors: int
    #: The origins as placed on the grid (RUN.nc's ``origins`` attribute).
    origins: list[Any]
    #: The scenario's parameters (RUN.nc's ``scenario`` attribute).
    scenario: dict[str, Any]
    #: The current the swimmers used ("surface" or "bottom") and the run's note on it.
    swim_layer: str
    swim_layer_note: str | None


def summarise(run: xr.Dataset, *, ring_sectors: int = RING_SECTORS,
              time_scale: float | None = None, max_points: int = 1000) -> RunSummary:
    """The summary of a run (the ``disperse --json`` keys; SPEC §9 "Outputs").

    Parameters
    ----------
    run : xarray.Dataset
        Result of :func:`~featherstar.dispersal.simulate` (or RUN.nc): ``arrival_time``
        (years), ``habitable``, ``mechanism``, 2-D ``lon`` (degrees east).
    ring_sectors : int, optional
        Number of 10°-like longitude sectors of the ring test (36).
    time_scale : float, optional
        Factor of the scaled times (default: the scenario's ``time_scale``, 16).
    max_points : int, optional
        Maximum number of points of the colonised-share curve.

    Returns
    -------
    RunSummary
        A dict (JSON-serialisable): ``colonised_share`` (colonised / habitable cells),
        ``years_to_50``, ``years_to_90``, ``years_to_all`` (years until 50 / 90 / 100 % of
        the *reachable* habitable cells, i.e. those colonised by the end of the run, are
        colonised), ``ring_closed_years`` (None if never), ``sectors`` {name: first arrival
        in years or None}, ``scaled`` (the same times × ``time_scale``, with ``factor``),
        ``share_over_time`` {``years``, ``colonised_share``} at whole years,
        ``n_habitable``, ``n_colonised``, ``mechanism_counts``, ``converged``,
        ``stopped_year``, ``ring_sectors``, ``origins``, ``scenario``, ``swim_layer`` and
        ``swim_layer_note`` (which current the swimmers used, from the run's attributes).
        Times are None when undefined.
    """
    scenario = _scenario(run)
    if time_scale is None:
        time_scale = float(scenario.get("time_scale", 16.0))
    t = np.asarray(run["arrival_time"].values, dtype=float)
    hab = np.asarray(run["habitable"].values).astype(bool)
    lon = np.asarray(run["lon"].values, dtype=float)
    mech = np.asarray(run["mechanism"].values)
    reached = np.isfinite(t)
    n_hab = int(hab.sum())
    n_col = int((reached & hab).sum())
    times = np.sort(t[reached & hab])

    def quantile(q: float) -> float | None:
        if times.size == 0:
            return None
        return float(times[max(int(math.ceil(q * times.size)) - 1, 0)])

    ring = None
    if n_hab:
        sector = (np.floor((lon + 180.0) / 360.0 * ring_sectors).astype(np.int64)
                  % ring_sectors)
        first = np.full(ring_sectors, np.inf)
        np.minimum.at(first, sector[reached & hab], t[reached & hab])
        holds = np.bincount(sector[hab], minlength=ring_sectors) > 0
        ring = _opt(float(first[holds].max()))
    sectors: dict[str, float | None] = {}
    for name, (west, east) in NAMED_SECTORS.items():
        sel = _in_sector(lon, west, east) & reached
        sectors[name] = _opt(float(t[sel].min())) if sel.any() else None
    end = times[-1] if times.size else 0.0
    step = max(1, int(math.ceil(math.ceil(end) / max_points)))
    grid = np.arange(0, int(math.ceil(end)) + step, step, dtype=float)
    share = (np.searchsorted(times, grid, side="right") / n_hab) if n_hab else grid * 0.0
    times_to = {"years_to_50": quantile(0.5), "years_to_90": quantile(0.9),
                "years_to_all": quantile(1.0), "ring_closed_years": ring}
    scale = time_scale

    def scaled(v: float | None) -> float | None:
        return None if v is None else v * scale

    return RunSummary(
        colonised_share=(n_col / n_hab) if n_hab else None,
        years_to_50=times_to["years_to_50"],
        years_to_90=times_to["years_to_90"],
        years_to_all=times_to["years_to_all"],
        ring_closed_years=ring,
        sectors=sectors,
        scaled={"factor": time_scale, **{k: scaled(v) for k, v in times_to.items()},
                "sectors": {k: scaled(v) for k, v in sectors.items()}},
        share_over_time={"years": grid.tolist(), "colonised_share": share.tolist()},
        n_habitable=n_hab,
        n_colonised=n_col,
        mechanism_counts={name: int((mech == code).sum()) for code, name in
                          ((0, "origin"), (1, "swim"), (2, "drift"))},
        converged=bool(run.attrs.get("converged", 0)),
        stopped_year=_opt(float(run.attrs.get("stopped_year", np.nan))),
        ring_sectors=ring_sectors,
        origins=json.loads(run.attrs.get("origins", "[]")),
        scenario=scenario,
        swim_layer=str(run.attrs.get("swim_layer", scenario.get("swim_layer", "surface"))),
        swim_layer_note=str(run.attrs.get("swim_layer_note", "")) or None,
    )


def write_run(run: xr.Dataset, path: PathLike, *, summary: RunSummary | dict | None = None
              ) -> Path:
    """Write RUN.nc atomically (temporary file renamed on success).

    Parameters
    ----------
    run : xarray.Dataset
        Result of :func:`~featherstar.dispersal.simulate`.
    path : str or path
        Output NetCDF file.
    summary : dict, optional
        Stored as the JSON attribute ``summary``.

    Returns
    -------
    pathlib.Path
    """
    ds = run.copy()
    ds["habitable"] = ds["habitable"].astype("int8").assign_attrs(
        {**run["habitable"].attrs, "flag_values": np.array([0, 1], dtype=np.int8),
         "flag_meanings": "not_habitable habitable"})
    if summary is not None:
        ds.attrs["summary"] = json.dumps(jsonable(summary))
    for name in ds.variables:
        ds[name].encoding.pop("grid_mapping", None)
    encoding: dict[str, dict[str, Any]] = {
        "arrival_time": {"dtype": "float64", "_FillValue": np.nan, "zlib": True},
        "mechanism": {"dtype": "int8", "_FillValue": None, "zlib": True},
        "habitable": {"dtype": "int8", "_FillValue": None, "zlib": True},
    }
    path = Path(path)
    with atomic_path(path, suffix=".nc") as tmp:
        ds.to_netcdf(tmp, encoding=encoding)
    return path


def write_geotiff(run: xr.Dataset, prefix: PathLike,
                  variables: Iterable[str] = ("arrival_time", "mechanism")) -> list[Path]:
    """Write each map of *run* as a GeoTIFF on EPSG:3031, atomically.

    Parameters
    ----------
    run : xarray.Dataset
        Result of :func:`~featherstar.dispersal.simulate`.
    prefix : str or path
        Output stem: ``<prefix>_arrival_time.tif``, ``<prefix>_mechanism.tif``.
    variables : iterable of str, optional
        Maps to write.

    Returns
    -------
    list of pathlib.Path
    """
    import rioxarray  # noqa: F401  (registers .rio)

    prefix = Path(prefix)
    stem = prefix.with_suffix("") if prefix.suffix in (".nc", ".tif") else prefix
    paths = []
    for name in variables:
        da = run[name].drop_vars([c for c in ("lon", "lat") if c in run[name].coords])
        da = da.astype("float32" if name == "arrival_time" else "int8")
        da.attrs = {k: v for k, v in run[name].attrs.items()
                    if isinstance(v, str | int | float) and k != "grid_mapping"}
        da.encoding = {}
        da = da.rio.set_spatial_dims(x_dim="x", y_dim="y").rio.write_crs(_GRID_CRS)
        da = da.rio.write_nodata(np.nan if name == "arrival_time" else -1)
        path = Path(f"{stem}_{name}.tif")
        with atomic_path(path, suffix=".tif") as tmp, warnings.catch_warnings():
            warnings.simplefilter("ignore", PendingDeprecationWarning)  # affine `*` in rioxarray
            da.rio.to_raster(tmp)
        paths.append(path)
    return paths
