"""The packaged observations and the observed default fields (MODIS chlorophyll, NSIDC ice
edge, ASPeCt thickness): the packing script reproduces the shipped files, the pure models on
analytic cases, the fields on a coarse grid."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from featherstar.environment import observed, packing
from featherstar.environment.default_fields import monthly_time
from featherstar.environment.grid import polar_stereographic_grid
from featherstar.errors import InputError

RAW = Path(__file__).resolve().parents[2].parent / "shared" / "data"
needs_raw = pytest.mark.skipif(not (RAW / "neo_modis_chl").is_dir(),
                               reason="the raw observations (../shared/data) are not here")
PACKED = (packing.NEO_FILE, packing.EDGE_FILE, packing.ASPECT_FILE, packing.LICENCE_FILE)


# --------------------------------------------------------------------------------------------
# The packed files
# --------------------------------------------------------------------------------------------
@needs_raw
def test_packing_script_reproduces_the_packaged_files_bit_for_bit(tmp_path):
    written = packing.pack_observations(RAW, tmp_path)
    assert sorted(p.name for p in written) == sorted(PACKED)
    for name in PACKED:
        assert (tmp_path / name).read_bytes() == (packing.PACKED_DIR / name).read_bytes(), name


@needs_raw
def test_packing_script_command_line(tmp_path, capsys):
    assert packing.main([str(RAW), "--out", str(tmp_path)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert packing.main([str(tmp_path / "nowhere"), "--out", str(tmp_path / "x")]) == 2
    assert "raw observation file not found" in capsys.readouterr().out


def test_packaged_files_are_small_and_carry_citation_and_licence():
    total = sum((packing.PACKED_DIR / n).stat().st_size for n in PACKED)
    assert total <= 15e6
    for name in (packing.NEO_FILE, packing.EDGE_FILE):
        with xr.open_dataset(packing.PACKED_DIR / name) as ds:
            for key in ("source", "citation", "licence", "packing"):
                assert ds.attrs[key], (name, key)
            assert f"version {packing.PACKING_VERSION}" in ds.attrs["packing"]
    text = (packing.PACKED_DIR / packing.ASPECT_FILE).read_text()
    assert "# citation: Worby" in text and "# licence:" in text
    notes = (packing.PACKED_DIR / packing.LICENCE_FILE).read_text()
    assert "GPL-3" in notes and "NASA open data" in notes and "MIT" in notes


def test_packed_chlorophyll_decodes_the_neo_palette():
    chl = observed.read_packed_chlorophyll()
    assert chl.dims == ("time", "lat", "lon") and chl.sizes["lon"] == 3600
    assert float(chl["lat"].max()) < -47.0 and float(chl["lat"].min()) > -90.0
    assert chl.sizes["time"] == 12
    values = chl.values[np.isfinite(chl.values)]
    # NEO's palette: 0.01 ... 65 mg m-3 (the fit gives 67.9 at index 254)
    assert 0.01 <= values.min() < 0.05 and 5.0 < values.max() <= 68.0
    # January 2015 holds the Southern Ocean summer (open-water pixels south of 60 S)
    jan = chl.sel(time="2015-01-01")
    assert np.isfinite(jan.sel(lat=slice(-60, -75)).values).mean() > 0.2


def test_packed_ice_edge_matches_the_raw_readme_checks():
    edge = observed.read_packed_ice_edge().sel(year=slice(2003, 2018))
    # README of the raw folder: mean 69.2 S in February, 60.9 S in September
    assert float(edge.sel(month=2).mean()) == pytest.approx(-69.2, abs=0.1)
    assert float(edge.sel(month=9).mean()) == pytest.approx(-60.9, abs=0.1)


# --------------------------------------------------------------------------------------------
# Pure models on analytic cases
# --------------------------------------------------------------------------------------------
def _chl(values, months, year=2015):
    time = pd.to_datetime([f"{year}-{m:02d}-01" for m in months])
    return xr.DataArray(np.asarray(values, float), dims=("time", "lat", "lon"),
                        coords={"time": time, "lat": np.arange(values.shape[1]) * -0.1 - 60,
                                "lon": np.arange(values.shape[2]) * 0.1})


def test_climatology_averages_repeated_months_and_fills_from_neighbouring_months():
    a = np.full((3, 4, 5), np.nan)
    a[0] = 1.0          # January (year 1)
    a[1] = 3.0          # January (year 2)
    a[1, 0, 0] = np.nan  # one January seen once only
    a[2] = 5.0          # March
    clim = observed.chlorophyll_climatology(_chl(a, [1, 1, 3]))
    assert clim.sel(month=1).values[1, 1] == pytest.approx(2.0)
    assert clim.sel(month=1).values[0, 0] == pytest.approx(1.0)
    # February has no month: the mean of January and March
    assert clim.sel(month=2).values[2, 2] == pytest.approx((2.0 + 5.0) / 2)
    # December: from November (none) and January
    assert clim.sel(month=12).values[2, 2] == pytest.approx(2.0)
    # June: no neighbour month, no neighbour pixel
    assert np.isnan(clim.sel(month=6).values).all()


def test_climatology_spatial_fill_needs_three_of_eight_neighbours():
    a = np.full((1, 5, 5), np.nan)
    a[0, 1, 1:4] = 2.0   # three neighbours above the centre (2, 2)
    a[0, 4, 0] = 7.0     # a lone pixel: its neighbours see one value only
    clim = observed.chlorophyll_climatology(_chl(a, [7]))
    july = clim.sel(month=7).values
    assert july[2, 2] == pytest.approx(2.0)
    assert np.isnan(july[3, 1]) or july[3, 1] == pytest.approx(7.0)  # 1 or 2 neighbours only
    assert np.isnan(july[4, 2])


def test_edge_at_longitudes_is_linear_and_periodic():
    lon = np.arange(-180, 180)
    edge = -60.0 - 0.01 * (lon + 180)  # -60 at -180 ... -63.59 at 179
    got = observed.edge_at_longitudes(edge, lon, np.array([-180.0, 0.5, 179.5, 540.0]))
    np.testing.assert_allclose(got, [-60.0, -61.805, (-63.59 - 60.0) / 2, -60.0])  # 540 = -180
    gappy = edge.copy()
    gappy[10:20] = np.nan
    np.testing.assert_allclose(observed.edge_at_longitudes(gappy, lon, lon), edge, atol=1e-9)


def test_ice_cover_from_edge():
    lat = np.array([-59.0, -60.0, -60.5, -61.0, -65.0])
    cover = observed.ice_cover_from_edge(lat, -60.0, width=1.0)
    np.testing.assert_allclose(cover, [0.0, 0.15, 0.575, 1.0, 1.0])


def test_aspect_thickness_by_sector_and_season():
    table = observed.read_aspect_table()
    lon = np.array([-50.0, 0.0, 60.0, 120.0, 170.0, -170.0, -100.0])
    jan = observed.aspect_thickness(lon, 1, table)
    names = ["Weddell W", "Weddell E", "Indian", "West Pacific", "Ross", "Ross",
             "Bellingshausen-Amundsen"]
    np.testing.assert_allclose(jan, [table[(n, "summer")] for n in names])
    assert observed.aspect_thickness(np.array([-50.0]), 7, table)[0] == table[("Weddell W",
                                                                               "winter")]


def test_polynya_mask_is_open_water_seen_inside_the_edge():
    seen = np.array([True, True, False])
    cover = np.array([0.0, 0.9, 0.9])
    np.testing.assert_array_equal(observed.polynya_mask(seen, cover), [False, True, False])


# --------------------------------------------------------------------------------------------
# The observed fields on a coarse grid
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def fields():
    grid = polar_stereographic_grid(100_000.0)
    ocean = xr.DataArray(grid["lat"].values < -66.0, dims=("y", "x"))  # a disc of sea
    ocean = ocean & (grid["lat"] > -80.0)
    time = monthly_time(2010, 2014)
    out = observed.observed_monthly(grid, ocean, time)
    return grid, ocean, {k: v.compute() for k, v in out.items()}


def test_observed_chlorophyll_is_not_seen_under_the_ice(fields):
    _, ocean, f = fields
    cover, chl = f["ice_cover"].values, f["chl_sat"].values
    assert np.isnan(chl[cover >= 0.5]).all()
    seen = np.isfinite(chl)
    assert seen.any() and np.all(np.broadcast_to(ocean.values, chl.shape)[seen])
    assert np.nanmin(chl) > 0.0
    assert "observed" in f["chl_sat"].attrs["provenance"]
    assert "MY1DMM_CHLORA" in f["chl_sat"].attrs["provenance"]


def test_observed_ice_has_a_season_and_real_years(fields):
    _, ocean, f = fields
    cover = f["ice_cover"]
    extent = (cover >= 0.15).sum(("y", "x"))
    sep = extent.sel(time=extent.time.dt.month == 9).values
    feb = extent.sel(time=extent.time.dt.month == 2).values
    # the disc south of 66 S is ice-covered in September, partly open in February
    assert np.all(sep > 1.3 * feb) and np.all(sep > 0.9 * int(ocean.sum()))
    # the years are the real ones: not all the same
    assert len(set(sep.tolist())) > 1
    thick = f["ice_thickness"].values
    assert np.all(thick[cover.values == 0] == 0) and np.nanmax(thick) <= 2.14 + 1e-9
    assert "NSIDC" in cover.attrs["provenance"] and "ASPeCt" in \
        f["ice_thickness"].attrs["provenance"]


def test_years_outside_the_packaged_ice_years_are_refused():
    grid = polar_stereographic_grid(400_000.0)
    ocean = xr.DataArray(np.ones(grid["lat"].shape, bool), dims=("y", "x"))
    with pytest.raises(InputError, match="outside the observed sea-ice years 1979-2018"):
        observed.observed_monthly(grid, ocean, monthly_time(2019, 2020))
