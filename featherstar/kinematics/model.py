"""Segment kinematics of one arm over a stroke cycle (thesis Sec 4.2.1, Eq 4.26-4.29; SPEC §3)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError
from .derivatives import (
    circular_angle_average,
    circular_angular_rate,
    circular_central_difference,
    circular_moving_average,
)
from .points import MIN_FRAMES, TrackedArm
from .spline import fit_arm_splines, segment_angles, slice_arm


@dataclass(frozen=True)
class ArmKinematics:
    """Positions, orientations and their time derivatives of every segment of one arm.

    Body frame: x lateral (outward positive for a right arm), y along the oral-aboral axis
    (swimming direction positive), origin at the arm base. Time is axis 0 (circular).

    Attributes
    ----------
    dt : float
        Time between frames [s].
    length : ndarray (n_seg,)
        Segment (brachial) lengths [m].
    slicing_points : ndarray (n_frames, n_seg + 1, 2)
        Unsmoothed joint positions from the spline slicing [m].
    centre : ndarray (n_frames, n_seg, 2)
        Smoothed segment centres [m] (Eq 4.26, 4.29).
    angle : ndarray (n_frames, n_seg)
        Smoothed segment orientation [rad] from +x, counter-clockwise.
    velocity, acceleration : ndarray (n_frames, n_seg, 2)
        Centre velocity [m s-1] and acceleration [m s-2] (Eq 4.27).
    omega, alpha : ndarray (n_frames, n_seg)
        Angular velocity [rad s-1] and acceleration [rad s-2] (Eq 4.28).
    smooth_passes : int
        Moving-average passes used.
    """

    dt: float
    length: np.ndarray
    slicing_points: np.ndarray
    centre: np.ndarray
    angle: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    smooth_passes: int = 2

    @property
    def n_frames(self) -> int:
        """Number of frames of the cycle."""
        return int(self.angle.shape[0])

    @property
    def n_segments(self) -> int:
        """Number of segments (brachials) of the arm."""
        return int(self.angle.shape[1])

    @property
    def fps(self) -> float:
        """Frame rate [frames s-1] = 1 / dt."""
        return 1.0 / self.dt

    @property
    def period(self) -> float:
        """Stroke-cycle period [s]."""
        return self.n_frames * self.dt

    @property
    def frequency(self) -> float:
        """Stroke frequency [Hz]."""
        return 1.0 / self.period

    @property
    def axis(self) -> FloatArray:
        """Unit vectors along each segment, shape (n_frames, n_seg, 2)."""
        return np.stack([np.cos(self.angle), np.sin(self.angle)], axis=-1)

    @property
    def arm_position(self) -> FloatArray:
        """Relative position s/L of each segment centre along the arm, shape (n_seg,)."""
        cum = np.cumsum(self.length)
        return (cum - self.length / 2.0) / cum[-1]

    def with_frame_rate(self, fps: float) -> ArmKinematics:
        """The same frames replayed at *fps* frames s-1 (Sec 4.6, Tab 4.4).

        All derivatives are linear in 1/dt, so velocities scale with fps and accelerations
        with fps squared; this equals recomputing the kinematics with the new time step.

        Parameters
        ----------
        fps : float
            Replay frame rate [s-1] (> 0).

        Returns
        -------
        ArmKinematics
            The same positions and angles with the rescaled time step and derivatives.
        """
        if not np.isfinite(fps) or fps <= 0:
            raise InputError(f"frame rate must be positive, got {fps}", variable="fps")
        k = fps * self.dt
        return replace(self, dt=1.0 / fps, velocity=self.velocity * k,
                       acceleration=self.acceleration * k**2, omega=self.omega * k,
                       alpha=self.alpha * k**2)


def kinematics_from_positions(slicing_points: ArrayLike, lengths: ArrayLike, dt: float, *,
                              smooth_passes: int = 2) -> ArmKinematics:
    """Derive segment kinematics from joint positions over a cycle (Eq 4.26-4.29; SPEC §3).

    Positions and angles are smoothed with *smooth_passes* circular 3-point moving averages,
    velocities are central differences of the smoothed values and are smoothed again,
    accelerations are central differences of the smoothed velocities.

    Parameters
    ----------
    slicing_points : array_like (n_frames, n_seg + 1, 2)
        Joint positions [m].
    lengths : array_like (n_seg,)
        Segment lengths [m].
    dt : float
        Time between frames [s].
    smooth_passes : int
        Moving-average passes (0 disables smoothing).

    Returns
    -------
    ArmKinematics
        Centres, angles and their first and second time derivatives per segment and frame.

    Raises
    ------
    InputError
        Fewer than :data:`MIN_FRAMES` frames, or a non-positive time step.
    """
    S = np.asarray(slicing_points, dtype=float)
    if S.shape[0] < MIN_FRAMES:
        raise InputError(f"a cycle of {S.shape[0]} frames is too short (at least {MIN_FRAMES})",
                         variable="frame")
    if not np.isfinite(dt) or dt <= 0:
        raise InputError(f"time step must be positive, got {dt}", variable="dt")
    centre = circular_moving_average(0.5 * (S[:, 1:] + S[:, :-1]), smooth_passes)
    angle = circular_angle_average(segment_angles(S), smooth_passes)
    velocity = circular_moving_average(circular_central_difference(centre, dt), smooth_passes)
    acceleration = circular_central_difference(velocity, dt)
    omega = circular_moving_average(circular_angular_rate(angle, dt), smooth_passes)
    alpha = circular_central_difference(omega, dt)
    return ArmKinematics(dt=float(dt), length=np.asarray(lengths, dtype=float),
                         slicing_points=S, centre=centre, angle=angle, velocity=velocity,
                         acceleration=acceleration, omega=omega, alpha=alpha,
                         smooth_passes=int(smooth_passes))


def positions_from_angles(angles: ArrayLike, lengths: ArrayLike,
                          base: ArrayLike = (0.0, 0.0)) -> FloatArray:
    """Joint positions of a chain of segments from their orientations and lengths.

    Parameters
    ----------
    angles : array_like (n_frames, n_seg)
        Segment orientations [rad] from the x axis.
    lengths : array_like (n_seg,)
        Segment lengths [m].
    base : array_like (2,)
        Position of the first joint [m].

    Returns
    -------
    ndarray (n_frames, n_seg + 1, 2)
        Joint positions [m], the first joint at *base*.
    """
    a = np.asarray(angles, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    steps = lengths[None, :, None] * np.stack([np.cos(a), np.sin(a)], axis=-1)
    S = np.concatenate([np.zeros((a.shape[0], 1, 2)), np.cumsum(steps, axis=1)], axis=1)
    return S + np.asarray(base, dtype=float)


def kinematics_from_angles(angles: ArrayLike, lengths: ArrayLike, dt: float, *,
                           smooth_passes: int = 2, base: ArrayLike = (0.0, 0.0)
                           ) -> ArmKinematics:
    """Rebuild positions from segment angles and derive the kinematics (Sec 4.2.2, SPEC §3).

    Used after cycle averaging, where angles are averaged and positions rebuilt.

    Parameters
    ----------
    angles : array_like (n_frames, n_seg)
        Segment orientations [rad].
    lengths : array_like (n_seg,)
        Segment lengths [m].
    dt : float
        Time between frames [s].
    smooth_passes : int
        Moving-average passes (SPEC §3).
    base : array_like (2,)
        Position of the first joint [m].

    Returns
    -------
    ArmKinematics
    """
    return kinematics_from_positions(positions_from_angles(angles, lengths, base), lengths, dt,
                                     smooth_passes=smooth_passes)


def mean_arm_length(arm: TrackedArm, *, smoothing: float = 1e-4) -> float:
    """Mean spline length of a tracked arm over its frames (Eq 4.30 for one arm).

    Parameters
    ----------
    arm : TrackedArm
        Tracked points of one cycle [m].
    smoothing : float
        Spline smoothing weight (see :func:`fit_arm_splines`).

    Returns
    -------
    float
        Length [m].
    """
    return float(fit_arm_splines(arm.xy, smoothing=smoothing).length.mean())


def arm_kinematics(arm: TrackedArm, brachial_lengths: ArrayLike, *, fps: float | None = None,
                   smooth_passes: int = 2, smoothing: float = 1e-4) -> ArmKinematics:
    """Kinematics of a tracked arm: spline fit, scale to the mean length, slice, differentiate.

    Parameters
    ----------
    arm : TrackedArm
        Tracked points of one cycle.
    brachial_lengths : array_like (n_seg,)
        Brachial lengths [m] (from the virtual crinoid built for the arm's mean length).
    fps : float, optional
        Frame rate [s-1]; default the recording's.
    smooth_passes : int
        Moving-average passes (SPEC §3).
    smoothing : float
        Spline smoothing weight (see :func:`fit_arm_splines`).

    Returns
    -------
    ArmKinematics
        Kinematics of the arm sliced into the brachials.
    """
    splines = fit_arm_splines(arm.xy, smoothing=smoothing)
    splines = splines.scaled(np.full(splines.n_frames, splines.length.mean()))
    S = slice_arm(splines, brachial_lengths)
    rate = arm.fps if fps is None else float(fps)
    return kinematics_from_positions(S, brachial_lengths, 1.0 / rate, smooth_passes=smooth_passes)
