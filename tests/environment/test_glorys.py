"""The GLORYS12V1 bottom-layer reader on files in the reanalysis's exact layout."""

import numpy as np
import pytest
import xarray as xr
from glorys_files import FILL, SCALE, axis, columns, write_glorys

from featherstar.environment.readers import GLORYS_DEPTHS, read_glorys_bottom
from featherstar.errors import InputError

LAT = axis(-70.0, 3)           # -70, -69.917, -69.833
LON = axis(-180.0, 4)          # -180 … -179.75
#: Valid levels per column (0: land): the deepest valid level differs from column to column.
LEVELS = np.array([[50, 1, 0, 23], [10, 35, 2, 50], [49, 7, 12, 0]])


@pytest.mark.parametrize("encoding", ["subset", "native"])
def test_deepest_valid_level_of_every_column(tmp_path, encoding):
    u = columns(LEVELS, 0.8, 0.05, n_time=2)
    v = columns(LEVELS, -0.6, -0.02, n_time=2)
    path = write_glorys(tmp_path / "g.nc", u, v, lat=LAT, lon=LON,
                        months=["2010-01-01", "2010-02-01"], encoding=encoding)
    out = read_glorys_bottom(path)
    tol = SCALE if encoding == "native" else 1e-7
    # latitude decreasing in the output: row 0 is the northernmost file row
    levels = LEVELS[::-1]
    ocean = levels > 0
    np.testing.assert_allclose(out["u_east"].values[ocean], 0.05, atol=tol)
    np.testing.assert_allclose(out["v_north"].values[ocean], -0.02, atol=tol)
    assert np.all(np.isnan(out["u_east"].values[~ocean]))
    depth = np.asarray(GLORYS_DEPTHS, dtype=np.float32)
    np.testing.assert_allclose(out["bottom_level_depth"].values[ocean],
                               depth[levels[ocean] - 1], rtol=1e-6)
    assert out["bottom_months"].values[ocean].tolist() == [2] * int(ocean.sum())
    assert out.rio.crs.to_epsg() == 4326
    assert out["lat"].values[0] > out["lat"].values[-1]
    assert out["u_east"].attrs["units"] == "m s-1"
    assert "doi:10.48670/moi-00021" in out["u_east"].attrs["provenance"]


def test_fixture_is_in_the_glorys_layout(tmp_path):
    """The raw file: packed int16 with the GLORYS scale factor and fill value."""
    path = write_glorys(tmp_path / "g.nc", columns(LEVELS, 0.1, 0.2), columns(LEVELS, 0, 0),
                        lat=LAT, lon=LON, months=["2010-01-01"], encoding="native")
    with xr.open_dataset(path, mask_and_scale=False, decode_times=False) as raw:
        assert raw["uo"].dims == ("time", "depth", "latitude", "longitude")
        assert raw["uo"].dtype == np.int16 and raw["uo"].attrs["_FillValue"] == FILL
        assert raw["uo"].attrs["scale_factor"] == pytest.approx(SCALE)
        assert raw["time"].attrs["units"] == "hours since 1950-01-01"
        assert raw.sizes["depth"] == 50
        assert float(raw["depth"][0]) == pytest.approx(0.494025)
        np.testing.assert_allclose(np.diff(raw["longitude"].values), 1 / 12, atol=2e-5)


def test_mean_over_the_years_asked_for(tmp_path):
    """Monthly bottom vectors averaged over the selected years only; months twice: once."""
    lv = np.full((3, 4), 30)
    months = pd_months("2009-01", 36)
    u = np.stack([columns(lv, 1.0, 0.01 * (i // 12 + 1))[0] for i in range(36)])
    v = np.zeros_like(u)
    first = write_glorys(tmp_path / "a.nc", u[:24], v[:24], lat=LAT, lon=LON,
                         months=months[:24])
    second = write_glorys(tmp_path / "b.nc", u[12:], v[12:], lat=LAT, lon=LON,
                          months=months[12:])           # 2010 is in both files
    out = read_glorys_bottom([first, second], years=(2010, 2011))
    np.testing.assert_allclose(out["u_east"].values, 0.025, atol=1e-7)   # mean of .02, .03
    assert int(out["bottom_months"].max()) == 24
    with pytest.raises(InputError, match="month"):
        read_glorys_bottom([first], years=(2010, 2011))


def pd_months(start, n):
    return [str(m) + "-01" for m in np.arange(np.datetime64(start), np.datetime64(start) + n)]


def test_bad_files_are_one_clear_error(tmp_path):
    path = tmp_path / "notglorys.nc"
    xr.Dataset({"u": (("lat", "lon"), np.zeros((2, 2)))}).to_netcdf(path)
    with pytest.raises(InputError, match="'uo'"):
        read_glorys_bottom(path)
    with pytest.raises(InputError, match="not found"):
        read_glorys_bottom(tmp_path / "missing.nc")
    land = write_glorys(tmp_path / "land.nc", columns(np.zeros((3, 4), int), 0, 0),
                        columns(np.zeros((3, 4), int), 0, 0), lat=LAT, lon=LON,
                        months=["2010-01-01"])
    with pytest.raises(InputError, match="no valid"):
        read_glorys_bottom(land)


# ---------------------------------------------------------------------------------------------
# On the model grid and in the build
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def glorys_ring(tmp_path_factory):
    """80-78.5 S all round at 1/12 deg: the bottom flows east at 0.1 m s-1 under a surface
    layer of 0.5 m s-1 (both east), with the seabed at a different level in every column."""
    folder = tmp_path_factory.mktemp("data") / "glorys12_monthly"
    folder.mkdir()
    lat, lon = axis(-80.0, 19), axis(-180.0, 4320)
    levels = 5 + (np.arange(lon.size)[None, :] + 3 * np.arange(lat.size)[:, None]) % 45
    u = columns(levels, 0.5, 0.1)
    write_glorys(folder / "glorys12_uo_vo.nc", u, np.where(np.isfinite(u), 0.0, np.nan),
                 lat=lat, lon=lon, months=["2010-01-01"])
    return folder.parent


def test_bottom_currents_on_the_model_grid_are_rotated_to_grid_axes(glorys_ring):
    from featherstar.environment.bottom_currents import add_bottom_currents
    from featherstar.environment.contract import validate_environment
    from featherstar.environment.synthetic import synthetic_environment

    env = synthetic_environment(resolution=100e3, half_width=1400e3)
    out = add_bottom_currents(env, data_dir=glorys_ring)
    validate_environment(out, swim_layer="bottom")
    lam = np.deg2rad(env["lon"].values)
    # east at longitude lam on EPSG:3031 is (cos lam, -sin lam) in grid axes
    np.testing.assert_allclose(out["bottom_current_x"].values, 0.1 * np.cos(lam), atol=1e-4)
    np.testing.assert_allclose(out["bottom_current_y"].values, -0.1 * np.sin(lam), atol=1e-4)
    assert out["bottom_current_x"].attrs["units"] == "m s-1"
    assert "nearest" in out["bottom_current_x"].attrs["provenance"]   # south of 80 S
    assert "GLORYS12V1" in out.attrs["provenance_bottom_currents"]
    np.testing.assert_array_equal(out["current_x"].values, env["current_x"].values)


def test_missing_glorys_files_say_how_to_get_them(tmp_path):
    from featherstar.environment.bottom_currents import add_bottom_currents
    from featherstar.environment.synthetic import synthetic_environment

    with pytest.raises(InputError, match="copernicusmarine subset") as info:
        add_bottom_currents(synthetic_environment(), data_dir=tmp_path)
    assert "cmems_mod_glo_phy_my_0.083deg_P1M-m" in str(info.value)
    with pytest.raises(InputError, match="unknown bottom-current source"):
        add_bottom_currents(synthetic_environment(), "hycom", data_dir=tmp_path)
