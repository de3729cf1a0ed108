"""Arm curves: smoothing cubic B-splines fitted to every frame, and their slicing into brachials.

Parametric cubic B-splines are fitted to every frame at once and sliced into brachials by arc
length (thesis Sec 4.2, Eq 4.24-4.26; SPEC §3).

All frames of an arm are fitted in one batched solve: each frame's points are parameterised
by normalised cumulative chord length, the cubic B-spline basis (``scipy.interpolate.BSpline``)
is evaluated at all parameters at once, and the penalised least-squares normal equations
(P-splines, Eilers & Marx 1996) are solved for every frame with one ``numpy.linalg.solve``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy.interpolate import BSpline

from .._typing import ArrayLike, FloatArray
from ..errors import InputError

DEGREE = 3
_GAUSS_X, _GAUSS_W = leggauss(5)


def _knots(n_basis: int) -> FloatArray:
    inner = np.linspace(0.0, 1.0, n_basis - DEGREE + 1)
    return np.concatenate([np.zeros(DEGREE), inner, np.ones(DEGREE)])


def _basis(knots: FloatArray, u: ArrayLike, nu: int = 0) -> FloatArray:
    """B-spline basis (or its nu-th derivative) at parameters u: shape u.shape + (n_basis,)."""
    nb = knots.size - DEGREE - 1
    spl = BSpline(knots, np.eye(nb), DEGREE, extrapolate=True)
    if nu:
        spl = spl.derivative(nu)
    flat = np.clip(np.asarray(u, dtype=float).ravel(), 0.0, 1.0)
    return spl(flat).reshape(*np.shape(u), nb)


@dataclass(frozen=True)
class ArmSplines:
    """Cubic B-spline arm curves r_f(u), u in [0, 1], for every frame f.

    Attributes
    ----------
    knots : ndarray (n_basis + 4,)
        Clamped uniform knot vector shared by all frames.
    coef : ndarray (n_frames, n_basis, 2)
        Control points [m].
    u_table, s_table : ndarray (n_table,), (n_frames, n_table)
        Parameter / arc-length table [m] used to invert s(u).
    """

    knots: np.ndarray
    coef: np.ndarray
    u_table: np.ndarray
    s_table: np.ndarray

    @property
    def n_frames(self) -> int:
        """Number of frames (curves)."""
        return int(self.coef.shape[0])

    @property
    def length(self) -> FloatArray:
        """Arc length of each frame's curve [m] (Eq 4.24)."""
        return self.s_table[:, -1]

    def points(self, u: ArrayLike) -> FloatArray:
        """Curve points at spline parameters.

        Parameters
        ----------
        u : array_like (n_frames, k)
            Parameters in [0, 1] per frame.

        Returns
        -------
        ndarray (n_frames, k, 2)
            Points [m].
        """
        return np.einsum("fkb,fbc->fkc", _basis(self.knots, u), self.coef)

    def tangents(self, u: ArrayLike) -> FloatArray:
        """Derivative dr/du of the curves at spline parameters.

        Parameters
        ----------
        u : array_like (n_frames, k)
            Parameters in [0, 1] per frame.

        Returns
        -------
        ndarray (n_frames, k, 2)
            dr/du [m].
        """
        return np.einsum("fkb,fbc->fkc", _basis(self.knots, u, 1), self.coef)

    def _speed(self, u: ArrayLike) -> FloatArray:
        return np.linalg.norm(self.tangents(u), axis=-1)

    def arc_length(self, u: ArrayLike) -> FloatArray:
        """Arc length s(u) from the base (Eq 4.24).

        Parameters
        ----------
        u : array_like (n_frames, k)
            Parameters, clipped to [0, 1].

        Returns
        -------
        ndarray (n_frames, k)
            Arc length [m] (Gauss-Legendre from the nearest table node).
        """
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        i = np.clip(np.searchsorted(self.u_table, u, side="right") - 1, 0, self.u_table.size - 2)
        u0 = self.u_table[i]
        s0 = np.take_along_axis(self.s_table, i, axis=1)
        half = (u - u0) / 2.0
        nodes = u0[..., None] + half[..., None] * (_GAUSS_X + 1.0)
        speed = self._speed(nodes.reshape(u.shape[0], -1)).reshape(nodes.shape)
        return s0 + half * (speed * _GAUSS_W).sum(axis=-1)

    def parameter_at(self, s: ArrayLike, tol: float = 1e-9, max_iter: int = 8) -> FloatArray:
        """Parameters u where the arc length equals s [m], shape (n_frames, k).

        Initial guess from the arc-length table, then Newton iterations on s(u) - s = 0 until
        the arc-length residual is below *tol* [m] (the thesis asks 1e-6 m, Sec 4.2.1).

        Parameters
        ----------
        s : array_like (k,) or (n_frames, k)
            Arc lengths [m], clipped to each curve's length.
        tol : float
            Arc-length tolerance [m].
        max_iter : int
            Newton iterations at most.

        Returns
        -------
        ndarray (n_frames, k)
            Parameters u in [0, 1].
        """
        s = np.asarray(s, dtype=float)
        if s.ndim == 1:
            s = np.broadcast_to(s, (self.n_frames, s.size))
        # batched inverse interpolation: offset each frame's arc lengths so that a single
        # np.interp serves all frames (only xp must increase; fp is the tiled u table)
        s = np.clip(s, 0.0, self.length[:, None])
        span = self.length.max() * 2.0 + 1.0
        offset = np.arange(self.n_frames)[:, None] * span
        u = np.interp((s + offset).ravel(), (self.s_table + offset).ravel(),
                      np.tile(self.u_table, self.n_frames)).reshape(s.shape)
        for _ in range(max_iter):
            resid = self.arc_length(u) - s
            if np.max(np.abs(resid)) < tol:
                break
            u = np.clip(u - resid / np.maximum(self._speed(u), 1e-12), 0.0, 1.0)
        return u

    def at_arc_length(self, s: ArrayLike) -> FloatArray:
        """Curve points at arc lengths from the base.

        Parameters
        ----------
        s : array_like (k,) or (n_frames, k)
            Arc lengths [m].

        Returns
        -------
        ndarray (n_frames, k, 2)
            Points [m].
        """
        return self.points(self.parameter_at(s))

    def scaled(self, target_length: ArrayLike) -> ArmSplines:
        """Scale each frame's curve about its base point to a target length (Eq 4.23).

        Parameters
        ----------
        target_length : array_like (n_frames,)
            Arc length of each scaled curve [m].

        Returns
        -------
        ArmSplines
        """
        k = np.asarray(target_length, dtype=float) / self.length
        base = self.coef[:, :1, :]
        coef = base + k[:, None, None] * (self.coef - base)
        return ArmSplines(self.knots, coef, self.u_table, self.s_table * k[:, None])


def fit_arm_splines(xy: ArrayLike, *, smoothing: float = 1e-4, n_basis: int | None = None,
                    n_table: int = 512) -> ArmSplines:
    """Fit a smoothing parametric cubic B-spline to each frame's tracked arm points.

    Parameters
    ----------
    xy : array_like, shape (n_frames, n_points, 2)
        Tracked points [m], base first; NaN rows (padding) are ignored.
    smoothing : float
        Relative weight of the second-difference penalty on the control points (P-spline
        lambda divided by the mean diagonal of B^T B); 0 gives least squares.
    n_basis : int, optional
        Number of B-spline basis functions (default: the smallest point count of any frame,
        at most 24, at least 4).
    n_table : int
        Intervals of the arc-length table.

    Returns
    -------
    ArmSplines
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim != 3 or xy.shape[-1] != 2:
        raise InputError(f"points must have shape (frames, points, 2), got {xy.shape}",
                         variable="xy")
    valid = np.all(np.isfinite(xy), axis=-1)
    counts = valid.sum(axis=1)
    if counts.min() < 4:
        raise InputError("every frame needs at least 4 tracked points for a cubic spline",
                         variable="point")
    pts = np.where(valid[..., None], xy, 0.0)
    # chord-length parameterisation of the valid points (padding sits at the end)
    seg = np.linalg.norm(np.diff(pts, axis=1), axis=-1) * (valid[:, 1:] & valid[:, :-1])
    cum = np.concatenate([np.zeros((xy.shape[0], 1)), np.cumsum(seg, axis=1)], axis=1)
    total = cum.max(axis=1)
    if np.any(total <= 0):
        raise InputError("a frame has all its points at one place", variable="x_m/y_m")
    u = np.where(valid, cum / total[:, None], 1.0)
    nb = n_basis or int(np.clip(counts.min(), 4, 24))
    knots = _knots(nb)
    B = _basis(knots, u) * valid[..., None]  # (f, k, nb), zero rows for padding
    BtB = np.einsum("fkb,fkc->fbc", B, B)
    Bty = np.einsum("fkb,fkc->fbc", B, pts)
    D = np.diff(np.eye(nb), n=2, axis=0)
    lam = smoothing * np.trace(BtB, axis1=1, axis2=2) / nb
    A = BtB + lam[:, None, None] * (D.T @ D)[None]
    coef = np.linalg.solve(A, Bty)
    u_table = np.linspace(0.0, 1.0, n_table + 1)
    mid = 0.5 * (u_table[1:] + u_table[:-1])
    half = 0.5 * np.diff(u_table)
    nodes = mid[:, None] + half[:, None] * _GAUSS_X[None, :]
    d = np.einsum("kgb,fbc->fkgc", _basis(knots, nodes, 1), coef)
    piece = (np.linalg.norm(d, axis=-1) * _GAUSS_W).sum(axis=-1) * half
    s_table = np.concatenate([np.zeros((xy.shape[0], 1)), np.cumsum(piece, axis=1)], axis=1)
    return ArmSplines(knots, coef, u_table, s_table)


def slice_arm(splines: ArmSplines, brachial_lengths: ArrayLike) -> FloatArray:
    """Slicing points S between brachials on every frame (Eq 4.24-4.25, Fig 4.9).

    Parameters
    ----------
    splines : ArmSplines
        Arm curves, already scaled to the arm's mean length.
    brachial_lengths : array_like (n_seg,)
        Brachial lengths [m] from the base; their sum must not exceed any curve's length.

    Returns
    -------
    ndarray (n_frames, n_seg + 1, 2)
        Slicing points [m]; S[:, 0] is the arm base, S[:, i + 1] the distal end of brachial i.
    """
    lengths = np.asarray(brachial_lengths, dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    if cum[-1] > splines.length.min() * (1 + 1e-9):
        raise InputError(f"brachials ({cum[-1]:.4f} m) are longer than the arm curve "
                         f"({splines.length.min():.4f} m)", variable="brachial_lengths")
    return splines.at_arc_length(cum)


def segment_angles(slicing_points: ArrayLike) -> FloatArray:
    """Orientation phi [rad] of each segment chord (Eq 4.28 with atan2, SPEC §3).

    Unwrapped along the arm and in time.

    Parameters
    ----------
    slicing_points : array_like (n_frames, n_seg + 1, 2)
        Joint positions [m].

    Returns
    -------
    ndarray (n_frames, n_seg)
        Segment orientations [rad] from the x axis.
    """
    S = np.asarray(slicing_points)
    d = np.diff(S, axis=1)
    phi = np.arctan2(d[..., 1], d[..., 0])
    phi = np.unwrap(phi, axis=1)
    return np.unwrap(phi, axis=0)
