"""Helpers shared by CLI commands: JSON output, one-line errors."""

from __future__ import annotations

import json
import math
import sys
from functools import wraps

import numpy as np
import typer
from rich.console import Console

from ..errors import FeatherStarError

console = Console()
err_console = Console(stderr=True)


def _clean(obj):
    """Make *obj* JSON-serialisable (NumPy scalars/arrays, NaN -> null)."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit_json(obj) -> None:
    """Print *obj* as JSON on stdout (machine-readable result of a command)."""
    sys.stdout.write(json.dumps(_clean(obj), indent=2) + "\n")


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
