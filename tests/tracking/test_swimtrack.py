"""Acceptance 6: swim track over a moving camera; Tab 5.3 start/end-height speed."""

import numpy as np
import pytest

from featherstar.tracking.camera import Camera, project
from featherstar.tracking.pipeline import TrackConfig, process_points
from featherstar.tracking.swimtrack import swim_track, vertical_speed
from featherstar.tracking.synthetic import make_footage

V = 0.036  # m s-1, the thesis's observed vertical speed (Tab 5.3)


def _moving(t):
    """ROV drifting sideways and bobbing up and down (the organism plane stays put)."""
    dx = 0.05 * t + 0.01 * np.sin(3 * t)
    return np.stack([dx, 0.0 * t, -0.02 * t + 0.04 * np.sin(2 * t)], 1)


@pytest.mark.parametrize("method", ["exact", "thesis"])
def test_speed_over_moving_camera(method):
    cam = Camera(pitch_deg=-40.0, roll_deg=1.0)
    fo = make_footage(cam, arms=("A",), n_frames=60, vertical_speed=V, camera_motion=_moving,
                      heading_deg=0.0, body_height=-0.8)
    base = {"camera": {"pitch_deg": -40.0, "roll_deg": 1.0}, "laser": {"use": "all"},
            "rectification": {"method": method}, "organism": {"axis_label": "aboral"},
            "scale": {"regression": "none"}}
    res = process_points(fo.points, TrackConfig(raw=base))
    # the body alone moves with the camera: far off
    body = res.plane["body"]
    naive = np.polyfit(np.arange(60) / 15, body[:, 1], 1)[0]
    assert abs(naive - V) > 0.2 * V
    if method == "exact":
        assert res.swim.vertical_speed == pytest.approx(V, rel=0.05)
        assert res.swim.velocity[0] == pytest.approx(0.0, abs=0.05 * V)
    else:  # the thesis method compresses vertical distances (non-square angular pixels)
        assert 0.05 < 1 - res.swim.vertical_speed / V < 0.25


def test_tab53_start_end_heights():
    cam = Camera(pitch_deg=-40.0)
    n = 45
    fo = make_footage(cam, arms=("A",), n_frames=n, vertical_speed=V, camera_motion=_moving,
                      heading_deg=0.0, body_height=-0.8)
    # seabed right below the body at Z = -1.5 m, with a +-2 cm uncertainty
    cpos = fo.camera_position
    sea = np.array([[[0.0, 1.0, -1.5 - d] for d in (-0.02, 0.02)]])
    s0 = project(cam, sea - cpos[0])[0]
    s1 = project(cam, sea - cpos[-1])[0]
    raw = {"camera": {"pitch_deg": -40.0}, "laser": {"use": "all"},
           "organism": {"axis_label": "aboral"}, "scale": {"regression": "none"},
           "swim": {"seabed_start_px": s0.tolist(), "seabed_end_px": s1.tolist()}}
    res = process_points(fo.points, TrackConfig(raw=raw))
    v = res.vertical
    assert v.speed == pytest.approx(V, rel=0.05)
    dur = (n - 1) / 15
    assert v.minimum == pytest.approx(V - 0.04 / dur, rel=0.05)
    assert v.maximum == pytest.approx(V + 0.04 / dur, rel=0.05)
    assert v.start_height[0] > 0


def test_vertical_speed_formula():
    v = vertical_speed([0, 0.5], [0, 0.65], [[0, 0.0], [0, 0.02]], [[0, 0.0]], n_frames=31,
                       fps=15)
    assert v.duration == pytest.approx(2.0)
    assert v.maximum == pytest.approx(0.085) and v.minimum == pytest.approx(0.075)
    assert v.speed == pytest.approx(0.08)


def test_swim_track_subtracts_reference():
    t = np.arange(20) / 15
    cam = np.stack([np.sin(t), 0.3 * t], 1)
    body = cam + np.stack([0 * t, 0.02 * t], 1)
    tr = swim_track(body, cam + [1.0, -1.0], 15)
    np.testing.assert_allclose(tr.velocity, [0, 0.02], atol=1e-12)
    assert tr.as_dict()["vertical_speed_mm_s"] == pytest.approx(20.0)


def test_speed_with_receding_camera_and_one_laser_frame():
    """The ROV backs away (scale changes) and the lasers hit the organism on one frame only:
    the arm-length regression (Eq 4.22) rescales the swim track."""
    cam = Camera(pitch_deg=-44.0, roll_deg=1.0)
    fo = make_footage(cam, arms=("A", "B"), oblique=("C", "D"), n_frames=60, vertical_speed=V,
                      camera_motion=lambda t: np.stack([0.03 * t, -0.05 * t,
                                                        0.01 * np.sin(2 * t)], 1))
    raw = {"camera": {"pitch_deg": -44.0, "roll_deg": 1.0}, "laser": {"reference_frame": 0},
           "organism": {"axis_label": "aboral"}, "scale": {"regression": "fit"}}
    res = process_points(fo.points, TrackConfig(raw=raw))
    assert res.swim.vertical_speed == pytest.approx(V, rel=0.05)
