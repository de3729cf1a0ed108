"""Acceptance 5 (scale): Eq 4.21-4.23 and Tab A.1."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.tracking.camera import Camera
from featherstar.tracking.pipeline import TrackConfig, process_points
from featherstar.tracking.scale import (
    LengthRegression,
    apply_scale,
    fit_length_regression,
    laser_scale,
    load_tab_a1,
)
from featherstar.tracking.synthetic import make_footage


def test_laser_scale_eq_4_21():
    assert laser_scale(80.0) == pytest.approx(0.0005)
    with pytest.raises(InputError):
        laser_scale(0.0)


def test_tab_a1_loads_all_arms():
    table = load_tab_a1()
    assert set(table) == {"RS600012", "RS619007", "RS620008", "RS620018"}
    assert all(set(arms) == set("ABCDEF") for arms in table.values())
    r = table["RS620018"]["A"]
    assert (r.ref_frame, r.a, r.b, r.std) == (128, 0.424, 75.186, 7.724)
    assert load_tab_a1("RS610012")["B"].b == 88.338  # Tab 4.1 spelling of RS600012
    with pytest.raises(InputError, match="no sample"):
        load_tab_a1("RS999")


def test_tab_a1_reproduces_its_own_scale_factors():
    """Eq 4.22: scl = 1 on the reference image and scl_i (a i + b) = a i_ref + b exactly; a
    line through the corrected regression lengths has slope 0."""
    for sample, arms in load_tab_a1().items():
        for reg in arms.values():
            i = np.arange(1, 148)
            scl = reg.factors(i)
            assert scl[reg.ref_frame - 1] == 1.0
            np.testing.assert_allclose(scl * reg.length(i), reg.length(reg.ref_frame),
                                       rtol=1e-14)
            refit = fit_length_regression(i, reg.length(i), reg.ref_frame)
            assert refit.a == pytest.approx(reg.a, rel=1e-10, abs=1e-12)
            assert refit.b == pytest.approx(reg.b, rel=1e-10)
            np.testing.assert_allclose(refit.factors(i), scl, rtol=1e-12)
            assert sample


def test_apply_scale_about_base():
    xy = np.array([[[1.0, 1.0], [2.0, 3.0]]])
    np.testing.assert_allclose(apply_scale(xy, [2.0]), [[[1.0, 1.0], [3.0, 5.0]]])


def test_regression_recovers_zooming_camera():
    """The camera moves away from the organism over the sequence: lasers only on frame 10;
    the arm-length regression rescales every frame to the reference size."""
    cam = Camera(pitch_deg=-30.0)
    fo = make_footage(cam, arms=("A",), heading_deg=0.0, distance=1.0,
                      camera_motion=lambda t: np.stack([0 * t, -0.12 * t, 0.0 * t], 1))
    cfg = TrackConfig(raw={"camera": {"pitch_deg": -30.0}, "laser": {"reference_frame": 10},
                           "organism": {"axis_label": "aboral"}, "scale": {"regression": "fit"}})
    res = process_points(fo.points, cfg)
    assert res.factors["A"][10] == pytest.approx(1.0)
    assert res.factors["A"][0] < 0.95 < 1.05 < res.factors["A"][-1]
    rel = np.linalg.norm(res.arms["A"].xy - fo.truth["A"], axis=-1).max() / 0.14
    assert rel < 0.03
    # without the regression the far frames are too small
    cfg.raw["scale"]["regression"] = "none"
    rel_none = np.linalg.norm(process_points(fo.points, cfg).arms["A"].xy - fo.truth["A"],
                              axis=-1).max() / 0.14
    assert rel_none > 3 * rel


def test_given_and_table_coefficients():
    cam = Camera(pitch_deg=-44.0)
    fo = make_footage(cam, arms=("A", "B", "C", "D", "E", "F"), n_frames=20)
    given = {a: {"a": 0.5, "b": 70.0, "ref_frame": 128} for a in "ABCDEF"}
    cfg = TrackConfig(raw={"camera": {"pitch_deg": -44.0}, "laser": {"reference_frame": 0},
                           "scale": {"regression": "given", "arms": given, "frame_offset": 118}})
    res = process_points(fo.points, cfg)
    reg = LengthRegression(0.5, 70.0, 128)
    np.testing.assert_allclose(res.factors["C"], reg.factors(np.arange(20) + 118))
    cfg.raw["scale"] = {"regression": "table", "sample": "RS620018", "frame_offset": 118}
    res = process_points(fo.points, cfg)
    np.testing.assert_allclose(res.factors["D"], load_tab_a1("RS620018")["D"].factors(
        np.arange(20) + 118))
    cfg.raw["scale"] = {"regression": "given", "arms": {"A": {"a": 1.0}}}
    with pytest.raises(InputError, match="lacks"):
        process_points(fo.points, cfg)
