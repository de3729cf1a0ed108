"""Analytic drag cases: a rigid cylinder normal and parallel to its axis, pinnules, Stokes."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from featherstar.hydrodynamics import (
    HydroOptions,
    arm_forces,
    body_drag,
    calyx_drag,
    cylinder_axial_force,
    cylinder_cross_flow_drag_coefficient,
    cylinder_cross_flow_force,
    reynolds_statistics,
)
from featherstar.kinematics import ArmKinematics
from featherstar.morphology import virtual_crinoid

RHO, NU = 1026.66, 1.812e-6


def cd_closed_form(re):
    return 8 * np.pi / (re * (2 - np.log(re))) if re < 1 else 0.94 + 10 * re ** (-2 / 3)


@pytest.mark.parametrize("u", [1e-4, 5e-4, 0.003, 0.05, 0.4])
def test_cross_flow_force_matches_lamb_kummel(u):
    d, l = 0.8e-3, 2e-3
    re = u * d / NU
    expected = 0.5 * RHO * cd_closed_form(re) * l * d * u**2
    assert -cylinder_cross_flow_force(u, d, l, RHO, NU) == pytest.approx(expected, rel=1e-12)
    assert cylinder_cross_flow_force(-u, d, l, RHO, NU) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("u", [1e-4, 0.01, 0.3])
def test_axial_force_matches_flat_plate(u):
    d, l = 0.8e-3, 2e-3
    expected = 0.5 * RHO * 1.328 / np.sqrt(u * l / NU) * np.pi * d * l * u**2
    assert -cylinder_axial_force(u, d, l, RHO, NU) == pytest.approx(expected, rel=1e-12)


def test_zero_speed_is_zero_force():
    assert cylinder_cross_flow_force(0.0, 1e-3, 1e-3, RHO, NU) == 0.0
    assert cylinder_axial_force(0.0, 1e-3, 1e-3, RHO, NU) == 0.0


def test_drag_coefficient_regimes():
    assert cylinder_cross_flow_drag_coefficient(0.5) == pytest.approx(8 * np.pi / (0.5 * (
        2 - np.log(0.5))))
    assert cylinder_cross_flow_drag_coefficient(100.0) == pytest.approx(0.94 + 10 / 100 ** (2 / 3))


@given(st.floats(1e-6, 1.0), st.floats(1e-6, 1.0))
def test_drag_opposes_and_grows_with_speed(u1, u2):
    lo, hi = sorted((u1, u2))
    f_lo = cylinder_cross_flow_force(lo, 1e-3, 1e-3, RHO, NU)
    f_hi = cylinder_cross_flow_force(hi, 1e-3, 1e-3, RHO, NU)
    assert f_hi <= f_lo <= 0


def test_stokes_sphere_calyx():
    c = virtual_crinoid()
    assert calyx_drag(c, 0.01) == pytest.approx(3 * np.pi * c.dynamic_viscosity * 0.01 * 7e-3)
    assert body_drag(c, 0.0) == 0.0
    assert body_drag(c, 0.02) < body_drag(c, 0.04)


def _straight_arm_moving(crinoid, velocity, n_frames=8):
    """A rigid straight arm along +x translating at constant *velocity* [m/s]."""
    n = crinoid.n_brachials
    S = np.concatenate([[0.0], np.cumsum(crinoid.brachial_length)])
    S = np.broadcast_to(np.stack([S, np.zeros_like(S)], -1), (n_frames, n + 1, 2))
    zeros = np.zeros((n_frames, n))
    vel = np.broadcast_to(np.asarray(velocity, float), (n_frames, n, 2)).copy()
    return ArmKinematics(dt=0.1, length=crinoid.brachial_length, slicing_points=S,
                         centre=0.5 * (S[:, 1:] + S[:, :-1]), angle=zeros, velocity=vel,
                         acceleration=np.zeros_like(vel), omega=zeros, alpha=zeros)


def test_rigid_arm_normal_motion_folded_equals_closed_form():
    c = virtual_crinoid()
    U = 0.05
    kin = _straight_arm_moving(c, (0.0, U))  # moves forward: radial flow, pinnules folded
    f = arm_forces(kin, c, 0.0)
    assert not f.pose.any()
    re = U * c.fused_diameter / c.kinematic_viscosity
    cd = np.array([cd_closed_form(r) for r in re])
    expected = 0.5 * c.water_density * cd * c.brachial_length * c.fused_diameter * U**2
    np.testing.assert_allclose(-f.total[0, :, 1], expected, rtol=1e-10)
    np.testing.assert_allclose(f.total[..., 0], 0.0, atol=1e-18)


def test_rigid_arm_axial_motion_equals_flat_plate():
    c = virtual_crinoid()
    U = 0.03
    kin = _straight_arm_moving(c, (U, 0.0))
    f = arm_forces(kin, c, 0.0)
    re = U * c.brachial_length / c.kinematic_viscosity
    expected = 0.5 * c.water_density * 1.328 / np.sqrt(re) * np.pi * c.fused_diameter * \
        c.brachial_length * U**2
    np.testing.assert_allclose(-f.total[0, :, 0], expected, rtol=1e-10)


def test_rigid_arm_power_stroke_with_unfolded_pinnules():
    c = virtual_crinoid()
    U = 0.05
    kin = _straight_arm_moving(c, (0.0, -U))  # moves backward: pinnules unfold, thrust
    f = arm_forces(kin, c, 0.0)
    assert f.pose.all()
    rho, nu = c.water_density, c.kinematic_viscosity
    cd_b = np.array([cd_closed_form(r) for r in U * c.brachial_diameter / nu])
    brachial = 0.5 * rho * cd_b * c.brachial_length * c.brachial_diameter * U**2
    dp, lp = c.pinnular_diameter, c.pinnular_length[None, :]
    cd_p = np.vectorize(cd_closed_form)(U * dp / nu)
    pinnules = 2 * (0.5 * rho * cd_p * lp * dp * U**2).sum(axis=1)
    np.testing.assert_allclose(f.total[0, :, 1], brachial + pinnules, rtol=1e-10)


def test_pinnule_axial_split_and_z_switch():
    c = virtual_crinoid()
    U = 0.02
    kin = _straight_arm_moving(c, (U, -1e-3))  # mostly axial; still counts as unfolded? no
    pose = np.ones((kin.n_frames, c.n_brachials), bool)
    drop = arm_forces(kin, c, 0.0, pose=pose, options=HydroOptions(pinnule_z="drop"))
    thesis = arm_forces(kin, c, 0.0, pose=pose, options=HydroOptions(pinnule_z="thesis"))
    psi = c.pinnule_angle
    rho, nu = c.water_density, c.kinematic_viscosity
    dp, lp = c.pinnular_diameter, c.pinnular_length[None, :]
    u = U
    along = (-cylinder_axial_force(u * np.cos(psi), dp, lp, rho, nu) * np.cos(psi)
             - cylinder_cross_flow_force(u * np.sin(psi), dp, lp, rho, nu) * np.sin(psi))
    np.testing.assert_allclose(-drop.pinnule[0, :, 0], 2 * along.sum(axis=1), rtol=1e-3)
    assert not np.allclose(drop.pinnule[..., 1], thesis.pinnule[..., 1])


def test_reynolds_statistics():
    s = reynolds_statistics([0.5, 10.0, 30.0, 3000.0])
    assert s["share_below_1"] == 0.25 and s["share_below_20"] == 0.5
    assert s["share_above_2000"] == 0.25 and s["max"] == 3000.0


def test_fast_arm_thrust_equals_the_blade_element_forces():
    """ArmThrust (closed-form pinnular sums, cached geometry) == arm_forces, every switch."""
    from featherstar.hydrodynamics import HydroOptions, arm_forces
    from featherstar.hydrodynamics.arm import ArmThrust
    from featherstar.kinematics.reference_data import load_reference_tracks
    from featherstar.locomotion import AnalysisOptions, build_model

    arm = load_reference_tracks().arm()
    for hydro in (HydroOptions(), HydroOptions(pinnule_z="thesis"),
                  HydroOptions(pinnule_normal="combined")):
        m = build_model(arm, options=AnalysisOptions(hydro=hydro))
        for v in (0.0, 0.004, 0.02, 0.04, 0.1):
            pose = m.pose(v)
            ref = arm_forces(m.kinematics, m.crinoid, v, pose, hydro).cycle_mean_y
            assert ArmThrust(m.kinematics, m.crinoid, pose, hydro)(v) == pytest.approx(
                ref, rel=1e-12, abs=1e-18)


@pytest.mark.parametrize("separable", [True, False])
def test_pinnular_cross_flow_sum_equals_the_elementwise_law(separable):
    """Closed-form Kuemmel prefix sums + Lamb terms == the drag law summed element by element,
    for a separable (Eq 5.2) and a scrambled diameter table, across Re = 0 ... 100."""
    from featherstar.hydrodynamics.arm import PinnularCrossFlowSum

    rng = np.random.default_rng(1)
    shape = np.exp(-0.054 * np.arange(20))
    scale = rng.uniform(5e-5, 3e-4, 12)
    d = scale[:, None] * shape
    if not separable:
        d = d * rng.uniform(0.5, 1.5, d.shape)
    lengths = rng.uniform(2e-4, 8e-4, 20)
    sums = PinnularCrossFlowSum(d, lengths, 1027.0, 1.8e-6)
    assert (sums.shape is not None) == separable
    seg = rng.integers(0, 12, 400)
    u = rng.normal(0, 0.02, 400)
    u[:5] = 0.0
    ref = cylinder_cross_flow_force(u[:, None], d[seg], lengths, 1027.0, 1.8e-6).sum(axis=1)
    np.testing.assert_allclose(sums.rows(seg)(u), ref, rtol=1e-12, atol=1e-20)


def test_each_drag_law_is_written_once():
    """Lamb's, Kuemmel's and the flat-plate law have one copy each (in drag.py); the fast
    arm paths (PinnularCrossFlowSum, ArmThrust) call the named functions."""
    import re
    from pathlib import Path

    import featherstar

    laws = {"Lamb": r"8\.0 \* np\.pi", "Kuemmel": r"0\.94 \*", "flat plate": r"1\.328"}
    for law, pattern in laws.items():
        found = [f"{p.name}:{k}" for p in Path(featherstar.__file__).parent.rglob("*.py")
                 for k, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
                 if re.search(pattern, line.split("#")[0]) and '"' not in line.split("#")[0]
                 and "``" not in line]
        assert len(found) == 1 and found[0].startswith("drag.py"), (law, found)


@pytest.mark.parametrize("re_value", [0.0, 1e-6, 0.3, 0.999, 1.0, 37.0, 2000.0])
def test_named_laws_give_the_printed_coefficients(re_value):
    from featherstar.hydrodynamics.drag import (
        cylinder_cross_flow_cd_re,
        kummel_drag_coefficient,
        lamb_drag_coefficient,
    )

    if re_value == 0.0:
        assert cylinder_cross_flow_cd_re(0.0) == 0.0
        return
    assert cylinder_cross_flow_cd_re(re_value) / re_value == pytest.approx(
        cd_closed_form(re_value), rel=1e-13)
    law = lamb_drag_coefficient if re_value < 1 else kummel_drag_coefficient
    assert law(re_value) == pytest.approx(cd_closed_form(re_value), rel=1e-13)
