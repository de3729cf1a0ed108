"""Synthetic footage: a known 3-D crinoid pose filmed by a pinhole camera.

Used by the tests and the benchmark, and useful to check one's own camera settings: the
points it makes go through :func:`featherstar.tracking.pipeline.process_points` like tracked
points, and the truth is known.

World frame as in :mod:`.camera` (X right, Y forward, Z up; here anchored at the camera position
of frame 0). The organism swims in the vertical plane Y = ``distance``; arms listed in
``oblique`` are turned about the oral-aboral axis by ``oblique_deg`` out of that plane (Fig 4.8).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._typing import ArrayLike, FloatArray
from .camera import Camera, project, rotation_matrix
from .deeplabcut import ImagePoints

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True)
class SyntheticFootage:
    """Image points and the truth behind them.

    Attributes
    ----------
    points : ImagePoints
        Pixel coordinates of body, reference, laser dots and arm points (labels ``A_0`` ...).
    truth : dict of str -> ndarray (n_frames, n_points, 2)
        Body-frame arm points [m] relative to each arm base (x outward, y oral-aboral).
    body_world : ndarray (n_frames, 3)
        Calyx centre [m] in the world frame.
    camera_position : ndarray (n_frames, 3)
    fps : float
    image_orientation_deg : float
        Orientation χ [deg] of the oral-aboral axis as it appears in the image (frame 0),
        counter-clockwise from the image's up direction: what a user would measure.
    """

    points: ImagePoints
    truth: dict
    body_world: np.ndarray
    camera_position: np.ndarray
    fps: float
    image_orientation_deg: float = 0.0


def arm_shape(n_frames: int, n_points: int, *, length: float = 0.14, phase: float = 0.0,
              amplitude: float = 0.8, curl: float = 0.6) -> FloatArray:
    """Body-frame points of one right arm beating over *n_frames* (one cycle) [m].

    The tangent angle along the arm is θ(s, t) = θ_m + curl s/L + A cos(2π t/n − 2 s/L + phase)
    with θ_m = 0 (outward); returns shape (n_frames, n_points, 2), base at the origin.
    """
    t = np.arange(n_frames)[:, None] / n_frames
    s = np.linspace(0.0, 1.0, n_points)[None, :]
    theta = curl * s + amplitude * np.cos(2 * np.pi * t - 2.0 * s + phase)
    ds = length / (n_points - 1)
    step = np.stack([np.cos(theta), np.sin(theta)], axis=-1) * ds
    step[:, 0] = 0.0
    return np.cumsum(step, axis=1)


def make_footage(camera: Camera, *, n_frames: int = 30, n_points: int = 20,
                 arms: Sequence[str] = ("A", "B"), oblique: Sequence[str] = (),
                 oblique_deg: float = 30.0,
                 distance: float = 1.0, body_height: float = -0.9, heading_deg: float = 10.0,
                 vertical_speed: float = 0.0,
                 camera_motion: Callable[[FloatArray], ArrayLike] | None = None,
                 reference: tuple[float, float] = (0.0, -1.6),
                 fps: float = 15.0, arm_length: float = 0.14, base_radius: float = 0.006,
                 noise_px: float = 0.0, seed: int = 0) -> SyntheticFootage:
    """Project a beating crinoid through *camera* (pitch/roll from the camera).

    Parameters
    ----------
    camera : Camera
    n_frames, n_points : int
        Frames and points per arm.
    arms : sequence of str
        In-plane arms; even positions are right arms, odd positions left arms.
    oblique : sequence of str
        Arms turned by *oblique_deg* out of the plane (alternately towards / away from the
        camera, right and left).
    distance : float
        Horizontal distance of the organism plane [m].
    body_height : float
        Calyx height relative to the camera at frame 0 [m].
    heading_deg : float
        Heading φ [deg] (ccw from vertical) of the oral-aboral axis.
    vertical_speed : float
        Upward speed of the body [m s-1].
    camera_motion : callable, optional
        t [s] -> camera displacement (n, 3) [m] in the world frame; default still.
    reference : (float, float)
        X, Z [m] of a fixed seabed feature in the organism plane.
    noise_px : float
        Standard deviation of Gaussian pixel noise.
    """
    rng = np.random.default_rng(seed)
    t = np.arange(n_frames) / fps
    cam_pos = np.zeros((n_frames, 3)) if camera_motion is None else np.asarray(
        camera_motion(t), float)
    phi = np.radians(heading_deg)
    lat = np.array([np.cos(phi), 0.0, np.sin(phi)])
    ax = np.array([-np.sin(phi), 0.0, np.cos(phi)])
    depth = np.array([0.0, 1.0, 0.0])
    body = np.stack([np.zeros(n_frames), np.full(n_frames, distance),
                     body_height + vertical_speed * t], axis=1)
    labels, world, truth = ["body", "reference"], [body, np.tile(
        [reference[0], distance, reference[1]], (n_frames, 1))], {}
    all_arms = [(a, False) for a in arms] + [(a, True) for a in oblique]
    for k, (name, obl) in enumerate(all_arms):
        side = 1.0 if k % 2 == 0 else -1.0
        shape = arm_shape(n_frames, n_points, length=arm_length, phase=0.3 * k)
        truth[name] = shape
        x = shape[..., 0] + base_radius
        y = shape[..., 1]
        turn = np.radians(oblique_deg) * (1 if (k // 2) % 2 == 0 else -1) if obl else 0.0
        P = (body[:, None, :] + side * (x * np.cos(turn))[..., None] * lat
             + y[..., None] * ax + (x * np.sin(turn))[..., None] * depth)
        world.append(P)
        labels += [f"{name}_{i}" for i in range(n_points)]
    # laser dots: two lasers parallel to the optical axis, +-sep/2 along camera right
    pitch, roll = camera.attitude(n_frames)
    R = rotation_matrix(pitch, roll)
    fwd, right = R[..., 2], R[..., 0]
    dots = []
    for sgn in (-0.5, 0.5):
        o = cam_pos + sgn * camera.laser_separation_m * right
        s = (distance - o[:, 1]) / fwd[:, 1]
        dots.append(o + s[:, None] * fwd)
    world += [dots[0], dots[1], body - 0.01 * ax]
    labels += ["laser1", "laser2", "aboral"]
    W = np.concatenate([w if w.ndim == 3 else w[:, None] for w in world], axis=1)
    px = project(camera, W - cam_pos[:, None, :], pitch=pitch, roll=roll)
    if noise_px:
        px = px + rng.normal(0.0, noise_px, px.shape)
    d = px[0, 0] - px[0, -1]  # aboral point -> body, image pixels (y down)
    chi = float(np.degrees(np.arctan2(-d[0], -d[1])))
    pts = ImagePoints(frames=np.arange(n_frames), labels=labels, xy=px,
                      likelihood=np.ones(px.shape[:2]), source="synthetic")
    return SyntheticFootage(points=pts, truth=truth, body_world=body, camera_position=cam_pos,
                            fps=fps, image_orientation_deg=chi)


def to_deeplabcut_frame(points: ImagePoints, scorer: str = "DLC_synthetic") -> pd.DataFrame:
    """The points as a DeepLabCut DataFrame (column levels scorer, bodyparts, coords)."""
    import pandas as pd

    cols = pd.MultiIndex.from_product([[scorer], points.labels, ["x", "y", "likelihood"]],
                                      names=["scorer", "bodyparts", "coords"])
    data = np.concatenate([points.xy, points.likelihood[..., None]], axis=-1)
    return pd.DataFrame(data.reshape(points.frames.size, -1), index=points.frames, columns=cols)
