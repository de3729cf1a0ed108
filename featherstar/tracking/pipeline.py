r"""The ``track process`` step: tracked image points to body-frame arm points in metres.

Pipeline (thesis Sec 4.2, 4.2.1):

1. read the points (DeepLabCut CSV/HDF5 or the featherstar image-points CSV), drop points below
   the likelihood threshold and fill short gaps in time by linear interpolation;
2. sort the labels into body (calyx centre), seabed reference, laser dots and arms;
3. rectify every point onto the plane through the laser midpoint (Eq 4.8-4.16, or the exact
   pinhole back-projection) and convert to metres (Eq 4.21);
4. heading and rotation into the body frame (Eq 4.18-4.19), oblique-arm correction
   (Eq 4.20), mirror left arms, origin at each arm base. The thesis method uses φ = χ + ψ
   (Eq 4.17) with χ measured in the image; the exact method maps the image axis through the
   back-projection instead (the pitch foreshortens image angles, so χ + ψ is not the true
   heading of a pitched camera);
5. arm-length regression and per-frame scale factors (Eq 4.22-4.23, Tab A.1);
6. swim track (body minus reference) and the Tab 5.3 vertical speed;
7. write the tracked-points CSV the locomotion engine reads (:mod:`featherstar.kinematics.points`).

Tracking configuration (TOML; example ``featherstar/data/camera_example.toml``)::

    fps = 15                        # frame rate of the tracked images [frames s-1]

    [camera]                        # see featherstar.tracking.camera
    resolution = [1280, 720]
    fov_deg = [45.0, 29.0]
    pitch_deg = -44.0               # or log = "rov_log.csv"
    roll_deg = 1.0

    [laser]
    separation_m = 0.04
    reference_frame = 128           # frame (as numbered in the points file) with the true scale;
                                    # default: the first frame showing both dots
    use = "reference"               # "reference": that frame's dots for every frame (thesis);
                                    # "all": each frame's own dots where visible

    [rectification]
    method = "exact"                # "exact" | "thesis"

    [organism]
    orientation_deg = 0.0           # χ: oral-aboral axis (swimming direction) from image up, ccw
    # axis_label = "aboral"         # or: a tracked point on the aboral side of the axis; the
                                    # heading then follows it frame by frame
    oblique_arms = ["C", "D", "E", "F"]
    oblique_angle_deg = 30.0
    oblique_correction = "divide"   # "divide" | "thesis" | "off" (Eq 4.20)
    mirror_left = true

    [labels]                        # names in the points file
    body = "body"
    reference = "reference"
    lasers = ["laser1", "laser2"]
    arm_pattern = '^(?:arm)?(?P<arm>[A-Za-z]+)[_\\-]?(?P<point>\\d+)$'
    p_cutoff = 0.6                  # likelihood threshold (DeepLabCut pcutoff)
    max_gap = 3                     # longest gap [frames] filled by interpolation in time

    [scale]
    regression = "fit"              # "fit" | "table" (Tab A.1) | "given" | "none"
    sample = "RS620018"             # for "table"
    frame_offset = 0                # image number i of Eq 4.22 = file frame + frame_offset
    # [scale.arms.A]                # for "given": a, b, ref_frame per arm
    # a = 0.424
    # b = 75.186
    # ref_frame = 128

    [swim]                          # optional, Tab 5.3 start/end heights
    seabed_start_px = [[640, 700], [640, 690]]   # one or more estimates (min/max)
    seabed_end_px = [[600, 660], [600, 650]]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, get_args

import numpy as np

from .._typing import ArrayLike, BoolArray, FloatArray, IntArray, PathLike, Rectification
from ..errors import InputError
from ..kinematics.points import TrackedArm, write_tracks
from . import camera as cam
from .deeplabcut import (
    DEFAULT_P_CUTOFF,
    DropReport,
    ImagePoints,
    Labels,
    SplitPoints,
    compact_arm,
    filter_likelihood,
    read_points_file,
    split_labels,
)
from .orientation import OBLIQUE_ANGLE_DEG, OBLIQUE_ARMS, arm_body_frame, heading_from_axis
from .scale import (
    LengthRegression,
    apply_scale,
    fit_length_regression,
    load_tab_a1,
    polyline_length,
)
from .swimtrack import SwimTrack, VerticalSpeed, swim_track, vertical_speed

EXAMPLE_CONFIG = "camera_example.toml"


def _config_schema() -> dict:
    """Every key of the tracking configuration with its type and range (see module docstring)."""
    from ..validation import AnyKeys, Flag, Items, Number, Text

    px = Items(Items(Number(), length=2))
    return {
        "fps": Number(low=0.0, low_open=True, high=10_000.0, unit="frames s-1"),
        "camera": {"resolution": Items(Number(low=1, high=100_000, integer=True), length=2),
                   "fov_deg": Items(Number(low=0.0, high=180.0, low_open=True, high_open=True,
                                           unit="deg"), length=2),
                   "pitch_deg": Number(low=-90.0, high=90.0, low_open=True, high_open=True,
                                       unit="deg"),
                   "roll_deg": Number(low=-180.0, high=180.0, unit="deg"),
                   "log": Text()},
        "laser": {"separation_m": Number(low=0.0, high=10.0, low_open=True, unit="m"),
                  "reference_frame": Number(low=0, integer=True),
                  "use": Text(("reference", "all"))},
        "rectification": {"method": Text(("exact", "thesis"))},
        "organism": {"orientation_deg": Number(low=-360.0, high=360.0, unit="deg"),
                     "axis_label": Text(), "oblique_arms": Items(Text()),
                     "oblique_angle_deg": Number(low=0.0, high=90.0, high_open=True,
                                                 unit="deg"),
                     "oblique_correction": Text(("divide", "thesis", "off")),
                     "mirror_left": Flag()},
        "labels": {"body": Text(), "reference": Text(), "lasers": Items(Text(), length=2),
                   "arm_pattern": Text(), "p_cutoff": Number(low=0.0, high=1.0),
                   "max_gap": Number(low=0, high=10_000, integer=True)},
        "scale": {"regression": Text(("fit", "table", "given", "none")), "sample": Text(),
                  "table": Text(), "frame_offset": Number(integer=True),
                  "arms": AnyKeys({"a": Number(), "b": Number(),
                                   "ref_frame": Number(low=0, integer=True),
                                   "std": Number(low=0.0)})},
        "swim": {"seabed_start_px": px, "seabed_end_px": px},
    }


@dataclass
class TrackConfig:
    """Parsed tracking configuration (see module docstring)."""

    raw: dict = field(default_factory=dict)
    source: str | None = None

    def get(self, section: str, key: str, default: object = None) -> Any:
        """Value of *key* in the table *section* (any TOML value), or *default* when absent."""
        return self.raw.get(section, {}).get(key, default)

    @property
    def method(self) -> Rectification:
        """Rectification method, ``"exact"`` (default) or ``"thesis"``."""
        m = self.get("rectification", "method", "exact")
        if m not in get_args(Rectification):
            raise InputError(f"unknown method {m!r}", source=self.source,
                             variable="rectification.method", fix="use 'exact' or 'thesis'")
        return m

    @property
    def labels(self) -> Labels:
        """Label names of the ``[labels]`` table, defaults for the keys not given."""
        t = self.raw.get("labels", {})
        d = Labels()
        lasers = tuple(t.get("lasers", d.lasers))
        if len(lasers) != 2:
            raise InputError("labels.lasers must name two laser dots", source=self.source,
                             variable="labels.lasers")
        return Labels(body=t.get("body", d.body), reference=t.get("reference", d.reference),
                      lasers=lasers, arm_pattern=t.get("arm_pattern", d.arm_pattern))


def load_config(path: PathLike | None = None, **overrides: object) -> TrackConfig:
    """Read a tracking configuration TOML (``None``: the shipped example's defaults)."""
    if path is None:
        return TrackConfig(raw=dict(overrides))
    path = Path(path)
    if not path.is_file():
        raise InputError("is a folder" if path.is_dir() else "camera configuration not found",
                         source=path,
                         fix=f"start from featherstar/data/{EXAMPLE_CONFIG}")
    from ..validation import check_table, read_toml

    raw = read_toml(path, what="camera configuration")
    if not raw:
        raise InputError("the camera configuration is empty", source=path,
                         fix=f"start from featherstar/data/{EXAMPLE_CONFIG}")
    for key, value in overrides.items():
        if isinstance(value, dict):
            if not isinstance(raw.get(key, {}), dict):
                raise InputError("must be a table", source=path, variable=key,
                                 fix=f"write [{key}] as a table")
            raw.setdefault(key, {}).update(value)
        else:
            raw[key] = value
    check_table(raw, _config_schema(), source=path)
    pattern = raw.get("labels", {}).get("arm_pattern")
    if pattern is not None:
        import re

        try:
            groups = re.compile(pattern).groupindex
        except re.error as exc:
            raise InputError(f"not a regular expression ({exc})", source=path,
                             variable="labels.arm_pattern",
                             fix="e.g. arm_pattern = '^arm(?P<arm>[A-Z])(?P<point>\\d+)$'"
                             ) from None
        if not {"arm", "point"} <= set(groups):
            raise InputError("needs the named groups (?P<arm>...) and (?P<point>...)",
                             source=path, variable="labels.arm_pattern",
                             fix="e.g. arm_pattern = '^arm(?P<arm>[A-Z])(?P<point>\\d+)$'")
    return TrackConfig(raw=raw, source=str(path))


def fill_gaps(xy: ArrayLike, max_gap: int) -> tuple[FloatArray, BoolArray]:
    """Fill interior gaps of at most *max_gap* frames by linear interpolation in time.

    Parameters
    ----------
    xy : ndarray (n_frames, n_labels, 2)
        Coordinates with NaN gaps.
    max_gap : int
        Longest gap filled [frames]; longer gaps and gaps at the ends stay NaN.

    Returns
    -------
    ndarray, ndarray of bool (n_frames, n_labels)
        Filled coordinates and the mask of filled entries.
    """
    xy = np.asarray(xy, dtype=float)
    n = xy.shape[0]
    valid = np.all(np.isfinite(xy), axis=-1)
    idx = np.arange(n)[:, None]
    prev = np.maximum.accumulate(np.where(valid, idx, -1), axis=0)
    nxt = np.flip(np.minimum.accumulate(np.flip(np.where(valid, idx, n), 0), axis=0), 0)
    gap = nxt - prev - 1
    fill = ~valid & (prev >= 0) & (nxt < n) & (gap <= max_gap)
    p = np.clip(prev, 0, n - 1)
    q = np.clip(nxt, 0, n - 1)
    a = np.take_along_axis(xy, p[..., None], axis=0)
    b = np.take_along_axis(xy, q[..., None], axis=0)
    w = ((idx - prev) / np.maximum(nxt - prev, 1))[..., None]
    out = np.where(fill[..., None], a + (b - a) * w, xy)
    return out, fill


@dataclass
class ProcessResult:
    """Everything ``track process`` produced.

    Attributes
    ----------
    arms : dict of str -> TrackedArm
        Body-frame arm points [m], origin at the arm base (written to the points file).
    fps : float
    frames : ndarray (n_frames,)
    method : str
    drops : DropReport
    filled : dict
        Label -> number of frames filled by interpolation.
    regressions : dict of str -> LengthRegression
    factors : dict of str -> ndarray (n_frames,)
        Scale factors scl_i per arm (Eq 4.22).
    lengths : dict of str -> ndarray (n_frames,)
        Arm lengths before regression scaling [m].
    heading : ndarray (n_frames,)
        Heading φ [rad].
    mirrored : dict of str -> bool
    swim : SwimTrack or None
    vertical : VerticalSpeed or None
    plane : dict
        Plane coordinates [m] of "body", "reference" and each arm (before the body frame).
    pixels : SplitPoints
        The filtered, gap-filled image points.
    thesis_vs_exact : dict
        Per-arm RMS difference between the two methods [% of arm length] and the
        deviation summary across the frame.
    reference_frame : int
    """

    arms: dict
    fps: float
    frames: np.ndarray
    method: str
    drops: DropReport
    filled: dict
    regressions: dict
    factors: dict
    lengths: dict
    heading: np.ndarray
    mirrored: dict
    swim: SwimTrack | None
    vertical: VerticalSpeed | None
    plane: dict
    pixels: SplitPoints
    thesis_vs_exact: dict
    reference_frame: int

    def summary(self) -> dict:
        """JSON-ready report of the step."""
        return {
            "method": self.method, "fps": self.fps, "n_frames": int(self.frames.size),
            "arms": list(self.arms), "reference_frame": self.reference_frame,
            "likelihood_filter": self.drops.as_dict(),
            "gap_filled": self.filled,
            "scale_regression": {k: {"a": r.a, "b": r.b, "ref_frame": r.ref_frame, "std": r.std,
                                     "factor_range": [float(self.factors[k].min()),
                                                      float(self.factors[k].max())]}
                                 for k, r in self.regressions.items()},
            "arm_length_mm": {k: float(np.mean(v * self.factors[k]) * 1e3)
                              for k, v in self.lengths.items()},
            "heading_deg": float(np.degrees(np.mean(self.heading))),
            "mirrored": self.mirrored,
            "swim_track": None if self.swim is None else self.swim.as_dict(),
            "vertical_speed_tab53": None if self.vertical is None else self.vertical.as_dict(),
            "thesis_vs_exact": self.thesis_vs_exact,
        }


def _frame_index(frames: IntArray, frame: int, what: str, src: str | None) -> int:
    k = np.flatnonzero(frames == frame)
    if not k.size:
        raise InputError(f"{what} {frame} is not in the file (frames {frames[0]}-{frames[-1]})",
                         source=src, variable="laser.reference_frame")
    return int(k[0])


def _regressions(cfg: TrackConfig, arms: Sequence[str], frames_i: IntArray, ref_i: int,
                 lengths: Mapping[str, FloatArray]) -> dict[str, LengthRegression]:
    mode = cfg.get("scale", "regression", "fit")
    src = cfg.source
    if mode == "none":
        return {a: LengthRegression(0.0, 1.0, int(ref_i), arm=a) for a in arms}
    if mode == "fit":
        return {a: fit_length_regression(frames_i, lengths[a], ref_i, arm=a) for a in arms}
    table: dict[str, LengthRegression]
    if mode == "table":
        sample = cfg.get("scale", "sample")
        if not sample:
            raise InputError("regression = 'table' needs scale.sample", source=src,
                             variable="scale.sample", fix="e.g. sample = 'RS620018'")
        table = load_tab_a1(sample, cfg.get("scale", "table"))
    elif mode == "given":
        given = cfg.get("scale", "arms", {})
        table = {}
        for a, t in given.items():
            try:
                table[a] = LengthRegression(float(t["a"]), float(t["b"]), int(t["ref_frame"]),
                                            arm=a)
            except KeyError as exc:
                raise InputError(f"scale.arms.{a} lacks {exc}", source=src,
                                 variable=f"scale.arms.{a}",
                                 fix="give a, b and ref_frame") from None
    else:
        raise InputError(f"unknown scale.regression {mode!r}", source=src,
                         variable="scale.regression", fix="use fit, table, given or none")
    miss = [a for a in arms if a not in table]
    if miss:
        raise InputError(f"no regression for arm(s) {', '.join(miss)}", source=src,
                         variable="scale", fix="add them or use regression = 'fit'")
    return {a: table[a] for a in arms}


def _reference_frame(cfg: TrackConfig, split: SplitPoints, labels: Labels, src: str | None
                     ) -> tuple[int, BoolArray]:
    """Index of the laser reference frame and the mask of the frames showing both laser dots.

    The reference frame is ``laser.reference_frame`` (which must show both dots), by default
    the first frame that shows both.
    """
    frames = split.frames
    both = np.all(np.isfinite(split.lasers), axis=(1, 2))
    ref = cfg.get("laser", "reference_frame")
    if ref is None:
        if not both.any():
            raise InputError("no frame shows both laser dots", source=src, variable="lasers",
                             fix="track both laser dots on at least the reference frame")
        return int(np.flatnonzero(both)[0]), both
    k_ref = _frame_index(frames, int(ref), "reference frame", src)
    if not both[k_ref]:
        gone = [lab for lab, ok in zip(labels.lasers, np.all(np.isfinite(
            split.lasers[k_ref]), axis=1), strict=True) if not ok]
        raise InputError(f"laser dot(s) {', '.join(gone)} missing on the reference frame "
                         f"{frames[k_ref]}", source=src, variable="lasers",
                         fix="track both laser dots there or choose another reference_frame")
    return k_ref, both


def _laser_dots(cfg: TrackConfig, split: SplitPoints, both: BoolArray, k_ref: int
                ) -> FloatArray:
    """Laser dots [px] used on every frame (``laser.use``), shape (n_frames, 2, 2).

    ``"reference"``: the reference frame's dots on every frame (thesis); ``"all"``: each
    frame's own dots where both are visible, the reference frame's elsewhere.
    """
    use = cfg.get("laser", "use", "reference")
    if use == "all":
        return np.where(both[:, None, None], split.lasers, split.lasers[k_ref])
    if use == "reference":
        return np.broadcast_to(split.lasers[k_ref], split.lasers.shape)
    raise InputError(f"unknown laser.use {use!r}", source=cfg.source, variable="laser.use",
                     fix="use 'reference' or 'all'")


def _image_axis(cfg: TrackConfig, points: ImagePoints, body: FloatArray, src: str | None
                ) -> tuple[FloatArray, float | FloatArray]:
    """A pixel on the oral-aboral axis ahead of the body and the image orientation χ [rad].

    From ``organism.orientation_deg`` (a point 20 px from the body) or, with
    ``organism.axis_label``, from that tracked aboral point frame by frame (its mirror image
    through the body).
    """
    chi = np.radians(float(cfg.get("organism", "orientation_deg", 0.0)))
    axis_px = body + 20.0 * np.array([-np.sin(chi), -np.cos(chi)])
    axis_label = cfg.get("organism", "axis_label")
    if axis_label is None:
        return axis_px, chi
    if axis_label not in points.labels:
        raise InputError(f"axis label {axis_label!r} is not in the file", source=src,
                         variable="organism.axis_label")
    aboral = points.xy[:, points.index(axis_label)]
    if not np.isfinite(aboral).all():
        raise InputError(f"axis label {axis_label!r} is missing on some frames", source=src,
                         variable="organism.axis_label", fix="track it on every frame")
    d = body - aboral
    return 2.0 * body - aboral, np.arctan2(-d[:, 0], -d[:, 1])  # image orientation per frame


def _compact_arms(bodyframe: Mapping[str, FloatArray], names: Sequence[str], frames: IntArray,
                  src: str | None) -> tuple[dict[str, FloatArray], dict[str, FloatArray]]:
    """Each arm's valid points moved to the front and its polyline length per frame [m].

    Every frame must keep at least 4 points (a cubic spline).
    """
    compacted, lengths = {}, {}
    for a in names:
        c, count = compact_arm(bodyframe[a])
        if count.min() < 4:
            bad = frames[count < 4]
            raise InputError(f"arm {a!r} has fewer than 4 usable points on frame(s) "
                             f"{', '.join(map(str, bad[:10]))}", source=src, variable=a,
                             fix="re-track these frames, lower p_cutoff or raise max_gap")
        compacted[a] = c
        lengths[a] = polyline_length(c)
    return compacted, lengths


def process_points(points: PathLike | ImagePoints, config: TrackConfig | None = None, *,
                   fps: float | None = None) -> ProcessResult:
    """Run the tracking pipeline on image points (see module docstring).

    Parameters
    ----------
    points : str, Path or ImagePoints
        Points file or already-read points.
    config : TrackConfig, optional
        Tracking configuration (:func:`load_config`); default settings when omitted.
    fps : float, optional
        Frame rate [frames s-1]; overrides the configuration (default 15).

    Returns
    -------
    ProcessResult

    Raises
    ------
    InputError
        Missing body/laser/arm labels, laser dots missing on the reference frame, arms with
        fewer than 4 points on a frame, bad configuration values.
    """
    cfg = config or TrackConfig()
    if not isinstance(points, ImagePoints):
        points = read_points_file(points)
    src = points.source
    from ..validation import check_number

    rate = check_number(cfg.raw.get("fps", 15.0) if fps is None else fps,
                        "fps" if fps is None else "--fps",
                        source=cfg.source if fps is None else None, low=0.0, low_open=True,
                        high=10_000.0, unit="frames s-1")
    p_cut = float(cfg.get("labels", "p_cutoff", DEFAULT_P_CUTOFF))
    points, drops = filter_likelihood(points, p_cut)
    xy, filled_mask = fill_gaps(points.xy, int(cfg.get("labels", "max_gap", 3)))
    filled = {points.labels[j]: int(n) for j, n in enumerate(filled_mask.sum(0)) if n}
    points = ImagePoints(points.frames, points.labels, xy, points.likelihood, src)
    labels = cfg.labels
    split = split_labels(points, labels)
    frames = split.frames
    n_f = frames.size
    camera = cam.camera_from_dict({**cfg.raw.get("camera", {}),
                                   "laser_separation_m": cfg.get("laser", "separation_m",
                                                                 cam.LASER_SEPARATION)},
                                  source=cfg.source, frames=frames, fps=rate)
    pitch, roll = camera.attitude(n_f)
    # laser dots: reference frame and the dots used on every frame
    k_ref, both = _reference_frame(cfg, split, labels, src)
    lasers = _laser_dots(cfg, split, both, k_ref)
    # everything rectified in one vectorised call
    names = list(split.arms)
    sizes = [split.arms[a].shape[1] for a in names]
    axis_px, chi = _image_axis(cfg, points, split.body, src)
    ref_px = split.reference if split.reference is not None else np.full((n_f, 2), np.nan)
    stack = np.concatenate([split.body[:, None], ref_px[:, None], axis_px[:, None]]
                           + [split.arms[a] for a in names], axis=1)
    organism = cfg.raw.get("organism", {})
    oblique = dict(oblique_arms=tuple(organism.get("oblique_arms", OBLIQUE_ARMS)),
                   oblique_angle_deg=float(organism.get("oblique_angle_deg", OBLIQUE_ANGLE_DEG)),
                   oblique=organism.get("oblique_correction", "divide"),
                   mirror_left=bool(organism.get("mirror_left", True)))
    results = {}
    for method in ("exact", "thesis"):
        plane = cam.rectify(camera, stack, lasers, method=method, pitch=pitch, roll=roll)
        body, refp, axis = plane[:, 0], plane[:, 1], plane[:, 2]
        if method == "thesis":
            phi = chi + roll  # Eq 4.17
        else:
            phi = heading_from_axis(axis - body)
        cuts = np.cumsum([3] + sizes)
        arms_plane = {a: plane[:, cuts[i]:cuts[i + 1]] for i, a in enumerate(names)}
        bodyframe, mirrored = arm_body_frame(arms_plane, body, phi, **oblique)
        results[method] = (body, refp, phi, arms_plane, bodyframe, mirrored)
    method = cfg.method
    body, refp, phi, arms_plane, bodyframe, mirrored = results[method]
    # arms: compact, check point counts
    compacted, lengths = _compact_arms(bodyframe, names, frames, src)
    offset = int(cfg.get("scale", "frame_offset", 0))
    frames_i = frames + offset
    regs = _regressions(cfg, names, frames_i, int(frames_i[k_ref]), lengths)
    factors = {a: regs[a].factors(frames_i) for a in names}
    arms = {a: TrackedArm(arm=a, frames=frames.copy(), xy=apply_scale(compacted[a], factors[a]),
                          fps=rate) for a in names}
    # thesis vs exact, per arm, in % of the arm length
    cmp = {}
    for a in names:
        e, t = results["exact"][4][a], results["thesis"][4][a]
        ln = np.nanmean(polyline_length(compact_arm(e)[0]))
        cmp[a] = float(np.sqrt(np.nanmean(np.sum((e - t) ** 2, axis=-1))) / ln * 100)
    deviation = cam.rectification_deviation(camera, split.lasers[k_ref],
                                            pitch=float(np.degrees(pitch[k_ref])),
                                            roll=float(np.degrees(roll[k_ref])))
    # the swim track is scaled like the organism: by the in-plane arms (A, B) when there are
    # any, since the oblique arms' projected lengths also change with their shape
    plane_arms = [a for a in names if a not in oblique["oblique_arms"]] or names
    mean_factor = np.mean([factors[a] for a in plane_arms], axis=0)
    track = None
    if split.reference is not None and np.isfinite(refp).all(axis=1).sum() >= 2:
        track = swim_track(body, refp, rate, scale=mean_factor)
    vertical = None
    swim_cfg = cfg.raw.get("swim", {})
    if "seabed_start_px" in swim_cfg and "seabed_end_px" in swim_cfg:
        s0 = np.atleast_2d(np.asarray(swim_cfg["seabed_start_px"], float))
        s1 = np.atleast_2d(np.asarray(swim_cfg["seabed_end_px"], float))
        ends = [0, n_f - 1]
        sea = [cam.rectify(camera, s[None], lasers[[k]], method=method, pitch=pitch[[k]],
                           roll=roll[[k]])[0] for s, k in zip((s0, s1), ends, strict=True)]
        vertical = vertical_speed(body[0] * mean_factor[0], body[-1] * mean_factor[-1],
                                  sea[0] * mean_factor[0], sea[1] * mean_factor[-1],
                                  n_frames=n_f, fps=rate)
    return ProcessResult(
        arms=arms, fps=rate, frames=frames, method=method, drops=drops, filled=filled,
        regressions=regs, factors=factors, lengths=lengths, heading=np.asarray(phi) * np.ones(n_f),
        mirrored=mirrored, swim=track, vertical=vertical,
        plane={"body": body, "reference": refp, **arms_plane}, pixels=split,
        thesis_vs_exact={"rms_difference_pct_of_arm_length": cmp,
                         "frame_deviation": deviation.summary()},
        reference_frame=int(frames[k_ref]))


def write_result(result: ProcessResult, out: PathLike, *, source: PathLike | None = None
                 ) -> Path:
    """Write the body-frame arms as a tracked-points CSV (the locomotion engine's input)."""
    meta = {"units": "m, body frame (x outward, y oral-aboral), origin at each arm base",
            "rectification": result.method, "reference_frame": result.reference_frame,
            "mirrored": ",".join(a for a, m in result.mirrored.items() if m) or "none"}
    if source:
        meta["source"] = str(source)
    return write_tracks(out, list(result.arms.values()), fps=result.fps, metadata=meta)


def process_figure(result: ProcessResult, path: PathLike) -> Path:
    """Diagnostic figure: raw vs rectified points, scale regression, swim track.

    The panels follow Fig 5.6 (scale regression) and Fig 5.5 (swim track). A plain
    :class:`~matplotlib.figure.Figure` (no pyplot), so the caller's backend is left alone.
    """
    from matplotlib.figure import Figure

    from ..io import atomic_path

    k = int(np.flatnonzero(result.frames == result.reference_frame)[0])
    fig = Figure(figsize=(15, 4.8))
    ax = fig.subplots(1, 3)
    split = result.pixels
    for a in result.arms:
        raw = split.arms[a][k] - split.body[k]
        rect = result.plane[a][k] - result.plane["body"][k]
        # raw pixels at the laser scale of the reference frame, y flipped to point up
        las = split.lasers[k]
        f = 0.04 / np.linalg.norm(las[0] - las[1])
        ax[0].plot(raw[:, 0] * f * 1e3, -raw[:, 1] * f * 1e3, ".:", color="0.6")
        ax[0].plot(rect[:, 0] * 1e3, rect[:, 1] * 1e3, "o-", ms=3, label=a)
    ax[0].set(title=f"frame {result.reference_frame}: raw (grey) vs rectified ({result.method})",
              xlabel="x [mm]", ylabel="y [mm]", aspect="equal")
    ax[0].legend(fontsize=7)
    for a, ln in result.lengths.items():
        line = ax[1].plot(result.frames, ln * 1e3, ".", ms=3)[0]
        ax[1].plot(result.frames, ln * result.factors[a] * 1e3, "-", color=line.get_color(),
                   label=f"{a} scaled")
        # regression line in metres: l_i = l_ref / scl_i (Eq 4.22), l_ref the scaled length
        l_ref = float(np.nanmedian(ln * result.factors[a]))
        ax[1].plot(result.frames, l_ref / result.factors[a] * 1e3, "--", lw=0.8,
                   color=line.get_color())
    ax[1].axvline(result.reference_frame, color="k", lw=0.8, ls=":")
    ax[1].set(title="arm length: tracked (dots), regression (dashed), scaled (lines; Fig 5.6)",
              xlabel="frame", ylabel="arm length [mm]")
    ax[1].legend(fontsize=7)
    b = result.plane["body"] - result.plane["body"][0]
    r = result.plane["reference"] - result.plane["reference"][0]
    ax[2].plot(b[:, 0] * 1e3, b[:, 1] * 1e3, color="red", label="body track")
    ax[2].plot(r[:, 0] * 1e3, r[:, 1] * 1e3, color="orange", label="reference track")
    if result.swim is not None:
        s = result.swim.position
        ax[2].plot(s[:, 0] * 1e3, s[:, 1] * 1e3, color="gold", lw=2,
                   label=f"swim track ({result.swim.vertical_speed * 1e3:.1f} mm/s up)")
    ax[2].set(title="swim track", xlabel="x [mm]", ylabel="y [mm]", aspect="equal")
    ax[2].legend(fontsize=7)
    fig.tight_layout()
    with atomic_path(path, suffix=Path(path).suffix or ".png") as tmp:
        fig.savefig(tmp, dpi=110, format=Path(path).suffix.lstrip(".") or "png")
    return Path(path)
