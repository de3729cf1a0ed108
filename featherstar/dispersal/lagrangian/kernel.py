"""The built-in particle-tracking kernel: RK4 with the semi-diurnal tide and first visits.

:func:`track_first_visits` advects every particle with the classical fixed-step RK4 scheme
through the bilinear field of :mod:`.field` (mean current plus the tide of Eq 4.98,
u_tide = A·cos(c·t) along the principal axis), and records, per particle, each *target*
cell it enters and the time it first got there. It is compiled with numba (one particle per
loop iteration, ``prange`` over particles): the profile of the NumPy RK4 of
:func:`~featherstar.dispersal.lagrangian.engines.advect_rk4` on the default 801 × 801 grid
spends its time in temporary arrays of the bilinear interpolation (4 stages × 8 gathers per
step), which a compiled loop keeps in registers (issue 9: 0.4 × 10⁹ particle-steps in
≤ 60 s).

Kernel (identical in :func:`~featherstar.dispersal.lagrangian.engines.advect_parcels`)::

    dx/dt = U(x) + T(x)·cos(c·t),   c = 2π / 43 200 s      (Eq 4.98 with t from mean sea level)

U the scale-factor-corrected mean current and T = A·ê_tide the tidal vector (both bilinear
on the cell centres). Released at mean sea level (the thesis's 10 800 s of Eq 4.100), the
tide moves a particle ± A/c about its mean track, the excursion of Eq 4.101.

Cells: a position belongs to the cell of the nearest centre. After every RK4 step the
straight segment from the previous position is sampled at ≤ 1/4 cell; a particle stops
(for good) at the first sample on land or outside the hull of the centres, or when an RK4
stage leaves that hull.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["interleaved_field", "track_first_visits"]


@numba.njit(inline="always", cache=True)
def _velocity(x, y, cos_t, x0, y0, dx, dy, w):
    """(u, v, inside) at (x, y) with the tide at phase cos(c·t) = *cos_t*.

    *w* is the interleaved field (ny, nx, 4): u, v, tide_u, tide_v (one cache line per
    corner of the bilinear stencil).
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
    uu = (w00 * (w[j, i, 0] + cos_t * w[j, i, 2]) + w01 * (w[j, i + 1, 0] + cos_t * w[j, i + 1, 2])
          + w10 * (w[j + 1, i, 0] + cos_t * w[j + 1, i, 2])
          + w11 * (w[j + 1, i + 1, 0] + cos_t * w[j + 1, i + 1, 2]))
    vv = (w00 * (w[j, i, 1] + cos_t * w[j, i, 3]) + w01 * (w[j, i + 1, 1] + cos_t * w[j, i + 1, 3])
          + w10 * (w[j + 1, i, 1] + cos_t * w[j + 1, i, 3])
          + w11 * (w[j + 1, i + 1, 1] + cos_t * w[j + 1, i + 1, 3]))
    return uu, vv, True


@numba.njit(parallel=True, cache=True)
def _kernel(px, py, x0, y0, dx, dy, w, phase, dt, n_steps, cell_id, max_visits, out_cell,
            out_time, out_count, overflow):
    n = px.size
    ny, nx, _ = w.shape
    quarter = 0.25 * min(dx, dy)
    for p in numba.prange(n):
        x = px[p]
        y = py[p]
        count = 0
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
        alive = True
        for s in range(n_steps):
            c1 = phase[2 * s]
            c2 = phase[2 * s + 1]
            c3 = phase[2 * s + 2]
            k1u, k1v, ok1 = _velocity(x, y, c1, x0, y0, dx, dy, w)
            k2u, k2v, ok2 = _velocity(x + 0.5 * dt * k1u, y + 0.5 * dt * k1v, c2, x0, y0,
                                      dx, dy, w)
            k3u, k3v, ok3 = _velocity(x + 0.5 * dt * k2u, y + 0.5 * dt * k2v, c2, x0, y0,
                                      dx, dy, w)
            k4u, k4v, ok4 = _velocity(x + dt * k3u, y + dt * k3v, c3, x0, y0, dx, dy, w)
            if not (ok1 and ok2 and ok3 and ok4):
                break
            xn = x + dt / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u)
            yn = y + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
            m = int(math.ceil(math.hypot(xn - x, yn - y) / quarter))
            if m < 1:
                m = 1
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
                if c == last:
                    continue
                # entry time: where the segment from the previous sample crosses the cell
                # boundary (the later crossing when both axes change), linear in the step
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
                f = (k - 1 + g) / m
                last = c
                tgt = cell_id[c]
                if tgt == -2:                      # land: beached
                    alive = False
                    break
                if tgt < 0:
                    continue
                seen = False
                for q in range(count):
                    if out_cell[p, q] == tgt:
                        seen = True
                        break
                if not seen:
                    if count < max_visits:
                        out_cell[p, count] = tgt
                        out_time[p, count] = (s + f) * dt
                        count += 1
                    else:
                        overflow[p] = True
            if not alive:
                break
            x = xn
            y = yn
        out_count[p] = count


def interleaved_field(field, tide: bool) -> np.ndarray:
    """(ny, nx, 4) float64 array u, v, tide_u, tide_v of *field* (tide 0 when off)."""
    w = np.zeros(field.u.shape + (4,), dtype=np.float64)
    w[..., 0], w[..., 1] = field.u, field.v
    if tide and field.tide_u is not None:
        w[..., 2], w[..., 3] = field.tide_u, field.tide_v
    return w


def track_first_visits(field, px, py, *, n_steps: int, dt: float, tide: bool,
                       cell_id: np.ndarray, max_visits: int = 128):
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
        Add the semi-diurnal tide T·cos(c·t) (Eq 4.98, c = 2π/43 200 s).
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
    from ...dispersal.graph import TIDAL_FREQUENCY

    px = np.ascontiguousarray(px, dtype=np.float64)
    py = np.ascontiguousarray(py, dtype=np.float64)
    n = px.size
    dx, dy = field.spacing
    w = interleaved_field(field, tide)
    # cos(c·t) at every half step: t = 0, dt/2, dt, ... (Eq 4.98 from mean sea level)
    phase = np.cos(TIDAL_FREQUENCY * 0.5 * dt * np.arange(2 * int(n_steps) + 1))
    cell_id = np.ascontiguousarray(cell_id, dtype=np.int32)
    while True:
        cells = np.empty((n, max_visits), dtype=np.int32)
        seconds = np.empty((n, max_visits), dtype=np.float32)
        counts = np.zeros(n, dtype=np.int32)
        overflow = np.zeros(n, dtype=np.bool_)
        _kernel(px, py, float(field.x[0]), float(field.y[0]), float(dx), float(dy), w,
                phase, float(dt), int(n_steps), cell_id, int(max_visits), cells, seconds,
                counts, overflow)
        if not overflow.any():
            return cells, seconds, counts
        max_visits *= 2
