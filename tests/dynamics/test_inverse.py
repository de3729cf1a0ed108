"""Inverse dynamics (SPEC §5): the tip-to-base recursion and the work balance."""

import numpy as np
import pytest

from featherstar.dynamics import inverse_dynamics
from featherstar.dynamics.inverse import cross2
from featherstar.energetics import work_balance
from featherstar.hydrodynamics import arm_forces
from featherstar.kinematics import kinematics_from_angles
from featherstar.kinematics.reference import StrokeParameters, tangent_angle
from featherstar.morphology import virtual_crinoid
from featherstar.units import GRAVITY


@pytest.fixture(scope="module")
def crinoid():
    return virtual_crinoid()


def _stroke_angles(crinoid, n_frames):
    pos = (np.cumsum(crinoid.brachial_length) - crinoid.brachial_length / 2) / crinoid.arm_length
    tau = np.arange(n_frames)[:, None] / n_frames
    return tangent_angle(StrokeParameters(), pos[None, :], tau)


def _gravity(crinoid, shape):
    g = np.zeros(shape)
    g[..., 1] = -crinoid.density_excess * crinoid.segment_volume * GRAVITY
    return g


def test_recursion_equals_direct_moment_balance_about_the_base(crinoid):
    kin = kinematics_from_angles(_stroke_angles(crinoid, 24), crinoid.brachial_length, 1 / 15,
                                 smooth_passes=0)
    rng = np.random.default_rng(1)
    fluid = rng.normal(scale=1e-5, size=kin.velocity.shape)
    pose = rng.random(kin.angle.shape) > 0.5
    loads = inverse_dynamics(kin, crinoid, fluid, pose)
    grav = _gravity(crinoid, fluid.shape)
    net = loads.mass[..., None] * kin.acceleration - fluid - grav
    base = kin.slicing_points[:, :1, :]
    direct = (loads.inertia * kin.alpha + cross2(kin.centre - base, net)).sum(axis=1)
    np.testing.assert_allclose(loads.moment[:, 0], direct, rtol=1e-9, atol=1e-16)
    # the base force balances the whole arm
    np.testing.assert_allclose(loads.force[:, 0], net.sum(axis=1), rtol=1e-12)


def test_tip_segment_has_only_its_own_load(crinoid):
    kin = kinematics_from_angles(_stroke_angles(crinoid, 16), crinoid.brachial_length, 1 / 15)
    fluid = np.zeros_like(kin.velocity)
    pose = np.zeros(kin.angle.shape, bool)
    loads = inverse_dynamics(kin, crinoid, fluid, pose, added_mass_on=False)
    m_tip = crinoid.organism_density * crinoid.segment_volume[-1]
    expected = m_tip * kin.acceleration[:, -1]
    expected[:, 1] += crinoid.density_excess * crinoid.segment_volume[-1] * GRAVITY
    np.testing.assert_allclose(loads.force[:, -1], expected, rtol=1e-12)


@pytest.mark.parametrize("pose_value", [False, True])
def test_work_balance_holds_to_1_percent(crinoid, pose_value):
    """SPEC §5: joint work = -(fluid + gravity work) with added mass off and a fixed pose."""
    kin = kinematics_from_angles(_stroke_angles(crinoid, 240), crinoid.brachial_length, 1 / 120)
    pose = np.full(kin.angle.shape, pose_value)
    forces = arm_forces(kin, crinoid, 0.03, pose=pose)
    loads = inverse_dynamics(kin, crinoid, forces.total, pose, added_mass_on=False)
    bal = work_balance(loads, kin, forces.total, _gravity(crinoid, forces.total.shape))
    assert abs(bal["external_work_J"]) > 0
    assert abs(bal["residual"]) < 0.01


def test_thesis_moment_is_not_invariant_under_a_rotation_of_the_axes():
    """Eq 4.71 as printed (R_x y + R_y x) changes with the axes; r x R does not."""
    from featherstar.dynamics import thesis_moment
    from featherstar.dynamics.inverse import cross2

    rng = np.random.default_rng(0)
    r, f = rng.normal(size=(50, 2)), rng.normal(size=(50, 2))
    a = 0.7
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    np.testing.assert_allclose(cross2(r @ rot.T, f @ rot.T), cross2(r, f), atol=1e-12)
    assert not np.allclose(thesis_moment(r @ rot.T, f @ rot.T), thesis_moment(r, f))
