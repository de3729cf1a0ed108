"""Suess flux, seabed energy, habitability and productivity statistics (Sec 4.7.2, SPEC §7-8)."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.environment.food import (
    annual_mean,
    habitability_threshold,
    is_habitable,
    productivity_statistics,
    seabed_energy,
    suess_carbon_flux,
    suess_flux_ratio,
)
from featherstar.errors import InputError


def test_suess_ratio_capped_at_1_above_33_2_m():
    """Issue 3 acceptance: the capped ratio is 1 above 33.2 m (crossover 33.11 m)."""
    z = np.array([0.0, 10.0, 33.0, 33.1])
    np.testing.assert_array_equal(suess_flux_ratio(z), 1.0)
    assert suess_flux_ratio(33.2) < 1.0
    assert suess_flux_ratio(33.2) == pytest.approx(1 / (0.0238 * 33.2 + 0.212))
    uncapped = suess_flux_ratio(z, suess_cap=False)
    assert np.all(uncapped[:3] > 1.0)
    assert suess_flux_ratio(500.0) == pytest.approx(1 / 12.112)


def test_habitability_threshold_55_25():
    """Issue 3 acceptance: π·0.142² = 0.0633 m², 3.5 cal d-1 -> 55.25 cal m-2 d-1."""
    assert np.pi * 0.142**2 == pytest.approx(0.0633, abs=1e-4)
    assert habitability_threshold() == pytest.approx(55.25, abs=0.01)
    assert habitability_threshold(0.142, 2.7 + 0.8) == habitability_threshold()
    with pytest.raises(InputError):
        habitability_threshold(0.0)


def test_seabed_energy_units():
    # 0.19 g_C m-2 d-1 at 500 m: 0.19/12.112 g -> x 1000 mg x 11.4 cal = 178.8 cal m-2 d-1
    assert seabed_energy(0.19, 500.0) == pytest.approx(0.19 / 12.112 * 11400)
    assert suess_carbon_flux(0.19, 10.0) == pytest.approx(0.19)
    e = seabed_energy(xr.DataArray([0.19]), xr.DataArray([500.0]))
    assert e.attrs["units"] == "cal m-2 d-1" and "Suess" in e.attrs["provenance"]


def test_negative_depth_is_an_input_error():
    with pytest.raises(InputError, match="positive down"):
        suess_flux_ratio(np.array([100.0, -5.0]))
    # NaN (land) is fine
    assert np.isnan(suess_flux_ratio(np.array([np.nan]))[0])


def test_is_habitable_and_depth_range():
    e = np.array([55.0, 55.3, 200.0, np.nan])
    np.testing.assert_array_equal(is_habitable(e), [False, True, True, False])
    depth = np.array([100.0, 100.0, 3000.0, 100.0])
    np.testing.assert_array_equal(is_habitable(e, depth=depth, depth_range=(0, 2000)),
                                  [False, True, False, False])
    with pytest.raises(InputError):
        is_habitable(e, depth_range=(0, 100))


@settings(max_examples=200, deadline=None)
@given(z1=st.floats(0, 11000), z2=st.floats(0, 11000), npp=st.floats(0, 5))
def test_flux_decreases_with_depth(z1, z2, npp):
    lo, hi = sorted((z1, z2))
    assert suess_carbon_flux(npp, hi) <= suess_carbon_flux(npp, lo)
    assert 0 <= suess_carbon_flux(npp, lo) <= npp
    if lo > 33.2 and hi > lo + 1e-6 and npp > 0:
        assert suess_flux_ratio(hi) < suess_flux_ratio(lo)


def _monthly(years=3, ny=4, nx=5):
    time = pd.date_range(f"{2003}-01-01", periods=12 * years, freq="MS")
    base = np.linspace(20.0, 120.0, ny * nx).reshape(ny, nx)
    scale = np.repeat(np.array([1.0, 0.5, 1.5])[:years], 12)
    data = scale[:, None, None] * base[None]
    e = xr.DataArray(data, dims=("time", "y", "x"), coords={"time": time},
                     attrs={"units": "cal m-2 d-1", "provenance": "test"})
    lat = xr.DataArray(np.linspace(-75, -55, ny * nx).reshape(ny, nx), dims=("y", "x"))
    ocean = xr.DataArray(np.ones((ny, nx), bool), dims=("y", "x"))
    ocean[0, 0] = False
    return e, lat, ocean, base


def test_annual_mean():
    e, *_ = _monthly()
    a = annual_mean(e)
    assert a.dims == ("year", "y", "x")
    np.testing.assert_array_equal(a["year"].values, [2003, 2004, 2005])
    assert "annual mean" in a.attrs["provenance"]


def test_productivity_statistics():
    e, lat, ocean, base = _monthly()
    st_ = productivity_statistics(e, ocean, lat)
    thr = habitability_threshold()
    ok = ocean.values
    for k, scale in enumerate([1.0, 0.5, 1.5]):
        expected = ((scale * base >= thr) & ok).sum() / ok.sum()
        assert float(st_.habitable_share[k]) == pytest.approx(expected)
        south = ok & (lat.values <= -60)
        expected_s = ((scale * base >= thr) & south).sum() / south.sum()
        assert float(st_.habitable_share_south_of_60[k]) == pytest.approx(expected_s)
    counts = sum(((s * base >= thr) & ok).astype(int) for s in (1.0, 0.5, 1.5))
    np.testing.assert_array_equal(st_.years_habitable.values, counts)
    np.testing.assert_allclose(st_.seabed_energy_max.values[ok], 1.5 * base[ok])
    np.testing.assert_allclose(st_.seabed_energy_min.values[ok], 0.5 * base[ok])
    np.testing.assert_allclose(st_.seabed_energy_mean.values[ok], base[ok])
    assert np.isnan(st_.seabed_energy_mean.values[0, 0])
    assert st_.attrs["most_productive_year"] == 2005
    assert st_.attrs["least_productive_year"] == 2004
    for name in st_.data_vars:
        assert "provenance" in st_[name].attrs


def test_productivity_statistics_lazy():
    e, lat, ocean, _ = _monthly()
    eager = productivity_statistics(e, ocean, lat)
    lazy = productivity_statistics(e.chunk({"time": 12}), ocean, lat)
    assert lazy.seabed_energy_max.chunks is not None
    np.testing.assert_allclose(lazy.habitable_share.values, eager.habitable_share.values)
