"""Tests of the EPSG:3031 model grid (thesis Sec 4.7, SPEC §8)."""

import numpy as np
import pyproj
import pytest

from featherstar.environment.grid import (
    DEFAULT_HALF_WIDTH,
    check_grid,
    convergence_angle,
    polar_stereographic_grid,
    rotate_from_grid,
    rotate_to_grid,
)
from featherstar.errors import InputError


@pytest.fixture(scope="module")
def coarse():
    return polar_stereographic_grid(resolution=200_000.0, half_width=DEFAULT_HALF_WIDTH)


def test_default_grid_is_801_squared_with_exact_edges():
    ds = polar_stereographic_grid()
    assert ds.sizes == {"y": 801, "x": 801}
    res = ds.attrs["resolution"]
    assert res == pytest.approx(8322.29, abs=0.01)
    assert ds.x.values[0] - res / 2 == pytest.approx(-3333076.28, abs=1e-6)
    assert ds.x.values[-1] + res / 2 == pytest.approx(3333076.28, abs=1e-6)
    assert ds.y.values[0] + res / 2 == pytest.approx(3333076.28, abs=1e-6)
    assert np.all(np.diff(ds.y.values) < 0)  # y decreasing (north-up raster layout)
    assert ds.rio.crs.to_epsg() == 3031
    # the centre cell of an odd grid is the pole
    assert ds.lat.values[400, 400] == pytest.approx(-90.0)
    assert 0.0 < ds.south_of_60.mean() < 1.0


def test_cf_attributes_and_provenance_everywhere(coarse):
    assert coarse.x.attrs["standard_name"] == "projection_x_coordinate"
    assert coarse.y.attrs["standard_name"] == "projection_y_coordinate"
    assert coarse.x.attrs["units"] == "m"
    for name in [*coarse.data_vars, "x", "y", "lon", "lat", "spatial_ref"]:
        assert "provenance" in coarse[name].attrs, name
    for name in coarse.data_vars:
        assert coarse[name].attrs["grid_mapping"] == "spatial_ref"
    assert "grid_mapping_name" in coarse.spatial_ref.attrs


@pytest.mark.parametrize("res", [1_000_000.0, 333_333.0, 50_000.0])
def test_any_resolution(res):
    ds = polar_stereographic_grid(resolution=res, half_width=1_000_000.0)
    n = round(2e6 / res)
    assert ds.sizes["x"] == ds.sizes["y"] == n
    assert ds.attrs["resolution"] == pytest.approx(2e6 / n)


def test_lon_lat_match_pyproj(coarse):
    t = pyproj.Transformer.from_crs(3031, 4326, always_xy=True)
    lon, lat = t.transform(coarse.x.values[3], coarse.y.values[5])
    assert coarse.lon.values[5, 3] == pytest.approx(lon)
    assert coarse.lat.values[5, 3] == pytest.approx(lat)
    assert np.all(coarse.south_of_60.values == (coarse.lat.values <= -60))


def test_cell_area_matches_geodesic_polygon(coarse):
    geod = pyproj.Geod(ellps="WGS84")
    t = pyproj.Transformer.from_crs(3031, 4326, always_xy=True)
    res = coarse.attrs["resolution"]
    for j, i in [(16, 16), (0, 0), (5, 20), (16, 30)]:
        x0, y0 = coarse.x.values[i], coarse.y.values[j]
        s = np.linspace(-0.5, 0.5, 41)[:-1] * res
        xs = np.concatenate([x0 + s, x0 + res / 2 + 0 * s, x0 - s, x0 - res / 2 + 0 * s])
        ys = np.concatenate([y0 - res / 2 + 0 * s, y0 + s, y0 + res / 2 + 0 * s, y0 - s])
        lon, lat = t.transform(xs, ys)
        area, _ = geod.polygon_area_perimeter(lon, lat)
        assert coarse.cell_area.values[j, i] == pytest.approx(abs(area), rel=2e-3)


def test_convergence_is_minus_longitude_on_3031(coarse):
    expected = np.angle(np.exp(-1j * np.deg2rad(coarse.lon.values)))
    diff = np.angle(np.exp(1j * (coarse.grid_convergence.values - expected)))
    assert np.max(np.abs(diff)) < 1e-5
    # generic function on another CRS (EASE-Grid South, same orientation)
    g = convergence_angle("EPSG:3409", 1e6, 0.0)
    assert g == pytest.approx(-np.pi / 2, abs=1e-4)


def test_rotation_to_grid_and_back(coarse):
    # north points away from the pole: +y on the +y axis (lon 0), +x on the +x axis (lon 90)
    j0 = coarse.sizes["y"] // 2
    i_east = coarse.sizes["x"] - 1
    ux, uy = rotate_to_grid(0.0, 1.0, coarse.grid_convergence.values[j0, i_east])
    assert (ux, uy) == pytest.approx((1.0, 0.0), abs=1e-6)
    ux, uy = rotate_to_grid(0.0, 1.0, coarse.grid_convergence.values[0, j0])
    assert (ux, uy) == pytest.approx((0.0, 1.0), abs=1e-6)
    rng = np.random.default_rng(1)
    u, v = rng.normal(size=(2, *coarse.lon.shape))
    gx, gy = rotate_to_grid(u, v, coarse)
    assert np.allclose(np.hypot(gx, gy), np.hypot(u, v))
    ub, vb = rotate_from_grid(gx, gy, coarse)
    assert np.allclose(ub, u) and np.allclose(vb, v)


def test_rotation_matches_projected_displacement(coarse):
    """A small east/north step, mapped by PROJ, moves along the rotated vector."""
    t = pyproj.Transformer.from_crs(4326, 3031, always_xy=True)
    lon, lat = -120.0, -65.0
    x0, y0 = t.transform(lon, lat)
    x1, y1 = t.transform(lon + 1e-4 / np.cos(np.deg2rad(lat)), lat + 1e-4)  # NE step
    gamma = convergence_angle("EPSG:3031", x0, y0)
    gx, gy = rotate_to_grid(1.0, 1.0, gamma)
    step = np.array([x1 - x0, y1 - y0])
    assert np.dot(step / np.linalg.norm(step), [gx, gy]) / np.hypot(gx, gy) > 0.9999


@pytest.mark.parametrize("res", [0.0, -5.0, float("nan"), 1e9])
def test_bad_resolution(res):
    with pytest.raises(InputError, match="resolution"):
        polar_stereographic_grid(resolution=res)


def test_check_grid_accepts_grid_and_rejects_bad_ones(coarse):
    check_grid(coarse, require=["cell_area"])
    with pytest.raises(InputError, match="wrong CRS"):
        check_grid(coarse.rio.write_crs("EPSG:3976"), source="a.nc")
    other = polar_stereographic_grid(resolution=400_000.0)
    with pytest.raises(InputError, match="grid mismatch") as exc:
        check_grid(other, source="b.nc", like=coarse)
    assert exc.value.source == "b.nc" and exc.value.variable == "x"
    with pytest.raises(InputError, match="missing variable"):
        check_grid(coarse, require=["depth"])
    with pytest.raises(InputError, match="no 'x' coordinate"):
        check_grid(coarse.rename(x="col"))
    no_crs = coarse.drop_vars("spatial_ref")
    for name in no_crs.data_vars:
        no_crs[name].attrs.pop("grid_mapping", None)
    with pytest.raises(InputError, match="no coordinate reference system"):
        check_grid(no_crs)
    with pytest.raises(InputError, match="not monotonic"):
        check_grid(coarse.assign_coords(x=np.r_[coarse.x.values[1::-1], coarse.x.values[2:]]))


def test_write_netcdf_round_trip_and_atomic(coarse, tmp_path):
    import xarray as xr

    from featherstar.environment.grid import write_netcdf

    path = write_netcdf(coarse, tmp_path / "grid.nc")
    back = xr.open_dataset(path, decode_coords="all")
    assert back.rio.crs.to_epsg() == 3031
    assert back.south_of_60.dtype == bool
    assert "provenance" in back.cell_area.attrs
    np.testing.assert_allclose(back.cell_area, coarse.cell_area)
    back.close()
    bad = coarse.copy()
    bad.attrs["unserialisable"] = {"a": 1}
    with pytest.raises((TypeError, ValueError)):
        write_netcdf(bad, tmp_path / "out" / "env.nc")
    assert list((tmp_path / "out").iterdir()) == []  # no partial file, no temporary
    with pytest.raises(InputError, match="wrong CRS"):
        write_netcdf(coarse.rio.write_crs("EPSG:4326"), tmp_path / "out" / "env.nc")


def test_a_fresh_grid_writes_and_writes_again(tmp_path):
    """Straight from the constructor (no earlier test touching it), and with rioxarray's
    ``grid_mapping`` also in a variable's encoding: written, the CRS read back, input intact."""
    import xarray as xr

    from featherstar.environment.grid import write_netcdf

    grid = polar_stereographic_grid(resolution=400_000.0, half_width=DEFAULT_HALF_WIDTH)
    grid["cell_area"].encoding["grid_mapping"] = "spatial_ref"
    for name in ("a.nc", "b.nc"):
        write_netcdf(grid, tmp_path / name)
        with xr.open_dataset(tmp_path / name, decode_coords="all") as back:
            assert back.rio.crs == grid.rio.crs
            assert back["cell_area"].attrs.get("grid_mapping", back["cell_area"].encoding.get(
                "grid_mapping")) == "spatial_ref"
    assert grid["cell_area"].encoding["grid_mapping"] == "spatial_ref"  # the input unchanged
