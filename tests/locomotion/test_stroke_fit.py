"""The robust reference-stroke fitter (issue 11 item 1): smoothed pose, multi-start, basins."""

import numpy as np
import pytest

from featherstar.hydrodynamics import arm_forces
from featherstar.hydrodynamics.arm import pinnule_pose, soft_pinnule_pose
from featherstar.kinematics.reference import LOWER, UPPER, StrokeParameters
from featherstar.locomotion.stroke_fit import (
    SPEED_TARGET,
    StartResult,
    assign_basins,
    fit_reference_stroke,
    fit_residuals,
    select_ensemble,
    smoothed_arm_force,
    speed_balance,
    start_points,
    stroke_kinematics,
)
from featherstar.locomotion.strokes import load_stroke_parameters
from featherstar.morphology import virtual_crinoid


@pytest.fixture(scope="module")
def crinoid():
    return virtual_crinoid()


@pytest.fixture(scope="module")
def kin(crinoid):
    return stroke_kinematics(load_stroke_parameters("default"), crinoid.brachial_length)


def test_soft_pose_is_the_real_pose_above_one_half(kin):
    for v in (0.0, 0.02, SPEED_TARGET):
        soft = soft_pinnule_pose(kin, v)
        assert np.all((soft >= 0) & (soft <= 1))
        hard = pinnule_pose(kin, v)
        assert np.array_equal(soft > 0.5, hard)


def test_smoothed_force_tends_to_the_real_force(kin, crinoid):
    hard = crinoid.arms * arm_forces(kin, crinoid, 0.02).cycle_mean_y
    wide = smoothed_arm_force(kin, crinoid, 0.02, width=0.004)
    narrow = smoothed_arm_force(kin, crinoid, 0.02, width=1e-7)
    assert narrow == pytest.approx(hard, rel=1e-3)
    assert abs(wide - hard) > abs(narrow - hard)


def test_speed_balance_sign_follows_the_solved_speed(kin, crinoid):
    from featherstar.performance import SwimmingModel

    v = SwimmingModel(crinoid, kin).vertical_speed()
    assert speed_balance(kin, crinoid, 0.5 * v) > 0 > speed_balance(kin, crinoid, 2 * v)
    assert abs(speed_balance(kin, crinoid, v)) < 1e-8


def test_default_stroke_misses_only_the_speed_target(crinoid):
    p = load_stroke_parameters("default")
    r = fit_residuals(p, crinoid, calibrate_speed=True)
    assert abs(r[-2]) < 1.0  # T0 within its scale
    assert r[-1] < -10  # cannot swim at 36.3 mm/s: the balance there is negative
    assert fit_residuals(p, crinoid)[-1] == 0.0


def test_start_points_are_seeded_and_inside_the_bounds():
    base = StrokeParameters()
    a = start_points(base, 5, seed=3)
    b = start_points(base, 5, seed=3)
    c = start_points(base, 5, seed=4)
    assert [x.as_array().tolist() for x in a] == [x.as_array().tolist() for x in b]
    assert a[0] == base and a[1] != c[1]
    for p in a:
        assert np.all(p.as_array() >= LOWER.as_array()) and np.all(p.as_array() <= UPPER.as_array())


def _start(i, x, cost, misfit=1.0, t0=13.72e-3, v=0.0363):
    p = StrokeParameters.from_array(LOWER.as_array() + x * (UPPER.as_array() - LOWER.as_array()))
    return StartResult(index=i, initial=p, params=p, cost=cost, misfit=misfit, total_thrust=t0,
                       speed_balance=0.0, vertical_speed=v, nfev=1)


def test_basins_group_close_fits_and_rank_by_cost():
    x = np.full(8, 0.5)
    starts = [_start(0, x, 5.0), _start(1, x + 0.02, 3.0), _start(2, x + 0.3, 1.0)]
    assert assign_basins(starts) == [1, 1, 0]


def test_ensemble_criterion_filters_targets_and_misfit():
    x = np.full(8, 0.5)
    starts = [_start(0, x, 1.0, misfit=2.0), _start(1, x + 0.1, 1.0, misfit=2.4),
              _start(2, x + 0.2, 1.0, misfit=2.6),  # misfit above 1.25 x best
              _start(3, x + 0.3, 1.0, misfit=2.0, t0=14.5e-3),  # T0 off by 6 %
              _start(4, x + 0.4, 1.0, misfit=2.0, v=0.033),  # v off by 9 %
              _start(5, x + 0.001, 1.0, misfit=2.1)]  # duplicate of start 0
    assert [s.index for s in select_ensemble(starts)] == [0, 1]


@pytest.mark.slow
def test_a_short_fit_lowers_the_cost_from_a_perturbed_start(crinoid):
    p0 = start_points(load_stroke_parameters("default"), 2, seed=7, spread=0.05)[1]
    r0 = fit_residuals(p0, crinoid)
    fit = fit_reference_stroke(crinoid, p0, starts=1, max_nfev=6, refine_nfev=0)
    assert fit.best.cost < 0.9 * 0.5 * float(np.sum(r0**2))
    assert fit.starts[0].basin == 0
    table = fit.residuals
    assert {"total_thrust", "vertical_speed_15fps", "lateral_velocity_max"} <= set(table)
