"""Principal axis and flood / ebb half-cycle maxima of a predicted tidal current (Sec 4.7.3).

See :mod:`featherstar.environment.tides` for the method and conventions.
"""

from __future__ import annotations

import numpy as np

from ..._typing import ArrayLike, BoolArray, FloatArray


def principal_axis(u: ArrayLike, v: ArrayLike, axis: int = 0) -> FloatArray:
    """Principal-axis angle of a velocity series.

    Parameters
    ----------
    u, v : array_like
        Velocity components along grid x and y [m s-1], time along ``axis``.
    axis : int
        Time axis.

    Returns
    -------
    numpy.ndarray
        Angle of the major axis of the velocity covariance [rad], counter-clockwise from grid
        +x, in [-pi/2, pi/2).
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    um, vm = u.mean(axis=axis, keepdims=True), v.mean(axis=axis, keepdims=True)
    du, dv = u - um, v - vm
    suu = (du * du).mean(axis=axis)
    svv = (dv * dv).mean(axis=axis)
    suv = (du * dv).mean(axis=axis)
    theta = 0.5 * np.arctan2(2.0 * suv, suu - svv)
    return np.where(theta >= np.pi / 2, theta - np.pi, theta)


def _half_cycles(w: np.ndarray, q: np.ndarray) -> dict:
    """Half cycles of series laid out as (cells, time); see :func:`half_cycle_maxima`.

    ``w`` and ``q`` are the velocity components along and across the principal axis; ``q`` is
    overwritten (it becomes the refined speed).
    """
    n, nt = w.shape
    pos = w > 0
    speed = q
    np.multiply(q, q, out=speed)
    speed += w * w
    np.sqrt(speed, out=speed)
    speed = speed.ravel()
    # parabolic refinement of interior local maxima of the speed (hourly sampling would
    # otherwise underestimate a semi-diurnal peak by up to 3 %)
    a, b, c = speed[:-2], speed[1:-1], speed[2:]
    mask = b >= a
    mask &= b > c
    pk = np.flatnonzero(mask) + 1
    del mask
    pk = pk[(pk % nt != 0) & (pk % nt != nt - 1)]
    sa, sb, sc = (speed[pk - 1].astype(float), speed[pk].astype(float),
                  speed[pk + 1].astype(float))
    den = sa - 2.0 * sb + sc
    ok = den < 0
    speed[pk[ok]] = np.maximum(sb[ok] - 0.125 * (sa[ok] - sc[ok]) ** 2 / den[ok], sb[ok])
    boundary = np.empty_like(pos)
    boundary[:, 0] = True
    np.not_equal(pos[:, 1:], pos[:, :-1], out=boundary[:, 1:])
    start = np.flatnonzero(boundary)
    nxt = np.append(start[1:], n * nt)
    # complete half cycles: neither the first nor the last one of their cell
    complete = (start % nt != 0) & (nxt % nt != 0)
    return {"start": start, "end": nxt - 1, "cell": start // nt,
            "flood": pos.ravel()[start], "complete": complete,
            "maximum": np.maximum.reduceat(speed, start).astype(float), "shape": (n, nt)}


def _along_across(u: FloatArray, v: FloatArray, theta: FloatArray
                  ) -> tuple[FloatArray, FloatArray]:
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    return u * c + v * s, v * c - u * s


def half_cycle_maxima(u: ArrayLike, v: ArrayLike, theta: ArrayLike | None = None
                      ) -> tuple[FloatArray, BoolArray, FloatArray]:
    """Maxima of the current speed in each complete flood and ebb half cycle (Fig 5.34).

    Parameters
    ----------
    u, v : array_like, shape (T,) or (T, n)
        Velocity along grid x and y [m s-1], time first, evenly spaced.
    theta : array_like, optional
        Principal-axis angle [rad] per series (:func:`principal_axis` when omitted).

    Returns
    -------
    maxima : numpy.ndarray, shape of ``u``
        The maximum speed of a complete half cycle [m s-1] at the last sample of that half cycle,
        NaN elsewhere (and for the half cycles cut by the window).
    flood : numpy.ndarray of bool, shape of ``u``
        True where the half cycle ending there is a flood (positive along ``theta``).
    theta : numpy.ndarray
        The principal-axis angle used [rad].
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    shape = u.shape
    u2, v2 = u.reshape(shape[0], -1).T.copy(), v.reshape(shape[0], -1).T.copy()
    theta = principal_axis(u2, v2, axis=1) if theta is None else np.broadcast_to(
        np.asarray(theta, float).ravel(), (u2.shape[0],))
    hc = _half_cycles(*_along_across(u2, v2, theta))
    maxima = np.full(u2.size, np.nan)
    flood = np.zeros(u2.size, bool)
    end = hc["end"][hc["complete"]]
    maxima[end] = hc["maximum"][hc["complete"]]
    flood[end] = hc["flood"][hc["complete"]]
    return (maxima.reshape(u2.shape).T.reshape(shape), flood.reshape(u2.shape).T.reshape(shape),
            theta.reshape(shape[1:]))


def _aggregate(hc: dict, still: np.ndarray, theta: np.ndarray) -> dict:
    n = hc["shape"][0]
    comp = hc["complete"]
    cell, mx, fl = hc["cell"][comp], hc["maximum"][comp], hc["flood"][comp]
    n_f = np.bincount(cell[fl], minlength=n)
    n_e = np.bincount(cell[~fl], minlength=n)
    s_f = np.bincount(cell[fl], mx[fl], minlength=n)
    s_e = np.bincount(cell[~fl], mx[~fl], minlength=n)
    s2 = np.bincount(cell, mx * mx, minlength=n)
    nn = n_f + n_e
    with np.errstate(divide="ignore", invalid="ignore"):
        f_mean = np.where(n_f > 0, s_f / n_f, np.nan)
        e_mean = np.where(n_e > 0, s_e / n_e, np.nan)
        mean_all = (s_f + s_e) / nn
        std = np.where(nn > 0, np.sqrt(np.maximum(s2 / nn - mean_all**2, 0.0)), np.nan)
    f_mean, e_mean, std = (np.where(still, 0.0, a) for a in (f_mean, e_mean, std))
    return {"flood": f_mean, "ebb": e_mean, "speed": 0.5 * (f_mean + e_mean),
            "speed_std": std, "axis": theta, "n_flood": n_f, "n_ebb": n_e}


def tidal_statistics(u: ArrayLike, v: ArrayLike) -> dict[str, np.ndarray]:
    """Per-series flood/ebb maxima and principal axis (Sec 4.7.3, Figs 5.33-5.34).

    Parameters
    ----------
    u, v : array_like, shape (T, n)
        Velocity along grid x and y [m s-1], time first.

    Returns
    -------
    dict of numpy.ndarray, shape (n,)
        ``flood`` and ``ebb``: mean of the complete flood / ebb half-cycle maxima [m s-1];
        ``speed``: their mean [m s-1]; ``speed_std``: standard deviation of all the half-cycle
        maxima [m s-1]; ``axis``: principal-axis angle [rad from grid x]; ``n_flood``,
        ``n_ebb``: numbers of half cycles. A series without a complete half cycle gets NaN,
        except a still one (all speeds 0), which gets 0.
    """
    u2, v2 = np.asarray(u, float).T.copy(), np.asarray(v, float).T.copy()
    theta = principal_axis(u2, v2, axis=1)
    still = ~np.any((u2 != 0) | (v2 != 0), axis=1)
    return _aggregate(_half_cycles(*_along_across(u2, v2, theta)), still, theta)
