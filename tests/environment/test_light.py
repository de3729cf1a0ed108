"""Solar position, clear-sky PAR (Frouin et al. 1989) and the cloud factor (SPEC §8)."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.environment import light
from featherstar.environment.light import (
    antoine_morel_cloud_factor,
    clear_sky_par_table,
    cloud_factor,
    daily_clear_sky_par,
    earth_sun_distance_ratio,
    frouin_clear_sky_par,
    monthly_clear_sky_par,
    noon_solar_elevation,
    par_to_einstein,
    solar_zenith_angle,
    spencer_declination,
    spencer_equation_of_time,
    sunset_hour_angle,
)


def test_reference_daily_par_65s_21_january():
    """Issue 3 acceptance: 12.28 MJ m-2 d-1 at 65°S on 21 January (±1 %)."""
    value = daily_clear_sky_par(-65.0, 21) / 1e6
    assert value == pytest.approx(12.28, rel=0.01)


def test_reference_cloud_factor():
    """Issue 3 acceptance: f(c = 0.8, α = 45.09°) = 0.644."""
    assert antoine_morel_cloud_factor(0.8, 45.09) == pytest.approx(0.644, abs=5e-4)
    assert cloud_factor is antoine_morel_cloud_factor


def test_noon_elevation_of_the_reference_day():
    assert noon_solar_elevation(-65.0, 21) == pytest.approx(45.09, abs=0.02)


def test_cloud_factor_ceiling_and_bounds():
    assert antoine_morel_cloud_factor(0.0, 60.0) == pytest.approx(0.95)
    c = np.linspace(0, 1, 11)[:, None]
    alpha = np.linspace(-20, 90, 12)[None, :]
    f = antoine_morel_cloud_factor(c, alpha)
    assert f.shape == (11, 12)
    assert np.all((f >= 0) & (f <= 0.95))
    # more cloud -> less light
    assert np.all(np.diff(f, axis=0) <= 0)


@pytest.mark.parametrize("mu", [1.0, 0.5, 0.2])
def test_frouin_par_against_the_published_formula(mu):
    """Frouin et al. (1989) Eq 6 written out with its Table 1 PAR coefficients (V = 23 km,
    U_v = 2 g cm-2, U_o = 0.35 atm-cm, r = 0.066) on 3 April (d ≈ d0): SPEC §8's fixes."""
    day = 93
    d2 = earth_sun_distance_ratio(day) ** 2
    expected = (531.2 / d2 * mu * np.exp(-(0.068 + 0.379 / 23.0) / mu)
                / (1.0 - 0.066 * (0.117 + 0.493 / 23.0))
                * np.exp(-0.002 * (2.0 / mu) ** 0.87) * np.exp(-0.052 * (0.35 / mu) ** 0.99))
    assert frouin_clear_sky_par(mu, day) == pytest.approx(expected, rel=1e-12)
    # an overhead sun gives ~90 % of the PAR at the top of the atmosphere, not ~0 (ozone
    # 350) nor more than it (reflectance 6.6)
    assert 0.85 < frouin_clear_sky_par(1.0, day) * d2 / 531.2 < 0.95


def test_earth_sun_distance_eq_4_89():
    assert earth_sun_distance_ratio(4) == pytest.approx(1 - 0.01672)
    assert earth_sun_distance_ratio(4 + 365.25 / 2) == pytest.approx(1 + 0.01672, abs=1e-5)


def test_declination_and_equation_of_time():
    assert np.rad2deg(spencer_declination(172)) == pytest.approx(23.44, abs=0.1)
    assert np.rad2deg(spencer_declination(355)) == pytest.approx(-23.44, abs=0.1)
    # equation of time: about +16.4 min early November, about -14.2 min mid-February
    assert spencer_equation_of_time(307) == pytest.approx(16.4, abs=0.3)
    assert spencer_equation_of_time(42) == pytest.approx(-14.2, abs=0.3)


def test_zenith_at_solar_noon_matches_noon_elevation():
    doy = 21
    lon = 30.0
    utc_noon = 12.0 - lon / 15.0 - spencer_equation_of_time(doy) / 60.0
    z = solar_zenith_angle(-65.0, lon, doy, utc_noon)
    assert 90.0 - z == pytest.approx(noon_solar_elevation(-65.0, doy), abs=0.02)


def test_polar_night_and_polar_day():
    dec_june = spencer_declination(172)
    assert sunset_hour_angle(-80.0, dec_june) == 0.0
    assert sunset_hour_angle(-80.0, -dec_june) == pytest.approx(np.pi)
    assert daily_clear_sky_par(-80.0, 172) == 0.0
    assert daily_clear_sky_par(-90.0, 355) > 0.0


def test_quadrature_converged():
    lat = np.array([-89.0, -75.0, -65.0, -60.0, 0.0])
    a = daily_clear_sky_par(lat, 80, n_nodes=48)
    b = daily_clear_sky_par(lat, 80, n_nodes=400)
    np.testing.assert_allclose(a, b, rtol=1e-5)


def test_daily_par_equals_dense_integral_of_instantaneous():
    doy, lat = 21, -65.0
    omega = np.linspace(-np.pi, np.pi, 200_001)
    dec = spencer_declination(doy)
    cz = np.sin(np.deg2rad(lat)) * np.sin(dec) + np.cos(np.deg2rad(lat)) * np.cos(dec) * np.cos(
        omega)
    dense = np.trapezoid(frouin_clear_sky_par(cz, doy), omega) * 86400 / (2 * np.pi)
    assert daily_clear_sky_par(lat, doy) == pytest.approx(dense, rel=1e-6)


def test_daily_par_is_vectorised_over_lat_and_day():
    lat = np.linspace(-90, -55, 50)[:, None]
    doy = np.arange(1, 366)[None, :]
    grid = daily_clear_sky_par(lat, doy)
    assert grid.shape == (50, 365)
    for i, j in [(0, 0), (10, 100), (49, 364), (25, 200)]:
        assert grid[i, j] == pytest.approx(daily_clear_sky_par(lat[i, 0], doy[0, j]))


def test_monthly_mean_is_mean_of_days():
    par, alpha = monthly_clear_sky_par(np.array([-65.0, -75.0]), 2010, 1)
    days = np.arange(1, 32)
    expected = daily_clear_sky_par(np.array([[-65.0], [-75.0]]), days).mean(axis=1)
    np.testing.assert_allclose(par, expected, rtol=1e-12)
    assert np.all((alpha > 30) & (alpha < 50))
    # a leap year shifts days after February
    p_leap, _ = monthly_clear_sky_par(-65.0, 2012, 3)
    p_common, _ = monthly_clear_sky_par(-65.0, 2011, 3)
    assert p_leap != p_common


def test_table_reuses_months_and_matches_direct():
    lats, par, alpha = clear_sky_par_table([2003, 2004, 2003], [1, 1, 7],
                                           latitude_range=(-90, -50), latitude_step=1.0)
    assert par.shape == (3, lats.size)
    direct, _ = monthly_clear_sky_par(lats, 2003, 7)
    np.testing.assert_allclose(par[2], direct)
    assert par[2, 0] == 0.0  # the pole in July


def test_par_to_einstein():
    assert par_to_einstein(1e6) == pytest.approx(4.57)
    assert light.EINSTEIN_PER_JOULE == 4.57e-6


def test_clear_sky_fields_interpolation_accuracy():
    from featherstar.environment.production import clear_sky_fields

    lat = xr.DataArray(np.linspace(-89.9, -50.1, 400).reshape(20, 20), dims=("y", "x"))
    time = xr.DataArray(pd.date_range("2010-01-01", periods=12, freq="MS"), dims="time")
    par, alpha = clear_sky_fields(lat, time)
    assert par.dims == ("time", "y", "x")
    assert par.attrs["units"] == "J m-2 d-1" and "Frouin" in par.attrs["provenance"]
    exact, _ = monthly_clear_sky_par(lat.values, 2010, 1)
    np.testing.assert_allclose(par.isel(time=0).values, exact, rtol=2e-3)
    lazy, _ = clear_sky_fields(lat.chunk({"y": 10}), time)
    assert lazy.chunks is not None
    np.testing.assert_allclose(lazy.values, par.values)


@settings(max_examples=200, deadline=None)
@given(lat=st.floats(-90, 90), doy=st.integers(1, 366))
def test_par_nonnegative_and_zero_in_polar_night(lat, doy):
    e = daily_clear_sky_par(lat, doy, 366)
    assert np.isfinite(e) and e >= 0.0
    if sunset_hour_angle(lat, spencer_declination(doy, 12.0, 366)) == 0.0:
        assert e == 0.0
    # never more than the top-of-atmosphere PAR over 24 h
    assert e <= 531.2 / 0.983**2 * 86400


@settings(max_examples=100, deadline=None)
@given(cz=st.floats(-1, 1), doy=st.integers(1, 365))
def test_instantaneous_par_bounds(cz, doy):
    i = frouin_clear_sky_par(cz, doy)
    assert 0.0 <= i <= 531.2 / (1 - 0.01672) ** 2
    if cz <= 0:
        assert i == 0.0


@pytest.mark.parametrize("lat,lon,stamp", [
    (-65.0, 0.0, "2010-01-21T12:00"), (-70.0, -60.0, "2015-11-03T17:30"),
    (-75.0, 170.0, "2012-03-01T02:00"), (-60.0, 90.0, "2018-12-21T06:00"),
])
def test_solar_elevation_cross_check_with_pysolar(lat, lon, stamp):
    """The thesis used pysolar; NOAA/Spencer agrees within the series' ~0.3° accuracy."""
    import datetime as dt

    solar = pytest.importorskip("pysolar.solar")
    when = dt.datetime.fromisoformat(stamp).replace(tzinfo=dt.UTC)
    doy = when.timetuple().tm_yday
    ndays = 366 if pd.Timestamp(when.date()).is_leap_year else 365
    ours = 90.0 - solar_zenith_angle(lat, lon, doy, when.hour + when.minute / 60, ndays)
    assert ours == pytest.approx(solar.get_altitude(lat, lon, when), abs=0.35)
