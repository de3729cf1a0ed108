"""The ``featherstar`` command: locomotion, environment, dispersal and tracking tools."""

from __future__ import annotations

import importlib
import logging
import math

import typer

from ..errors import InputError
from . import locomotion
from .common import ErrorHandlingGroup, plain_help

app = typer.Typer(
    name="featherstar",
    help="Locomotion and dispersal model of the feather star Promachocrinus kerguelensis.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    cls=ErrorHandlingGroup,  # every command's errors become one plain line (issue 8)
    rich_markup_mode=None,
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
):
    """Run the main job on the embedded default data and write a report."""
    from ..io import Outputs
    from ..report.demo import run_demo

    if workers < 1:
        raise InputError(f"must be >= 1, got {workers}", source="--workers",
                         fix="pass e.g. --workers 2")
    if resolution is not None and not (math.isfinite(resolution) and resolution > 0):
        raise InputError(f"must be a positive number of metres, got {resolution:g}",
                         source="--resolution", fix="pass e.g. --resolution 25000")
    outs = Outputs()
    outs.folder(out, "--out")
    with outs:
        run_demo(out, environment=environment, dispersal=dispersal, resolution=resolution,
                 workers=workers)


@app.command()
def reproduction(
    out: str = typer.Option("docs/reproduction.md", help="Markdown file to write."),
):
    """Regenerate docs/reproduction.md: thesis numbers next to ours and the SPEC switches."""
    from ..io import Outputs, write_text_atomic
    from ..report.reproduction import reproduction_markdown

    outs = Outputs()
    outs.file(out, "--out", suffixes=(".md",))
    with outs:
        path = write_text_atomic(out, reproduction_markdown())
    typer.echo(f"wrote {path}")


plain_help(app)


def main() -> None:  # console-script entry point
    # libraries such as pyTMD configure the root logger; keep dask's scheduler chatter out of
    # the command's output (warnings still show)
    logging.getLogger("distributed").setLevel(logging.WARNING)
    app()


if __name__ == "__main__":  # python -m featherstar.cli.main
    main()
