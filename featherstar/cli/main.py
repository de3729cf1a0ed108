"""The ``featherstar`` command: locomotion, environment, dispersal and tracking tools."""

from __future__ import annotations

import importlib
import logging
import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ..errors import InputError
from . import locomotion
from .common import ErrorHandlingGroup, plain_help

if TYPE_CHECKING:
    import xarray as xr

app = typer.Typer(
    name="featherstar",
    help="Locomotion and dispersal model of the feather star Promachocrinus kerguelensis.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    cls=ErrorHandlingGroup,  # every command's errors become one plain line
    rich_markup_mode=None,
)
locomotion.register(app)

# sub-command groups of the other engines: (module, name)
_GROUPS = (("track", "track"), ("env", "env"), ("data", "data"), ("dispersal", None),
           ("compare", None))
for _module, _name in _GROUPS:
    try:
        _mod = importlib.import_module(f"featherstar.cli.{_module}")
    except ModuleNotFoundError as exc:  # a group not yet part of this installation
        if exc.name != f"featherstar.cli.{_module}":
            raise
        continue
    if _name is None:
        _mod.register(app)
    else:
        app.add_typer(_mod.app, name=_name)


@app.command()
def demo(
    out: str = typer.Option("out/demo", help="Output folder for the report and figures."),
    environment: bool = typer.Option(True, help="Build the default environment."),
    dispersal: bool = typer.Option(True, help="Run the demo scenario set."),
    resolution: float | None = typer.Option(None, help="Environment grid cell size [m]."),
    workers: int = typer.Option(2, help="Local dask workers for the scenarios."),
    stroke: str = typer.Option("default", help="default | speed-calibrated | kinematic-only | "
                                               "FILE: the stroke of the locomotion part."),
    whatif: bool = typer.Option(True, help="The what-if section: best against leanest year, "
                                           "ice edge 2 deg further north."),
) -> None:
    """Run the main job on the embedded default data and write a report."""
    from ..io import Outputs
    from ..report.demo import run_demo

    if workers < 1:
        raise InputError(f"must be >= 1, got {workers}", source="--workers",
                         fix="pass e.g. --workers 2")
    if resolution is not None and not (math.isfinite(resolution) and resolution > 0):
        raise InputError(f"must be a positive number of metres, got {resolution:g}",
                         source="--resolution", fix="pass e.g. --resolution 25000")
    outs = Outputs({"--stroke": stroke})
    outs.folder(out, "--out")
    with outs:
        run_demo(out, environment=environment, dispersal=dispersal, resolution=resolution,
                 workers=workers, stroke=stroke, whatif=whatif)


@app.command()
def reproduction(
    out: str = typer.Option("docs/reproduction.md", help="Markdown file to write."),
    dispersal_env: str | None = typer.Option(
        None, "--dispersal-env", help="ENV.nc to rerun the Sec 5.8 outcome table on (the "
        "default 801 x 801 environment of `env build --source demo`); without it the "
        "file's current dispersal block is kept."),
    no_compare: bool = typer.Option(False, "--no-compare",
                                    help="Skip the grid-vs-Parcels drift check."),
    compare_env: Annotated[list[str] | None, typer.Option(
        "--compare-env", help="Another ENV.nc (e.g. built with --chlorophyll parametric "
        "--ice parametric) for one comparison column of the Sec 5.7 and 5.8 tables; "
        "repeatable.")] = None,
) -> None:
    """Regenerate docs/reproduction.md (and its figures/): thesis numbers next to ours."""
    from ..io import Outputs
    from ..report.dispersal_outcomes import existing_block
    from ..report.reproduction import write_reproduction

    inputs = {"--dispersal-env": dispersal_env} if dispersal_env else {}
    inputs.update({f"--compare-env {i + 1}": p for i, p in enumerate(compare_env or [])})
    outs = Outputs(inputs or None)
    outs.file(out, "--out", suffixes=(".md",))
    with outs:
        block = None
        if dispersal_env is not None:
            block = _dispersal_block(dispersal_env, compare=not no_compare,
                                     others=compare_env or [])
        if block is None:
            old = Path(out).read_text(encoding="utf-8") if Path(out).is_file() else ""
            block = existing_block(old)
        path = write_reproduction(out, dispersal_block=block)
    typer.echo(f"wrote {path}")


def _env_label(env: xr.Dataset) -> str:
    """``chlorophyll=parametric ice=parametric``: the fields not from the default source."""
    changed = [f for f in str(env.attrs.get("field_sources", "")).split()
               if not f.endswith("=default")]
    return " ".join(changed) or "default"


def _dispersal_block(env_path: str, *, compare: bool, others: list[str]) -> str:
    import warnings

    from ..environment import load_environment
    from ..report.dispersal_outcomes import dispersal_section

    env = load_environment(env_path)
    other_envs = {}
    for path in others:
        other = load_environment(path)
        other_envs[_env_label(other)] = other
    note = (f"Environment `{Path(env_path).name}`: {env.attrs.get('title', 'ENV.nc')}, "
            f"source {env.attrs.get('source', '?')}, {env.sizes['x']} x {env.sizes['y']} "
            f"cells of {float(env.attrs.get('resolution', 0)):.1f} m. Every number below "
            "comes from running the 15 scenarios of `featherstar/data/thesis_scenarios.toml` "
            "on it.")
    result = None
    if compare:
        from ..dispersal.lagrangian import compare_drift

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            result = compare_drift(env, engine="parcels")
    return dispersal_section(env, env_note=note, compare=result, env_path=env_path,
                             other_envs=other_envs,
                             progress=lambda name: typer.echo(f"  ran {name}", err=True))


plain_help(app)


def main() -> None:
    """Console-script entry point: run the ``featherstar`` app."""
    # libraries such as pyTMD configure the root logger; keep dask's scheduler chatter out of
    # the command's output (warnings still show)
    logging.getLogger("distributed").setLevel(logging.WARNING)
    app()


if __name__ == "__main__":  # python -m featherstar.cli.main
    main()
