"""``featherstar env``: idealised environments and the summary of an ENV.nc file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..errors import InputError
from .common import cli_errors, console, emit_json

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
    from ..environment.synthetic import environment_info, synthetic_environment
    from ..io import atomic_path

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
    import xarray as xr

    from ..environment.synthetic import environment_info

    if not path.is_file():
        raise InputError("file not found", source=path,
                         fix="build one with `featherstar env build` or `env synthetic`")
    try:
        ds = xr.open_dataset(path)
    except Exception as exc:  # corrupt or not NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read as NetCDF ({first})", source=path,
                         fix="rebuild the file; partial outputs are never written") from None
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
