"""Tracked-points files: the interchange format between tracking and the locomotion engine.

Format (CSV, UTF-8)::

    # featherstar tracked points v1
    # fps: 15
    # arm: R
    frame,arm,point,x_m,y_m
    0,R,0,0.0,0.0
    0,R,1,0.0071,0.0012
    ...

* ``frame`` - integer frame number, increasing with time (one stroke cycle; the cycle is
  circular, the frame after the last is the first).
* ``arm`` - arm identifier (a file may hold several arms).
* ``point`` - integer index of the tracked point along the arm, 0 at the arm base (calyx).
* ``x_m``, ``y_m`` - body-frame coordinates in metres after rectification and scaling
  (thesis Sec 4.2.1): x lateral (outward positive for a right arm), y along the oral-aboral
  axis (swimming direction positive), origin at the arm base.

Metadata (``fps`` [frames s-1], ``arm``, free keys) comes from ``# key: value`` header lines
or from a side-car TOML file with the same stem (``tracks.toml`` next to ``tracks.csv``);
values given to :func:`read_tracks` override both. Frames may hold different numbers of
points; the spline fit handles the padding.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._typing import FloatArray, IntArray, PathLike
from ..errors import InputError
from ..io import write_text_atomic

COLUMNS = ("frame", "arm", "point", "x_m", "y_m")
#: Shortest cycle the derivative scheme (two 3-point smoothing passes) can resolve.
MIN_FRAMES = 8


class SampledCycle:
    """Frame count and period of a stroke cycle held as points ``xy`` sampled at ``fps``.

    A mixin of the dataclasses that hold the two fields ``xy`` (time on axis 0) and ``fps``
    [frames s-1]: :class:`TrackedArm` and :class:`featherstar.tracking.cycles.Cycle`.
    """

    xy: np.ndarray
    fps: float

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.xy.shape[0])

    @property
    def period(self) -> float:
        """Stroke-cycle period [s] = n_frames / fps."""
        return self.n_frames / self.fps


@dataclass(frozen=True)
class TrackedArm(SampledCycle):
    """Tracked points of one arm over one stroke cycle.

    Attributes
    ----------
    arm : str
        Arm identifier.
    frames : ndarray of int, shape (n_frames,)
        Frame numbers, strictly increasing.
    xy : ndarray, shape (n_frames, n_points, 2)
        Point coordinates [m], base first; frames with fewer points are NaN-padded at the end.
    fps : float
        Frame rate [frames s-1] of the recording.
    """

    arm: str
    frames: np.ndarray
    xy: np.ndarray
    fps: float


@dataclass(frozen=True)
class TrackedPoints:
    """Contents of one tracked-points file."""

    arms: dict[str, TrackedArm]
    metadata: dict = field(default_factory=dict)
    source: str | None = None

    def arm(self, name: str | None = None) -> TrackedArm:
        """Return arm *name*, or the only / first arm when *name* is None.

        Parameters
        ----------
        name : str, optional
            Arm name as in the file's ``arm`` column.

        Returns
        -------
        TrackedArm

        Raises
        ------
        InputError
            No arm of that name (the message lists the arms).
        """
        if name is None:
            return next(iter(self.arms.values()))
        try:
            return self.arms[name]
        except KeyError:
            raise InputError(
                f"no arm {name!r} in the file (arms: {', '.join(self.arms)})",
                source=self.source,
                variable="arm",
                fix="pick one of the listed arms",
            ) from None


def _parse_header(lines: list[str]) -> dict:
    meta = {}
    for line in lines:
        body = line.lstrip("#").strip()
        if ":" not in body:
            continue
        key, value = (s.strip() for s in body.split(":", 1))
        if not key:
            continue
        try:
            meta[key] = float(value) if key == "fps" else value
        except ValueError:
            raise InputError(
                f"header value {value!r} is not a number", variable=key,
                fix="write e.g. '# fps: 15'",
            ) from None
    return meta


def read_tracks(path: PathLike, *, fps: float | None = None, arm: str | None = None
                ) -> TrackedPoints:
    """Read a tracked-points CSV file (see module docstring for the format).

    Parameters
    ----------
    path : str or Path
        CSV file.
    fps : float, optional
        Frame rate [frames s-1]; overrides the header and side-car TOML.
    arm : str, optional
        Keep only this arm.

    Returns
    -------
    TrackedPoints

    Raises
    ------
    InputError
        Missing file, wrong columns, non-numeric or NaN values, non-monotonic frames,
        fewer than 8 frames, missing frame rate.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("is a folder" if path.is_dir() else "file not found", source=path,
                         fix="give the path of a tracked-points CSV")
    from ..validation import read_text

    text = read_text(path, what="tracked-points CSV")
    lines = text.splitlines()
    header = [ln for ln in lines if ln.lstrip().startswith("#")]
    body = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    meta = _read_metadata(path, header, fps)
    rate = _frame_rate(meta, path)
    frame, arms, point, xy = _read_rows(path, body)
    if arm is not None:
        keep = arms == arm
        if not keep.any():
            raise InputError(f"no arm {arm!r} (arms: {', '.join(sorted(set(arms)))})",
                             source=path, variable="arm")
        frame, arms, point, xy = frame[keep], arms[keep], point[keep], xy[keep]
    result = {}
    for name in dict.fromkeys(arms):  # file order
        sel = arms == name
        result[name] = _assemble_arm(name, frame[sel], point[sel], xy[sel], rate, path)
    return TrackedPoints(arms=result, metadata=meta, source=str(path))


def _read_metadata(path: Path, header: list[str], fps: float | None) -> dict:
    """Metadata of the header lines, updated by the side-car TOML and by *fps*; needs an fps."""
    meta = _parse_header(header)
    sidecar = path.with_suffix(".toml")
    if sidecar.is_file():
        from ..validation import read_toml

        meta.update(read_toml(sidecar, what="side-car TOML"))
    if fps is not None:
        meta["fps"] = float(fps)
    if "fps" not in meta:
        raise InputError(
            "no frame rate", source=path, variable="fps",
            fix="add a '# fps: 15' header line, a side-car TOML with fps = 15, or pass --fps",
        )
    return meta


def _frame_rate(meta: dict, path: Path) -> float:
    """The checked frame rate [frames s-1] of the metadata (a numeric string is accepted)."""
    from ..validation import check_number

    rate = meta["fps"]
    if isinstance(rate, str):
        try:
            rate = float(rate)
        except ValueError:
            pass
    return check_number(rate, "fps", source=path, low=0.0, low_open=True, high=10_000.0,
                        unit="frames s-1", fix="give the frame rate, e.g. '# fps: 15'")


def _read_rows(path: Path, body: list[str]
               ) -> tuple[IntArray, np.ndarray, IntArray, FloatArray]:
    """Frame, arm, point and (x, y) [m] columns of the data rows (the CSV lines after '#')."""
    if not body:
        raise InputError("no data rows", source=path, fix=f"columns must be {','.join(COLUMNS)}")
    reader = csv.reader(io.StringIO("\n".join(body)))
    columns = [c.strip() for c in next(reader)]
    missing = [c for c in COLUMNS if c not in columns]
    if missing:
        raise InputError(
            f"missing column(s) {', '.join(missing)}; found {', '.join(columns)}",
            source=path, variable="columns", fix=f"the header row must be {','.join(COLUMNS)}",
        )
    idx = [columns.index(c) for c in COLUMNS]
    rows = [r for r in reader if r]
    if not rows:
        raise InputError("no data rows (only a header)", source=path,
                         fix=f"add rows of {','.join(COLUMNS)}")
    try:
        frame = np.array([int(r[idx[0]]) for r in rows])
        arms = np.array([r[idx[1]].strip() for r in rows])
        point = np.array([int(r[idx[2]]) for r in rows])
        xy = np.array([[float(r[idx[3]]), float(r[idx[4]])] for r in rows])
    except (ValueError, IndexError) as exc:
        raise InputError(f"unreadable row ({exc})", source=path,
                         fix="frame and point must be integers, x_m and y_m numbers") from None
    if not np.all(np.isfinite(xy)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(xy), axis=1))[0])
        raise InputError(
            f"NaN or infinite coordinate in data row {bad + 1} (frame {frame[bad]})",
            source=path, variable="x_m/y_m", fix="drop or re-track the point",
        )
    return frame, arms, point, xy


def _assemble_arm(name: str, frame: IntArray, point: IntArray, xy: FloatArray, fps: float,
                  path: Path) -> TrackedArm:
    """Check one arm's rows (monotonic frames, enough frames and points, no duplicates).

    Returns its :class:`TrackedArm`, points NaN-padded to shape (n_frames, n_points, 2).
    """
    # frames must appear in increasing order in the file (a time series)
    change = np.flatnonzero(np.diff(frame) != 0)
    order_frames = np.concatenate([frame[:1], frame[change + 1]])
    if np.any(np.diff(order_frames) <= 0):
        k = int(np.flatnonzero(np.diff(order_frames) <= 0)[0])
        raise InputError(
            f"frames are not monotonic (frame {order_frames[k + 1]} after {order_frames[k]})",
            source=path, variable="frame", fix="sort the rows by frame, one block per frame",
        )
    frames, inverse, counts = np.unique(frame, return_inverse=True, return_counts=True)
    if frames.size < MIN_FRAMES:
        raise InputError(
            f"arm {name!r}: a cycle of {frames.size} frames is too short (at least {MIN_FRAMES})",
            source=path, variable="frame", fix="track a whole stroke cycle",
        )
    if counts.min() < 4:
        raise InputError(
            f"arm {name!r}: frame {frames[np.argmin(counts)]} has {counts.min()} points; a cubic "
            "spline needs at least 4", source=path, variable="point",
        )
    n_points = counts.max()
    out = np.full((frames.size, n_points, 2), np.nan)
    # order points within each frame by their index
    order = np.lexsort((point, inverse))
    inv_sorted = inverse[order]
    rank = np.arange(order.size) - np.concatenate([[0], np.cumsum(counts)[:-1]])[inv_sorted]
    pts_sorted = point[order]
    dup = (np.diff(pts_sorted) == 0) & (np.diff(inv_sorted) == 0)
    if dup.any():
        k = int(np.flatnonzero(dup)[0])
        raise InputError(f"arm {name!r}: point {pts_sorted[k]} appears twice in frame "
                         f"{frames[inv_sorted[k]]}", source=path, variable="point")
    out[inv_sorted, rank] = xy[order]
    return TrackedArm(arm=str(name), frames=frames, xy=out, fps=float(fps))


def format_tracks(arms: Iterable[TrackedArm], *, fps: float,
                  metadata: Mapping[str, object] | None = None) -> str:
    """Render arms as tracked-points CSV text (inverse of :func:`read_tracks`).

    Parameters
    ----------
    arms : iterable of TrackedArm
        The arms; points that are not finite are left out.
    fps : float
        Frame rate [s-1], written as the ``# fps:`` header.
    metadata : mapping, optional
        Further ``# key: value`` header lines.

    Returns
    -------
    str
        The CSV text (columns :data:`COLUMNS`, positions in m).
    """
    lines = ["# featherstar tracked points v1", f"# fps: {fps:g}"]
    for key, value in (metadata or {}).items():
        if key != "fps":
            lines.append(f"# {key}: {value}")
    lines.append(",".join(COLUMNS))
    for tr in arms:
        for f, frame_xy in zip(tr.frames, tr.xy, strict=True):
            ok = np.all(np.isfinite(frame_xy), axis=1)
            for p in np.flatnonzero(ok):
                lines.append(f"{int(f)},{tr.arm},{p},{frame_xy[p, 0]:.7e},{frame_xy[p, 1]:.7e}")
    return "\n".join(lines) + "\n"


def write_tracks(path: PathLike, arms: Iterable[TrackedArm], *, fps: float,
                 metadata: Mapping[str, object] | None = None) -> Path:
    """Write arms to a tracked-points CSV file atomically.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    arms : iterable of TrackedArm
        The arms.
    fps : float
        Frame rate [s-1].
    metadata : mapping, optional
        Further header lines (:func:`format_tracks`).

    Returns
    -------
    Path
        *path*.
    """
    return write_text_atomic(path, format_tracks(arms, fps=fps, metadata=metadata))
