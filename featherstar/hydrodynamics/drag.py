"""Drag coefficients and drag forces of cylinders and spheres at low Reynolds number.

Thesis Sec 4.3.3-4.3.4, 4.3.7; SPEC §4.

Force functions return the *signed* force component opposing a signed velocity component,
``F = -1/2 rho c_d A |u| u`` (Eq 4.48 read as SPEC §4 prescribes), and are safe at u = 0.
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, FloatArray

#: Upper Reynolds number of the analytic laminar formulas (Kuemmel 2007).
RE_LAMINAR_MAX = 2000.0


def reynolds_number(speed: ArrayLike, length: float | FloatArray,
                    kinematic_viscosity: float) -> FloatArray:
    """Reynolds number Re = |u| L / nu (Eq 3.1).

    Parameters
    ----------
    speed : array_like
        Flow speed [m s-1] (sign ignored).
    length : float or ndarray
        Characteristic length [m]: diameter for cross flow, length for axial flow.
    kinematic_viscosity : float
        [m2 s-1].

    Returns
    -------
    ndarray
        Re.
    """
    return np.abs(speed) * length / kinematic_viscosity


def lamb_cd_re_of_log(log_re: ArrayLike) -> FloatArray:
    """Lamb's law (Eq 4.45) as ``c_d Re = 8 pi / (2 - ln Re)``, from ``ln Re``.

    The one copy of the law: :func:`lamb_cd_re` and the pinnular sums
    (:class:`~featherstar.hydrodynamics.arm.PinnularCrossFlowSum`, which adds the logarithms
    of a speed and of a shape) call it. ``ln Re = -inf`` (Re = 0) gives 0.

    Parameters
    ----------
    log_re : array_like
        Natural logarithm of the Reynolds number based on the diameter (Re < 1).

    Returns
    -------
    ndarray
        ``c_d Re``.
    """
    return 8.0 * np.pi / (2.0 - np.asarray(log_re, dtype=float))


def lamb_cd_re(re: ArrayLike) -> FloatArray:
    """Lamb (1932) drag coefficient times Re, ``c_d Re = 8 pi / (2 - ln Re)`` (Eq 4.45).

    Finite at Re = 0 (where it is 0), unlike c_d itself; natural logarithm (SPEC §4).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (0 <= Re < 1).

    Returns
    -------
    ndarray
        ``c_d Re``.
    """
    with np.errstate(divide="ignore"):  # Re = 0: log 0 = -inf and c_d Re = 0
        return lamb_cd_re_of_log(np.log(np.asarray(re, dtype=float)))


def kummel_cd_re_terms(re: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Kuemmel's law (2007, p. 233; Eq 4.46) times Re, as its two power-law terms.

    ``c_d = 0.94 + 10 Re^(-2/3)``, so ``c_d Re = 0.94 Re + 10 Re^(1/3)``. The one copy of the
    law: :func:`kummel_cd_re` adds the terms; because each term is a power of Re, a sum over
    cylinders that share one speed is the terms at the speed times sums over the geometry
    (:class:`~featherstar.hydrodynamics.arm.PinnularCrossFlowSum`).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (1 <= Re <= 2000).

    Returns
    -------
    linear, cube_root : ndarray
        ``0.94 Re`` and ``10 Re^(1/3)``.
    """
    re = np.asarray(re, dtype=float)
    return 0.94 * re, 10.0 * np.cbrt(re)


def kummel_cd_re(re: ArrayLike) -> FloatArray:
    """Kuemmel (2007) drag coefficient times Re, ``c_d Re = 0.94 Re + 10 Re^(1/3)`` (Eq 4.46).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (1 <= Re <= 2000).

    Returns
    -------
    ndarray
        ``c_d Re``.
    """
    linear, cube_root = kummel_cd_re_terms(re)
    return linear + cube_root


def lamb_drag_coefficient(re: ArrayLike) -> FloatArray:
    """Lamb (1932) drag coefficient of a cylinder in cross flow, Re < 1 (Eq 4.45).

    ``c_d = 8 pi / (Re (2 - ln Re))`` with the natural logarithm (SPEC §4).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (> 0).

    Returns
    -------
    ndarray
        ``c_d``.
    """
    re = np.asarray(re, dtype=float)
    return lamb_cd_re(re) / re


def kummel_drag_coefficient(re: ArrayLike) -> FloatArray:
    """Kuemmel (2007, p. 233) drag coefficient of a cylinder in cross flow, 1 <= Re <= 2000.

    ``c_d = 0.94 + 10 Re^(-2/3)`` (Eq 4.46).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (> 0).

    Returns
    -------
    ndarray
        ``c_d``.
    """
    re = np.asarray(re, dtype=float)
    return kummel_cd_re(re) / re


def cylinder_cross_flow_cd_re(re: ArrayLike) -> FloatArray:
    """Cross-flow ``c_d Re``: Lamb below Re = 1, Kuemmel from Re = 1 (Eq 4.45-4.46).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter (>= 0).

    Returns
    -------
    ndarray
        ``c_d Re`` (0 at Re = 0).
    """
    re = np.asarray(re, dtype=float)
    cd_re = kummel_cd_re(re)
    low = re < 1.0
    if np.any(low):
        cd_re = np.where(low, lamb_cd_re(np.where(low, re, 1.0)), cd_re)
    return cd_re


def cylinder_cross_flow_drag_coefficient(re: ArrayLike) -> FloatArray:
    """Cross-flow drag coefficient: Lamb below Re = 1, Kuemmel above (Eq 4.45-4.46).

    Parameters
    ----------
    re : array_like
        Reynolds number based on the diameter; Re <= 0 gives the value at Re = 1.

    Returns
    -------
    ndarray
        ``c_d``.
    """
    re = np.asarray(re, dtype=float)
    safe = np.where(re > 0, re, 1.0)
    return cylinder_cross_flow_cd_re(safe) / safe


#: Laminar flat-plate law ``c_d sqrt(Re) = 1.328`` (Schlichting et al. 2006, Eq 6.59).
FLAT_PLATE_CD_SQRT_RE = 1.328


def flat_plate_drag_coefficient(re: ArrayLike) -> FloatArray:
    """Laminar flat-plate skin-friction coefficient ``c_d = 1.328 / sqrt(Re)``.

    Eq 4.47 (Schlichting et al. 2006, Eq 6.59), with Re based on the length along the flow.

    Parameters
    ----------
    re : array_like
        Reynolds number based on the length along the flow (> 0).

    Returns
    -------
    ndarray
        ``c_d``.
    """
    return FLAT_PLATE_CD_SQRT_RE / np.sqrt(np.asarray(re, dtype=float))


def cylinder_cross_flow_force(u_normal: ArrayLike, diameter: float | FloatArray,
                              length: float | FloatArray, density: float,
                              kinematic_viscosity: float) -> FloatArray:
    """Signed drag [N] on a cylinder from the velocity component normal to its axis.

    ``F = -1/2 rho c_d (l d) |u| u`` with Re = |u| d / nu and c_d from Lamb (Re < 1) or
    Kuemmel (Re >= 1) (Eq 4.45, 4.46, 4.48; SPEC §4). Written as
    ``c_d u^2 = (c_d Re) u nu / d`` (:func:`cylinder_cross_flow_cd_re`) so that it is exact
    and finite at u = 0.

    Parameters
    ----------
    u_normal : array_like
        Signed velocity of the cylinder relative to the fluid, normal to its axis [m s-1].
    diameter, length : float or ndarray
        Cylinder diameter and length [m].
    density : float
        Fluid density [kg m-3].
    kinematic_viscosity : float
        [m2 s-1].

    Returns
    -------
    ndarray
        Force along the velocity component [N], opposing it.
    """
    u = np.asarray(u_normal, dtype=float)
    re = np.abs(u) * diameter / kinematic_viscosity
    return -0.5 * density * length * kinematic_viscosity * cylinder_cross_flow_cd_re(re) * u


def cylinder_axial_force(u_axial: ArrayLike, diameter: float | FloatArray,
                         length: float | FloatArray, density: float,
                         kinematic_viscosity: float) -> FloatArray:
    """Signed skin-friction drag [N] on a cylinder from the velocity along its axis.

    Flat-plate law (Eq 4.47) on the wetted area pi d l with Re = |u| l / nu:
    ``F = -1/2 rho (1.328 / sqrt(Re)) (pi d l) |u| u = -0.664 pi rho d sqrt(l nu) |u|^(1/2) u``.
    The force is linear in ``d sqrt(l)``: the sum over cylinders that share one velocity is
    the force on one of "diameter" ``sum d sqrt(l)`` and unit length.

    Parameters
    ----------
    u_axial : array_like
        Signed velocity relative to the fluid along the cylinder axis [m s-1].
    diameter, length : float or ndarray
        [m].
    density : float
        [kg m-3].
    kinematic_viscosity : float
        [m2 s-1].

    Returns
    -------
    ndarray
        Force along the axis [N], opposing the axial velocity.
    """
    u = np.asarray(u_axial, dtype=float)
    return (-0.5 * FLAT_PLATE_CD_SQRT_RE * np.pi * density * diameter
            * np.sqrt(length * kinematic_viscosity) * np.sqrt(np.abs(u)) * u)


def stokes_sphere_drag(speed: ArrayLike, diameter: float,
                       dynamic_viscosity: float) -> FloatArray:
    """Stokes (1851) drag of a sphere, ``F = 3 pi mu u d`` [N] (Eq 4.56), signed against u.

    Parameters
    ----------
    speed : array_like
        Signed velocity relative to the fluid [m s-1].
    diameter : float
        Sphere diameter [m].
    dynamic_viscosity : float
        [Pa s].

    Returns
    -------
    ndarray
        Force [N], opposing the velocity.
    """
    return -3.0 * np.pi * dynamic_viscosity * np.asarray(speed, dtype=float) * diameter
