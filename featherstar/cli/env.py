"""``featherstar env``: build, idealised worlds, summary, maps and occurrence check of ENV.nc."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, cast

import typer
from typer.models import OptionInfo

from ..errors import InputError
from .common import cli_errors, console, emit_json

if TYPE_CHECKING:
    import xarray as xr

    from .._typing import Productivity

NETCDF = (".nc", ".nc4", ".netcdf")

app = typer.Typer(help="Southern Ocean environment (ENV.nc): build, inspect, synthetic worlds.",
                  no_args_is_help=True)


def _parse_current(text: str) -> tuple[float, float]:
    parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
    try:
        if len(parts) != 2:
            raise ValueError
        return float(parts[0]), float(parts[1])
    except ValueError:
        raise InputError(f"expected two numbers U,V, got {text!r}", source="--current",
                         fix="pass e.g. --current 0.05,-0.02 (m s-1 along grid x, y)") from None


@app.command("synthetic")
@cli_errors
def synthetic(
    out: Annotated[Path, typer.Option("--out", help="Output NetCDF file (ENV.nc).")],
    resolution: Annotated[float, typer.Option("--resolution", help="Cell size, m.")] = 25_000.0,
    half_width: Annotated[float, typer.Option(
        "--half-width", help="Distance from the pole to the outer cell edges, m.")] = 500_000.0,
    depth: Annotated[float, typer.Option(
        "--depth", help="Flat seabed depth, m (positive down).")] = 500.0,
    npp: Annotated[float, typer.Option("--npp", help="Constant NPP, g_C m-2 d-1.")] = 0.19,
    current: Annotated[str, typer.Option(
        "--current", help="Uniform current U,V along grid x, y, m s-1.")] = "0,0",
    tidal_speed: Annotated[float, typer.Option(
        "--tidal-speed", help="Tidal speed, m s-1.")] = 0.0,
) -> None:
    """Write an idealised world centred on the South Pole (flat seabed, constant NPP)."""
    from ..environment.contract import environment_info, write_environment
    from ..environment.synthetic import synthetic_environment
    from ..io import Outputs

    outs = Outputs()
    outs.file(out, "--out", suffixes=NETCDF)
    with outs:
        ds = synthetic_environment(resolution=resolution, half_width=half_width, depth=depth,
                                   npp=npp, current=_parse_current(current),
                                   tidal_speed=tidal_speed)
        write_environment(ds, out)
    info = environment_info(ds)
    console.print(
        f"wrote {out}: {info['shape'][0]} x {info['shape'][1]} cells of "
        f"{info['resolution']:.1f} m, habitable share {info['habitable_share']:.3f}",
        highlight=False,
    )


@app.command("info")
@cli_errors
def info(
    path: Annotated[Path, typer.Argument(help="ENV.nc file.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Summarise an environment: habitable shares, NPP, current and tidal speeds."""
    from ..environment.contract import environment_info, open_environment

    ds = open_environment(path)
    with ds:
        _check_values(ds, path)
        summary = environment_info(ds, source=path)
    if as_json:
        emit_json(summary)
        return
    for key, value in summary.items():
        if key == "field_provenance":
            for field, text in value.items():
                console.print(f"{'provenance ' + field:>28}: {text}", highlight=False)
            continue
        if key == "variables":
            value = ", ".join(value)
        elif isinstance(value, float):
            value = f"{value:.6g}"
        console.print(f"{key:>28}: {value}", highlight=False)


def _check_values(ds: xr.Dataset, path: Path) -> None:
    """The value checks of ``disperse`` (finite, physically possible) on any ENV.nc read."""
    from ..environment.contract import require_variables, validate_values

    require_variables(ds, ["ocean"], source=path)
    validate_values(ds, path)


# --------------------------------------------------------------------------------------------
# env build
# --------------------------------------------------------------------------------------------
def _field_option(field: str, examples: str) -> OptionInfo:
    from ..environment.sources import PARAMETRIC_FIELDS

    observed = field in PARAMETRIC_FIELDS
    default = "default (offline, observed), parametric (the project's climatology)" \
        if observed else "default (offline)"
    return typer.Option(f"--{field}", help=f"Source of the {field}: {default} or real "
                        f"({examples}); overrides --source and --config.")


@app.command("build")
@cli_errors
def build(
    out: Annotated[Path, typer.Option("--out", help="Output NetCDF file (ENV.nc).")],
    source: Annotated[str, typer.Option(
        "--source", help="Every field from demo (ferret-datasets climatologies + parametric "
        "fields) or real (the thesis datasets in --data-dir); mixed: demo with the per-field "
        "choices below.")] = "demo",
    config: Annotated[Path | None, typer.Option(
        "--config", help="TOML build configuration: grid, years, [sources] per field, data_dir / "
        "ferret_dir, [physics], [habitability], [execution] (featherstar.environment.config)"
        "; the options given here override it.")] = None,
    bathymetry: Annotated[str | None, _field_option("bathymetry", "ibcso, gebco")] = None,
    chlorophyll: Annotated[str | None, _field_option("chlorophyll", "modis")] = None,
    clouds: Annotated[str | None, _field_option("clouds", "ncep")] = None,
    ice: Annotated[str | None, _field_option("ice", "giomas")] = None,
    currents: Annotated[str | None, typer.Option(
        "--currents", help="Source of the currents: default (offline) or real (oscar); "
        "parametric or pop: as --shelf-currents (the old meaning)."
    )] = None,
    tides: Annotated[str | None, _field_option("tides", "cats2008")] = None,
    shelf_currents: Annotated[str | None, typer.Option(
        "--shelf-currents", help="Default currents of the Antarctic shelf band: parametric "
        "(slope and coastal current overlay) or pop (CCSM POP 5 m mean of Debian's "
        "libncarg-data).")] = None,
    data_dir: Annotated[Path | None, typer.Option(
        "--data-dir", help="The data directory of the real fields (default $FEATHERSTAR_DATA "
        "or the user cache); when every field is default: the ferret-datasets folder.")
    ] = None,
    ferret_dir: Annotated[Path | None, typer.Option(
        "--ferret-dir", help="The ferret-datasets folder of the default fields (default "
        "/usr/share/ferret-vis/data).")] = None,
    years: Annotated[str | None, typer.Option(
        "--years", help="First-last year (default 2003-2018, or the --config file's).")
    ] = None,
    resolution: Annotated[float | None, typer.Option(
        "--resolution", help="Cell size, m (default 8322.29: the thesis's 801 x 801, or "
        "the --config file's).")] = None,
    bottom_currents: Annotated[str | None, typer.Option(
        "--bottom-currents", help="Add the swimmers' bottom layer (bottom_current_x/y): "
        "glorys (CMEMS GLORYS12V1 monthly uo/vo in --data-dir, deepest valid level, mean "
        "of --years; see `featherstar data list`). Default: none (swimmers use the surface "
        "current, as in the thesis).")] = None,
) -> None:
    """Build the environment (ENV.nc) of the dispersal model, each field default or real."""
    import time

    from ..environment.builder import build_environment
    from ..environment.config import BuildConfig
    from ..environment.contract import environment_info, write_environment
    from ..environment.defaults import SHELF_CURRENTS
    from ..io import Outputs

    if currents is not None and currents.strip().lower() in SHELF_CURRENTS:  # the old meaning
        if shelf_currents is not None:
            raise InputError(f"--currents {currents} and --shelf-currents {shelf_currents}",
                             source="--currents", fix="give the shelf band once")
        shelf_currents = currents.strip().lower()
        currents = None
    chosen = {"bathymetry": bathymetry, "chlorophyll": chlorophyll, "clouds": clouds,
              "ice": ice, "currents": currents, "tides": tides}
    for name, value in chosen.items():
        if value is not None:
            _check_choice(name, value)
    cfg = BuildConfig.resolve(source, config, **chosen, years=years, resolution=resolution,
                              shelf_currents=shelf_currents, data_dir=data_dir,
                              ferret_dir=ferret_dir, bottom_currents=bottom_currents)
    cfg.check_memory()
    outs = Outputs({"--data-dir": data_dir, "--ferret-dir": ferret_dir, "--config": config})
    outs.file(out, "--out", suffixes=NETCDF)
    t0 = time.perf_counter()
    with outs:
        env = build_environment(cfg)
        write_environment(env, out)
    summary = environment_info(env)
    sources, (first, last) = cfg.sources, cfg.years
    label = sources.kind if sources.kind != "mixed" else "mixed: " + ", ".join(
        f"{f} {getattr(sources, f)}" for f in sources.real_fields)
    console.print(
        f"wrote {out}: {summary['shape'][0]} x {summary['shape'][1]} cells of "
        f"{summary['resolution']:.1f} m ({label}, years {first}-{last}) in "
        f"{time.perf_counter() - t0:.1f} s; habitable share {summary['habitable_share']:.3f} "
        f"(south of 60 S {summary['habitable_share_south_of_60']:.3f}), mean NPP "
        f"{summary['mean_npp']:.3f} g_C m-2 d-1", highlight=False)
    console.print("bottom layer: " + (env.attrs["provenance_bottom_currents"] if
                  summary["bottom_currents"] else "none (swimmers use the surface current, "
                  "as in the thesis)"), highlight=False)


def _check_choice(field: str, value: str) -> None:
    from ..environment.sources import source_choices

    allowed = source_choices(field)
    if str(value).strip().lower() not in allowed:
        raise InputError(f"unknown source {value!r}", source=f"--{field}",
                         fix=f"use one of {', '.join(allowed)}")


# --------------------------------------------------------------------------------------------
# env plot (Figs 5.20-5.35), offline
# --------------------------------------------------------------------------------------------
@app.command("plot")
@cli_errors
def plot(
    path: Annotated[Path, typer.Argument(help="ENV.nc file.")],
    out: Annotated[Path | None, typer.Option(
        "--out", help="Folder for the maps (default: ENV_maps next to the file).")] = None,
    dpi: Annotated[int, typer.Option("--dpi", help="Image resolution.")] = 110,
) -> None:
    """Write the Fig 5.20-5.35 family of maps (South Polar Stereographic, offline)."""
    from ..environment.contract import open_environment, require_variables
    from ..io import Outputs
    from ..report.environment_maps import plot_environment

    folder = out or path.with_name(path.stem + "_maps")
    outs = Outputs({"PATH": path})
    outs.folder(folder, "--out", defer=True)  # all maps or none: a failure replaces nothing
    ds = open_environment(path)
    with ds, outs:
        require_variables(ds, source=path)
        _check_values(ds, path)
        files = plot_environment(ds.load(), folder, dpi=dpi)
    console.print(f"wrote {len(files)} maps to {folder}", highlight=False)


# --------------------------------------------------------------------------------------------
# env check-occurrences (issue 16 item 4)
# --------------------------------------------------------------------------------------------
@app.command("check-occurrences")
@cli_errors
def check_occurrences(
    path: Annotated[Path, typer.Argument(help="ENV.nc file.")],
    records: Annotated[Path, typer.Option(
        "--records", help="Occurrence table: OBIS CSV, GBIF simple download (TAB) or "
        "lat,lon columns.")],
    absences: Annotated[Path | None, typer.Option(
        "--absences", help="Absence records (same formats): a third AUC background.")] = None,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Folder for occurrences.json and occurrences.png.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the report as JSON.")] = False,
    productivity: Annotated[str, typer.Option(
        "--productivity", help="Seabed-energy map of the habitat: max (best year, the "
        "dispersal default), mean, min or cycle (habitable in any year).")] = "max",
    dpi: Annotated[int, typer.Option("--dpi", help="Image resolution.")] = 150,
) -> None:
    """Check the dispersal habitat against occurrence records: shares, chance rates, AUC."""
    from ..dispersal.habitat_check import check_occurrences as check
    from ..dispersal.habitat_check import summary_lines
    from ..dispersal.scenario import Scenario
    from ..environment.contract import open_environment
    from ..environment.occurrences import read_occurrences
    from ..io import Outputs, write_json_atomic

    outs = Outputs({"PATH": path, "--records": records, "--absences": absences})
    if out is not None:
        outs.folder(out, "--out", defer=True)  # the JSON and the map, or neither
    scenario = Scenario(productivity=cast("Productivity", productivity))  # it checks the mode
    presences = read_occurrences(records)
    missing = None if absences is None else read_occurrences(absences)
    ds = open_environment(path)
    with ds, outs:
        env = ds.load()
        result = check(env, presences, absences=missing, scenario=scenario)
        if out is not None:
            from ..report.occurrence_map import plot_occurrence_map

            write_json_atomic(out / "occurrences.json", result.summary)
            plot_occurrence_map(result, env, out / "occurrences.png", dpi=dpi)
    if as_json:
        emit_json(result.summary)
        return
    for line in summary_lines(result.summary):
        console.print(line, highlight=False)
    if out is not None:
        console.print(f"wrote {out / 'occurrences.json'} and {out / 'occurrences.png'}",
                      highlight=False)


# --------------------------------------------------------------------------------------------
# env perturb (issue 19 item 2)
# --------------------------------------------------------------------------------------------
@app.command("perturb")
@cli_errors
def perturb(
    path: Annotated[Path, typer.Argument(help="ENV.nc built by `featherstar env build`.")],
    out: Annotated[Path, typer.Option("--out", help="Output NetCDF file (the what-if ENV).")],
    ice_edge: Annotated[str | None, typer.Option(
        "--ice-edge", help="Move the sea-ice edge by degrees latitude, positive north (more "
        "ice), e.g. +2deg or -1deg; within +-10.")] = None,
    chlorophyll: Annotated[str | None, typer.Option(
        "--chlorophyll", help="Scale the surface chlorophyll, e.g. x0.8.")] = None,
    current_speed: Annotated[str | None, typer.Option(
        "--current-speed", help="Scale the surface currents, e.g. x1.2.")] = None,
    slope_current: Annotated[str | None, typer.Option(
        "--slope-current", help="on or off: the parametric Antarctic Slope and Coastal "
        "Current (default currents only).")] = None,
    data_dir: Annotated[Path | None, typer.Option(
        "--data-dir", help="Where the real datasets of the original build are now (default: "
        "the folder its build record names).")] = None,
    ferret_dir: Annotated[Path | None, typer.Option(
        "--ferret-dir", help="The ferret-datasets folder (default: the build record's, or "
        "/usr/share/ferret-vis/data).")] = None,
) -> None:
    """Write a what-if environment (ice edge moved, chlorophyll or currents scaled, ...).

    NPP, seabed energy and habitat are recomputed with the build's functions; the tides and
    the bathymetry are reused from PATH.
    """
    import time

    from ..environment.contract import environment_info, open_environment, write_environment
    from ..environment.perturbation import Perturbation
    from ..environment.whatif import perturb_environment
    from ..io import Outputs

    p = Perturbation.from_options(ice_edge, chlorophyll, current_speed, slope_current)
    outs = Outputs({"PATH": path, "--data-dir": data_dir, "--ferret-dir": ferret_dir})
    outs.file(out, "--out", suffixes=NETCDF)
    t0 = time.perf_counter()
    import warnings

    base = open_environment(path)
    with base, outs, warnings.catch_warnings():
        # the std of the land cells (all NaN) in dask's reductions: not a user matter
        warnings.filterwarnings("ignore", "invalid value encountered", RuntimeWarning)
        before = environment_info(base, source=path)
        env = perturb_environment(base.load(), p, source=path,
                                  sources={"data_dir": data_dir, "ferret_dir": ferret_dir})
        write_environment(env, out)
    after = environment_info(env)
    console.print(
        f"wrote {out} ({p.describe()}) in {time.perf_counter() - t0:.1f} s; habitable share "
        f"{before['habitable_share']:.3f} -> {after['habitable_share']:.3f}, mean NPP "
        f"{before['mean_npp']:.3f} -> {after['mean_npp']:.3f} g_C m-2 d-1", highlight=False)
