"""Velocity field and particle release of the Lagrangian drift (thesis Sec 4.8; SPEC §9).

:class:`LagrangianField` is the steady grid-axis velocity both engines read (the ENV.nc
currents times the EPSG:3031 point scale factor, so particles travel true metres);
:func:`release_positions` places particles on a lattice inside each source cell.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pyproj
import xarray as xr

from ..._typing import ArrayLike, BoolArray, FloatArray, IntArray
from ...errors import InputError

__all__ = ["LagrangianField", "lagrangian_field", "release_positions"]



_SECONDS_PER_DAY = 86_400.0


@dataclasses.dataclass(frozen=True, eq=False)
class LagrangianField:
    """A steady 2-D velocity field on ascending grid axes (the input of both engines).

    Attributes
    ----------
    x, y : numpy.ndarray
        Ascending cell-centre coordinates, EPSG:3031 m (nx,), (ny,).
    u, v : numpy.ndarray
        Grid-coordinate velocity k·(u_x, u_y) at the centres, m s-1 of grid coordinates,
        (ny, nx) with row 0 at y[0]; 0 on land.
    ocean : numpy.ndarray of bool
        Ocean cells on the same ascending layout.
    flip_rows : bool
        True when the environment's rows run with decreasing y (north-up layout): row r of
        the field is row ny - 1 - r of the environment.
    tide_u, tide_v : numpy.ndarray or None
        Tidal vector k·A·ê_tide at the centres, m s-1 of grid coordinates (ny, nx), the
        axis's sign chosen with a non-negative x component (an axis has no sign; the same
        field in both engines), 0 on land; None without tides.
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    ocean: np.ndarray
    flip_rows: bool
    tide_u: np.ndarray | None = None
    tide_v: np.ndarray | None = None

    @property
    def spacing(self) -> tuple[float, float]:
        """Cell size (dx, dy), m."""
        return float(self.x[1] - self.x[0]), float(self.y[1] - self.y[0])


def lagrangian_field(env: xr.Dataset, *, currents: bool = True,
                     tides: bool = False) -> LagrangianField:
    """Velocity field of *env* for particle advection (grid axes, scale-factor corrected).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract): ``x``, ``y`` (EPSG:3031 m, regular), ``lon``,
        ``lat`` (degrees), ``current_x``, ``current_y`` (m s-1 along grid x, y), ``ocean``.
    currents : bool, optional
        False gives still water (no transport).
    tides : bool, optional
        Also build the tidal vectors k·A·(cos θ, sin θ) from ``tidal_speed`` A (m s-1) and
        ``tidal_axis`` θ (rad from grid x), signed so that their x component is ≥ 0.

    Returns
    -------
    LagrangianField
        u, v = k·(current_x, current_y), k the EPSG:3031 point scale factor (conformal, so
        the same along both axes), NaN and land set to 0.
    """
    x = np.asarray(env["x"].values, dtype=float)
    y = np.asarray(env["y"].values, dtype=float)
    if x.size < 2 or y.size < 2:
        raise InputError("the grid needs at least 2 × 2 cells", variable="x, y")
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    ux = np.asarray(env["current_x"].transpose("y", "x").values, dtype=float)
    uy = np.asarray(env["current_y"].transpose("y", "x").values, dtype=float)
    ux = np.where(np.isfinite(ux) & ocean, ux, 0.0)
    uy = np.where(np.isfinite(uy) & ocean, uy, 0.0)
    if not currents:
        ux, uy = np.zeros_like(ux), np.zeros_like(uy)
    lon = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
    lat = np.asarray(env["lat"].transpose("y", "x").values, dtype=float)
    k = np.asarray(pyproj.Proj("EPSG:3031").get_factors(lon, lat).meridional_scale,
                   dtype=float).reshape(ocean.shape)
    k = np.where(np.isfinite(k), k, 1.0)
    flip = bool(y[1] < y[0])
    if x[1] < x[0]:
        raise InputError("x must increase along the columns", variable="x")

    def asc(a: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(a[::-1] if flip else a)

    tu = tv = None
    if tides:
        amp = np.asarray(env["tidal_speed"].transpose("y", "x").values, dtype=float)
        axis = np.asarray(env["tidal_axis"].transpose("y", "x").values, dtype=float)
        ok = np.isfinite(amp) & np.isfinite(axis) & ocean
        amp = np.where(ok, np.abs(amp), 0.0)
        axis = np.where(ok, axis, 0.0)
        ax, ay = np.cos(axis), np.sin(axis)
        sign = np.where((ax < 0) | ((ax == 0) & (ay < 0)), -1.0, 1.0)
        tu, tv = asc(k * amp * sign * ax), asc(k * amp * sign * ay)
    return LagrangianField(x=x, y=y[::-1].copy() if flip else y, u=asc(k * ux),
                           v=asc(k * uy), ocean=asc(ocean), flip_rows=flip, tide_u=tu,
                           tide_v=tv)


def release_positions(field: LagrangianField, rows: ArrayLike, cols: ArrayLike,
                      particles_per_cell: int = 1) -> tuple[FloatArray, FloatArray, IntArray]:
    """Release positions in the source cells (environment row/col indices).

    Parameters
    ----------
    field : LagrangianField
        Field of the environment.
    rows, cols : array_like of int
        Source cells, in the environment's (y, x) layout.
    particles_per_cell : int, optional
        1 (the centre, as the grid engine's edges start) or a square n² (an n × n lattice of
        sub-cell centres).

    Returns
    -------
    px, py : numpy.ndarray
        Positions, EPSG:3031 m.
    owner : numpy.ndarray of int
        Index of the source cell (position in *rows*) of every particle.
    """
    from ...validation import check_number

    particles_per_cell = check_number(particles_per_cell, "particles_per_cell", low=1,
                                      high=10_000, integer=True, fix="use 1, 4, 9, 16, ...")
    n = int(round(np.sqrt(particles_per_cell)))
    if particles_per_cell < 1 or n * n != particles_per_cell:
        raise InputError(f"must be a square number ≥ 1, got {particles_per_cell}",
                         variable="particles_per_cell", fix="use 1, 4, 9, 16, ...")
    rows = np.atleast_1d(np.asarray(rows, dtype=int))
    cols = np.atleast_1d(np.asarray(cols, dtype=int))
    ny = field.y.size
    arow = ny - 1 - rows if field.flip_rows else rows
    dx, dy = field.spacing
    frac = (np.arange(n) + 0.5) / n - 0.5
    ox, oy = (a.ravel() for a in np.meshgrid(frac * dx, frac * dy))
    px = (field.x[cols][:, None] + ox[None]).ravel()
    py = (field.y[arow][:, None] + oy[None]).ravel()
    owner = np.repeat(np.arange(rows.size), n * n)
    return px, py, owner


def _bilinear(field: LagrangianField, px: FloatArray,
              py: FloatArray) -> tuple[FloatArray, FloatArray, BoolArray]:
    """(u, v, inside) at positions; NaN velocity outside the hull of the centres."""
    dx, dy = field.spacing
    fx = (px - field.x[0]) / dx
    fy = (py - field.y[0]) / dy
    nx, ny = field.x.size, field.y.size
    inside = (fx >= 0.0) & (fx <= nx - 1) & (fy >= 0.0) & (fy <= ny - 1)
    fx = np.where(inside, fx, 0.0)
    fy = np.where(inside, fy, 0.0)
    i = np.clip(np.floor(fx).astype(np.int64), 0, nx - 2)
    j = np.clip(np.floor(fy).astype(np.int64), 0, ny - 2)
    tx, ty = fx - i, fy - j

    def interp(a: FloatArray) -> FloatArray:
        return ((1 - tx) * (1 - ty) * a[j, i] + tx * (1 - ty) * a[j, i + 1]
                + (1 - tx) * ty * a[j + 1, i] + tx * ty * a[j + 1, i + 1])

    u = np.where(inside, interp(field.u), np.nan)
    v = np.where(inside, interp(field.v), np.nan)
    return u, v, inside
