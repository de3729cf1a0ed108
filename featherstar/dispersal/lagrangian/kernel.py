"""The built-in particle-tracking kernel: RK4 on the mean current, the tidal band, first visits.

:func:`track_first_visits` advects every particle with the classical fixed-step RK4 scheme
through the bilinear mean current of :mod:`.field` and records, per particle, each *target*
cell it enters and the time it first got there. It is compiled with numba (one particle per
loop iteration, ``prange`` over particles): profiled on the default 801 × 801 grid, the
NumPy RK4 of :func:`~featherstar.dispersal.lagrangian.engines.advect_rk4` runs ~0.1 M
particle-steps s-1, 81 % of it in the temporaries of the bilinear gathers, which a compiled
loop keeps in registers (the target of docs/decisions.md, "Particle-tracking larval drift":
0.4 × 10⁹ particle-steps in ≤ 60 s).

Kernel (the same advection as :func:`~featherstar.dispersal.lagrangian.engines.advect_rk4`
and :func:`~featherstar.dispersal.lagrangian.engines.advect_parcels`)::

    dx/dt = U(x)        U the scale-factor-corrected mean current, bilinear on the centres

The semi-diurnal tide (Eq 4.98-4.101) enters as its excursion, a lateral spread: a larva on
the mean track at x oscillates along the tidal axis by ± s_tide = A/c (c = 2π/43 200 s,
Eq 4.101) within half a tidal period, so every cell of the band x + λ·(A/c)·ê_tide,
λ ∈ [−1, 1] (A, ê_tide of the track's cell, sampled at ≤ ¼ cell) counts as visited at the
time the track passes x. The band contains the track, so tides never close a footprint cell
nor delay a first visit (SPEC §9: tides only widen what is reachable); the mean track is
what beaches or leaves the grid.

Cells: a position belongs to the cell of the nearest centre. After every RK4 step the
straight segment from the previous position is sampled at ≤ 1/4 cell, the entry time of a
cell interpolated linearly to its boundary; a particle stops (for good) at the first sample
on land or outside the hull of the centres, or when an RK4 stage leaves that hull.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..._typing import ArrayLike, BoolArray, FloatArray, IntArray
from .field import LagrangianField

__all__ = ["band_samples", "interleaved_field", "track_first_visits"]


@numba.njit(inline="always", cache=True, error_model="numpy")
def _velocity(x: float, y: float, x0: float, y0: float, dx: float, dy: float,
              w: FloatArray) -> tuple[float, float, bool]:
    """(u, v, inside) at (x, y): bilinear mean current of the interleaved field *w*.

    *w* is (ny, nx, 4): u, v, then the tidal excursion vector, one cache line per corner.
    """
    ny, nx, _ = w.shape
    fx = (x - x0) / dx
    fy = (y - y0) / dy
    if not (fx >= 0.0 and fx <= nx - 1 and fy >= 0.0 and fy <= ny - 1):
        return 0.0, 0.0, False
    i = min(int(math.floor(fx)), nx - 2)
    j = min(int(math.floor(fy)), ny - 2)
    tx = fx - i
    ty = fy - j
    w00 = (1.0 - tx) * (1.0 - ty)
    w01 = tx * (1.0 - ty)
    w10 = (1.0 - tx) * ty
    w11 = tx * ty
    uu = w00 * w[j, i, 0] + w01 * w[j, i + 1, 0] + w10 * w[j + 1, i, 0] + w11 * w[j + 1, i + 1, 0]
    vv = w00 * w[j, i, 1] + w01 * w[j, i + 1, 1] + w10 * w[j + 1, i, 1] + w11 * w[j + 1, i + 1, 1]
    return uu, vv, True


@numba.njit(inline="always", cache=True, error_model="numpy")
def _record(p: int, tgt: int, t: float, count: int, max_visits: int, out_cell: np.ndarray,
            out_time: np.ndarray, overflow: BoolArray) -> int:
    """Append target *tgt* at time *t* to particle *p*'s visits unless already there."""
    for q in range(count):
        if out_cell[p, q] == tgt:
            return count
    if count < max_visits:
        out_cell[p, count] = tgt
        out_time[p, count] = t
        return count + 1
    overflow[p] = True
    return count


@numba.njit(inline="always", cache=True, error_model="numpy")
def _band(p: int, sx: float, sy: float, row: int, col: int, t: float, w: FloatArray,
          n_band: int, x0: float, y0: float, dx: float, dy: float, cell_id: np.ndarray,
          band_last: IntArray, count: int, max_visits: int, out_cell: np.ndarray,
          out_time: np.ndarray, overflow: BoolArray) -> int:
    """Record the target cells of the tidal band (sx, sy) + λ·(A/c)·ê_tide, λ ∈ [−1, 1]."""
    ny, nx, _ = w.shape
    bx = w[row, col, 2]
    by = w[row, col, 3]
    if bx == 0.0 and by == 0.0:
        return count
    # as few samples as keep them ≤ ¼ cell apart here (most cells: the two ends)
    nb = min(n_band, max(1, int(math.ceil(2.0 * math.hypot(bx, by) / (0.25 * min(dx, dy))))))
    for q in range(nb + 1):
        lam = -1.0 + 2.0 * q / nb
        bc = int(round((sx + lam * bx - x0) / dx))
        br = int(round((sy + lam * by - y0) / dy))
        if bc < 0 or bc >= nx or br < 0 or br >= ny:
            continue
        cb = br * nx + bc
        if cb == band_last[q]:
            continue
        band_last[q] = cb
        tgt = cell_id[cb]
        if tgt >= 0:
            count = _record(p, tgt, t, count, max_visits, out_cell, out_time, overflow)
    return count


@numba.njit(parallel=True, cache=True, error_model="numpy")
def _kernel(  # noqa: C901  (one numba prange loop: split into helpers, the hot loop runs slower)
        px: FloatArray, py: FloatArray, x0: float, y0: float, dx: float, dy: float,
        w: FloatArray, n_band: int, dt: float, n_steps: int, cell_id: np.ndarray,
        max_visits: int, out_cell: np.ndarray, out_time: np.ndarray, out_count: np.ndarray,
        overflow: BoolArray) -> None:
    """Advect every particle (``prange``) and write its first visits into the ``out_*`` arrays."""
    n = px.size
    ny, nx, _ = w.shape
    quarter = 0.25 * min(dx, dy)
    for p in numba.prange(n):
        x = px[p]
        y = py[p]
        count = 0
        band_last = np.full(n_band + 1, -1, dtype=np.int64)
        col = int(round((x - x0) / dx))
        row = int(round((y - y0) / dy))
        if col < 0 or col >= nx or row < 0 or row >= ny:
            out_count[p] = 0
            continue
        last = row * nx + col
        if cell_id[last] == -2:      # released on land: never moves
            out_count[p] = 0
            continue
        if cell_id[last] >= 0:
            out_cell[p, 0] = cell_id[last]
            out_time[p, 0] = 0.0
            count = 1
        if n_band > 0:
            count = _band(p, x, y, row, col, 0.0, w, n_band, x0, y0, dx, dy, cell_id,
                          band_last, count, max_visits, out_cell, out_time, overflow)
        alive = True
        for s in range(n_steps):
            k1u, k1v, ok1 = _velocity(x, y, x0, y0, dx, dy, w)
            k2u, k2v, ok2 = _velocity(x + 0.5 * dt * k1u, y + 0.5 * dt * k1v, x0, y0,
                                      dx, dy, w)
            k3u, k3v, ok3 = _velocity(x + 0.5 * dt * k2u, y + 0.5 * dt * k2v, x0, y0,
                                      dx, dy, w)
            k4u, k4v, ok4 = _velocity(x + dt * k3u, y + dt * k3v, x0, y0, dx, dy, w)
            if not (ok1 and ok2 and ok3 and ok4):
                break
            xn = x + dt / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u)
            yn = y + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
            m = max(1, int(math.ceil(math.hypot(xn - x, yn - y) / quarter)))
            for k in range(1, m + 1):
                f = k / m
                sx = x + f * (xn - x)
                sy = y + f * (yn - y)
                col = int(round((sx - x0) / dx))
                row = int(round((sy - y0) / dy))
                if col < 0 or col >= nx or row < 0 or row >= ny:
                    alive = False
                    break
                c = row * nx + col
                if c != last:
                    # entry time: where the segment from the previous sample crosses the
                    # cell boundary (the later crossing when both axes change), linear
                    lcol = last % nx
                    lrow = last // nx
                    g = 0.0
                    fx0 = (x + (k - 1) / m * (xn - x) - x0) / dx
                    fy0 = (y + (k - 1) / m * (yn - y) - y0) / dy
                    fx1 = (sx - x0) / dx
                    fy1 = (sy - y0) / dy
                    if col != lcol and fx1 != fx0:
                        g = max(g, (0.5 * (col + lcol) - fx0) / (fx1 - fx0))
                    if row != lrow and fy1 != fy0:
                        g = max(g, (0.5 * (row + lrow) - fy0) / (fy1 - fy0))
                    g = min(max(g, 0.0), 1.0)
                    last = c
                    tgt = cell_id[c]
                    if tgt == -2:                      # land: beached
                        alive = False
                        break
                    if tgt >= 0:
                        count = _record(p, tgt, (s + (k - 1 + g) / m) * dt, count,
                                        max_visits, out_cell, out_time, overflow)
                if n_band > 0:
                    count = _band(p, sx, sy, row, col, (s + f) * dt, w, n_band, x0, y0, dx,
                                  dy, cell_id, band_last, count, max_visits, out_cell,
                                  out_time, overflow)
            if not alive:
                break
            x = xn
            y = yn
        out_count[p] = count


def interleaved_field(field: LagrangianField, tide: bool) -> FloatArray:
    """(ny, nx, 4) float64 array of *field*: u, v and the tidal excursion vector.

    The excursion vector is (tide_u, tide_v)/c, in grid metres (Eq 4.101); 0 when *tide* is
    off.
    """
    from ...dispersal.graph import TIDAL_FREQUENCY

    w = np.zeros(field.u.shape + (4,), dtype=np.float64)
    w[..., 0], w[..., 1] = field.u, field.v
    if tide and field.tide_u is not None:
        assert field.tide_v is not None, "lagrangian_field sets tide_u and tide_v together"
        w[..., 2] = field.tide_u / TIDAL_FREQUENCY
        w[..., 3] = field.tide_v / TIDAL_FREQUENCY
    return w


def band_samples(w: np.ndarray, spacing: float) -> int:
    """Intervals of the tidal band [−1, 1]·(A/c)·ê sampled at ≤ ¼ cell (0: no tide)."""
    longest = float(np.max(np.hypot(w[..., 2], w[..., 3]))) if w.size else 0.0
    return 0 if longest == 0.0 else max(2, int(np.ceil(2.0 * longest / (0.25 * spacing))))


def track_first_visits(field: LagrangianField, px: ArrayLike, py: ArrayLike, *, n_steps: int,
                       dt: float, tide: bool, cell_id: np.ndarray, max_visits: int = 128
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Advect particles and record their first visit of every target cell (numba kernel).

    Parameters
    ----------
    field : LagrangianField
        Velocity field (ascending axes; tide vectors used when *tide*).
    px, py : array_like
        Release positions, EPSG:3031 m.
    n_steps : int
        Number of RK4 steps.
    dt : float
        Time step, s.
    tide : bool
        Count the tidal excursion band ± A/c along the tidal axis (Eq 4.101).
    cell_id : numpy.ndarray of int32
        (ny·nx,) on the field's ascending layout: the id recorded for a target cell (≥ 0),
        −1 for an ocean cell that is not a target, −2 for land (the particle stops).
    max_visits : int, optional
        Visits kept per particle; the call doubles it and repeats until no particle
        overflows.

    Returns
    -------
    cells : numpy.ndarray of int32
        (n, max_visits) target ids, the first ``counts[p]`` valid.
    seconds : numpy.ndarray of float32
        (n, max_visits) time of the first visit, s since release (0 for the release cell).
    counts : numpy.ndarray of int32
        (n,) visits recorded per particle.
    """
    px = np.ascontiguousarray(px, dtype=np.float64)
    py = np.ascontiguousarray(py, dtype=np.float64)
    n = px.size
    dx, dy = field.spacing
    w = interleaved_field(field, tide)
    n_band = band_samples(w, min(dx, dy))
    cell_id = np.ascontiguousarray(cell_id, dtype=np.int32)
    while True:
        cells = np.empty((n, max_visits), dtype=np.int32)
        seconds = np.empty((n, max_visits), dtype=np.float32)
        counts = np.zeros(n, dtype=np.int32)
        overflow = np.zeros(n, dtype=np.bool_)
        _kernel(px, py, float(field.x[0]), float(field.y[0]), float(dx), float(dy), w,
                int(n_band), float(dt), int(n_steps), cell_id, int(max_visits), cells, seconds,
                counts, overflow)
        if not overflow.any():
            return cells, seconds, counts
        max_visits *= 2
