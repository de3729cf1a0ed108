"""Acceptance 4 (orientation): Eq 4.17-4.20."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.tracking.camera import Camera
from featherstar.tracking.orientation import (
    heading,
    oblique_correction,
    rotation,
    to_body_frame,
)
from featherstar.tracking.pipeline import TrackConfig, process_points
from featherstar.tracking.synthetic import make_footage


def test_heading_eq_4_17():
    assert heading(10.0, 2.0) == pytest.approx(12.0)


def test_rotation_puts_axis_on_y():
    phi = np.radians(25.0)
    axis = np.array([[[-np.sin(phi), np.cos(phi)]]])  # heading phi, ccw from vertical
    out = to_body_frame(axis, np.zeros((1, 2)), phi)
    np.testing.assert_allclose(out[0, 0], [0.0, 1.0], atol=1e-15)
    R = rotation(phi)
    np.testing.assert_allclose(R @ R.T, np.eye(2), atol=1e-15)


def test_oblique_modes():
    c = np.cos(np.radians(30))
    assert oblique_correction(1.0) == pytest.approx(1 / c)
    assert oblique_correction(1.0, mode="thesis") == pytest.approx(c)
    assert oblique_correction(1.0, mode="off") == 1.0
    with pytest.raises(InputError, match="unknown oblique"):
        oblique_correction(1.0, mode="x")


@pytest.mark.parametrize("mode, ok", [("divide", True), ("off", False), ("thesis", False)])
def test_oblique_arms_c_to_f(mode, ok):
    """Arms C-F at 30 deg to the image plane, camera far and level (the assumptions of
    Eq 4.20): x / cos 30 restores them."""
    cam = Camera(pitch_deg=0.0, roll_deg=0.0)
    fo = make_footage(cam, arms=("A", "B"), oblique=("C", "D", "E", "F"), distance=8.0,
                      body_height=0.0, heading_deg=0.0)
    cfg = TrackConfig(raw={"camera": {"pitch_deg": 0.0}, "scale": {"regression": "none"},
                           "organism": {"axis_label": "aboral", "oblique_correction": mode}})
    res = process_points(fo.points, cfg)
    for arm in "CDEF":
        err = np.linalg.norm(res.arms[arm].xy - fo.truth[arm], axis=-1).max() / 0.14
        assert bool(err < 0.02) is ok, (arm, err)
    assert {a: res.mirrored[a] for a in "ABCDEF"} == dict(A=False, B=True, C=False, D=True,
                                                          E=False, F=True)
    err_a = np.linalg.norm(res.arms["A"].xy - fo.truth["A"], axis=-1).max() / 0.14
    assert err_a < 1e-9
