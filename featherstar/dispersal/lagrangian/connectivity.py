"""Footprints of every habitable cell at once: the Lagrangian connectivity matrix.

For every ocean cell habitable in any year (the max-productivity map, SPEC §8-9) K particles
(default 4, an n × n lattice of sub-cell centres for a square K, otherwise an R2
low-discrepancy set) are released at t = 0 and advected with the built-in RK4 kernel
(:mod:`.kernel`: bilinear currents in true metres through the EPSG:3031 scale factor,
hourly steps, the semi-diurnal tide as its excursion band ± A/c along the tidal axis,
Eq 4.98-4.101)
for ``pelagic_days``; a particle stops on land or off the grid. The **footprint** of a
source is the set of habitable cells its particles visit, with the first-visit time (d, the
earliest over its particles) and the share of its particles that visit. Together they form
the sparse source → target matrix that connectivity studies publish (Parcels, OpenDrift,
CMS) and that :func:`~featherstar.dispersal.simulate` uses as the drift edges of its yearly
larval release when ``drift="lagrangian"``.

The matrix is built in blocks of sources: in this process (the numba kernel runs its
particles on all cores) or, given a dask.distributed client, one task per block on its
workers. The design and its speed targets are recorded in docs/decisions.md
("Particle-tracking larval drift").

References
----------
Parcels (Lange & van Sebille 2017; Delandmeter & van Sebille 2019): the full references are
in :mod:`featherstar.dispersal.lagrangian`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, BoolArray, FloatArray, IntArray
from ...errors import InputError
from .field import _SECONDS_PER_DAY, LagrangianField, lagrangian_field

if TYPE_CHECKING:
    from distributed import Client

__all__ = [
    "DEFAULT_PARTICLES",
    "FOOTPRINT_FORMAT",
    "Footprints",
    "check_footprint_parameters",
    "footprint_parameters",
    "footprint_targets",
    "lagrangian_connectivity",
    "release_in_cells",
]

#: Particles released per source cell.
DEFAULT_PARTICLES = 4
#: Version of the footprint layout and kernel (cache files of another version are rebuilt;
#: 2: the tide as the excursion band).
FOOTPRINT_FORMAT = 2
_BLOCK_CELLS = 4096


def check_footprint_parameters(pelagic_days: object, particles_per_cell: object,
                               dt: object) -> tuple[float, int, float]:
    """Validate (pelagic days, K, dt); returns them as (float, int, float).

    Raises
    ------
    InputError
        For pelagic days outside 0-365, K ≤ 0 or not an integer, or a time step that does not
        divide a day.
    """
    try:
        p = float(pelagic_days)  # type: ignore[arg-type]  # any value: TypeError is the check
    except (TypeError, ValueError):
        raise InputError(f"expected a number of days, got {pelagic_days!r}",
                         variable="pelagic_days") from None
    if not (math.isfinite(p) and 0.0 <= p <= 365.0):
        raise InputError(f"must lie in 0-365 d, got {pelagic_days!r}", variable="pelagic_days",
                         fix="give the larval drift duration in days, e.g. 75")
    # any value: float()/int() raising TypeError/ValueError propagates as before
    if (isinstance(particles_per_cell, bool)
            or not float(particles_per_cell).is_integer()  # type: ignore[arg-type]
            or int(particles_per_cell) <= 0):  # type: ignore[call-overload]
        raise InputError(f"must be a positive integer, got {particles_per_cell!r}",
                         variable="particles_per_cell", fix="release e.g. 4 particles per cell")
    try:
        step = float(dt)  # type: ignore[arg-type]  # any value: TypeError is the check
    except (TypeError, ValueError):
        raise InputError(f"expected seconds, got {dt!r}", variable="dt") from None
    ratio = _SECONDS_PER_DAY / step if math.isfinite(step) and step > 0 else 0.0
    if not (ratio >= 1.0 and abs(ratio - round(ratio)) < 1e-9):
        raise InputError(f"time step {dt!r} s does not divide a day", variable="dt",
                         fix="use a divisor of 86 400 s, e.g. 3600 (hourly) or 1800")
    return p, int(particles_per_cell), step  # type: ignore[call-overload]  # checked above


def footprint_targets(env: xr.Dataset, *, feeding_area: float, cost_of_living: float
                      ) -> BoolArray:
    """(ny, nx) cells habitable in any year (the max-productivity map): sources and targets.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract).
    feeding_area : float
        π·l², m².
    cost_of_living : float
        E_living, cal d-1.
    """
    from ..environment import energy_maps
    from ..graph import habitable_cells

    maps, _ = energy_maps(env, "max")
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    return habitable_cells(  # type: ignore[return-value]  # numpy stubs: any(axis=) on 3-D
        maps, ocean[None], feeding_radius=float(np.sqrt(feeding_area / np.pi)),
        cost_of_living=cost_of_living).any(axis=0)


def footprint_parameters(*, pelagic_days: float, particles_per_cell: int, dt: float,
                         tides: bool, targets: np.ndarray, env_fingerprint: str) -> dict:
    """The parameters a footprint matrix depends on (its cache key; JSON-serialisable)."""
    p, k, step = check_footprint_parameters(pelagic_days, particles_per_cell, dt)
    mask = np.ascontiguousarray(np.asarray(targets, dtype=bool))
    return {"format": FOOTPRINT_FORMAT, "pelagic_days": p, "particles_per_cell": k,
            "dt_seconds": step, "tides": bool(tides), "shape": list(mask.shape),
            "targets_sha256": hashlib.sha256(np.packbits(mask).tobytes()).hexdigest(),
            "environment_fingerprint": str(env_fingerprint)}


@dataclasses.dataclass(frozen=True, eq=False)
class Footprints:
    """Sparse source → target matrix of first visits (CSR by source cell).

    Attributes
    ----------
    shape : tuple of int
        Grid (ny, nx); cells are flat indices ``row * nx + col`` of the environment.
    sources : numpy.ndarray of int64
        Sorted source cells of the matrix.
    indptr : numpy.ndarray of int64
        (ny·nx + 1,) row pointer: the row of cell i is ``indptr[i]:indptr[i + 1]`` (empty
        for a cell that is not a source).
    targets : numpy.ndarray of int32
        Target cell of every entry (habitable; the source itself at 0 d).
    days : numpy.ndarray of float32
        First-visit time, d since release (the earliest of the source's particles).
    share : numpy.ndarray of float32
        Share of the source's K particles that visit the target (0-1].
    params : dict
        :func:`footprint_parameters` (pelagic days, K, dt, tides, targets, environment).
    """

    shape: tuple
    sources: np.ndarray
    indptr: np.ndarray
    targets: np.ndarray
    days: np.ndarray
    share: np.ndarray
    params: dict

    @property
    def n_nodes(self) -> int:
        """Number of grid cells."""
        return int(self.shape[0] * self.shape[1])

    @property
    def nnz(self) -> int:
        """Number of (source, target) entries."""
        return int(self.targets.size)

    def rows(self, nodes: ArrayLike) -> tuple[IntArray, np.ndarray, np.ndarray, np.ndarray]:
        """(source, target, days, share) of the rows of *nodes* (vectorised gather)."""
        nodes = np.asarray(nodes, dtype=np.int64)
        starts = self.indptr[nodes]
        counts = self.indptr[nodes + 1] - starts
        total = int(counts.sum())
        first = np.cumsum(counts) - counts
        pos = np.repeat(starts - first, counts) + np.arange(total)
        return np.repeat(nodes, counts), self.targets[pos], self.days[pos], self.share[pos]

    def first_visit(self, nodes: ArrayLike) -> FloatArray:
        """Earliest first-visit time from any of *nodes* to every cell, d (inf: never).

        The column-wise minimum of the rows of *nodes*: one larval release from those
        sources (larvae do not chain footprints within a release).
        """
        out = np.full(self.n_nodes, np.inf)
        _, tgt, days, _ = self.rows(nodes)
        np.minimum.at(out, tgt, days.astype(np.float64))
        return out

    def has_sources(self, nodes: ArrayLike) -> BoolArray:
        """True for every node of *nodes* that is a source of the matrix."""
        nodes = np.asarray(nodes, dtype=np.int64)
        i = np.searchsorted(self.sources, nodes)
        return (i < self.sources.size) & (self.sources[np.minimum(i, self.sources.size - 1)]
                                          == nodes)

    def restricted(self, cells: ArrayLike) -> Footprints:
        """The matrix on a subset of the cells: sources and targets both in *cells*.

        Exact for a smaller habitat (e.g. one year's): the particles do not depend on the
        habitat, which only says which visited cells are recorded.

        Parameters
        ----------
        cells : array_like of bool
            (ny, nx) or flat mask of the cells kept.
        """
        keep = np.asarray(cells, dtype=bool).ravel()
        if keep.size != self.n_nodes:
            raise InputError(f"mask of {keep.size} cells for a {self.shape} grid",
                             variable="cells")
        sources = self.sources[keep[self.sources]]
        src, tgt, days, share = self.rows(sources)
        sel = keep[tgt]
        return _assemble(self.shape, sources, src[sel], tgt[sel], days[sel], share[sel],
                         dict(self.params))

    def merged(self, other: Footprints) -> Footprints:
        """The matrix with the rows of *other*'s sources added (sources must not overlap)."""
        if other.sources.size == 0:
            return self
        src = np.concatenate([self.rows(self.sources)[0], other.rows(other.sources)[0]])
        cols = [np.concatenate([a, b]) for a, b in zip(self.rows(self.sources)[1:],
                                                       other.rows(other.sources)[1:],
                                                       strict=True)]
        order = np.argsort(src, kind="stable")
        tgt, days, share = cols
        return _assemble(self.shape, np.union1d(self.sources, other.sources), src[order],
                         tgt[order], days[order], share[order], dict(self.params))

    def to_arrays(self) -> dict:
        """Arrays of an ``.npz`` file (the params as JSON)."""
        return {"shape": np.asarray(self.shape, dtype=np.int64), "sources": self.sources,
                "indptr": self.indptr, "targets": self.targets, "days": self.days,
                "share": self.share, "params": np.asarray(json.dumps(self.params))}

    @classmethod
    def from_arrays(cls, data: Mapping[str, np.ndarray]) -> Footprints:
        """Inverse of :meth:`to_arrays` (raises KeyError/ValueError on a foreign file)."""
        shape = tuple(int(v) for v in np.asarray(data["shape"]))
        out = cls(shape=shape, sources=np.asarray(data["sources"], dtype=np.int64),
                  indptr=np.asarray(data["indptr"], dtype=np.int64),
                  targets=np.asarray(data["targets"], dtype=np.int32),
                  days=np.asarray(data["days"], dtype=np.float32),
                  share=np.asarray(data["share"], dtype=np.float32),
                  params=json.loads(str(data["params"])))
        if len(shape) != 2 or out.indptr.size != out.n_nodes + 1 or out.indptr[-1] != \
                out.nnz or out.days.size != out.nnz or out.share.size != out.nnz:
            raise ValueError("inconsistent footprint arrays")
        return out


def _assemble(shape: Sequence[int], sources: ArrayLike, src: np.ndarray, tgt: ArrayLike,
              days: ArrayLike, share: ArrayLike, params: dict) -> Footprints:
    n = int(shape[0] * shape[1])
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n), out=indptr[1:])
    return Footprints(shape=tuple(int(v) for v in shape),
                      sources=np.asarray(sources, dtype=np.int64), indptr=indptr,
                      targets=np.asarray(tgt, dtype=np.int32),
                      days=np.asarray(days, dtype=np.float32),
                      share=np.asarray(share, dtype=np.float32), params=params)


def release_in_cells(field: LagrangianField, rows: ArrayLike, cols: ArrayLike,
                     particles_per_cell: int) -> tuple[FloatArray, FloatArray, IntArray]:
    """K release positions spread over each source cell.

    A square K = n² gives the n × n lattice of sub-cell centres (K = 1: the centre); any
    other K the first K points of the R2 low-discrepancy sequence (Roberts 2018), shifted
    to the cell. Deterministic.

    Returns
    -------
    px, py : numpy.ndarray
        EPSG:3031 m.
    owner : numpy.ndarray of int
        Position in *rows* of every particle's source.
    """
    k = int(particles_per_cell)
    rows = np.atleast_1d(np.asarray(rows, dtype=np.int64))
    cols = np.atleast_1d(np.asarray(cols, dtype=np.int64))
    n = int(round(math.sqrt(k)))
    if n * n == k:
        frac = (np.arange(n) + 0.5) / n - 0.5
        ox, oy = (a.ravel() for a in np.meshgrid(frac, frac))
    else:
        g = 1.324717957244746  # plastic number
        i = np.arange(1, k + 1)
        ox = (0.5 + i / g) % 1.0 - 0.5
        oy = (0.5 + i / g**2) % 1.0 - 0.5
    dx, dy = field.spacing
    arow = field.y.size - 1 - rows if field.flip_rows else rows
    px = (field.x[cols][:, None] + dx * ox[None]).ravel()
    py = (field.y[arow][:, None] + dy * oy[None]).ravel()
    return px, py, np.repeat(np.arange(rows.size), k)


def _cell_ids(field: LagrangianField, targets: np.ndarray) -> np.ndarray:
    """Target id per cell on the field's ascending layout: env flat index, -1, -2 land."""
    ny, nx = field.ocean.shape
    env_index = np.arange(ny * nx, dtype=np.int64).reshape(ny, nx)
    if field.flip_rows:
        env_index = env_index[::-1]
        targets = np.asarray(targets, bool)[::-1]
    ids = np.where(np.asarray(targets, bool), env_index, -1)
    ids = np.where(field.ocean, ids, -2)
    return np.ascontiguousarray(ids.ravel().astype(np.int32))


def _block(field: LagrangianField, cell_id: np.ndarray, nodes: np.ndarray, nx: int,
           k: int, n_steps: int, dt: float, tide: bool, threads: int | None = None
           ) -> tuple[IntArray, np.ndarray, np.ndarray, np.ndarray]:
    """(source, target, days, share) of the sources *nodes* (env flat indices), sorted."""
    from .kernel import track_first_visits

    if threads is not None:
        import numba

        most = numba.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]  # set at import
        numba.set_num_threads(max(1, min(int(threads), most)))
    px, py, owner = release_in_cells(field, nodes // nx, nodes % nx, k)
    cells, seconds, counts = track_first_visits(field, px, py, n_steps=n_steps, dt=dt,
                                                tide=tide, cell_id=cell_id)
    valid = np.arange(cells.shape[1])[None, :] < counts[:, None]
    src = np.broadcast_to(nodes[owner][:, None], cells.shape)[valid]
    tgt = cells[valid].astype(np.int64)
    t = seconds[valid] / _SECONDS_PER_DAY
    n = int(np.prod(field.ocean.shape))
    key = src * n + tgt
    if key.size == 0:
        return (np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0, np.float32),
                np.zeros(0, np.float32))
    order = np.lexsort((t, key))
    key, t = key[order], t[order]
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    visits = np.diff(np.r_[first, key.size])
    ukey = key[first]
    return (ukey // n, (ukey % n).astype(np.int32), t[first].astype(np.float32),
            (visits / k).astype(np.float32))


def lagrangian_connectivity(env: xr.Dataset, targets: np.ndarray, *,
                            sources: ArrayLike | None = None,
                            pelagic_days: float = 75.0,
                            particles_per_cell: int = DEFAULT_PARTICLES, dt: float = 3600.0,
                            tides: bool = True, env_fingerprint: str | None = None,
                            client: Client | None = None, block_cells: int = _BLOCK_CELLS,
                            progress: Callable[[int, int], None] | None = None
                            ) -> Footprints:
    """Footprints of many sources at once: the sparse Lagrangian connectivity matrix.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract): currents, ``tidal_speed``, ``tidal_axis``, ``ocean``.
    targets : numpy.ndarray of bool
        (ny, nx) cells recorded in the footprints (:func:`footprint_targets`: habitable in
        any year); also the default sources.
    sources : array_like of int, optional
        Source cells (env flat indices ``row * nx + col``); default: every target cell.
    pelagic_days : float, optional
        Drift duration P, d (75; 0-365).
    particles_per_cell : int, optional
        Particles K released per source cell (4).
    dt : float, optional
        RK4 time step, s (3600; must divide a day).
    tides : bool, optional
        Widen the footprints by the tidal excursion band (Eq 4.98-4.101):
        ``tides="zigzag"``/``"slack"`` of a scenario mean True, ``"off"`` False.
    env_fingerprint : str, optional
        :func:`~featherstar.dispersal.checkpoint.environment_fingerprint` of *env* (computed
        when omitted), stored in ``params``.
    client : distributed.Client, optional
        Build the blocks on its workers (one task per block of *block_cells* sources, the
        field scattered once); in this process otherwise.
    block_cells : int, optional
        Sources per block.
    progress : callable, optional
        Called as ``progress(done_sources, total_sources)`` after each block.

    Returns
    -------
    Footprints

    Raises
    ------
    InputError
        For pelagic days outside 0-365, K ≤ 0, a time step that does not divide a day, or a
        target mask of the wrong shape.
    """
    from ..checkpoint import environment_fingerprint

    p, k, step = check_footprint_parameters(pelagic_days, particles_per_cell, dt)
    targets = np.asarray(targets, dtype=bool)
    shape = (env.sizes["y"], env.sizes["x"])
    if targets.shape != shape:
        raise InputError(f"target mask has shape {targets.shape}, grid is {shape}",
                         variable="targets")
    fingerprint = (environment_fingerprint(env) if env_fingerprint is None
                   else env_fingerprint)
    params = footprint_parameters(pelagic_days=p, particles_per_cell=k, dt=step, tides=tides,
                                  targets=targets, env_fingerprint=fingerprint)
    nodes = np.flatnonzero(targets) if sources is None else np.unique(
        np.asarray(sources, dtype=np.int64))
    field = lagrangian_field(env, tides=tides)
    ids = _cell_ids(field, targets)
    n_steps = int(round(p * _SECONDS_PER_DAY / step))
    nx = shape[1]
    blocks = [nodes[i:i + block_cells] for i in range(0, nodes.size, max(1, block_cells))]
    parts: list[tuple[IntArray, np.ndarray, np.ndarray, np.ndarray] | None] = \
        [None] * len(blocks)
    done = 0
    if client is None or len(blocks) <= 1:
        for b, block in enumerate(blocks):
            parts[b] = _block(field, ids, block, nx, k, n_steps, step, tides)
            done += block.size
            if progress is not None:
                progress(done, nodes.size)
    else:
        from distributed import as_completed

        field_f = client.scatter(field, broadcast=True)
        ids_f = client.scatter(ids, broadcast=True)
        futures = {client.submit(_block, field_f, ids_f, block, nx, k, n_steps, step, tides,
                                 1, pure=False): b for b, block in enumerate(blocks)}
        try:
            for fut in as_completed(futures):
                b = futures[fut]
                parts[b] = fut.result()
                fut.release()
                done += blocks[b].size
                if progress is not None:
                    progress(done, nodes.size)
        finally:
            for fut in futures:
                fut.cancel()
            field_f.cancel()
            ids_f.cancel()
    tracked = [q for q in parts if q is not None]
    assert len(tracked) == len(parts), "every block is tracked above"
    if tracked:
        src, tgt, days, share = (np.concatenate([q[i] for q in tracked]) for i in range(4))
    else:
        src = np.zeros(0, np.int64)
        tgt, days, share = np.zeros(0, np.int32), np.zeros(0, np.float32), np.zeros(0,
                                                                                  np.float32)
    return _assemble(shape, nodes, src, tgt, days, share, params)
