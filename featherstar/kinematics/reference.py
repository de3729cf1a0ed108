"""The reference stroke: a parametric arm model fitted to the published kinematic descriptors.

See SPEC §3 ("Reference stroke") and thesis Sec 5.2, Fig 5.7-5.9.

The thesis's tracked points are not published. The tangent angle of the arm along its arc
length s at time t is

    theta(s, t) = theta_m + c0 s/L + A(s) cos(2 pi (w(t/T) - lambda (s/L)^q)),
    A(s) = A0 + (A1 - A0) (s/L)^r,

with w a smooth monotone phase warp that gives the backward sweep (w in [0, 1/2]) a
fraction p of the cycle: w is the inverse of tau(w) = w + beta (1 - cos 2 pi w) / (2 pi),
beta = pi (p - 1/2), which is smooth and periodic and monotone for |p - 1/2| < 1/pi.
The arm is integrated from the base, sampled at 15 fps over one cycle of 29 frames, written
out as a tracked-points file, and analysed through the same pipeline as a user's tracks.

This module holds the kinematic model and its descriptors only; the fit, which needs the
hydrodynamics for its thrust and speed targets, lives next to the locomotion chain
(:mod:`featherstar.locomotion.stroke_fit`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError
from .model import ArmKinematics
from .points import TrackedArm

#: Published descriptors of the mean stroke (thesis Sec 5.2; SPEC §3), SI units.
DESCRIPTORS = {
    "lateral_velocity_max": 0.05,  # m s-1, outward extension
    "lateral_velocity_min": -0.08,  # m s-1, inward retraction
    "backward_velocity_min": -0.14,  # m s-1, power stroke
    "forward_velocity_max": 0.12,  # m s-1, recovery stroke
    "acceleration_max": 0.40,  # m s-2, "within about +-40 cm s-2"
    "angular_velocity_max": 4.0,  # rad s-1, near the tip
    "power_stroke_fraction": 0.40,  # share of the cycle
    "non_thrusting_fraction": 0.10,  # proximal share of the arm that never thrusts
}
#: Scale of each descriptor's residual in the fit.
DESCRIPTOR_SCALES = {
    "lateral_velocity_max": 0.01,
    "lateral_velocity_min": 0.01,
    "backward_velocity_min": 0.01,
    "forward_velocity_max": 0.01,
    "acceleration_max": 0.05,
    "angular_velocity_max": 0.5,
    "power_stroke_fraction": 0.03,
    "non_thrusting_fraction": 0.03,
}
#: Published net thrust of the mean stroke at zero speed (Sec 5.3, Tab 5.5) [N]; an optional
#: calibration target of the fit (``calibrate_thrust``), see docs/decisions.md.
THRUST_TARGET = 13.72e-3
THRUST_SCALE = 0.2e-3
#: Swimming speed at which the thrust-related descriptors are evaluated (Tab 5.3) [m s-1].
REFERENCE_SPEED = 0.0363
FRAMES = 29
FPS = 15.0
ARM_LENGTH = 0.140
N_POINTS = 21


@dataclass(frozen=True)
class StrokeParameters:
    """Parameters of the parametric stroke (angles in rad)."""

    theta_m: float = -0.3
    c0: float = -0.6
    A0: float = 0.8
    A1: float = 1.1
    lam: float = 0.25
    q: float = 1.0
    r: float = 1.0
    p: float = 0.4

    def as_array(self) -> FloatArray:
        """The parameters as an array, in field order.

        Returns
        -------
        ndarray (8,)
        """
        return np.array([getattr(self, f.name) for f in fields(self)])

    @classmethod
    def from_array(cls, x: ArrayLike) -> StrokeParameters:
        """Parameters from an array in field order (inverse of :meth:`as_array`).

        Parameters
        ----------
        x : array_like (8,)
            Values in field order.

        Returns
        -------
        StrokeParameters
        """
        return cls(*(float(v) for v in np.asarray(x, dtype=float).ravel()))

    def as_dict(self) -> dict[str, float]:
        """The parameters by field name.

        Returns
        -------
        dict
            ``{field: value}``.
        """
        return asdict(self)


LOWER = StrokeParameters(-1.5, -3.0, 0.05, 0.05, -1.0, 0.3, 0.2, 0.5 - 0.95 / np.pi)
UPPER = StrokeParameters(1.5, 3.0, 2.0, 2.5, 1.0, 4.0, 5.0, 0.5 + 0.95 / np.pi)


def phase_warp(tau: ArrayLike, p: float, iterations: int = 30) -> FloatArray:
    """Monotone periodic phase warp w(tau) with w(p) = 1/2 (see module docstring).

    Parameters
    ----------
    tau : array_like
        Phase of the cycle, t / T.
    p : float
        Fraction of the cycle spent in w in [0, 1/2] (the backward sweep at the arm base).
    iterations : int
        Newton steps of the inversion.

    Returns
    -------
    ndarray
        Warped phase w, same shape as *tau* (whole cycles kept).

    Raises
    ------
    InputError
        When |p - 1/2| >= 1/pi (the warp would not be monotone).
    """
    if abs(p - 0.5) >= 1.0 / np.pi:
        raise InputError(f"power-stroke fraction {p} outside the warp's range", variable="p")
    beta = np.pi * (p - 0.5)
    tau = np.asarray(tau, dtype=float)
    base = np.floor(tau)
    frac = tau - base
    w = frac.copy()
    for _ in range(iterations):  # Newton on tau(w) - frac = 0; tau'(w) >= 1 - |beta| > 0
        g = w + beta * (1.0 - np.cos(2 * np.pi * w)) / (2 * np.pi) - frac
        w = w - g / (1.0 + beta * np.sin(2 * np.pi * w))
    return base + w


def tangent_angle(params: StrokeParameters, s_frac: ArrayLike, tau: ArrayLike) -> FloatArray:
    """Tangent angle theta(s, t) [rad] of the parametric arm (SPEC §3).

    Parameters
    ----------
    params : StrokeParameters
    s_frac : array_like
        Position along the arm s / L.
    tau : array_like
        Phase t / T; broadcast against s_frac.

    Returns
    -------
    ndarray
        Tangent angle [rad] from the x axis, the broadcast shape.
    """
    x = np.asarray(s_frac, dtype=float)
    amp = params.A0 + (params.A1 - params.A0) * x**params.r
    phase = phase_warp(tau, params.p) - params.lam * x**params.q
    return params.theta_m + params.c0 * x + amp * np.cos(2 * np.pi * phase)


def stroke_points(params: StrokeParameters, *, frames: int = FRAMES, arm_length: float = ARM_LENGTH,
                  n_points: int = N_POINTS, substeps: int = 40) -> FloatArray:
    """Arm points [m] of the parametric stroke, shape (frames, n_points, 2), base at origin.

    The tangent angle is integrated along the arc length with the trapezoidal rule on
    ``substeps`` sub-intervals between tracked points.

    Parameters
    ----------
    params : StrokeParameters
        The stroke's shape parameters.
    frames : int
        Frames of the cycle.
    arm_length : float
        Arm length [m].
    n_points : int
        Tracked points along the arm (base and tip included).
    substeps : int
        Integration sub-intervals between two tracked points.

    Returns
    -------
    ndarray (frames, n_points, 2)
        Points [m], the base at the origin.
    """
    n_fine = (n_points - 1) * substeps + 1
    s = np.linspace(0.0, 1.0, n_fine)
    tau = np.arange(frames)[:, None] / frames
    theta = tangent_angle(params, s[None, :], tau)
    ds = arm_length / (n_fine - 1)
    dx = 0.5 * (np.cos(theta[:, 1:]) + np.cos(theta[:, :-1])) * ds
    dy = 0.5 * (np.sin(theta[:, 1:]) + np.sin(theta[:, :-1])) * ds
    xy = np.stack([np.concatenate([np.zeros((frames, 1)), np.cumsum(dx, 1)], 1),
                   np.concatenate([np.zeros((frames, 1)), np.cumsum(dy, 1)], 1)], axis=-1)
    return xy[:, ::substeps]


def stroke_arm(params: StrokeParameters, *, fps: float = FPS, **kwargs: Any) -> TrackedArm:
    """The parametric stroke as a :class:`TrackedArm` (one right arm, id "R").

    Parameters
    ----------
    params : StrokeParameters
        The stroke's shape parameters.
    fps : float
        Frame rate of the recording [s-1].
    **kwargs
        ``frames``, ``arm_length``, ``n_points``, ``substeps`` of :func:`stroke_points`.

    Returns
    -------
    TrackedArm
    """
    xy = stroke_points(params, **kwargs)
    return TrackedArm(arm="R", frames=np.arange(xy.shape[0]), xy=xy, fps=float(fps))


def _soft_step(x: FloatArray, width: float) -> FloatArray:
    return 0.5 * (1.0 + np.tanh(x / width))


def stroke_descriptors(kin: ArmKinematics, *, speed: float = REFERENCE_SPEED,
                       unfold_ratio: float = 0.6, soft: bool = False) -> dict[str, float]:
    """Kinematic descriptors of an arm's kinematics, comparable with :data:`DESCRIPTORS`.

    Parameters
    ----------
    kin : ArmKinematics
    speed : float
        Swimming speed [m s-1] for the thrust-related descriptors (power-stroke fraction:
        frames where more than 40 % of the brachials can thrust, Sec 5.2; non-thrusting
        fraction: the proximal share of the arm that never meets the unfold condition).
    unfold_ratio : float
        Pinnule unfold ratio of the thrust condition (Sec 4.2.3: 0.6).
    soft : bool
        Smooth (tanh) versions of the counting descriptors, for fitting.

    Returns
    -------
    dict
        The descriptors of :data:`DESCRIPTORS` and ``angular_velocity_peak_position``
        (velocities m s-1, acceleration m s-2, angular velocity rad s-1, fractions and
        positions 0-1).
    """
    u = kin.velocity
    rel_back = -(u[..., 1] + speed)
    margin = rel_back - unfold_ratio * np.abs(u[..., 0])
    pos = kin.arm_position
    if soft:
        thrusting = _soft_step(margin, 0.004)
        share = thrusting.mean(axis=1)
        power_fraction = float(_soft_step(share - 0.4, 0.03).mean())
        best = margin.max(axis=0)  # best margin of each segment over the cycle
        never = _soft_step(-best, 0.004)
        non_thrusting = float((never * kin.length).sum() / kin.length.sum())
    else:
        thrusting = margin > 0
        power_fraction = float((thrusting.mean(axis=1) > 0.4).mean())
        ever = thrusting.any(axis=0)
        first = int(np.argmax(ever)) if ever.any() else ever.size
        non_thrusting = float(kin.length[:first].sum() / kin.length.sum())
    k_peak = np.unravel_index(np.argmax(np.abs(kin.omega)), kin.omega.shape)
    return {
        "lateral_velocity_max": float(u[..., 0].max()),
        "lateral_velocity_min": float(u[..., 0].min()),
        "backward_velocity_min": float(u[..., 1].min()),
        "forward_velocity_max": float(u[..., 1].max()),
        "acceleration_max": float(np.abs(kin.acceleration).max()),
        "angular_velocity_max": float(np.abs(kin.omega).max()),
        "angular_velocity_peak_position": float(pos[k_peak[1]]),
        "power_stroke_fraction": power_fraction,
        "non_thrusting_fraction": non_thrusting,
    }


def descriptor_residuals(kin: ArmKinematics) -> dict[str, dict[str, float | str | None]]:
    """Measured descriptors next to their published targets.

    Parameters
    ----------
    kin : ArmKinematics
        Kinematics of the stroke at its recorded frame rate.

    Returns
    -------
    dict
        Per descriptor ``target``, ``model`` and ``residual`` (model - target); the peak
        position has a textual target (">= 0.75") and no residual.
    """
    d = stroke_descriptors(kin)
    out: dict[str, dict[str, float | str | None]] = {
        n: {"target": DESCRIPTORS[n], "model": d[n], "residual": d[n] - DESCRIPTORS[n]}
        for n in DESCRIPTORS}
    out["angular_velocity_peak_position"] = {"target": ">= 0.75",
                                             "model": d["angular_velocity_peak_position"]}
    return out
