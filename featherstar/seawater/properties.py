"""Density and viscosity of seawater from temperature, pressure and salinity (Sec 4.3.1).

:func:`seawater_properties` is the boundary of the subpackage: it validates its inputs,
dispatches to a method and returns a :class:`SeawaterProperties`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from .._typing import ArrayLike, FloatArray, SeawaterMethod
from ..errors import InputError
from .kuder2011 import kuder2011_density, kuder2011_viscosity
from .teos10 import absolute_salinity, sharqawy2010_viscosity, teos10_density

#: Valid in-situ temperature range [degC] (inclusive).
TEMPERATURE_RANGE = (-2.0, 40.0)
#: Valid salinity (NaCl mass fraction) range [kg kg-1] (inclusive), by method. TEOS-10 is an
#: equation of state for ocean water (0-42 g kg-1); the NaCl model reaches near saturation.
SALINITY_RANGE = {"kuder2011": (0.0, 0.26), "teos10": (0.0, 0.042)}
#: Valid pressure [MPa] per method: Rowe & Chou (1970) measured up to 350 kp cm-2
#: (34.3 MPa); TEOS-10 (gsw) is valid to 10 000 dbar sea pressure (100 MPa).
PRESSURE_RANGE = {"kuder2011": (0.0, 34.3), "teos10": (0.0, 100.0)}
#: Names accepted for ``method``.
METHODS = tuple(SALINITY_RANGE)


@dataclass(frozen=True)
class SeawaterProperties:
    """Fluid properties of seawater.

    Attributes
    ----------
    density : float or ndarray
        Density rho [kg m-3].
    dynamic_viscosity : float or ndarray
        Dynamic viscosity mu [Pa s].
    kinematic_viscosity : float or ndarray
        Kinematic viscosity nu = mu / rho [m2 s-1].
    method : str
        The method that produced them (one of :data:`METHODS`).

    Notes
    -----
    Fields are floats when every input was a scalar, read-only arrays of the broadcast
    input shape otherwise.
    """

    density: Any
    dynamic_viscosity: Any
    kinematic_viscosity: Any
    method: SeawaterMethod

    def as_dict(self) -> dict:
        """The three properties by name; plain floats for scalar input, arrays otherwise.

        Returns
        -------
        dict
            ``density`` [kg m-3], ``dynamic_viscosity`` [Pa s] and ``kinematic_viscosity``
            [m2 s-1].
        """
        return {
            "density": self.density,
            "dynamic_viscosity": self.dynamic_viscosity,
            "kinematic_viscosity": self.kinematic_viscosity,
        }


def _as_float_array(value: ArrayLike, variable: str) -> FloatArray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"not a number: {value!r}", variable=variable,
                         fix="give a real number or an array of them") from exc
    if not np.all(np.isfinite(array)):
        raise InputError("contains NaN or infinite values", variable=variable,
                         fix="give finite numbers")
    return array


def _check_range(array: FloatArray, variable: str, low: float, high: float, unit: str) -> None:
    if np.any(array < low) or np.any(array > high):
        bad = array[(array < low) | (array > high)].flat[0]
        raise InputError(f"{bad:.10g} {unit} is outside the valid range {low:g}...{high:g} {unit}",
                         variable=variable, fix=f"give values between {low:g} and {high:g}")


def _check_method(method: object) -> SeawaterMethod:
    if method not in METHODS:
        raise InputError(f"unknown method {method!r}", variable="method",
                         fix="valid methods: " + ", ".join(repr(m) for m in METHODS))
    return cast("SeawaterMethod", method)


def _validated(temperature: ArrayLike, pressure: ArrayLike, salinity: ArrayLike,
               method: object) -> tuple[FloatArray, FloatArray, FloatArray, SeawaterMethod]:
    method = _check_method(method)
    t = _as_float_array(temperature, "temperature")
    p = _as_float_array(pressure, "pressure")
    x = _as_float_array(salinity, "salinity")
    _check_range(t, "temperature", *TEMPERATURE_RANGE, "degC")
    if np.any(p < 0.0):
        raise InputError(f"{p[p < 0.0].flat[0]:g} MPa is negative", variable="pressure",
                         fix="give a pressure >= 0 MPa")
    high = PRESSURE_RANGE[method][1]
    if np.any(p > high):
        other = [m for m, (_, h) in PRESSURE_RANGE.items() if np.all(p <= h)]
        raise InputError(f"{p[p > high].flat[0]:.10g} MPa is beyond the validity of {method} "
                         f"(0...{high:g} MPa)", variable="pressure",
                         fix=f"use method {other[0]!r}" if other else
                         "no method covers this pressure; the deepest ocean is ~110 MPa")
    _check_range(x, "salinity", *SALINITY_RANGE[method], "kg/kg")
    try:
        np.broadcast_shapes(t.shape, p.shape, x.shape)
    except ValueError as exc:
        raise InputError(f"shapes {t.shape}, {p.shape} and {x.shape} do not broadcast",
                         variable="temperature, pressure, salinity",
                         fix="give arrays of compatible shapes") from exc
    return t, p, x, method


def _kuder2011(t: FloatArray, p: FloatArray, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    return kuder2011_density(t, p, x), kuder2011_viscosity(t, p, x)


def _teos10(t: FloatArray, p: FloatArray, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    return teos10_density(t, p, x), sharqawy2010_viscosity(t, absolute_salinity(x) / 1000.0)


_DISPATCH = {"kuder2011": _kuder2011, "teos10": _teos10}


def _finish(value: FloatArray, shape: tuple[int, ...], scalar: bool) -> FloatArray | float:
    if scalar:
        return float(value)
    array = np.array(np.broadcast_to(value, shape), dtype=float)
    array.setflags(write=False)
    return array


def seawater_properties(temperature: ArrayLike, pressure: ArrayLike, salinity: ArrayLike,
                        method: SeawaterMethod = "kuder2011") -> SeawaterProperties:
    """Density, dynamic and kinematic viscosity of seawater (Sec 4.3.1, Tab 5.6).

    Parameters
    ----------
    temperature : array_like
        In-situ temperature [degC], -2...40.
    pressure : array_like
        Pressure [MPa], >= 0. ``kuder2011`` uses it as given (SPEC §1: Eq 4.37 without
        atmospheric offset); ``teos10`` reads it as sea (gauge) pressure, 100 * p dbar.
    salinity : array_like
        Salinity as NaCl mass fraction [kg kg-1] (0.0344 for practical salinity 34.4),
        0...0.26 for ``kuder2011``, 0...0.042 for ``teos10``.
    method : {"kuder2011", "teos10"}, optional
        ``"kuder2011"`` (default): the thesis's method, Rowe & Chou (1970) density
        (Eq 4.36-4.38) and Kuder's (2011) log-mixed Laliberte/IAPWS-85 viscosity
        (Eq 4.40-4.43); reproduces Tab 5.6. ``"teos10"``: TEOS-10 density (gsw) and the
        viscosity of Sharqawy et al. (2010); about 0.2 % denser and 5-9 % more viscous.

    Returns
    -------
    SeawaterProperties
        Floats for scalar inputs, arrays of the broadcast shape otherwise.

    Raises
    ------
    featherstar.errors.InputError
        Unknown method, non-numeric, non-finite or out-of-range inputs, or shapes that do
        not broadcast; the message names the variable.
    """
    t, p, x, method = _validated(temperature, pressure, salinity, method)
    shape = np.broadcast_shapes(t.shape, p.shape, x.shape)
    scalar = shape == ()
    rho, mu = _DISPATCH[method](t, p, x)
    if not (np.all(np.isfinite(rho)) and np.all(np.asarray(rho) > 0) and np.all(
            np.isfinite(mu)) and np.all(np.asarray(mu) > 0)):  # never return nonsense
        raise InputError(f"{method} gives no physical density/viscosity for these inputs",
                         variable="temperature, pressure, salinity",
                         fix="stay within the method's validity range")
    return SeawaterProperties(density=_finish(rho, shape, scalar),
                              dynamic_viscosity=_finish(mu, shape, scalar),
                              kinematic_viscosity=_finish(np.asarray(mu) / np.asarray(rho),
                                                          shape, scalar),
                              method=method)
