"""Lagrangian cross-check of the yearly larval drift (issue 4 item 7; SPEC §9; thesis Sec 4.8).

The grid engine (:func:`~featherstar.dispersal.simulate.drift_times`) moves larvae along the
8-neighbour drift graph: an edge i→j exists when the mean current carries a particle from
i's centre into j, and its time is L/u_a. This module integrates the same physics the
Lagrangian way — particles advected through the bilinearly interpolated current field — and
compares the two 75-day settlement footprints.

Engines
-------
``"parcels"``
    OceanParcels v4 (``parcels>=4``; Lange & van Sebille 2017, Delandmeter & van Sebille
    2019): a flat-mesh SGRID A-grid :class:`parcels.FieldSet` with the velocities on the cell
    centres, :class:`parcels.ParticleSet` and the :func:`parcels.kernels.AdvectionRK4` kernel
    with a fixed time step; particles that leave the grid are deleted by a kernel. Optional:
    it raises :class:`~featherstar.errors.InputError` when Parcels is not installed.
``"rk4"``
    The same classical fixed-step 4th-order Runge-Kutta scheme on the same bilinear field,
    vectorised with NumPy (no extra dependency; also the reference the Parcels run is checked
    against in the tests).

Common definitions (both engines)
---------------------------------
* **Field**: ``current_x``, ``current_y`` of ENV.nc (m s-1 along the EPSG:3031 grid axes,
  NaN/land = 0, as in :func:`~featherstar.dispersal.graph.edge_geometry`), multiplied by the
  point scale factor k of the polar stereographic projection (EPSG:3031 is conformal, k is
  0.973 at the pole and 1 at 71°S) so that grid coordinates advance at dx/dt = k·u: the
  particles travel true metres, as the geodesic edge lengths of the grid engine do. Values
  sit on the cell centres; the domain is the hull of the centres (a particle beyond it leaves
  the grid, and its track ends at its last recorded position inside, for both engines).
* **Release**: at the centre of every source cell, or on an n×n lattice of sub-cell centres
  (``particles_per_cell = n**2``), at t = 0, advected for ``pelagic_days``.
* **Land**: a particle that enters a land cell (``ocean`` False) is beached — its track ends
  there, like a deleted particle; the current itself is 0 on land.
* **Footprint** = the habitable cells *visited* along the tracks within the budget (not only
  the final positions), matching the grid engine's edges "drift carries a particle from i's
  centre into j": positions are recorded every ``record_interval`` and the straight segments
  between records are sampled at ≤ 1/4 cell, so no cell crossed is missed (up to corner
  cuts shorter than a quarter cell). The source cell is always in the footprint.

References
----------
Lange, M. & van Sebille, E. (2017) Parcels v0.9: prototyping a Lagrangian ocean analysis
framework for the petascale age. Geosci. Model Dev. 10, 4175-4186.
Delandmeter, P. & van Sebille, E. (2019) The Parcels v2.0 Lagrangian framework: new field
interpolation schemes. Geosci. Model Dev. 12, 3571-3584.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pyproj
import xarray as xr

from ..errors import InputError
from .environment import energy_maps, validate_environment
from .graph import edge_geometry, habitable_cells
from .scenario import Scenario
from .simulate import drift_times, resolve_origins

__all__ = [
    "DEFAULT_ORIGINS",
    "ENGINES",
    "LagrangianField",
    "advect_parcels",
    "advect_rk4",
    "compare_drift",
    "jaccard",
    "jaccard_within_one_cell",
    "lagrangian_field",
    "lagrangian_footprints",
    "parcels_version",
    "release_positions",
    "visited_cells",
]

#: Lagrangian engines of :func:`lagrangian_footprints`.
ENGINES = ("parcels", "rk4")
#: Named origins of Tab 5.10, the default origin set of :func:`compare_drift`.
DEFAULT_ORIGINS = ("AP", "AS", "KP", "RS", "WS")
#: Parcels status codes used by :func:`_delete_out_of_bounds` (checked against
#: :class:`parcels.StatusCode` at run time).
_STATUS_OUT_OF_BOUNDS = 60
_STATUS_DELETE = 30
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
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    ocean: np.ndarray
    flip_rows: bool

    @property
    def spacing(self) -> tuple[float, float]:
        """Cell size (dx, dy), m."""
        return float(self.x[1] - self.x[0]), float(self.y[1] - self.y[0])


def parcels_version() -> str | None:
    """Version of the installed OceanParcels, or None when it cannot be imported."""
    try:
        import parcels
    except ImportError:
        return None
    return str(getattr(parcels, "__version__", "unknown"))


def _import_parcels():
    """Import Parcels v4, or raise a one-line InputError saying how to get it."""
    try:
        import parcels
    except ImportError:
        raise InputError("OceanParcels is not installed", variable="engine",
                         fix="pip install 'parcels>=4', or use the built-in engine 'rk4'"
                         ) from None
    major = str(getattr(parcels, "__version__", "0")).split(".")[0]
    if not major.isdigit() or int(major) < 4 or not hasattr(parcels.FieldSet,
                                                            "from_sgrid_conventions"):
        raise InputError(f"parcels {getattr(parcels, '__version__', '?')} found; the "
                         "Lagrangian engine needs the Parcels v4 API", variable="engine",
                         fix="pip install 'parcels>=4', or use the built-in engine 'rk4'")
    if (parcels.StatusCode.ErrorOutOfBounds != _STATUS_OUT_OF_BOUNDS
            or parcels.StatusCode.Delete != _STATUS_DELETE):  # pragma: no cover
        raise InputError("unexpected Parcels status codes", variable="engine",
                         fix="use the built-in engine 'rk4'")
    return parcels


def lagrangian_field(env: xr.Dataset, *, currents: bool = True) -> LagrangianField:
    """Velocity field of *env* for particle advection (grid axes, scale-factor corrected).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract): ``x``, ``y`` (EPSG:3031 m, regular), ``lon``,
        ``lat`` (degrees), ``current_x``, ``current_y`` (m s-1 along grid x, y), ``ocean``.
    currents : bool, optional
        False gives still water (no transport).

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

    def asc(a):
        return np.ascontiguousarray(a[::-1] if flip else a)

    return LagrangianField(x=x, y=y[::-1].copy() if flip else y, u=asc(k * ux),
                           v=asc(k * uy), ocean=asc(ocean), flip_rows=flip)


def release_positions(field: LagrangianField, rows, cols, particles_per_cell: int = 1):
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
    from ..validation import check_number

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


def _bilinear(field: LagrangianField, px, py):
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

    def interp(a):
        return ((1 - tx) * (1 - ty) * a[j, i] + tx * (1 - ty) * a[j, i + 1]
                + (1 - tx) * ty * a[j + 1, i] + tx * ty * a[j + 1, i + 1])

    u = np.where(inside, interp(field.u), np.nan)
    v = np.where(inside, interp(field.v), np.nan)
    return u, v, inside


def _schedule(pelagic_days: float, dt: float, record_interval: float) -> tuple[int, int, int]:
    """(records, RK4 steps per record, total RK4 steps) of a run; validates the times."""
    if not np.isfinite(pelagic_days) or pelagic_days < 0:
        raise InputError(f"must be ≥ 0, got {pelagic_days}", variable="pelagic_days",
                         fix="give the drift duration in days, e.g. 75")
    if not np.isfinite(dt) or dt <= 0:
        raise InputError(f"must be > 0, got {dt}", variable="dt",
                         fix="give the time step in seconds, e.g. 3600")
    steps_per_record = max(1, int(round(record_interval / dt)))
    total_steps = int(round(pelagic_days * _SECONDS_PER_DAY / dt))
    n_records = int(np.ceil(total_steps / steps_per_record)) if total_steps else 0
    return n_records, steps_per_record, total_steps


def advect_rk4(field: LagrangianField, px, py, *, pelagic_days: float, dt: float = 3600.0,
               record_interval: float = _SECONDS_PER_DAY):
    """Fixed-step classical RK4 advection on the bilinear field (engine ``"rk4"``).

    Parameters
    ----------
    field : LagrangianField
        Velocity field.
    px, py : array_like
        Release positions, m.
    pelagic_days : float
        Drift duration P, d.
    dt : float, optional
        Time step, s (3600).
    record_interval : float, optional
        Time between recorded positions, s (one day; rounded to a multiple of *dt*).

    Returns
    -------
    tx, ty : numpy.ndarray
        (n_records + 1, n_particles) positions, m, from the release on; NaN once a particle
        has left the grid (its track ends there).
    """
    n_rec, per_rec, total = _schedule(pelagic_days, dt, record_interval)
    x = np.asarray(px, dtype=float).copy()
    y = np.asarray(py, dtype=float).copy()
    alive = _bilinear(field, x, y)[2]
    x[~alive] = np.nan
    y[~alive] = np.nan
    tx, ty = [x.copy()], [y.copy()]
    step = 0
    for _ in range(n_rec):
        for _ in range(min(per_rec, total - step)):
            k1u, k1v, _ = _bilinear(field, x, y)
            k2u, k2v, _ = _bilinear(field, x + 0.5 * dt * k1u, y + 0.5 * dt * k1v)
            k3u, k3v, _ = _bilinear(field, x + 0.5 * dt * k2u, y + 0.5 * dt * k2v)
            k4u, k4v, _ = _bilinear(field, x + dt * k3u, y + dt * k3v)
            x = x + dt / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u)   # NaN once any stage is out
            y = y + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
            step += 1
        tx.append(x.copy())
        ty.append(y.copy())
    return np.asarray(tx), np.asarray(ty)


def _parcels_fieldset(parcels, field: LagrangianField):
    """Flat-mesh SGRID A-grid FieldSet with U, V on the cell centres (Parcels v4)."""
    dx, dy = field.spacing
    dims = ["time", "depth", "YG", "XG"]
    ds = xr.Dataset(
        {"U": (dims, field.u[None, None]), "V": (dims, field.v[None, None])},
        coords={
            "time": (["time"], [np.timedelta64(0, "s")], {"axis": "T"}),
            "depth": (["depth"], [0.0], {"axis": "Z"}),
            "XG": (["XG"], field.x, {"axis": "X", "units": "m"}),
            "YG": (["YG"], field.y, {"axis": "Y", "units": "m"}),
            "lon": (["XG"], field.x, {"axis": "X", "units": "m"}),
            "lat": (["YG"], field.y, {"axis": "Y", "units": "m"}),
            "XC": (["XC"], field.x + 0.5 * dx, {"axis": "X"}),
            "YC": (["YC"], field.y + 0.5 * dy, {"axis": "Y"}),
        },
        attrs={"Conventions": "SGRID"},
    )
    ds["grid"] = ((), 0, {
        "cf_role": "grid_topology", "topology_dimension": 2, "node_dimensions": "XG YG",
        "face_dimensions": "XC:XG (padding:high) YC:YG (padding:high)",
        "node_coordinates": "lon lat", "vertical_dimensions": "ZC:depth (padding:both)"})
    return parcels.FieldSet.from_sgrid_conventions(ds, mesh="flat")


def _delete_out_of_bounds(particles, fieldset):  # pragma: no cover - run inside Parcels
    """Parcels kernel: delete particles that left the grid (their track ends there)."""
    particles[particles.state == _STATUS_OUT_OF_BOUNDS].state = _STATUS_DELETE


def advect_parcels(field: LagrangianField, px, py, *, pelagic_days: float,
                   dt: float = 3600.0, record_interval: float = _SECONDS_PER_DAY):
    """Advection with OceanParcels v4 (engine ``"parcels"``), same contract as
    :func:`advect_rk4`.

    A :class:`parcels.ParticleSet` of all particles is run with ``[AdvectionRK4,
    delete-out-of-bounds]`` for ``record_interval`` at a time with a fixed ``dt``; positions
    are read after every chunk, indexed by ``particle_id`` (deleted particles get NaN).

    Raises
    ------
    InputError
        When Parcels (v4) is not installed.
    """
    parcels = _import_parcels()
    from parcels.kernels import AdvectionRK4

    n_rec, per_rec, total = _schedule(pelagic_days, dt, record_interval)
    x0 = np.asarray(px, dtype=float)
    y0 = np.asarray(py, dtype=float)
    inside = _bilinear(field, x0, y0)[2]
    n = x0.size
    tx = np.full((n_rec + 1, n), np.nan)
    ty = np.full((n_rec + 1, n), np.nan)
    tx[0, inside], ty[0, inside] = x0[inside], y0[inside]
    ids = np.flatnonzero(inside)
    if ids.size == 0 or n_rec == 0:
        return tx, ty
    fieldset = _parcels_fieldset(parcels, field)
    pset = parcels.ParticleSet(fieldset, parcels.Particle, x=x0[ids], y=y0[ids],
                               z=np.zeros(ids.size), particle_ids=ids)
    step = 0
    for k in range(1, n_rec + 1):
        steps = min(per_rec, total - step)
        pset.execute([AdvectionRK4, _delete_out_of_bounds], dt=float(dt),
                     runtime=float(steps * dt), verbose_progress=False)
        step += steps
        if len(pset) == 0:
            break
        pid = np.asarray(pset.particle_id, dtype=np.int64)
        tx[k, pid] = np.asarray(pset.x, dtype=float)
        ty[k, pid] = np.asarray(pset.y, dtype=float)
    return tx, ty


def _densify(tx, ty, max_step: float):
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


def visited_cells(field: LagrangianField, tx, ty, owner, n_owners: int) -> np.ndarray:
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
    keys = np.unique(own[ok] * (ny * nx) + row[ok] * nx + col[ok])
    out = np.zeros(n_owners * ny * nx, dtype=bool)
    out[keys] = True
    return out.reshape(n_owners, ny, nx)


def lagrangian_footprints(env: xr.Dataset, rows, cols, *, pelagic_days: float = 75.0,
                          engine: str = "parcels", dt: float = 3600.0,
                          particles_per_cell: int = 1,
                          record_interval: float = _SECONDS_PER_DAY,
                          currents: bool = True) -> np.ndarray:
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
    field = lagrangian_field(env, currents=currents)
    px, py, owner = release_positions(field, rows, cols, particles_per_cell)
    advect = advect_parcels if engine == "parcels" else advect_rk4
    tx, ty = advect(field, px, py, pelagic_days=pelagic_days, dt=dt,
                    record_interval=record_interval)
    out = visited_cells(field, tx, ty, owner, np.atleast_1d(rows).size)
    r = np.atleast_1d(np.asarray(rows, dtype=int))
    c = np.atleast_1d(np.asarray(cols, dtype=int))
    out[np.arange(r.size), r, c] = True          # the source cell, even on a land edge case
    return out


def jaccard(a, b) -> float:
    """Jaccard index |A ∩ B| / |A ∪ B| of two boolean masks (1 for two empty sets)."""
    a = np.asarray(a, dtype=bool)
    b = np.asarray(b, dtype=bool)
    union = int(np.count_nonzero(a | b))
    return 1.0 if union == 0 else int(np.count_nonzero(a & b)) / union


def jaccard_within_one_cell(a, b, where=None) -> float:
    """Jaccard index of two (ny, nx) masks each dilated by one cell (3 × 3), within *where*.

    Tolerates a lateral offset of one cell, which dominates the plain index of the thin,
    path-like footprints of a single release.
    """
    from scipy.ndimage import binary_dilation

    box = np.ones((3, 3), dtype=bool)
    where = np.ones(np.shape(a), dtype=bool) if where is None else np.asarray(where, bool)
    return jaccard(binary_dilation(np.asarray(a, bool), box) & where,
                   binary_dilation(np.asarray(b, bool), box) & where)


def _habitable(env: xr.Dataset, scenario: Scenario) -> np.ndarray:
    maps, _ = energy_maps(env, scenario.productivity)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    return habitable_cells(maps, ocean[None], feeding_area=scenario.feeding_area,
                           cost_of_living=scenario.cost_of_living).any(axis=0)


def compare_drift(env: xr.Dataset, origins=DEFAULT_ORIGINS, *, pelagic_days: float = 75.0,
                  engine: str = "parcels", dt: float = 3600.0, particles_per_cell: int = 1,
                  tides: str = "off", record_interval: float = _SECONDS_PER_DAY) -> dict:
    """Grid versus Lagrangian settlement footprint of one larval release per origin.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    origins : sequence, optional
        Names (AP, AS, KP, RS, WS) or (lat, lon) pairs / ``"LAT,LON"`` strings, degrees;
        each snaps to the nearest habitable cell (:func:`~featherstar.dispersal.simulate.
        resolve_origins`, with a warning). Default: the five origins of Tab 5.10.
    pelagic_days : float, optional
        Drift budget P, d (75).
    engine : {"parcels", "rk4"}, optional
        Lagrangian engine.
    dt : float, optional
        Fixed Lagrangian time step, s.
    particles_per_cell : int, optional
        Particles released per origin cell (1 or a square number).
    tides : {"off", "favourable"}, optional
        Tides of the grid engine. ``"off"`` (default) compares the same physics — the mean
        current only; ``"favourable"`` adds the grid engine's tidal-excursion tolerance,
        which the Lagrangian runs do not have.
    record_interval : float, optional
        Time between recorded Lagrangian positions, s.

    Returns
    -------
    dict
        ``engine``, ``parcels_version``, ``pelagic_days``, ``dt_seconds``,
        ``particles_per_cell``, ``tides``; ``grid_seconds`` (edge geometry + drift graph +
        one Dijkstra per origin, wall clock), ``grid_geometry_seconds`` (its edge-geometry
        part, built once per environment and shared with the swimming graph),
        ``lagrangian_seconds`` (field, release, advection, footprints), ``speedup``
        (lagrangian / grid) and ``speedup_drift_only`` (lagrangian / grid without the
        geometry); ``origins``: one entry per
        origin with ``label``, ``row``, ``col``, ``lat``, ``lon`` (cell centre, degrees),
        ``grid_cells``, ``lagrangian_cells``, ``common_cells``, ``jaccard`` and
        ``jaccard_1cell`` (:func:`jaccard_within_one_cell`); and ``mean_jaccard``.
        Footprints are habitable cells: grid ``drift_times <= P``,
        Lagrangian = visited cells (module docstring).

    Raises
    ------
    InputError
        For a bad environment, origin, engine or time, or engine "parcels" without Parcels.
    """
    scenario = Scenario(origins=tuple(origins), pelagic_days=pelagic_days, tides=tides,
                        swim=False, name="compare-drift")
    if engine not in ENGINES:
        raise InputError(f"unknown engine {engine!r}", variable="engine",
                         fix=f"use one of {', '.join(ENGINES)}")
    if engine == "parcels":
        _import_parcels()
    validate_environment(env, productivity=scenario.productivity)
    hab = _habitable(env, scenario)
    cells = resolve_origins(env, scenario.origins, hab)
    shape = hab.shape

    start = time.perf_counter()
    geom = edge_geometry(env)
    geometry_seconds = time.perf_counter() - start
    grid = []
    for cell in cells:
        src = np.zeros(shape, dtype=bool)
        src[cell.row, cell.col] = True
        tau = drift_times(env, src, scenario, geometry=geom).values
        grid.append(hab & np.isfinite(tau) & (tau <= scenario.pelagic_days))
    grid_seconds = time.perf_counter() - start

    start = time.perf_counter()
    lag = lagrangian_footprints(env, [c.row for c in cells], [c.col for c in cells],
                                pelagic_days=scenario.pelagic_days, engine=engine, dt=dt,
                                particles_per_cell=particles_per_cell,
                                record_interval=record_interval) & hab[None]
    lagrangian_seconds = time.perf_counter() - start

    rows = []
    for k, cell in enumerate(cells):
        rows.append({
            "label": cell.label, "row": cell.row, "col": cell.col,
            "lat": cell.cell_lat, "lon": cell.cell_lon,
            "grid_cells": int(grid[k].sum()), "lagrangian_cells": int(lag[k].sum()),
            "common_cells": int((grid[k] & lag[k]).sum()),
            "jaccard": jaccard(grid[k], lag[k]),
            "jaccard_1cell": jaccard_within_one_cell(grid[k], lag[k], hab),
        })
    return {
        "engine": engine,
        "parcels_version": parcels_version() if engine == "parcels" else None,
        "pelagic_days": scenario.pelagic_days,
        "dt_seconds": float(dt),
        "particles_per_cell": int(particles_per_cell),
        "tides": tides,
        "grid_seconds": grid_seconds,
        "grid_geometry_seconds": geometry_seconds,
        "lagrangian_seconds": lagrangian_seconds,
        "speedup": lagrangian_seconds / grid_seconds if grid_seconds > 0 else float("inf"),
        "speedup_drift_only": lagrangian_seconds / (grid_seconds - geometry_seconds)
        if grid_seconds > geometry_seconds else float("inf"),
        "mean_jaccard": float(np.mean([r["jaccard"] for r in rows])) if rows else float("nan"),
        "origins": rows,
    }
