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
    out = regrid_to(da.isel(time=[2]), grid, "bilinear")
    inner = grid.lat.values < -70
    np.testing.assert_allclose(out.isel(time=0).values[inner], 0.7, atol=1e-5)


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


# ---------------------------------------------------------------- bathymetry

HALF_IBCSO = 4_800_000.0  # IBCSO v1 and v2 grids: 19 200 cells of 500 m, ±4 800 km


def _ps_cells(res, half=HALF_IBCSO):
    n = int(round(2 * half / res))
    x = -half + res * (np.arange(n) + 0.5)
    return x, x[::-1]


def _antarctica(xx, yy):
    """Elevation of a toy Antarctica: grounded ice (r < 1.2 Mm, 100–2000 m surface over a bed
    at −800 m), an ice shelf (1.2–1.5 Mm, +60 m surface over water 500 m deep), a shelf sea
    (−500 m) to 1.8 Mm, the deep sea (−3000 m). Returns (ice surface, bed, BedMachine mask)."""
    r = np.hypot(xx, yy)
    grounded, shelf, sea = r < 1.2e6, (r >= 1.2e6) & (r < 1.5e6), r < 1.8e6
    dome = 100.0 + 1900.0 * np.clip(1.0 - r / 1.2e6, 0.0, 1.0)  # no 2 km ice cliff
    surface = np.where(grounded, dome, np.where(shelf, 60.0, np.where(sea, -500.0, -3000.0)))
    bed = np.where(grounded, -800.0, np.where(shelf | sea, -500.0, -3000.0))
    mask = np.where(grounded, 2, np.where(shelf, 3, 0)).astype("int8")
    return surface.astype("float32"), bed.astype("float32"), mask


def _ibcso_v2_tif(path, values, res=100_000.0):
    """IBCSO v2 GeoTIFF (``IBCSO_v2_ice-surface.tif`` / ``IBCSO_v2_bed.tif``, PANGAEA.937574).

    After Dorschel et al. (2022), Sci. Data 9, 275: EPSG:9354 (WGS 84 / IBCSO Polar
    Stereographic, true scale 65°S), 500 m pixels, 19 200 × 19 200 over ±4 800 km, north up.
    Here the same extent and CRS at *res* (subsampled).
    """
    import rasterio
    from rasterio.transform import from_origin

    path.parent.mkdir(parents=True, exist_ok=True)
    with rasterio.open(path, "w", driver="GTiff", width=values.shape[1],
                       height=values.shape[0], count=1, dtype="float32", crs="EPSG:9354",
                       transform=from_origin(-HALF_IBCSO, HALF_IBCSO, res, res)) as dst:
        dst.write(values, 1)
    return path


def _bedmachine_v3(path, res=100_000.0):
    """``BedMachineAntarctica-v3.nc`` (NSIDC-0756): 1-D ``x``, ``y`` (y decreasing) on
    EPSG:3031 over ±3 333 km (500 m: 13 333²; here *res*), ``mask`` byte (0 ocean, 1 ice-free
    land, 2 grounded ice, 3 floating ice, 4 Lake Vostok), ``surface``, ``thickness``, ``bed``
    float32 in m."""
    x, y = _ps_cells(res, 3_333_000.0)
    xx, yy = np.meshgrid(x, y)
    surface, bed, mask = _antarctica(xx, yy)
    thickness = np.where(mask > 0, surface - bed, 0.0).astype("float32")
    path.parent.mkdir(parents=True, exist_ok=True)
    xr.Dataset({"mask": (("y", "x"), mask, {"flag_values": np.arange(5, dtype="int8"),
                                            "flag_meanings": "ocean ice_free_land "
                                            "grounded_ice floating_ice lake_vostok"}),
                "surface": (("y", "x"), np.maximum(surface, 0.0).astype("float32")),
                "thickness": (("y", "x"), thickness),
                "bed": (("y", "x"), bed)},
               coords={"x": x, "y": y},
               attrs={"Title": "BedMachine Antarctica", "version": "v3"}).to_netcdf(path)
    return path


def _ice_world(tmp_path, products):
    from featherstar.environment.real_fields import real_bathymetry, real_input_files

    x, y = _ps_cells(50_000.0)
    xx, yy = np.meshgrid(x, y)
    surface, bed, _ = _antarctica(xx, yy)
    if "surface" in products:
        _ibcso_v2_tif(tmp_path / "ibcso_v2" / "IBCSO_v2_ice-surface.tif", surface, 50_000.0)
    if "bed" in products:
        _ibcso_v2_tif(tmp_path / "ibcso_v2" / "IBCSO_v2_bed.tif", bed, 50_000.0)
    if "bedmachine" in products:
        _bedmachine_v3(tmp_path / "bedmachine_antarctica" / "BedMachineAntarctica-v3.nc")
    files = real_input_files(tmp_path, (2003, 2003), ("bathymetry",))
    grid = polar_stereographic_grid(resolution=100_000.0)
    gx, gy = np.meshgrid(grid.x.values, grid.y.values)
    return files, real_bathymetry(files, grid), np.hypot(gx, gy)


@pytest.mark.parametrize("products", [("surface",), ("bed", "bedmachine"),
                                      ("surface", "bedmachine")])
def test_grounded_ice_and_ice_shelves_are_not_ocean(tmp_path, products):
    files, depth, r = _ice_world(tmp_path, products)
    ocean = np.isfinite(depth.values)
    # grounded ice (bed −800 m) and the ice shelf (water beneath) are not ocean; the last
    # shelf cells blend with the sea in the cubic resampling
    assert not ocean[r < 1.35e6].any()
    assert ocean[(r > 1.6e6) & (r < 1.7e6)].all()
    np.testing.assert_allclose(depth.values[(r > 2.2e6) & (r < 3.0e6)], 3000.0, rtol=0.02)
    if "bedmachine" in products:
        assert "mask 0" in depth.attrs["provenance"]


def test_a_bed_grid_alone_is_refused(tmp_path):
    with pytest.raises(InputError) as err:
        _ice_world(tmp_path, ("bed",))
    assert "IBCSO_v2_ice-surface.tif" in str(err.value)
    assert "bed grid alone" in str(err.value)


def _ibcso_v1_grd(path, res=100_000.0, half=HALF_IBCSO):
    """IBCSO v1 ``ibcso_v1_is.grd`` (PANGAEA.805734): GMT's old native netCDF (classic).

    Dims ``side`` = 2 and ``xysize``; variables ``x_range``, ``y_range``, ``z_range``,
    ``spacing`` (double, 2), ``dimension`` (int, nx, ny) and 1-D ``z`` (float, row by row from
    the top) with ``scale_factor`` 1, ``add_offset`` 0, ``node_offset`` 0 (gridline
    registration); no CRS: polar stereographic true scale 71°S on WGS 84 (PS71, EPSG:3031
    parameters; Arndt et al. 2013), 500 m cells, no data +inf. Here the same layout at *res*.
    """
    n = int(round(2 * half / res)) + 1  # gridline registration: nodes on both edges
    x = -half + res * np.arange(n)
    y = half - res * np.arange(n)
    xx, yy = np.meshgrid(x, y)
    z = (-3000.0 + 1e-4 * xx + 2e-4 * yy).astype("float32")
    z[0, :5] = np.inf  # no data
    ds = xr.Dataset({
        "x_range": (("side",), [-half, half], {"units": "user_x_unit"}),
        "y_range": (("side",), [-half, half], {"units": "user_y_unit"}),
        "z_range": (("side",), [float(z[np.isfinite(z)].min()), float(z[np.isfinite(z)].max())],
                    {"units": "user_z_unit"}),
        "spacing": (("side",), [res, res]),
        "dimension": (("side",), np.array([n, n], "int32")),
        "z": (("xysize",), z.ravel(), {"scale_factor": 1.0, "add_offset": 0.0,
                                       "node_offset": np.int32(0)}),
    }, attrs={"title": "", "source": "xyz2grd ibcso_v1_is.xyz -Gibcso_v1_is.grd"})
    ds.to_netcdf(path, format="NETCDF3_CLASSIC",
                 encoding={k: {"_FillValue": None} for k in ds.data_vars})
    return path, xx, yy, z


def test_ibcso_v1_gmt_native_grd_read_with_ps71(tmp_path):
    from featherstar.environment.readers import read_ibcso

    path, xx, yy, z = _ibcso_v1_grd(tmp_path / "ibcso_v1_is.grd")
    elev = read_ibcso(path)
    assert elev.rio.crs.to_epsg() == 3031  # PS71, not IBCSO v2's PS65
    assert elev.dims == ("y", "x") and elev.sizes["x"] == xx.shape[1]
    np.testing.assert_allclose(elev.x.values[[0, -1]], [-HALF_IBCSO, HALF_IBCSO])
    assert elev.y.values[0] == HALF_IBCSO  # first row of z is the top
    assert np.isnan(elev.values[0, :5]).all()  # +inf is no data
    point = elev.sel(x=1_000_000.0, y=-2_000_000.0).item()
    assert point == pytest.approx(-3000.0 + 1e-4 * 1e6 - 2e-4 * 2e6)


def test_crs_less_polar_grid_of_unknown_version_is_not_silently_ps65(tmp_path):
    from featherstar.environment.readers import read_ibcso

    path, *_ = _ibcso_v1_grd(tmp_path / "bathy.grd", res=400_000.0)
    with pytest.raises(InputError, match="no CRS") as err:
        read_ibcso(path)
    assert "EPSG:3031" in err.value.fix
    assert read_ibcso(path, version="1").rio.crs.to_epsg() == 3031


def _gebco_2024(path, step=0.25):
    """``GEBCO_2024.nc`` (GEBCO Compilation Group 2024, the netCDF of ``gebco_2024.zip``).

    Header after the GEBCO 2024 grid documentation: CF-1.6, dims ``lat`` = 43 200 and
    ``lon`` = 86 400 (15 arc-seconds, pixel-registered: centres from ±179.997917° and
    ±89.997917°, latitude increasing), double ``lat``/``lon``, int16 ``elevation(lat, lon)``
    in m relative to mean sea level, no fill. Here every 60th cell (0.25°), same ranges.
    Elevation: a smooth sea −3000 + 500 sin λ cos φ north of 75°S, land (+1000) south.
    """
    lon = -180.0 + step * (np.arange(int(360 / step)) + 0.5)
    lat = -90.0 + step * (np.arange(int(180 / step)) + 0.5)
    sea = -3000.0 + 500.0 * np.sin(np.deg2rad(lon))[None, :] * np.cos(np.deg2rad(lat))[:, None]
    z = np.where(lat[:, None] < -75.0, 1000.0, sea).astype("int16")
    xr.Dataset(
        {"elevation": (("lat", "lon"), z, {"standard_name": "height_above_mean_sea_level",
                                            "long_name": "Elevation relative to sea level",
                                            "units": "m"})},
        coords={"lat": ("lat", lat, {"standard_name": "latitude", "units": "degrees_north"}),
                "lon": ("lon", lon, {"standard_name": "longitude", "units": "degrees_east"})},
        attrs={"Conventions": "CF-1.6", "title": "The GEBCO_2024 Grid - a continuous terrain "
               "model for oceans and land at 15 arc-second intervals", "node_offset": 1},
    ).to_netcdf(path, encoding={"elevation": {"_FillValue": None}})
    return path


def test_gebco_read_in_windows_without_a_wall_along_180(tmp_path):
    from featherstar.environment.readers import depth_from_elevation, gebco_on_grid

    grid = polar_stereographic_grid(resolution=100_000.0)
    elev = gebco_on_grid(_gebco_2024(tmp_path / "GEBCO_2024.nc"), grid, "cubic")
    assert elev.dims == ("y", "x") and "sectors" in elev.attrs["provenance"]
    north = float(grid["lat"].max())
    assert f"south of {north + 1:.2f}" in elev.attrs["provenance"]
    lon, lat = grid["lon"].values, grid["lat"].values
    sea = (lat > -72) & (lat < -58)
    expected = -3000.0 + 500.0 * np.sin(np.deg2rad(lon)) * np.cos(np.deg2rad(lat))
    np.testing.assert_allclose(elev.values[sea], expected[sea], atol=25.0)  # no seams
    near_180 = sea & (np.abs(np.abs(lon) - 180.0) < 3.0)
    assert near_180.sum() >= 5
    depth = depth_from_elevation(elev)
    assert np.isfinite(depth.values[near_180]).all()  # ocean across the antimeridian


def test_gebco_fetch_unzips_into_the_build_layout(tmp_path):
    import zipfile

    from featherstar.environment.catalog import CATALOG
    from featherstar.environment.download import unpack_zip

    assert CATALOG["gebco_2024"].files[0].unpack == ("GEBCO_2024.nc",)
    folder = tmp_path / "gebco_2024"
    folder.mkdir()
    with zipfile.ZipFile(folder / "gebco_2024.zip", "w") as zf:
        zf.writestr("GEBCO_2024.nc", b"CDF\x01rest")
        zf.writestr("GEBCO_Grid_documentation.pdf", b"%PDF")
    [out] = unpack_zip(folder / "gebco_2024.zip", ("GEBCO_2024.nc",), folder)
    assert out == folder / "GEBCO_2024.nc" and out.read_bytes().startswith(b"CDF")
    assert not (folder / "gebco_2024.zip").exists()


# ---------------------------------------------------------------- chlorophyll and clouds


def _l3m_month(folder, year, month, step=1.0 / 12.0, resolution="9km", chl=0.3):
    """OceanColor MODIS-Aqua L3m monthly chlorophyll (``…L3m.MO.CHL.chlor_a.9km.nc``).

    Header after the OBPG Level-3 mapped file description (and its ``ncdump -h``): NetCDF-4,
    dims ``lat`` = 2160, ``lon`` = 4320 (9 km: 1/12°; 4 km: 4320 × 8640), cell centres from
    89.958°N down and from 179.958°W; float ``chlor_a(lat, lon)``, units ``mg m^-3``,
    ``_FillValue`` −32767, standard_name ``mass_concentration_of_chlorophyll_in_sea_water``;
    global ``platform`` = "Aqua", ``instrument`` = "MODIS", ``processing_version`` = "R2022.0",
    ``time_coverage_start``/``_end``, ``map_projection`` = "Equidistant Cylindrical",
    ``latitude_step``/``longitude_step``. *step* subsamples (same ranges).
    """
    import calendar

    from featherstar.environment.real_fields import l3m_monthly_name

    lat = 90.0 - step * (np.arange(int(round(180 / step))) + 0.5)
    lon = -180.0 + step * (np.arange(int(round(360 / step))) + 0.5)
    values = np.full((lat.size, lon.size), chl, "float32")
    values[lat < -78.0] = np.nan  # land / ice: fill
    last = calendar.monthrange(year, month)[1]
    path = folder / l3m_monthly_name(year, month, resolution)
    folder.mkdir(parents=True, exist_ok=True)
    xr.Dataset(
        {"chlor_a": (("lat", "lon"), values, {
            "long_name": "Chlorophyll Concentration, OCI Algorithm", "units": "mg m^-3",
            "standard_name": "mass_concentration_of_chlorophyll_in_sea_water",
            "valid_min": np.float32(0.001), "valid_max": np.float32(100.0)})},
        coords={"lat": ("lat", lat.astype("float32"), {"units": "degree_north",
                                                       "standard_name": "latitude"}),
                "lon": ("lon", lon.astype("float32"), {"units": "degree_east",
                                                       "standard_name": "longitude"})},
        attrs={"title": "MODIS Level-3 Standard Mapped Image", "platform": "Aqua",
               "instrument": "MODIS", "processing_version": "R2022.0",
               "product_name": path.name, "map_projection": "Equidistant Cylindrical",
               "time_coverage_start": f"{year}-{month:02d}-01T00:25:01.000Z",
               "time_coverage_end": f"{year}-{month:02d}-{last}T23:59:59.000Z",
               "latitude_step": np.float32(step), "longitude_step": np.float32(step),
               "northernmost_latitude": np.float32(90.0),
               "southernmost_latitude": np.float32(-90.0)},
    ).to_netcdf(path, engine="netcdf4", encoding={"chlor_a": {
        "_FillValue": np.float32(-32767.0), "zlib": True}})
    return path


def test_oceancolor_l3m_9km_month(tmp_path, grid):
    from featherstar.environment.readers import read_oceancolor_l3m

    path = _l3m_month(tmp_path, 2010, 2)
    assert path.name == "AQUA_MODIS.20100201_20100228.L3m.MO.CHL.chlor_a.9km.nc"
    da = read_oceancolor_l3m(path)
    assert da.sizes["lat"] == 2160 and da.sizes["lon"] == 4320
    assert str(da.time.values)[:10] == "2010-02-01"
    assert np.isnan(da.sel(lat=-80.0, lon=0.0, method="nearest"))  # fill -32767 -> NaN
    assert "MODIS" in da.attrs["provenance"] and "R2022.0" in da.attrs["provenance"]


def _ncep_tcdc(path, first=2002, last=2004):
    """NOAA PSL ``tcdc.eatm.mon.mean.nc`` (NCEP/NCAR Reanalysis 1, Monthlies/other_gauss).

    Header after the PSL NCEP Reanalysis 1 description: dims ``time`` (monthly, from 1948;
    here *first*–*last*), ``lat`` = 94 (T62 Gaussian, 88.542°N to 88.542°S), ``lon`` = 192
    (0–358.125°E every 1.875°); float ``tcdc(time, lat, lon)`` in %, ``valid_range`` 0–100,
    ``missing_value`` −9.96921e36; ``time`` in ``hours since 1800-01-01 00:00:0.0``.
    The cloud cover rises with the month (40 % + 2 % × month) so months can be told apart.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    nodes, _ = np.polynomial.legendre.leggauss(94)
    lat = np.rad2deg(np.arcsin(nodes))[::-1].astype("float32")
    lon = (1.875 * np.arange(192)).astype("float32")
    months = np.array([np.datetime64(f"{y}-{m:02d}-01") for y in range(first, last + 1)
                       for m in range(1, 13)])
    hours = (months - np.datetime64("1800-01-01")).astype("timedelta64[h]").astype(float)
    month_no = np.array([int(str(t)[5:7]) for t in months], float)
    tcdc = (40.0 + 2.0 * month_no[:, None, None] + 0.0 * lat[:, None]).astype("float32")
    tcdc = np.broadcast_to(tcdc, (months.size, lat.size, lon.size)).copy()
    xr.Dataset(
        {"tcdc": (("time", "lat", "lon"), tcdc, {
            "long_name": "Monthly Mean of Total Cloud Cover", "units": "%",
            "valid_range": np.array([0.0, 100.0], "float32"), "dataset": "NCEP Reanalysis",
            "level_desc": "Entire Atmosphere Considered As a Single Layer"})},
        coords={"time": ("time", hours, {"units": "hours since 1800-01-01 00:00:0.0",
                                         "long_name": "Time"}),
                "lat": ("lat", lat, {"units": "degrees_north", "long_name": "Latitude"}),
                "lon": ("lon", lon, {"units": "degrees_east", "long_name": "Longitude"})},
        attrs={"Conventions": "COARDS", "title": "monthly mean tcdc.eatm from the NCEP "
               "Reanalysis", "dataset_title": "NCEP-NCAR Reanalysis 1"},
    ).to_netcdf(path, encoding={"tcdc": {"missing_value": np.float32(-9.96921e36),
                                         "_FillValue": None}})
    return path


def test_ncep_cloud_cover_months_and_fraction(tmp_path, grid):
    import pandas as pd

    from featherstar.environment.readers import read_ncep_cloud_cover
    from featherstar.environment.real_fields import real_monthly

    path = _ncep_tcdc(tmp_path / "tcdc.eatm.mon.mean.nc")
    da = read_ncep_cloud_cover(path, (2003, 2003))
    assert da.sizes["time"] == 12 and str(da.time.values[0])[:7] == "2003-01"
    assert da.attrs["units"] == "1" and "reanalysis" in da.attrs["provenance"]
    np.testing.assert_allclose(da.isel(time=4).values, 0.50, atol=1e-6)  # May: 40 + 10 %
    time = pd.date_range("2003-01-01", periods=12, freq="MS")
    on = real_monthly([path], "cloud_fraction", grid, time)
    assert on.dims == ("time", "y", "x")
    north_of_885 = grid.lat.values > -88.5  # the Gaussian grid's last row is 88.542°S
    np.testing.assert_allclose(on.isel(time=11).values[north_of_885], 0.64, atol=1e-4)


def test_real_build_takes_oceancolor_and_ncep(tmp_path, grid):
    import pandas as pd

    from featherstar.environment.real_fields import real_input_files, real_monthly

    for m in range(1, 13):
        _l3m_month(tmp_path / "oceancolor_l3m_chl", 2003, m, step=1.0,
                   resolution="4km" if m == 5 else "9km", chl=0.1 * m)
    _ncep_tcdc(tmp_path / "ncep_cloud_cover" / "tcdc.eatm.mon.mean.nc")
    files = real_input_files(tmp_path, (2003, 2003), ("chlorophyll", "clouds"))
    assert len(files["chlorophyll"]) == 12 and files["chlorophyll"][4].name.endswith("4km.nc")
    assert [p.name for p in files["cloud"]] == ["tcdc.eatm.mon.mean.nc"]
    time = pd.date_range("2003-01-01", periods=12, freq="MS")
    chl = real_monthly(files["chlorophyll"], "chlorophyll", grid, time)
    ocean = grid.lat.values > -75
    np.testing.assert_allclose(chl.isel(time=2).values[ocean], 0.3, rtol=1e-5)
    # a month missing: the error names the L3m file, not NEO's
    files["chlorophyll"][0].unlink()
    with pytest.raises(InputError) as err:
        real_input_files(tmp_path, (2003, 2003), ("chlorophyll",))
    assert "AQUA_MODIS.20030101_20030131.L3m.MO.CHL.chlor_a.9km.nc" in str(err.value)
    assert "MY1DMM" not in str(err.value)


def _oscar_2_day(path):
    """``oscar_currents_final_20030101.nc`` of PO.DAAC OSCAR_L4_OC_FINAL_V2.0.

    Layout after the PO.DAAC OSCAR 2.0 user guide and its data-access notebooks: dims
    ``time`` = 1, ``latitude`` = 719, ``longitude`` = 1440 without coordinate variables of
    those names; ``lat(latitude)`` −89.75…89.75 and ``lon(longitude)`` 0…359.75 every 0.25°;
    float ``u``, ``v``, ``ug``, ``vg`` ``(time, longitude, latitude)`` in m s-1; ``time`` in
    days since 1990-01-01. u = 0.1 sin λ, v = 0.
    """
    lat = np.arange(-89.75, 89.76, 0.25).astype("float32")
    lon = np.arange(0.0, 360.0, 0.25).astype("float32")
    u = (0.1 * np.sin(np.deg2rad(lon))[None, :, None] + 0 * lat).astype("float32")
    dims = ("time", "longitude", "latitude")
    attrs = {"units": "m s-1"}
    xr.Dataset(
        {"u": (dims, u, {**attrs, "long_name": "zonal total surface current"}),
         "v": (dims, 0 * u, {**attrs, "long_name": "meridional total surface current"}),
         "ug": (dims, u, {**attrs, "long_name": "zonal geostrophic surface current"}),
         "vg": (dims, 0 * u, {**attrs, "long_name": "meridional geostrophic surface current"}),
         "lat": (("latitude",), lat, {"units": "degrees_north", "standard_name": "latitude"}),
         "lon": (("longitude",), lon, {"units": "degrees_east", "standard_name": "longitude"})},
        coords={"time": ("time", [4748.0], {"units": "days since 1990-01-01"})},
        attrs={"title": "OSCAR third degree version 2.0 (final)"},
    ).to_netcdf(path)
    return path


def test_oscar_2_lon_lat_variables_on_dims_without_coordinates(tmp_path):
    out = read_oscar(_oscar_2_day(tmp_path / "oscar_currents_final_20030101.nc"))
    assert out.attrs["oscar_version"] == "2.0"
    assert out.sizes["lon"] == 1440 and out.sizes["lat"] == 719
    assert str(out.time.values[0])[:10] == "2003-01-01"
    np.testing.assert_allclose(out.lat.values[[0, -1]], [89.75, -89.75])
    u = out.u_east.isel(time=0, lat=100).values
    np.testing.assert_allclose(u, 0.1 * np.sin(np.deg2rad(out.lon.values)), atol=1e-6)


def test_real_bathymetry_from_gebco_has_ocean_across_180(tmp_path):
    from featherstar.environment.real_fields import real_bathymetry, real_input_files

    (tmp_path / "gebco_2024").mkdir()
    _gebco_2024(tmp_path / "gebco_2024" / "GEBCO_2024.nc", step=0.5)
    files = real_input_files(tmp_path, (2003, 2003), ("bathymetry",), bathymetry="gebco")
    assert files["bathymetry"][1] == "gebco"
    grid = polar_stereographic_grid(resolution=200_000.0)
    depth = real_bathymetry(files, grid)
    lon, lat = grid["lon"].values, grid["lat"].values
    along_180 = (lat > -72) & (lat < -60) & (np.abs(np.abs(lon) - 180.0) < 5.0)
    assert along_180.sum() >= 2 and np.isfinite(depth.values[along_180]).all()
    assert np.isnan(depth.values[lat < -77]).all()  # the continent
    assert "sectors" in depth.attrs["provenance"]
