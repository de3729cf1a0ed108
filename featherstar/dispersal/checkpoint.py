"""Fingerprints and checkpoints of dispersal runs: checkpoint and resume of long runs.

* :func:`environment_fingerprint` and :func:`run_key` — SHA-256 keys of an environment and of
  a (scenario, environment) pair, stored in every result and checkpoint so that a rerun only
  reuses what was computed from the very same inputs;
* :func:`save_checkpoint` / :func:`load_checkpoint` — the working arrays of one
  :func:`~featherstar.dispersal.simulate` run and its position in the event loop, as an
  ``.npz`` written atomically (temporary file renamed on success).

A checkpoint that cannot be read (truncated, corrupt, another format) or that belongs to
other inputs (another key, another grid size) is **ignored with a UserWarning** and the run
starts from year 0: a stale checkpoint can never change a result, and a rerun of the same
command always succeeds.
"""

from __future__ import annotations

import hashlib
import json
import warnings
import zipfile
from pathlib import Path
from typing import cast

import numpy as np
import xarray as xr

from .._typing import PathLike
from ..io import atomic_path
from .scenario import Scenario

__all__ = [
    "CHECKPOINT_FORMAT",
    "environment_fingerprint",
    "is_checkpoint_file",
    "load_checkpoint",
    "run_key",
    "save_checkpoint",
]

#: Version of the checkpoint layout; a file of another version is ignored.
CHECKPOINT_FORMAT = 1
#: Names of the per-cell working arrays of a run (fields of ``simulate._State``).
STATE_FIELDS = ("tent", "kind", "final", "mature", "a_swim", "a_drift", "reach", "used")


def environment_fingerprint(env: xr.Dataset) -> str:
    """SHA-256 of the variables and coordinates of *env* the engine reads.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).

    Returns
    -------
    str
        Hex digest over the names, dims, dtypes and values (in ``(…, y, x)`` order) of every
        data variable and of ``x``, ``y``; attributes (titles, provenance dates) are left out.
    """
    h = hashlib.sha256()
    # netCDF variable names are strings (xarray types them Hashable)
    names = sorted(cast("set[str]", set(env.data_vars))
                   | ({"x", "y", "lon", "lat"} & set(env.variables)))
    for name in names:
        da = env[name]
        order = [d for d in da.dims if d not in ("y", "x")] + [d for d in ("y", "x")
                                                               if d in da.dims]
        values = np.ascontiguousarray(da.transpose(*order).values)
        if values.dtype.kind == "O":
            values = np.asarray(values.astype(str))
        h.update(json.dumps([name, order, str(values.dtype), values.shape]).encode())
        h.update(values.tobytes())
    return h.hexdigest()


def run_key(scenario: Scenario, env_fingerprint: str) -> str:
    """SHA-256 key of one run: the scenario's parameters and the environment's fingerprint.

    Parameters
    ----------
    scenario : Scenario
        The run's parameters (:meth:`Scenario.to_dict`, sorted keys).
    env_fingerprint : str
        :func:`environment_fingerprint` of its environment.

    Returns
    -------
    str
        Hex digest; equal keys mean equal inputs and therefore (``simulate`` being
        deterministic) equal results.
    """
    text = json.dumps({"scenario": scenario.to_dict(), "environment": env_fingerprint},
                      sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def save_checkpoint(path: PathLike, key: str, state: dict, *, event: int, t0: float,
                    quiet_since: float) -> Path:
    """Write the working arrays and the loop position of a run atomically (``.npz``).

    Parameters
    ----------
    path : str or path
        Checkpoint file (``.npz``).
    key : str
        :func:`run_key` of the run (plus the snapped origins).
    state : dict
        {field: numpy.ndarray} for every name of :data:`STATE_FIELDS`.
    event : int
        Index of the next event of the loop to process.
    t0 : float
        Time of the last processed event, d.
    quiet_since : float
        Time of the last change (cycling-mode stop test), d.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    meta = np.asarray(json.dumps({"format": CHECKPOINT_FORMAT, "key": key, "event": int(event),
                                  "t0": float(t0), "quiet_since": float(quiet_since)}))
    with atomic_path(path, suffix=".npz") as tmp, open(tmp, "wb") as fh:
        np.savez(fh, meta=meta, **{f: state[f] for f in STATE_FIELDS})
    return path


def is_checkpoint_file(path: PathLike) -> bool:
    """Whether *path* is absent, empty or (even truncated) a checkpoint of ours.

    A checkpoint is an ``.npz`` (zip) whose first member is ``meta.npy``; anything else at a
    checkpoint path (an environment, a user's data) must never be overwritten or removed.
    """
    path = Path(path)
    if not path.exists():
        return True
    if not path.is_file():
        return False
    with open(path, "rb") as fh:
        head = fh.read(64)
    return not head or (head.startswith(b"PK\x03\x04") and b"meta.npy" in head)


def load_checkpoint(path: PathLike, key: str, n: int) -> dict | None:
    """Read a checkpoint of the run *key* on *n* cells, or None (with a warning) if unusable.

    Parameters
    ----------
    path : str or path
        Checkpoint file; a missing file returns None silently.
    key : str
        Expected :func:`run_key`.
    n : int
        Expected number of cells.

    Returns
    -------
    dict or None
        {``"state"``: {field: array}, ``"event"``, ``"t0"``, ``"quiet_since"``}.

    Warns
    -----
    UserWarning
        When the file exists but is corrupt or belongs to other inputs; it is then ignored
        (and overwritten by the next checkpoint).
    """
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            state = {f: np.array(data[f]) for f in STATE_FIELDS}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        warnings.warn(f"ignoring unreadable checkpoint {path} ({type(exc).__name__}: {exc}); "
                      "starting from year 0", UserWarning, stacklevel=3)
        return None
    if meta.get("format") != CHECKPOINT_FORMAT or meta.get("key") != key or any(
            a.shape != (n,) for a in state.values()):
        warnings.warn(f"ignoring checkpoint {path}: it was written for other inputs "
                      "(scenario, environment or format differ); starting from year 0",
                      UserWarning, stacklevel=3)
        return None
    return {"state": state, "event": int(meta["event"]), "t0": float(meta["t0"]),
            "quiet_since": float(meta["quiet_since"])}
