"""Grid drift versus Lagrangian drift: Jaccard indices of the settlement footprints.

:func:`compare_drift` runs one larval release per origin with the grid engine
(:func:`~featherstar.dispersal.simulate.drift_times`) and a Lagrangian engine on the same
currents and reports the plain and one-cell-tolerant Jaccard index and the wall-clock times.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, BoolArray, LagrangianEngine, Tides
from ...errors import InputError
from ..environment import scenario_energy_maps, validate_environment
from ..graph import edge_geometry, habitable_cells
from ..origins import resolve_origins
from ..reach import drift_times_from_each
from ..scenario import Scenario
from .engines import ENGINES, _import_parcels, parcels_version
from .field import _SECONDS_PER_DAY
from .footprints import lagrangian_footprints

__all__ = ["DEFAULT_ORIGINS", "compare_drift", "jaccard", "jaccard_within_one_cell"]



#: Named origins of Tab 5.10, the default origin set of :func:`compare_drift`.
DEFAULT_ORIGINS = ("AP", "AS", "KP", "RS", "WS")


def jaccard(a: ArrayLike, b: ArrayLike) -> float:
    """Jaccard index |A ∩ B| / |A ∪ B| of two boolean masks (1 for two empty sets)."""
    a = np.asarray(a, dtype=bool)
    b = np.asarray(b, dtype=bool)
    union = int(np.count_nonzero(a | b))
    return 1.0 if union == 0 else int(np.count_nonzero(a & b)) / union


def jaccard_within_one_cell(a: ArrayLike, b: ArrayLike, where: ArrayLike | None = None) -> float:
    """Jaccard index of two (ny, nx) masks each dilated by one cell (3 × 3), within *where*.

    Tolerates a lateral offset of one cell, which dominates the plain index of the thin,
    path-like footprints of a single release.
    """
    from scipy.ndimage import binary_dilation

    box = np.ones((3, 3), dtype=bool)
    where = np.ones(np.shape(a), dtype=bool) if where is None else np.asarray(where, bool)
    return jaccard(binary_dilation(np.asarray(a, bool), box) & where,
                   binary_dilation(np.asarray(b, bool), box) & where)


def _habitable(env: xr.Dataset, scenario: Scenario) -> BoolArray:
    maps, _ = scenario_energy_maps(env, scenario)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    return habitable_cells(  # type: ignore[return-value]  # numpy stubs: any(axis=) on 3-D
        maps, ocean[None], feeding_radius=scenario.feeding_radius,
        cost_of_living=scenario.cost_of_living).any(axis=0)


def compare_drift(env: xr.Dataset, origins: Sequence[str | Sequence[float]] = DEFAULT_ORIGINS,
                  *, pelagic_days: float = 75.0, engine: LagrangianEngine = "parcels",
                  dt: float = 3600.0, particles_per_cell: int = 1, tides: Tides = "off",
                  record_interval: float = _SECONDS_PER_DAY) -> dict:
    """Grid versus Lagrangian settlement footprint of one larval release per origin.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    origins : sequence, optional
        Names (AP, AS, KP, RS, WS) or (lat, lon) pairs / ``"LAT,LON"`` strings, degrees;
        each snaps to the nearest habitable cell (:func:`~featherstar.dispersal.simulate.
        resolve_origins`, with a warning). Default: the five origins of Tab 5.10.
    pelagic_days : float, optional
        Drift budget P, d (75).
    engine : {"parcels", "rk4"}, optional
        Lagrangian engine.
    dt : float, optional
        Fixed Lagrangian time step, s.
    particles_per_cell : int, optional
        Particles released per origin cell (1 or a square number).
    tides : {"off", "zigzag"}, optional
        Tides of the grid engine. ``"off"`` (default) compares the same physics — the mean
        current only; ``"zigzag"`` adds the grid engine's tidal-excursion tolerance,
        which the Lagrangian runs do not have.
    record_interval : float, optional
        Time between recorded Lagrangian positions, s.

    Returns
    -------
    dict
        ``engine``, ``parcels_version``, ``pelagic_days``, ``dt_seconds``,
        ``particles_per_cell``, ``tides``; ``grid_seconds`` (edge geometry + drift graph +
        one Dijkstra per origin, wall clock), ``grid_geometry_seconds`` (its edge-geometry
        part, built once per environment and shared with the swimming graph),
        ``lagrangian_seconds`` (field, release, advection, footprints), ``speedup``
        (lagrangian / grid) and ``speedup_drift_only`` (lagrangian / grid without the
        geometry); ``origins``: one entry per
        origin with ``label``, ``row``, ``col``, ``lat``, ``lon`` (cell centre, degrees),
        ``grid_cells``, ``lagrangian_cells``, ``common_cells``, ``jaccard`` and
        ``jaccard_1cell`` (:func:`jaccard_within_one_cell`); and ``mean_jaccard``.
        Footprints are habitable cells: grid ``drift_times <= P``,
        Lagrangian = visited cells (module docstring).

    Raises
    ------
    InputError
        For a bad environment, origin, engine or time, or engine "parcels" without Parcels.
    """
    scenario = Scenario(origins=tuple(origins), pelagic_days=pelagic_days, tides=tides,
                        swim=False, name="compare-drift")
    if engine not in ENGINES:
        raise InputError(f"unknown engine {engine!r}", variable="engine",
                         fix=f"use one of {', '.join(ENGINES)}")
    if engine == "parcels":
        _import_parcels()
    validate_environment(env, productivity=scenario.productivity)
    hab = _habitable(env, scenario)
    cells = resolve_origins(env, scenario.origins, hab, snap_radius=scenario.snap_radius)

    start = time.perf_counter()
    geom = edge_geometry(env)
    geometry_seconds = time.perf_counter() - start
    taus = drift_times_from_each(env, [c.row for c in cells], [c.col for c in cells], scenario,
                                 geometry=geom)
    grid = [hab & np.isfinite(tau) & (tau <= scenario.pelagic_days) for tau in taus]
    grid_seconds = time.perf_counter() - start

    start = time.perf_counter()
    lag = lagrangian_footprints(env, [c.row for c in cells], [c.col for c in cells],
                                pelagic_days=scenario.pelagic_days, engine=engine, dt=dt,
                                particles_per_cell=particles_per_cell,
                                record_interval=record_interval) & hab[None]
    lagrangian_seconds = time.perf_counter() - start

    rows = []
    overlaps: list[float] = []  # the rows' "jaccard", typed for the mean
    for k, cell in enumerate(cells):
        overlaps.append(jaccard(grid[k], lag[k]))
        rows.append({
            "label": cell.label, "row": cell.row, "col": cell.col,
            "lat": cell.cell_lat, "lon": cell.cell_lon,
            "grid_cells": int(grid[k].sum()), "lagrangian_cells": int(lag[k].sum()),
            "common_cells": int((grid[k] & lag[k]).sum()),
            "jaccard": overlaps[-1],
            "jaccard_1cell": jaccard_within_one_cell(grid[k], lag[k], hab),
        })
    return {
        "engine": engine,
        "parcels_version": parcels_version() if engine == "parcels" else None,
        "pelagic_days": scenario.pelagic_days,
        "dt_seconds": float(dt),
        "particles_per_cell": int(particles_per_cell),
        "tides": tides,
        "grid_seconds": grid_seconds,
        "grid_geometry_seconds": geometry_seconds,
        "lagrangian_seconds": lagrangian_seconds,
        "speedup": lagrangian_seconds / grid_seconds if grid_seconds > 0 else float("inf"),
        "speedup_drift_only": lagrangian_seconds / (grid_seconds - geometry_seconds)
        if grid_seconds > geometry_seconds else float("inf"),
        "mean_jaccard": float(np.mean(overlaps)) if rows else float("nan"),
        "origins": rows,
    }
