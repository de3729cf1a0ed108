"""``featherstar env``: build (demo or real data), idealised worlds, summary and maps of ENV.nc."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ..errors import InputError
from .common import cli_errors, console, emit_json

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


def _open_env(path: Path):
    """Open an ENV.nc file, or raise one clear InputError naming it."""
    import xarray as xr

    if not path.is_file():
        raise InputError("file not found", source=path,
                         fix="build one with `featherstar env build` or `env synthetic`")
    try:
        return xr.open_dataset(path)
    except Exception as exc:  # corrupt or not NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read as NetCDF ({first})", source=path,
                         fix="rebuild the file; partial outputs are never written") from None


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
    from ..environment.synthetic import environment_info, synthetic_environment
    from ..io import Outputs, atomic_path

    outs = Outputs()
    outs.file(out, "--out", suffixes=NETCDF)
    with outs:
        ds = synthetic_environment(resolution=resolution, half_width=half_width, depth=depth,
                                   npp=npp, current=_parse_current(current),
                                   tidal_speed=tidal_speed)
        with atomic_path(out, suffix=".nc") as tmp:
            ds.to_netcdf(tmp)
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

    from ..environment.synthetic import environment_info

    ds = _open_env(path)
    with ds:
        summary = environment_info(ds, source=path)
    if as_json:
        emit_json(summary)
        return
    for key, value in summary.items():
        if key == "variables":
            value = ", ".join(value)
        elif isinstance(value, float):
            value = f"{value:.6g}"
        console.print(f"{key:>28}: {value}", highlight=False)


# --------------------------------------------------------------------------------------------
# env build
# --------------------------------------------------------------------------------------------
#: Extra (non-contract) floating variables stored as float32 to keep ENV.nc small.
_CONTRACT = ("depth", "npp", "seabed_energy", "seabed_energy_max", "seabed_energy_mean",
             "seabed_energy_min", "current_x", "current_y", "tidal_speed", "tidal_axis")


def _encoding(ds) -> dict:
    import numpy as np

    enc = {}
    for name, var in ds.data_vars.items():
        if var.ndim == 0 or name == "spatial_ref":
            continue
        e = {"zlib": True, "complevel": 1}
        if np.issubdtype(var.dtype, np.floating) and name not in _CONTRACT:
            e["dtype"] = "float32"
        enc[name] = e
    return enc


#: Width of the thesis grid (801 cells of 8322.29 m), m; the builders cover this square.
_BUILD_WIDTH = 801 * 8322.29


def _check_build_size(resolution: float, first_last) -> None:
    """Refuse a build whose grid would not fit in memory (estimate in the message)."""
    from ..validation import check_memory, check_number

    resolution = check_number(resolution, "resolution", source="--resolution", low=0.0,
                              low_open=True, unit="m", fix="pass e.g. --resolution 8322.29")
    cells = (_BUILD_WIDTH / resolution) ** 2
    years = max(int(first_last[1]) - int(first_last[0]) + 1, 1)
    # ~60 float64 maps plus the per-year and per-month working stacks of the builders
    check_memory(cells * 8.0 * (60 + 2 * years + 24),
                 f"a {math.sqrt(cells):.0f} x {math.sqrt(cells):.0f} grid over {years} years",
                 variable="--resolution", fix="choose a coarser --resolution, e.g. 8322.29")


@app.command("build")
@cli_errors
def build(
    out: Annotated[Path, typer.Option("--out", help="Output NetCDF file (ENV.nc).")],
    source: Annotated[str, typer.Option(
        "--source", help="demo: ferret-datasets climatologies + parametric fields; real: the "
        "thesis datasets in --data-dir.")] = "demo",
    data_dir: Annotated[Path | None, typer.Option(
        "--data-dir", help="real: the data directory (default $FEATHERSTAR_DATA or the user "
        "cache); demo: the ferret-datasets folder (default /usr/share/ferret-vis/data).")
    ] = None,
    years: Annotated[str, typer.Option(
        "--years", help="First-last year (demo: synthetic years).")] = "2003-2018",
    resolution: Annotated[float, typer.Option(
        "--resolution", help="Cell size, m (8322.29 gives the thesis's 801 x 801).")
    ] = 8322.29,
    currents: Annotated[str, typer.Option(
        "--currents", help="demo: currents of the Antarctic shelf band: parametric (slope and "
        "coastal current overlay) or pop (CCSM POP 5 m mean of Debian's libncarg-data).")
    ] = "parametric",
) -> None:
    """Build the environment (ENV.nc) of the dispersal model: demo or real data."""
    import time

    from ..environment.demo import (
        DemoSettings,
        demo_environment,
        parse_years,
        real_environment,
    )
    from ..environment.grid import write_netcdf
    from ..environment.synthetic import environment_info
    from ..io import Outputs

    kind = source.strip().lower()
    if kind == "real" and currents.strip().lower() != "parametric":
        raise InputError(f"--currents {currents} applies to --source demo only",
                         source="--currents", fix="the real build uses OSCAR everywhere")
    if kind not in ("demo", "real"):
        raise InputError(f"unknown source {source!r}", source="--source",
                         fix="use --source demo or --source real")
    first_last = parse_years(years)
    _check_build_size(resolution, first_last)
    outs = Outputs({"--data-dir": data_dir})
    outs.file(out, "--out", suffixes=NETCDF)
    t0 = time.perf_counter()
    with outs:
        if kind == "demo":
            env = demo_environment(DemoSettings(resolution=resolution, years=first_last,
                                                shelf_currents=currents), folder=data_dir)
        else:
            from ..environment.catalog import default_data_dir

            env = real_environment(data_dir or default_data_dir(), first_last, resolution)
        write_netcdf(env, out, encoding=_encoding(env))
    summary = environment_info(env)
    console.print(
        f"wrote {out}: {summary['shape'][0]} x {summary['shape'][1]} cells of "
        f"{summary['resolution']:.1f} m ({kind}, years {first_last[0]}-{first_last[1]}) in "
        f"{time.perf_counter() - t0:.1f} s; habitable share {summary['habitable_share']:.3f} "
        f"(south of 60 S {summary['habitable_share_south_of_60']:.3f}), mean NPP "
        f"{summary['mean_npp']:.3f} g_C m-2 d-1", highlight=False)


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

    from ..environment.synthetic import ENV_REQUIRED_VARIABLES
    from ..io import Outputs
    from ..report.environment_maps import plot_environment

    folder = out or path.with_name(path.stem + "_maps")
    outs = Outputs({"PATH": path})
    outs.folder(folder, "--out")
    ds = _open_env(path)
    with ds, outs:
        missing = [v for v in (*ENV_REQUIRED_VARIABLES, "x", "y") if v not in ds.variables]
        if missing:
            raise InputError(f"missing variable(s) {', '.join(missing)}", source=path,
                             variable=missing[0], fix="build the file with `featherstar env "
                             "build` or `env synthetic`")
        files = plot_environment(ds.load(), folder, dpi=dpi)
    console.print(f"wrote {len(files)} maps to {folder}", highlight=False)
