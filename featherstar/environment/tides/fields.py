"""Tidal fields on the grid (Eq 4.96-4.97, Figs 5.33-5.34).

Harmonic prediction at every ocean cell, chunked over cells, and the flood / ebb statistics.

See :mod:`featherstar.environment.tides` for the method and conventions.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import xarray as xr
from numpy.typing import DTypeLike, NDArray

from ..._typing import ArrayLike, FloatArray, IntArray
from ...errors import InputError
from ..currents.mean import _check_same_grid, convergence_on, grid_angle_to_bearing
from ..grid import provenance, rotate_to_grid
from .harmonics import (
    CHUNK_CELLS,
    MIN_TIDAL_DEPTH,
    bounded_depth,
    harmonic_basis,
    prediction_times,
    tidal_excursion,
)
from .statistics import (
    _aggregate,
    _half_cycles,
)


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


def _transport_array(ds: xr.Dataset, names: Sequence[str], what: str, template: xr.DataArray
                     ) -> np.ndarray:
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


def _check_depth(depth: object) -> xr.DataArray:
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
def _grid_constants(transport_u: xr.Dataset, transport_v: xr.Dataset, depth: xr.DataArray,
                    convergence: xr.Dataset | xr.DataArray | None,
                    min_depth: float = MIN_TIDAL_DEPTH
                    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128], list[str],
                               xr.DataArray, FloatArray]:
    """Velocity constants in grid axes [m s-1], constituent names, depth and grid convergence.

    The constants are (y, x, K) complex arrays of the transports divided by
    :func:`bounded_depth`; the grid convergence is in rad.
    """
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


def _stats_chunk(basis: FloatArray, cx: NDArray[np.complex128], cy: NDArray[np.complex128],
                 dtype: DTypeLike = np.float32) -> dict[str, np.ndarray]:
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
                 times: ArrayLike | None = None,
                 convergence: xr.Dataset | xr.DataArray | None = None, corrections: str = "OTIS",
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

    def work(s: int) -> tuple[IntArray, dict[str, np.ndarray]]:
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

    def var(a: ArrayLike, **attrs: str) -> xr.DataArray:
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
                           depth: xr.DataArray, *, times: ArrayLike | None = None,
                           convergence: xr.Dataset | xr.DataArray | None = None,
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

    def series(c: NDArray[np.complex128]) -> FloatArray:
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
