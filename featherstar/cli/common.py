"""Helpers shared by CLI commands: JSON output, one-line errors."""

from __future__ import annotations

import contextlib
import json
import sys
import warnings
from functools import wraps

import typer
from rich.console import Console
from rich.markup import escape

from ..errors import FeatherStarError
from ..io import jsonable

console = Console()
err_console = Console(stderr=True)


def emit_json(obj) -> None:
    """Print *obj* as JSON on stdout (machine-readable result of a command)."""
    sys.stdout.write(json.dumps(jsonable(obj), indent=2) + "\n")


def cli_errors(func):
    """Turn FeatherStar (and OS) errors into one clear stderr line and exit code 2."""

    @wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except (FeatherStarError, OSError) as exc:
            err_console.print(f"[bold red]error:[/] {exc}", highlight=False, soft_wrap=True)
            raise typer.Exit(code=2) from None

    return wrapper


@contextlib.contextmanager
def relay_warnings():
    """Collect the library's UserWarnings during a command and print each once on stderr.

    The library warns (origin snapping, ignored checkpoints, Reynolds numbers); the command
    decides how a user sees them: one ``warning:`` line each, after the work.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        yield
    seen = set()
    for w in caught:
        text = str(w.message)
        if issubclass(w.category, UserWarning) and text not in seen:
            seen.add(text)
            err_console.print(f"[yellow]warning:[/] {escape(text)}", highlight=False,
                              soft_wrap=True)
