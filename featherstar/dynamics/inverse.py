"""Inverse dynamics of the arm from tip to base (thesis Sec 4.4, Eq 4.67-4.80; SPEC §5).

Every segment is a brachial with its two pinnules (or the fused cylinder). The Newton-Euler
equations of each free body (Eq 4.69-4.71, moments as true 2-D cross products r x F) are
solved from the free tip to the base. Because the distal reaction of segment i is minus the
proximal reaction of segment i+1 (Eq 4.72), the recursion is a reverse cumulative sum; it
runs vectorised over frames and segments.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import get_args

import numpy as np

from .._typing import ArrayLike, BoolArray, FloatArray, Moment, Omega
from ..kinematics import ArmKinematics
from ..morphology import VirtualCrinoid
from ..units import GRAVITY

#: Moment models of Eq 4.71 (SPEC §5): the true cross product, or the thesis's printed products.
MOMENT_MODELS = get_args(Moment)


def cross2(a: FloatArray, b: FloatArray) -> FloatArray:
    """z-component of the 2-D cross product a x b.

    Parameters
    ----------
    a, b : ndarray (..., 2)
        Vectors (broadcast together).

    Returns
    -------
    ndarray (...)
        ``a_x b_y - a_y b_x``.
    """
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def thesis_moment(r: FloatArray, force: FloatArray) -> FloatArray:
    """The moment term of Eq 4.71 as printed, ``R_x y + R_y x`` [N m].

    r = (x, y) [m] is the vector from the centre of mass to the joint and R the force [N];
    arrays with last axis 2.

    Not a moment: unlike the cross product ``x R_y - y R_x`` it changes when the axes are
    rotated, and joint work computed with it does not balance the work of the external forces.
    Kept only to reproduce the thesis's printed moments (``moment="thesis"``).

    Parameters
    ----------
    r : ndarray (..., 2)
        Centre of mass to joint [m].
    force : ndarray (..., 2)
        Joint reaction R [N].

    Returns
    -------
    ndarray (...)
        ``R_x y + R_y x`` [N m].
    """
    return force[..., 0] * r[..., 1] + force[..., 1] * r[..., 0]


def added_mass(crinoid: VirtualCrinoid, kin: ArmKinematics) -> np.ndarray:
    """Added mass of each segment [kg] = rho V |sin Phi| (Eq 4.75-4.76 corrected, SPEC §5).

    Phi is the angle between the segment axis and its acceleration; V the segment volume
    (brachial plus pinnules).

    Parameters
    ----------
    crinoid : VirtualCrinoid
        Segment volumes and water density.
    kin : ArmKinematics
        Segment axes and accelerations.

    Returns
    -------
    ndarray (n_frames, n_seg)
        Added mass [kg].
    """
    acc = kin.acceleration
    norm = np.linalg.norm(acc, axis=-1)
    sin_phi = np.abs(cross2(kin.axis, acc)) / np.where(norm > 0, norm, 1.0)
    return crinoid.water_density * crinoid.segment_volume[None, :] * sin_phi


def moment_of_inertia(crinoid: VirtualCrinoid, pose: BoolArray,
                      mass_factor: ArrayLike = 1.0) -> np.ndarray:
    """Moment of inertia of each segment about its centre [kg m2] (Eq 4.77-4.80).

    Unfolded: brachial cylinder about a transverse axis plus the pinnulars about their own
    axes (Eq 4.79); folded: the fused cylinder about a transverse axis (Eq 4.80).

    Parameters
    ----------
    crinoid : VirtualCrinoid
    pose : ndarray of bool (n_frames, n_seg)
        True where the pinnules are unfolded.
    mass_factor : array_like
        Inertial over structural mass (1 + added / in-air mass), broadcast to (n_frames, n_seg).

    Returns
    -------
    ndarray (n_frames, n_seg)
        Moment of inertia [kg m2].
    """
    rho = crinoid.organism_density
    l = crinoid.brachial_length
    m_b = rho * crinoid.brachial_volume
    r_b = crinoid.brachial_diameter / 2.0
    m_p = rho * crinoid.pinnular_volume
    r_p = crinoid.pinnular_diameter / 2.0
    unfolded = (0.25 * m_b * r_b**2 + m_b * l**2 / 12.0
                + crinoid.pinnules_per_brachial * (0.5 * m_p * r_p**2).sum(axis=1))
    m_f = rho * crinoid.segment_volume
    r_f = crinoid.fused_diameter / 2.0
    folded = 0.25 * m_f * r_f**2 + m_f * l**2 / 12.0
    return np.where(pose, unfolded, folded) * mass_factor


@dataclass(frozen=True)
class JointLoads:
    """Joint reactions of one arm over the cycle (body frame).

    Attributes
    ----------
    force : ndarray (n_frames, n_seg, 2)
        Force [N] exerted on segment i at its proximal joint by segment i-1 (the body for
        i = 0).
    moment : ndarray (n_frames, n_seg)
        Net muscle moment [N m] at the proximal joint of segment i, acting on segment i.
    mass : ndarray (n_frames, n_seg)
        Inertial mass used [kg].
    """

    force: np.ndarray
    moment: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray


def inverse_dynamics(kin: ArmKinematics, crinoid: VirtualCrinoid, fluid_force: ArrayLike,
                     pose: BoolArray, *, added_mass_on: bool = True,
                     moment: Moment = "cross") -> JointLoads:
    """Joint forces and moments from tip to base (Eq 4.69-4.72, SPEC §5).

    Per segment: ``R_p + R_d + D + F_g = m a`` and
    ``M_p + M_d + r_p x R_p + r_d x R_d = I alpha`` with ``R_d = -R_p(i+1)``,
    ``M_d = -M_p(i+1)`` and nothing beyond the tip. m is the mass in air plus the added mass;
    F_g is the weight in water (along -y).

    Parameters
    ----------
    kin : ArmKinematics
    crinoid : VirtualCrinoid
    fluid_force : ndarray (n_frames, n_seg, 2)
        Hydrodynamic force on each segment [N] (brachial plus pinnules).
    pose : ndarray of bool (n_frames, n_seg)
        Pinnule state (for the moment of inertia).
    added_mass_on : bool
        Include the added mass (Sec 4.4.1).
    moment : {"cross", "thesis"}
        ``"cross"`` (SPEC §5): moments of the joint reactions as true cross products r x R;
        ``"thesis"``: Eq 4.71 as printed (:func:`thesis_moment`), a reproduction device that
        breaks the work balance.

    Returns
    -------
    JointLoads
        Proximal joint forces [N] and moments [N m], segment masses [kg] and moments of
        inertia [kg m2], per frame and segment.
    """
    if moment not in MOMENT_MODELS:
        from ..errors import InputError

        raise InputError(f"unknown value {moment!r}", variable="moment",
                         fix=f"use one of {', '.join(MOMENT_MODELS)}")
    m_air = crinoid.organism_density * crinoid.segment_volume[None, :]
    m_add = added_mass(crinoid, kin) if added_mass_on else 0.0
    mass = np.broadcast_to(m_air + m_add, kin.angle.shape)
    inertia = moment_of_inertia(crinoid, pose, mass / m_air)
    weight = crinoid.density_excess * crinoid.segment_volume * GRAVITY
    gravity = np.zeros_like(kin.velocity)
    gravity[..., 1] = -weight
    load = mass[..., None] * kin.acceleration - np.asarray(fluid_force) - gravity
    # proximal reactions: reverse cumulative sum of (m a - D - F_g) from the tip (Eq 4.69-4.70)
    R_p = np.flip(np.cumsum(np.flip(load, axis=1), axis=1), axis=1)
    R_next = np.concatenate([R_p[:, 1:], np.zeros_like(R_p[:, :1])], axis=1)  # = -R_d
    half = 0.5 * kin.length[None, :, None] * kin.axis
    r_p, r_d = -half, half
    # Eq 4.71: M_p = I alpha - M_d - r_p x R_p - r_d x R_d (with R_d = -R_next)
    arm_moment = cross2 if moment == "cross" else thesis_moment
    term = inertia * kin.alpha - arm_moment(r_p, R_p) + arm_moment(r_d, R_next)
    M_p = np.flip(np.cumsum(np.flip(term, axis=1), axis=1), axis=1)
    return JointLoads(force=R_p, moment=M_p, mass=np.asarray(mass), inertia=inertia)


def joint_angular_velocity(kin: ArmKinematics, omega: Omega = "joint") -> np.ndarray:
    """Angular velocity used for joint power [rad s-1] (SPEC §5).

    Parameters
    ----------
    kin : ArmKinematics
        Segment angular velocities.
    omega : {"joint", "segment"}
        ``"joint"``: omega_i - omega_(i-1) with omega_(-1) = 0 (the body does not rotate),
        Winter (2009); ``"segment"``: the segment's own omega, Eq 4.81 as printed.

    Returns
    -------
    ndarray (n_frames, n_seg)
        Angular velocity [rad s-1].
    """
    if omega == "segment":
        return kin.omega
    if omega == "joint":
        return np.diff(kin.omega, axis=1, prepend=0.0)
    from ..errors import InputError

    raise InputError(f"unknown value {omega!r}", variable="omega", fix="use joint or segment")
