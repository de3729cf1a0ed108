"""Exceptions raised at the boundaries of FeatherStar.

Every input problem raises :class:`InputError`, whose message names the file (when there is
one), the variable and what to do about it, so that the CLI can print it as one line.
"""

from __future__ import annotations

import os
import re
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # every module imports this one: it stays free of NumPy at run time
    from ._typing import PathLike


#: ``np.str_('R')``, ``np.float64(0.5)``, ``numpy.int64(3)``: NumPy 2 reprs of scalars.
_NUMPY_REPR = re.compile(r"\b(?:np|numpy)\.(?:str_|bytes_|bool_?|u?int(?:8|16|32|64)?|"
                         r"float(?:16|32|64|128)?|complex(?:64|128)?|longdouble)\(([^()]*)\)")


_NUMPY_BOOL = re.compile(r"\b(?:np|numpy)\.(True|False)_\b")


def _plain(text: str) -> str:
    """*text* with NumPy scalar reprs written as the plain value (``np.str_('R')`` -> 'R')."""
    return _NUMPY_BOOL.sub(r"\1", _NUMPY_REPR.sub(r"\1", text))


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
        if message.endswith("not found") and self.source and os.path.isdir(self.source):
            message = "is a folder, not a file"  # "file not found" would mislead
        parts = []
        if self.source:
            parts.append(f"{self.source}:")
        if variable:
            parts.append(f"{variable}:")
        parts.append(message)
        text = " ".join(parts)
        if fix:
            text += f" ({fix})"
        super().__init__(_plain(text))


class ConvergenceError(FeatherStarError, RuntimeError):
    """An iterative solver did not converge."""
