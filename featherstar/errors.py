"""Exceptions raised at the boundaries of FeatherStar.

Every input problem raises :class:`InputError`, whose message names the file (when there is
one), the variable and what to do about it, so that the CLI can print it as one line.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # every module imports this one: it stays free of NumPy at run time
    from ._typing import PathLike


class FeatherStarError(Exception):
    """Base class of all FeatherStar errors."""


class InputError(FeatherStarError, ValueError):
    """Bad user input: a file, a variable or a value that cannot be used.

    Parameters
    ----------
    message : str
        What is wrong.
    source : str, optional
        The file (or option) the value came from.
    variable : str, optional
        The variable, column or parameter at fault.
    fix : str, optional
        What the user can do about it.
    """

    def __init__(self, message: str, *, source: PathLike | None = None,
                 variable: str | None = None, fix: str | None = None) -> None:
        self.source = None if source is None else str(source)
        self.variable = variable
        self.fix = fix
        parts = []
        if self.source:
            parts.append(f"{self.source}:")
        if variable:
            parts.append(f"{variable}:")
        parts.append(message)
        text = " ".join(parts)
        if fix:
            text += f" ({fix})"
        super().__init__(text)


class ConvergenceError(FeatherStarError, RuntimeError):
    """An iterative solver did not converge."""
