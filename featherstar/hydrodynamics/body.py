"""Drag of the passive body parts: calyx, cirri and primibrachials.

Thesis Sec 4.3.7-4.3.8, Eq 4.56-4.57, 4.60; SPEC §2, §4.
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..morphology import VirtualCrinoid
from .drag import cylinder_axial_force, cylinder_cross_flow_force, stokes_sphere_drag


def calyx_drag(crinoid: VirtualCrinoid, speed: ArrayLike) -> FloatArray:
    """Stokes drag of the calyx sphere (Eq 4.56).

    Parameters
    ----------
    crinoid : VirtualCrinoid
        Calyx diameter and water viscosity.
    speed : array_like
        Swimming speed [m s-1].

    Returns
    -------
    ndarray
        Drag [N], positive against the motion.
    """
    return -stokes_sphere_drag(speed, crinoid.calyx_diameter, crinoid.dynamic_viscosity)


def cirri_drag(crinoid: VirtualCrinoid, speed: ArrayLike) -> FloatArray:
    """Drag of all cirri [N] along the swimming axis (Eq 4.60).

    Each cirral is a cylinder at ``cirri_angle`` to the oral-aboral axis: the flow splits into
    an axial part ``v cos(angle)`` (flat-plate friction) and a normal part ``v sin(angle)``
    (Lamb/Kuemmel); lateral components of the ring of cirri cancel.

    Parameters
    ----------
    crinoid : VirtualCrinoid
        Cirri count, angle and cirral geometry, water properties.
    speed : array_like
        Swimming speed [m s-1].

    Returns
    -------
    ndarray
        Drag [N], positive against the motion.
    """
    v = np.asarray(speed, dtype=float)[..., None]
    b = crinoid.cirri_angle
    rho, nu = crinoid.water_density, crinoid.kinematic_viscosity
    l, d = crinoid.cirral_length, crinoid.cirral_diameter
    axial = -cylinder_axial_force(v * np.cos(b), d, l, rho, nu) * np.cos(b)
    normal = -cylinder_cross_flow_force(v * np.sin(b), d, l, rho, nu) * np.sin(b)
    return crinoid.cirri * (axial + normal).sum(axis=-1)


def primibrachial_drag(crinoid: VirtualCrinoid, speed: ArrayLike) -> FloatArray:
    """Drag of the primibrachials: cylinders lying across the flow (Eq 4.57, 6 F_pri).

    Parameters
    ----------
    crinoid : VirtualCrinoid
        Primibrachial count and geometry, water properties.
    speed : array_like
        Swimming speed [m s-1].

    Returns
    -------
    ndarray
        Drag [N], positive against the motion.
    """
    f = cylinder_cross_flow_force(speed, crinoid.primibrachial_diameter,
                                  crinoid.primibrachial_length, crinoid.water_density,
                                  crinoid.kinematic_viscosity)
    return -crinoid.primibrachials * f


def body_drag(crinoid: VirtualCrinoid, speed: ArrayLike) -> FloatArray:
    """Total passive-body drag [N] (calyx + cirri + primibrachials) at swimming speed [m s-1].

    Parameters
    ----------
    crinoid : VirtualCrinoid
        The crinoid and its water.
    speed : array_like
        Swimming speed [m s-1].

    Returns
    -------
    ndarray
        Drag [N], positive for positive speed (it opposes the motion).
    """
    return calyx_drag(crinoid, speed) + cirri_drag(crinoid, speed) + primibrachial_drag(
        crinoid, speed)
