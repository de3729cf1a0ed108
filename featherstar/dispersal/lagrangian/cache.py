"""The footprint cache next to the environment: ``ENV.footprints-<key>.npz``.

Footprints (:class:`~.connectivity.Footprints`) depend on the environment, the pelagic days,
the particles per cell K, the time step, the tide setting and the habitable target cells.
:func:`footprint_cache_path` names one file per parameter set next to ENV.nc (the key is a
hash of everything but the environment); the file stores every parameter and the
environment's fingerprint, and :func:`load_footprints` trusts it only when all of them
match. A stale (environment changed), foreign or unreadable file is **rebuilt with a
warning**, never used; writes are atomic (temporary file, then ``os.replace``). The design
is recorded in docs/decisions.md ("Particle-tracking larval drift", "Cache").
"""

from __future__ import annotations

import hashlib
import json
import warnings
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...io import atomic_path
from .connectivity import (
    DEFAULT_PARTICLES,
    Footprints,
    footprint_parameters,
    footprint_targets,
    lagrangian_connectivity,
)

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["cached_footprints", "footprint_cache_path", "load_footprints", "save_footprints"]


def footprint_cache_path(env_path: PathLike, params: dict) -> Path:
    """``<ENV stem>.footprints-<hash>.npz`` next to *env_path* for the parameters *params*.

    The hash covers every parameter except the environment fingerprint, so an edited
    environment finds (and replaces) its old, stale file.
    """
    env_path = Path(env_path)
    text = json.dumps({k: v for k, v in params.items() if k != "environment_fingerprint"},
                      sort_keys=True)
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    return env_path.with_name(f"{env_path.stem}.footprints-{digest}.npz")


def save_footprints(footprints: Footprints, path: PathLike) -> Path:
    """Write *footprints* atomically as ``.npz``."""
    path = Path(path)
    with atomic_path(path, suffix=".npz") as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **footprints.to_arrays())
    return path


def load_footprints(path: PathLike, params: dict) -> Footprints | None:
    """The footprints in *path* if they were built with exactly *params*, else None.

    Warns
    -----
    UserWarning
        When the file exists but is unreadable, of another format, or built for another
        environment or other parameters (it will be rebuilt).
    """
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            fp = Footprints.from_arrays(data)
    except (OSError, ValueError, KeyError, EOFError, TypeError, zipfile.BadZipFile) as exc:
        warnings.warn(f"ignoring unreadable footprint cache {path} ({type(exc).__name__}); "
                      "rebuilding it", UserWarning, stacklevel=3)
        return None
    if fp.params != params:
        what = ("the environment changed" if {k: v for k, v in fp.params.items()
                                              if k != "environment_fingerprint"}
                == {k: v for k, v in params.items() if k != "environment_fingerprint"}
                else "it was built with other parameters")
        warnings.warn(f"ignoring stale footprint cache {path} ({what}); rebuilding it",
                      UserWarning, stacklevel=3)
        return None
    return fp


def cached_footprints(env: xr.Dataset, env_path: PathLike | None = None, *,
                      pelagic_days: float = 75.0,
                      particles_per_cell: int = DEFAULT_PARTICLES, dt: float = 3600.0,
                      tides: bool = True, feeding_area: float, cost_of_living: float,
                      env_fingerprint: str | None = None, client: Client | None = None,
                      progress: Callable[[int, int], None] | None = None) -> Footprints:
    """Footprints of every habitable cell, from the cache next to *env_path* or built.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    env_path : str or path, optional
        The file *env* was read from; the cache lives next to it. None: build, no cache.
    pelagic_days, particles_per_cell, dt, tides
        As :func:`~.connectivity.lagrangian_connectivity`.
    feeding_area, cost_of_living : float
        Species parameters of the habitable cells (π·l², m²; E_living, cal d-1).
    env_fingerprint : str, optional
        Fingerprint of *env* when already known.
    client : distributed.Client, optional
        Build on its workers.
    progress : callable, optional
        ``progress(done, total)`` while building.

    Returns
    -------
    Footprints

    Warns
    -----
    UserWarning
        When a stale or foreign cache file is replaced.
    """
    from ..checkpoint import environment_fingerprint

    fingerprint = env_fingerprint or environment_fingerprint(env)
    targets = footprint_targets(env, feeding_area=feeding_area, cost_of_living=cost_of_living)
    params = footprint_parameters(pelagic_days=pelagic_days,
                                  particles_per_cell=particles_per_cell, dt=dt, tides=tides,
                                  targets=targets, env_fingerprint=fingerprint)
    path = None if env_path is None else footprint_cache_path(env_path, params)
    if path is not None:
        fp = load_footprints(path, params)
        if fp is not None:
            return fp
    fp = lagrangian_connectivity(env, targets, pelagic_days=pelagic_days,
                                 particles_per_cell=particles_per_cell, dt=dt, tides=tides,
                                 env_fingerprint=fingerprint, client=client,
                                 progress=progress)
    if path is not None:
        save_footprints(fp, path)
    return fp
