"""Type aliases shared by the package's signatures.

``ArrayLike`` is what a function accepts where its docstring says *array_like* (a scalar, a
sequence or an array) and converts with :func:`numpy.asarray` before computing; ``Numeric`` is
what a model formula accepts where it computes on its argument as it is, so that the result
keeps the argument's kind (a float, a NumPy array or an xarray DataArray; not a list);
``FloatArray`` is what it returns as a NumPy array of floats; ``PathLike`` is a file or folder
name as a string or a :class:`os.PathLike`.

The string options of the models are :data:`typing.Literal` types (``Omega``, ``Moment``,
``Tides`` …): a type checker and an editor see the values a switch accepts, and each module's
tuple of valid values (``OMEGA_MODELS`` …, used for the run-time check) is read from them.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "ArrayLike", "BoolArray", "Drift", "FloatArray", "IntArray", "LagrangianEngine", "Moment",
    "Numeric", "Omega", "PathLike", "PinnuleNormal", "PinnuleZ", "Productivity", "SwimLayer",
    "Rectification", "SeawaterMethod", "Tides",
]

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

#: Angular velocity of the joint power (SPEC §5): omega_i - omega_(i-1), or Eq 4.81 literally.
Omega: TypeAlias = Literal["joint", "segment"]
#: Moment of the joint reactions (Eq 4.71): the 2-D cross product, or Eq 4.71 as printed.
Moment: TypeAlias = Literal["cross", "thesis"]
#: Out-of-plane pinnule forces (Eq 4.55): dropped, or rotated into the arm plane as printed.
PinnuleZ: TypeAlias = Literal["drop", "thesis"]
#: Pinnular cross flow (Eq 4.53): its two normal parts separately, or their magnitude.
PinnuleNormal: TypeAlias = Literal["separate", "combined"]
#: Seawater density and viscosity model (SPEC §1).
SeawaterMethod: TypeAlias = Literal["kuder2011", "teos10"]
#: Tidal excursion of the drift (Eq 4.101): zigzag, slack water, or mean currents only.
Tides: TypeAlias = Literal["zigzag", "slack", "off"]
#: Which seabed energy of the years a dispersal run uses.
Productivity: TypeAlias = Literal["max", "mean", "min", "cycle", "leanest", "richest"]
#: Larval drift engine of a dispersal run: the 8-neighbour graph or particle tracking.
Drift: TypeAlias = Literal["grid", "lagrangian"]
#: Layer of the current the swimming adults meet (larvae always drift at the surface).
SwimLayer: TypeAlias = Literal["surface", "bottom"]
#: Integrator of the particle tracking: OceanParcels or the NumPy RK4.
LagrangianEngine: TypeAlias = Literal["parcels", "rk4"]
#: Rectification of the video points: exact back-projection or the thesis's equations.
Rectification: TypeAlias = Literal["exact", "thesis"]
