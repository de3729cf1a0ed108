"""One library entry per dispersal chain: :func:`disperse` (one run) and :func:`connectivity`.

Each entry owns the whole chain a command runs — inputs, footprints, the science, the output
files (checked first, written atomically, swapped in together at the end) and the clean-up —
and returns a typed result; the command line only parses its options, calls the entry and
prints the result. Messages name the parameters as given in *labels* (the CLI passes its
option names, e.g. ``{"out": "--out"}``; default: the parameter names).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
import xarray as xr

from .._typing import PathLike
from ..errors import InputError
from .outputs import RunSummary
from .scenario import Scenario

if TYPE_CHECKING:
    from distributed import Client

    from .lagrangian.connectivity import Footprints

__all__ = ["ConnectivityResult", "DisperseResult", "connectivity", "disperse"]

NETCDF = (".nc", ".nc4", ".netcdf")
IMAGES = (".png", ".pdf", ".svg", ".jpg", ".jpeg")

#: ``progress(done, total)`` while footprints are built.
Progress = Callable[[int, int], None]
#: ``draw(run, env, path) -> path``: a figure drawn inside the output block (the chains
#: cannot import the report: the caller hands its plotting function).
Figure = Callable[[xr.Dataset, xr.Dataset, Path], Path]


@dataclass(frozen=True)
class DisperseResult:
    """What :func:`disperse` computed and wrote.

    Attributes
    ----------
    run : xarray.Dataset
        The run (:func:`~featherstar.dispersal.simulate`).
    summary : RunSummary
        Its summary (:func:`~featherstar.dispersal.summarise`).
    written : list of Path
        The files written, in order (RUN.nc, GeoTIFFs, figures); empty without *out*.
    env : xarray.Dataset
        The environment the run used (loaded from the path given, if one was).
    """

    run: xr.Dataset
    summary: RunSummary
    written: list[Path] = field(default_factory=list)
    env: xr.Dataset | None = None


def _label(labels: Mapping[str, str] | None, name: str) -> str:
    return (labels or {}).get(name, name)


def _environment(env: PathLike | xr.Dataset, productivity: str = "max"
                 ) -> tuple[xr.Dataset, Path | None]:
    """(validated environment, its file or None)."""
    from ..environment import load_environment

    if isinstance(env, xr.Dataset):
        from ..environment.contract import validate_environment

        validate_environment(env, productivity=productivity)
        return env, None
    return load_environment(env, productivity=productivity), Path(env)


def _run_footprints(ds: xr.Dataset, env_path: Path | None, scenario: Scenario,
                    footprints: Literal["cache", "build"] | Footprints,
                    cache_dir: PathLike | None, progress: Progress | None
                    ) -> Footprints | None:
    """The footprints a Lagrangian-drift run needs (None: the run needs none)."""
    if scenario.drift != "lagrangian" or scenario.pelagic_days <= 0 or not scenario.currents:
        return None
    if not isinstance(footprints, str):
        return footprints
    if footprints not in ("cache", "build"):
        raise InputError(f"unknown footprints {footprints!r}", variable="footprints",
                         fix="give 'cache', 'build' or a Footprints object")
    from .lagrangian import cached_footprints

    use_cache = footprints == "cache"
    return cached_footprints(
        ds, env_path if use_cache else None, pelagic_days=scenario.pelagic_days,
        tides=scenario.tides != "off", feeding_area=scenario.feeding_area,
        cost_of_living=scenario.cost_of_living, progress=progress,
        cache_dir=cache_dir if use_cache else None)


def disperse(env: PathLike | xr.Dataset, scenario: Scenario, *,
             footprints: Literal["cache", "build"] | Footprints = "cache",
             cache_dir: PathLike | None = None, out: PathLike | None = None,
             geotiff: bool = False, figures: Mapping[Path, Figure] | None = None,
             checkpoint: PathLike | None = None, checkpoint_every_years: float = 10.0,
             progress: Progress | None = None,
             inputs: Mapping[str, PathLike | None] | None = None,
             labels: Mapping[str, str] | None = None) -> DisperseResult:
    """One dispersal run from footprints to output files (what ``featherstar disperse`` does).

    Parameters
    ----------
    env : str, path or xarray.Dataset
        Environment (ENV.nc contract), loaded and validated for ``scenario.productivity``.
    scenario : Scenario
        The run's parameters.
    footprints : {"cache", "build"} or Footprints, optional
        Larval footprints of a Lagrangian-drift run: from the footprint cache (built and
        stored when missing; keyed by the environment's fingerprint, used when *env* is a
        file or *cache_dir* is given), built in memory, or given.
    cache_dir : str or path, optional
        Folder of the footprint cache (default ``$FEATHERSTAR_CACHE_DIR`` or the user cache).
    out : str or path, optional
        RUN.nc to write (with the summary in its attributes). None: write nothing.
    geotiff : bool, optional
        Also write ``<out>_arrival_time.tif`` and ``<out>_mechanism.tif``.
    figures : mapping, optional
        ``{Path: draw}`` figures drawn with ``draw(run, env, path)`` inside the same output
        block, e.g. ``{"map.png": featherstar.report.dispersal_maps.plot_arrival_map}``.
    checkpoint : str or path, optional
        Checkpoint (.npz) of a long run: resumed from when it matches, removed once every
        output is in place.
    checkpoint_every_years : float, optional
        Simulated years between checkpoints.
    progress : callable, optional
        ``progress(done, total)`` while footprints are built.
    inputs : mapping, optional
        Further input files ``{label: path}`` no output may replace (e.g. the species file).
    labels : mapping, optional
        How messages name the parameters (``out``, ``env``, ``geotiff``, ``figures``,
        ``checkpoint``), e.g. the CLI's options; default the parameter names.

    Returns
    -------
    DisperseResult
        The run, its summary, the files written and the environment used.

    Raises
    ------
    InputError
        Bad environment or outputs (an output that is an input, a wrong suffix, a
        checkpoint path holding another file).
    """
    from ..io import Outputs
    from .checkpoint import is_checkpoint_file
    from .outputs import summarise, write_geotiff, write_run
    from .simulate import simulate

    env_path = None if isinstance(env, xr.Dataset) else Path(env)
    outs = Outputs({_label(labels, "env"): env_path, **(inputs or {})})
    if out is not None:
        out = outs.file(out, _label(labels, "out"), suffixes=NETCDF)
        if geotiff:
            for name in ("arrival_time", "mechanism"):
                outs.file(Path(f"{out.with_suffix('')}_{name}.tif"), _label(labels, "geotiff"))
    elif geotiff:
        raise InputError("GeoTIFFs need an output file", variable=_label(labels, "geotiff"),
                         fix="give out as well")
    for path in figures or {}:
        outs.file(path, _label(labels, "figures"), suffixes=IMAGES)
    if checkpoint is not None:
        checkpoint = outs.file(checkpoint, _label(labels, "checkpoint"), suffixes=(".npz",),
                               defer=False)
        if not is_checkpoint_file(checkpoint):
            raise InputError(f"{checkpoint} exists and is not a featherstar checkpoint",
                             source=_label(labels, "checkpoint"), fix="choose another "
                             "checkpoint path; the file is left as it is")
    with outs:
        ds, env_path = _environment(env, scenario.productivity)
        fp = _run_footprints(ds, env_path, scenario, footprints, cache_dir, progress)
        run = simulate(ds, scenario, checkpoint=checkpoint,
                       checkpoint_every_years=checkpoint_every_years, remove_checkpoint=False,
                       footprints=fp)
        summary = summarise(run)
        written: list[Path] = []
        if out is not None:
            written.append(write_run(run, out, summary=summary))
            if geotiff:
                written += write_geotiff(run, out)
        for path, draw in (figures or {}).items():
            written.append(Path(draw(run, ds, Path(path))))
    # every output is in place: only now is the checkpoint no longer needed
    if checkpoint is not None and checkpoint.is_file() and is_checkpoint_file(checkpoint):
        checkpoint.unlink()
    return DisperseResult(run=run, summary=summary, written=written, env=ds)


@dataclass(frozen=True)
class ConnectivityResult:
    """What :func:`connectivity` computed and wrote.

    Attributes
    ----------
    dataset : xarray.Dataset
        The connectivity dataset (cell links, region matrix; with *env_years* each year's
        region matrix and the share of years each link exists).
    footprints : Footprints
        The footprints of every habitable cell.
    regions : list of str
        The region names.
    region_cells : list of int
        Habitable cells of each region.
    years : list of int or None
        The environment years of the per-year matrices (None: none asked for).
    written : list of Path
        CONN.nc, CONN.png, CONN.json (empty without *out*).
    """

    dataset: xr.Dataset
    footprints: Footprints
    regions: list[str]
    region_cells: list[int]
    years: list[int] | None = None
    written: list[Path] = field(default_factory=list)


def _env_years(ds: xr.Dataset, env_path: Path | None, years: Sequence[int] | str,
               label: str) -> list[int]:
    """The years asked for: ``"each"`` (every year of *ds*) or a list, each checked."""
    from ..environment.contract import environment_years

    if isinstance(years, str):
        if years.strip().lower() != "each":
            raise InputError(f"not a list of years: {years!r}", source=label,
                             fix="give each, or years like 2003,2014")
        return [int(y) for y in environment_years(ds, env_path)]
    picked = [int(y) for y in years]
    if not picked:
        raise InputError("no year given", source=label, fix="give each, or years like "
                         "2003,2014")
    environment_years(ds, env_path)
    for y in picked:
        environment_years(ds, env_path, env_year=y)
    return picked


def _with_years(conn: xr.Dataset, fp: Footprints, ds: xr.Dataset, species: Scenario,
                years: list[int], masks: np.ndarray) -> xr.Dataset:
    """*conn* with each year's region matrix and the share of years each link exists."""
    from .environment import yearly_habitat
    from .lagrangian.regions import with_years, yearly_region_matrices

    all_years, habitat = yearly_habitat(ds, feeding_area=species.feeding_area,
                                        cost_of_living=species.cost_of_living)
    pick = [int(np.flatnonzero(all_years == y)[0]) for y in years]
    share, _ = yearly_region_matrices(fp, habitat[pick], masks)
    return with_years(conn, years, share)


def _cluster(client: Client | None, workers: int | None
             ) -> contextlib.AbstractContextManager[Client | None]:
    """*client* as it is, a new LocalCluster's client for *workers*, or None (in process)."""
    if client is not None or workers is None:
        return contextlib.nullcontext(client)
    from ..validation import check_number
    from .cluster import dask_client

    check_number(workers, "workers", low=1, high=1024, integer=True)
    return dask_client(workers)


def connectivity(env: PathLike | xr.Dataset, *, regions: PathLike | None = None,
                 pelagic_days: float = 75.0, particles: int = 4, dt: float = 3600.0,
                 tides: str = "zigzag", env_years: Sequence[int] | str | None = None,
                 cache_dir: PathLike | None = None, client: Client | None = None,
                 workers: int | None = None, out: PathLike | None = None,
                 progress: Progress | None = None,
                 labels: Mapping[str, str] | None = None) -> ConnectivityResult:
    """Larval connectivity of every habitable cell (what ``featherstar connectivity`` does).

    Parameters
    ----------
    env : str, path or xarray.Dataset
        Environment (ENV.nc contract).
    regions : str or path, optional
        GeoJSON polygons (EPSG:4326 or EPSG:3031) to aggregate over (default: the five
        named Antarctic sectors).
    pelagic_days, particles, dt : float, int, float, optional
        Larval drift duration (d), particles released per habitable cell, RK4 step (s).
    tides : str, optional
        ``zigzag`` or ``slack`` (the tidal excursion widens every track) or ``off``.
    env_years : "each" or sequence of int, optional
        Also the region matrix of each of these years (on that year's habitat) and the
        share of years in which each region link exists.
    cache_dir : str or path, optional
        Folder of the footprint cache.
    client : distributed.Client, optional
        Build the footprints on its workers (default: in this process).
    workers : int, optional
        Without *client*: build on a new LocalCluster of this many worker processes
        (:func:`~featherstar.dispersal.cluster.dask_client`), started once the inputs and
        outputs are checked and closed at the end.
    out : str or path, optional
        CONN.nc to write; CONN.png and CONN.json are written beside it. None: write nothing.
    progress : callable, optional
        ``progress(done, total)`` while footprints are built.
    labels : mapping, optional
        How messages name the parameters (``env``, ``out``, ``regions``, ``env_years``).

    Returns
    -------
    ConnectivityResult
        The dataset, footprints, regions with their habitable cell counts, years, files.

    Raises
    ------
    InputError
        Bad parameters, environment, regions or years, or an output that is an input.
    """
    from ..io import Outputs
    from .graph import check_tides
    from .lagrangian import cached_footprints
    from .lagrangian.connectivity import check_footprint_parameters, footprint_targets
    from .lagrangian.regions import (
        connectivity_dataset,
        geojson_regions,
        region_cells,
        sector_regions,
        write_connectivity,
    )

    env_file = None if isinstance(env, xr.Dataset) else Path(env)
    outs = Outputs({_label(labels, "env"): env_file, _label(labels, "regions"): regions})
    if out is not None:
        out = outs.file(out, _label(labels, "out"), suffixes=NETCDF)
        for sidecar in (out.with_suffix(".png"), out.with_suffix(".json")):
            outs.file(sidecar, _label(labels, "out"))
    check_footprint_parameters(pelagic_days, particles, dt)
    tide_on = check_tides(tides) != "off"
    with outs:
        ds, env_path = _environment(env)
        years = None if env_years is None else _env_years(ds, env_path, env_years,
                                                          _label(labels, "env_years"))
        names, masks = (sector_regions(ds) if regions is None else
                        geojson_regions(regions, ds))
        species = Scenario.from_species()
        cells = region_cells(names, masks, footprint_targets(
            ds, feeding_area=species.feeding_area, cost_of_living=species.cost_of_living),
            source=regions)
        with _cluster(client, workers) as on:
            fp = cached_footprints(ds, env_path, pelagic_days=pelagic_days,
                                   particles_per_cell=particles, dt=dt, tides=tide_on,
                                   feeding_area=species.feeding_area,
                                   cost_of_living=species.cost_of_living, client=on,
                                   progress=progress, cache_dir=cache_dir)
        conn = connectivity_dataset(fp, ds, names, masks, region_source=str(
            regions) if regions is not None else "named sectors (Zwally et al. 1983)")
        if years is not None:
            conn = _with_years(conn, fp, ds, species, years, masks)
        written = [] if out is None else write_connectivity(conn, out)
    return ConnectivityResult(dataset=conn, footprints=fp, regions=list(names),
                              region_cells=[int(c) for c in cells], years=years,
                              written=list(written))
