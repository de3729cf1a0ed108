"""Organism heading and the body frame of the arms (thesis Sec 4.2.1, Eq 4.17-4.20).

* Heading (Eq 4.17): φ = χ + ψ, χ the angle of the oral-aboral axis (aboral to oral, i.e. the
  swimming direction) from the image's up direction, counter-clockwise positive, ψ the camera
  roll (sign convention in :mod:`.camera`).
* Rotation (Eq 4.18-4.19): with points as row vectors, P' = P R_φ rotates world-aligned plane
  points by −φ, so that the oral-aboral axis becomes +y (the body frame of SPEC §3).
* Oblique arms (Eq 4.20): of a twelve-armed animal only the six most lateral arms A-F are
  tracked; A and B lie in the image plane, C-F at 30° to it. Their lateral (x) components,
  measured from the oral-aboral axis, are foreshortened by cos 30°. ``oblique="divide"``
  (default) restores them, x' = x / cos 30°; ``oblique="thesis"`` applies Eq 4.20 as printed,
  x' = cos 30° x (which shortens them further); ``"off"`` leaves them. Like the thesis, this
  assumes the camera is far and views the arm plane square-on: with a pitched camera the
  out-of-plane offset δ of a point also shifts it vertically on the reference plane by about
  δ tan α_v, which no 2-D correction can undo.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError

#: Arms at 30° to the image plane (Fig 4.8) and their angle [deg].
OBLIQUE_ARMS = ("C", "D", "E", "F")
OBLIQUE_ANGLE_DEG = 30.0


def heading(chi_deg: ArrayLike, roll_deg: ArrayLike) -> FloatArray:
    """Real heading φ [deg] of the organism (Eq 4.17): φ = χ + ψ."""
    return np.asarray(chi_deg, dtype=float) + np.asarray(roll_deg, dtype=float)


def heading_from_axis(axis_xy: ArrayLike) -> FloatArray:
    """Heading φ [rad] of an axis vector in world-aligned plane coordinates (x right, y up).

    Counter-clockwise from the vertical: φ = atan2(−x, y).
    """
    a = np.asarray(axis_xy, dtype=float)
    return np.arctan2(-a[..., 0], a[..., 1])


def rotation(phi: ArrayLike) -> FloatArray:
    """Rotation matrix R_φ of Eq 4.18, shape (..., 2, 2), φ in radians."""
    phi = np.asarray(phi, dtype=float)
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def to_body_frame(points: ArrayLike, origin: ArrayLike, phi: ArrayLike) -> FloatArray:
    """Points relative to *origin*, rotated by Eq 4.19 (P' = P R_φ) into the body frame.

    Parameters
    ----------
    points : array_like (n_frames, n_points, 2)
        World-aligned plane coordinates [m] (x right, y up).
    origin : array_like (n_frames, 2)
        Body (calyx centre) per frame [m].
    phi : float or array_like (n_frames,)
        Heading [rad].

    Returns
    -------
    ndarray (n_frames, n_points, 2)
        Body-frame coordinates: y along the oral-aboral axis (swimming direction), x to the
        animal's right as seen in the image.
    """
    P = np.asarray(points, float) - np.asarray(origin, float)[:, None, :]
    R = np.broadcast_to(rotation(phi), (P.shape[0], 2, 2))
    return np.einsum("fpi,fij->fpj", P, R)


def oblique_correction(x: ArrayLike, *, angle_deg: float = OBLIQUE_ANGLE_DEG,
                       mode: str = "divide") -> FloatArray:
    """Correct lateral components of an arm at *angle_deg* to the image plane (Eq 4.20).

    Parameters
    ----------
    x : array_like
        Lateral coordinates measured from the oral-aboral axis [m].
    mode : {"divide", "thesis", "off"}
        See module docstring.
    """
    c = np.cos(np.radians(angle_deg))
    if mode == "divide":
        return np.asarray(x, float) / c
    if mode == "thesis":
        return np.asarray(x, float) * c
    if mode == "off":
        return np.asarray(x, float)
    raise InputError(f"unknown oblique correction {mode!r}", variable="organism.oblique_correction",
                     fix="use 'divide', 'thesis' or 'off'")


def arm_body_frame(arms: Mapping[str, ArrayLike], body: ArrayLike, phi: ArrayLike, *,
                   oblique_arms: Collection[str] = OBLIQUE_ARMS,
                   oblique_angle_deg: float = OBLIQUE_ANGLE_DEG, oblique: str = "divide",
                   mirror_left: bool = True) -> tuple[dict[str, FloatArray], dict[str, bool]]:
    """Every arm in the body frame with its base at the origin (the points-file convention).

    Steps: rotate about the calyx centre (Eq 4.19), correct oblique arms (Eq 4.20), mirror arms
    lying on the left of the axis so that x is outward positive (SPEC §3), move the origin to
    the arm base (point 0 of each frame).

    Parameters
    ----------
    arms : dict of str -> ndarray (n_frames, n_points, 2)
        Plane coordinates [m] (x right, y up), NaN-padded at the end.
    body : ndarray (n_frames, 2)
        Calyx centre [m].
    phi : float or ndarray (n_frames,)
        Heading [rad].

    Returns
    -------
    dict of str -> ndarray, dict of str -> bool
        Body-frame arm points [m] and, per arm, whether it was mirrored.
    """
    out, mirrored = {}, {}
    for name, xy in arms.items():
        b = to_body_frame(xy, body, phi)
        if name in oblique_arms:
            b = b.copy()
            b[..., 0] = oblique_correction(b[..., 0], angle_deg=oblique_angle_deg, mode=oblique)
        left = bool(mirror_left and np.nanmean(b[..., 0]) < 0)
        if left:
            b = b * np.array([-1.0, 1.0])
        out[name] = b - b[:, :1, :]
        mirrored[name] = left
    return out, mirrored
