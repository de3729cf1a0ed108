"""Stroke cycles: cutting, time normalisation, synchronisation and averaging (Sec 4.2.2).

Thesis Eq 4.30-4.35 with SPEC §3 ("Cycle averaging"):

1. arm length of each cycle = its mean spline length; the target length l̄ is the mean over
   organisms of the mean over each organism's cycles (Eq 4.30); every cycle's points are scaled
   to l̄ (Eq 4.31), each frame's spline to exactly l̄ (Eq 4.22-4.23 logic);
2. the splines are sliced into the brachials of an arm of length l̄ (Eq 5.1) and the segment
   angles φ computed (Eq 4.28 with atan2);
3. mean period T̄ = mean of the cycle periods (Eq 4.32 without its stray Σ); the averaged cycle
   has n = round(T̄ fps) frames (Eq 4.33-4.34);
4. each cycle's angles are resampled by linear interpolation in time (Eq 4.34), circularly,
   starting at its own power-stroke start (fractional frame), which synchronises the cycles;
5. angles are averaged segment by segment and frame by frame (Eq 4.35), the per-cycle spread
   (s.d.) is kept, positions are rebuilt from the mean angles and all derivatives recomputed.

Power-stroke start (``start="angle"``, default): the frame where the arm points furthest
forward, the maximum of the arm's mean segment angle φ̄(t) (x outward, y in the swimming
direction: the power stroke sweeps the arm from forward to backward), refined to a fraction of
a frame by a parabola through the peak. ``start="thrust"`` uses the thesis's phase definition
(Sec 5.2, Fig 5.9): the first frame, after one that is not, on which more than 40 % of the
segments move backward faster than the swimming speed ``swim_speed`` (and faster than 0.6 of
their lateral speed).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError
from ..kinematics import (
    ArmKinematics,
    TrackedArm,
    fit_arm_splines,
    kinematics_from_angles,
    segment_angles,
    slice_arm,
)
from ..kinematics.derivatives import wrap_angle
from ..kinematics.points import SampledCycle

if TYPE_CHECKING:
    from ..morphology import Species

#: Share of thrusting segments that marks the power stroke (Sec 5.2).
POWER_FRACTION = 0.4


@dataclass(frozen=True)
class Cycle(SampledCycle):
    """One stroke cycle of one arm (body-frame points, base at the origin).

    Attributes
    ----------
    xy : ndarray (n_frames, n_points, 2)
        Points [m], NaN-padded.
    fps : float
        Frame rate [frames s-1].
    arm : str
    group : str
        Organism (sample) the cycle belongs to, for the two-level mean of Eq 4.30.
    label : str
        Name used in reports.
    """

    xy: np.ndarray
    fps: float
    arm: str = ""
    group: str = ""
    label: str = ""


def mean_angle(phi: ArrayLike) -> FloatArray:
    """Mean segment angle of the arm per frame [rad] (its overall direction)."""
    return np.asarray(phi, float).mean(axis=1)


def _parabolic_peak(y: FloatArray, k: int) -> float:
    n = y.size
    a, b, c = y[(k - 1) % n], y[k], y[(k + 1) % n]
    den = a - 2 * b + c
    return float(k + (0.5 * (a - c) / den if den < 0 else 0.0))


def power_stroke_start(phi: ArrayLike, *, start: str = "angle", fps: float | None = None,
                       lengths: ArrayLike | None = None, swim_speed: float = 0.0) -> float:
    """Fractional frame index at which the power stroke starts (see module docstring).

    Parameters
    ----------
    phi : array_like (n_frames, n_seg)
        Segment angles of one cycle [rad] (circular in time).
    start : {"angle", "thrust"}
    fps, lengths, swim_speed
        Needed for ``"thrust"``: frame rate [s-1], segment lengths [m], swimming speed [m s-1].
    """
    phi = np.asarray(phi, float)
    if start == "angle":
        m = mean_angle(phi)
        return _parabolic_peak(m, int(np.argmax(m))) % phi.shape[0]
    if start == "thrust":
        if fps is None or lengths is None:
            raise InputError("start='thrust' needs fps and segment lengths", variable="start")
        kin = kinematics_from_angles(phi, lengths, 1.0 / fps)
        back = -kin.velocity[..., 1] - swim_speed
        thrust = (back > 0) & (back > 0.6 * np.abs(kin.velocity[..., 0]))
        frac = thrust.mean(axis=1)
        on = frac > POWER_FRACTION
        rise = np.flatnonzero(on & ~np.roll(on, 1))
        if not rise.size:
            raise InputError("no frame where more than 40 % of the segments thrust",
                             variable="start", fix="use start='angle' or a lower swim speed")
        k = int(rise[0])
        f0, f1 = frac[k - 1], frac[k]
        return float((k - 1 + (POWER_FRACTION - f0) / (f1 - f0)) % phi.shape[0])
    raise InputError(f"unknown power-stroke criterion {start!r}", variable="start",
                     fix="use 'angle' or 'thrust'")


def cut_cycles(phi: ArrayLike, *, min_frames: int = 10, prominence: float = 0.25
               ) -> list[tuple[int, int]]:
    """Cut a multi-cycle sequence at the power-stroke starts (maxima of the mean angle).

    Parameters
    ----------
    phi : array_like (n_frames, n_seg)
        Segment angles over the whole sequence [rad] (not circular).
    min_frames : int
        Shortest plausible cycle [frames].
    prominence : float
        Minimum peak prominence as a fraction of the mean angle's range.

    Returns
    -------
    list of (start, stop)
        Frame slices ``[start, stop)`` of the complete cycles.
    """
    from scipy.signal import find_peaks

    m = mean_angle(phi)
    rng = float(np.ptp(m)) or 1.0
    peaks, _ = find_peaks(m, distance=max(int(min_frames), 1), prominence=prominence * rng)
    return [(int(a), int(b)) for a, b in zip(peaks[:-1], peaks[1:], strict=True)]


def resample_cycle(phi: ArrayLike, n_out: int, start: float = 0.0) -> FloatArray:
    """Linear, circular resampling of a cycle's angles to *n_out* frames (Eq 4.33-4.34).

    Output frame k samples the input at the fractional frame ``start + k n_in / n_out``.

    Parameters
    ----------
    phi : array_like (n_in, n_seg)
        Angles [rad] of one cycle.
    n_out : int
        Frames of the resampled cycle.
    start : float
        Fractional input frame where the output starts (the power-stroke start).
    """
    phi = np.asarray(phi, float)
    n_in = phi.shape[0]
    # close the cycle: the frame after the last is the first, on the last frame's branch
    closing = phi[-1] + wrap_angle(phi[0] - phi[-1])
    shift = closing - phi[0]
    pos = (start + np.arange(n_out) * n_in / n_out) % n_in
    j = np.floor(pos).astype(int)
    w = (pos - j)[:, None]
    j1 = j + 1
    ext = np.concatenate([phi, phi[:1] + shift[None]], axis=0)
    out = ext[j] * (1 - w) + ext[j1] * w
    # samples that wrapped past the end belong one cycle later: keep them on a continuous branch
    wrapped = (start + np.arange(n_out) * n_in / n_out) >= n_in
    return out + wrapped[:, None] * shift[None]


@dataclass
class CycleAverage:
    """Averaged kinematic model and the per-cycle spread.

    Attributes
    ----------
    kinematics : ArmKinematics
        Averaged model (positions rebuilt from the mean angles, derivatives recomputed).
    angles : ndarray (n_frames, n_seg)
        Mean angles φ̄ [rad] (Eq 4.35).
    angle_sd : ndarray (n_frames, n_seg)
        Standard deviation over cycles [rad].
    resampled : ndarray (n_cycles, n_frames, n_seg)
        Every cycle after time normalisation and synchronisation [rad].
    cycles : list of ArmKinematics
        Each cycle's own kinematics at its own period (the "virtual models").
    lengths : ndarray (n_seg,)
        Brachial lengths [m].
    arm_length : float
        Target arm length l̄ [m] (Eq 4.30).
    periods : ndarray (n_cycles,)
    starts : ndarray (n_cycles,)
        Power-stroke start of each cycle [fractional frame].
    labels : list of str
    fps : float
    """

    kinematics: ArmKinematics
    angles: np.ndarray
    angle_sd: np.ndarray
    resampled: np.ndarray
    cycles: list
    lengths: np.ndarray
    arm_length: float
    periods: np.ndarray
    starts: np.ndarray
    labels: list = field(default_factory=list)
    fps: float = 15.0

    @property
    def mean_period(self) -> float:
        """Mean of the cycle periods [s] (Eq 4.32)."""
        return float(self.periods.mean())

    def spread(self) -> dict:
        """Per-cycle deviation from the mean and summary spread (JSON-ready)."""
        dev = np.sqrt(np.mean((self.resampled - self.angles[None]) ** 2, axis=(1, 2)))
        return {
            "n_cycles": int(self.periods.size),
            "mean_period_s": self.mean_period,
            "period_sd_s": float(self.periods.std(ddof=1)) if self.periods.size > 1 else 0.0,
            "frames": int(self.angles.shape[0]),
            "arm_length_mm": self.arm_length * 1e3,
            "mean_angle_sd_deg": float(np.degrees(self.angle_sd.mean())),
            "max_angle_sd_deg": float(np.degrees(self.angle_sd.max())),
            "per_cycle": [{"label": lab, "period_s": float(T), "start_frame": float(s),
                           "rms_from_mean_deg": float(np.degrees(d))}
                          for lab, T, s, d in zip(self.labels, self.periods, self.starts, dev,
                                                  strict=True)],
        }

    def to_tracked_arm(self, arm: str = "mean") -> TrackedArm:
        """The averaged model as tracked points (its slicing points) for the points file."""
        S = self.kinematics.slicing_points
        return TrackedArm(arm=arm, frames=np.arange(S.shape[0]), xy=S, fps=self.fps)


def cycle_arm_length(cycle: Cycle, *, smoothing: float = 1e-4) -> float:
    """Mean spline length [m] of a cycle's arm."""
    return float(fit_arm_splines(cycle.xy, smoothing=smoothing).length.mean())


def target_length(cycles: Sequence[Cycle], lengths: ArrayLike | None = None) -> float:
    """Mean arm length l̄ [m] (Eq 4.30): mean over groups of the mean within each group."""
    ln = np.asarray(lengths if lengths is not None else [cycle_arm_length(c) for c in cycles])
    groups = np.array([c.group for c in cycles])
    means = [ln[groups == g].mean() for g in dict.fromkeys(groups)]
    return float(np.mean(means))


def cycle_angles(cycle: Cycle, brachial_lengths: ArrayLike, arm_length: float, *,
                 smoothing: float = 1e-4) -> FloatArray:
    """Segment angles of a cycle scaled to *arm_length* (Eq 4.31) and sliced into brachials."""
    splines = fit_arm_splines(cycle.xy, smoothing=smoothing)
    splines = splines.scaled(np.full(splines.n_frames, float(arm_length)))
    return segment_angles(slice_arm(splines, brachial_lengths))


def brachials_for(arm_length: float, species: Species | None = None) -> FloatArray:
    """Brachial lengths [m] of an arm of *arm_length* (Eq 5.1, SPEC §2)."""
    from ..morphology import brachial_dimensions, load_species

    sp = species if species is not None else load_species()
    return brachial_dimensions(sp, arm_length)[0]


def average_angles(angle_sets: Sequence[FloatArray], fps_list: Sequence[float], *,
                   fps: float | None = None, start: str = "angle",
                   lengths: ArrayLike | None = None, swim_speed: float = 0.0
                   ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Time-normalise, synchronise and average cycles given as segment angles (Eq 4.32-4.35).

    Parameters
    ----------
    angle_sets : sequence of ndarray (n_i, n_seg)
        Each cycle's angles [rad].
    fps_list : sequence of float
        Each cycle's frame rate [s-1].
    fps : float, optional
        Frame rate of the averaged cycle (default the first cycle's).

    Returns
    -------
    mean, sd, resampled, periods, starts
    """
    if not angle_sets:
        raise InputError("no cycles to average", variable="cycles")
    nseg = {a.shape[1] for a in angle_sets}
    if len(nseg) != 1:
        raise InputError(f"cycles have different segment counts {sorted(nseg)}",
                         variable="cycles", fix="scale every cycle to the same arm length")
    fps_out = float(fps or fps_list[0])
    periods = np.array([a.shape[0] / f for a, f in zip(angle_sets, fps_list, strict=True)])
    n_out = int(round(periods.mean() * fps_out))
    starts = np.array([power_stroke_start(a, start=start, fps=f, lengths=lengths,
                                          swim_speed=swim_speed)
                       for a, f in zip(angle_sets, fps_list, strict=True)])
    res = np.stack([resample_cycle(a, n_out, s)
                    for a, s in zip(angle_sets, starts, strict=True)])
    # put every cycle on the first cycle's 2*pi branch
    res = res - 2 * np.pi * np.round((res.mean(axis=(1, 2)) - res[0].mean()) / (2 * np.pi)
                                     )[:, None, None]
    return res.mean(axis=0), res.std(axis=0), res, periods, starts


def average_cycles(cycles: Iterable[Cycle], *, fps: float | None = None,
                   brachial_lengths: ArrayLike | None = None,
                   arm_length: float | None = None, start: str = "angle",
                   swim_speed: float = 0.0, smooth_passes: int = 2,
                   smoothing: float = 1e-4) -> CycleAverage:
    """Average stroke cycles into one kinematic model (Sec 4.2.2; see module docstring).

    Parameters
    ----------
    cycles : sequence of Cycle
    fps : float, optional
        Frame rate of the averaged model (default the first cycle's; Eq 4.33 uses 15).
    brachial_lengths : array_like, optional
        Segment lengths [m]; default Eq 5.1 brachials of the mean arm length.
    arm_length : float, optional
        Target arm length [m]; default Eq 4.30.
    start : {"angle", "thrust"}
        Power-stroke criterion.
    swim_speed : float
        Swimming speed [m s-1] for ``start="thrust"``.
    """
    cycles = list(cycles)
    if not cycles:
        raise InputError("no cycles to average", variable="cycles")
    l_bar = float(arm_length) if arm_length is not None else target_length(cycles)
    lengths = (np.asarray(brachial_lengths, float) if brachial_lengths is not None
               else brachials_for(l_bar))
    angles = [cycle_angles(c, lengths, l_bar, smoothing=smoothing) for c in cycles]
    fps_list = [c.fps for c in cycles]
    mean, sd, res, periods, starts = average_angles(angles, fps_list, fps=fps, start=start,
                                                    lengths=lengths, swim_speed=swim_speed)
    fps_out = float(fps or fps_list[0])
    kin = kinematics_from_angles(mean, lengths, 1.0 / fps_out, smooth_passes=smooth_passes)
    per_cycle = [kinematics_from_angles(a, lengths, 1.0 / f, smooth_passes=smooth_passes)
                 for a, f in zip(angles, fps_list, strict=True)]
    labels = [c.label or f"{c.group}:{c.arm}" for c in cycles]
    return CycleAverage(kinematics=kin, angles=mean, angle_sd=sd, resampled=res,
                        cycles=per_cycle, lengths=lengths, arm_length=l_bar, periods=periods,
                        starts=starts, labels=labels, fps=fps_out)


def cycles_from_arm(arm: TrackedArm, *, group: str = "", cut: bool = True,
                    min_frames: int = 10, smoothing: float = 1e-4) -> list[Cycle]:
    """Split a tracked arm into stroke cycles at the power-stroke starts.

    With ``cut=False`` (or when fewer than two power-stroke starts are found) the whole arm is
    one cycle.
    """
    if not cut:
        return [Cycle(arm.xy, arm.fps, arm.arm, group, f"{group}:{arm.arm}")]
    splines = fit_arm_splines(arm.xy, smoothing=smoothing)
    ln = float(splines.length.min())
    # coarse angles of equal segments are enough to find the strokes
    phi = segment_angles(slice_arm(splines, np.full(10, ln / 10 * (1 - 1e-9))))
    spans = cut_cycles(phi, min_frames=min_frames)
    if not spans:
        return [Cycle(arm.xy, arm.fps, arm.arm, group, f"{group}:{arm.arm}")]
    return [Cycle(arm.xy[a:b], arm.fps, arm.arm, group, f"{group}:{arm.arm}#{k + 1}")
            for k, (a, b) in enumerate(spans) if b - a >= 8]
