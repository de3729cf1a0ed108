"""Type aliases shared by the package's signatures.

``ArrayLike`` is what a function accepts where its docstring says *array_like* (a scalar, a
sequence or an array) and converts with :func:`numpy.asarray` before computing; ``Numeric`` is
what a model formula accepts where it computes on its argument as it is, so that the result
keeps the argument's kind (a float, a NumPy array or an xarray DataArray; not a list);
``FloatArray`` is what it returns as a NumPy array of floats; ``PathLike`` is a file or folder
name as a string or a :class:`os.PathLike`.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "IntArray", "Numeric", "PathLike"]

#: A NumPy array of float64.
FloatArray: TypeAlias = NDArray[np.float64]
#: A NumPy array of booleans (masks).
BoolArray: TypeAlias = NDArray[np.bool_]
#: A NumPy array of integers (indices, counts).
IntArray: TypeAlias = NDArray[np.int_]
#: A float, a NumPy array or an xarray DataArray, used as it is (xarray is imported only by
#: the type checker, so the light modules that import this one do not load it).
Numeric: TypeAlias = "float | FloatArray | xr.DataArray"
#: A file or folder name.
PathLike: TypeAlias = str | os.PathLike[str]
