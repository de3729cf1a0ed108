"""Tracked image points in: DeepLabCut output (CSV and HDF5) and the featherstar image-points CSV.

DeepLabCut (Mathis et al. 2018, Nath et al. 2019) writes one row per video frame and, per body
part, three columns ``x``, ``y`` (pixels, origin at the top-left corner, y downwards) and
``likelihood`` (0-1). Its CSV has a three-row header (``scorer``, ``bodyparts``, ``coords``; the
multi-animal version adds ``individuals`` as a fourth row); its HDF5 holds the same table as a
pandas DataFrame with a column MultiIndex, under the key ``df_with_missing``; it is read without
pandas' HDFStore, which would unpickle (and so run) whatever a crafted file holds (see
:mod:`featherstar.tracking.dlc_hdf5`).

The featherstar image-points CSV is the hand-tracking equivalent (long format)::

    # featherstar image points v1
    frame,label,x_px,y_px,likelihood
    0,body,640.0,360.0,1.0
    0,A_0,652.1,350.3,0.98
    ...

``likelihood`` is optional (1 when absent). Labels name what was tracked: arm points are
``<arm>_<index>`` (e.g. ``A_0`` at the arm base up to ``A_19`` at the tip), the calyx centre is
``body``, a fixed seabed feature ``reference`` and the two laser dots ``laser1``/``laser2``
(the names are configurable, see :class:`Labels`).

Low-likelihood points (below ``p_cutoff``, DeepLabCut's own default 0.6) are dropped (set to NaN)
and counted per label in a :class:`DropReport`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._typing import ArrayLike, FloatArray, IntArray, PathLike
from ..errors import InputError
from ..validation import read_text

if TYPE_CHECKING:
    import pandas as pd

#: DeepLabCut's default likelihood threshold (``pcutoff`` in its config.yaml).
DEFAULT_P_CUTOFF = 0.6


@dataclass(frozen=True)
class ImagePoints:
    """Image coordinates of every tracked label over the frames.

    Attributes
    ----------
    frames : ndarray of int (n_frames,)
        Frame numbers, increasing.
    labels : list of str
        Label (DeepLabCut body part) names.
    xy : ndarray (n_frames, n_labels, 2)
        Pixel coordinates (x right, y down from the top-left corner); NaN where not tracked.
    likelihood : ndarray (n_frames, n_labels)
        Tracker confidence (1 for hand tracking); NaN where not tracked.
    source : str, optional
        File name.
    """

    frames: np.ndarray
    labels: list[str]
    xy: np.ndarray
    likelihood: np.ndarray
    source: str | None = None

    def index(self, label: str) -> int:
        """Column of *label* in :attr:`labels` (axis 1 of ``xy`` and ``likelihood``)."""
        return self.labels.index(label)


@dataclass
class DropReport:
    """Points removed by the likelihood filter.

    Attributes
    ----------
    p_cutoff : float
        Threshold used.
    total : int
        Number of tracked points (labels x frames with coordinates) before filtering.
    dropped : dict
        Label -> number of frames dropped.
    frames : dict
        Label -> list of the dropped frame numbers.
    """

    p_cutoff: float
    total: int = 0
    dropped: dict = field(default_factory=dict)
    frames: dict = field(default_factory=dict)

    @property
    def n_dropped(self) -> int:
        """Number of points dropped, over all labels."""
        return int(sum(self.dropped.values()))

    def summary(self, max_labels: int = 12) -> str:
        """One readable paragraph: how many points were dropped and where."""
        if not self.n_dropped:
            return f"likelihood filter (p < {self.p_cutoff:g}): no points dropped"
        worst = sorted(self.dropped.items(), key=lambda kv: -kv[1])
        parts = []
        for lab, n in worst[:max_labels]:
            fr = self.frames[lab]
            shown = ", ".join(str(f) for f in fr[:6]) + (", ..." if len(fr) > 6 else "")
            parts.append(f"{lab}: {n} (frames {shown})")
        more = f"; {len(worst) - max_labels} more labels" if len(worst) > max_labels else ""
        pct = 100.0 * self.n_dropped / max(self.total, 1)
        return (f"likelihood filter (p < {self.p_cutoff:g}) dropped {self.n_dropped} of "
                f"{self.total} points ({pct:.1f} %): " + "; ".join(parts) + more)

    def as_dict(self) -> dict:
        """JSON-ready copy of the report (with the total number dropped)."""
        return {"p_cutoff": self.p_cutoff, "total": self.total, "n_dropped": self.n_dropped,
                "dropped": dict(self.dropped), "frames": {k: list(v) for k, v in
                                                          self.frames.items()}}


def _from_dataframe(df: pd.DataFrame, source: PathLike | None, individual: str | None = None
                    ) -> ImagePoints:
    """Convert a DeepLabCut DataFrame (column MultiIndex ... bodyparts, coords) to ImagePoints."""
    if df.shape[0] == 0:
        raise InputError("no frames (only the header rows)", source=source,
                         fix="give the predictions of at least one frame")
    cols = df.columns
    names = list(cols.names)
    if cols.nlevels < 2:
        raise InputError("not a DeepLabCut table (needs bodyparts and coords column levels)",
                         source=source)
    lv = {n: i for i, n in enumerate(names) if n}
    bp_level = lv.get("bodyparts", cols.nlevels - 2)
    co_level = lv.get("coords", cols.nlevels - 1)
    if "individuals" in lv:
        inds = list(dict.fromkeys(cols.get_level_values(lv["individuals"])))
        if individual is None:
            if len(inds) > 1:
                raise InputError(f"multi-animal file with individuals {', '.join(inds)}",
                                 source=source, variable="individual",
                                 fix="choose one with individual=... (--individual)")
            individual = inds[0]
        if individual not in inds:
            raise InputError(f"no individual {individual!r} (found: {', '.join(inds)})",
                             source=source, variable="individual")
        df = df.xs(individual, axis=1, level=lv["individuals"], drop_level=False)
    elif individual is not None:
        raise InputError(f"not a multi-animal file: no individual {individual!r}",
                         source=source, variable="--individual",
                         fix="leave out --individual for a single-animal file")
        cols = df.columns
    coords = cols.get_level_values(co_level).astype(str)
    parts = cols.get_level_values(bp_level).astype(str)
    labels = list(dict.fromkeys(parts))
    missing = {"x", "y"} - set(coords)
    if missing:
        raise InputError(f"coords level lacks {', '.join(sorted(missing))}", source=source,
                         variable="coords")
    try:
        values = df.to_numpy(dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"non-numeric values in the table ({exc})", source=source) from None
    lab_idx = np.array([labels.index(p) for p in parts])
    n_f, n_l = values.shape[0], len(labels)
    xy = np.full((n_f, n_l, 2), np.nan)
    lik = np.ones((n_f, n_l))
    for name, k in (("x", 0), ("y", 1)):
        sel = coords == name
        xy[:, lab_idx[sel], k] = values[:, sel]
    sel = coords == "likelihood"
    lik[:, lab_idx[sel]] = values[:, sel]
    try:
        frames = np.asarray(df.index, dtype=int)
    except (TypeError, ValueError):
        frames = np.arange(n_f)  # DLC >= 2.3 CSVs index by image path
    lik = np.where(np.all(np.isfinite(xy), axis=-1), lik, np.nan)
    return ImagePoints(frames=frames, labels=labels, xy=xy, likelihood=lik,
                       source=None if source is None else str(source))


def read_deeplabcut(path: PathLike, *, key: str | None = None, individual: str | None = None
                    ) -> ImagePoints:
    """Read DeepLabCut output (``.csv`` or ``.h5``/``.hdf5``).

    Parameters
    ----------
    path : str or Path
        DeepLabCut predictions file.
    key : str, optional
        HDF5 key; default ``df_with_missing`` or the file's only key.
    individual : str, optional
        Individual to keep in a multi-animal file.

    Returns
    -------
    ImagePoints
        Unfiltered points; see :func:`filter_likelihood`.

    Raises
    ------
    InputError
        Missing or unreadable file, unexpected layout.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path, fix="give a DeepLabCut .csv or .h5 file")
    suffix = path.suffix.lower()
    if suffix in (".h5", ".hdf5", ".hdf"):
        from .dlc_hdf5 import read_deeplabcut_hdf5

        df = read_deeplabcut_hdf5(path, key)
    else:
        lines = read_text(path, what="DeepLabCut CSV").splitlines()[:4]
        head = [(lines[i] if i < len(lines) else "").split(",", 1)[0].strip().lower()
                for i in range(4)]
        depth = 4 if head[1] == "individuals" else 3
        if head[0] != "scorer":
            raise InputError("not a DeepLabCut CSV (first header row must start with 'scorer')",
                             source=path, fix="export predictions with DeepLabCut, or use the "
                             "featherstar image-points CSV")
        try:
            df = pd.read_csv(path, header=list(range(depth)), index_col=0)
        except (ValueError, pd.errors.ParserError) as exc:
            raise InputError(f"unreadable DeepLabCut CSV ({exc})", source=path) from None
        df.columns = df.columns.set_names(head[:depth])
    return _from_dataframe(df, path, individual)


def read_image_points(path: PathLike) -> ImagePoints:
    """Read the featherstar image-points CSV (see module docstring).

    Raises
    ------
    InputError
        Missing file or columns, non-numeric values, duplicate (frame, label) rows.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path, fix="give an image-points CSV")
    read_text(path, what="image-points CSV")  # UTF-8 or one clear error
    try:
        df = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (ValueError, pd.errors.ParserError) as exc:
        raise InputError(f"unreadable CSV ({exc})", source=path) from None
    if df.empty:
        raise InputError("no data rows", source=path,
                         fix="add rows of frame,label,x_px,y_px[,likelihood]")
    need = ["frame", "label", "x_px", "y_px"]
    miss = [c for c in need if c not in df.columns]
    if miss:
        raise InputError(f"missing column(s) {', '.join(miss)}; found {', '.join(df.columns)}",
                         source=path, variable="columns",
                         fix="the header must be frame,label,x_px,y_px[,likelihood]")
    if "likelihood" not in df.columns:
        df["likelihood"] = 1.0
    try:
        frame = df["frame"].to_numpy(dtype=int)
        vals = df[["x_px", "y_px", "likelihood"]].to_numpy(dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"non-numeric value ({exc})", source=path) from None
    label = df["label"].astype(str).str.strip().to_numpy()
    frames, fi = np.unique(frame, return_inverse=True)
    labels = list(dict.fromkeys(label))
    li = pd.Index(labels).get_indexer(label)
    key = fi * len(labels) + li
    if np.unique(key).size != key.size:
        k = int(np.flatnonzero(np.bincount(key) > 1)[0])
        raise InputError(f"label {labels[k % len(labels)]!r} appears twice in frame "
                         f"{frames[k // len(labels)]}", source=path, variable="label")
    xy = np.full((frames.size, len(labels), 2), np.nan)
    lik = np.full((frames.size, len(labels)), np.nan)
    xy[fi, li] = vals[:, :2]
    lik[fi, li] = vals[:, 2]
    return ImagePoints(frames=frames, labels=labels, xy=xy, likelihood=lik, source=str(path))


def read_points_file(path: PathLike, **kwargs: str | None) -> ImagePoints:
    """Read image points from a DeepLabCut ``.csv``/``.h5`` or a featherstar image-points CSV.

    The format is recognised from the content (a DeepLabCut CSV starts with ``scorer``).
    *kwargs* (``key``, ``individual``) go to :func:`read_deeplabcut`.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("is a folder" if path.is_dir() else "file not found", source=path,
                         fix="give a DeepLabCut .csv/.h5 or an image-points CSV")
    if path.suffix.lower() in (".h5", ".hdf5", ".hdf"):
        return read_deeplabcut(path, **kwargs)
    lines = read_text(path, what="points file").splitlines()
    first = lines[0].split(",", 1)[0].strip().lower() if lines else ""
    if first == "scorer":
        return read_deeplabcut(path, **kwargs)
    if kwargs.get("individual") is not None:
        raise InputError(f"an image-points CSV has no individuals (got {kwargs['individual']!r})",
                         source=path, variable="--individual",
                         fix="leave out --individual")
    return read_image_points(path)


def filter_likelihood(points: ImagePoints, p_cutoff: float = DEFAULT_P_CUTOFF
                      ) -> tuple[ImagePoints, DropReport]:
    """Drop points whose likelihood is below *p_cutoff* (set them to NaN).

    Returns
    -------
    ImagePoints, DropReport
        The filtered points and what was dropped, per label.
    """
    if not 0.0 <= p_cutoff <= 1.0:
        raise InputError(f"p_cutoff must be in [0, 1], got {p_cutoff}", variable="p_cutoff")
    present = np.all(np.isfinite(points.xy), axis=-1)
    low = present & ~(points.likelihood >= p_cutoff)
    report = DropReport(p_cutoff=float(p_cutoff), total=int(present.sum()))
    counts = low.sum(axis=0)
    for j in np.flatnonzero(counts):
        lab = points.labels[j]
        report.dropped[lab] = int(counts[j])
        report.frames[lab] = points.frames[low[:, j]].tolist()
    xy = np.where(low[..., None], np.nan, points.xy)
    lik = np.where(low, np.nan, points.likelihood)
    out = ImagePoints(frames=points.frames, labels=points.labels, xy=xy, likelihood=lik,
                      source=points.source)
    return out, report


@dataclass(frozen=True)
class Labels:
    """How labels map onto what the pipeline needs.

    Attributes
    ----------
    body : str
        Calyx centre (body track).
    reference : str
        Fixed seabed feature (reference track); optional in the file.
    lasers : tuple of str
        The two laser dots.
    arm_pattern : str
        Regular expression with groups ``arm`` and ``point`` matching arm-point labels.
    """

    body: str = "body"
    reference: str = "reference"
    lasers: tuple[str, str] = ("laser1", "laser2")
    arm_pattern: str = r"^(?:arm)?(?P<arm>[A-Za-z]+)[_\-]?(?P<point>\d+)$"


@dataclass(frozen=True)
class SplitPoints:
    """Image points sorted into body, reference, laser dots and arms (pixels, y down).

    Attributes
    ----------
    frames : ndarray (n_frames,)
    body : ndarray (n_frames, 2)
    reference : ndarray (n_frames, 2) or None
    lasers : ndarray (n_frames, 2, 2)
        Laser dot 1 and 2 per frame (NaN where not visible).
    arms : dict of str -> ndarray (n_frames, n_points, 2)
        Arm points base first, NaN where dropped.
    """

    frames: np.ndarray
    body: np.ndarray
    reference: np.ndarray | None
    lasers: np.ndarray
    arms: dict


def split_labels(points: ImagePoints, labels: Labels = Labels(), *,
                 require_lasers: bool = True) -> SplitPoints:
    """Sort labels into body, reference, lasers and arms; fail clearly when parts are missing.

    Raises
    ------
    InputError
        No body label (or the body was never tracked), missing laser labels (when required),
        no arm labels.
    """
    src = points.source
    have = set(points.labels)
    missing = []
    if labels.body not in have:
        missing.append(f"body (calyx centre, label {labels.body!r})")
    if require_lasers:
        for las in labels.lasers:
            if las not in have:
                missing.append(f"laser dot (label {las!r})")
    pattern = re.compile(labels.arm_pattern)
    special = {labels.body, labels.reference, *labels.lasers}
    arm_labels: dict[str, list[tuple[int, int]]] = {}
    for j, lab in enumerate(points.labels):
        if lab in special:
            continue
        m = pattern.match(lab)
        if m:
            arm_labels.setdefault(m.group("arm"), []).append((int(m.group("point")), j))
    if not arm_labels:
        missing.append(f"arm points (labels matching {labels.arm_pattern!r})")
    if missing:
        raise InputError("missing " + "; ".join(missing) + f". Labels in the file: "
                         f"{', '.join(points.labels)}", source=src, variable="labels",
                         fix="track these points or name them in the camera TOML [labels]")
    body = points.xy[:, points.index(labels.body)]
    gone = ~np.all(np.isfinite(body), axis=-1)
    if gone.all():
        raise InputError(f"the body (label {labels.body!r}) has no usable point in any frame",
                         source=src, variable=labels.body,
                         fix="re-track the calyx centre or lower p_cutoff")
    if gone.any():
        raise InputError(f"the body (label {labels.body!r}) is missing in frame(s) "
                         f"{', '.join(map(str, points.frames[gone][:10]))}", source=src,
                         variable=labels.body, fix="re-track the calyx centre in these frames "
                         "or lower p_cutoff")
    ref = (points.xy[:, points.index(labels.reference)] if labels.reference in have else None)
    lasers = np.full((points.frames.size, 2, 2), np.nan)
    for k, las in enumerate(labels.lasers):
        if las in have:
            lasers[:, k] = points.xy[:, points.index(las)]
    arms = {}
    for arm, items in sorted(arm_labels.items()):
        items.sort()
        arms[arm] = points.xy[:, [j for _, j in items]]
    return SplitPoints(frames=points.frames, body=body, reference=ref, lasers=lasers, arms=arms)


def compact_arm(xy: ArrayLike) -> tuple[FloatArray, IntArray]:
    """Move each frame's valid (finite) points to the front, keeping their order (NaN padding).

    Parameters
    ----------
    xy : ndarray (n_frames, n_points, 2)

    Returns
    -------
    ndarray (n_frames, n_points, 2), ndarray (n_frames,)
        Compacted points and the number of valid points per frame.
    """
    xy = np.asarray(xy, dtype=float)
    valid = np.all(np.isfinite(xy), axis=-1)
    order = np.argsort(~valid, axis=1, kind="stable")
    out = np.take_along_axis(xy, order[..., None], axis=1)
    return out, valid.sum(axis=1)


def write_image_points(path: PathLike, points: ImagePoints) -> Path:
    """Write *points* as a featherstar image-points CSV (untracked entries are left out)."""
    import pandas as pd

    from ..io import atomic_path

    n_f, n_l = points.xy.shape[:2]
    ok = np.all(np.isfinite(points.xy), axis=-1).ravel()
    df = pd.DataFrame({
        "frame": np.repeat(points.frames, n_l),
        "label": np.tile(np.asarray(points.labels, dtype=object), n_f),
        "x_px": points.xy[..., 0].ravel(), "y_px": points.xy[..., 1].ravel(),
        "likelihood": np.nan_to_num(points.likelihood, nan=1.0).ravel(),
    })[ok]
    with atomic_path(path, suffix=".csv") as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write("# featherstar image points v1\n")
            df.to_csv(fh, index=False, float_format="%.6f")
    return Path(path)
