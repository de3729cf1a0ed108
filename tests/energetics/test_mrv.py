"""MRV fit (SPEC §6) on Tab 5.7 and on analytic data."""

import numpy as np
import pytest

from featherstar.energetics import maximum_range_velocity, oxygen_consumption_to_cal_per_day
from featherstar.errors import InputError

# Tab 5.7 columns as printed (v, u in mm s-1, E in cal h-1)
TAB_5_7_V = [3.7, 7.6, 11.5, 15.2, 18.9, 22.5, 26.0, 29.4, 32.9, 36.3]
TAB_5_7_U = [12.3, 18.5, 23.2, 27.3, 31.3, 34.8, 38.1, 41.4, 44.6, 47.8]
TAB_5_7_E = [5.2, 6.9, 8.9, 11.2, 13.9, 17.0, 20.5, 24.4, 28.7, 33.6]


def test_mrv_on_tab_5_7_reproduces_thesis():
    r = maximum_range_velocity(np.array(TAB_5_7_V) / 1e3, np.array(TAB_5_7_U) / 1e3,
                               TAB_5_7_E, 5.57)
    assert r.v_mrv * 1e3 == pytest.approx(17.59, rel=0.005)
    assert r.energy_mrv == pytest.approx(12.35, rel=0.005)
    assert r.u_mrv * 1e3 == pytest.approx(28.96, rel=0.005)
    assert r.cot_vertical == pytest.approx(35.0, rel=0.005)
    assert r.cot_horizontal == pytest.approx(21.3, rel=0.005)
    # the discrete minimum of E/v lies next to the MRV
    assert TAB_5_7_V[r.discrete_min_index] == pytest.approx(18.9)


def test_mrv_recovers_exact_exponential():
    v = np.linspace(0.005, 0.04, 8)
    E = np.exp(1.2 + 60.0 * v)
    u = 2.0 * v + 0.01
    r = maximum_range_velocity(v, u, E, 5.0)
    assert r.v_mrv == pytest.approx(1 / 60.0)
    assert r.energy_mrv == pytest.approx(np.exp(2.2))
    assert r.u_mrv == pytest.approx(2 / 60.0 + 0.01)
    # E/v is minimal at the MRV
    grid = np.linspace(0.005, 0.05, 2001)
    assert grid[np.argmin(np.exp(1.2 + 60 * grid) / grid)] == pytest.approx(r.v_mrv, abs=3e-5)


def test_mrv_rejects_decreasing_energy():
    with pytest.raises(InputError):
        maximum_range_velocity([0.01, 0.02], [0.02, 0.03], [5.0, 4.0], 5.0)


def test_oxygen_conversion():
    assert oxygen_consumption_to_cal_per_day(0.01, 5.0) == pytest.approx(0.01 * 5 * 3.3 * 24)
