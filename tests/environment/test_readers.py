"""Readers of the thesis's real datasets: real-format round trips, corrupt and wrong files.

Each test writes a small file in the dataset's real format (rasterio, netCDF4 through xarray,
numpy for the binaries), reads it back, and regrids it onto a coarse model grid. The NEO
chlorophyll and GEBCO readers also run on the real files in ../shared/data.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pyproj
import pytest
import rasterio
import xarray as xr
from rasterio.transform import from_origin

from featherstar.environment.grid import (
    convergence_angle,
    polar_stereographic_grid,
    rotate_from_grid,
    rotate_to_grid,
)
from featherstar.environment.readers import (
    NEO_CHL_PALETTE,
    PaletteScale,
    cats2008_model,
    check_positive_depth,
    depth_from_elevation,
    ice_shelf_mask,
    read_bathymetry_npz,
    read_bedmachine,
    read_gebco,
    read_giomas,
    read_ibcso,
    read_neo_csv,
    read_neo_geotiff,
    read_neo_series,
    read_nsidc_icemotion,
    read_oceancolor_l3m,
    read_oscar,
    regrid_to,
)
from featherstar.errors import InputError

HW = 3333076.28


@pytest.fixture(scope="module")
def grid():
    return polar_stereographic_grid(resolution=200_000.0)


def _write_tif(path, data, crs, transform, nodata=None, colormap=None):
    with rasterio.open(
        path, "w", driver="GTiff", width=data.shape[1], height=data.shape[0], count=1,
        dtype=data.dtype, crs=crs, transform=transform, nodata=nodata,
    ) as dst:
        dst.write(data, 1)
        if colormap is not None:
            dst.write_colormap(1, colormap)
    return path


def _global_lonlat(step):
    lon = np.arange(-180 + step / 2, 180, step)
    lat = np.arange(90 - step / 2, -90, -step)
    return lon, lat


# ---------------------------------------------------------------- bathymetry


def _ps_raster(crs, res=100_000.0, half=3_500_000.0):
    n = int(2 * half / res)
    x = -half + res * (np.arange(n) + 0.5)
    y = half - res * (np.arange(n) + 0.5)
    xx, yy = np.meshgrid(x, y)
    return x, y, xx, yy, from_origin(-half, half, res, res)


def test_ibcso_v2_geotiff_round_trip_and_bilinear_regrid(tmp_path, grid):
    x, y, xx, yy, transform = _ps_raster("EPSG:9354")
    z = (-3000.0 + 1e-3 * xx - 2e-4 * yy).astype("float32")
    z[0, 0] = -9999.0
    path = _write_tif(tmp_path / "IBCSO_v2_bed.tif", z, "EPSG:9354", transform, nodata=-9999.0)
    elev = read_ibcso(path)
    assert elev.name == "elevation" and elev.attrs["units"] == "m"
    assert elev.rio.crs.to_epsg() == 9354
    assert "IBCSO" in elev.attrs["provenance"] and "v2" in elev.attrs["provenance"]
    assert np.isnan(elev.values[0, 0])
    out = regrid_to(elev, grid, method="bilinear")
    assert out.dims == ("y", "x") and out.rio.crs.to_epsg() == 3031
    np.testing.assert_allclose(out.x, grid.x)
    # a linear field stays linear: compare with the source formula at the mapped points
    t = pyproj.Transformer.from_crs(3031, 9354, always_xy=True)
    gx, gy = np.meshgrid(grid.x.values, grid.y.values)
    sx, sy = t.transform(gx, gy)
    expected = -3000.0 + 1e-3 * sx - 2e-4 * sy
    inner = (np.abs(sx) < 3.2e6) & (np.abs(sy) < 3.2e6)
    np.testing.assert_allclose(out.values[inner], expected[inner], atol=1.0)
    assert "regridded (bilinear)" in out.attrs["provenance"]
    cubic = regrid_to(elev, grid, method="cubic")
    np.testing.assert_allclose(cubic.values[inner], expected[inner], atol=5.0)


def test_ibcso_v1_netcdf_without_crs_uses_v1_projection(tmp_path):
    x, y, xx, yy, _ = _ps_raster(None)
    ds = xr.Dataset({"z": (("y", "x"), (-1000.0 + 0 * xx).astype("float32"))},
                    coords={"x": x, "y": y[::-1]})
    path = tmp_path / "ibcso_v1_bed.nc"
    ds.to_netcdf(path)
    elev = read_ibcso(path)
    crs = elev.rio.crs
    assert pyproj.CRS(crs).to_cf()["standard_parallel"] == -71  # PS71 (Arndt et al. 2013)
    assert "v1" in elev.attrs["provenance"]


def test_ibcso_v2_wgs84_netcdf_and_gebco_netcdf(tmp_path, grid):
    lon, lat = _global_lonlat(1.0)
    lat = lat[::-1]  # GEBCO: latitude ascending
    z = np.where(lat[:, None] < -75, 500, -4000 + 10 * lat[:, None] + 0 * lon).astype("int16")
    for name, reader in (("IBCSO_v2_bed_WGS84.nc", read_ibcso), ("GEBCO_2024.nc", read_gebco)):
        var = "z" if "IBCSO" in name else "elevation"
        xr.Dataset({var: (("lat", "lon"), z)}, coords={"lat": lat, "lon": lon}).to_netcdf(
            tmp_path / name)
        elev = reader(tmp_path / name)
        assert elev.rio.crs.to_epsg() == 4326
        assert elev.lat.values[0] > elev.lat.values[-1]  # flipped north-up
        depth = depth_from_elevation(regrid_to(elev, grid, "nearest"))
        assert depth.attrs["positive"] == "down"
        assert np.nanmin(depth) > 0
        land = grid.lat.values < -76
        assert np.isnan(depth.values[land]).all()
        check_positive_depth(depth)


def test_gebco_geotiff(tmp_path):
    lon, lat = _global_lonlat(2.0)
    z = (-100.0 * np.ones((lat.size, lon.size))).astype("float32")
    path = _write_tif(tmp_path / "gebco_2024_sub_ice_topo.tif", z, "EPSG:4326",
                      from_origin(-180, 90, 2, 2))
    elev = read_gebco(path)
    assert float(elev.mean()) == pytest.approx(-100.0)


def test_negative_depth_is_rejected():
    elev = xr.DataArray(np.array([[-10.0, 5.0]]), dims=("y", "x"), name="depth")
    with pytest.raises(InputError, match="negative depth") as exc:
        check_positive_depth(elev, source="env.nc")
    assert exc.value.source == "env.nc" and "depth_from_elevation" in exc.value.fix


def test_somap_npz_round_trip(tmp_path):
    z = np.arange(12, dtype="float32").reshape(3, 4) - 6
    path = tmp_path / "bathy.npz"
    np.savez(path, z=z, xmin=-32000.0, xmax=32000.0, ymin=-24000.0, ymax=24000.0,
             proj4="+proj=stere +lat_0=-90 +lat_ts=-71 +lon_0=0 +datum=WGS84 +units=m")
    elev = read_bathymetry_npz(path)
    assert elev.x.values.tolist() == [-24000.0, -8000.0, 8000.0, 24000.0]
    assert elev.y.values.tolist() == [16000.0, 0.0, -16000.0]
    assert elev.values[0, 0] == -6 and elev.rio.crs.to_epsg() == 3031
    np.savez(tmp_path / "bad.npz", z=z)
    with pytest.raises(InputError, match="npz lacks"):
        read_bathymetry_npz(tmp_path / "bad.npz")


def test_real_gebco_16km(shared_data):
    path = shared_data / "gebco2024_16km" / "Bathy_gebco2024_16km_ps71.npz"
    elev = read_gebco(path)
    assert elev.shape == (1384, 1418)
    assert elev.rio.crs.to_epsg() == 3031 or pyproj.CRS(elev.rio.crs).equals(
        pyproj.CRS("EPSG:3031"), ignore_axis_order=True)
    grid = polar_stereographic_grid(resolution=50_000.0)
    depth = depth_from_elevation(regrid_to(elev, grid, method="cubic"))
    ocean = np.isfinite(depth.values)
    assert np.isnan(depth.values[grid.lat.values < -85]).all()  # pole: the ice sheet
    assert 0.5 < ocean.mean() < 0.85
    assert 3000 < np.nanmedian(depth.values[ocean & (grid.lat.values > -62)]) < 5500
    assert np.nanmax(depth) > 6000
    # the Ross Ice Shelf (about 80°S 180°) carries its surface elevation: land here
    t = pyproj.Transformer.from_crs(4326, 3031, always_xy=True)
    xr_, yr_ = t.transform(180.0, -80.0)
    assert np.isnan(depth.sel(x=xr_, y=yr_, method="nearest"))


# ---------------------------------------------------------------- BedMachine


def _bedmachine(path, with_mask=True):
    x = np.arange(-3e5, 3.01e5, 1e5)
    y = x[::-1]
    thickness = np.zeros((y.size, x.size), "float32")
    surface = np.zeros_like(thickness)
    mask = np.zeros(thickness.shape, "int8")
    thickness[:, :3], surface[:, :3], mask[:, :3] = 2000, 1800, 2  # grounded
    thickness[:, 3:5], surface[:, 3:5], mask[:, 3:5] = 400, 45, 3  # floating
    data = {"thickness": (("y", "x"), thickness), "surface": (("y", "x"), surface),
            "bed": (("y", "x"), surface - thickness)}
    if with_mask:
        data["mask"] = (("y", "x"), mask)
    xr.Dataset(data, coords={"x": x, "y": y}, attrs={"version": "v3"}).to_netcdf(path)
    return path


def test_bedmachine_ice_shelf_mask(tmp_path, grid):
    ds = read_bedmachine(_bedmachine(tmp_path / "BedMachineAntarctica-v3.nc"))
    assert ds.rio.crs.to_epsg() == 3031
    shelf = ice_shelf_mask(ds)
    assert shelf.values[:, 3:5].all() and not shelf.values[:, :3].any()
    assert not shelf.values[:, 5:].any()
    assert "mask == 3" in shelf.attrs["provenance"]
    no_mask = read_bedmachine(_bedmachine(tmp_path / "b2.nc", False),
                              variables=("thickness", "surface"))
    shelf2 = ice_shelf_mask(no_mask)
    np.testing.assert_array_equal(shelf2.values, shelf.values)
    regridded = regrid_to(ds[["thickness", "surface"]], grid, method="cubic")
    assert regridded["thickness"].rio.crs.to_epsg() == 3031


def test_bedmachine_missing_variable(tmp_path):
    path = tmp_path / "bm.nc"
    xr.Dataset({"surface": (("y", "x"), np.zeros((2, 2)))},
               coords={"x": [0.0, 1.0], "y": [1.0, 0.0]}).to_netcdf(path)
    with pytest.raises(InputError, match="variable 'thickness'") as exc:
        read_bedmachine(path)
    assert exc.value.variable == "thickness" and exc.value.source == str(path)


# ---------------------------------------------------------------- NEO


def test_palette_scale_nominal_and_readme_fit():
    nominal = PaletteScale.logarithmic(0.01, 65.0)
    assert nominal.decode([1, 254]) == pytest.approx([0.01, 65.0], rel=1e-5)
    assert np.isnan(nominal.decode([0, 255])).all()
    # README fit and nominal scale agree within 0.03 decades over the range
    b = np.arange(1, 255)
    assert np.max(np.abs(np.log10(NEO_CHL_PALETTE.decode(b) / nominal.decode(b)))) < 0.03


def test_neo_float_palette_and_csv_round_trip(tmp_path, grid):
    lon, lat = _global_lonlat(1.0)
    chl = (0.3 + 0 * lat[:, None] + 0 * lon).astype("float32")
    chl[lat > 0] = 99999.0
    t = from_origin(-180, 90, 1, 1)
    f = read_neo_geotiff(_write_tif(tmp_path / "MY1DMM_CHLORA_2010-02.FLOAT.TIFF", chl,
                                    "EPSG:4326", t))
    assert f.name == "chlor_a" and f.attrs["units"] == "mg m-3"
    assert str(f.time.values)[:10] == "2010-02-01"
    assert np.isnan(f.sel(lat=45.5)).all() and float(f.sel(lat=-60.5).mean()) == pytest.approx(0.3)
    # palette: encode 0.3 mg m-3 with the README fit, write the colour table
    byte = np.round((np.log10(0.3) + 1.9947) / 0.015066).astype("uint8")
    idx = np.full(chl.shape, byte, "uint8")
    idx[lat > 0] = 255
    cmap = {i: (i, 255 - i, 128, 255) for i in range(256)}
    p = read_neo_geotiff(_write_tif(tmp_path / "MY1DMM_CHLORA_2010-02.TIFF", idx, "EPSG:4326",
                                    t, nodata=0, colormap=cmap))
    assert float(p.sel(lat=-60.5).mean()) == pytest.approx(0.3, rel=0.04)
    assert np.isnan(p.sel(lat=45.5)).all()
    assert "palette" in p.attrs["provenance"]
    # CSV: lat/lon header row, one row per latitude
    table = pd.DataFrame(chl, index=pd.Index(lat, name="lat/lon"), columns=lon)
    table.to_csv(tmp_path / "MY1DMM_CHLORA_2010-02.CSV")
    c = read_neo_csv(tmp_path / "MY1DMM_CHLORA_2010-02.CSV")
    np.testing.assert_allclose(c.values, f.values, equal_nan=True)
    on_grid = regrid_to(c, grid)
    assert float(on_grid.where(grid.south_of_60).mean()) == pytest.approx(0.3, rel=1e-4)
    # cloud fraction (percent float) -> fraction
    cld = read_neo_geotiff(_write_tif(tmp_path / "MODAL2_M_CLD_FR_2010-02.FLOAT.TIFF",
                                      np.full(chl.shape, 80.0, "float32"), "EPSG:4326", t))
    assert cld.name == "cloud_fraction" and float(cld.mean()) == pytest.approx(0.8)


def test_neo_all_nodata_month(tmp_path):
    data = np.full((18, 36), 255, "uint8")
    path = _write_tif(tmp_path / "MY1DMM_CHLORA_2010-07.TIFF", data, "EPSG:4326",
                      from_origin(-180, 90, 10, 10))
    with pytest.raises(InputError, match="no valid pixel") as exc:
        read_neo_geotiff(path)
    assert exc.value.variable == "chlor_a"


def test_real_neo_chlorophyll(shared_data):
    folder = shared_data / "neo_modis_chl"
    month = read_neo_geotiff(folder / "MY1DMM_CHLORA_2015-01.TIFF")
    assert month.shape == (1800, 3600)
    assert np.nanmin(month) >= 0.0099 and np.nanmax(month) < 70
    week = read_neo_geotiff(folder / "MY1DMW_CHLORA_2015-01-01.FLOAT.TIFF")
    both = np.isfinite(month.values) & np.isfinite(week.values)
    ratio = np.log10(month.values[both] / week.values[both])
    assert abs(np.median(ratio)) < 0.1  # the same field, month vs 8 days
    series = read_neo_series(sorted(folder.glob("MY1DMM_CHLORA_*.TIFF")))
    assert series.sizes["time"] == 12 and series.time.dt.month.values[0] == 1
    grid = polar_stereographic_grid(resolution=100_000.0)
    jan = regrid_to(month, grid)
    south = jan.where(grid.south_of_60)
    assert 0.1 < float(south.median()) < 1.0  # Southern Ocean summer, mg m-3
    assert np.isfinite(south).sum() > 200


# ---------------------------------------------------------------- OceanColor


def _l3m(path, fill=False):
    lon, lat = _global_lonlat(2.0)
    chl = np.full((lat.size, lon.size), -32767.0 if fill else 0.25, "float32")
    ds = xr.Dataset({"chlor_a": (("lat", "lon"), chl, {"units": "mg m^-3",
                                                        "long_name": "Chlorophyll Concentration"})},
                    coords={"lat": lat, "lon": lon},
                    attrs={"time_coverage_start": "2015-01-01T00:52:00.000Z",
                           "platform": "Aqua", "instrument": "MODIS",
                           "processing_version": "R2022.0"})
    ds.to_netcdf(path, encoding={"chlor_a": {"_FillValue": -32767.0}})
    return path


def test_oceancolor_l3m(tmp_path, grid):
    name = "AQUA_MODIS.20150101_20150131.L3m.MO.CHL.chlor_a.9km.nc"
    da = read_oceancolor_l3m(_l3m(tmp_path / name))
    assert da.name == "chlor_a" and da.attrs["units"] == "mg m-3"
    assert str(da.time.values)[:10] == "2015-01-01"
    assert "R2022.0" in da.attrs["provenance"]
    assert float(regrid_to(da, grid).mean()) == pytest.approx(0.25)
    with pytest.raises(InputError, match="no valid pixel"):
        read_oceancolor_l3m(_l3m(tmp_path / "empty.nc", fill=True))
    xr.Dataset({"sst": (("lat", "lon"), np.zeros((2, 2)))},
               coords={"lat": [1.0, 0.0], "lon": [0.0, 1.0]}).to_netcdf(tmp_path / "sst.nc")
    with pytest.raises(InputError, match="chlor_a"):
        read_oceancolor_l3m(tmp_path / "sst.nc")


# ---------------------------------------------------------------- GIOMAS


def _giomas_grid(shape=(20, 36)):
    ny, nx = shape
    lon = np.linspace(0, 360, nx, endpoint=False)[None, :] + 2.0 * np.arange(ny)[:, None] / ny
    lat = np.linspace(-88, -40, ny)[:, None] + 0.5 * np.sin(np.deg2rad(lon))
    return lon, lat


def test_giomas_binary_and_netcdf(tmp_path, grid):
    shape = (20, 36)
    lon, lat = _giomas_grid(shape)
    np.savetxt(tmp_path / "grid.dat", np.concatenate([lon.ravel(), lat.ravel()]).reshape(-1, 8),
               fmt="%9.3f")
    months = np.arange(12)[:, None, None]
    heff = (0.5 + 0.1 * months + 0.0 * lat).astype("<f4")
    heff[:, lat > -55] = 0.0
    (tmp_path / "heff.H2005").write_bytes(heff.tobytes())
    da = read_giomas(tmp_path / "heff.H2005", grid_file=tmp_path / "grid.dat", shape=shape)
    assert da.dims == ("time", "j", "i") and da.sizes["time"] == 12
    assert str(da.time.values[3])[:7] == "2005-04"
    assert da.attrs["units"] == "m" and "GIOMAS" in da.attrs["provenance"]
    out = regrid_to(da, grid, method="cubic")
    assert out.dims == ("time", "y", "x")
    inner = grid.lat.values < -70
    np.testing.assert_allclose(out.isel(time=2).values[inner], 0.7, atol=1e-6)
    # NetCDF variant
    xr.Dataset({"heff": (("time", "y", "x"), heff.astype("float32"))},
               coords={"time": da.time.values, "lon": (("y", "x"), lon),
                       "lat": (("y", "x"), lat)}).to_netcdf(tmp_path / "heff2005.nc")
    nc = read_giomas(tmp_path / "heff2005.nc")
    np.testing.assert_allclose(nc.values, da.values)


def test_giomas_truncated_and_nan_month(tmp_path):
    shape = (20, 36)
    lon, lat = _giomas_grid(shape)
    np.savetxt(tmp_path / "grid.dat", np.concatenate([lon.ravel(), lat.ravel()]))
    heff = np.ones((12, *shape), "<f4")
    (tmp_path / "heff.H2006").write_bytes(heff.tobytes()[:-100])
    with pytest.raises(InputError, match="not a whole number"):
        read_giomas(tmp_path / "heff.H2006", grid_file=tmp_path / "grid.dat", shape=shape)
    heff[4] = np.nan
    (tmp_path / "heff.H2007").write_bytes(heff.tobytes())
    with pytest.raises(InputError, match="2007-05") as exc:
        read_giomas(tmp_path / "heff.H2007", grid_file=tmp_path / "grid.dat", shape=shape)
    assert exc.value.variable == "heff"
    with pytest.raises(InputError, match="grid file"):
        read_giomas(tmp_path / "heff.H2007")


# ---------------------------------------------------------------- OSCAR and ice drift


def test_oscar_v1_and_v2_layouts(tmp_path, grid):
    lat = np.arange(79.5, -80, -1.0)
    lon = np.arange(20.5, 420, 1.0)  # v1: 20-420 E, first 20 degrees repeated
    u = np.full((2, 1, lat.size, lon.size), 0.2, "float32")
    v = np.zeros_like(u)
    time = pd.to_datetime(["2003-01-01", "2003-01-06"])
    xr.Dataset({"u": (("time", "depth", "latitude", "longitude"), u, {"units": "meter/sec"}),
                "v": (("time", "depth", "latitude", "longitude"), v, {"units": "meter/sec"})},
               coords={"time": time, "depth": [15.0], "latitude": lat,
                       "longitude": lon}).to_netcdf(tmp_path / "oscar_vel2003.nc")
    one = read_oscar(tmp_path / "oscar_vel2003.nc")
    assert one.attrs["oscar_version"] == "1"
    assert one.sizes["lon"] == 360 and one.lon.min() >= -180 and one.lon.max() < 180
    assert one.u_east.dims == ("time", "lat", "lon")
    lat2 = np.arange(-89.5, 90, 1.0)
    lon2 = np.arange(0.5, 360, 1.0)
    u2 = np.full((1, lon2.size, lat2.size), 0.2, "float32")
    xr.Dataset({"u": (("time", "longitude", "latitude"), u2, {"units": "m/s"}),
                "v": (("time", "longitude", "latitude"), 0 * u2, {"units": "m/s"})},
               coords={"time": time[:1], "longitude": lon2, "latitude": lat2}).to_netcdf(
        tmp_path / "oscar_currents_final_20030101.nc")
    two = read_oscar(tmp_path / "oscar_currents_final_20030101.nc")
    assert two.attrs["oscar_version"] == "2.0"
    assert two.u_east.dims == ("time", "lat", "lon") and two.lat.values[0] > 0
    on = regrid_to(two.isel(time=0), grid)
    ux, uy = rotate_to_grid(on.u_east, on.v_north, grid)
    speed = np.hypot(ux, uy)
    np.testing.assert_allclose(speed.values[np.isfinite(speed.values)], 0.2, rtol=0.02)
    xr.Dataset({"u": (("latitude", "longitude"), np.zeros((2, 2)))},
               coords={"latitude": [0.0, 1.0], "longitude": [0.0, 1.0]}).to_netcdf(
        tmp_path / "u_only.nc")
    with pytest.raises(InputError, match="variable 'v'"):
        read_oscar(tmp_path / "u_only.nc")


def test_nsidc_icemotion_rotated_to_east_north(tmp_path):
    crs = pyproj.CRS("EPSG:3409")
    x = np.arange(-4e6, 4.01e6, 4e5)
    y = x[::-1]
    xx, yy = np.meshgrid(x, y)
    gamma = convergence_angle(crs, xx, yy)
    gx, gy = rotate_to_grid(10.0, 5.0, gamma)  # 10 cm/s east, 5 cm/s north
    cf = crs.to_cf()
    ds = xr.Dataset(
        {"u": (("time", "y", "x"), gx[None].astype("float32"),
               {"units": "cm/s", "grid_mapping": "crs"}),
         "v": (("time", "y", "x"), gy[None].astype("float32"),
               {"units": "cm/s", "grid_mapping": "crs"}),
         "crs": ((), 0, cf)},
        coords={"time": pd.to_datetime(["2010-01-01"]), "x": x, "y": y})
    ds.to_netcdf(tmp_path / "icemotion_daily_sh_25km_20100101_20101231_v4.1.nc")
    out = read_nsidc_icemotion(tmp_path / "icemotion_daily_sh_25km_20100101_20101231_v4.1.nc")
    np.testing.assert_allclose(out.u_east.values, 0.10, atol=1e-4)
    np.testing.assert_allclose(out.v_north.values, 0.05, atol=1e-4)
    assert out.u_east.attrs["units"] == "m s-1" and out.lat.shape == xx.shape
    back = rotate_from_grid(*rotate_to_grid(out.u_east, out.v_north, gamma), gamma)
    np.testing.assert_allclose(back[0], out.u_east, atol=1e-6)


# ---------------------------------------------------------------- CATS2008


def _record(payload: bytes) -> bytes:
    n = np.array([len(payload)], ">i4").tobytes()
    return n + payload + n


def _write_otis(folder: Path, nx=5, ny=4, constituents=("m2", "k1")):
    folder.mkdir(parents=True, exist_ok=True)
    xlim, ylim = np.array([-100.0, 100.0], ">f4"), np.array([-80.0, 80.0], ">f4")
    hz = np.full((ny, nx), 500.0, ">f4")
    mz = np.ones((ny, nx), ">i4")
    head = np.array([nx, ny], ">i4").tobytes() + ylim.tobytes() + xlim.tobytes()
    head += np.array([0.0], ">f4").tobytes() + np.array([0], ">i4").tobytes()
    grid = (_record(head) + _record(np.array([0], ">i4").tobytes()) + _record(hz.tobytes())
            + _record(mz.tobytes()))
    (folder / "grid_CATS2008").write_bytes(grid)
    names = b"".join(c.ljust(4).encode() for c in constituents)
    uv = _record(np.array([nx, ny, len(constituents)], ">i4").tobytes() + ylim.tobytes()
                 + xlim.tobytes() + names)
    for k in range(len(constituents)):
        data = np.zeros((ny, nx, 4), ">f4")
        data[..., 0] = 50.0 * (k + 1)  # U real (m2/s)
        data[..., 2] = 10.0  # V real
        uv += _record(data.tobytes())
    (folder / "uv.CATS2008.out").write_bytes(uv)


def test_cats2008_otis_through_pytmd(tmp_path):
    _write_otis(tmp_path / "CATS2008")
    model = cats2008_model(tmp_path)
    assert model.name == "CATS2008" and model.format == "OTIS"
    ds = model.open_dataset(group="u")
    assert set(ds.tmd.constituents) == {"m2", "k1"}
    # 50 m2/s over 500 m = 0.1 m/s, reported by pyTMD in its default unit cm/s
    assert ds["m2"].attrs["units"] in ("cm/s", "centimeter / second")
    assert float(np.abs(ds["m2"]).max()) == pytest.approx(10.0, rel=1e-3)
    # the folder itself works too
    assert cats2008_model(tmp_path / "CATS2008").name == "CATS2008"


def test_cats2008_truncated_and_missing(tmp_path):
    _write_otis(tmp_path / "CATS2008")
    uv = tmp_path / "CATS2008" / "uv.CATS2008.out"
    uv.write_bytes(uv.read_bytes()[:-50])
    with pytest.raises(InputError, match="truncated"):
        cats2008_model(tmp_path)
    with pytest.raises(InputError, match="not found") as exc:
        cats2008_model(tmp_path / "nothing" / "here")
    assert "usap-dc" in exc.value.fix.lower()


def test_cats2008_v2023_netcdf(tmp_path):
    folder = tmp_path / "CATS2008_v2023"
    folder.mkdir()
    x, y = np.arange(-400.0, 401, 200), np.arange(400.0, -401, -200)
    shape = (2, y.size, x.size)
    ones = np.ones(shape, "f4")
    ds = xr.Dataset(
        {name: (("constituents", "y", "x"), value * ones) for name, value in
         (("hRe", 0.5), ("hIm", 0.0), ("URe", 40.0), ("UIm", 0.0), ("VRe", 0.0), ("VIm", 0.0))}
        | {"wct": (("y", "x"), np.full(shape[1:], 400.0, "f4")),
         "mask": (("y", "x"), np.ones(shape[1:], "i1")),
         "mapping": ((), 0, {"spatial_proj4": "+proj=stere +lat_0=-90 +lat_ts=-71 +lon_0=-70 "
                                               "+datum=WGS84 +units=km"})},
        coords={"constituents": ("constituents", [1, 2], {"constituent_order": "m2 s2"}),
                "x": x, "y": y})
    ds.to_netcdf(folder / "CATS2008_v2023.nc")
    model = cats2008_model(tmp_path)
    assert model.name == "CATS2008-v2023"
    u = model.open_dataset(group="u")
    assert float(np.abs(u["m2"]).max()) == pytest.approx(10.0, rel=1e-3)  # cm/s
    other = tmp_path / "other" / "CATS2008_v2023"
    other.mkdir(parents=True)
    ds.drop_vars("URe").to_netcdf(other / "CATS2008_v2023.nc")
    with pytest.raises(InputError, match="URe"):
        cats2008_model(other.parent)


# ---------------------------------------------------------------- corrupt files and CRS


@pytest.mark.parametrize(
    "reader, name",
    [
        (read_ibcso, "IBCSO_v2_bed.tif"),
        (read_ibcso, "IBCSO_v2_bed.nc"),
        (read_gebco, "GEBCO_2024.nc"),
        (read_gebco, "bathy.npz"),
        (read_bedmachine, "BedMachineAntarctica-v3.nc"),
        (read_neo_geotiff, "MY1DMM_CHLORA_2015-01.TIFF"),
        (read_neo_csv, "MY1DMM_CHLORA_2015-01.CSV"),
        (read_oceancolor_l3m, "AQUA_MODIS.L3m.nc"),
        (read_giomas, "heff2005.nc"),
        (read_oscar, "oscar_vel2003.nc"),
        (read_nsidc_icemotion, "icemotion.nc"),
    ],
)
def test_corrupt_file_raises_input_error(tmp_path, reader, name):
    path = tmp_path / name
    path.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(range(256)) * 3)
    with pytest.raises(InputError) as exc:
        reader(path)
    assert exc.value.source == str(path)


def test_corrupt_cats2008_netcdf(tmp_path):
    (tmp_path / "CATS2008_v2023").mkdir()
    (tmp_path / "CATS2008_v2023" / "CATS2008_v2023.nc").write_bytes(b"garbage" * 100)
    with pytest.raises(InputError, match="NetCDF"):
        cats2008_model(tmp_path)


def test_missing_file_says_how_to_get_it(tmp_path):
    with pytest.raises(InputError, match="file not found") as exc:
        read_neo_geotiff(tmp_path / "MY1DMM_CHLORA_2003-01.FLOAT.TIFF")
    assert "is retired" in exc.value.fix and "oceancolor_l3m_chl" in exc.value.fix
    with pytest.raises(InputError) as exc:
        read_bedmachine(tmp_path / "BedMachineAntarctica-v3.nc")
    assert "nsidc.org" in exc.value.fix


def test_regrid_rejects_fields_without_crs_or_dims(grid):
    field = xr.DataArray(np.zeros((3, 3)), dims=("y", "x"),
                         coords={"y": [2.0, 1.0, 0.0], "x": [0.0, 1.0, 2.0]}, name="chl")
    with pytest.raises(InputError, match="no CRS"):
        regrid_to(field, grid)
    with pytest.raises(InputError, match="no spatial dims"):
        regrid_to(xr.DataArray(np.zeros(3), dims=("t",), name="a"), grid)
    with pytest.raises(InputError, match="unknown resampling"):
        regrid_to(field, grid, method="spline")


def test_geotiff_without_crs(tmp_path):
    data = np.zeros((4, 4), "float32")
    with rasterio.open(tmp_path / "MY1DMM_CHLORA_2015-01.FLOAT.TIFF", "w", driver="GTiff",
                       width=4, height=4, count=1, dtype="float32") as dst:
        dst.write(data, 1)
    with pytest.raises(InputError, match="no CRS"):
        read_neo_geotiff(tmp_path / "MY1DMM_CHLORA_2015-01.FLOAT.TIFF")


def test_nan_only_months_are_named():
    from featherstar.environment.readers import check_no_empty_months

    values = np.ones((3, 2, 2))
    values[1] = np.nan
    da = xr.DataArray(values, dims=("time", "y", "x"), name="npp",
                      coords={"time": pd.date_range("2003-01-01", periods=3, freq="MS")})
    with pytest.raises(InputError, match="2003-02-01") as exc:
        check_no_empty_months(da, source="npp.nc")
    assert exc.value.variable == "npp" and exc.value.source == "npp.nc"
    check_no_empty_months(da.isel(time=[0, 2]))


def test_oscar_nan_month_and_neo_duplicate_month(tmp_path):
    lat2, lon2 = np.arange(-89.5, 90, 10.0), np.arange(0.5, 360, 10.0)
    u = np.full((2, lon2.size, lat2.size), 0.1, "float32")
    u[1] = np.nan
    xr.Dataset({"u": (("time", "longitude", "latitude"), u), "v": (("time", "longitude",
                                                                   "latitude"), u)},
               coords={"time": pd.to_datetime(["2003-01-01", "2003-01-02"]), "longitude": lon2,
                       "latitude": lat2}).to_netcdf(tmp_path / "oscar.nc")
    with pytest.raises(InputError, match="2003-01-02"):
        read_oscar(tmp_path / "oscar.nc")
    data = np.full((18, 36), 0.2, "float32")
    for name in ("MY1DMM_CHLORA_2010-07.FLOAT.TIFF", "MY1DMM_CHLORA_2010-07.TIFF.FLOAT.TIFF"):
        _write_tif(tmp_path / name, data, "EPSG:4326", from_origin(-180, 90, 10, 10))
    with pytest.raises(InputError, match="twice"):
        read_neo_series(tmp_path.glob("MY1DMM_*"))
