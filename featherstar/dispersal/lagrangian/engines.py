"""Lagrangian engines: the built-in vectorised RK4 and OceanParcels v4 on the same field.

Both integrate dx/dt = u(x) with the classical fixed-step 4th-order Runge-Kutta scheme on
the bilinear field of :mod:`.field`; a particle that leaves the grid or enters land stops.

References
----------
Lange, M. & van Sebille, E. (2017) Parcels v0.9: prototyping a Lagrangian ocean analysis
framework for the petascale age. Geosci. Model Dev. 10, 4175-4186.
"""

from __future__ import annotations

from types import ModuleType
from typing import TYPE_CHECKING, get_args

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, FloatArray, LagrangianEngine
from ...errors import InputError
from .field import _SECONDS_PER_DAY, LagrangianField, _bilinear

if TYPE_CHECKING:
    from parcels import FieldSet
    from parcels._core.particlesetview import ParticleSetView

__all__ = ["ENGINES", "advect_parcels", "advect_rk4", "parcels_version"]



#: Lagrangian engines of :func:`lagrangian_footprints`.
ENGINES = get_args(LagrangianEngine)


#: Parcels status codes used by :func:`_delete_out_of_bounds` (checked against
#: :class:`parcels.StatusCode` at run time).
_STATUS_OUT_OF_BOUNDS = 60


_STATUS_DELETE = 30


def parcels_version() -> str | None:
    """Version of the installed OceanParcels, or None when it cannot be imported."""
    try:
        import parcels
    except ImportError:
        return None
    return str(getattr(parcels, "__version__", "unknown"))


def _import_parcels() -> ModuleType:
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


def advect_rk4(field: LagrangianField, px: ArrayLike, py: ArrayLike, *, pelagic_days: float,
               dt: float = 3600.0, record_interval: float = _SECONDS_PER_DAY
               ) -> tuple[FloatArray, FloatArray]:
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


def _parcels_fieldset(parcels: ModuleType, field: LagrangianField) -> FieldSet:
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


def _delete_out_of_bounds(particles: ParticleSetView,  # pragma: no cover - run inside Parcels
                          fieldset: FieldSet) -> None:
    """Parcels kernel: delete particles that left the grid (their track ends there)."""
    particles[particles.state == _STATUS_OUT_OF_BOUNDS].state = _STATUS_DELETE


def advect_parcels(field: LagrangianField, px: ArrayLike, py: ArrayLike, *,
                   pelagic_days: float, dt: float = 3600.0,
                   record_interval: float = _SECONDS_PER_DAY) -> tuple[FloatArray, FloatArray]:
    """Advection with OceanParcels v4 (engine ``"parcels"``), same contract as :func:`advect_rk4`.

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
