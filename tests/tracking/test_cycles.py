"""Acceptance 7: cycle cutting, time normalisation, synchronisation, averaging (Eq 4.30-4.35)."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.kinematics import TrackedArm, positions_from_angles
from featherstar.tracking.cycles import (
    Cycle,
    average_angles,
    average_cycles,
    brachials_for,
    cycles_from_arm,
    power_stroke_start,
    resample_cycle,
    target_length,
)

LENGTHS = brachials_for(0.14)


def phi_fn(t):
    """Analytic stroke: segment angles over phase t (cycles) and arm position."""
    s = (np.cumsum(LENGTHS) - LENGTHS / 2) / LENGTHS.sum()
    return 0.4 + 0.8 * s[None] + 0.9 * np.cos(2 * np.pi * np.asarray(t)[:, None] - 1.5 * s[None])


def cycle(n, shift=0, fps=15.0, scale=1.0, group="g"):
    t = (np.arange(n) + shift) / n
    return Cycle(positions_from_angles(phi_fn(t), LENGTHS) * scale, fps, "A", group, f"n{n}")


def original(n):
    phi = phi_fn(np.arange(n) / n)
    return resample_cycle(phi, n, power_stroke_start(phi))


def test_resample_identity_and_shift():
    phi = phi_fn(np.arange(29) / 29)
    np.testing.assert_allclose(resample_cycle(phi, 29, 0.0), phi, atol=1e-15)
    np.testing.assert_allclose(resample_cycle(phi, 29, 5.0), np.roll(phi, -5, axis=0), atol=1e-15)


def test_identical_cycles_different_periods_return_original():
    """Cycles of 25, 29 and 33 frames (1.67-2.2 s) average to the 29-frame original."""
    avg = average_cycles([cycle(25), cycle(29), cycle(33)], brachial_lengths=LENGTHS)
    assert avg.angles.shape == (29, LENGTHS.size)
    assert avg.mean_period == pytest.approx(29 / 15)
    np.testing.assert_allclose(avg.angles, original(29), atol=3e-3)
    # positions of the rebuilt model within 0.5 % of the arm length
    ref_pos = positions_from_angles(original(29), LENGTHS)
    err = np.linalg.norm(avg.kinematics.slicing_points - ref_pos, axis=-1).max()
    assert err < 0.005 * 0.14
    assert avg.spread()["max_angle_sd_deg"] < 0.3


def test_same_cycle_different_fps_is_exact():
    """The same 29 frames at 15 and 10 fps: periods 1.93 s and 2.9 s, mean 2.42 s."""
    phi = phi_fn(np.arange(29) / 29)
    mean, sd, res, periods, starts = average_angles([phi, phi], [15.0, 10.0])
    np.testing.assert_allclose(periods, [29 / 15, 2.9])
    assert mean.shape[0] == round(periods.mean() * 15)
    np.testing.assert_allclose(sd, 0.0, atol=1e-15)
    mean2, *_ = average_angles([phi, phi, phi], [15.0] * 3)
    np.testing.assert_allclose(mean2, original(29), atol=1e-14)


def test_time_shifted_copy_aligns_on_power_stroke():
    avg = average_cycles([cycle(29), cycle(29, shift=9)], brachial_lengths=LENGTHS)
    assert (avg.starts[0] - avg.starts[1]) % 29 == pytest.approx(9.0, abs=1e-9)
    np.testing.assert_allclose(avg.angle_sd, 0.0, atol=1e-9)
    np.testing.assert_allclose(avg.angles, avg.resampled[0], atol=1e-9)
    # without synchronisation the copies would blur each other
    phi = phi_fn(np.arange(29) / 29)
    blurred = 0.5 * (phi + np.roll(phi, -9, axis=0))
    assert np.abs(blurred - np.roll(avg.angles, 0, axis=0)).max() > 0.3


def test_arms_scaled_to_mean_length():
    """Eq 4.30-4.31: two organisms (0.12 and 0.16 m arms) -> target 0.14 m; the shapes match."""
    cyc = [cycle(29, scale=0.12 / 0.14, group="small"), cycle(29, scale=0.16 / 0.14,
                                                              group="big"),
           cycle(29, scale=0.16 / 0.14, group="big")]
    assert target_length(cyc) == pytest.approx(0.14, rel=2e-3)
    avg = average_cycles(cyc)
    assert avg.arm_length == pytest.approx(0.14, rel=2e-3)
    np.testing.assert_allclose(avg.angle_sd, 0.0, atol=1e-6)


def test_thrust_criterion_shifts_with_the_cycle():
    phi = phi_fn(np.arange(29) / 29)
    a = power_stroke_start(phi, start="thrust", fps=15, lengths=LENGTHS, swim_speed=0.01)
    b = power_stroke_start(np.roll(phi, 4, axis=0), start="thrust", fps=15, lengths=LENGTHS,
                           swim_speed=0.01)
    assert (b - a) % 29 == pytest.approx(4.0, abs=1e-9)
    with pytest.raises(InputError, match="40 %"):
        power_stroke_start(phi, start="thrust", fps=15, lengths=LENGTHS, swim_speed=10.0)


def test_cut_sequence_into_cycles():
    periods = [27, 29, 31, 28]
    phase = np.concatenate([np.arange(n) / n + k for k, n in enumerate(periods)])[12:]
    S = positions_from_angles(phi_fn(phase), LENGTHS)
    arm = TrackedArm("A", np.arange(S.shape[0]), S, 15.0)
    cyc = cycles_from_arm(arm, group="RS620018")
    # cuts fall on whole frames at the peak of each cycle: within a frame of the periods
    assert len(cyc) == 2
    np.testing.assert_allclose([c.n_frames for c in cyc], [29, 31], atol=1)
    assert cyc[0].label == "RS620018:A#1"
    assert len(cycles_from_arm(arm, cut=False)) == 1


def test_segment_count_mismatch():
    with pytest.raises(InputError, match="segment counts"):
        average_angles([np.zeros((10, 3)), np.zeros((10, 4))], [15, 15])
