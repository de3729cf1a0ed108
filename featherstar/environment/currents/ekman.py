"""Ekman drift of a wind: surface drift, Ekman depth and the 0–30 m layer mean (SPEC §8).

OSCAR's surface current is the 0–30 m mean, hence the layer mean.

References
----------
Ekman, V. W. (1905). On the influence of the earth's rotation on ocean-currents. Ark. Mat.
Astron. Fys. 2(11), 1–52.
Pond, S. & Pickard, G. L. (1983). Introductory Dynamical Oceanography, 2nd ed. Pergamon.
Bonjean, F. & Lagerloef, G. S. E. (2002). J. Phys. Oceanogr. 32, 2938–2954.
"""

from __future__ import annotations

import numpy as np

from ..._typing import ArrayLike, FloatArray
from ...errors import InputError

__all__ = ["ekman_depth", "ekman_layer_mean_drift", "ekman_surface_drift"]


def ekman_surface_drift(u_wind: ArrayLike, v_wind: ArrayLike, lat: ArrayLike, *,
                        coefficient: float = 0.0127,
                        angle: float = 45.0) -> tuple[FloatArray, FloatArray]:
    """Surface Ekman drift of a wind, 0.0127·W/√sin|φ| at 45° to the left in the south.

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m, m s-1.
    lat : array_like
        Latitude, degrees (broadcast against the winds; |φ| ≥ 1° is used to stay finite).
    coefficient : float
        Drift speed per wind speed at the pole, dimensionless (0.0127; Pond & Pickard 1983,
        Eq 9.16, after Ekman 1905).
    angle : float
        Deflection, degrees: to the left (counter-clockwise) south of the equator, to the
        right in the north.

    Returns
    -------
    (u_east, v_north) : numpy.ndarray
        Surface drift, m s-1. Linear in the wind vector, so the drift of a mean wind is the
        mean drift.
    """
    lat = np.asarray(lat, float)
    phi = np.deg2rad(np.maximum(np.abs(lat), 1.0))
    k = coefficient / np.sqrt(np.sin(phi))
    a = np.deg2rad(angle) * np.where(lat < 0, 1.0, -1.0)
    c, s = np.cos(a), np.sin(a)
    u, v = np.asarray(u_wind, float), np.asarray(v_wind, float)
    return k * (u * c - v * s), k * (u * s + v * c)


def ekman_depth(u_wind: ArrayLike, v_wind: ArrayLike, lat: ArrayLike, *,
                depth_coefficient: float = 4.3) -> FloatArray:
    """Ekman depth D_E = 4.3·W/√sin|φ| of a wind (Pond & Pickard 1983, Eq 9.17).

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m [m s-1].
    lat : array_like
        Latitude [degrees] (|φ| ≥ 1° is used to stay finite).
    depth_coefficient : float
        D_E per wind speed at the pole [s] (4.3 m per m s-1; Pond & Pickard 1983).

    Returns
    -------
    numpy.ndarray
        Depth at which the Ekman spiral has turned by 180° and decayed to e^-π [m].
    """
    phi = np.deg2rad(np.maximum(np.abs(np.asarray(lat, float)), 1.0))
    return depth_coefficient * np.hypot(u_wind, v_wind) / np.sqrt(np.sin(phi))


def ekman_layer_mean_drift(u_wind: ArrayLike, v_wind: ArrayLike, lat: ArrayLike, *,
                           layer_depth: float = 30.0, coefficient: float = 0.0127,
                           depth_coefficient: float = 4.3,
                           angle: float = 45.0) -> tuple[FloatArray, FloatArray]:
    """Mean of the Ekman spiral over the top ``layer_depth`` metres (OSCAR's 0–30 m current).

    OSCAR's surface current is the average of the velocity over the top 30 m, not the velocity
    at the surface (Bonjean & Lagerloef 2002; SPEC §8). Ekman's (1905) spiral under a steady
    wind, with z ≥ 0 down and a = π/D_E, is ``w(z) = w_0 exp(−(1 ∓ i) a z)`` (complex
    east + i·north; − in the south, where the drift turns to the left, counter-clockwise, with
    depth), with the surface drift w_0 of :func:`ekman_surface_drift` (speed
    V_0 = 0.0127·W/√sin|φ| at 45° to the left of the wind in the south) and the Ekman depth
    D_E = 4.3·W/√sin|φ| m (:func:`ekman_depth`; Pond & Pickard 1983, Eq 9.16–9.17). Its mean
    over 0 ≤ z ≤ H is::

        w̄ = w_0 · (1 − exp(−kH)) / (kH),   k = (1 ∓ i)·π/D_E

    For H ≪ D_E it tends to w_0 (the surface drift); for H ≫ D_E to w_0/(kH), the Ekman
    transport divided by H, directed 90° to the left of the wind in the south.

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m [m s-1] (the demo: FNOC monthly means).
    lat : array_like
        Latitude [degrees] (broadcast against the winds; |φ| ≥ 1° is used to stay finite).
    layer_depth : float
        H, depth of the layer averaged [m] (30, OSCAR's 0–30 m; > 0).
    coefficient : float
        Surface drift per wind speed at the pole, V_0 √sin|φ| / W (0.0127; Pond & Pickard
        1983, Eq 9.16).
    depth_coefficient : float
        Ekman depth per wind speed at the pole [m per m s-1] (4.3; Pond & Pickard 1983).
    angle : float
        Deflection of the surface drift from the wind [degrees] (45, Ekman's value; to the
        left south of the equator).

    Returns
    -------
    (u_east, v_north) : numpy.ndarray
        Layer-mean Ekman drift [m s-1]; 0 where the wind is 0. Not linear in the wind (D_E
        grows with W): applied to a mean wind it is the drift of that mean wind.

    References
    ----------
    Ekman, V. W. (1905). Ark. Mat. Astron. Fys. 2(11), 1–52. Pond, S. & Pickard, G. L. (1983).
    Introductory Dynamical Oceanography, 2nd ed., Pergamon, Sec 9.4. Bonjean, F. & Lagerloef,
    G. S. E. (2002). J. Phys. Oceanogr. 32, 2938–2954 (OSCAR: currents averaged over 0–30 m).
    """
    if not layer_depth > 0:
        raise InputError(f"layer_depth must be positive, got {layer_depth}",
                         variable="layer_depth", fix="pass the layer depth in m, e.g. 30")
    lat = np.asarray(lat, float)
    u, v = np.asarray(u_wind, float), np.asarray(v_wind, float)
    ue0, vn0 = ekman_surface_drift(u, v, lat, coefficient=coefficient, angle=angle)
    d_e = ekman_depth(u, v, lat, depth_coefficient=depth_coefficient)
    turn = np.where(lat < 0, -1.0, 1.0)  # k = (1 - i) a in the south, (1 + i) a in the north
    calm = ~(d_e > 0)
    a = np.pi / np.where(calm, 1.0, d_e)
    kh = (1.0 + 1j * turn) * a * layer_depth
    factor = np.where(calm, 0.0, -np.expm1(-kh) / kh)
    w = (ue0 + 1j * vn0) * factor
    return np.real(w), np.imag(w)
