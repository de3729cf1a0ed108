"""Type aliases shared by the package's signatures.

``ArrayLike`` is what a function accepts where its docstring says *array_like* (a scalar, a
sequence or an array); ``FloatArray`` is what it returns as a NumPy array of floats;
``PathLike`` is a file or folder name as a string or a :class:`os.PathLike`.
"""

from __future__ import annotations

import os
from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ArrayLike", "BoolArray", "FloatArray", "IntArray", "PathLike"]

#: A NumPy array of float64.
FloatArray: TypeAlias = NDArray[np.float64]
#: A NumPy array of booleans (masks).
BoolArray: TypeAlias = NDArray[np.bool_]
#: A NumPy array of integers (indices, counts).
IntArray: TypeAlias = NDArray[np.int_]
#: A file or folder name.
PathLike: TypeAlias = str | os.PathLike[str]
