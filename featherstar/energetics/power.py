"""Joint power, energy per hour and the work balance of the arm.

Thesis Sec 4.5, Eq 4.81-4.84; SPEC §5.
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, Omega
from ..dynamics import JointLoads, joint_angular_velocity
from ..kinematics import ArmKinematics
from ..units import joule_per_s_to_cal_per_h


def joint_power(loads: JointLoads, kin: ArmKinematics, omega: Omega = "joint") -> np.ndarray:
    """Mechanical power at every joint and frame, ``P = |M omega|`` [W] (Eq 4.81, SPEC §5).

    Parameters
    ----------
    loads : JointLoads
        Joint moments from :func:`featherstar.dynamics.inverse_dynamics`.
    kin : ArmKinematics
    omega : {"joint", "segment"}
        Joint angular velocity omega_i - omega_(i-1) (default) or the segment's own omega.

    Returns
    -------
    ndarray (n_frames, n_joints)
        Power [W].
    """
    return np.abs(loads.moment * joint_angular_velocity(kin, omega))


def energy_per_hour(power: ArrayLike, arms: int, muscle_efficiency: float = 0.25) -> float:
    """Metabolic energy of swimming [cal h-1] (Eq 4.84 in cal, SPEC §5).

    ``E = arms * mean_over_cycle(sum_joints P) * 3600 / 4.1868 / eta``.

    Parameters
    ----------
    power : ndarray (n_frames, n_joints)
        Joint power of one arm [W].
    arms : int
        Number of arms.
    muscle_efficiency : float
        Muscle efficiency eta (Hill 1950: 0.25).

    Returns
    -------
    float
        Energy [cal h-1].
    """
    mean_w = float(np.asarray(power).sum(axis=1).mean())
    return float(joule_per_s_to_cal_per_h(arms * mean_w / muscle_efficiency))


def work_balance(loads: JointLoads, kin: ArmKinematics, fluid_force: ArrayLike,
                 gravity_force: ArrayLike) -> dict:
    """Work over one cycle in the body frame (SPEC §5 check).

    For constant segment masses the joint work equals minus the external work (kinetic
    energy returns to its start over a cycle).

    Parameters
    ----------
    loads : JointLoads
        Joint moments from :func:`featherstar.dynamics.inverse_dynamics`.
    kin : ArmKinematics
        Segment velocities and angular velocities.
    fluid_force, gravity_force : ndarray (n_frames, n_seg, 2)
        External forces on each segment [N].

    Returns
    -------
    dict
        ``joint_work_J`` (signed, with the joint omega: ``sum M_p (omega_i - omega_(i-1))
        dt``), ``external_work_J`` (fluid and gravity forces along the body-frame
        velocities) and ``residual`` (their relative misfit).
    """
    dt = kin.dt
    joint = float((loads.moment * joint_angular_velocity(kin, "joint")).sum() * dt)
    ext = np.asarray(fluid_force) + np.asarray(gravity_force)
    external = float(np.einsum("fsc,fsc->", ext, kin.velocity) * dt)
    scale = max(abs(joint), abs(external), 1e-300)
    return {"joint_work_J": joint, "external_work_J": external,
            "residual": (joint + external) / scale}
