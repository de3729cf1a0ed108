"""One larval release of the grid engine: drift times and the drift-reachable ocean (Fig 5.35).

:func:`drift_times` is the earliest passive drift time from a set of source cells within the
pelagic budget; :func:`drift_reachable` the habitable cells and the ocean one drift reaches
from them.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.sparse.csgraph import dijkstra

from .._typing import ArrayLike, FloatArray
from ..environment.contract import validate_environment
from ..errors import InputError
from .environment import scenario_energy_maps
from .graph import (
    EdgeGeometry,
    drift_graph,
    edge_geometry,
    habitable_cells,
)
from .scenario import Scenario

__all__ = ["drift_reachable", "drift_times", "drift_times_from_each"]


def drift_times(env: xr.Dataset, sources: ArrayLike, scenario: Scenario | None = None, *,
                geometry: EdgeGeometry | None = None) -> xr.DataArray:
    """Passive drift time from a set of source cells, within the pelagic budget (SPEC §9).

    One larval release of the grid engine, e.g. to compare its settlement footprint with a
    Lagrangian (Parcels) run on the same currents.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    sources : array_like of bool
        (ny, nx) mask of the releasing cells.
    scenario : Scenario, optional
        Pelagic days, tides and currents (default preset).
    geometry : EdgeGeometry, optional
        Pre-built edges of *env*.

    Returns
    -------
    xarray.DataArray
        Earliest drift time from any source, d (0 at the sources, NaN beyond
        ``pelagic_days``), on the (y, x) grid. Settlement needs habitable cells on top.
    """
    scenario = scenario or Scenario()
    validate_environment(env, productivity=scenario.productivity)
    geom = geometry or edge_geometry(env)
    src = np.asarray(sources, dtype=bool)
    if src.shape != geom.shape:
        raise InputError(f"source mask has shape {src.shape}, grid is {geom.shape}",
                         variable="sources")
    tau = _earliest_drift(geom, np.flatnonzero(src), scenario, min_only=True)
    tau = np.where(np.isfinite(tau), tau, np.nan).reshape(geom.shape)
    out = _empty_like_grid(env)
    out["drift_time"] = (("y", "x"), tau, {
        "long_name": "earliest passive drift time from the sources", "units": "d",
        "grid_mapping": "spatial_ref"})
    return out["drift_time"]


def drift_times_from_each(env: xr.Dataset, rows: ArrayLike, cols: ArrayLike,
                          scenario: Scenario | None = None, *,
                          geometry: EdgeGeometry | None = None) -> FloatArray:
    """Passive drift time from each source cell on its own, within the pelagic budget.

    :func:`drift_times` of one cell at a time, with the drift graph built once and one
    multi-source Dijkstra: the grid side of a per-origin comparison with Lagrangian runs.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    rows, cols : array_like of int
        Grid indices of the source cells (one release each).
    scenario : Scenario, optional
        Pelagic days, tides and currents of every release (default preset).
    geometry : EdgeGeometry, optional
        Pre-built edges of *env*, shared by all the releases.

    Returns
    -------
    numpy.ndarray
        (n_sources, ny, nx) drift times, d (0 at the source, NaN beyond ``pelagic_days``).
    """
    scenario = scenario or Scenario()
    validate_environment(env, productivity=scenario.productivity)
    geom = geometry or edge_geometry(env)
    nodes = np.ravel_multi_index((np.asarray(rows, dtype=int), np.asarray(cols, dtype=int)),
                                 geom.shape)
    tau = _earliest_drift(geom, nodes, scenario, min_only=False).reshape(-1, *geom.shape)
    return np.where(np.isfinite(tau), tau, np.nan)


def _earliest_drift(geom: EdgeGeometry, nodes: np.ndarray, scenario: Scenario, *,
                    min_only: bool) -> FloatArray:
    """Dijkstra drift times [d] from *nodes*: (n_nodes,) over all (min_only) or one row each."""
    tau = np.full((1 if min_only else nodes.size, geom.n_nodes), np.inf)
    tau[0 if min_only else np.arange(nodes.size), nodes] = 0.0
    if scenario.pelagic_days > 0 and scenario.currents and nodes.size:
        graph = drift_graph(geom, currents=scenario.currents, tides=scenario.tides)
        if graph.nnz:
            tau = dijkstra(graph, indices=nodes, min_only=min_only,
                           limit=scenario.pelagic_days)
    return tau.ravel() if min_only else tau


def drift_reachable(env: xr.Dataset, scenario: Scenario | None = None, *,
                    geometry: EdgeGeometry | None = None) -> xr.Dataset:
    """Habitable cells and the ocean reachable from them by one larval drift (Fig 5.35).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    scenario : Scenario, optional
        Species, pelagic days, tides, currents and productivity mode (default preset).
    geometry : EdgeGeometry, optional
        Pre-built edges of *env* (:func:`~featherstar.dispersal.graph.edge_geometry`).

    Returns
    -------
    xarray.Dataset
        ``habitable`` (bool; any year in the cycling mode) and ``drift_reachable`` (bool:
        ocean cells reached within ``pelagic_days`` of drift from any habitable cell,
        including the habitable cells themselves), on the (y, x) grid of *env*.
    """
    scenario = scenario or Scenario()
    validate_environment(env, productivity=scenario.productivity)
    geom = geometry or edge_geometry(env)
    maps, _ = scenario_energy_maps(env, scenario)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    hab = habitable_cells(maps, ocean[None], feeding_radius=scenario.feeding_radius,
                          cost_of_living=scenario.cost_of_living).any(axis=0)
    reach = np.isfinite(drift_times(env, hab, scenario, geometry=geom).values) | hab
    shape = geom.shape
    out = _empty_like_grid(env)
    out["habitable"] = (("y", "x"), hab, {
        "long_name": "habitable: food covers the cost of living", "grid_mapping": "spatial_ref"})
    out["drift_reachable"] = (("y", "x"), reach.reshape(shape), {
        "long_name": f"reached by {scenario.pelagic_days:g} d of larval drift from a "
                     "habitable cell", "grid_mapping": "spatial_ref"})
    return out


def _empty_like_grid(env: xr.Dataset) -> xr.Dataset:
    coords = {name: env[name] for name in ("x", "y", "lon", "lat") if name in env.variables}
    out = xr.Dataset(coords=coords)
    if "spatial_ref" in env.variables:
        out = out.assign_coords(spatial_ref=env["spatial_ref"])
    for name in ("x", "y", "lon", "lat"):
        if name in out.coords:
            out[name].attrs = dict(env[name].attrs)
    return out
