"""Issue 8, item 3: an environment is validated by its values, not only by its names."""

import numpy as np
import pytest

from featherstar.dispersal import simulate
from featherstar.dispersal.scenario import Scenario
from featherstar.environment.contract import VALUE_RANGES, validate_environment
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError


@pytest.fixture(scope="module")
def env():
    return synthetic_environment(resolution=25_000.0, half_width=500_000.0,
                                 current=(0.02, 0.0), tidal_speed=0.05)


def _with(env, name, value, cell=(3, 7)):
    bad = env.copy(deep=True)
    data = np.array(bad[name].values, dtype=float)
    data[(..., *cell)] = value
    bad[name] = bad[name].copy(data=data)
    return bad


@pytest.mark.parametrize("name,value,kind", [
    ("current_x", np.nan, "NaN or infinite"),
    ("current_y", np.inf, "NaN or infinite"),
    ("current_x", 1e6, "outside [-5, 5] m s-1"),
    ("tidal_speed", -0.1, "outside [0, 5] m s-1"),
    ("tidal_speed", np.nan, "NaN or infinite"),
    ("tidal_axis", 100.0, "outside"),
    ("depth", -50.0, "outside [0, 11000] m"),
    ("seabed_energy_max", np.inf, "NaN or infinite"),
    ("seabed_energy_mean", -1.0, "outside"),
    ("lat", np.nan, "NaN or infinite"),
    ("lat", -91.0, "outside [-90, 90]"),
    ("lon", np.inf, "NaN or infinite"),
])
def test_bad_values_are_refused_with_variable_count_and_cell(env, name, value, kind):
    with pytest.raises(InputError) as err:
        validate_environment(_with(env, name, value), source="ENV.nc")
    text = str(err.value)
    assert text.startswith(f"ENV.nc: {name}: 1 of ") and kind in text
    assert "first at y=3, x=7" in text and "featherstar env" in text


def test_land_may_hold_nan(env):
    land = env.copy(deep=True)
    ocean = land["ocean"].values.copy()
    ocean[0, 0] = False
    land["ocean"] = land["ocean"].copy(data=ocean)
    for name in ("current_x", "depth", "tidal_speed", "seabed_energy_max"):
        land = _with(land, name, np.nan, cell=(0, 0))
    validate_environment(land)                  # NaN on land is the convention


def test_nan_current_no_longer_colonises_the_world(env):
    """The reported case: a NaN current colonised every cell; now refused before the run."""
    with pytest.raises(InputError, match="current_x: 1 of"):
        simulate(_with(env, "current_x", np.nan), Scenario(origins=((-90.0, 0.0),), years=5))


def test_every_engine_variable_has_a_range():
    from featherstar.environment.contract import DISPERSAL_VARIABLES

    assert set(DISPERSAL_VARIABLES) - {"ocean"} <= set(VALUE_RANGES)
