"""Swim track and observed swimming speed (thesis Sec 4.2, Fig 5.5; Sec 4.3.9, Tab 5.3).

* Absolute swim track: body track minus reference track (a fixed seabed feature), so that the
  camera's motion cancels; expressed relative to the first frame (Fig 5.5).
* Vertical speed by the Tab 5.3 method ("Tracked vertical swimming velocity"): the height of the
  calyx centre above its estimated projected position on the seabed on the first and last frame
  of a sequence, rectified (Sec 4.2.1); speed = (end height − start height) / duration. The
  seabed position is uncertain; the lowest and highest plausible positions give the minimum and
  maximum speed, whose arithmetic mean is the estimate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._typing import ArrayLike
from ..errors import InputError


@dataclass(frozen=True)
class SwimTrack:
    """Absolute swim track of the body.

    Attributes
    ----------
    time : ndarray (n_frames,)
        Time [s] from the first frame.
    position : ndarray (n_frames, 2)
        Body minus reference, relative to frame 0 [m] (x right, y up).
    velocity : ndarray (2,)
        Least-squares slope of the track [m s-1], (horizontal, vertical).
    """

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray

    @property
    def vertical_speed(self) -> float:
        """Vertical (upward) component of the track's velocity [m s-1]."""
        return float(self.velocity[1])

    @property
    def distance(self) -> float:
        """Path length [m] along the track."""
        return float(np.linalg.norm(np.diff(self.position, axis=0), axis=-1).sum())

    def as_dict(self) -> dict:
        """JSON-ready summary: speeds [mm s-1], path length and displacement [mm], duration [s]."""
        return {"vertical_speed_mm_s": self.vertical_speed * 1e3,
                "horizontal_speed_mm_s": float(self.velocity[0]) * 1e3,
                "path_length_mm": self.distance * 1e3,
                "displacement_mm": (self.position[-1] * 1e3).tolist(),
                "duration_s": float(self.time[-1])}


def swim_track(body: ArrayLike, reference: ArrayLike, fps: float, *,
               scale: ArrayLike | None = None) -> SwimTrack:
    """Absolute swim track: body track minus reference track (Fig 5.5).

    Parameters
    ----------
    body, reference : array_like (n_frames, 2)
        Rectified plane coordinates [m] (x right, y up) of the calyx centre and of a fixed
        seabed feature.
    fps : float
        Frame rate [frames s-1].
    scale : array_like (n_frames,), optional
        Per-frame scale factors (Eq 4.22) applied to the body-minus-reference vectors.
    """
    b = np.asarray(body, float)
    r = np.asarray(reference, float)
    if b.shape != r.shape or b.ndim != 2 or b.shape[1] != 2:
        raise InputError(f"body and reference tracks must both be (n_frames, 2), got {b.shape} "
                         f"and {r.shape}", variable="swim")
    rel = b - r
    if scale is not None:
        rel = rel * np.asarray(scale, float)[:, None]
    ok = np.all(np.isfinite(rel), axis=1)
    if ok.sum() < 2:
        raise InputError("the reference track has fewer than 2 usable frames",
                         variable="reference", fix="track a fixed seabed feature on every frame")
    t = np.arange(b.shape[0]) / float(fps)
    first = int(np.flatnonzero(ok)[0])
    pos = rel - rel[first]
    A = np.stack([t[ok], np.ones(ok.sum())], axis=1)
    coef, *_ = np.linalg.lstsq(A, pos[ok], rcond=None)
    return SwimTrack(time=t, position=pos, velocity=coef[0])


@dataclass(frozen=True)
class VerticalSpeed:
    """Observed vertical speed from start and end heights (Tab 5.3).

    Attributes
    ----------
    speed, minimum, maximum : float
        Estimate (mean of minimum and maximum), minimum and maximum [m s-1].
    start_height, end_height : ndarray
        Heights above the seabed estimates [m], one per seabed estimate.
    duration : float
        Time between first and last frame [s].
    """

    speed: float
    minimum: float
    maximum: float
    start_height: np.ndarray
    end_height: np.ndarray
    duration: float

    def as_dict(self) -> dict:
        """JSON-ready summary: speeds [mm s-1], heights [mm], duration [s]."""
        return {"vertical_speed_mm_s": self.speed * 1e3, "min_mm_s": self.minimum * 1e3,
                "max_mm_s": self.maximum * 1e3,
                "start_height_mm": (self.start_height * 1e3).tolist(),
                "end_height_mm": (self.end_height * 1e3).tolist(), "duration_s": self.duration}


def vertical_speed(body_start: ArrayLike, body_end: ArrayLike, seabed_start: ArrayLike,
                   seabed_end: ArrayLike, *, n_frames: int, fps: float) -> VerticalSpeed:
    """Vertical speed from heights above the seabed on the first and last frame (Tab 5.3).

    Parameters
    ----------
    body_start, body_end : array_like (2,)
        Calyx centre on the first and last frame, plane coordinates [m] (y up).
    seabed_start, seabed_end : array_like (k, 2) or (2,)
        One or more estimates of the seabed position below the body on those frames [m]
        (e.g. the lowest and highest plausible positions).
    n_frames : int
        Number of frames of the sequence (duration = (n_frames − 1) / fps).
    fps : float
        Frame rate [frames s-1].
    """
    if n_frames < 2:
        raise InputError("a sequence needs at least 2 frames", variable="n_frames")
    s0 = np.atleast_2d(np.asarray(seabed_start, float))
    s1 = np.atleast_2d(np.asarray(seabed_end, float))
    h0 = float(np.asarray(body_start, float)[1]) - s0[:, 1]
    h1 = float(np.asarray(body_end, float)[1]) - s1[:, 1]
    duration = (n_frames - 1) / float(fps)
    v = (h1[None, :] - h0[:, None]) / duration  # every start/end combination
    lo, hi = float(v.min()), float(v.max())
    return VerticalSpeed(speed=0.5 * (lo + hi), minimum=lo, maximum=hi, start_height=h0,
                         end_height=h1, duration=duration)
