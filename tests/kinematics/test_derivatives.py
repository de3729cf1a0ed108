"""Circular differences and smoothing (Eq 4.27-4.29) and the frame-rate replay."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from featherstar.kinematics import (
    circular_angle_average,
    circular_angular_rate,
    circular_central_difference,
    circular_moving_average,
    kinematics_from_angles,
)


def test_central_difference_of_a_sine():
    n, T = 200, 2.0
    t = np.arange(n) * T / n
    v = circular_central_difference(np.sin(2 * np.pi * t / T), T / n)
    np.testing.assert_allclose(v, 2 * np.pi / T * np.cos(2 * np.pi * t / T), atol=2e-3)


@given(st.lists(st.floats(-10, 10), min_size=8, max_size=40), st.integers(0, 4))
def test_moving_average_keeps_the_cycle_mean(values, passes):
    a = np.array(values)
    assert circular_moving_average(a, passes).mean() == pytest.approx(a.mean(), abs=1e-9)


def test_moving_average_attenuates_nyquist():
    a = np.array([1.0, -1.0] * 10)
    assert np.abs(circular_moving_average(a, 2)).max() == pytest.approx(1 / 9)


def test_angles_across_the_branch_cut():
    phi = np.pi - 0.05 + 0.1 * np.arange(12) / 12  # crosses +pi
    wrapped = (phi + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(circular_angular_rate(wrapped, 0.1)[1:-1], 0.1 / 12 / 0.1)
    smooth = circular_angle_average(wrapped, 2)
    np.testing.assert_allclose(np.cos(smooth[3:-3]), np.cos(phi[3:-3]), atol=1e-12)


def test_with_frame_rate_equals_recomputing():
    n = 20
    t = np.arange(n) / n
    angles = 0.5 * np.cos(2 * np.pi * t)[:, None] + np.linspace(0, -0.4, 8)[None, :]
    lengths = np.full(8, 0.01)
    k15 = kinematics_from_angles(angles, lengths, 1 / 15)
    k6 = kinematics_from_angles(angles, lengths, 1 / 6)
    r = k15.with_frame_rate(6)
    for name in ("velocity", "acceleration", "omega", "alpha"):
        np.testing.assert_allclose(getattr(r, name), getattr(k6, name), rtol=1e-12, atol=1e-15)
    assert r.period == pytest.approx(n / 6)
