"""``featherstar data``: list and fetch the real datasets of the environment (thesis Sec 4.7)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from .common import cli_errors, console, emit_json

app = typer.Typer(help="Real datasets: list them, fetch the downloadable ones.",
                  no_args_is_help=True)


@app.command("list")
@cli_errors
def list_datasets(
    as_json: Annotated[bool, typer.Option("--json", help="Print the catalogue as JSON.")] = False,
) -> None:
    """Show every dataset with its licence, size, citation and download URL."""
    from ..environment import catalog

    entries = [s.to_dict() for s in catalog.CATALOG.values()]
    if as_json:
        emit_json(entries)
        return
    table = Table(title="FeatherStar datasets", show_lines=True)
    table.add_column("name", no_wrap=True, style="bold")
    for column in ("title", "access", "licence", "size", "citation", "url"):
        table.add_column(column, overflow="fold")
    for e in entries:
        table.add_row(e["name"], e["title"], e["access"], e["licence"], e["size"],
                      e["citation"], e["url"])
    console.print(table)


@app.command("fetch")
@cli_errors
def fetch(
    name: Annotated[str, typer.Argument(help="Dataset name (see `featherstar data list`).")],
    data_dir: Annotated[Path | None, typer.Option(
        "--data-dir", help="Data directory (default $FEATHERSTAR_DATA or the user cache).",
    )] = None,
) -> None:
    """Download dataset NAME with checksums and resume (pooch)."""
    from ..environment import catalog

    paths = catalog.fetch(name, data_dir)
    console.print(f"{name}: {len(paths)} file(s) in {paths[0].parent if paths else data_dir}")
