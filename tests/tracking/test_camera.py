"""Acceptance 3 (camera geometry): pinhole round trip through `track process`, the thesis
method's error, the deviation across the frame, ROV-log attitude."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.track import app
from featherstar.kinematics.points import read_tracks
from featherstar.tracking.camera import (
    Camera,
    back_project,
    plane_distance,
    project,
    rectification_deviation,
)
from featherstar.tracking.pipeline import TrackConfig, load_config, process_points
from featherstar.tracking.synthetic import make_footage, to_deeplabcut_frame

from .conftest import PITCH, ROLL, config_text

L = 0.14  # arm length of the synthetic crinoid [m]


def test_project_back_project_inverse(camera, rng):
    P = np.stack([rng.uniform(-0.4, 0.4, (3, 50)), np.full((3, 50), 1.3),
                  rng.uniform(-1.6, -0.6, (3, 50))], axis=-1)
    px = project(camera, P)
    xy = back_project(camera, px, np.full(3, 1.3))
    np.testing.assert_allclose(xy, P[..., [0, 2]], atol=1e-12)


def test_plane_distance_from_lasers(camera, footage):
    las = footage.points.xy[:, [footage.points.labels.index(k) for k in ("laser1", "laser2")]]
    np.testing.assert_allclose(plane_distance(camera, las), 1.0, rtol=1e-3)


def test_round_trip_exact_via_cli(footage, tmp_path):
    """A 3-D pose filmed with pitch -44 deg, roll 2 deg, 45 x 29 deg FOV is recovered within
    2 % of the arm length by `track process` (exact method), with 0.3 px tracking noise on
    the arm points (laser-dot noise scales everything alike and is not the method's error)."""
    noisy = make_footage(Camera(pitch_deg=PITCH, roll_deg=ROLL), arms=("A", "B"),
                         heading_deg=12.0)
    arm_cols = [j for j, lab in enumerate(noisy.points.labels) if lab[:2] in ("A_", "B_")]
    noisy.points.xy[:, arm_cols] += np.random.default_rng(3).normal(
        0.0, 0.3, noisy.points.xy[:, arm_cols].shape)
    pts = tmp_path / "clipDLC.csv"
    to_deeplabcut_frame(noisy.points).to_csv(pts)
    cam = tmp_path / "cam.toml"
    cam.write_text(config_text(noisy.image_orientation_deg, regression="fit"))
    out = tmp_path / "kin.csv"
    fig = tmp_path / "process.png"
    res = CliRunner().invoke(app, ["process", str(pts), "--camera", str(cam), "--out", str(out),
                                   "--figure", str(fig), "--json"])
    assert res.exit_code == 0, res.output
    report = json.loads(res.stdout)
    tracks = read_tracks(out)
    assert set(tracks.arms) == {"A", "B"}
    for name, arm in tracks.arms.items():
        err = np.linalg.norm(arm.xy - noisy.truth[name], axis=-1).max()
        assert err < 0.02 * L, (name, err / L)
    # the thesis method's error is reported and is far from zero for this camera
    thesis = report["thesis_vs_exact"]["rms_difference_pct_of_arm_length"]
    assert min(thesis.values()) > 1.0
    assert report["thesis_vs_exact"]["frame_deviation"]["max_error_mm"] > 10
    assert fig.stat().st_size > 10_000


def _thesis_by_hand(footage, chi_deg, frame, point, arm="A"):
    """Eq 4.8-4.21 and 4.17-4.19 evaluated with scalar math for one point (roll levelled)."""
    W, H = 1280, 720
    gh, gv = math.radians(45) / W, math.radians(29) / H
    a_v, psi = math.radians(PITCH), math.radians(ROLL)
    labels = footage.points.labels
    xy = footage.points.xy

    def angles(u, v):
        th, tv = (u - W / 2) * gh, (H / 2 - v) * gv
        return (math.cos(psi) * th - math.sin(psi) * tv,
                math.sin(psi) * th + math.cos(psi) * tv + a_v)   # Eq 4.9-4.11

    l1, l2 = xy[0, labels.index("laser1")], xy[0, labels.index("laser2")]
    Ph, Pv = angles(*(0.5 * (l1 + l2)))                          # Eq 4.12 (reference frame 0)

    def rect(u, v):
        fh, fv = angles(u, v)
        xa, ya = fh / gh, fv / gv                                 # Eq 4.8
        return (xa * math.cos(Ph) * math.tan(fh) / fh,            # Eq 4.13-4.16
                ya * math.cos(Pv) * math.tan(fv) / fv)

    r1, r2 = rect(*l1), rect(*l2)
    f = 0.04 / math.hypot(r1[0] - r2[0], r1[1] - r2[1])           # Eq 4.21
    phi = math.radians(chi_deg) + psi                             # Eq 4.17

    def body_frame(u, v):
        x, y = rect(u, v)
        bx, by = rect(*xy[frame, labels.index("body")])
        x, y = (x - bx) * f, (y - by) * f
        return (x * math.cos(phi) + y * math.sin(phi),            # Eq 4.18-4.19 (P R_phi)
                -x * math.sin(phi) + y * math.cos(phi))

    p = body_frame(*xy[frame, labels.index(f"{arm}_{point}")])
    b = body_frame(*xy[frame, labels.index(f"{arm}_0")])
    return p[0] - b[0], p[1] - b[1]


def test_thesis_method_is_what_it_implies(footage, tmp_path):
    chi = footage.image_orientation_deg
    cam = tmp_path / "cam.toml"
    cam.write_text(config_text(chi, method="thesis"))
    res = process_points(footage.points, load_config(cam))
    arm = res.arms["A"].xy
    for frame, point in [(0, 5), (7, 19), (22, 11)]:
        np.testing.assert_allclose(arm[frame, point], _thesis_by_hand(footage, chi, frame, point),
                                   rtol=1e-9, atol=1e-12)
    err = np.linalg.norm(arm - footage.truth["A"], axis=-1)
    rms = np.sqrt(np.mean(err**2)) / L * 100
    assert rms > 1.0, "the thesis method is not exact for a pinhole camera"
    reported = res.thesis_vs_exact["rms_difference_pct_of_arm_length"]["A"]
    assert reported == pytest.approx(rms, rel=1e-6)


def test_deviation_map_matches_method():
    """At pitch 0 the thesis method keeps horizontal lengths at the laser and compresses
    vertical ones by f_y/f_x (its pixels are not square: 29/720 vs 45/1280 deg per pixel)."""
    cam = Camera(pitch_deg=0.0, roll_deg=0.0)
    las = np.array([[620.0, 360.0], [660.0, 360.0]])
    dev = rectification_deviation(cam, las, grid=(65, 37))
    centre = (18, 32)
    fx, fy = cam.focal
    assert dev.scale_h[centre] == pytest.approx(0.0, abs=2e-3)
    assert dev.scale_v[centre] == pytest.approx(fy / fx - 1.0, abs=2e-3)
    assert dev.error[centre] == pytest.approx(0.0, abs=1e-9)
    # error grows towards the corners
    assert dev.error[0, 0] > dev.error[9, 16] > 0
    s = dev.summary()
    assert s["max_error_mm"] > 0 and s["scale_v_pct"][0] < -5


def test_rov_log_pitch_per_frame(tmp_path):
    pitch = np.linspace(-40.0, -46.0, 30)
    cam = Camera(pitch_deg=pitch, roll_deg=1.0)
    fo = make_footage(cam, arms=("A",), heading_deg=0.0)
    log = tmp_path / "rov.csv"
    log.write_text("frame,pitch_deg,roll_deg\n0,-40,1\n29,-46,1\n")
    cfg = TrackConfig(raw={"camera": {"log": str(log)}, "laser": {"use": "all"},
                           "organism": {"axis_label": "aboral"},
                           "scale": {"regression": "none"}})
    res = process_points(fo.points, cfg)
    np.testing.assert_allclose(res.arms["A"].xy, fo.truth["A"], atol=1e-9)
