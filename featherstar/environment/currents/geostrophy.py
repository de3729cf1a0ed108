"""Surface geostrophic currents from a T/S climatology (TEOS-10 dynamic height, gsw).

The offline default environment's "OSCAR-like" current is this geostrophy (Levitus 1982 1°
annual T/S) plus the 0–30 m Ekman drift of :mod:`.ekman` (SPEC §8).

References
----------
IOC, SCOR & IAPSO (2010). The international thermodynamic equation of seawater – 2010 (TEOS-10).
McDougall, T. J. & Barker, P. M. (2011). Getting started with TEOS-10 and the Gibbs Seawater
(GSW) Oceanographic Toolbox. SCOR/IAPSO WG127.
Levitus, S. (1982). Climatological Atlas of the World Ocean. NOAA Prof. Paper 13.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..._typing import FloatArray, IntArray, PathLike
from ...errors import InputError

__all__ = ["EARTH_RADIUS", "OMEGA", "geostrophic_surface_current"]

#: Earth's rotation rate, rad s-1, and mean radius, m.
OMEGA = 7.292115e-5
EARTH_RADIUS = 6_371_000.0


def geostrophic_surface_current(levitus: xr.Dataset, reference_pressure: float = 1000.0,
                                source: PathLike | None = None
                                ) -> tuple[np.ndarray, np.ndarray, dict]:
    """Surface geostrophic velocity from a T/S climatology (TEOS-10 dynamic height, gsw).

    Parameters
    ----------
    levitus : xarray.Dataset
        ``TEMP`` (in-situ °C) and ``SALT`` (practical salinity) with dims (depth, lat, lon)
        on a regular lon/lat grid (the Levitus 1° annual climatology of ferret-datasets,
        dims ``ZAXLEVITR``, ``YAXLEVITR``, ``XAXLEVITR``; longitudes cover 360° once).
    reference_pressure : float
        Level of no motion, dbar (1000).
    source : str, optional
        File name for errors and provenance.

    Returns
    -------
    u_east, v_north : numpy.ndarray (lat, lon)
        Geostrophic velocity at the surface relative to the reference level, m s-1, at the
        T/S points; NaN where no pair of neighbours shares a level below the surface.
    info : dict
        ``lat``, ``lon`` (degrees) and ``levels`` (number of valid levels per column).

    Notes
    -----
    Absolute Salinity and Conservative Temperature from gsw (``SA_from_SP``, ``CT_from_t``);
    the dynamic-height anomaly Ψ(p) relative to the surface is ``gsw.geo_strf_dyn_height``
    (integral of the specific-volume anomaly, IOC et al. 2010, Eq 3.27.1), so the surface
    height relative to level k of a column is D_k = −Ψ(p_k). For each pair of neighbouring
    columns A, B the reference is the deepest level both share, k* = min(n_A, n_B, k_ref) − 1
    (k_ref the index of ``reference_pressure``); the velocity normal to the pair is
    ``(D_k*(B) − D_k*(A))/(f·Δs)`` (v from east–west pairs, −… for u from south–north pairs)
    with f = 2Ω sin φ at the pair's centre and Δs the spherical distance. Velocities on the
    cell faces are averaged to the T/S points (ignoring missing faces). Referencing each
    column to its own bottom instead would make false ≈ 1 m s-1 jets over the slopes.
    """
    import gsw

    for name in ("TEMP", "SALT"):
        if name not in levitus.variables:
            raise InputError(f"variable {name!r} not in the T/S climatology (has "
                             f"{sorted(map(str, levitus.data_vars))})", source=source,
                             variable=name,
                             fix="pass in-situ temperature TEMP and practical salinity SALT")
    temp, salt = levitus["TEMP"], levitus["SALT"]
    zdim, ydim, xdim = temp.dims
    z = np.asarray(levitus[zdim].values, float)
    lat = np.asarray(levitus[ydim].values, float)
    lon = np.asarray(levitus[xdim].values, float)
    kref = int(np.searchsorted(z, reference_pressure * 0.99))  # depth ≈ pressure in dbar
    kref = min(kref, z.size - 1)
    t = np.asarray(temp.values[: kref + 1], float)
    s = np.asarray(salt.values[: kref + 1], float)
    lat3 = np.broadcast_to(lat[None, :, None], t.shape)
    lon3 = np.broadcast_to(lon[None, None, :], t.shape)
    p = gsw.p_from_z(-np.broadcast_to(z[: kref + 1, None, None], t.shape), lat3)
    sa = gsw.SA_from_SP(s, p, lon3, lat3)
    ct = gsw.CT_from_t(sa, t, p)
    good = np.isfinite(sa) & np.isfinite(ct)
    contiguous = np.cumprod(good, axis=0).astype(bool)  # valid from the surface down
    levels = contiguous.sum(axis=0)
    sa, ct = np.where(contiguous, sa, np.nan), np.where(contiguous, ct, np.nan)
    psi = gsw.geo_strf_dyn_height(sa, ct, p, p_ref=0.0, axis=0)  # m2 s-2, 0 at the surface
    height = -psi  # surface relative to each level

    def pair(d_a: FloatArray, d_b: FloatArray, n_a: IntArray, n_b: IntArray) -> FloatArray:
        k = np.minimum(n_a, n_b) - 1
        ok = k >= 1
        kk = np.clip(k, 0, None)[None]
        diff = np.take_along_axis(d_b, kk, 0)[0] - np.take_along_axis(d_a, kk, 0)[0]
        return np.where(ok, diff, np.nan)

    rad = np.deg2rad
    dlon = rad(np.median(np.diff(lon)))
    # east-west pairs (i, i+1), periodic in longitude: v on the faces i + 1/2
    f_c = 2.0 * OMEGA * np.sin(rad(lat))[:, None]
    dx = EARTH_RADIUS * np.cos(rad(lat))[:, None] * dlon
    v_face = pair(height, np.roll(height, -1, axis=2), levels, np.roll(levels, -1, axis=1))
    v_face = v_face / (f_c * dx)
    # south-north pairs (j, j+1): u on the faces j + 1/2
    lat_f = 0.5 * (lat[1:] + lat[:-1])
    f_f = 2.0 * OMEGA * np.sin(rad(lat_f))[:, None]
    dy = EARTH_RADIUS * rad(np.diff(lat))[:, None]
    u_face = -pair(height[:, :-1], height[:, 1:], levels[:-1], levels[1:]) / (f_f * dy)
    with np.errstate(invalid="ignore"):
        v_stack = np.stack([v_face, np.roll(v_face, 1, axis=1)])
        v = np.nansum(v_stack, 0) / np.isfinite(v_stack).sum(0)
        u_pad = np.full((lat.size + 1, lon.size), np.nan)
        u_pad[1:-1] = u_face
        u_stack = np.stack([u_pad[:-1], u_pad[1:]])
        u = np.nansum(u_stack, 0) / np.isfinite(u_stack).sum(0)
    ocean = levels > 0
    return (np.where(ocean, u, np.nan), np.where(ocean, v, np.nan),
            {"lat": lat, "lon": lon, "levels": levels, "reference_level": float(z[kref])})
