"""Settlement footprints: the habitable cells visited along Lagrangian tracks.

Positions recorded every ``record_interval`` are joined by straight segments sampled at
≤ 1/4 cell, so no crossed cell is missed (up to corner cuts shorter than a quarter cell).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, BoolArray, FloatArray, LagrangianEngine
from ...errors import InputError
from .engines import ENGINES, _import_parcels, advect_parcels, advect_rk4
from .field import _SECONDS_PER_DAY, LagrangianField, lagrangian_field, release_positions

__all__ = ["lagrangian_footprints", "visited_cells"]



def _densify(tx: FloatArray, ty: FloatArray, max_step: float) -> tuple[FloatArray, FloatArray]:
    """Sample every recorded segment at ≤ *max_step* m; returns (m·n_seg + 1, n) tracks."""
    if tx.shape[0] < 2:
        return tx, ty
    seg = np.hypot(np.diff(tx, axis=0), np.diff(ty, axis=0))
    longest = np.nanmax(seg) if np.isfinite(seg).any() else 0.0
    m = int(min(256, max(1, np.ceil(longest / max_step))))
    if m == 1:
        return tx, ty
    f = (np.arange(m) / m)[None, :, None]
    dx = np.diff(tx, axis=0)[:, None]
    dy = np.diff(ty, axis=0)[:, None]
    sx = (tx[:-1, None] + f * dx).reshape(-1, tx.shape[1])
    sy = (ty[:-1, None] + f * dy).reshape(-1, ty.shape[1])
    return np.concatenate([sx, tx[-1:]]), np.concatenate([sy, ty[-1:]])


def visited_cells(field: LagrangianField, tx: ArrayLike, ty: ArrayLike, owner: ArrayLike,
                  n_owners: int, *, tides: bool = False) -> BoolArray:
    """Cells visited by the tracks of every owner, until a particle leaves or beaches.

    Parameters
    ----------
    field : LagrangianField
        The field the tracks were computed on.
    tx, ty : numpy.ndarray
        (n_records + 1, n_particles) positions, m (NaN once off the grid).
    owner : numpy.ndarray of int
        Source index of every particle.
    n_owners : int
        Number of sources.
    tides : bool, optional
        Also count the tidal band x + λ·(A/c)·ê_tide, λ ∈ [−1, 1], of every track sample
        (the lateral spread of the built-in kernel, :mod:`.kernel`; Eq 4.101).

    Returns
    -------
    numpy.ndarray of bool
        (n_owners, ny, nx) on the environment's (y, x) layout: ocean cells entered by any
        particle of the source before it left the grid or entered a land cell.
    """
    dx, dy = field.spacing
    sx, sy = _densify(np.asarray(tx, float), np.asarray(ty, float), 0.25 * min(dx, dy))
    ny, nx = field.ocean.shape
    ok = np.isfinite(sx) & np.isfinite(sy)
    col = np.rint((np.where(ok, sx, field.x[0]) - field.x[0]) / dx).astype(np.int64)
    row = np.rint((np.where(ok, sy, field.y[0]) - field.y[0]) / dy).astype(np.int64)
    ok &= (col >= 0) & (col < nx) & (row >= 0) & (row < ny)
    col, row = np.clip(col, 0, nx - 1), np.clip(row, 0, ny - 1)
    stopped = ~ok | ~field.ocean[row, col]            # off the grid or beached
    ok &= ~np.maximum.accumulate(stopped, axis=0)      # the track ends at the first stop
    if field.flip_rows:
        row = ny - 1 - row
    own = np.broadcast_to(np.asarray(owner, dtype=np.int64)[None], ok.shape)
    keys = [own[ok] * (ny * nx) + row[ok] * nx + col[ok]]
    if tides and field.tide_u is not None:
        from .kernel import band_samples, interleaved_field

        w = interleaved_field(field, True)
        n_band = band_samples(w, min(dx, dy))
        arow = ny - 1 - row if field.flip_rows else row     # back to the field's layout
        bx, by = w[arow, col, 2], w[arow, col, 3]
        for q in range(n_band + 1):
            lam = -1.0 + 2.0 * q / n_band
            bc = np.rint((np.where(ok, sx, field.x[0]) + lam * bx - field.x[0]) / dx)
            br = np.rint((np.where(ok, sy, field.y[0]) + lam * by - field.y[0]) / dy)
            inb = ok & (bc >= 0) & (bc < nx) & (br >= 0) & (br < ny)
            bc = np.clip(bc, 0, nx - 1).astype(np.int64)
            br = np.clip(br, 0, ny - 1).astype(np.int64)
            inb &= field.ocean[br, bc]
            if field.flip_rows:
                br = ny - 1 - br
            keys.append(own[inb] * (ny * nx) + br[inb] * nx + bc[inb])
    flat = np.unique(np.concatenate(keys))
    out = np.zeros(n_owners * ny * nx, dtype=bool)
    out[flat] = True
    return out.reshape(n_owners, ny, nx)


def lagrangian_footprints(env: xr.Dataset, rows: ArrayLike, cols: ArrayLike, *,
                          pelagic_days: float = 75.0,
                          engine: LagrangianEngine = "parcels", dt: float = 3600.0,
                          particles_per_cell: int = 1,
                          record_interval: float = _SECONDS_PER_DAY,
                          currents: bool = True, tides: bool = False) -> BoolArray:
    """Cells visited by larvae released in each source cell (before habitability).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    rows, cols : array_like of int
        Source cells on the (y, x) grid of *env*.
    pelagic_days : float, optional
        Drift duration P, d (75, Tab 5.9).
    engine : {"parcels", "rk4"}, optional
        Lagrangian engine (module docstring).
    dt : float, optional
        Fixed RK4 time step, s (3600).
    particles_per_cell : int, optional
        Particles per source cell: 1 (centre) or a square number.
    record_interval : float, optional
        Time between recorded positions, s (tracks are densified in between).
    currents : bool, optional
        False: still water.
    tides : bool, optional
        Widen the footprint by the tidal excursion band (Eq 4.101), as the built-in kernel.

    Returns
    -------
    numpy.ndarray of bool
        (n_sources, ny, nx) visited ocean cells per source (each includes its source cell).

    Raises
    ------
    InputError
        For an unknown engine, bad times, or ``engine="parcels"`` without Parcels.
    """
    if engine not in ENGINES:
        raise InputError(f"unknown engine {engine!r}", variable="engine",
                         fix=f"use one of {', '.join(ENGINES)}")
    if engine == "parcels":
        _import_parcels()
    field = lagrangian_field(env, currents=currents, tides=tides)
    px, py, owner = release_positions(field, rows, cols, particles_per_cell)
    advect = advect_parcels if engine == "parcels" else advect_rk4
    tx, ty = advect(field, px, py, pelagic_days=pelagic_days, dt=dt,
                    record_interval=record_interval)
    out = visited_cells(field, tx, ty, owner, np.atleast_1d(rows).size, tides=tides)
    r = np.atleast_1d(np.asarray(rows, dtype=int))
    c = np.atleast_1d(np.asarray(cols, dtype=int))
    out[np.arange(r.size), r, c] = True          # the source cell, even on a land edge case
    return out
