"""Surface currents: ice-drift gap filling, long-term mean, rotation to grid axes (Fig 5.32)."""

import numpy as np
import pandas as pd
import pyproj
import pytest
import xarray as xr

from featherstar.environment import currents as cur
from featherstar.environment.grid import convergence_angle
from featherstar.errors import InputError

R = 2.0e6  # m from the pole
X = np.array([-R, 0.0, R])
Y = np.array([R, 0.0, -R])  # y decreasing, as in the project's grid
# cells of the 3 x 3 grid at longitudes 0, 90E, 180, 90W (row, column)
AT_LON = {0.0: (0, 1), 90.0: (1, 2), 180.0: (2, 1), -90.0: (1, 0)}


def monthly(u, v, n=12, units="m s-1", start="2003-01-01", x=X, y=Y):
    """A monthly (time, y, x) dataset with constant or given east/north components."""
    time = pd.date_range(start, periods=n, freq="MS")
    shape = (n, y.size, x.size)
    data = {}
    for name, val in (("u_east", u), ("v_north", v)):
        arr = np.broadcast_to(np.asarray(val, float), shape).copy()
        data[name] = xr.DataArray(arr, dims=("time", "y", "x"), attrs={"units": units})
    return xr.Dataset(data, coords={"time": time, "y": y, "x": x},
                      attrs={"provenance": "synthetic test currents"})


# ------------------------------------------------------------------ geometry
@pytest.mark.parametrize("lon", [0.0, 30.0, 90.0, 135.0, 179.0, -45.0, -90.0, -170.0])
@pytest.mark.parametrize("lat", [-60.0, -75.0, -89.0])
def test_convergence_from_longitude_matches_pyproj(lon, lat):
    factors = pyproj.Proj("EPSG:3031").get_factors(lon, lat)
    expected = np.deg2rad(factors.meridian_convergence)
    got = cur.convergence_from_longitude(lon)
    assert np.angle(np.exp(1j * (got - expected))) == pytest.approx(0.0, abs=1e-9)


def test_convergence_from_longitude_matches_grid_module():
    tr = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:3031", always_xy=True)
    lon = np.array([-179.5, -120.0, -30.0, 0.0, 45.0, 100.0, 170.0])
    x, y = tr.transform(lon, np.full(lon.shape, -70.0))
    got = cur.convergence_from_longitude(lon)
    ref = convergence_angle("EPSG:3031", x, y)
    assert np.allclose(np.angle(np.exp(1j * (got - ref))), 0.0, atol=1e-6)


def test_convergence_from_longitude_wraps_to_half_open_interval():
    g = cur.convergence_from_longitude(np.array([180.0, -180.0, 360.0]))
    assert np.all(g > -np.pi) and np.all(g <= np.pi)
    assert g[0] == pytest.approx(np.pi) and g[1] == pytest.approx(np.pi)


@pytest.mark.parametrize("lon, ex, ey", [
    (0.0, 1.0, 0.0),     # at lon 0 east is grid +x
    (90.0, 0.0, -1.0),   # at 90E east is grid -y (clockwise around the pole)
    (180.0, -1.0, 0.0),  # at 180 east is grid -x
    (-90.0, 0.0, 1.0),   # at 90W east is grid +y
])
def test_uniform_eastward_current_rotates_to_expected_grid_direction(lon, ex, ey):
    out = cur.mean_grid_currents(monthly(0.1, 0.0))
    j, i = AT_LON[lon]
    assert float(out["current_x"][j, i]) == pytest.approx(0.1 * ex, abs=1e-9)
    assert float(out["current_y"][j, i]) == pytest.approx(0.1 * ey, abs=1e-9)
    assert float(out["current_speed"][j, i]) == pytest.approx(0.1)
    assert float(out["current_bearing"][j, i]) == pytest.approx(90.0, abs=1e-6)
    diff = float(out["current_direction"][j, i]) - np.arctan2(ey, ex)
    assert np.angle(np.exp(1j * diff)) == pytest.approx(0.0, abs=1e-9)


def test_northward_current_points_away_from_the_pole():
    out = cur.mean_grid_currents(monthly(0.0, 0.2))
    for lon, (j, i) in AT_LON.items():
        outward = np.array([X[i], Y[j]]) / R
        vec = np.array([float(out["current_x"][j, i]), float(out["current_y"][j, i])])
        assert np.allclose(vec, 0.2 * outward, atol=1e-9), lon
        assert float(out["current_bearing"][j, i]) == pytest.approx(0.0, abs=1e-6) or float(
            out["current_bearing"][j, i]) == pytest.approx(360.0, abs=1e-6)


def test_rotation_uses_a_given_grid_convergence_in_degrees():
    mean = cur.long_term_mean(monthly(0.1, 0.0), min_months=1)
    gamma = xr.DataArray(np.full((3, 3), 90.0), dims=("y", "x"), coords={"y": Y, "x": X},
                         attrs={"units": "degree"})
    out = cur.currents_on_grid(mean, gamma)
    # gamma = 90 deg: east is grid +y everywhere
    assert np.allclose(out["current_x"], 0.0, atol=1e-12)
    assert np.allclose(out["current_y"], 0.1)


def test_speed_and_direction_bearing_conventions():
    speed, direction, bearing = cur.speed_and_direction(np.array([0.0, -1.0]),
                                                        np.array([2.0, 0.0]), 0.0)
    assert np.allclose(speed, [2.0, 1.0])
    assert np.allclose(direction, [np.pi / 2, np.pi])
    assert np.allclose(bearing, [0.0, 270.0])  # gamma = 0: grid north is true north


# ------------------------------------------------------------------ gap filling
def test_ice_drift_fills_only_gaps():
    ocean = monthly(0.1, 0.05, n=3)
    ocean["u_east"][0, 0, 0] = np.nan          # gap in one component only
    ocean["v_north"][1, 2, 2] = np.nan
    ocean["u_east"][2, 1, 1] = np.nan
    ocean["v_north"][2, 1, 1] = np.nan
    ice = monthly(-0.3, 0.2, n=3)
    ice["u_east"][2, 1, 1] = np.nan            # no ice drift there either
    out = cur.fill_with_ice_drift(ocean, ice)
    src = out["current_source"].values
    filled = src == cur.SOURCE_FLAGS["ice_drift"]
    assert filled.sum() == 2 and filled[0, 0, 0] and filled[1, 2, 2]
    assert float(out["u_east"][0, 0, 0]) == -0.3 and float(out["v_north"][0, 0, 0]) == 0.2
    assert src[2, 1, 1] == cur.SOURCE_FLAGS["missing"]
    assert np.isnan(out["u_east"][2, 1, 1]) and np.isnan(out["v_north"][2, 1, 1])
    keep = src == cur.SOURCE_FLAGS["ocean_current"]
    assert keep.sum() == 27 - 3
    assert np.all(out["u_east"].values[keep] == 0.1)
    assert np.all(out["v_north"].values[keep] == 0.05)
    assert "ice drift" in out["u_east"].attrs["provenance"]


def test_ice_drift_matched_by_month_and_missing_months_not_filled():
    ocean = monthly(0.1, 0.0, n=3)
    ocean["u_east"][:, 0, 0] = np.nan
    ice = monthly(0.5, 0.0, n=2)
    ice["time"] = pd.to_datetime(["2003-02-15", "2003-03-15"])  # Feb and Mar, mid-month
    out = cur.fill_with_ice_drift(ocean, ice)
    assert np.isnan(out["u_east"][0, 0, 0])           # January has no ice drift
    assert np.allclose(out["u_east"][1:, 0, 0], 0.5)


def test_ice_drift_in_cm_per_s_is_converted():
    ocean = monthly(0.1, 0.0, n=2)
    ocean["u_east"][:, 1, 1] = np.nan
    ice = monthly(20.0, -10.0, n=2, units="cm s-1")
    out = cur.fill_with_ice_drift(ocean, ice)
    assert np.allclose(out["u_east"][:, 1, 1], 0.2)
    assert np.allclose(out["v_north"][:, 1, 1], -0.1)


# ------------------------------------------------------------------ long-term mean
def test_long_term_mean_is_vector_mean_of_valid_months_with_minimum_count():
    ds = monthly(np.arange(12.0)[:, None, None] / 100.0, 0.0)
    ds["u_east"][:6, 0, 0] = np.nan  # only 6 valid months in this cell
    mean = cur.long_term_mean(ds, min_months=7)
    assert np.isnan(mean["u_east"][0, 0])
    assert int(mean["current_months"][0, 0]) == 6
    assert float(mean["u_east"][1, 1]) == pytest.approx(np.mean(np.arange(12.0)) / 100.0)
    mean6 = cur.long_term_mean(ds, min_months=6)
    assert float(mean6["u_east"][0, 0]) == pytest.approx(np.mean(np.arange(6.0, 12.0)) / 100.0)


def test_min_months_larger_than_record_is_an_error():
    with pytest.raises(InputError, match="min_months"):
        cur.long_term_mean(monthly(0.1, 0.0, n=6))


def test_outputs_have_cf_attributes_and_provenance():
    out = cur.mean_grid_currents(monthly(0.1, 0.0))
    for name in ("current_x", "current_y", "current_speed", "current_direction",
                 "current_bearing", "current_months", "ice_drift_months"):
        assert "units" in out[name].attrs, name
        assert "synthetic test currents" in out[name].attrs["provenance"], name
    assert out["current_speed"].attrs["standard_name"] == "sea_water_speed"
    assert out["current_x"].attrs["units"] == "m s-1"


def test_dask_backed_inputs_stay_lazy_and_agree():
    ds = monthly(0.1, -0.03)
    ds["u_east"][3:, 0, 0] = np.nan
    ice = monthly(0.2, 0.1)
    eager = cur.mean_grid_currents(ds, ice)
    lazy = cur.mean_grid_currents(ds.chunk({"time": 4}), ice.chunk({"time": 4}))
    assert lazy["current_x"].chunks is not None
    xr.testing.assert_allclose(eager["current_x"], lazy["current_x"].compute())
    assert int(lazy["ice_drift_months"][0, 0]) == 9


# ------------------------------------------------------------------ bad input
def test_nan_only_month_is_an_error():
    ds = monthly(0.1, 0.0, n=3)
    ds["u_east"][1] = np.nan
    with pytest.raises(InputError, match="2003-02") as err:
        cur.fill_with_ice_drift(ds)
    assert err.value.variable == "u_east"
    assert err.value.fix


def test_missing_variable_is_an_error():
    ds = monthly(0.1, 0.0).drop_vars("v_north")
    with pytest.raises(InputError) as err:
        cur.mean_grid_currents(ds)
    assert err.value.variable == "v_north"


def test_mismatched_grids_are_an_error():
    ocean = monthly(0.1, 0.0)
    ice = monthly(0.1, 0.0, x=X * 1.5, y=Y * 1.5)
    with pytest.raises(InputError, match="grid mismatch"):
        cur.fill_with_ice_drift(ocean, ice)
    gamma = xr.DataArray(np.zeros((2, 2)), dims=("y", "x"),
                         coords={"y": Y[:2], "x": X[:2]})
    with pytest.raises(InputError, match="grid mismatch"):
        cur.currents_on_grid(cur.long_term_mean(ocean), gamma)


def test_unknown_units_and_wrong_dims_are_errors():
    with pytest.raises(InputError, match="units"):
        cur.fill_with_ice_drift(monthly(0.1, 0.0, units="furlong/fortnight"))
    ds = monthly(0.1, 0.0).isel(time=0)
    with pytest.raises(InputError, match="dims"):
        cur.fill_with_ice_drift(ds)


def test_grid_dataset_supplies_the_convergence():
    from featherstar.environment.grid import polar_stereographic_grid

    grid = polar_stereographic_grid(resolution=R, half_width=1.5 * R)
    assert np.allclose(grid["x"], X) and np.allclose(grid["y"], Y)
    with_grid = cur.mean_grid_currents(monthly(0.1, 0.02), convergence=grid)
    default = cur.mean_grid_currents(monthly(0.1, 0.02))
    xr.testing.assert_allclose(with_grid["current_x"], default["current_x"])
    xr.testing.assert_allclose(with_grid["current_y"], default["current_y"])
    lon = grid["lon"].values
    ok = np.hypot(*np.meshgrid(X, Y)) > 0  # the pole has no direction
    g = cur.convergence_from_longitude(lon)
    assert np.allclose(np.angle(np.exp(1j * (g - grid["grid_convergence"].values)))[ok], 0.0,
                       atol=1e-6)


def test_coastal_no_normal_flow_removes_only_the_onshore_part():
    from featherstar.environment.currents import coastal_no_normal_flow

    x = np.arange(10) * 10e3
    y = np.arange(8) * 10e3
    d = np.broadcast_to(x[None, :], (8, 10)).astype(float)  # land at x = 0, offshore is +x
    ux = np.full((8, 10), -0.05)   # onshore
    uy = np.full((8, 10), 0.02)    # along-shore
    nx, ny = coastal_no_normal_flow(ux, uy, d, x, y, width=10e3)
    np.testing.assert_allclose(ny, 0.02)                       # along-shore kept
    np.testing.assert_allclose(nx[:, 1], 0.0, atol=1e-15)      # first cell: fully removed
    # beyond 1.5 cells (15 km) the weight decays: exp(-(20 - 15)/10) at the second cell
    np.testing.assert_allclose(nx[:, 2], -0.05 * (1 - np.exp(-0.5)))
    assert np.allclose(nx[:, -1], -0.05, atol=1e-4)
    off, _ = coastal_no_normal_flow(-ux, uy, d, x, y, width=10e3)
    np.testing.assert_allclose(off, 0.05)                      # offshore flow untouched


def test_coastal_no_normal_flow_blocks_diagonal_neighbours_of_land():
    """A square island: every cell sharing an edge or a corner with it (1 or sqrt(2) cells
    away) keeps no component towards the island, whatever the current."""
    from featherstar.environment.currents import coast_distance_of, coastal_no_normal_flow

    n, res = 21, 5e3
    x = (np.arange(n) - n // 2) * res
    y = x[::-1].copy()
    ocean = np.ones((n, n), bool)
    ocean[9:12, 9:12] = False
    d = coast_distance_of(ocean, res)
    rng = np.random.default_rng(1)
    ux, uy = rng.normal(0, 0.1, (2, n, n))
    cx, cy = coastal_no_normal_flow(ux, uy, d, x, y, width=5e3)
    xx, yy = np.meshgrid(x, y)
    ring = ocean & (d <= 1.5 * res)
    assert ring.sum() == 16
    # direction to the island centre from each ring cell
    towards = (cx * -xx + cy * -yy)[ring]
    assert np.all(towards <= 1e-12)
    far = d > 9 * res  # weight exp(-(45 - 7.5)/5) < 1e-3
    np.testing.assert_allclose(cx[far], ux[far], atol=1e-3 * np.abs(ux).max())


def test_coastal_boundary_weight_is_one_then_decays():
    from featherstar.environment.currents import coastal_boundary_weight

    w = coastal_boundary_weight(np.array([0.0, 10e3, 15e3, 40e3, np.inf]), 15e3, 25e3)
    np.testing.assert_allclose(w, [1.0, 1.0, 1.0, np.exp(-1.0), 0.0])
    np.testing.assert_allclose(coastal_boundary_weight([10e3, 20e3], 15e3, 0.0), [1.0, 0.0])
