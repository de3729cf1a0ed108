"""The ``featherstar`` command: locomotion, environment, dispersal and tracking tools."""

from __future__ import annotations

import importlib
import logging

import typer

from . import locomotion

app = typer.Typer(
    name="featherstar",
    help="Locomotion and dispersal model of the feather star Promachocrinus kerguelensis.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
locomotion.register(app)

# sub-command groups of the other engines: (module, name)
_GROUPS = (("track", "track"), ("env", "env"), ("data", "data"), ("dispersal", None))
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
    resolution: float = typer.Option(None, help="Environment grid cell size [m]."),
    workers: int = typer.Option(2, help="Local dask workers for the scenarios."),
    stroke: str = typer.Option("default", help="default | speed-calibrated | kinematic-only | "
                                               "FILE: the stroke of the locomotion part."),
):
    """Run the main job on the embedded default data and write a report."""
    from ..report.demo import run_demo

    run_demo(out, environment=environment, dispersal=dispersal, resolution=resolution,
             workers=workers, stroke=stroke)


@app.command()
def reproduction(
    out: str = typer.Option("docs/reproduction.md", help="Markdown file to write."),
):
    """Regenerate docs/reproduction.md (and its figures/): thesis numbers next to ours."""
    from ..report.reproduction import write_reproduction

    path = write_reproduction(out)
    typer.echo(f"wrote {path}")


def main() -> None:  # console-script entry point
    # libraries such as pyTMD configure the root logger; keep dask's scheduler chatter out of
    # the command's output (warnings still show)
    logging.getLogger("distributed").setLevel(logging.WARNING)
    app()
