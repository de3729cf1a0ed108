"""Tidal currents on the polar-stereographic grid (thesis Sec 4.7.3, 4.8.1, Figs 5.33-5.34).

The thesis predicts tidal currents from the circum-Antarctic CATS2008 model (Padman et al. 2002,
2008; an OTIS inverse model, Egbert & Erofeeva 2002) hourly over 28 days (1-28 January 2018)
at every grid cell, dividing the model's depth-integrated transports by the grid's own depth
(Eq 4.96-4.97; here bounded below by h_min = 10 m, SPEC §8, :func:`bounded_depth`), and keeps
per cell the mean of the flood maxima and of the ebb maxima (Fig 5.34) and the direction of the
flow (Fig 5.33). SPEC §8 settles the method.

Method
------
Harmonic prediction is linear in the complex constants ``hc``: for each constituent ``k``
``u(t) = f_k(t) [Re(hc_k) cos(theta_k(t)) - Im(hc_k) sin(theta_k(t))]`` with the nodal
corrections ``f``, ``u`` and phase ``theta`` of pyTMD (Sutterley et al., pyTMD). So the
prediction at many cells is one matrix product ``B @ C``: the basis ``B`` (time, 2K) is the
output of pyTMD's own :func:`pyTMD.predict.time_series` (and :func:`pyTMD.predict.infer_minor`)
for unit constants ``hc_k = 1`` and ``hc_k = 1j``; ``C`` (2K, cells) holds ``Re`` and ``Im`` of
the cells' constants. This reproduces pyTMD's prediction to rounding error (tested) and runs as
array operations over (time, cells), chunked over cells.

Conventions
-----------
* Constants are ``xarray.Dataset``\\ s in pyTMD's layout: one complex variable per constituent
  (``m2``, ``s2``, ...) with dims ``(y, x)``; ``units`` ``m^2/s`` (transport; converted with
  pint when different). ``U`` and ``V`` are eastward and northward (the TMD3 file convention,
  also for the polar-stereographic CATS2008). They are rotated to grid axes by the grid
  convergence before prediction.
* Principal axis: the major axis of the velocity covariance over the window,
  ``0.5 * atan2(2 cov(u_x, u_y), var(u_x) - var(u_y))``, in radians counter-clockwise from grid
  +x, in [-pi/2, pi/2). *Flood* is the flow with a positive component along that direction,
  *ebb* the flow towards the opposite one (the axis carries no coastal meaning).
* A half cycle is a maximal run of samples with the same sign of the along-axis component; its
  maximum is the largest current speed in it (refined by a parabola through the three samples
  around the peak). Half cycles cut by the start or end of the window are dropped.
  ``tidal_speed`` is the mean of the mean flood maximum and the mean ebb maximum (Sec 4.7.3:
  "the average of the incoming and outgoing maxima").

References
----------
Egbert, G. D. & Erofeeva, S. Y. (2002). Efficient inverse modeling of barotropic ocean tides.
J. Atmos. Oceanic Technol. 19, 183-204 (OTIS, harmonic constants and nodal corrections).
Padman, L., Fricker, H. A., Coleman, R., Howard, S. & Erofeeva, L. (2002). A new tide model for
the Antarctic ice shelves and seas. Ann. Glaciol. 34, 247-254; Padman, L., Erofeeva, S. Y. &
Fricker, H. A. (2008). Improving Antarctic tide models by assimilation of ICESat laser
altimetry over ice shelves. Geophys. Res. Lett. 35, L22504 (CATS2008).
Howard, S. L., Erofeeva, S. & Padman, L. (2019). CATS2008: Circum-Antarctic Tidal Simulation
version 2008. U.S. Antarctic Program Data Center, doi:10.15784/601235.
Sutterley, T. C. et al. pyTMD: Python-based tidal prediction software,
doi:10.5281/zenodo.5555395 (prediction, nodal corrections, minor-constituent inference).
Greene, C. A. et al. (2024). Tide Model Driver 3.0 (TMD3 file format: U, V are eastward and
northward transports in m^2 s-1, also for polar-stereographic models).
"""

from __future__ import annotations

import os
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import xarray as xr

from ..errors import InputError
from .currents.mean import _check_same_grid, convergence_on, grid_angle_to_bearing
from .grid import provenance, rotate_to_grid

#: Time factor of the semi-diurnal cycle c = 2 pi / 43 200 s [rad s-1] (Eq 4.98).
C_SEMIDIURNAL = 2.0 * np.pi / 43200.0
#: Epoch of pyTMD's tide time (days since).
TIDE_EPOCH = np.datetime64("1992-01-01T00:00:00", "ns")
#: The ten constituents of thesis Tab 4.7.
THESIS_CONSTITUENTS = ("m2", "s2", "n2", "k2", "k1", "o1", "p1", "q1", "mf", "mm")
#: The thesis's prediction window (1-28 January 2018, hourly).
THESIS_START = "2018-01-01T00:00:00"
THESIS_DAYS = 28.0
#: Least water depth [m] that a tidal transport is divided by (issue 12 item 4; SPEC §8): a
#: cell whose grid depth is shallower gets the velocity of a 10 m water column.
MIN_TIDAL_DEPTH = 10.0
#: Cells per chunk of the prediction (about 90 MB per (time, cells) float64 array at 672 h).
CHUNK_CELLS = 16384


# --------------------------------------------------------------------------------------------
# Small pure functions
# --------------------------------------------------------------------------------------------
def tidal_excursion(amplitude, c: float = C_SEMIDIURNAL):
    """Maximum one-way tidal excursion s = A / c (Eq 4.99-4.101).

    Integrates ``u = A sin(ct)`` from mean sea level (3 h) to high tide (6 h).

    Parameters
    ----------
    amplitude : float, array_like or xarray.DataArray
        Tidal current amplitude A [m s-1].
    c : float
        Time factor [rad s-1]; default 2 pi / 43 200 s (12 h semi-diurnal cycle).

    Returns
    -------
    same type as ``amplitude``
        Excursion s [m]; 687.5 m for A = 0.1 m s-1.
    """
    return amplitude / c


def prediction_times(start=THESIS_START, days: float = THESIS_DAYS, step_hours: float = 1.0):
    """Times of the tidal prediction.

    Parameters
    ----------
    start : str or numpy.datetime64
        First time (UTC).
    days : float
        Length of the window [d]; the last time is ``start + days - step``.
    step_hours : float
        Time step [h].

    Returns
    -------
    numpy.ndarray of datetime64[ns]
        ``round(days * 24 / step_hours)`` times (672 for the thesis's 28 days hourly).
    """
    if days <= 0 or step_hours <= 0:
        raise InputError(f"days={days} and step_hours={step_hours} must be positive",
                         variable="days", fix="pass a positive window and step")
    n = int(round(days * 24.0 / step_hours))
    step = np.timedelta64(int(round(step_hours * 3.6e12)), "ns")
    return np.datetime64(start, "ns") + step * np.arange(n)


def tide_time(times):
    """Days since 1992-01-01T00:00 UTC, pyTMD's tide time.

    Parameters
    ----------
    times : array_like of datetime64
        Times (UTC).

    Returns
    -------
    numpy.ndarray
        Tide time [d].
    """
    t = np.asarray(times).astype("datetime64[ns]")
    return (t - TIDE_EPOCH) / np.timedelta64(1, "D")


def harmonic_basis(times, constituents, *, corrections: str = "OTIS", infer_minor: bool = True,
                   deltat: float = 0.0) -> np.ndarray:
    """Prediction basis of unit harmonic constants, from pyTMD's own prediction functions.

    Parameters
    ----------
    times : array_like of datetime64
        Prediction times (UTC), T of them.
    constituents : sequence of str
        Constituent names known to pyTMD (e.g. :data:`THESIS_CONSTITUENTS`), K of them.
    corrections : str
        pyTMD nodal-correction scheme (``"OTIS"`` for OTIS/CATS2008 models, Egbert & Erofeeva
        2002; ``"FES"``, ``"GOT"`` ...).
    infer_minor : bool
        Add minor constituents inferred from the majors (:func:`pyTMD.predict.infer_minor`),
        as TMD and pyTMD do by default.
    deltat : float
        TT - UT1 [d]; 0 reproduces TMD 2.5 for OTIS models.

    Returns
    -------
    numpy.ndarray, shape (T, 2K)
        Column ``2k`` is the prediction for ``hc_k = 1``, column ``2k + 1`` for ``hc_k = 1j``
        (all others 0), so that a prediction is ``basis @ [Re hc_0, Im hc_0, Re hc_1, ...]``.
    """
    import pyTMD.predict

    cons = [str(c).lower() for c in constituents]
    n = 2 * len(cons)
    data = {}
    for k, c in enumerate(cons):
        unit = np.zeros(n, complex)
        unit[2 * k], unit[2 * k + 1] = 1.0, 1j
        data[c] = xr.DataArray(unit, dims=("basis",), attrs={"units": "m^2/s"})
    ds = xr.Dataset(data)
    if list(ds.tmd.constituents) != cons:
        unknown = sorted(set(cons) - set(ds.tmd.constituents))
        raise InputError(f"unknown tidal constituents {unknown}", variable="constituents",
                         fix="use pyTMD constituent names such as m2, s2, k1, o1")
    t = tide_time(times)
    pred = pyTMD.predict.time_series(t, ds, corrections=corrections, deltat=deltat)
    basis = np.asarray(pred.transpose("time", "basis").values, float)
    if infer_minor:
        minor = pyTMD.predict.infer_minor(t, ds, corrections=corrections, deltat=deltat)
        if isinstance(minor, xr.DataArray) and "time" in minor.dims:
            basis = basis + np.asarray(minor.transpose("time", "basis").values, float)
    return basis


def bounded_depth(depth, min_depth: float = MIN_TIDAL_DEPTH):
    """The water depth a tidal transport is divided by: ``max(d, h_min)`` in the ocean.

    Parameters
    ----------
    depth : array_like or xarray.DataArray
        Water depth of the grid [m], positive down; NaN or <= 0 on land.
    min_depth : float
        h_min [m] (:data:`MIN_TIDAL_DEPTH`, 10 m; 0 divides by the grid depth itself).

    Returns
    -------
    same type
        ``max(depth, min_depth)`` [m] where depth > 0, NaN elsewhere.
    """
    if min_depth < 0:
        raise InputError(f"min_depth must be >= 0, got {min_depth}", variable="min_depth",
                         fix="pass a depth in m, e.g. 10")
    if isinstance(depth, xr.DataArray):
        return np.maximum(depth, float(min_depth)).where(depth > 0)
    d = np.asarray(depth, float)
    with np.errstate(invalid="ignore"):
        return np.where(d > 0, np.maximum(d, float(min_depth)), np.nan)


def transports_to_velocity(transport, depth, min_depth: float = MIN_TIDAL_DEPTH):
    """Depth-mean velocity from transport and the grid's own depth, bounded below (Eq 4.96-4.97).

    ``u = U / max(d, h_min)``. The thesis writes ``u_CATS d_CATS / (100 d_IBCSO)``: CATS2008
    velocity in cm s-1 times the model depth is the transport U; here U is already in m^2 s-1.
    Dividing by the grid's own depth makes the speed grow without bound in the shallowest cells
    (a 1 m deep coastal cell got 0.8 m s-1 on the default environment), where an 8 km cell's
    area-mean depth is a mixture of land, intertidal flats and channels, not the water column
    that carries the transport; so the depth is bounded below by h_min (SPEC §8; CATS2008
    itself divides by its own water-column thickness, which has a floor).

    Parameters
    ----------
    transport : array_like or xarray.DataArray (complex or real)
        Depth-integrated transport U or V [m^2 s-1].
    depth : array_like or xarray.DataArray
        Water depth of the grid [m], positive down.
    min_depth : float
        h_min [m] (10; see docs/decisions.md).

    Returns
    -------
    same type
        Velocity [m s-1]; NaN where depth <= 0 or NaN.
    """
    return transport / bounded_depth(depth, min_depth)


def principal_axis(u, v, axis: int = 0):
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


def _along_across(u, v, theta):
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    return u * c + v * s, v * c - u * s


def half_cycle_maxima(u, v, theta=None):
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


def tidal_statistics(u, v):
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


# --------------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------------
def _pytmd_version() -> str:
    import pyTMD

    return str(getattr(pyTMD, "__version__", "unknown"))


def _constituent_names(ds: xr.Dataset, what: str) -> list[str]:
    if not isinstance(ds, xr.Dataset):
        raise InputError(f"{what} must be an xarray.Dataset of complex constituents, got "
                         f"{type(ds).__name__}", variable=what,
                         fix="open the model with pyTMD (model.open_dataset(group='U'))")
    import pyTMD.io  # noqa: F401  (registers the .tmd accessor)

    names = [str(n) for n in ds.data_vars if str(n).lower() in set(ds.tmd.constituents)]
    if not names:
        raise InputError(f"{what} has no tidal constituent variables (has {list(ds.data_vars)})",
                         source=ds.attrs.get("source"), variable=what,
                         fix="one complex variable per constituent, named m2, s2, k1 ...")
    return names


def _transport_array(ds: xr.Dataset, names, what: str, template: xr.DataArray) -> np.ndarray:
    """(y, x, K) complex transports [m^2 s-1] aligned with ``template``'s grid."""
    cols = []
    for n in names:
        da = ds[n]
        units = da.attrs.get("units")
        if units is not None:
            try:
                group = da.tmd.group
            except (ValueError, AttributeError, TypeError) as exc:
                raise InputError(f"unknown units {units!r}", source=ds.attrs.get("source"),
                                 variable=n, fix="transports must be in m^2/s") from exc
            if group != "transport":
                raise InputError(f"units {units!r} are not a transport", variable=n,
                                 source=ds.attrs.get("source"),
                                 fix="pass transports U, V in m^2/s (pyTMD group 'U'/'V'), "
                                     "not currents or elevations")
            da = da.tmd.to_units("m^2/s")
        if set(da.dims) != {"y", "x"}:
            raise InputError(f"{what} constituent {n!r} has dims {da.dims}, expected (y, x)",
                             variable=n, fix="interpolate the model onto the grid first")
        _check_same_grid(da, template, f"{what}[{n!r}]", "depth")
        cols.append(np.asarray(da.transpose("y", "x").values))
    return np.stack(cols, axis=-1).astype(complex)


def _check_depth(depth) -> xr.DataArray:
    if not isinstance(depth, xr.DataArray) or set(depth.dims) != {"y", "x"}:
        raise InputError("depth must be an xarray.DataArray with dims (y, x)", variable="depth",
                         fix="pass the grid's depth [m, positive down, NaN on land]")
    d = np.asarray(depth.values, float)
    if np.any(d[np.isfinite(d)] < 0):
        raise InputError(f"depth has {int(np.sum(d < 0))} negative values; depths must be "
                         "positive down", variable="depth",
                         fix="use depth = -elevation and NaN on land")
    return depth.transpose("y", "x")


# --------------------------------------------------------------------------------------------
# Prediction
# --------------------------------------------------------------------------------------------
def _grid_constants(transport_u, transport_v, depth, convergence,
                    min_depth: float = MIN_TIDAL_DEPTH):
    """Velocity constants in grid axes [m s-1] as (y, x, K) complex arrays, names, depth and
    the grid convergence [rad]; transports divided by :func:`bounded_depth`."""
    depth = _check_depth(depth)
    names_u = _constituent_names(transport_u, "transport_u")
    names_v = _constituent_names(transport_v, "transport_v")
    if [n.lower() for n in names_u] != [n.lower() for n in names_v]:
        raise InputError(f"U and V have different constituents ({names_u} vs {names_v})",
                         variable="constituents", fix="subset both to the same constituents")
    cu = _transport_array(transport_u, names_u, "transport_u", depth)
    cv = _transport_array(transport_v, names_v, "transport_v", depth)
    d = bounded_depth(np.asarray(depth.values, float), min_depth)
    ocean = np.isfinite(d)
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = np.where(ocean, 1.0 / np.where(ocean, d, 1.0), np.nan)[..., None]
    gamma = np.asarray(convergence_on(depth, convergence).values, float)
    # Eq 4.96-4.97, then rotation east/north -> grid axes (both linear in hc)
    cx, cy = rotate_to_grid(cu * inv, cv * inv, gamma[..., None])
    return cx, cy, [n.lower() for n in names_u], depth, gamma


def _real_coefficients(c: np.ndarray) -> np.ndarray:
    """(n, K) complex constants -> (n, 2K) real [Re hc_0, Im hc_0, Re hc_1, ...]."""
    out = np.empty((c.shape[0], 2 * c.shape[1]))
    out[:, 0::2], out[:, 1::2] = c.real, c.imag
    return out


def _stats_chunk(basis, cx, cy, dtype=np.float32):
    """Statistics for one chunk of cells: constants (n, K) complex -> dict of (n,).

    The principal axis comes from the window's second moments of the basis (exact, no time
    series needed); the series are predicted in ``dtype`` as (cells, time).
    """
    ax, ay = _real_coefficients(cx), _real_coefficients(cy)
    nt = basis.shape[0]
    gram, mean = basis.T @ basis / nt, basis.mean(axis=0)
    mx, my = ax @ mean, ay @ mean
    suu = np.einsum("ni,ni->n", ax @ gram, ax) - mx * mx
    svv = np.einsum("ni,ni->n", ay @ gram, ay) - my * my
    suv = np.einsum("ni,ni->n", ax @ gram, ay) - mx * my
    theta = 0.5 * np.arctan2(2.0 * suv, suu - svv)
    theta = np.where(theta >= np.pi / 2, theta - np.pi, theta)
    bt = basis.T.astype(dtype)
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    # series along and across the principal axis, straight from rotated constants
    w = (ax * c + ay * s).astype(dtype) @ bt
    q = (ay * c - ax * s).astype(dtype) @ bt
    still = ~np.any((ax != 0) | (ay != 0), axis=1)
    return _aggregate(_half_cycles(w, q), still, theta)


def tidal_fields(transport_u: xr.Dataset, transport_v: xr.Dataset, depth: xr.DataArray, *,
                 times=None, convergence=None, corrections: str = "OTIS",
                 infer_minor: bool = True, chunk_cells: int = CHUNK_CELLS,
                 workers: int | None = None,
                 min_depth: float = MIN_TIDAL_DEPTH) -> xr.Dataset:
    """Mean flood/ebb maxima and principal axis of the tidal current at every ocean cell.

    Hourly harmonic prediction over 28 days (Sec 4.7.3) from transports divided by the grid's
    own depth (Eq 4.96-4.97), rotated to grid axes, vectorised over (time, cells) in chunks.

    Parameters
    ----------
    transport_u, transport_v : xarray.Dataset
        Complex harmonic constants of the eastward and northward transports U, V [m^2 s-1] on
        the grid (pyTMD layout: one variable per constituent, dims (y, x)); e.g. CATS2008
        (Padman et al. 2008) interpolated by pyTMD.
    depth : xarray.DataArray
        Grid water depth [m], positive down, NaN (or <= 0) on land; ocean cells are where it is
        positive.
    times : array_like of datetime64, optional
        Prediction times (UTC); default :func:`prediction_times` (1-28 January 2018, hourly).
    convergence : xarray.Dataset or xarray.DataArray, optional
        The grid (its ``grid_convergence``) or the grid convergence [rad] (see
        :mod:`.currents`); computed from x, y with PROJ if omitted.
    corrections : str
        pyTMD nodal-correction scheme ("OTIS" for CATS2008).
    infer_minor : bool
        Include minor constituents inferred by pyTMD.
    chunk_cells : int
        Cells per chunk; the series are float32 (cells, time) and a chunk needs about
        24 x T x chunk_cells bytes (260 MB at the defaults) per worker. Dask-backed inputs are
        computed first; the chunking over cells is this function's own.
    workers : int, optional
        Threads working on chunks (default: CPU count).
    min_depth : float
        Least depth the transports are divided by, h_min [m] (:func:`bounded_depth`; 10).

    Returns
    -------
    xarray.Dataset
        On the depth grid: ``tidal_speed`` [m s-1] (mean of the flood and ebb means),
        ``tidal_flood``, ``tidal_ebb`` [m s-1], ``tidal_speed_std`` [m s-1], ``tidal_axis``
        [rad from grid x, in [-pi/2, pi/2)], ``tidal_axis_bearing`` [degree from true north of
        the flood direction], ``tidal_excursion`` [m] (Eq 4.101 with A = tidal_speed). NaN off
        the ocean and where the constants are missing.

    Raises
    ------
    InputError
        Missing constituents, wrong units, negative depths, or constants on a different grid.
    """
    times = prediction_times() if times is None else np.asarray(times).astype("datetime64[ns]")
    cx, cy, names, depth, gamma = _grid_constants(transport_u, transport_v, depth, convergence,
                                                  min_depth)
    shape = cx.shape[:2]
    cx, cy = cx.reshape(-1, len(names)), cy.reshape(-1, len(names))
    cells = np.flatnonzero(np.all(np.isfinite(cx) & np.isfinite(cy), axis=1))
    basis = harmonic_basis(times, names, corrections=corrections, infer_minor=infer_minor)
    keys = ("speed", "flood", "ebb", "speed_std", "axis")
    out = {k: np.full(cx.shape[0], np.nan) for k in keys}
    starts = range(0, cells.size, max(int(chunk_cells), 1))

    def work(s):
        idx = cells[s:s + chunk_cells]
        return idx, _stats_chunk(basis, cx[idx], cy[idx])

    n_workers = workers or os.cpu_count() or 1
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        for idx, res in pool.map(work, starts):
            for k in keys:
                out[k][idx] = res[k]
    grid = {k: v.reshape(shape) for k, v in out.items()}
    window = f"{np.datetime_as_string(times[0], 's')} to {np.datetime_as_string(times[-1], 's')}"
    prov = provenance(
        f"{transport_u.attrs.get('source', 'tide model')} transports U, V "
        f"({', '.join(names)}{' + inferred minor' if infer_minor else ''})",
        f"pyTMD {_pytmd_version()}",
        f"divided by the grid depth bounded below at {min_depth:g} m (Eq 4.96-4.97; "
        f"max(depth, h_min)), rotated to grid axes, harmonic prediction "
        f"with {corrections} nodal corrections at {times.size} times {window}; flood/ebb "
        f"half-cycle maxima and principal axis (featherstar.environment.tides)")
    dims, coords = ("y", "x"), {"y": depth["y"], "x": depth["x"]}

    def var(a, **attrs):
        return xr.DataArray(a, dims=dims, coords=coords, attrs={**attrs, "provenance": prov})

    ds = xr.Dataset({
        "tidal_speed": var(grid["speed"], units="m s-1", long_name="mean maximum tidal current "
                           "speed (mean of flood and ebb means)"),
        "tidal_flood": var(grid["flood"], units="m s-1", long_name="mean of flood maxima "
                           "(flow along +tidal_axis)"),
        "tidal_ebb": var(grid["ebb"], units="m s-1", long_name="mean of ebb maxima "
                         "(flow along -tidal_axis)"),
        "tidal_speed_std": var(grid["speed_std"], units="m s-1", long_name="standard deviation "
                               "of the half-cycle maxima"),
        "tidal_axis": var(grid["axis"], units="rad", long_name="principal axis of the tidal "
                          "current, counter-clockwise from grid x, in [-pi/2, pi/2)"),
        "tidal_axis_bearing": var(grid_angle_to_bearing(grid["axis"], gamma), units="degree",
                                  long_name="flood direction, clockwise from true north"),
        "tidal_excursion": var(tidal_excursion(grid["speed"]), units="m",
                               long_name="tidal excursion s = A/c (Eq 4.101)"),
    })
    ds.attrs.update(provenance=prov, tide_constituents=" ".join(names),
                    tide_window=window, tide_n_times=int(times.size))
    return ds


def predict_tidal_currents(transport_u: xr.Dataset, transport_v: xr.Dataset,
                           depth: xr.DataArray, *, times=None, convergence=None,
                           corrections: str = "OTIS", infer_minor: bool = True,
                           min_depth: float = MIN_TIDAL_DEPTH) -> xr.Dataset:
    """Tidal current time series in grid axes (for small regions and Fig 5.34).

    Parameters
    ----------
    transport_u, transport_v, depth, times, convergence, corrections, infer_minor, min_depth
        As in :func:`tidal_fields`.

    Returns
    -------
    xarray.Dataset
        ``u_x``, ``u_y`` [m s-1] with dims (time, y, x). Memory is 16 x T x cells bytes: use
        :func:`tidal_fields` for whole grids.
    """
    times = prediction_times() if times is None else np.asarray(times).astype("datetime64[ns]")
    cx, cy, names, depth, _ = _grid_constants(transport_u, transport_v, depth, convergence,
                                              min_depth)
    ny, nx, k = cx.shape
    basis = harmonic_basis(times, names, corrections=corrections, infer_minor=infer_minor)

    def series(c):
        coef = np.empty((2 * k, ny * nx))
        flat = c.reshape(-1, k)
        coef[0::2], coef[1::2] = flat.real.T, flat.imag.T
        return (basis @ coef).reshape(times.size, ny, nx)

    coords = {"time": times, "y": depth["y"], "x": depth["x"]}
    dims = ("time", "y", "x")
    return xr.Dataset({
        "u_x": xr.DataArray(series(cx), dims=dims, coords=coords,
                            attrs={"units": "m s-1", "long_name": "tidal current along grid x"}),
        "u_y": xr.DataArray(series(cy), dims=dims, coords=coords,
                            attrs={"units": "m s-1", "long_name": "tidal current along grid y"}),
    })


# --------------------------------------------------------------------------------------------
# From a tide model
# --------------------------------------------------------------------------------------------
def _model_transports(model):
    """(U, V) pyTMD Datasets from a pyTMD model object, a DataTree, a mapping or a pair."""
    try:
        import pyTMD.io
        is_model = isinstance(model, pyTMD.io.model)
    except ImportError:  # pragma: no cover - pyTMD is a dependency
        is_model = False
    if is_model:
        try:
            with warnings.catch_warnings():  # pyTMD writes its CRS as a PROJ dict
                warnings.filterwarnings("ignore", "You will likely lose", UserWarning)
                return model.open_dataset(group="U"), model.open_dataset(group="V")
        except (FileNotFoundError, OSError) as exc:
            raise InputError(f"cannot open the tide model files: {exc}",
                             source=getattr(model, "directory", None), variable="U",
                             fix="download CATS2008 (featherstar data fetch cats2008)") from exc
    if isinstance(model, tuple | list) and len(model) == 2:
        return model[0], model[1]
    getter = model.get if hasattr(model, "get") else None
    if getter is not None:
        for ku, kv in (("U", "V"), ("u", "v")):
            if ku in model and kv in model:
                a, b = model[ku], model[kv]
                a = a.to_dataset() if hasattr(a, "to_dataset") else a
                b = b.to_dataset() if hasattr(b, "to_dataset") else b
                return a, b
    raise InputError(f"cannot read tidal transports from a {type(model).__name__}",
                     variable="model",
                     fix="pass pyTMD.io.model(...).from_database('CATS2008') or (U, V) Datasets")


def _interp_to_grid(ds: xr.Dataset, grid: xr.Dataset, extrapolate: bool,
                    cutoff: float) -> xr.Dataset:
    """Interpolate a pyTMD constants Dataset (in its own ``crs``) to the EPSG:3031 grid."""
    names = _constituent_names(ds, "tide model")
    xx, yy = np.meshgrid(grid["x"].values, grid["y"].values)
    with warnings.catch_warnings():  # pyTMD round-trips the CRS through a PROJ string
        warnings.filterwarnings("ignore", "You will likely lose", UserWarning)
        X, Y = ds.tmd.coords_as(xx.ravel(), yy.ravel(), crs=3031, type="trajectory")
        pts = ds[names].tmd.interp(X, Y, extrapolate=extrapolate, cutoff=cutoff)
    coords = {"y": grid["y"], "x": grid["x"]}
    return xr.Dataset(
        {n: xr.DataArray(np.asarray(pts[n].values).reshape(xx.shape), dims=("y", "x"),
                         coords=coords, attrs=ds[n].attrs) for n in names},
        attrs=ds.attrs)


def tidal_fields_from_model(model, grid: xr.Dataset, *, depth: xr.DataArray | None = None,
                            extrapolate: bool = True,
                            cutoff: float = 10.0, **kwargs) -> xr.Dataset:
    """``tidal_speed`` and ``tidal_axis`` on the grid from a tide model (CATS2008).

    Parameters
    ----------
    model : pyTMD.io.model, xarray.DataTree, mapping or (U, V) tuple
        The tide model: what ``readers.cats2008.cats2008_model(directory)`` returns, or
        ``pyTMD.io.model(directory).from_database("CATS2008")`` (OTIS binaries, Egbert &
        Erofeeva 2002; CATS2008, Padman et al. 2008) or ``"CATS2008-v2023"`` (TMD3 NetCDF), or
        transports ``U``, ``V`` [m^2 s-1] as pyTMD Datasets on the model's own grid (with its
        ``crs`` attribute) or already on ``grid``.
    grid : xarray.Dataset
        The EPSG:3031 grid with coordinates ``x``, ``y`` [m], ``depth`` [m, positive down] and
        (optionally) ``grid_convergence`` [rad], as from
        :func:`featherstar.environment.grid.polar_stereographic_grid` plus bathymetry.
    depth : xarray.DataArray, optional
        Depth [m] to divide by instead of ``grid["depth"]``.
    extrapolate : bool
        Fill ocean cells outside the model's wet area from the nearest model cells (pyTMD).
    cutoff : float
        Maximum extrapolation distance [km].
    **kwargs
        Passed to :func:`tidal_fields` (``times``, ``infer_minor``, ``chunk_cells`` ...);
        ``corrections`` defaults to the model's own scheme.

    Returns
    -------
    xarray.Dataset
        ``tidal_speed`` [m s-1], ``tidal_axis`` [rad from grid x] and the other variables of
        :func:`tidal_fields`.
    """
    if depth is None:
        if "depth" not in grid:
            raise InputError("grid has no 'depth' variable", variable="depth",
                             fix="pass depth= or build the grid with bathymetry")
        depth = grid["depth"]
    tu, tv = _model_transports(model)
    kwargs.setdefault("corrections", getattr(model, "corrections", None) or "OTIS")
    on_grid = all(
        c in tu.coords and tu[c].size == grid[c].size
        and np.allclose(tu[c].values, grid[c].values, rtol=0, atol=1e-3) for c in ("x", "y"))
    if not on_grid:
        tu, tv = (_interp_to_grid(ds, grid, extrapolate, cutoff) for ds in (tu, tv))
    conv = grid if "grid_convergence" in grid else None
    return tidal_fields(tu, tv, depth, convergence=conv, **kwargs)
