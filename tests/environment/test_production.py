"""Chlorophyll, ice algae, light utilisation and NPP (thesis Sec 4.7.1, SPEC §8)."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.environment.light import (
    antoine_morel_cloud_factor,
    monthly_clear_sky_par,
)
from featherstar.environment.production import (
    ICE_CHLOROPHYLL,
    antoine_morel_chl_tot,
    chl_sat_out_of_range,
    ice_chlorophyll,
    ice_chlorophyll_climatology,
    light_utilisation_index,
    little_relative_light,
    monthly_npp,
    morel_npp,
)
from featherstar.errors import InputError


def test_reference_chl_tot():
    """Issue 3 acceptance: Chl_tot(0.3 mg m-3) = 36.2 mg m-2."""
    assert antoine_morel_chl_tot(0.3) == pytest.approx(36.2, abs=0.05)


def test_chl_validity_range_clip_and_flag():
    chl = np.array([0.001, 0.02, 1.0, 20.0, 50.0, np.nan])
    tot = antoine_morel_chl_tot(chl)
    assert tot[0] == pytest.approx(antoine_morel_chl_tot(0.02))
    assert tot[4] == pytest.approx(antoine_morel_chl_tot(20.0))
    assert np.isnan(tot[5])
    np.testing.assert_array_equal(chl_sat_out_of_range(chl),
                                  [True, False, False, False, True, False])
    unclipped = antoine_morel_chl_tot(chl, clip=False)
    assert unclipped[0] != tot[0]


def test_light_utilisation_index():
    assert light_utilisation_index() == pytest.approx(12 / 4.6 * 16 * 0.010)
    assert light_utilisation_index() == pytest.approx(0.41739, abs=1e-5)


def test_morel_npp_units():
    # 50 E m-2 d-1 x 36.2 mg m-2 (0.0362 g m-2) x 0.4174 = 0.755 g_C m-2 d-1
    assert morel_npp(50.0, 36.2) == pytest.approx(50 * 0.0362 * 0.41739, rel=1e-4)


def test_ice_chlorophyll_table_and_light():
    assert ice_chlorophyll_climatology(1) == 8.1
    assert ice_chlorophyll_climatology(2, "meiners") == 27.2
    assert little_relative_light(0.0) == 1.0
    assert little_relative_light(0.5) == pytest.approx(0.04 / 0.54)
    h = np.array([0.0, 0.04, 0.05, 0.5, np.nan])
    chl = ice_chlorophyll(h, 11)
    np.testing.assert_allclose(chl, [0, 0, 10.9 * 0.04 / 0.09, 10.9 * 0.04 / 0.54, 0])
    with pytest.raises(InputError, match="source"):
        ice_chlorophyll_climatology(1, "nobody")
    assert len(ICE_CHLOROPHYLL["saenz_arrigo"]) == 12


def test_ice_chlorophyll_by_month_coordinate():
    time = pd.date_range("2010-01-01", periods=12, freq="MS")
    h = xr.DataArray(np.full((12, 2, 2), 1.0), dims=("time", "y", "x"), coords={"time": time})
    chl = ice_chlorophyll(h, h["time"].dt.month)
    expected = np.asarray(ICE_CHLOROPHYLL["saenz_arrigo"]) * 0.04 / 1.04
    np.testing.assert_allclose(chl.isel(y=0, x=0).values, expected)


@settings(max_examples=100, deadline=None)
@given(a=st.floats(0.02, 20), b=st.floats(0.02, 20), par=st.floats(0, 80))
def test_npp_monotone_in_chlorophyll(a, b, par):
    lo, hi = sorted((a, b))
    assert morel_npp(par, antoine_morel_chl_tot(lo)) <= morel_npp(par, antoine_morel_chl_tot(hi))
    assert morel_npp(par, antoine_morel_chl_tot(lo)) >= 0


def _cube(nt=12, ny=50, nx=50, seed=1):
    rng = np.random.default_rng(seed)
    time = pd.date_range("2009-01-01", periods=nt, freq="MS")
    dims = ("time", "y", "x")
    coords = {"time": time}
    chl = xr.DataArray(rng.lognormal(-1.0, 1.0, (nt, ny, nx)), dims=dims, coords=coords,
                       name="chl_sat", attrs={"provenance": "test"})
    ice = xr.DataArray(rng.uniform(0.0, 2.5, (nt, ny, nx)), dims=dims, coords=coords,
                       name="ice_thickness")
    chl = chl.where(ice < 0.3)  # satellites see no chlorophyll under the ice
    cloud = xr.DataArray(rng.uniform(0.4, 1.0, (nt, ny, nx)), dims=dims, coords=coords,
                         name="cloud_fraction")
    lat = xr.DataArray(np.linspace(-85, -55, ny * nx).reshape(ny, nx), dims=("y", "x"))
    return chl, cloud, ice, lat


def test_monthly_npp_vectorised_cube_12_50_50():
    chl, cloud, ice, lat = _cube()
    ds = monthly_npp(chl, cloud, ice, lat)
    for name in ("par_clear", "cloud_factor", "par", "chl_tot", "chl_flag", "chl_ice",
                 "npp_ocean", "npp_ice", "npp"):
        assert ds[name].dims == ("time", "y", "x")
        assert "provenance" in ds[name].attrs
    for name in ("npp_ocean", "npp_ice", "npp"):
        assert ds[name].attrs["units"] == "g m-2 d-1"
    # ocean has priority, ice fills the rest
    ocean = chl.notnull()
    np.testing.assert_array_equal(ds.npp.values[ocean.values], ds.npp_ocean.values[ocean.values])
    np.testing.assert_array_equal(ds.npp.values[~ocean.values], ds.npp_ice.values[~ocean.values])
    assert np.all(ds.npp.values >= 0)
    # pointwise recomputation of a few cells with the scalar functions
    for t, j, i in [(0, 3, 7), (5, 40, 2), (11, 49, 49), (6, 0, 0)]:
        month = t + 1
        p, a = monthly_clear_sky_par(float(lat[j, i]), 2009, month)
        f = antoine_morel_cloud_factor(float(cloud[t, j, i]), a)
        par_e = p * f * 4.57e-6
        c = float(chl[t, j, i])
        if np.isfinite(c):
            expected = morel_npp(par_e, antoine_morel_chl_tot(c))
        else:
            expected = morel_npp(par_e, ice_chlorophyll(float(ice[t, j, i]), month))
        assert float(ds.npp[t, j, i]) == pytest.approx(expected, rel=2e-3, abs=1e-9)


def test_monthly_npp_dask_is_lazy_and_equal():
    chl, cloud, ice, lat = _cube(nt=12, ny=30, nx=30)
    eager = monthly_npp(chl, cloud, ice, lat)
    lazy = monthly_npp(chl.chunk({"time": 4, "y": 15}), cloud.chunk({"time": 4, "y": 15}),
                       ice.chunk({"time": 4, "y": 15}), lat)
    assert lazy.npp.chunks is not None
    assert lazy.npp.chunks[0] == (4, 4, 4)
    np.testing.assert_allclose(lazy.npp.values, eager.npp.values)


def test_polar_night_gives_zero_npp():
    chl, cloud, ice, lat = _cube(nt=12, ny=5, nx=5)
    lat = xr.full_like(lat, -85.0)
    ds = monthly_npp(chl, cloud, ice, lat)
    assert np.all(ds.npp.sel(time="2009-06").values == 0.0)
