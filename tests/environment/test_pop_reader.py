"""CCSM POP 5 m velocity of libncarg-data (pop.nc): reader and shelf-band source, on small
files written in the same layout (the tests never need the Debian package)."""

import numpy as np
import pytest
import xarray as xr

from featherstar.environment.readers import read_pop_velocity, regrid_to
from featherstar.errors import InputError


def _pop_file(path, u_cm=10.0, v_cm=-5.0, units="centimeter/s"):
    """pop.nc layout: urot, vrot (nlat, nlon) cm/s at z_t = 500.622 cm; lat2d, lon2d 0-360."""
    lat = np.linspace(-79.5, -30.5, 50)  # no rows at the pole (POP has a displaced pole)
    lon = np.arange(0.5, 360.0, 2.0)
    lon2d, lat2d = np.meshgrid(lon, lat)
    u = np.full(lon2d.shape, u_cm, "float32")
    v = np.full(lon2d.shape, v_cm, "float32")
    u[lat2d < -77] = np.nan  # model land
    v[lat2d < -77] = np.nan
    attrs = {"cell_methods": "time: mean", "units": units, "z_t": np.float32(500.622)}
    ds = xr.Dataset({"urot": (("nlat", "nlon"), u, dict(attrs, long_name="Zonal Velocity")),
                     "vrot": (("nlat", "nlon"), v, dict(attrs, long_name="Meridional Velocity")),
                     "t": (("nlat", "nlon"), np.zeros_like(u))},
                    coords={"lat2d": (("nlat", "nlon"), lat2d.astype("float32")),
                            "lon2d": (("nlat", "nlon"), lon2d.astype("float32"))})
    ds.to_netcdf(path)
    return path


def test_reader_keeps_native_units_and_wraps_longitudes(tmp_path):
    pop = read_pop_velocity(_pop_file(tmp_path / "pop.nc"))
    assert pop["u_east"].attrs["units"] == "cm s-1"
    assert pop["u_east"].dims == ("j", "i") and pop["lon"].dims == ("j", "i")
    assert pop["lon"].values.min() >= -180 and pop["lon"].values.max() < 180
    assert pop.attrs["depth"] == pytest.approx(5.006, abs=1e-3)
    lat = pop["lat"].values
    assert np.all(np.isnan(pop["u_east"].values[lat < -77]))
    np.testing.assert_allclose(pop["v_north"].values[lat > -77], -5.0)
    assert "POP" in pop["u_east"].attrs["provenance"]


def test_reader_errors_name_the_file_and_the_fix(tmp_path):
    with pytest.raises(InputError, match="libncarg-data"):
        read_pop_velocity(tmp_path / "missing.nc")
    with pytest.raises(InputError, match="units"):
        read_pop_velocity(_pop_file(tmp_path / "bad.nc", units="furlong/fortnight"))
    (tmp_path / "junk.nc").write_bytes(b"not netcdf")
    with pytest.raises(InputError, match="cannot be read"):
        read_pop_velocity(tmp_path / "junk.nc")


def test_uniform_pop_field_regrids_to_the_same_east_north_vector(tmp_path):
    from featherstar.environment.grid import polar_stereographic_grid

    grid = polar_stereographic_grid(400_000.0)
    pop = regrid_to(read_pop_velocity(_pop_file(tmp_path / "pop.nc")), grid, "bilinear")
    lat = grid["lat"].values
    ok = np.isfinite(pop["u_east"].values)
    assert ok[lat > -75].all()
    np.testing.assert_allclose(pop["u_east"].values[ok], 10.0, rtol=1e-5)


def test_pop_shelf_band_replaces_the_currents_on_the_shelf_only(tmp_path):
    from featherstar.environment import default_fields
    from featherstar.environment.config import BuildConfig
    from featherstar.environment.readers import ferret

    if not all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values()):
        pytest.skip("ferret-datasets not installed")
    settings = BuildConfig(resolution=200_000.0)
    inputs = default_fields.demo_inputs(settings)
    path = _pop_file(tmp_path / "pop.nc", u_cm=-7.0, v_cm=0.0)
    band = default_fields.pop_shelf_band(inputs, path=path)
    w = band["weight"].values
    assert w.max() == pytest.approx(1.0) and w.min() == 0.0
    both = default_fields.default_currents(inputs, shelf_currents="pop", pop_file=path)
    param = default_fields.default_currents(inputs)
    ocean = inputs["ocean"].values
    full = ocean & (w > 0.999)
    assert full.sum() > 10
    np.testing.assert_allclose(both["u_east"].values[:, full], -0.07, atol=1e-6)
    off = ocean & (w == 0.0)
    assert off.sum() > 10
    np.testing.assert_allclose(both["u_east"].values[:, off], param["u_east"].values[:, off])
    assert "POP" in both["u_east"].attrs["provenance"]
    with pytest.raises(InputError, match="shelf currents"):
        default_fields.default_currents(inputs, shelf_currents="hycom")
