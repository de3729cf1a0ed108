"""Tests of featherstar.seawater (thesis Sec 4.3.1, Tab 5.6; SPEC §1)."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.errors import InputError
from featherstar.seawater import (
    METHODS,
    SeawaterProperties,
    iapws85_water_viscosity,
    kuder2011_density,
    kuder2011_specific_volume,
    kuder2011_viscosity,
    laliberte_nacl_viscosity,
    seawater_properties,
    sharqawy2010_viscosity,
    sharqawy2010_water_viscosity,
    teos10_density,
)

ANTARCTIC = (-1.84, 2.70, 0.0344)
CANADIAN = (10.0, 0.1, 0.0344)


# --- Tab 5.6, to every printed digit ------------------------------------------------------

@pytest.mark.parametrize(
    "condition, density, mu, nu",
    [(ANTARCTIC, 1026.66, "1.860e-03", "1.812e-06"),
     (CANADIAN, 1024.70, "1.321e-03", "1.289e-06")],
    ids=["antarctic", "canadian"],
)
def test_tab_5_6_reproduced(condition, density, mu, nu):
    props = seawater_properties(*condition)
    assert props.method == "kuder2011"
    assert round(props.density, 2) == density
    assert f"{props.dynamic_viscosity:.3e}" == mu
    assert f"{props.kinematic_viscosity:.3e}" == nu


def test_tab_5_6_needs_spec_fixes():
    """The printed -x*D sign would miss Tab 5.6 by far: the SPEC fix is load-bearing."""
    t, p, x = ANTARCTIC
    v = kuder2011_specific_volume(t, p, x)
    d = -2.5166 + 0.0111766 * (t + 273.15) - 0.170552e-4 * (t + 273.15) ** 2
    assert abs(1000.0 / (v - 2 * x * d) - 1026.66) > 10.0


def test_pure_water_density_in_iapws_misses_tab_5_6():
    """Only the seawater density fed into IAPWS-85 gives the thesis's 1.860e-3 (SPEC §1)."""
    mu_pure = kuder2011_viscosity(*ANTARCTIC, water_density="pure")
    assert f"{mu_pure:.3e}" != "1.860e-03"
    assert 1.05 < mu_pure / kuder2011_viscosity(*ANTARCTIC) < 1.07
    with pytest.raises(InputError, match="water_density"):
        kuder2011_viscosity(*ANTARCTIC, water_density="brine")


# --- Pure-water cross-checks --------------------------------------------------------------

@pytest.mark.parametrize("t, rho", [(0.0, 999.84), (4.0, 999.97), (20.0, 998.21)])
def test_kuder2011_pure_water_density(t, rho):
    assert kuder2011_density(t, 0.1, 0.0) == pytest.approx(rho, rel=5e-4)


def test_iapws85_pure_water_viscosity_20c():
    # IAPWS: 1001.6 uPa s at 20 degC, 0.1 MPa (density 998.21 kg m-3).
    assert iapws85_water_viscosity(20.0, 998.21) == pytest.approx(1.0016e-3, rel=5e-4)


def test_sharqawy_pure_water_viscosity_20c():
    assert sharqawy2010_water_viscosity(20.0) == pytest.approx(1.0016e-3, rel=2e-3)
    assert sharqawy2010_viscosity(20.0, 0.0) == sharqawy2010_water_viscosity(20.0)


def test_laliberte_vanishes_smoothly_at_zero_salinity():
    # At w = 0 the solute term carries no weight in Eq 4.43: mixture = pure water.
    rho = kuder2011_density(15.0, 0.1, 0.0)
    assert kuder2011_viscosity(15.0, 0.1, 0.0) == pytest.approx(
        iapws85_water_viscosity(15.0, rho), rel=1e-12)
    assert laliberte_nacl_viscosity(15.0, 0.0) > 0.0


def test_teos10_standard_ocean_density():
    # SA = 35.16504 g/kg (SP 35), 0 degC, 0 dbar: 1028.106 kg m-3 (TEOS-10).
    assert teos10_density(0.0, 0.0, 0.035) == pytest.approx(1028.106, abs=0.01)


# --- teos10 versus kuder2011 -------------------------------------------------------------

def _relative_difference(condition):
    k = seawater_properties(*condition, method="kuder2011")
    t = seawater_properties(*condition, method="teos10")
    return (t.density / k.density - 1.0, t.dynamic_viscosity / k.dynamic_viscosity - 1.0)


def test_teos10_denser_and_more_viscous_antarctic():
    d_rho, d_mu = _relative_difference(ANTARCTIC)
    assert 0.001 < d_rho < 0.003  # measured +0.23 %
    assert 0.08 < d_mu < 0.10  # measured +9.1 %


def test_teos10_denser_and_more_viscous_canadian():
    d_rho, d_mu = _relative_difference(CANADIAN)
    assert 0.001 < d_rho < 0.003  # measured +0.18 %
    assert 0.05 < d_mu < 0.065  # measured +5.6 %


# --- Result object ------------------------------------------------------------------------

def test_result_is_frozen_dataclass_with_floats():
    props = seawater_properties(*ANTARCTIC)
    assert isinstance(props, SeawaterProperties)
    with pytest.raises(dataclasses.FrozenInstanceError):
        props.density = 1.0
    d = props.as_dict()
    assert set(d) == {"density", "dynamic_viscosity", "kinematic_viscosity"}
    assert all(type(v) is float for v in d.values())
    assert d["kinematic_viscosity"] == pytest.approx(d["dynamic_viscosity"] / d["density"])


@pytest.mark.parametrize("method", METHODS)
def test_broadcasting(method):
    t = np.array([[-1.0], [5.0], [20.0]])
    x = np.array([0.0, 0.01, 0.03, 0.04])
    props = seawater_properties(t, 1.5, x, method=method)
    for value in props.as_dict().values():
        assert value.shape == (3, 4)
        assert not value.flags.writeable
    single = seawater_properties(5.0, 1.5, 0.03, method=method)
    assert props.density[1, 2] == pytest.approx(single.density, rel=1e-14)
    assert props.dynamic_viscosity[1, 2] == pytest.approx(single.dynamic_viscosity, rel=1e-14)


def test_array_of_one_element_stays_array():
    props = seawater_properties([10.0], 0.1, 0.0344)
    assert isinstance(props.density, np.ndarray) and props.density.shape == (1,)


# --- Properties ---------------------------------------------------------------------------

temperatures = st.floats(-2.0, 40.0)
pressures = st.floats(0.0, 30.0)
methods = st.sampled_from(METHODS)


@settings(max_examples=200, deadline=None)
@given(temperatures, pressures, st.floats(0.0, 0.25), st.floats(0.001, 0.01), methods)
def test_density_increases_with_salinity(t, p, x, dx, method):
    x = min(x, 0.041 - dx) if method == "teos10" else x
    lo = seawater_properties(t, p, x, method=method).density
    hi = seawater_properties(t, p, x + dx, method=method).density
    assert hi > lo


# dp ≤ 4 MPa keeps p + dp within kuder2011's validity (≤ 34.3 MPa, Rowe & Chou 1970)
@settings(max_examples=200, deadline=None)
@given(temperatures, pressures, st.floats(0.0, 0.042), st.floats(0.1, 4.0), methods)
def test_density_increases_with_pressure(t, p, x, dp, method):
    lo = seawater_properties(t, p, x, method=method).density
    hi = seawater_properties(t, p + dp, x, method=method).density
    assert hi > lo


@settings(max_examples=200, deadline=None)
@given(st.floats(-2.0, 39.0), pressures, st.floats(0.0, 0.042), st.floats(0.1, 1.0), methods)
def test_viscosity_decreases_with_temperature(t, p, x, dt, method):
    cold = seawater_properties(t, p, x, method=method)
    warm = seawater_properties(t + dt, p, x, method=method)
    assert warm.dynamic_viscosity < cold.dynamic_viscosity
    assert warm.kinematic_viscosity < cold.kinematic_viscosity


@settings(max_examples=100, deadline=None)
@given(st.floats(-2.0, 39.0), pressures, st.floats(0.0, 0.26), st.floats(0.1, 1.0))
def test_kuder2011_viscosity_decreases_with_temperature_brines(t, p, x, dt):
    assert kuder2011_viscosity(t + dt, p, x) < kuder2011_viscosity(t, p, x)


# --- Input validation ---------------------------------------------------------------------

@pytest.mark.parametrize(
    "kwargs, variable",
    [({"temperature": -2.1}, "temperature"),
     ({"temperature": 40.5}, "temperature"),
     ({"temperature": np.nan}, "temperature"),
     ({"temperature": [5.0, 45.0]}, "temperature"),
     ({"temperature": "warm"}, "temperature"),
     ({"pressure": -0.01}, "pressure"),
     ({"pressure": np.inf}, "pressure"),
     ({"pressure": np.nan}, "pressure"),
     ({"salinity": -0.001}, "salinity"),
     ({"salinity": 0.27}, "salinity"),
     ({"salinity": np.nan}, "salinity"),
     ({"salinity": 34.4}, "salinity")],
)
def test_out_of_range_raises(kwargs, variable):
    args = dict(zip(("temperature", "pressure", "salinity"), CANADIAN, strict=True))
    args.update(kwargs)
    with pytest.raises(InputError) as info:
        seawater_properties(**args)
    assert info.value.variable == variable
    assert variable in str(info.value)
    assert info.value.fix


def test_teos10_salinity_limit():
    seawater_properties(10.0, 0.1, 0.1, method="kuder2011")
    with pytest.raises(InputError, match="salinity"):
        seawater_properties(10.0, 0.1, 0.1, method="teos10")


def test_unknown_method_names_valid_methods():
    with pytest.raises(InputError) as info:
        seawater_properties(*CANADIAN, method="unesco")
    message = str(info.value)
    assert "method" in message and "unesco" in message
    assert all(m in message for m in METHODS)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(InputError, match="broadcast"):
        seawater_properties(np.zeros(3), 0.1, np.zeros(4) + 0.03)


@pytest.mark.parametrize("method", ["kuder2011", "teos10"])
def test_boundaries_are_inclusive(method):
    """The ends of each valid range give finite, physical values; a step beyond is refused."""
    from featherstar.seawater.properties import (
        PRESSURE_RANGE,
        SALINITY_RANGE,
        TEMPERATURE_RANGE,
    )

    t, p, s = TEMPERATURE_RANGE, PRESSURE_RANGE[method], SALINITY_RANGE[method]
    corners = np.array(np.meshgrid(t, p, s)).reshape(3, -1)
    props = seawater_properties(*corners, method=method)
    assert np.all(np.isfinite(props.density)) and np.all(np.isfinite(props.dynamic_viscosity))
    assert np.all((props.density > 950) & (props.density < 1250))
    assert np.all((props.dynamic_viscosity > 2e-4) & (props.dynamic_viscosity < 1e-2))
    for bad in ((t[0] - 1e-6, p[0], s[0]), (t[1], p[1] + 1e-6, s[0]), (t[0], p[0], s[1] + 1e-6)):
        with pytest.raises(InputError):
            seawater_properties(*bad, method=method)
