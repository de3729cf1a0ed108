"""The footprint cache: ``<cache>/footprints/<environment>-<parameters>.npz``.

Footprints (:class:`~.connectivity.Footprints`) depend on the environment, the pelagic days,
the particles per cell K, the time step, the tide setting and the habitable target cells.
They are cached in the user's cache folder, not next to ENV.nc, so that a read-only or shared
environment works: :func:`footprint_cache_dir` is ``cache_dir`` when given, else
``$FEATHERSTAR_CACHE_DIR``, else ``$XDG_CACHE_HOME/featherstar`` (``~/.cache/featherstar``),
and :func:`footprint_cache_path` names one file per environment fingerprint and parameter set
in its ``footprints`` folder. The file stores every parameter and the environment's
fingerprint, and :func:`load_footprints` trusts it only when all of them match and its
arrays are consistent and in range; a stale, foreign, tampered or unreadable file is
**rebuilt with a warning**, never used. A cache folder that cannot be written leaves the
footprints in memory for the run (one warning). Writes are atomic; the folder is kept under
:data:`CACHE_MAX_BYTES` (least recently used files removed first). The design is recorded in
docs/decisions.md ("Particle-tracking larval drift", "Cache"; "Ctrl-C, dask and caches").
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import warnings
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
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

__all__ = ["CACHE_ENV", "cached_footprints", "footprint_cache_dir", "footprint_cache_path",
           "load_footprints", "save_footprints"]

#: Environment variable naming the cache folder.
CACHE_ENV = "FEATHERSTAR_CACHE_DIR"
#: Largest total size of the cached footprint files; the least recently used go first.
CACHE_MAX_BYTES = 4 << 30


def footprint_cache_dir(cache_dir: PathLike | None = None) -> Path:
    """The folder of the footprint files: ``<cache_dir or the user cache>/footprints``.

    *cache_dir* (``--cache-dir``), else ``$FEATHERSTAR_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/featherstar``, else ``~/.cache/featherstar``.
    """
    if cache_dir is None:
        cache_dir = os.environ.get(CACHE_ENV) or None
    if cache_dir is None:
        base = os.environ.get("XDG_CACHE_HOME") or Path("~/.cache").expanduser()
        cache_dir = Path(base) / "featherstar"
    return Path(cache_dir).expanduser() / "footprints"


def footprint_cache_path(params: dict, cache_dir: PathLike | None = None) -> Path:
    """``<environment fingerprint>-<hash of the other parameters>.npz`` in the cache folder."""
    text = json.dumps({k: v for k, v in params.items() if k != "environment_fingerprint"},
                      sort_keys=True)
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    env = str(params.get("environment_fingerprint") or "none")[:16]
    return footprint_cache_dir(cache_dir) / f"{env}-{digest}.npz"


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
        _check_ranges(fp)
    except (OSError, ValueError, KeyError, EOFError, TypeError, zipfile.BadZipFile) as exc:
        warnings.warn(f"ignoring unreadable footprint cache {path} ({type(exc).__name__}: "
                      f"{exc}); rebuilding it", UserWarning, stacklevel=3)
        return None
    if fp.params != params:
        what = ("the environment changed" if {k: v for k, v in fp.params.items()
                                              if k != "environment_fingerprint"}
                == {k: v for k, v in params.items() if k != "environment_fingerprint"}
                else "it was built with other parameters")
        warnings.warn(f"ignoring stale footprint cache {path} ({what}); rebuilding it",
                      UserWarning, stacklevel=3)
        return None
    with contextlib.suppress(OSError):  # used: the last to be evicted
        os.utime(path)
    return fp


def _check_ranges(fp: Footprints) -> None:
    """Refuse (ValueError) arrays that no build writes: a tampered or damaged file."""
    n = fp.n_nodes
    if fp.sources.size and (fp.sources.min() < 0 or fp.sources.max() >= n
                            or np.any(np.diff(fp.sources) <= 0)):
        raise ValueError("source cells out of range or not increasing")
    if fp.indptr[0] != 0 or np.any(np.diff(fp.indptr) < 0):
        raise ValueError("row pointers not increasing from 0")
    if fp.nnz and (fp.targets.min() < 0 or fp.targets.max() >= n):
        raise ValueError(f"target cells out of range 0..{n - 1}")
    if not (np.isfinite(fp.days).all() and np.all(fp.days >= 0)):
        raise ValueError("first-visit days not finite and non-negative")
    if not (np.isfinite(fp.share).all() and np.all((fp.share > 0) & (fp.share <= 1.0))):
        raise ValueError("shares outside (0, 1]")


def _evict(folder: Path, keep: Path, max_bytes: int = CACHE_MAX_BYTES) -> list[Path]:
    """Remove the least recently used footprint files beyond *max_bytes* (never *keep*)."""
    files = []
    for p in folder.glob("*.npz"):
        with contextlib.suppress(OSError):
            st = p.stat()
            files.append((st.st_mtime, st.st_size, p))
    total = sum(size for _, size, _ in files)
    removed = []
    for _, size, p in sorted(files):
        if total <= max_bytes:
            break
        if p == keep:
            continue
        with contextlib.suppress(OSError):
            p.unlink()
            total -= size
            removed.append(p)
    return removed


def _save_or_keep(fp: Footprints, path: Path) -> None:
    """Save *fp* to the cache; a folder that cannot be written keeps it in memory (warning)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save_footprints(fp, path)
    except (OSError, InputError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        warnings.warn(f"cannot write the footprint cache in {path.parent} ({reason}); the "
                      f"footprints are kept in memory for this run (set --cache-dir or "
                      f"{CACHE_ENV} to a writable folder)", UserWarning, stacklevel=3)
        return
    _evict(path.parent, path)


def cached_footprints(env: xr.Dataset, env_path: PathLike | None = None, *,
                      pelagic_days: float = 75.0,
                      particles_per_cell: int = DEFAULT_PARTICLES, dt: float = 3600.0,
                      tides: bool = True, feeding_area: float, cost_of_living: float,
                      env_fingerprint: str | None = None, client: Client | None = None,
                      progress: Callable[[int, int], None] | None = None,
                      cache_dir: PathLike | None = None) -> Footprints:
    """Footprints of every habitable cell, from the cache or built (and cached).

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    env_path : str or path, optional
        The file *env* was read from: given, the cache is used (the files are keyed by the
        environment's fingerprint, not by this path). None and no *cache_dir*: build, no
        cache.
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
    cache_dir : str or path, optional
        Cache folder (``--cache-dir``); default :func:`footprint_cache_dir`.

    Returns
    -------
    Footprints

    Warns
    -----
    UserWarning
        When a stale, foreign or tampered cache file is replaced, or the cache folder cannot
        be written (the footprints are then only in memory).
    """
    from ..checkpoint import environment_fingerprint

    fingerprint = env_fingerprint or environment_fingerprint(env)
    targets = footprint_targets(env, feeding_area=feeding_area, cost_of_living=cost_of_living)
    params = footprint_parameters(pelagic_days=pelagic_days,
                                  particles_per_cell=particles_per_cell, dt=dt, tides=tides,
                                  targets=targets, env_fingerprint=fingerprint)
    use = env_path is not None or cache_dir is not None
    path = footprint_cache_path(params, cache_dir) if use else None
    if path is not None:
        fp = load_footprints(path, params)
        if fp is not None:
            return fp
    fp = lagrangian_connectivity(env, targets, pelagic_days=pelagic_days,
                                 particles_per_cell=particles_per_cell, dt=dt, tides=tides,
                                 env_fingerprint=fingerprint, client=client,
                                 progress=progress)
    if path is not None:
        _save_or_keep(fp, path)
    return fp
