"""Arm splines and slicing against analytic curves (Eq 4.24-4.26)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.errors import InputError
from featherstar.kinematics import fit_arm_splines, segment_angles, slice_arm


def _arc(radius, sweep, n_frames=12, n_points=20, tilt=None):
    tilt = np.linspace(0, 0.6, n_frames) if tilt is None else tilt
    t = np.linspace(0, sweep, n_points)[None, :]
    x = radius * (np.sin(t + tilt[:, None]) - np.sin(tilt[:, None]))
    y = -radius * (np.cos(t + tilt[:, None]) - np.cos(tilt[:, None]))
    return np.stack([x, y], -1)


def test_circle_arc_length_and_chords():
    R, sweep = 0.1, 1.4
    sp = fit_arm_splines(_arc(R, sweep), smoothing=0.0)
    np.testing.assert_allclose(sp.length, R * sweep, rtol=1e-6)
    lengths = np.full(12, 0.011)
    S = slice_arm(sp, lengths)
    chords = np.linalg.norm(np.diff(S, axis=1), axis=-1)
    np.testing.assert_allclose(chords, 2 * R * np.sin(0.011 / (2 * R)), atol=1e-6)
    # consecutive chord angles on a circle turn by l/R
    phi = segment_angles(S)
    np.testing.assert_allclose(np.diff(phi, axis=1), 0.011 / R, atol=1e-5)


def test_slicing_residual_meets_1e6_m():
    sp = fit_arm_splines(_arc(0.07, 2.0))
    target = np.cumsum(np.full(10, 0.012))
    u = sp.parameter_at(target)
    assert np.max(np.abs(sp.arc_length(u) - target)) < 1e-6


def test_scaling_to_mean_length_about_the_base():
    xy = _arc(0.1, 1.2)
    xy[5] *= 1.1  # one frame 10 % too big (perspective)
    sp = fit_arm_splines(xy, smoothing=0.0)
    scaled = sp.scaled(np.full(sp.n_frames, 0.12))
    np.testing.assert_allclose(scaled.length, 0.12, rtol=1e-9)
    np.testing.assert_allclose(scaled.points(np.zeros((sp.n_frames, 1))),
                               sp.points(np.zeros((sp.n_frames, 1))), atol=1e-15)


def test_brachials_longer_than_arm_rejected():
    sp = fit_arm_splines(_arc(0.1, 1.0))
    with pytest.raises(InputError, match="longer"):
        slice_arm(sp, np.full(20, 0.01))


@settings(max_examples=20, deadline=None)
@given(st.floats(0.05, 0.5), st.floats(0.3, 2.5), st.integers(6, 30))
def test_straight_and_curved_arms_slice_to_requested_arc_lengths(radius, sweep, n_points):
    sp = fit_arm_splines(_arc(radius, sweep, n_points=n_points))
    lengths = np.full(5, radius * sweep / 6)
    S = slice_arm(sp, lengths)
    u = sp.parameter_at(np.concatenate([[0], np.cumsum(lengths)]))
    np.testing.assert_allclose(sp.arc_length(u)[:, 1:], np.broadcast_to(np.cumsum(lengths),
                                                                         (sp.n_frames, 5)),
                               atol=1e-6)
    assert S.shape == (sp.n_frames, 6, 2)
