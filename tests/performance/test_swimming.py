"""Swimming performance of the shipped reference stroke (issue acceptance, Sec 5.3, Tab 5.5)."""

import numpy as np
import pytest

from featherstar.kinematics.reference_data import load_reference_tracks
from featherstar.locomotion import (
    AnalysisOptions,
    analyse,
    build_model,
    frequency_sweep,
    pinnule_angle_study,
)
from featherstar.units import GRAVITY


@pytest.fixture(scope="module")
def arm():
    return load_reference_tracks().arm()


@pytest.fixture(scope="module")
def model(arm):
    return build_model(arm)


@pytest.fixture(scope="module")
def analysis(model):
    return analyse(model)


def test_reference_stroke_thrust_payload_speed(analysis):
    p = analysis.performance
    assert p.total_thrust * 1e3 == pytest.approx(13.72, rel=0.10)
    assert p.payload * 1e3 == pytest.approx(1.40, rel=0.10)
    assert p.vertical_speed * 1e3 == pytest.approx(36.3, rel=0.30)
    assert p.weight * 1e3 == pytest.approx(2.83, rel=0.02)


def test_force_balance_at_the_solved_speeds(model, analysis):
    p = analysis.performance
    v, u = p.vertical_speed, p.horizontal_speed
    W, T0 = model.weight, p.total_thrust
    assert model.arm_force(v) == pytest.approx(W + model.body_drag(v), rel=1e-3)
    lhs = np.sqrt(T0**2 - W**2)
    assert lhs == pytest.approx(T0 - model.arm_force(u) + model.body_drag(u), rel=1e-3)
    assert u > v > 0
    # thrust budget of Sec 5.3: T0 = arm drag + weight + body drag at v
    assert p.total_thrust == pytest.approx(p.arm_drag + p.weight + p.body_drag, rel=1e-3)


def test_payload_is_thrust_over_g(analysis):
    p = analysis.performance
    assert p.payload == pytest.approx(p.total_thrust / GRAVITY)


def test_proximal_tenth_of_arm_produces_no_net_thrust(analysis):
    f = analysis.performance.forces
    pos = analysis.model.kinematics.arm_position
    per_segment = f.thrust_per_segment.mean(axis=0)
    assert np.all(per_segment[pos < 0.10] <= 0)
    assert per_segment[pos > 0.5].sum() > 0


def test_pinnule_angle_study_tab_5_5(arm):
    rows = pinnule_angle_study(arm)
    payload = [r["payload_g"] for r in rows[1:]]
    assert np.all(np.diff(payload) > 0), payload
    at67 = rows[3]["thrust_mN"]
    assert rows[0]["thrust_mN"] < 0.05 * at67
    assert np.isnan(rows[0]["vertical_speed_mm_s"])  # cannot lift off without pinnules


def test_reynolds_within_laminar_range(analysis):
    re = analysis.reynolds
    assert re["share_above_2000"] == 0
    assert 0 < re["mean"] < re["max"] < 2000
    assert 0.5 < re["share_below_20"] <= 1


def test_omega_switch_changes_energy_only(model):
    a = analyse(model, omega="joint")
    b = analyse(model, omega="segment")
    assert a.performance.vertical_speed == b.performance.vertical_speed
    assert a.energy_cal_h != b.energy_cal_h
    assert a.energy_alt_cal_h == pytest.approx(b.energy_cal_h)


def test_work_balance_residual_reported(analysis):
    assert abs(analysis.balance["residual"]) < 0.1


def test_sweep_speed_and_energy_rise_with_frequency(model):
    sweep = frequency_sweep(model)
    rows = sweep.table()
    assert [r["fps"] for r in rows] == list(range(6, 16))
    v = np.array([r["v_mm_s"] for r in rows])
    E = np.array([r["energy_cal_h"] for r in rows])
    assert np.all(np.diff(v[np.isfinite(v)]) > 0)
    assert np.all(np.diff(E[np.isfinite(E)]) > 0)
    assert sweep.mrv is not None
    assert v[np.isfinite(v)].min() < sweep.mrv.v_mrv * 1e3 < v[np.isfinite(v)].max()


def test_user_tracks_follow_the_same_path(tmp_path, arm):
    from featherstar.kinematics import TrackedArm, read_tracks, write_tracks

    longer = TrackedArm(arm="X", frames=arm.frames, xy=arm.xy * 1.2, fps=arm.fps)
    path = write_tracks(tmp_path / "mine.csv", [longer], fps=arm.fps)
    m = build_model(read_tracks(path).arm(), options=AnalysisOptions())
    assert m.crinoid.arm_length == pytest.approx(0.14 * 1.2, rel=1e-3)
    assert m.crinoid.n_brachials > 79


def test_reynolds_above_2000_warns(arm):
    model = build_model(arm, options=AnalysisOptions(fps=600.0))  # the stroke 40x faster
    with pytest.warns(RuntimeWarning, match="Re 2000"):
        a = analyse(model)
    assert a.reynolds["share_above_2000"] > 0


def test_joint_energy_is_at_least_the_net_work_on_the_water(analysis):
    """sum |M dw| >= |sum M dw| = |work of fluid and gravity| (SPEC §5 balance, 1 %)."""
    assert analysis.fluid_work_energy_cal_h > 0
    assert analysis.energy_cal_h >= 0.98 * analysis.fluid_work_energy_cal_h
    assert analysis.energy_alt_cal_h >= 0.98 * analysis.fluid_work_energy_cal_h


def test_the_frozen_model_carries_no_cache(model):
    """Solving leaves the model as it was: its attributes are its inputs only, and the
    per-pose force terms are kept outside it (the model is hashed by identity)."""
    import dataclasses

    fields = {f.name for f in dataclasses.fields(model)}
    assert fields <= {"crinoid", "kinematics", "options", "analysis_options"}
    before = {k: id(v) for k, v in vars(model).items()}
    model.vertical_speed()
    assert {k: id(v) for k, v in vars(model).items()} == before
    assert set(before) == fields
    assert hash(model) != hash(dataclasses.replace(model))
