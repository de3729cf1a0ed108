"""Readers against files in the real products' layouts (issue 20).

Every fixture writes the header of the real product: dimension and variable names, attributes,
coordinate ranges and spacing, fill values, CRS and packing, after the published description
named in its docstring. The values are small and synthetic (few time steps, smooth fields);
the coordinates keep the real spacing and ranges where a bug depends on them (OSCAR's 1201
longitudes at 1/3°).
"""

import gzip

import numpy as np
import pytest
import xarray as xr

from featherstar.environment.grid import polar_stereographic_grid
from featherstar.environment.readers import (
    pad_longitudes,
    read_giomas,
    read_oscar,
    regrid_to,
)
from featherstar.errors import InputError


@pytest.fixture(scope="module")
def grid():
    return polar_stereographic_grid(resolution=250_000.0)


# ---------------------------------------------------------------- OSCAR v1 third-degree


def _oscar_v1_third_degree(path, ntime=2):
    """``oscar_vel2003.nc`` of PO.DAAC collection OSCAR_L4_OC_third-deg_YEARLY.

    Layout after the PO.DAAC OSCAR third-degree user guide and its ``ncdump -h`` of the yearly
    files: dims ``time`` (72 five-day steps a year; here *ntime*), ``year`` (same length),
    ``depth`` = 1 (15 m), ``latitude`` = 481 (80°N to 80°S at 1/3°), ``longitude`` = 1201
    (20°E to 420°E at 1/3°: the first 20° repeated, "data repeats in overlap region");
    ``u``, ``v``, ``um``, ``vm`` float32 ``(time, depth, latitude, longitude)`` in
    ``meter/sec`` with NaN where no data; ``time`` in ``day since 1992-10-05 00:00:00``,
    ``year`` the fractional year. The currents vary with the longitude (u = 0.1 sin λ,
    v = 0.05 cos λ) so a shifted longitude shows.
    """
    lon = np.linspace(20.0, 420.0, 1201)
    lat = np.linspace(80.0, -80.0, 481)
    start = (np.datetime64("2003-01-01") - np.datetime64("1992-10-05")).astype(int)
    days = start + 5.0 * np.arange(ntime)
    rad = np.deg2rad(lon)
    u = np.broadcast_to(0.1 * np.sin(rad), (ntime, 1, lat.size, lon.size)).astype("float32")
    v = np.broadcast_to(0.05 * np.cos(rad), u.shape).astype("float32")
    u, v = u.copy(), v.copy()
    u[:, :, 200:210, 300:310] = np.nan  # land
    v[:, :, 200:210, 300:310] = np.nan
    dims = ("time", "depth", "latitude", "longitude")
    attrs = {"units": "meter/sec"}
    ds = xr.Dataset(
        {
            "u": (dims, u, {**attrs, "long_name": "Ocean Surface Zonal Currents"}),
            "v": (dims, v, {**attrs, "long_name": "Ocean Surface Meridional Currents"}),
            "um": (dims, u, {**attrs, "long_name": "Ocean Surface Zonal Currents Maximum Mask"}),
            "vm": (dims, v, {**attrs,
                             "long_name": "Ocean Surface Meridional Currents Maximum Mask"}),
            "year": (("year",), (2003.0 + 5.0 * np.arange(ntime) / 365.0).astype("float32"),
                     {"units": "year", "long_name": "Time in fractional year"}),
        },
        coords={
            "time": ("time", days, {"units": "day since 1992-10-05 00:00:00",
                                    "long_name": "Day since 1992-10-05 00:00:00"}),
            "depth": ("depth", np.array([15.0], "float32"),
                      {"units": "meter", "long_name": "Depth"}),
            "latitude": ("latitude", lat, {"units": "degrees-north", "long_name": "Latitude"}),
            "longitude": ("longitude", lon, {"units": "degrees-east",
                                             "long_name": "Longitude"}),
        },
        attrs={"VARIABLE": "Ocean Surface Currents", "DATATYPE": "1/72 YEAR Interval",
               "DATASUBTYPE": "unfiltered", "GEORANGE": "20 to 420 -80 to 80",
               "PERIOD": "Jan.01,2003 to Dec.31,2003", "year": "2003",
               "description": "OSCAR Third Degree Sea Surface Velocity",
               "version": "2009.0",
               "note2": "Longitude extends from 20 E to 420 E to avoid a break in major ocean "
                        "basins. Data repeats in overlap region."},
    )
    for name in ("u", "v", "um", "vm"):
        ds[name].encoding = {"_FillValue": np.float32(np.nan), "zlib": True}
    ds["time"].encoding = {"dtype": "float64"}
    ds.to_netcdf(path)
    return path


def test_oscar_v1_third_degree_longitudes_dedup_by_position(tmp_path):
    path = _oscar_v1_third_degree(tmp_path / "oscar_vel2003.nc")
    out = read_oscar(path)
    lon = out.lon.values
    assert out.attrs["oscar_version"] == "1"
    assert lon.size == 1080  # 1201 columns less the 121 of 380–420°E repeating 20–60°E
    np.testing.assert_allclose(np.diff(lon), 1.0 / 3.0, atol=1e-9)
    assert lon.min() >= -180.0 and lon.max() < 180.0
    # each column keeps its own longitude: u = 0.1 sin(lon) everywhere
    u = out.u_east.isel(time=0, lat=0).values
    np.testing.assert_allclose(u, 0.1 * np.sin(np.deg2rad(lon)), atol=1e-6)
    # time decoded from "day since 1992-10-05", the 15 m level dropped
    assert str(out.time.values[0])[:10] == "2003-01-01"
    assert str(out.time.values[1])[:10] == "2003-01-06"
    assert out.u_east.dims == ("time", "lat", "lon") and out.sizes["lat"] == 481


def test_oscar_v1_regridded_currents_sit_at_their_longitude(tmp_path, grid):
    out = read_oscar(_oscar_v1_third_degree(tmp_path / "oscar_vel2003.nc", ntime=1))
    on = regrid_to(pad_longitudes(out["u_east"].isel(time=0)), grid, "bilinear")
    expected = 0.1 * np.sin(np.deg2rad(grid["lon"].values))
    ok = np.isfinite(on.values)
    assert ok.mean() > 0.9
    # a shifted column (the old float-equality de-duplication) was up to ~14° off: 0.024
    np.testing.assert_allclose(on.values[ok], expected[ok], atol=2e-3)


# ---------------------------------------------------------------- GIOMAS NetCDF


def _giomas_netcdf(path, year=2005, shape=(276, 360)):
    """``heff.HYYYY.nc`` of the Polar Science Center GIOMAS NetCDF distribution.

    Layout as the PSC NetCDF files give it (and as issue 20 records from them):
    ``heff(n, j, i)`` float32 effective thickness in m, no ``time`` variable, 1-D ``year(n)``
    and ``month(n)`` giving the dates, 2-D ``lon_scaler(j, i)``/``lat_scaler(j, i)`` of the
    scalar points; ny × nx = 276 × 360.
    """
    ny, nx = shape
    lon = np.linspace(0, 360, nx, endpoint=False)[None, :] + 0.0 * np.arange(ny)[:, None]
    lat = np.linspace(-90, 90, ny)[:, None] + 0.0 * lon
    heff = (0.5 + 0.1 * np.arange(12)[:, None, None] + 0.0 * lat).astype("float32")
    heff[:, lat > -55] = 0.0
    xr.Dataset(
        {"heff": (("n", "j", "i"), heff, {"units": "m", "long_name": "effective thickness"}),
         "year": (("n",), np.full(12, year, "int32")),
         "month": (("n",), np.arange(1, 13, dtype="int32")),
         "lon_scaler": (("j", "i"), lon.astype("float32")),
         "lat_scaler": (("j", "i"), lat.astype("float32"))},
    ).to_netcdf(path)
    return path


def test_giomas_netcdf_dates_from_year_and_month(tmp_path, grid):
    path = _giomas_netcdf(tmp_path / "heff.H2005.nc")
    da = read_giomas(path)
    assert da.dims == ("time", "j", "i") and da.sizes["time"] == 12
    assert [str(t)[:7] for t in da.time.values[[0, 3, 11]]] == ["2005-01", "2005-04",
                                                                 "2005-12"]
    out = regrid_to(da, grid, "bilinear")
    inner = grid.lat.values < -70
    np.testing.assert_allclose(out.isel(time=2).values[inner], 0.7, atol=1e-5)


def test_giomas_netcdf_gzip_is_read_as_netcdf(tmp_path):
    plain = _giomas_netcdf(tmp_path / "plain.nc", year=2007)
    gz = tmp_path / "heff.H2007.nc.gz"
    gz.write_bytes(gzip.compress(plain.read_bytes()))
    da = read_giomas(gz)
    assert str(da.time.values[0])[:7] == "2007-01"
    np.testing.assert_allclose(da.values, read_giomas(plain).values)


def test_giomas_netcdf_without_dates_takes_the_file_name_year(tmp_path):
    ds = xr.open_dataset(_giomas_netcdf(tmp_path / "x.nc")).load()
    ds.drop_vars(["year", "month"]).to_netcdf(tmp_path / "heff.H2011.nc")
    assert str(read_giomas(tmp_path / "heff.H2011.nc").time.values[5])[:7] == "2011-06"
    ds.drop_vars(["year", "month"]).to_netcdf(tmp_path / "giomas.nc")
    with pytest.raises(InputError, match="no dates"):
        read_giomas(tmp_path / "giomas.nc")
