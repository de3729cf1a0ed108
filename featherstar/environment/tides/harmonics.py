"""Constants and small functions of the tidal prediction (thesis Sec 4.7.3, 4.8.1; SPEC §8).

The constants of the prediction, the tidal excursion, prediction times, pyTMD's harmonic basis
and the bounded depth that transports are divided by.

See :mod:`featherstar.environment.tides` for the method and conventions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from ..._typing import ArrayLike, FloatArray, Numeric
from ...errors import InputError

#: Time factor of the semi-diurnal cycle c = 2 pi / 43 200 s [rad s-1] (Eq 4.98).
C_SEMIDIURNAL = 2.0 * np.pi / 43200.0
#: Epoch of pyTMD's tide time (days since).
TIDE_EPOCH = np.datetime64("1992-01-01T00:00:00", "ns")
#: The ten constituents of thesis Tab 4.7.
THESIS_CONSTITUENTS = ("m2", "s2", "n2", "k2", "k1", "o1", "p1", "q1", "mf", "mm")
#: The thesis's prediction window (1-28 January 2018, hourly).
THESIS_START = "2018-01-01T00:00:00"
THESIS_DAYS = 28.0
#: Least water depth [m] that a tidal transport is divided by (SPEC §8; docs/decisions.md): a
#: cell whose grid depth is shallower gets the velocity of a 10 m water column.
MIN_TIDAL_DEPTH = 10.0
#: Cells per chunk of the prediction (about 90 MB per (time, cells) float64 array at 672 h).
CHUNK_CELLS = 16384


# --------------------------------------------------------------------------------------------
# Small pure functions
# --------------------------------------------------------------------------------------------
def tidal_excursion(amplitude: float | FloatArray | xr.DataArray, c: float = C_SEMIDIURNAL
                    ) -> float | FloatArray | xr.DataArray:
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


def prediction_times(start: str | np.datetime64 = THESIS_START, days: float = THESIS_DAYS,
                     step_hours: float = 1.0) -> NDArray[np.datetime64]:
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
    # numpy's stubs accept no unit for a datetime64 argument (numpy itself converts it)
    return np.datetime64(start, "ns") + step * np.arange(n)  # type: ignore[call-overload]


def tide_time(times: ArrayLike) -> FloatArray:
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


def harmonic_basis(times: ArrayLike, constituents: Sequence[str], *, corrections: str = "OTIS",
                   infer_minor: bool = True, deltat: float = 0.0) -> np.ndarray:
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


def bounded_depth(depth: ArrayLike | xr.DataArray, min_depth: float = MIN_TIDAL_DEPTH
                  ) -> FloatArray | xr.DataArray:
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
        # a ufunc of a DataArray is a DataArray (__array_ufunc__); numpy's stubs say ndarray
        return np.maximum(depth, float(min_depth)).where(depth > 0)  # type: ignore[union-attr]
    d = np.asarray(depth, float)
    with np.errstate(invalid="ignore"):
        return np.where(d > 0, np.maximum(d, float(min_depth)), np.nan)


def transports_to_velocity(transport: Numeric | NDArray[np.complexfloating],
                           depth: ArrayLike | xr.DataArray,
                           min_depth: float = MIN_TIDAL_DEPTH) -> np.ndarray | xr.DataArray:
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
    transport : float, ndarray or DataArray (complex or real)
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
