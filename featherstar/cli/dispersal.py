"""Dispersal commands: ``disperse``, ``scenarios``, ``connectivity``, ``compare-drift`` (SPEC §9).

``featherstar disperse`` is one dispersal run and ``featherstar scenarios`` runs scenario sets and
sweeps on dask.distributed. Each command parses its options, calls one library entry
(:func:`~featherstar.dispersal.disperse`, :func:`~featherstar.dispersal.run_ensemble`,
:func:`~featherstar.dispersal.connectivity`) and prints its result; ``tests/cli/test_thin.py``
holds them to it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, cast

import typer

from ..errors import InputError
from .common import cli_errors, console, emit_json, err_console, relay_warnings

if TYPE_CHECKING:
    import xarray as xr
    from rich.progress import Progress

    from .._typing import LagrangianEngine, PathLike, Tides
    from ..dispersal import Scenario


def _scenario(origins: Sequence[str], pelagic_days: float, no_swim: bool, tides: str,
              years: int, productivity: str, maturity_delay: float, no_currents: bool,
              snap_radius: float, species: PathLike | None = None,
              drift: str = "lagrangian", env_year: int | None = None,
              swim_layer: str = "surface") -> Scenario:
    from ..dispersal import Scenario

    return Scenario.from_species(
        species,
        origins=tuple(origins), pelagic_days=pelagic_days, swim=not no_swim, tides=tides,
        years=years, productivity=productivity, maturity_delay=maturity_delay,
        currents=not no_currents, snap_radius=snap_radius, drift=drift, env_year=env_year,
        swim_layer=swim_layer, name="disperse " + "+".join(origins),
    )


#: How the library entries' messages name their parameters: by these options.
LABELS = {"env": "--env", "out": "--out", "geotiff": "--geotiff", "figures": "--map",
          "checkpoint": "--checkpoint", "regions": "--regions", "env_years": "--env-years"}

CacheDir = Annotated[Path | None, typer.Option(
    "--cache-dir", help="Folder of the footprint cache (default $FEATHERSTAR_CACHE_DIR or the "
    "user cache folder, ~/.cache/featherstar); a folder that cannot be written keeps the "
    "footprints in memory.")]


def footprint_progress() -> tuple[Progress, Callable[[int, int], None]]:
    """(context manager, callback) of a rich progress bar on stderr for footprint builds."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    bar = Progress(TextColumn("footprints"), BarColumn(), MofNCompleteColumn(),
                   TextColumn("cells"), TimeElapsedColumn(), console=err_console,
                   transient=True)
    state = {}

    def update(done: int, total: int) -> None:
        if "task" not in state:
            state["task"] = bar.add_task("", total=total)
        bar.update(state["task"], completed=done)

    return bar, update


def _check_workers(workers: int | None) -> None:
    if workers is not None:
        from ..validation import check_number

        check_number(workers, "--workers", low=1, high=1024, integer=True)


@cli_errors
def disperse(
    env: Annotated[Path, typer.Option("--env", help="Environment file (ENV.nc).")],
    out: Annotated[Path, typer.Option("--out", help="Output NetCDF (RUN.nc).")],
    origin: Annotated[list[str], typer.Option(
        "--origin", help="AP, AS, KP, RS, WS or LAT,LON in degrees; repeat for several.")],
    pelagic_days: Annotated[float, typer.Option(
        "--pelagic-days", help="Larval drift per year, d.")] = 75.0,
    no_swim: Annotated[bool, typer.Option(
        "--no-swim", help="Drift only (no adult swimming).")] = False,
    tides: Annotated[str, typer.Option(
        "--tides", help="zigzag (tidal excursion widens every edge, SPEC §9), slack "
        "(swimmers also ride the along-edge tide) or off.")] = "zigzag",
    years: Annotated[int, typer.Option("--years", help="Simulated years.")] = 1000,
    productivity: Annotated[str, typer.Option(
        "--productivity", help="max, mean, min, cycle (annual maps in order), leanest or "
        "richest (the whole map of the year of lowest / highest habitable share south of "
        "60°S).")] = "max",
    env_year: Annotated[int | None, typer.Option(
        "--env-year", help="Run on this one year's annual map of the environment, e.g. "
        "2014 (instead of the --productivity map).")] = None,
    maturity_delay: Annotated[float, typer.Option(
        "--maturity-delay", help="Days before settled larvae swim or spawn.")] = 0.0,
    no_currents: Annotated[bool, typer.Option(
        "--no-currents", help="Still water (no currents, no passive drift).")] = False,
    species: Annotated[Path | None, typer.Option(
        "--species", help="Species TOML (preset by default): swimming speed and energy at "
        "the MRV ([performance], e.g. from `featherstar mrv --write-performance`), costs "
        "of living and feeding radius.")] = None,
    snap_radius: Annotated[float, typer.Option(
        "--snap-radius", help="Largest distance an origin moves to a habitable cell, km; "
        "beyond it the origin cell itself is seeded.")] = 50.0,
    drift: Annotated[str, typer.Option(
        "--drift", help="Larval drift engine: lagrangian (particle-tracking footprints, "
        "cached in --cache-dir) or grid (the thesis's edge rule).")] = "lagrangian",
    cache_dir: CacheDir = None,
    swim_layer: Annotated[str, typer.Option(
        "--swim-layer", help="Current the swimming adults meet: surface (the thesis) or "
        "bottom (bottom_current_x/y of ENV.nc); larvae always drift at the surface.")
    ] = "surface",
    geotiff: Annotated[bool, typer.Option(
        "--geotiff", help="Also write <out>_arrival_time.tif and <out>_mechanism.tif.")
    ] = False,
    map_png: Annotated[Path | None, typer.Option(
        "--map", help="Also draw the arrival map (PNG, Fig 5.36 style).")] = None,
    checkpoint: Annotated[Path | None, typer.Option(
        "--checkpoint", help="Checkpoint file (.npz) of a long run: resumed from when it "
        "matches, removed when the run completes.")] = None,
    checkpoint_every: Annotated[float, typer.Option(
        "--checkpoint-every", help="Simulated years between checkpoints.")] = 10.0,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")
                       ] = False,
) -> None:
    """Colonisation from an origin by swimming and yearly larval drift (SPEC §9).

    Defaults: the P. kerguelensis preset of Tab 5.9 (swim 0.029 m s-1 at 12.3 cal h-1, 2.7 + 0.8 cal d-1, feeding radius 0.142 m, 75 pelagic days, currents and tides on, max-productivity year).
    """  # noqa: E501  (one line: typer keeps docstring line breaks in --help)
    from ..dispersal import disperse as run_disperse

    scenario = _scenario(origin, pelagic_days, no_swim, tides, years, productivity,
                         maturity_delay, no_currents, snap_radius, species, drift, env_year,
                         swim_layer)
    figures = {}
    if map_png is not None:
        from ..report.dispersal_maps import plot_arrival_map

        figures[map_png] = plot_arrival_map
    bar, update = footprint_progress()
    with relay_warnings(), bar:
        result = run_disperse(env, scenario, cache_dir=cache_dir, out=out, geotiff=geotiff,
                              figures=figures, checkpoint=checkpoint,
                              checkpoint_every_years=checkpoint_every, progress=update,
                              inputs={"--species": species}, labels=LABELS)
    summary, written = result.summary, result.written
    if as_json:
        emit_json(summary)
        return
    fmt = lambda v: "never" if v is None else f"{v:.4g} years"  # noqa: E731
    for o in summary["origins"]:
        how = ("seeded in its own cell" if o.get("seeded") else
               "snapped to" if o["snapped"] else "in")
        console.print(f"origin {o['label']}: {how} cell ({o['row']}, {o['col']}) at "
                      f"{o['cell_lat']:.3f}°, {o['cell_lon']:.3f}°, "
                      f"{o['distance'] / 1000:.1f} km from the position given")
    console.print(
        f"wrote {', '.join(str(p) for p in written)}: colonised share "
        f"{summary['colonised_share']:.3f} of {summary['n_habitable']} habitable cells; "
        f"50 % after {fmt(summary['years_to_50'])}, all after "
        f"{fmt(summary['years_to_all'])}, ring closed {fmt(summary['ring_closed_years'])}",
        highlight=False)
    if summary.get("swim_layer_note"):
        console.print(summary["swim_layer_note"], highlight=False)


@cli_errors
def scenarios(
    config: Annotated[Path, typer.Argument(
        help="Scenario file (TOML); e.g. a copy of featherstar/data/thesis_scenarios.toml.")],
    env: Annotated[Path, typer.Option("--env", help="Environment file (ENV.nc).")],
    out: Annotated[Path, typer.Option(
        "--out", help="Output folder (ensemble.nc, comparison.csv/.md, panel.png, runs/).")],
    workers: Annotated[int | None, typer.Option(
        "--workers", help="Worker processes of the LocalCluster (default 2).")
    ] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Address of an existing dask scheduler, e.g. tcp://host:8786.")
    ] = None,
    serial: Annotated[bool, typer.Option(
        "--serial", help="Run in this process, one after the other (debugging).")] = False,
    checkpoint_every: Annotated[float | None, typer.Option(
        "--checkpoint-every", help="Also checkpoint inside each run every N simulated "
        "years (workers must see --out).")] = None,
    no_panel: Annotated[bool, typer.Option(
        "--no-panel", help="Do not draw panel.png.")] = False,
    cache_dir: CacheDir = None,
    no_progress: Annotated[bool, typer.Option(
        "--no-progress", help="No progress bar.")] = False,
    yes: Annotated[bool, typer.Option(
        "--yes", help="Run even when the estimate is over the bound (more than "
        "1000 runs or 2 hours).")] = False,
    as_json: Annotated[bool, typer.Option(
        "--json", help="Print the per-scenario summaries as JSON.")] = False,
) -> None:
    """Run a scenario set or sweep on dask.distributed and compare the runs (SPEC §9).

    Reruns of the same command skip every scenario whose result in OUT/runs/ was computed from the same scenario and environment (resume after a kill).
    """  # noqa: E501  (one line: typer keeps docstring line breaks in --help)
    from ..dispersal import comparison_table, load_scenarios, run_ensemble

    _check_workers(workers)
    if serial and scheduler:
        raise InputError("--serial and --scheduler exclude each other", source="--serial")
    if checkpoint_every is not None and not checkpoint_every > 0:
        raise InputError(f"must be > 0, got {checkpoint_every:g}",
                         source="--checkpoint-every")
    from ..dispersal.years import YEARS_FILES
    from ..environment import load_environment
    from ..io import Outputs

    scenario_list = load_scenarios(config)
    outs = Outputs({"CONFIG": config, "--env": env})
    outs.folder(out, "--out")
    written = [out / "ensemble.nc", out / "comparison.csv", out / "comparison.md"]
    if any(s.env_year is not None or s.productivity in ("leanest", "richest")
           for s in scenario_list):  # runs on one year's map: the years table
        written += [out / name for name in YEARS_FILES]
    if not no_panel:
        written.append(out / "panel.png")
    for path in written:
        outs.file(path, "--out")
    with outs:
        modes = sorted({s.productivity for s in scenario_list})
        ds = load_environment(env, productivity=modes[0])
        _check_estimate(ds, scenario_list, 1 if serial else (workers or 2), yes, config,
                        quiet=no_progress or as_json)
        with relay_warnings():
            ensemble = run_ensemble(ds, scenario_list, out_dir=out, workers=workers,
                                    scheduler=scheduler, serial=serial,
                                    progress=not no_progress and not as_json,
                                    checkpoint_every_years=checkpoint_every,
                                    footprint_cache=env, cache_dir=cache_dir)
        if not no_panel:
            from ..report.dispersal_maps import plot_scenario_panel

            plot_scenario_panel(ensemble, ds, out / "panel.png", title=config.stem)
    table = comparison_table(ensemble)
    if as_json:
        emit_json({
            "outputs": [str(p) for p in written],
            "runs": str(out / "runs"),
            "scenarios": table.replace({float("nan"): None}).to_dict(orient="records"),
        })
        return
    console.print(f"wrote {', '.join(str(p) for p in written)} and "
                  f"{ensemble.sizes['scenario']} run(s) in {out / 'runs'}", highlight=False)
    fmt = lambda v: "never" if v != v else f"{v:.4g} years"  # noqa: E731  (NaN: never)
    for row in table.itertuples(index=False):
        console.print(f"  {row.scenario}: colonised share {row.colonised_share:.3f}, "
                      f"50 % after {fmt(row.years_to_50)}, all after "
                      f"{fmt(row.years_to_all)}, ring closed {fmt(row.ring_closed_years)}",
                      highlight=False)
    for note in table.attrs.get("swim_layer_notes", []):
        console.print(note, highlight=False)


#: Bounds above which ``scenarios`` asks for ``--yes``.
MAX_RUNS, MAX_SECONDS = 1000, 2 * 3600.0


def _check_estimate(ds: xr.Dataset, scenario_list: list, workers: int, yes: bool,
                    config: Path, *, quiet: bool = False) -> None:
    """Print the run count, time and memory estimate; refuse a large sweep without --yes."""
    from ..dispersal.ensemble import ensemble_estimate
    from ..validation import check_memory

    est = ensemble_estimate(ds, scenario_list, workers)
    minutes = est["seconds"] / 60.0
    when = f"about {minutes:.0f} min" if minutes >= 1 else "under a minute"
    mib = est["memory"] / 2**20
    size = f"{mib / 1024:.1f} GiB" if mib >= 1024 else f"{max(mib, 1):.0f} MiB"
    what = (f"{est['runs']} runs on {est['cells']} cells: {when} with {workers} "
            f"worker(s) and {size} of memory (estimate)")
    if not quiet:
        err_console.print(f"scenarios: {what}", highlight=False)
    check_memory(est["memory"], f"{est['runs']} runs", variable="CONFIG", source=config,
                 fix="split the scenario file or shorten the sweep")
    if not yes and (est["runs"] > MAX_RUNS or est["seconds"] > MAX_SECONDS):
        raise InputError(f"{what} is over the bound ({MAX_RUNS} runs or "
                         f"{MAX_SECONDS / 3600:g} hours)", source=config,
                         fix="pass --yes to run it anyway, or shorten the sweep")


@cli_errors
def connectivity_cmd(
    env: Annotated[Path, typer.Option("--env", help="Environment file (ENV.nc).")],
    out: Annotated[Path, typer.Option(
        "--out", help="Output NetCDF (CONN.nc); CONN.png and CONN.json are written "
        "beside it.")],
    pelagic_days: Annotated[float, typer.Option(
        "--pelagic-days", help="Larval drift duration, d (0-365).")] = 75.0,
    particles: Annotated[int, typer.Option(
        "--particles", help="Particles released per habitable cell (K).")] = 4,
    dt: Annotated[float, typer.Option(
        "--dt", help="RK4 time step, s (must divide a day).")] = 3600.0,
    tides: Annotated[str, typer.Option(
        "--tides", help="zigzag or slack: the tidal excursion A/c widens every larval "
        "track (Eq 4.101); off: mean currents only.")] = "zigzag",
    regions: Annotated[Path | None, typer.Option(
        "--regions", help="GeoJSON polygons (EPSG:4326 or EPSG:3031) to aggregate over, "
        "e.g. marine protected areas (default: the five named Antarctic sectors).")
    ] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", help="Build on a dask LocalCluster of this many workers "
        "(default: in this process, all cores).")] = None,
    env_years: Annotated[str | None, typer.Option(
        "--env-years", help="each (or a comma list of years): also the region matrix of "
        "every year on that year's habitat and the share of years in which each region "
        "link exists (CONN.nc, CONN.json).")] = None,
    cache_dir: CacheDir = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the region matrix as "
                                                         "JSON.")] = False,
) -> None:
    """Larval connectivity of every habitable cell by particle tracking: the sparse cell-to-cell matrix and the region matrix with its heat map (docs/decisions.md)."""  # noqa: E501
    from ..dispersal import connectivity

    _check_workers(workers)
    bar, update = footprint_progress()
    with relay_warnings(), bar:
        result = connectivity(env, regions=regions, pelagic_days=pelagic_days,
                              particles=particles, dt=dt, tides=tides,
                              env_years=_env_years(env_years), cache_dir=cache_dir,
                              workers=workers, out=out, progress=update, labels=LABELS)
    if as_json:
        import json

        emit_json(json.loads(result.written[2].read_text()))
        return
    conn, years = result.dataset, result.years
    console.print(f"wrote {', '.join(str(p) for p in result.written)}: "
                  f"{conn.sizes['link']} links from {result.footprints.sources.size} "
                  f"habitable cells, {len(result.regions)} regions (" + ", ".join(
                      f"{n} {c} cells" for n, c in zip(result.regions, result.region_cells,
                                                       strict=True)) + ")", highlight=False)
    if years is not None:
        link = conn["region_link_share_of_years"].values
        always = int((link == 1.0).sum())
        console.print(f"years {years[0]}-{years[-1]} ({len(years)}): {always} region links "
                      f"exist every year, {int(((link > 0) & (link < 1)).sum())} only in some",
                      highlight=False)


def _env_years(text: str | None) -> list[int] | str | None:
    """``--env-years``: ``each`` or a comma list of years (checked against ENV.nc later)."""
    if text is None or text.strip().lower() == "each":
        return text
    try:
        years = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"not a list of years: {text!r}", source="--env-years",
                         fix="give each, or years like 2003,2014") from None
    return years


@cli_errors
def compare_drift_cmd(
    env: Annotated[Path, typer.Option("--env", help="Environment file (ENV.nc).")],
    origin: Annotated[list[str] | None, typer.Option(
        "--origin", help="AP, AS, KP, RS, WS or LAT,LON in degrees; repeat for several "
                         "(default: all five named origins).")] = None,
    pelagic_days: Annotated[float, typer.Option(
        "--pelagic-days", help="Larval drift duration, d.")] = 75.0,
    engine: Annotated[str, typer.Option(
        "--engine", help="parcels (OceanParcels v4) or rk4 (built-in RK4).")] = "parcels",
    dt: Annotated[float, typer.Option("--dt", help="Lagrangian time step, s.")] = 3600.0,
    particles_per_cell: Annotated[int, typer.Option(
        "--particles-per-cell", help="Particles per origin cell (1 or a square).")] = 1,
    tides: Annotated[str, typer.Option(
        "--tides", help="Grid-engine tides: off (same physics) or zigzag.")] = "off",
    as_json: Annotated[bool, typer.Option("--json", help="Print the result as JSON.")
                       ] = False,
) -> None:
    """Grid drift versus a Lagrangian (Parcels) run: Jaccard index of the settlement footprints per origin and wall-clock times."""  # noqa: E501
    from ..dispersal.lagrangian import DEFAULT_ORIGINS, compare_drift
    from ..environment import load_environment

    ds = load_environment(env)
    with relay_warnings():
        result = compare_drift(ds, tuple(origin or DEFAULT_ORIGINS),
                               pelagic_days=pelagic_days,
                               engine=cast("LagrangianEngine", engine), dt=dt,  # it checks
                               particles_per_cell=particles_per_cell,
                               tides=cast("Tides", tides))  # checked by its Scenario
    if as_json:
        emit_json(result)
        return
    for row in result["origins"]:
        console.print(f"  {row['label']}: Jaccard {row['jaccard']:.3f}, within one cell "
                      f"{row['jaccard_1cell']:.3f} (grid "
                      f"{row['grid_cells']}, {engine} {row['lagrangian_cells']}, common "
                      f"{row['common_cells']} cells)", highlight=False)
    console.print(f"grid {result['grid_seconds']:.3g} s, {engine} "
                  f"{result['lagrangian_seconds']:.3g} s: grid {result['speedup']:.3g}× "
                  "faster", highlight=False)


def register(app: typer.Typer) -> None:
    """Add the ``disperse``, ``scenarios``, ``connectivity`` and ``compare-drift`` commands."""
    app.command("disperse")(disperse)
    app.command("scenarios")(scenarios)
    app.command("connectivity")(connectivity_cmd)
    app.command("compare-drift")(compare_drift_cmd)
