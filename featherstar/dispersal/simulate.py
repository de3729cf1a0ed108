"""Earliest colonisation times by swimming and yearly larval drift (SPEC §9, thesis Sec 4.8).

:func:`simulate` is a pure, deterministic function ``(env, scenario) -> xarray.Dataset``:
the same inputs always give the same output, nothing global is read or written, so ensemble
drivers can run it anywhere and cache on ``(env, scenario)``.

Algorithm (exact earliest arrival, replacing the thesis's cell-by-cell loop):

* time t in days from 1 January of year 0 (years of :data:`~featherstar.dispersal.scenario.
  DAYS_PER_YEAR` days); the origins are colonised and mature at t = 0;
* **swimming** is a label-setting (Dijkstra) search on the swimming graph, run in windows
  between events with :func:`scipy.sparse.csgraph.dijkstra`: a virtual node with one edge to
  every pending cell (weight = its tentative time) turns the multi-source, multi-start-time
  search into a single-source one, bounded by ``limit`` = end of the window; cells reached
  before the window end are final, and their out-edges give the tentative times of the next
  window;
* **larval drift** at the spawning date T_k of every year: every cell mature by T_k releases
  larvae that drift along the drift graph for ``pelagic_days``; a habitable cell reached after
  τ days is settled at T_k + τ (its earliest time within the budget). Only cells that became
  mature since the last event need a new drift search: the drift reach R(j) = min τ over all
  sources so far is kept, since every colonised cell spawns every year;
* **maturity delay** D: a cell settled by larvae at t becomes a swimming/spawning source at
  t + D (swimming adults and the origin are mature on arrival);
* **productivity**: one graph for the max/mean/min map; in the ``"cycle"`` mode one graph per
  annual map, switched at every 1 January (an edge takes the time of the year in which it is
  started; animals may also wait and start at the next 1 January, so a link closed in a lean
  year opens when food returns). Colonised cells never die out.

The run stops after ``years`` or as soon as nothing more can change.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from .. import __version__
from .._typing import ArrayLike, BoolArray, FloatArray, PathLike
from ..environment.contract import has_bottom_currents, validate_environment
from ..environment.grid import provenance
from ..errors import InputError
from .checkpoint import environment_fingerprint, load_checkpoint, run_key, save_checkpoint
from .environment import scenario_energy_maps
from .graph import (
    EdgeGeometry,
    drift_graph,
    edge_geometry,
    habitable_cells,
    swim_graph,
    swim_ground_speed,
    swim_layer_note,
    swimming_hours,
)
from .origins import OriginCell, resolve_origins
from .reach import _empty_like_grid, drift_reachable, drift_times
from .scenario import DAYS_PER_YEAR, Scenario

if TYPE_CHECKING:
    from .lagrangian.connectivity import Footprints

__all__ = [
    "MECHANISM_DRIFT",
    "MECHANISM_NEVER",
    "MECHANISM_ORIGIN",
    "MECHANISM_SWIM",
    "OriginCell",
    "drift_reachable",
    "drift_times",
    "resolve_origins",
    "simulate",
]


MECHANISM_NEVER = -1


MECHANISM_ORIGIN = 0


MECHANISM_SWIM = 1


MECHANISM_DRIFT = 2


def _augmented(graph: csr_matrix) -> csr_matrix:
    """*graph* with a virtual node n and an edge n→j to every node (weights set per window)."""
    n = graph.shape[0]
    idx_t = graph.indptr.dtype
    indptr = np.concatenate([graph.indptr, np.asarray([graph.nnz + n], dtype=idx_t)])
    indices = np.concatenate([graph.indices, np.arange(n, dtype=idx_t)])
    data = np.concatenate([graph.data, np.full(n, np.inf)])
    return csr_matrix((data, indices, indptr), shape=(n + 1, n + 1))


def _out_edges(graph: csr_matrix,
               nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray, FloatArray]:
    """(sources repeated, targets, weights) of the out-edges of *nodes* (vectorised)."""
    starts = graph.indptr[nodes].astype(np.int64)
    counts = graph.indptr[nodes + 1].astype(np.int64) - starts
    total = int(counts.sum())
    if total == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, np.zeros(0)
    first = np.cumsum(counts) - counts
    pos = np.repeat(starts - first, counts) + np.arange(total)
    return np.repeat(nodes, counts), graph.indices[pos], graph.data[pos]


@dataclasses.dataclass
class _State:
    """Mutable working arrays of one run (local to :func:`_run`)."""

    tent: np.ndarray        # tentative source (mature) time of pending cells, d
    kind: np.ndarray        # what gave tent: 0 origin, 1 swim, 2 drift
    final: np.ndarray       # mature time known (≤ current time)
    mature: np.ndarray      # source time s, d
    a_swim: np.ndarray      # arrival by a swimming edge, d
    a_drift: np.ndarray     # larval settlement, d
    reach: np.ndarray       # drift reach R (min drift time from any source so far), d
    used: np.ndarray        # already released larvae into `reach`

    def pending(self, before: float = np.inf) -> BoolArray:
        """Cells not yet final whose tentative time is below *before* (d)."""
        return ~self.final & (self.tent < before)

    def offer(self, nodes: np.ndarray, times: FloatArray, kind: int) -> None:
        """Lower the tentative time of *nodes* to *times* (min-reduction over duplicates)."""
        if nodes.size == 0:
            return
        cand = np.full(self.tent.size, np.inf)
        np.minimum.at(cand, nodes, times)
        better = (cand < self.tent) & ~self.final
        self.tent[better] = cand[better]
        self.kind[better] = kind


def _advance(state: _State, t_end: float, aug: csr_matrix | None) -> bool:
    """Finalise every cell whose source time is < *t_end* (one Dijkstra window).

    *aug* is the swimming graph with its virtual source (:func:`_augmented`), or None.
    """
    pend = state.pending(t_end)
    if not pend.any():
        return False
    if aug is None:
        new = np.flatnonzero(pend)
        state.mature[new] = state.tent[new]
        state.final[new] = True
        swum = new[state.kind[new] == MECHANISM_SWIM]   # edges started in an earlier year
        state.a_swim[swum] = state.mature[swum]
        return True
    n = state.tent.size
    w = aug.data[aug.nnz - n:]
    w[:] = np.inf
    w[pend] = state.tent[pend] + 1.0  # +1 d offset: no zero-weight edges
    dist, pred = dijkstra(aug, directed=True, indices=n, limit=t_end + 1.0,
                          return_predecessors=True)
    dist = dist[:n] - 1.0
    new = np.flatnonzero(~state.final & (dist < t_end))
    via_edge = pred[new] != n
    state.mature[new] = dist[new]
    state.final[new] = True
    swum = new[via_edge | (state.kind[new] == MECHANISM_SWIM)]
    state.a_swim[swum] = state.mature[swum]
    src, dst, wt = _out_edges(aug, new)   # rows < n: the swimming graph itself
    keep = ~state.final[dst]
    state.offer(dst[keep], state.mature[src[keep]] + wt[keep], MECHANISM_SWIM)
    return True


def _restart_year(state: _State, t: float, aug: csr_matrix | None,
                  edges_src: np.ndarray | None) -> None:
    """Cycling mode, 1 January at *t*: mature cells may start any edge of the new year."""
    if aug is None:
        return
    assert edges_src is not None, "cycling runs build the edge sources with the graphs"
    m = edges_src.size
    dst = aug.indices[:m]
    sel = state.final[edges_src] & ~state.final[dst]
    state.offer(dst[sel], t + aug.data[:m][sel], MECHANISM_SWIM)


def _drift(state: _State, t: float, graph: csr_matrix | Footprints | None, budget: float,
           habitable_at: Callable[[FloatArray, np.ndarray], BoolArray], delay: float) -> None:
    """Yearly larval release at *t* from every mature cell (SPEC §9).

    *graph* is the drift graph (``drift="grid"``) or the Lagrangian
    :class:`~featherstar.dispersal.lagrangian.connectivity.Footprints` (``"lagrangian"``:
    the column-wise minimum of the new sources' first-visit rows).
    """
    new_src = state.final & (state.mature <= t) & ~state.used
    state.used |= new_src
    if graph is None or graph.nnz == 0 or budget <= 0:
        return
    if new_src.any() and hasattr(graph, "first_visit"):
        np.fmin(state.reach, graph.first_visit(np.flatnonzero(new_src)), out=state.reach)
    elif new_src.any():
        tau = dijkstra(graph, directed=True, indices=np.flatnonzero(new_src), min_only=True,
                       limit=budget)
        np.fmin(state.reach, tau, out=state.reach)
    # every colonised cell spawns every year: cells of the reach that are habitable this
    # year settle (matters when habitability changes from year to year)
    cand = np.flatnonzero(~state.final & (state.reach <= budget))
    if cand.size == 0:
        return
    ts = t + state.reach[cand]
    ok = habitable_at(ts, cand) & (ts < state.a_drift[cand])
    cand, ts = cand[ok], ts[ok]
    state.a_drift[cand] = ts
    state.offer(cand, ts + delay, MECHANISM_DRIFT)


def _events(scenario: Scenario, cycling: bool) -> list[tuple[float, bool, bool]]:
    """Sorted (time d, is_spawn, is_new_year) breakpoints of the run."""
    out = []
    for k in range(scenario.years):
        if cycling and k > 0:
            out.append((k * DAYS_PER_YEAR, False, True))
        out.append((k * DAYS_PER_YEAR + scenario.spawning_offset, True, False))
    out.sort(key=lambda e: (e[0], e[2]))  # spawning before the new year at equal times
    return out


def _run(n: int, origins: np.ndarray, swim: list, drift: csr_matrix | Footprints | None,
         habitable: np.ndarray, scenario: Scenario, cycling: bool,
         checkpoint: tuple[PathLike, float, str] | None = None,
         ) -> tuple[FloatArray, np.ndarray, bool, float]:
    """Event loop; returns (arrival d, mechanism, converged, stop year).

    *swim* holds one augmented swimming graph (or None) per productivity map. *checkpoint*
    is None or (path, every d, key): resume from the file when it matches, save the state
    atomically every that many simulated days (:mod:`.checkpoint`).
    """
    inf = np.full(n, np.inf)
    state = _State(tent=inf.copy(), kind=np.full(n, -1, dtype=np.int8),
                   final=np.zeros(n, bool), mature=inf.copy(), a_swim=inf.copy(),
                   a_drift=inf.copy(), reach=inf.copy(), used=np.zeros(n, bool))
    state.tent[origins] = 0.0
    state.kind[origins] = MECHANISM_ORIGIN
    first, t0, quiet_since = 0, 0.0, 0.0
    if checkpoint is not None:
        saved = load_checkpoint(checkpoint[0], checkpoint[2], n)
        if saved is not None:
            state = _State(**saved["state"])
            first, t0, quiet_since = saved["event"], saved["t0"], saved["quiet_since"]
    saved_at = t0
    n_maps = len(swim)
    srcs: list[np.ndarray | None] = [None] * n_maps
    if cycling:  # source node of every swimming edge (rows < n of the augmented graphs)
        srcs = [None if g is None else np.repeat(np.arange(n, dtype=np.int32),
                                                 np.diff(g.indptr[:n + 1])) for g in swim]
    end = scenario.years * DAYS_PER_YEAR

    def year_map(t: float) -> int:
        return int(np.floor(t / DAYS_PER_YEAR)) % n_maps if cycling else 0

    def habitable_at(times: FloatArray, cells: np.ndarray) -> BoolArray:
        return habitable[np.floor(times / DAYS_PER_YEAR).astype(np.int64) % n_maps, cells] \
            if cycling else habitable[0, cells]

    converged, stop = False, end
    for i, (t, spawn, new_year) in enumerate([*_events(scenario, cycling),
                                              (end, False, False)]):
        if i < first:  # resumed: processed before the checkpoint
            continue
        m = year_map(t0)
        changed = _advance(state, t, swim[m])
        if spawn:
            before = np.isfinite(state.a_drift).sum()
            _drift(state, t, drift, scenario.pelagic_days, habitable_at,
                   scenario.maturity_delay)
            changed |= np.isfinite(state.a_drift).sum() > before
        if new_year:
            _restart_year(state, t, swim[year_map(t)], srcs[year_map(t)])
        t0 = t
        if changed:
            quiet_since = t
        idle = not state.pending().any() and not (state.final & ~state.used).any()
        if idle and (not cycling or t - quiet_since >= (n_maps + 1) * DAYS_PER_YEAR):
            converged, stop = True, t
            break
        if checkpoint is not None and t - saved_at >= checkpoint[1]:
            save_checkpoint(checkpoint[0], checkpoint[2], dataclasses.asdict(state),
                            event=i + 1, t0=t0, quiet_since=quiet_since)
            saved_at = t
    else:
        converged = not state.pending().any() and not (state.final & ~state.used).any() \
            and not cycling
    origin_mask = np.zeros(n, bool)
    origin_mask[origins] = True
    arrival = np.fmin(state.a_swim, state.a_drift)
    arrival[origin_mask] = 0.0
    arrival[arrival > end] = np.inf
    mech = np.full(n, MECHANISM_NEVER, dtype=np.int8)
    reached = np.isfinite(arrival)
    mech[reached & (state.a_drift <= state.a_swim)] = MECHANISM_DRIFT
    mech[reached & (state.a_swim < state.a_drift)] = MECHANISM_SWIM
    mech[origin_mask] = MECHANISM_ORIGIN
    return arrival, mech, converged, stop / DAYS_PER_YEAR


@dataclasses.dataclass(frozen=True, eq=False)
class _Graphs:
    habitable: np.ndarray      # (n_maps, n) bool
    swim: list                 # per map: swimming graph with a virtual source, or None
    drift: csr_matrix | None
    map_years: np.ndarray | None
    energy: np.ndarray         # (n,) seabed energy of the first map, cal m-2 d-1


def _graphs(env: xr.Dataset, scenario: Scenario, geom: EdgeGeometry,
            maps: tuple[np.ndarray, np.ndarray | None] | None = None) -> _Graphs:
    energy_maps, map_years = scenario_energy_maps(env, scenario) if maps is None else maps
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    n = ocean.size
    hab = habitable_cells(energy_maps, ocean[None], feeding_radius=scenario.feeding_radius,
                          cost_of_living=scenario.cost_of_living).reshape(len(energy_maps), n)
    swim: list[csr_matrix | None] = [None] * len(energy_maps)
    if scenario.swims:
        g = swim_ground_speed(geom, scenario.swim_speed, currents=scenario.currents,
                              tides=scenario.tides, layer=scenario.swim_layer)
        for k, energy in enumerate(energy_maps):
            hours = swimming_hours(energy, feeding_area=scenario.feeding_area,
                                   cost_of_living=scenario.cost_of_living,
                                   swim_cost=scenario.swim_cost)
            graph = swim_graph(geom, hours, hab[k], g)
            swim[k] = _augmented(graph) if graph.nnz else None
    drift = None  # drift="lagrangian": the footprints, set by simulate
    if scenario.pelagic_days > 0 and scenario.currents and scenario.drift != "lagrangian":
        drift = drift_graph(geom, currents=scenario.currents, tides=scenario.tides)
    return _Graphs(hab, swim, drift, map_years,
                   np.asarray(energy_maps[0], dtype=float).ravel())


def _lagrangian_footprints(env: xr.Dataset, scenario: Scenario, footprints: Footprints | None,
                           origins: ArrayLike) -> Footprints | None:
    """The scenario's footprint matrix: *footprints* checked or built in memory, and completed.

    Completed with the rows of seeded (non-habitable) origins, which the habitable-cell
    matrix lacks; None when the scenario has no drift (no pelagic days or no currents).
    """
    from .lagrangian.connectivity import (
        DEFAULT_PARTICLES,
        Footprints,
        footprint_parameters,
        footprint_targets,
        lagrangian_connectivity,
    )

    if scenario.pelagic_days <= 0 or not scenario.currents:
        return None
    targets = footprint_targets(env, feeding_area=scenario.feeding_area,
                                cost_of_living=scenario.cost_of_living)
    tides = scenario.tides != "off"
    if footprints is None:
        footprints = lagrangian_connectivity(env, targets, pelagic_days=scenario.pelagic_days,
                                             tides=tides, env_fingerprint="")
    elif not isinstance(footprints, Footprints):
        raise InputError(f"expected Footprints, got {type(footprints).__name__}",
                         variable="footprints")
    else:
        p = footprints.params
        want = footprint_parameters(pelagic_days=scenario.pelagic_days,
                                    particles_per_cell=p.get("particles_per_cell",
                                                             DEFAULT_PARTICLES),
                                    dt=p.get("dt_seconds", 3600.0), tides=tides,
                                    targets=targets,
                                    env_fingerprint=p.get("environment_fingerprint", ""))
        bad = [k for k in ("pelagic_days", "tides", "shape", "targets_sha256")
               if p.get(k) != want[k]]
        if bad:
            raise InputError(f"footprints were built for other {', '.join(bad)} than the "
                             f"scenario {scenario.name!r}", variable="footprints",
                             fix="build them with the scenario's pelagic days, tides and "
                                 "species (featherstar.dispersal.lagrangian.cached_footprints)")
    missing = np.setdiff1d(np.asarray(origins, dtype=np.int64), footprints.sources)
    if missing.size:
        footprints = footprints.merged(lagrangian_connectivity(
            env, targets, sources=missing, pelagic_days=scenario.pelagic_days,
            particles_per_cell=footprints.params["particles_per_cell"],
            dt=footprints.params["dt_seconds"], tides=tides,
            env_fingerprint=footprints.params["environment_fingerprint"]))
    return footprints


def simulate(env: xr.Dataset, scenario: Scenario, *,
             geometry: EdgeGeometry | None = None, checkpoint: PathLike | None = None,
             checkpoint_every_years: float = 10.0,
             remove_checkpoint: bool = True,
             footprints: Footprints | None = None) -> xr.Dataset:
    """Earliest colonisation time and mechanism of every cell (SPEC §9; thesis Sec 4.8, 5.8).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract, validated here; see
        :mod:`featherstar.dispersal.environment`).
    scenario : Scenario
        Origins, species, drift, tides, currents, productivity mode, years, maturity delay.
    geometry : EdgeGeometry, optional
        Pre-built edges of *env* (:func:`~featherstar.dispersal.graph.edge_geometry`), to
        share between scenarios on the same environment; built when omitted.
    checkpoint : str or path, optional
        Checkpoint file (``.npz``) of a long run: when it exists and was written for the same
        scenario, environment and origins, the run resumes from it (identical result);
        otherwise it is ignored with a warning. The working arrays and the loop position are
        saved there atomically every ``checkpoint_every_years`` simulated years, and the
        file is removed when the run completes (:mod:`featherstar.dispersal.checkpoint`).
    checkpoint_every_years : float, optional
        Simulated years between checkpoints (10; > 0).
    remove_checkpoint : bool, optional
        Remove the checkpoint when the run completes (True); pass False to keep it until the
        result is safely written (what the CLI and the ensemble do), then remove it.
    footprints : Footprints, optional
        With ``scenario.drift == "lagrangian"``: the footprint matrix of the habitable cells
        (:func:`~featherstar.dispersal.lagrangian.cache.cached_footprints`, built once per
        environment, pelagic days, K and tide setting and shared by every scenario); built
        in memory when omitted. Ignored for the grid drift. No file is read or written here.

    Returns
    -------
    xarray.Dataset
        On the (y, x) grid of *env*: ``arrival_time`` (years since 1 January of year 0, NaN
        where never reached within ``scenario.years``), ``mechanism`` (int8: 0 origin, 1 swim,
        2 drift, −1 never), ``habitable`` (bool; in any year for ``"cycle"``); attributes
        ``scenario`` (JSON), ``origins`` (JSON: requested and snapped positions),
        ``converged`` (1 when nothing more could change), ``stopped_year``,
        ``days_per_year``, ``swim_layer`` (the current the swimmers used) and
        ``swim_layer_note`` (one line, e.g. "swimmers use the surface current (no bottom
        layer in ENV.nc)"), ``provenance``, and ``environment_year`` when the run used one
        year's annual map (``env_year``, ``"leanest"``, ``"richest"``). Deterministic: same
        inputs, same output.

    Raises
    ------
    InputError
        For a run whose event list would not fit in memory
        (:meth:`Scenario.check_memory`, before any work), an environment that does not
        satisfy the contract (missing variable, no annual maps for ``"cycle"``) or without
        habitable cells.

    Warns
    -----
    UserWarning
        When an origin is snapped to another cell (:func:`resolve_origins`).
    """
    if not isinstance(scenario, Scenario):
        raise InputError(f"expected a Scenario, got {type(scenario).__name__}",
                         variable="scenario")
    scenario.check_memory()  # the machine is checked where a run starts
    validate_environment(env, productivity=scenario.productivity,
                         swim_layer=scenario.swim_layer)
    maps = scenario_energy_maps(env, scenario)  # checks env_year before the geometry
    geom = geometry or edge_geometry(env)
    if geom.shape != (env.sizes["y"], env.sizes["x"]):
        raise InputError("geometry was built for another grid", variable="geometry")
    graphs = _graphs(env, scenario, geom, maps)
    origins = resolve_origins(
        env, scenario.origins, graphs.habitable[0].reshape(geom.shape),
        snap_radius=scenario.snap_radius, energy=graphs.energy.reshape(geom.shape),
        threshold=scenario.cost_of_living / scenario.feeding_area)
    cycling = scenario.productivity == "cycle"
    idx = np.unique([o.index for o in origins])
    if scenario.drift == "lagrangian":
        graphs = dataclasses.replace(graphs, drift=_lagrangian_footprints(
            env, scenario, footprints, idx))
    ckpt = None
    if checkpoint is not None:
        if not (np.isfinite(checkpoint_every_years) and checkpoint_every_years > 0):
            raise InputError(f"must be > 0, got {checkpoint_every_years!r}",
                             variable="checkpoint_every_years",
                             fix="give the simulated years between checkpoints, e.g. 10")
        key = run_key(scenario, environment_fingerprint(env)) + f":{geom.shape}:{idx.tolist()}"
        ckpt = (checkpoint, float(checkpoint_every_years) * DAYS_PER_YEAR, key)
    arrival, mech, converged, stopped = _run(geom.n_nodes, idx, graphs.swim, graphs.drift,
                                             graphs.habitable, scenario, cycling, ckpt)
    if ckpt is not None and remove_checkpoint:
        Path(ckpt[0]).unlink(missing_ok=True)
    shape = geom.shape
    years = np.where(np.isfinite(arrival), arrival / DAYS_PER_YEAR, np.nan).reshape(shape)
    prov = provenance(
        f"featherstar.dispersal.simulate (featherstar {__version__})",
        processing="earliest arrival by swimming (Dijkstra) in the "
                   f"{scenario.swim_layer} current and yearly larval drift "
                   f"({scenario.drift} engine, surface current), SPEC §9; "
                   f"scenario {json.dumps(scenario.to_dict())}; environment "
                   f"{env.attrs.get('title', 'ENV.nc')}")
    out = _empty_like_grid(env)
    out["arrival_time"] = (("y", "x"), years, {
        "long_name": "earliest colonisation time since the start (1 January, year 0)",
        "units": "year", "comment": f"1 year = {DAYS_PER_YEAR} d; NaN: never reached",
        "grid_mapping": "spatial_ref", "provenance": prov})
    out["mechanism"] = (("y", "x"), mech.reshape(shape), {
        "long_name": "how the cell was first colonised",
        "flag_values": np.array([-1, 0, 1, 2], dtype=np.int8),
        "flag_meanings": "never origin swim drift", "grid_mapping": "spatial_ref",
        "provenance": prov})
    out["habitable"] = (("y", "x"), graphs.habitable.any(axis=0).reshape(shape), {
        "long_name": "habitable: food covers the cost of living (any year when cycling)",
        "grid_mapping": "spatial_ref", "provenance": prov})
    out.attrs.update({
        "title": f"FeatherStar dispersal run {scenario.name}".strip(),
        "Conventions": "CF-1.8",
        "scenario": json.dumps(scenario.to_dict()),
        "origins": json.dumps([dataclasses.asdict(o) for o in origins]),
        "converged": int(converged),
        "stopped_year": float(stopped),
        "days_per_year": DAYS_PER_YEAR,
        "swim_layer": scenario.swim_layer,
        "swim_layer_note": swim_layer_note(scenario.swim_layer,
                                           has_bottom_currents(env)),
        "references": "thesis Sec 4.8, 5.8; SPEC section 9",
        "provenance": prov,
    })
    if graphs.map_years is not None and not cycling:  # one year's whole annual map
        out.attrs["environment_year"] = int(graphs.map_years[0])
    if graphs.map_years is not None:
        out.attrs["productivity_years"] = json.dumps([int(y) if np.issubdtype(
            np.asarray(y).dtype, np.integer) else str(y) for y in graphs.map_years])
    return out
