"""Helpers shared by CLI commands: JSON output, plain-text messages, one-line errors.

Every message the CLI prints about a problem is plain text (never rich markup: a path such as
``x[/b].nc`` or a hint with ``[...]`` is printed as it is) on one line of stderr. The one place
that turns exceptions into such a line is :func:`report_error`, used by :func:`cli_errors` (per
command) and by :class:`ErrorHandlingGroup` (around every command of the ``featherstar`` app,
including ``demo`` and ``reproduction``).
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import sys
import warnings
from collections.abc import Callable, Iterator
from functools import wraps
from typing import TYPE_CHECKING, ParamSpec, TypeVar

import typer
import typer.core
from rich.console import Console

from ..errors import FeatherStarError
from ..io import interrupts_noticed, jsonable

if TYPE_CHECKING:
    from typer._click import Context

P = ParamSpec("P")
R = TypeVar("R")

#: Consoles for tables and progress; markup off so that user text is printed verbatim, and
#: soft wrap so that a long path or message stays on one line (copyable, greppable) instead of
#: being broken at the console width.
console = Console(markup=False, highlight=False, emoji=False, soft_wrap=True)
err_console = Console(stderr=True, markup=False, highlight=False, emoji=False, soft_wrap=True)

#: Set this environment variable to get the Python traceback of an unexpected error.
DEBUG_ENV = "FEATHERSTAR_DEBUG"

_OS_FIXES = {
    errno.ENOSPC: "free disk space or write elsewhere, then run again",
    errno.EDQUOT: "free disk space or write elsewhere, then run again",
    errno.EACCES: "check the permissions or choose another path",
    errno.EPERM: "check the permissions or choose another path",
    errno.EROFS: "the file system is read-only: choose another path",
    errno.ENOENT: "check the path",
    errno.ENOTDIR: "a part of the path is a file, not a folder",
    errno.EISDIR: "the path is a folder: give a file name",
    errno.ECONNREFUSED: "check the address and that the server runs",
}


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def echo_error(message: str) -> None:
    """Print ``error: <message>`` as one plain line on stderr."""
    typer.echo(f"error: {_one_line(message)}", err=True)


def echo_warning(message: str) -> None:
    """Print ``warning: <message>`` as one plain line on stderr."""
    typer.echo(f"warning: {_one_line(message)}", err=True)


def error_message(exc: BaseException) -> tuple[str, int]:
    """The one-line message and the exit code for *exc*.

    Parameters
    ----------
    exc : BaseException
        The exception a command raised.

    Returns
    -------
    str, int
        Message (without the ``error:`` prefix) and exit code: 2 for bad input (our
        :class:`~featherstar.errors.FeatherStarError`, OS errors, undecodable text), 130 for
        an interrupt, 1 for anything unexpected (an internal error: the message says how to get
        the traceback).
    """
    if isinstance(exc, FeatherStarError):
        return str(exc), 2
    if isinstance(exc, UnicodeDecodeError):
        return (f"a text input is not UTF-8 ({exc.reason} at byte {exc.start}) "
                "(save the file as UTF-8 text)"), 2
    if isinstance(exc, OSError):
        name = exc.filename if exc.filename is not None else ""
        what = exc.strerror or str(exc) or type(exc).__name__
        fix = None if exc.errno is None else _OS_FIXES.get(exc.errno)
        text = f"{name}: {what}" if name else what
        return (f"{text} ({fix})" if fix else text), 2
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted", 130
    if isinstance(exc, MemoryError):
        return ("out of memory (use a coarser resolution, fewer years or fewer particles)"), 2
    return (f"internal error {type(exc).__name__}: {exc} (please report it; set "
            f"{DEBUG_ENV}=1 to see the traceback)"), 1


def report_error(exc: BaseException) -> int:
    """Print *exc* as one line on stderr and return the exit code (see :func:`error_message`)."""
    message, code = error_message(exc)
    echo_error(message)
    return code


def _passes_through(exc: BaseException) -> bool:
    # typer's own exits and usage errors (typer vendors click) are printed by typer
    return isinstance(exc, typer.Exit | typer.Abort | typer.TyperException | SystemExit
                      | GeneratorExit) or bool(os.environ.get(DEBUG_ENV))


def emit_json(obj: object) -> None:
    """Print *obj* as JSON on stdout (machine-readable result of a command)."""
    sys.stdout.write(json.dumps(jsonable(obj), indent=2) + "\n")


def cli_errors(func: Callable[P, R]) -> Callable[P, R]:
    """Turn any error of a command into one clear stderr line and a non-zero exit code."""

    @wraps(func)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        try:
            with interrupts_noticed():
                return func(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001  (the one place errors become a line)
            if _passes_through(exc):
                raise
            raise typer.Exit(code=report_error(exc)) from None

    return wrapper


class ErrorHandlingGroup(typer.core.TyperGroup):
    """The ``featherstar`` command group: any error of any sub-command becomes one line."""

    def invoke(self, ctx: Context) -> object:
        """Run the sub-command of *ctx*; an error becomes one line and its exit code."""
        try:
            with interrupts_noticed():
                return super().invoke(ctx)
        except BaseException as exc:  # noqa: BLE001
            if _passes_through(exc):
                raise
            raise typer.Exit(code=report_error(exc)) from None


def plain_help(app: typer.Typer) -> None:
    """Render the help of *app* and of its sub-apps without rich markup (keeps ``[...]``)."""
    app.rich_markup_mode = None
    for group in app.registered_groups:
        if group.typer_instance is not None:
            plain_help(group.typer_instance)


@contextlib.contextmanager
def relay_warnings() -> Iterator[None]:
    """Collect the library's UserWarnings during a command and print each once on stderr.

    The library warns (origin snapping, ignored checkpoints, Reynolds numbers); the command
    decides how a user sees them: one plain ``warning:`` line each (:func:`echo_warning`),
    after the work.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        yield
    seen = set()
    for w in caught:
        text = str(w.message)
        if issubclass(w.category, UserWarning) and text not in seen:
            seen.add(text)
            echo_warning(text)
