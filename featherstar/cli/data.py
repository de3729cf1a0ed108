"""``featherstar data``: list and fetch the real datasets of the environment (thesis Sec 4.7)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .common import cli_errors, console, emit_json

app = typer.Typer(help="Real datasets: list them, fetch the downloadable ones.",
                  no_args_is_help=True)


#: Width of ``data list`` blocks (readable in an 80-column terminal).
LIST_WIDTH = 78


def _wrapped(label: str, text: str) -> list[str]:
    """``label: text`` wrapped to :data:`LIST_WIDTH`, continuation lines indented.

    Words longer than a line (URLs) are kept whole on their own line.
    """
    import textwrap

    if not text:
        return []
    head = f"  {label}: " if label else "  "
    lines = textwrap.wrap(text, width=LIST_WIDTH, initial_indent=head,
                          subsequent_indent="      " if label else "  ",
                          break_long_words=False, break_on_hyphens=False)
    return lines


def _how(entry: dict) -> str:
    """What getting a dataset takes, in a few words, for the block's first line."""
    access, name = entry["access"], entry["name"]
    if access == "direct":
        return f"open: featherstar data fetch {name}"
    if access == "open":
        return "open: download by hand (no login)"
    if access == "registration":
        return "login: free registration, download by hand"
    if access == "apt":
        return "package: apt-get install"
    return entry.get("needs", access)


def dataset_block(entry: dict) -> str:
    """One dataset of ``data list`` as a block of lines of at most 78 characters (URLs aside)."""
    lines = [f"{entry['name']}  [{_how(entry)}]"]
    lines += _wrapped("", entry["title"])
    lines += _wrapped("size", f"{entry['size']}; licence: {entry['licence']}")
    lines += _wrapped("retired", entry.get("retired", ""))
    lines += _wrapped("citation", entry["citation"])
    lines += [f"  url: {entry['url']}"] if len(entry["url"]) <= LIST_WIDTH - 7 else [
        "  url:", f"    {entry['url']}"]
    lines += _wrapped("notes", entry.get("notes", ""))
    return "\n".join(lines)


@app.command("list")
@cli_errors
def list_datasets(
    as_json: Annotated[bool, typer.Option("--json", help="Print the catalogue as JSON.")] = False,
) -> None:
    """Show every dataset: what getting it needs, size, licence, citation and URL."""
    from ..environment import catalog

    entries = [s.to_dict() for s in catalog.CATALOG.values()]
    if as_json:
        emit_json(entries)
        return
    console.print("\n\n".join(dataset_block(e) for e in entries))


@app.command("fetch")
@cli_errors
def fetch(
    name: Annotated[str, typer.Argument(help="Dataset name (see `featherstar data list`).")],
    data_dir: Annotated[Path | None, typer.Option(
        "--data-dir", help="Data directory (default $FEATHERSTAR_DATA or the user cache).",
    )] = None,
) -> None:
    """Download dataset NAME: each file verified (not HTML, size, format) and resumable."""
    from ..environment import catalog

    paths = catalog.fetch(name, data_dir)
    console.print(f"{name}: {len(paths)} file(s) in {paths[0].parent if paths else data_dir}")
