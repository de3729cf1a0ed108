"""Ensembles of scenarios on dask.distributed (SPEC §9, thesis Sec 5.8).

Scenario files are read by :mod:`.scenario_files`, the comparison table is built by
:mod:`.comparison`.

* :func:`run_ensemble` — one task per scenario on a dask.distributed cluster (a LocalCluster of
  processes by default, or an existing scheduler), the environment and its edge geometry
  scattered once; each result is written atomically to ``out_dir/runs/<name>.nc`` as it
  arrives, with its :func:`~featherstar.dispersal.checkpoint.run_key` in the attributes, and a
  rerun skips every scenario whose file carries the same key (checkpoint and resume);
* in three parts, each usable alone: :func:`plan_ensemble` (checked inputs, years sweeps
  expanded, run keys, the runs already done), :func:`execute_plan` (serial, or on a
  :func:`~featherstar.dispersal.cluster.dask_client`), :func:`write_plan` (the gathered
  ensemble and its files);
* :func:`ensemble_dataset`, :func:`write_ensemble` (in :mod:`.ensemble_files`, the writer)
  — the gathered Dataset with a ``scenario`` dimension.

Results are bit-identical to the serial run: :func:`~featherstar.dispersal.simulate` is pure
and deterministic, and the ensemble is always assembled from the run files as re-read from
disk, whichever way (fresh, resumed, serial, distributed) they were produced. Results travel
back to the client, which writes every file, so a remote cluster needs no shared file system
(only the optional per-scenario ``checkpoint_every_years`` needs the workers to see
``out_dir``).
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TypeAlias

import xarray as xr

from .._typing import PathLike
from ..errors import InputError
from ..io import critical_section, output_lock
from .checkpoint import environment_fingerprint, is_checkpoint_file, run_key
from .ensemble_files import ensemble_dataset, write_ensemble, write_ensemble_files
from .graph import EdgeGeometry
from .outputs import summarise, write_run
from .scenario import Scenario
from .scenario_files import _check_names, run_file_name

if TYPE_CHECKING:
    from distributed import Client
    from rich.progress import Progress

    from .lagrangian.connectivity import Footprints

__all__ = ["EnsemblePlan", "ensemble_dataset", "ensemble_estimate", "execute_plan",
           "plan_ensemble", "run_ensemble", "write_ensemble", "write_plan"]

#: Footprint parameters shared by Lagrangian-drift scenarios: (pelagic days, tides on,
#: feeding area m², cost of living cal d-1).
_FootprintGroup: TypeAlias = tuple[float, bool, float, float]


def _simulate_task(env: xr.Dataset, geometry: EdgeGeometry | None, scenario: Scenario,
                   checkpoint: PathLike | None = None, checkpoint_every_years: float = 10.0,
                   footprints: Footprints | None = None) -> tuple[xr.Dataset, list[str]]:
    """Run one scenario (on a worker); returns (run Dataset, list of warning messages)."""
    from .simulate import simulate

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        run = simulate(env, scenario, geometry=geometry, checkpoint=checkpoint,
                       checkpoint_every_years=checkpoint_every_years,
                       remove_checkpoint=False,  # kept until the run file is written
                       footprints=footprints)
    return run, [str(w.message) for w in caught if issubclass(w.category, UserWarning)]


def _read_run(path: Path, key: str | None = None) -> xr.Dataset | None:
    """A run file loaded into memory (habitable as bool), or None if absent or not *key*."""
    if not path.is_file():
        return None
    try:
        with critical_section(), xr.open_dataset(path) as ds:  # HDF5: not interrupt-safe
            if key is not None and ds.attrs.get("run_key") != key:
                return None
            run = ds.load()
    except Exception:  # noqa: BLE001  (a truncated or foreign file: recompute)
        return None
    run["habitable"] = run["habitable"].astype(bool)
    return run


def _store(run: xr.Dataset, path: Path, key: str, fingerprint: str) -> xr.Dataset:
    run = run.copy()
    run.attrs.update({"run_key": key, "environment_fingerprint": fingerprint})
    write_run(run, path, summary=summarise(run))
    stored = _read_run(path, key)
    if stored is None:  # written but not readable as this run: never hand on a missing result
        raise OSError(f"{path}: the run file just written cannot be read back")
    return stored


def _progress_bar(enabled: bool,
                  total: int) -> contextlib.AbstractContextManager[Progress | None]:
    if not enabled:
        return contextlib.nullcontext(None)
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    return Progress(TextColumn("scenarios"), BarColumn(), MofNCompleteColumn(),
                    TimeElapsedColumn(), TextColumn("{task.description}", markup=False),
                    console=Console(stderr=True, markup=False), transient=False)


def _footprint_group(s: Scenario) -> _FootprintGroup | None:
    """Footprint parameters a Lagrangian-drift scenario needs (None: no footprints)."""
    if s.drift != "lagrangian" or s.pelagic_days <= 0 or not s.currents:
        return None
    return (s.pelagic_days, s.tides != "off", s.feeding_area, s.cost_of_living)


def _footprints(env: xr.Dataset, env_path: PathLike | None, groups: Iterable[_FootprintGroup],
                fingerprint: str, client: Client | None,
                cache_dir: PathLike | None = None) -> dict[_FootprintGroup, Footprints]:
    """{group: Footprints} from the footprint cache (built on *client* when missing)."""
    from .lagrangian.cache import cached_footprints

    return {g: cached_footprints(env, env_path, pelagic_days=g[0], tides=g[1],
                                 feeding_area=g[2], cost_of_living=g[3],
                                 env_fingerprint=fingerprint, client=client,
                                 cache_dir=cache_dir)
            for g in groups}


def _lock_and_connect(out_dir: Path | None, connect: bool, workers: int | None,
                      scheduler: str | Client | None
                      ) -> tuple[contextlib.ExitStack, Client | None]:
    """Lock *out_dir* (one run per folder) and, if *connect*, connect to the cluster.

    Both are held by the returned stack and both happen before anything is written, so a
    folder in use or an unreachable scheduler fails cleanly. The lock is re-entrant: the CLI,
    which already holds it, is not refused.
    """
    from .cluster import dask_client

    stack = contextlib.ExitStack()
    try:
        if out_dir is not None:
            stack.enter_context(output_lock(out_dir, option="out_dir"))
        client = stack.enter_context(dask_client(workers, scheduler)) if connect else None
    except BaseException:
        stack.close()
        raise
    return stack, client


@dataclass
class EnsemblePlan:
    """What an ensemble will run: the checked inputs, run keys and the runs already done.

    Made by :func:`plan_ensemble`, filled by :func:`execute_plan`, gathered by
    :func:`write_plan`.

    Attributes
    ----------
    env : xarray.Dataset
        The validated environment.
    scenarios : list of Scenario
        The runs, years sweeps expanded.
    fingerprint : str
        The environment's fingerprint.
    keys : list of str
        :func:`~featherstar.dispersal.checkpoint.run_key` of each run.
    paths : list of Path or None
        ``out_dir/runs/<name>.nc`` of each run (None: in memory).
    results : list of xarray.Dataset or None
        The runs done (read back from *paths* when their key matches), None still to run.
    out_dir : Path or None
        The output folder.
    checkpoint_every_years : float or None
        Checkpoint interval inside each run (None: no checkpoints).
    """

    env: xr.Dataset
    scenarios: list[Scenario]
    fingerprint: str
    keys: list[str]
    paths: list[Path | None]
    results: list[xr.Dataset | None]
    out_dir: Path | None = None
    checkpoint_every_years: float | None = None

    @property
    def todo(self) -> list[int]:
        """Indices of the runs still to compute."""
        return [i for i, r in enumerate(self.results) if r is None]

    def checkpoint(self, i: int) -> tuple[str | None, float]:
        """(checkpoint file, years between checkpoints) of run *i*."""
        path = self.paths[i]
        if self.checkpoint_every_years is None or path is None:
            return (None, 10.0)
        return (str(path.with_suffix(".ckpt.npz")), float(self.checkpoint_every_years))


def plan_ensemble(env_path_or_ds: PathLike | xr.Dataset, scenarios: Iterable[Scenario], *,
                  out_dir: PathLike | None = None,
                  checkpoint_every_years: float | None = None) -> EnsemblePlan:
    """Check the inputs, expand years sweeps, key every run and pick up the runs done.

    Parameters
    ----------
    env_path_or_ds, scenarios, out_dir, checkpoint_every_years
        As :func:`run_ensemble`.

    Returns
    -------
    EnsemblePlan
    """
    env, scenario_list = _checked_inputs(env_path_or_ds, list(scenarios))
    fingerprint = environment_fingerprint(env)
    keys = [run_key(s, fingerprint) for s in scenario_list]
    if out_dir is None:
        if checkpoint_every_years is not None:
            raise InputError("checkpoints need an output folder", variable="out_dir",
                             fix="give out_dir, or leave checkpoint_every_years unset")
        paths: list[Path | None] = [None] * len(scenario_list)
        results: list[xr.Dataset | None] = [None] * len(scenario_list)
    else:
        out_dir = Path(out_dir)
        files = [out_dir / "runs" / run_file_name(s) for s in scenario_list]
        paths, results = list(files), [_read_run(p, k) for p, k in zip(files, keys,
                                                                        strict=True)]
    return EnsemblePlan(env, scenario_list, fingerprint, keys, paths, results,
                        None if out_dir is None else Path(out_dir), checkpoint_every_years)


def execute_plan(plan: EnsemblePlan, *, client: Client | None = None, progress: bool = True,
                 footprint_cache: PathLike | None = None,
                 cache_dir: PathLike | None = None) -> list[str]:
    """Compute the runs *plan* still lacks: in this process, or on *client*'s cluster.

    Each result is stored (``runs/<name>.nc``, atomically, with its run key) as it arrives
    and its checkpoint removed; the footprints are built once per parameter group.

    Parameters
    ----------
    plan : EnsemblePlan
        From :func:`plan_ensemble`; its ``results`` are filled in.
    client : distributed.Client, optional
        Run on its cluster (None: one after the other in this process).
    progress, footprint_cache, cache_dir
        As :func:`run_ensemble`.

    Returns
    -------
    list of str
        The runs' distinct warning messages, each prefixed with its scenario name.
    """
    from .graph import edge_geometry

    scenarios, todo = plan.scenarios, plan.todo
    messages: dict[str, None] = {}
    with _progress_bar(progress, len(scenarios)) as bar:
        if plan.out_dir is not None:
            (plan.out_dir / "runs").mkdir(parents=True, exist_ok=True)
        task = None if bar is None else bar.add_task("", total=len(scenarios),
                                                     completed=len(scenarios) - len(todo))

        def done(i: int, run: xr.Dataset, warns: list[str]) -> None:
            path = plan.paths[i]
            plan.results[i] = run if path is None else _store(run, path, plan.keys[i],
                                                              plan.fingerprint)
            ckpt_file = plan.checkpoint(i)[0]
            if ckpt_file is not None and is_checkpoint_file(ckpt_file):
                Path(ckpt_file).unlink(missing_ok=True)  # the result is safely on disk now
            messages.update(dict.fromkeys(f"{scenarios[i].name}: {w}" for w in warns))
            if bar is not None and task is not None:
                bar.update(task, advance=1, description=scenarios[i].name)

        if not todo:
            return list(messages)
        env = plan.env
        geometry = edge_geometry(env)  # the expensive geodesic part, once
        groups = sorted({g for i in todo if (g := _footprint_group(scenarios[i])) is not None})
        fps = _footprints(env, footprint_cache, groups, plan.fingerprint, client, cache_dir)
        if client is None:
            for i in todo:
                group = _footprint_group(scenarios[i])
                done(i, *_simulate_task(env, geometry, scenarios[i], *plan.checkpoint(i),
                                        None if group is None else fps.get(group)))
        else:
            _run_on_cluster(client, env, geometry, fps, [
                (i, scenarios[i], plan.checkpoint(i),
                 f"featherstar-scenario-{plan.keys[i][:16]}-{i}") for i in todo], done)
    return list(messages)


def write_plan(plan: EnsemblePlan, *, write_outputs: bool = True) -> xr.Dataset:
    """Gather a computed plan into the ensemble Dataset and write its files.

    Parameters
    ----------
    plan : EnsemblePlan
        After :func:`execute_plan` (every run done).
    write_outputs : bool, optional
        Write ``ensemble.nc``, ``comparison.csv``/``.md`` (and the years table) into the
        plan's output folder, each atomically.

    Returns
    -------
    xarray.Dataset
        :func:`ensemble_dataset` of the runs.
    """
    runs = [r for r in plan.results if r is not None]
    if len(runs) < len(plan.results):
        raise InputError(f"{len(plan.todo)} runs not computed yet", variable="plan",
                         fix="run execute_plan first")
    ensemble = ensemble_dataset(runs, plan.scenarios)
    ensemble.attrs["environment_fingerprint"] = plan.fingerprint
    if write_outputs and plan.out_dir is not None:
        write_ensemble_files(ensemble, plan.out_dir, plan.env)
    return ensemble


def run_ensemble(env_path_or_ds: PathLike | xr.Dataset, scenarios: Iterable[Scenario], *,
                 out_dir: PathLike | None = None, workers: int | None = None,
                 scheduler: str | Client | None = None, progress: bool = True,
                 serial: bool = False, checkpoint_every_years: float | None = None,
                 write_outputs: bool = True,
                 footprint_cache: PathLike | None = None,
                 cache_dir: PathLike | None = None) -> xr.Dataset:
    """Run a scenario set on dask.distributed and gather it into one Dataset.

    Parameters
    ----------
    env_path_or_ds : str, path or xarray.Dataset
        Environment (ENV.nc contract); validated once for every productivity mode used.
    scenarios : iterable of Scenario
        The runs (unique names; see :func:`load_scenarios`). A years sweep
        (``env_year = "each"``) is expanded here, once the environment is known, to one run
        per year of it, named ``<name>-env_year=<year>``
        (:func:`~featherstar.dispersal.scenario_files.expand_env_years`).
    out_dir : str or path, optional
        Output folder: ``runs/<name>.nc`` per scenario (written atomically as each result
        arrives; reused on a rerun when its ``run_key`` matches), and with *write_outputs*
        ``ensemble.nc``, ``comparison.csv``, ``comparison.md`` (and ``years.csv``/``.json``/
        ``.md`` when some run used one year's map: :mod:`.years`). None: work in memory,
        write nothing (no resume).
    workers : int, optional
        Worker processes of the LocalCluster (2), one thread each.
    scheduler : str or distributed.Client, optional
        Address of an existing scheduler (``tcp://host:8786``) or a Client to use instead of
        a new LocalCluster.
    progress : bool, optional
        Show a progress bar (rich, on stderr) as results arrive.
    serial : bool, optional
        Run in this process, one scenario after the other (debugging; same results).
    checkpoint_every_years : float, optional
        Also checkpoint every scenario inside its run (``runs/<name>.ckpt.npz``, every that
        many simulated years), for very long runs; the workers must see *out_dir*.
    write_outputs : bool, optional
        Write the ensemble and comparison files (the run files are always written).
    footprint_cache : str or path, optional
        The ENV.nc file of the environment: given (default: the environment path when one is
        given, else no cache), the Lagrangian footprints of ``drift="lagrangian"`` scenarios
        are cached (:mod:`featherstar.dispersal.lagrangian.cache`, keyed by the environment's
        fingerprint). They are built once per (pelagic days, tides, species) on the same
        cluster, in parallel blocks, and scattered once to the workers.
    cache_dir : str or path, optional
        Folder of the footprint cache (default: ``$FEATHERSTAR_CACHE_DIR`` or the user cache
        folder); given, the cache is used even for an in-memory environment.

    Returns
    -------
    xarray.Dataset
        :func:`ensemble_dataset` of the runs, in the order of *scenarios* (years sweeps
        expanded in place).

    Raises
    ------
    InputError
        Bad environment, duplicate names, or a failing scenario (the runs finished before it
        are kept, so a rerun resumes).

    Warns
    -----
    UserWarning
        The runs' warnings (origin snapping, ignored checkpoints), each message once.
    """
    plan = plan_ensemble(env_path_or_ds, scenarios, out_dir=out_dir,
                         checkpoint_every_years=checkpoint_every_years)
    if footprint_cache is None and not isinstance(env_path_or_ds, xr.Dataset):
        footprint_cache = env_path_or_ds
    stack, client = _lock_and_connect(plan.out_dir, bool(plan.todo) and not serial, workers,
                                      scheduler)
    with stack:
        messages = execute_plan(plan, client=client, progress=progress,
                                footprint_cache=footprint_cache, cache_dir=cache_dir)
    for message in messages:
        warnings.warn(message, UserWarning, stacklevel=2)
    return write_plan(plan, write_outputs=write_outputs)


#: Seconds per habitable-or-not grid cell of one run (grid drift, measured on 41 x 41 and
#: 801 x 801 worlds) and of one footprint build (Lagrangian drift), on one core.
RUN_SECONDS_PER_CELL = 5e-5
FOOTPRINT_SECONDS_PER_CELL = 6e-5


def ensemble_estimate(env: xr.Dataset, scenarios: list[Scenario],
                      workers: int = 1) -> dict[str, float]:
    """Rough cost of running *scenarios* on *env*: runs, seconds and peak memory (bytes).

    Every run keeps its maps (8-byte arrival time, mechanism, habitable) until the ensemble
    is written, twice over while it is assembled; each run works on the environment and an
    event list of about 400 bytes per simulated year. Time: the per-cell rates above, shared
    by *workers*, plus one footprint build per Lagrangian parameter group. A years sweep
    (``env_year = "each"``) counts one run per year of *env*.
    """
    from .scenario import EACH_YEAR
    from .scenario_files import expand_env_years

    if any(s.env_year == EACH_YEAR for s in scenarios):
        from ..environment.contract import environment_years

        scenarios = expand_env_years(scenarios, environment_years(env))
    cells = int(env.sizes.get("y", 1)) * int(env.sizes.get("x", 1))
    groups = {g for s in scenarios if (g := _footprint_group(s)) is not None}
    seconds = (len(scenarios) * cells * RUN_SECONDS_PER_CELL
               + len(groups) * cells * FOOTPRINT_SECONDS_PER_CELL) / max(int(workers), 1)
    env_bytes = float(env.nbytes)
    memory = (3 * len(scenarios) * cells * 10.0 + env_bytes * (1 + max(int(workers), 1))
              + max((s.years for s in scenarios), default=0) * 400.0 * max(int(workers), 1))
    return {"runs": len(scenarios), "cells": cells, "seconds": seconds, "memory": memory}


def _checked_inputs(env_path_or_ds: PathLike | xr.Dataset,
                    scenarios: list[Scenario]) -> tuple[xr.Dataset, list[Scenario]]:
    """The validated environment, and the scenarios with their years sweeps expanded.

    A years sweep (``env_year = "each"``) becomes one run per year of that environment.
    """
    from ..environment.contract import (
        check_swim_layer,
        environment_years,
        load_environment,
        validate_environment,
    )
    from .scenario import EACH_YEAR
    from .scenario_files import expand_env_years

    if not scenarios:
        raise InputError("no scenario to run", variable="scenarios")
    for s in scenarios:
        if not isinstance(s, Scenario):
            raise InputError(f"expected Scenario objects, got {type(s).__name__}",
                             variable="scenarios")
        s.check_memory()  # before any work; a Scenario itself is only parameters
    _check_names(scenarios)
    modes = sorted({s.productivity for s in scenarios})
    source: PathLike | None = None
    if isinstance(env_path_or_ds, xr.Dataset):
        env = env_path_or_ds
        for mode in modes:
            validate_environment(env, productivity=mode)
    else:
        source = env_path_or_ds
        env = load_environment(source, productivity=modes[0])
        for mode in modes[1:]:
            validate_environment(env, source=source, productivity=mode)
    for layer in sorted({s.swim_layer for s in scenarios}):
        check_swim_layer(env, layer, source)
    if any(s.env_year is not None for s in scenarios):
        scenarios = expand_env_years(scenarios, environment_years(env, source) if any(
            s.env_year == EACH_YEAR for s in scenarios) else [])
        for year in sorted({int(s.env_year) for s in scenarios if s.env_year is not None}):
            environment_years(env, source, env_year=year)
    return env, scenarios


def _run_on_cluster(client: Client, env: xr.Dataset, geometry: EdgeGeometry | None,
                    footprints: dict, tasks: list,
                    done: Callable[[int, xr.Dataset, list[str]], None]) -> None:
    """Scatter the shared inputs once, submit one task per scenario, hand results to *done*.

    *tasks* holds (index, scenario, (checkpoint, every years), dask key); every future and
    scattered input is cancelled at the end, also on an error.
    """
    from distributed import as_completed

    fp_f = {g: client.scatter(fp, broadcast=True) for g, fp in footprints.items()}
    env_f = client.scatter(env, broadcast=True)
    geom_f = client.scatter(geometry, broadcast=True)
    futures = {}
    try:
        for i, scenario, ckpt, key in tasks:
            fut = client.submit(_simulate_task, env_f, geom_f, scenario, *ckpt,
                                fp_f.get(_footprint_group(scenario)), key=key, pure=False)
            futures[fut] = i
        for fut in as_completed(futures):
            done(futures[fut], *fut.result())
            fut.release()
    finally:
        for fut in (*futures, geom_f, env_f, *fp_f.values()):
            fut.cancel()
