"""Camera geometry: from pixel coordinates to metres on the plane of the organism.

Thesis Sec 4.2.1, "Rectification of lens geometry and camera pitch" (Eq 4.8-4.16) and "Image
scaling" (Eq 4.21). Two methods are offered:

``thesis``
    The thesis's method, literally. Pixels are turned into absolute angles linearly (γ = β/res per
    pixel, Eq 4.10-4.11; the vertical angle is measured from the horizon, α_v being the camera
    pitch), each axis is rectified separately onto the reference plane through the laser midpoint
    (``ldrf = cos Ψ tan Φ / Φ``, Eq 4.13-4.16) and rectified pixels are converted to metres with
    the laser scale ``f_scl = 0.04 m / n px`` (Eq 4.21), n the laser-dot distance in rectified
    pixels on the reference frame.
``exact``
    An exact pinhole back-projection: each pixel's ray (focal lengths from the field of view,
    camera pitch and roll) is intersected with the vertical plane through the laser midpoint
    whose normal is the camera's horizontal viewing direction. The plane's distance comes from
    the laser dots: the lasers are parallel to the optical axis, ``separation_m`` apart, and both
    dots are taken to lie at the same depth.

Conventions
-----------
* Pixels: ``u`` to the right from the left image edge, ``v`` down from the top edge (DeepLabCut
  and image-file convention); the image centre is ``(res_h/2, res_v/2)``.
* World frame, levelled and anchored at the camera: X horizontal to the right, Y horizontal
  forward (the viewing direction projected on the horizontal), Z up. Plane coordinates returned
  by both methods: x = X (right), y = Z (true vertical, up), in metres.
* Pitch α_v [deg]: elevation of the optical axis, negative looking down (Tab 4.2: −40° to −47°).
  Eq 4.9 reads ``y_off = α_v/γ_v − res_v/2``: with y counted upward from the bottom image row,
  ``Φ_v = y_abs γ_v`` is then the elevation of the pixel above the horizon.
* Roll ψ [deg]: positive when the camera is turned counter-clockwise about its optical axis as
  seen from behind it; the scene then appears turned clockwise by ψ in the image, so that an
  axis at heading φ (counter-clockwise from the true vertical) is seen at χ = φ − ψ (Eq 4.17).
  The thesis method ignores roll in Eq 4.8-4.16; here both methods first level the image by ψ
  (about the image centre, in angle space for the thesis method), so that the plane
  coordinates of both are world-aligned.

Camera TOML (section ``[camera]`` of the tracking configuration, see :mod:`.pipeline`)::

    [camera]
    resolution = [1280, 720]   # res_h, res_v [px]
    fov_deg = [45.0, 29.0]     # beta_h, beta_v [deg]
    pitch_deg = -44.0          # alpha_v [deg], or per frame from a ROV log:
    roll_deg = 1.0             # psi [deg]
    # log = "rov_log.csv"      # columns frame (or time_s), pitch_deg, roll_deg

References
----------
Hartley, R. & Zisserman, A. (2004). Multiple View Geometry in Computer Vision, 2nd ed., ch. 6.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._typing import ArrayLike, FloatArray, PathLike, Rectification
from ..errors import InputError

#: Thesis camera (Kongsberg OE14-502, converted to 1280 x 720; Sec 4.2.1).
THESIS_RESOLUTION = (1280, 720)
THESIS_FOV_DEG = (45.0, 29.0)
#: Laser spacing [m] (Eq 4.21).
LASER_SEPARATION = 0.04


@dataclass(frozen=True)
class Camera:
    """Camera intrinsics and attitude.

    Attributes
    ----------
    resolution : (int, int)
        res_h, res_v [px].
    fov_deg : (float, float)
        Horizontal and vertical field of view β_h, β_v [deg].
    pitch_deg : float or ndarray (n_frames,)
        Camera pitch α_v [deg], negative looking down.
    roll_deg : float or ndarray (n_frames,)
        Camera roll ψ [deg].
    laser_separation_m : float
        Distance of the parallel lasers [m] (0.04 in the thesis).
    """

    resolution: tuple[int, int] = THESIS_RESOLUTION
    fov_deg: tuple[float, float] = THESIS_FOV_DEG
    pitch_deg: float | np.ndarray = 0.0
    roll_deg: float | np.ndarray = 0.0
    laser_separation_m: float = LASER_SEPARATION

    @property
    def centre(self) -> FloatArray:
        """Image centre (res_h/2, res_v/2) [px]."""
        return 0.5 * np.asarray(self.resolution, dtype=float)

    @property
    def gamma(self) -> FloatArray:
        """Angle per pixel γ_h, γ_v [rad px-1] (Eq 4.10)."""
        return np.radians(np.asarray(self.fov_deg, dtype=float)) / np.asarray(self.resolution)

    @property
    def focal(self) -> FloatArray:
        """Pinhole focal lengths f_x, f_y [px] that give the field of view."""
        half = np.radians(np.asarray(self.fov_deg, dtype=float)) / 2.0
        return self.centre / np.tan(half)

    def attitude(self, n_frames: int) -> tuple[FloatArray, FloatArray]:
        """Pitch and roll [rad] broadcast to (n_frames,)."""
        p = np.broadcast_to(np.radians(np.asarray(self.pitch_deg, dtype=float)), (n_frames,))
        r = np.broadcast_to(np.radians(np.asarray(self.roll_deg, dtype=float)), (n_frames,))
        return p, r


def camera_from_dict(table: dict, *, source: PathLike | None = None,
                     frames: ArrayLike | None = None, fps: float | None = None) -> Camera:
    """Build a :class:`Camera` from the ``[camera]`` TOML table.

    Parameters
    ----------
    table : dict
        Keys ``resolution``, ``fov_deg``, ``pitch_deg``, ``roll_deg`` or ``log`` (see module
        docstring); ``laser_separation_m`` may come from ``[laser] separation_m``.
    source : path, optional
        Configuration file (for messages and relative log paths).
    frames : ndarray, optional
        Frame numbers onto which a ROV log is interpolated.
    fps : float, optional
        Frame rate, used when the log is indexed by ``time_s``.
    """
    res = tuple(int(v) for v in table.get("resolution", THESIS_RESOLUTION))
    fov = tuple(float(v) for v in table.get("fov_deg", THESIS_FOV_DEG))
    if len(res) != 2 or min(res) <= 0:
        raise InputError(f"resolution must be two positive integers, got {res}", source=source,
                         variable="camera.resolution")
    if len(fov) != 2 or not all(0 < f < 180 for f in fov):
        raise InputError(f"fov_deg must be two angles in (0, 180), got {fov}", source=source,
                         variable="camera.fov_deg")
    pitch = table.get("pitch_deg", 0.0)
    roll = table.get("roll_deg", 0.0)
    if "log" in table:
        pitch, roll = read_rov_log(Path(source).parent / table["log"] if source else table["log"],
                                   frames=frames, fps=fps)
    pitch = np.asarray(pitch, dtype=float)
    roll = np.asarray(roll, dtype=float)
    if not (np.all(np.isfinite(pitch)) and np.all(np.abs(pitch) < 90)):
        raise InputError("pitch must be finite and within (-90, 90) degrees", source=source,
                         variable="camera.pitch_deg")
    if not np.all(np.isfinite(roll)):
        raise InputError("roll must be finite", source=source, variable="camera.roll_deg")
    sep = float(table.get("laser_separation_m", LASER_SEPARATION))
    return Camera(resolution=res, fov_deg=fov, pitch_deg=pitch if pitch.ndim else float(pitch),
                  roll_deg=roll if roll.ndim else float(roll), laser_separation_m=sep)


def read_rov_log(path: PathLike, *, frames: ArrayLike | None = None, fps: float | None = None
                 ) -> tuple[FloatArray, FloatArray]:
    """Camera pitch and roll [deg] per frame from a ROV log CSV.

    The log has columns ``frame`` or ``time_s`` and ``pitch_deg``, ``roll_deg``; values are
    linearly interpolated onto *frames* (or onto ``frames / fps`` seconds).
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise InputError("ROV log not found", source=path, variable="camera.log")
    df = pd.read_csv(path, comment="#")
    miss = [c for c in ("pitch_deg", "roll_deg") if c not in df.columns]
    if miss or not ({"frame", "time_s"} & set(df.columns)):
        raise InputError(f"ROV log needs columns frame or time_s, pitch_deg, roll_deg; found "
                         f"{', '.join(df.columns)}", source=path, variable="camera.log")
    if frames is None:
        return df["pitch_deg"].to_numpy(float), df["roll_deg"].to_numpy(float)
    if "frame" in df.columns:
        t_log, t = df["frame"].to_numpy(float), np.asarray(frames, float)
    else:
        if fps is None:
            raise InputError("a time_s log needs the frame rate", source=path, variable="fps")
        t_log, t = df["time_s"].to_numpy(float), np.asarray(frames, float) / fps
    order = np.argsort(t_log)
    return (np.interp(t, t_log[order], df["pitch_deg"].to_numpy(float)[order]),
            np.interp(t, t_log[order], df["roll_deg"].to_numpy(float)[order]))


# --------------------------------------------------------------------------- exact pinhole
def rotation_matrix(pitch: ArrayLike, roll: ArrayLike) -> FloatArray:
    """World-from-camera rotation, shape (..., 3, 3); columns: camera right, down, forward.

    Parameters
    ----------
    pitch, roll : array_like [rad]
        Camera pitch (elevation of the optical axis) and roll (see module conventions).
    """
    p, r = np.broadcast_arrays(np.asarray(pitch, float), np.asarray(roll, float))
    cp, sp, cr, sr = np.cos(p), np.sin(p), np.cos(r), np.sin(r)
    z = np.zeros_like(p)
    o = np.ones_like(p)
    fwd = np.stack([z, cp, sp], axis=-1)
    right0 = np.stack([o, z, z], axis=-1)
    down0 = np.stack([z, sp, -cp], axis=-1)
    right = cr[..., None] * right0 - sr[..., None] * down0
    down = cr[..., None] * down0 + sr[..., None] * right0
    return np.stack([right, down, fwd], axis=-1)


def _normalised(camera: Camera, pixels: ArrayLike) -> FloatArray:
    px = np.asarray(pixels, dtype=float)
    q = (px - camera.centre) / camera.focal
    return np.concatenate([q, np.ones(q.shape[:-1] + (1,))], axis=-1)


def project(camera: Camera, points: ArrayLike, *,
            pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Pinhole projection of world points [m] (camera-anchored frame) to pixels.

    Parameters
    ----------
    camera : Camera
    points : array_like (n_frames, n_points, 3)
        World coordinates X (right), Y (forward), Z (up) [m].
    pitch, roll : array_like (n_frames,), optional
        Attitude [rad]; default the camera's.

    Returns
    -------
    ndarray (n_frames, n_points, 2)
        Pixel coordinates (u right, v down).
    """
    P = np.asarray(points, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(P.shape[0])
    R = rotation_matrix(pitch, roll)
    c = np.einsum("fji,fpj->fpi", R, P)  # camera coordinates: R^T P
    return camera.centre + camera.focal * c[..., :2] / c[..., 2:3]


def laser_depth(camera: Camera, lasers: ArrayLike) -> FloatArray:
    """Depth [m] along the optical axis of the two laser dots (assumed at the same depth).

    Parameters
    ----------
    lasers : array_like (n_frames, 2, 2)
        Pixel coordinates of laser dot 1 and 2.
    """
    q = _normalised(camera, lasers)
    sep = np.linalg.norm(q[:, 0, :2] - q[:, 1, :2], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return camera.laser_separation_m / sep


def plane_distance(camera: Camera, lasers: ArrayLike, *,
                   pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Horizontal distance D [m] from the camera to the vertical plane through the laser midpoint.

    Parameters
    ----------
    lasers : array_like (n_frames, 2, 2)
        Laser dot pixels; NaN rows give NaN.
    """
    lasers = np.asarray(lasers, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(lasers.shape[0])
    depth = laser_depth(camera, lasers)
    mid_c = depth[:, None] * _normalised(camera, lasers.mean(axis=1))
    R = rotation_matrix(pitch, roll)
    return np.einsum("fij,fj->fi", R, mid_c)[:, 1]


def back_project(camera: Camera, pixels: ArrayLike, distance: ArrayLike, *,
                 pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Exact back-projection of pixels onto the vertical plane Y = D (world frame).

    Parameters
    ----------
    pixels : array_like (n_frames, n_points, 2)
    distance : array_like (n_frames,)
        Plane distance D [m] (:func:`plane_distance`).
    pitch, roll : array_like (n_frames,), optional [rad]

    Returns
    -------
    ndarray (n_frames, n_points, 2)
        Plane coordinates x (right), y (up) [m]; NaN for rays that do not reach the plane.
    """
    px = np.asarray(pixels, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(px.shape[0])
    R = rotation_matrix(pitch, roll)
    ray = np.einsum("fij,fpj->fpi", R, _normalised(camera, px))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.asarray(distance, float)[:, None] / ray[..., 1]
    t = np.where(t > 0, t, np.nan)
    return np.stack([ray[..., 0] * t, ray[..., 2] * t], axis=-1)


# --------------------------------------------------------------------------- thesis method
def thesis_angles(camera: Camera, pixels: ArrayLike, *,
                  pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Absolute angles Φ_h, Φ_v [rad] of pixels (Eq 4.8-4.11), levelled by the roll.

    Φ_h is measured from the image centre column, Φ_v from the horizon (Eq 4.9 with α_v the
    pitch); pixel offsets are converted linearly with γ = β/res (Eq 4.10).

    Returns
    -------
    ndarray (..., 2)
        (Φ_h, Φ_v) per point.
    """
    px = np.asarray(pixels, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(px.shape[0])
    g = camera.gamma
    th = (px[..., 0] - camera.centre[0]) * g[0]
    tv = (camera.centre[1] - px[..., 1]) * g[1]  # upward, from the image centre row
    r = np.asarray(roll, float).reshape((-1,) + (1,) * (px.ndim - 2))
    p = np.asarray(pitch, float).reshape(r.shape)
    ch, cv = np.cos(r) * th - np.sin(r) * tv, np.sin(r) * th + np.cos(r) * tv
    return np.stack([ch, cv + p], axis=-1)


def thesis_rectify(camera: Camera, pixels: ArrayLike, laser_mid: ArrayLike, *,
                   pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Rectified absolute pixel coordinates (Eq 4.12-4.16).

    Parameters
    ----------
    pixels : array_like (n_frames, n_points, 2)
    laser_mid : array_like (n_frames, 2)
        Laser midpoint pixel (x̄_scl, ȳ_scl) per frame (Eq 4.12).

    Returns
    -------
    ndarray (n_frames, n_points, 2)
        (x_abs ldrf_h, y_abs ldrf_v) in horizontal resp. vertical pixels (Eq 4.16).
    """
    px = np.asarray(pixels, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(px.shape[0])
    phi = thesis_angles(camera, px, pitch=pitch, roll=roll)
    psi = thesis_angles(camera, np.asarray(laser_mid, float)[:, None], pitch=pitch, roll=roll)
    g = camera.gamma
    absolute = phi / g  # Eq 4.8-4.9 (levelled)
    with np.errstate(divide="ignore", invalid="ignore"):
        ldrf = np.where(np.abs(phi) > 1e-12, np.cos(psi) * np.tan(phi) / phi, np.cos(psi))
    return absolute * ldrf


def thesis_scale(camera: Camera, lasers: ArrayLike, *,
                 pitch: ArrayLike | None = None, roll: ArrayLike | None = None) -> FloatArray:
    """Laser scale f_scl [m per rectified px] (Eq 4.21) per frame.

    n is the distance between the two laser dots after rectification (Eq 4.16).
    """
    lasers = np.asarray(lasers, dtype=float)
    rect = thesis_rectify(camera, lasers, lasers.mean(axis=1), pitch=pitch, roll=roll)
    n = np.linalg.norm(rect[:, 0] - rect[:, 1], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return camera.laser_separation_m / n


def rectify(camera: Camera, pixels: ArrayLike, lasers: ArrayLike, *,
            method: Rectification = "exact", pitch: ArrayLike | None = None,
            roll: ArrayLike | None = None) -> FloatArray:
    """Pixels to plane coordinates [m] (x right, y up) with either method.

    Parameters
    ----------
    pixels : array_like (n_frames, n_points, 2)
    lasers : array_like (n_frames, 2, 2)
        Laser dots used for each frame (already filled from the reference frame where needed).
    method : {"exact", "thesis"}
    """
    px = np.asarray(pixels, dtype=float)
    lasers = np.asarray(lasers, dtype=float)
    if pitch is None or roll is None:
        pitch, roll = camera.attitude(px.shape[0])
    if method == "exact":
        D = plane_distance(camera, lasers, pitch=pitch, roll=roll)
        return back_project(camera, px, D, pitch=pitch, roll=roll)
    if method == "thesis":
        f = thesis_scale(camera, lasers, pitch=pitch, roll=roll)
        return thesis_rectify(camera, px, lasers.mean(axis=1), pitch=pitch,
                              roll=roll) * f[:, None, None]
    raise InputError(f"unknown rectification method {method!r}", variable="rectification.method",
                     fix="use 'exact' or 'thesis'")


@dataclass(frozen=True)
class RectificationDeviation:
    """How far the thesis method lands from the exact back-projection across the frame.

    Both methods are referenced to the laser midpoint (the point where both are scaled), so the
    numbers are what an organism spread around the laser midpoint would suffer.

    Attributes
    ----------
    pixels : ndarray (ny, nx, 2)
        Grid of pixel positions.
    exact, thesis : ndarray (ny, nx, 2)
        Plane coordinates relative to the laser midpoint [m].
    error : ndarray (ny, nx)
        |thesis − exact| [m].
    relative : ndarray (ny, nx)
        error / |exact| (distance from the laser midpoint); NaN at the midpoint.
    scale_h, scale_v : ndarray (ny, nx)
        Local length ratio thesis/exact − 1 of a short horizontal resp. vertical image step.
    """

    pixels: np.ndarray
    exact: np.ndarray
    thesis: np.ndarray
    error: np.ndarray
    relative: np.ndarray
    scale_h: np.ndarray
    scale_v: np.ndarray

    def summary(self) -> dict:
        """Max and mean position error [mm] and relative error [%], local scale error range [%]."""
        return {
            "max_error_mm": float(np.nanmax(self.error) * 1e3),
            "mean_error_mm": float(np.nanmean(self.error) * 1e3),
            "max_relative_error_pct": float(np.nanmax(self.relative) * 100),
            "median_relative_error_pct": float(np.nanmedian(self.relative) * 100),
            "scale_h_pct": [float(np.nanmin(self.scale_h) * 100),
                            float(np.nanmax(self.scale_h) * 100)],
            "scale_v_pct": [float(np.nanmin(self.scale_v) * 100),
                            float(np.nanmax(self.scale_v) * 100)],
        }


def rectification_deviation(camera: Camera, lasers: ArrayLike, *, pitch: float | None = None,
                            roll: float | None = None, grid: tuple[int, int] = (33, 19)
                            ) -> RectificationDeviation:
    """Quantify the thesis method's deviation from the exact back-projection over the frame.

    Parameters
    ----------
    camera : Camera
    lasers : array_like (2, 2)
        Laser dot pixels of the reference frame.
    pitch, roll : float, optional
        Attitude [deg]; default the camera's first value.
    grid : (int, int)
        Number of grid columns and rows across the image.
    """
    if pitch is None:
        pitch = float(np.ravel(camera.pitch_deg)[0])
    if roll is None:
        roll = float(np.ravel(camera.roll_deg)[0])
    p, r = np.radians([pitch]), np.radians([roll])
    w, h = camera.resolution
    u, v = np.meshgrid(np.linspace(0, w, grid[0]), np.linspace(0, h, grid[1]))
    pix = np.stack([u, v], axis=-1)
    flat = pix.reshape(1, -1, 2)
    las = np.asarray(lasers, float).reshape(1, 2, 2)
    mid = las.mean(axis=1, keepdims=True)
    step = 0.5
    probe = np.concatenate([flat, flat + [step, 0], flat + [0, step], mid], axis=1)
    out = {}
    for method in ("exact", "thesis"):
        xy = rectify(camera, probe, las, method=method, pitch=p, roll=r)[0]
        n = flat.shape[1]
        base, dh, dv, m = xy[:n], xy[n:2 * n], xy[2 * n:3 * n], xy[-1]
        out[method] = (base - m, np.linalg.norm(dh - base, axis=-1),
                       np.linalg.norm(dv - base, axis=-1))
    ex, th = out["exact"], out["thesis"]
    err = np.linalg.norm(th[0] - ex[0], axis=-1)
    dist = np.linalg.norm(ex[0], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(dist > 1e-9, err / dist, np.nan)
        sh, sv = th[1] / ex[1] - 1.0, th[2] / ex[2] - 1.0
    shape = pix.shape[:2]
    return RectificationDeviation(pixels=pix, exact=ex[0].reshape(shape + (2,)),
                                  thesis=th[0].reshape(shape + (2,)), error=err.reshape(shape),
                                  relative=rel.reshape(shape), scale_h=sh.reshape(shape),
                                  scale_v=sv.reshape(shape))
