"""Circular finite differences and moving-average smoothing over a stroke cycle.

Thesis Eq 4.27-4.29; SPEC §3. Time is axis 0; the cycle is circular (frame N+1 = frame 1).
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, FloatArray


def wrap_angle(a: ArrayLike) -> FloatArray:
    """Wrap angles into [-pi, pi).

    Parameters
    ----------
    a : array_like
        Angles [rad].

    Returns
    -------
    ndarray
        The same angles in [-pi, pi) [rad].
    """
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def circular_moving_average(values: ArrayLike, passes: int = 2) -> FloatArray:
    """3-point circular moving average applied *passes* times along axis 0 (Eq 4.29).

    Parameters
    ----------
    values : array_like, shape (n_frames, ...)
        Any quantity sampled over one stroke cycle.
    passes : int
        Number of smoothing passes (SPEC §3 ``smooth_passes``, default 2).

    Returns
    -------
    ndarray
        The smoothed values, same shape.
    """
    out = np.asarray(values, dtype=float)
    for _ in range(int(passes)):
        out = (np.roll(out, 1, axis=0) + out + np.roll(out, -1, axis=0)) / 3.0
    return out


def circular_angle_average(angles: ArrayLike, passes: int = 2) -> FloatArray:
    """Circular 3-point moving average of angles [rad] (Eq 4.29), robust to 2*pi jumps.

    Each angle is averaged with its neighbours expressed on its own branch, so a cycle whose
    last frame differs from its first by a full turn is smoothed correctly.

    Parameters
    ----------
    angles : array_like, shape (n_frames, ...)
        Angles over one stroke cycle [rad].
    passes : int
        Number of smoothing passes (SPEC §3 ``smooth_passes``, default 2).

    Returns
    -------
    ndarray
        The smoothed angles [rad], on the branches of the input.
    """
    out = np.asarray(angles, dtype=float)
    for _ in range(int(passes)):
        fwd = wrap_angle(np.roll(out, -1, axis=0) - out)
        bwd = wrap_angle(np.roll(out, 1, axis=0) - out)
        out = out + (fwd + bwd) / 3.0
    return out


def circular_central_difference(values: ArrayLike, dt: float) -> FloatArray:
    """Circular central difference (Eq 4.27): (v[t+1] - v[t-1]) / (2 dt).

    Parameters
    ----------
    values : array_like, shape (n_frames, ...)
        Any quantity sampled over one stroke cycle.
    dt : float
        Time between frames [s].

    Returns
    -------
    ndarray
        The time derivative, same shape (unit of *values* per second).
    """
    v = np.asarray(values, dtype=float)
    return (np.roll(v, -1, axis=0) - np.roll(v, 1, axis=0)) / (2.0 * dt)


def circular_angular_rate(angles: ArrayLike, dt: float) -> FloatArray:
    """Angular velocity by circular central differences of angles (Eq 4.28).

    The differences are wrapped into [-pi, pi), so a full turn between frames is no rate.

    Parameters
    ----------
    angles : array_like, shape (n_frames, ...)
        Angles over one stroke cycle [rad].
    dt : float
        Time between frames [s].

    Returns
    -------
    ndarray
        Angular velocity [rad s-1], same shape.
    """
    a = np.asarray(angles, dtype=float)
    fwd = wrap_angle(np.roll(a, -1, axis=0) - a)
    bwd = wrap_angle(a - np.roll(a, 1, axis=0))
    return (fwd + bwd) / (2.0 * dt)
