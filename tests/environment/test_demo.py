"""The default environment from ferret-datasets (issue 3 §10) and its parametric climatologies."""

import numpy as np
import pyproj
import pytest
import xarray as xr

from featherstar.environment import builder, default_fields, real_fields
from featherstar.environment.builder import demo_environment
from featherstar.environment.config import BuildConfig
from featherstar.environment.contract import ENV_REQUIRED_VARIABLES, environment_info
from featherstar.environment.currents import ekman_surface_drift, geostrophic_surface_current
from featherstar.environment.defaults import FieldPhysics, parse_years
from featherstar.environment.food import habitability_threshold
from featherstar.environment.grid import rotate_from_grid
from featherstar.environment.parametric import (
    ChlorophyllClimatology,
    InterannualVariation,
    SeaIceClimatology,
    TidalClimatology,
    month_distance,
    seasonal_ice_cycle,
)
from featherstar.environment.readers import ferret
from featherstar.environment.readers.ferret import cloud_climatology, ferret_paths
from featherstar.errors import InputError

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())
needs_ferret = pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed "
                                  "(apt-get install -y --no-install-recommends ferret-datasets)")

RES = 50_000.0


@pytest.fixture(scope="module")
def env():
    if not HAVE_FERRET:
        pytest.skip("ferret-datasets not installed")
    return demo_environment(BuildConfig(resolution=RES))


@pytest.fixture(scope="module")
def inputs():
    if not HAVE_FERRET:
        pytest.skip("ferret-datasets not installed")
    return default_fields.demo_inputs(BuildConfig(resolution=RES),
                                      parametric=("chlorophyll", "ice"))


def _east_north(env):
    ue, vn = rotate_from_grid(env["current_x"], env["current_y"], env["grid_convergence"])
    return np.asarray(ue.values), np.asarray(vn.values)


# --------------------------------------------------------------------------------------------
# The ENV.nc contract
# --------------------------------------------------------------------------------------------
@needs_ferret
def test_demo_satisfies_the_env_contract(env, tmp_path):
    assert env.sizes["y"] == env.sizes["x"] == 133
    for name in ENV_REQUIRED_VARIABLES:
        assert name in env, name
        assert env[name].dims == ("y", "x"), name
        assert env[name].attrs.get("provenance"), name
        assert env[name].attrs.get("grid_mapping") == "spatial_ref", name
    for name in env.data_vars:
        if name != "spatial_ref":
            assert env[name].attrs.get("provenance"), name
    for name in ("x", "y", "lon", "lat"):
        assert name in env.coords
    assert env["x"].attrs["units"] == "m" and env["y"].attrs["units"] == "m"
    assert env["depth"].attrs["units"] == "m" and env["depth"].attrs["positive"] == "down"
    assert env["ocean"].dtype == bool
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean", "seabed_energy_min"):
        assert env[name].attrs["units"] == "cal m-2 d-1"
    assert env["npp"].attrs["units"] == "g m-2 d-1"
    for name in ("current_x", "current_y", "tidal_speed"):
        assert env[name].attrs["units"] == "m s-1"
    assert env["tidal_axis"].attrs["units"] == "rad"
    assert pyproj.CRS.from_wkt(env["spatial_ref"].attrs["crs_wkt"]).to_epsg() == 3031
    ocean = env["ocean"].values
    depth = env["depth"].values
    assert np.all(np.isnan(depth[~ocean])) and np.all(depth[ocean] > 0)
    for name in ("npp", "seabed_energy", "current_x", "current_y", "tidal_speed", "tidal_axis"):
        values = env[name].values
        assert np.isfinite(values[ocean]).all(), name
        assert np.isnan(values[~ocean]).all(), name
    # annual maps and the max >= mean >= min year maps
    assert env["seabed_energy_annual"].dims == ("year", "y", "x")
    assert env.sizes["year"] == 16 and int(env["year"][0]) == 2003
    mx, mean, mn = (env[f"seabed_energy_{s}"].values[ocean] for s in ("max", "mean", "min"))
    assert np.all(mx >= mean - 1e-9) and np.all(mean >= mn - 1e-9)
    np.testing.assert_allclose(env["seabed_energy"].values[ocean], mean, rtol=1e-9)
    # the parametric inputs are marked synthetic; the chlorophyll and ice are observed
    assert "synthetic" in env["tidal_speed"].attrs["provenance"]
    for name, product in (("chl_tot_mean", "MY1DMM_CHLORA"), ("ice_thickness_mean", "NSIDC"),
                          ("ice_thickness_mean", "ASPeCt")):
        assert "synthetic" not in env[name].attrs["provenance"], name
        assert product in env[name].attrs["provenance"], name
    assert "synthetic" not in env["depth"].attrs["provenance"]
    assert "ETOPO5" in env["depth"].attrs["provenance"]
    assert "Levitus" in env["current_x"].attrs["provenance"]
    assert env.attrs["source"] == "demo"
    # round trip through NetCDF
    from featherstar.environment.grid import write_netcdf

    path = write_netcdf(env, tmp_path / "ENV.nc")
    with xr.open_dataset(path) as back:
        assert back["ocean"].dtype == bool
        np.testing.assert_allclose(back["npp"].values, env["npp"].values)


@needs_ferret
def test_env_info_reports_both_habitable_shares(env):
    info = environment_info(env)
    assert info["shape"] == [133, 133]
    for key in ("habitable_share", "habitable_share_south_of_60"):
        assert 0.02 < info[key] < 0.25, (key, info[key])
    assert info["habitable_share_min"] <= info["habitable_share"] <= info["habitable_share_max"]
    assert info["habitability_threshold"] == pytest.approx(55.25, abs=0.01)
    # consistent with the per-year statistics
    assert env["habitable_share"].dims == ("year",)
    assert float(env["habitable_share"].min()) <= info["habitable_share_max"] + 1e-12
    # the demo is built from real climatologies with some parametric fields
    assert info["source"] == "demo" and info["synthetic"] is False
    assert "tidal_speed" in info["synthetic_fields"]
    assert "npp" not in info["synthetic_fields"] and "depth" not in info["synthetic_fields"]
    prov = info["field_provenance"]
    assert prov["chlorophyll"].startswith("observed") and prov["ice"].startswith("observed")
    assert prov["tides"].startswith("parametric")


# --------------------------------------------------------------------------------------------
# Currents (Fig 5.32)
# --------------------------------------------------------------------------------------------
@needs_ferret
def test_circumpolar_current_is_eastward(env):
    ue, vn = _east_north(env)
    lat = env["lat"].values
    band = env["ocean"].values & (lat >= -60.0) & (lat <= -50.0)
    assert band.sum() > 1000
    assert np.all(ue[band] > 0.0), "every ocean cell between 50 and 60 S flows eastward"
    # measured: median eastward 0.044 m s-1 (geostrophic ~0.03 + the 0-30 m mean Ekman drift
    # ~0.015; with the surface Ekman drift it was 0.127), speed 0.058
    assert 0.025 < np.median(ue[band]) < 0.08
    assert 0.035 < np.median(np.hypot(ue[band], vn[band])) < 0.10


@needs_ferret
def test_coastal_current_on_the_shelf_is_mostly_westward(env):
    ue, _ = _east_north(env)
    lat, depth = env["lat"].values, env["depth"].values
    shelf = env["ocean"].values & (lat <= -65.0) & (depth < 1000.0)
    assert shelf.sum() > 200
    assert np.mean(ue[shelf] < 0.0) > 0.7  # measured 0.80
    assert np.median(ue[shelf]) < 0.0


@needs_ferret
def test_slope_current_overlay_is_westward_by_sector_and_absent_at_the_wap(inputs):
    from featherstar.environment.grid import rotate_to_grid
    from featherstar.environment.slope_current import AntarcticSlopeCurrent

    asc = AntarcticSlopeCurrent()
    ov = default_fields.slope_current_overlay(inputs, asc)
    assert "synthetic" in ov["u_east"].attrs["provenance"]
    assert "parametric" in ov["u_east"].attrs["provenance"]
    ux, uy = rotate_to_grid(ov["u_east"].values, ov["v_north"].values,
                            inputs["grid_convergence"].values)
    speed = np.hypot(ux, uy)
    xx, yy = np.meshgrid(inputs["x"].values, inputs["y"].values)
    ccw = (xx * uy - yy * ux) / np.hypot(xx, yy)  # counter-clockwise round the pole
    jets = asc.jets(inputs["depth"].values, inputs["x"].values, inputs["y"].values,
                    inputs["lon"].values, inputs["lat"].values)
    lon, lat = inputs["lon"].values, inputs["lat"].values
    slope = inputs["ocean"].values & (np.abs(jets["isobath_distance"]) < 30e3)
    for name, (west, east) in {"Ross": (165.0, 200.0), "Weddell": (-40.0, -20.0),
                               "East Antarctica": (60.0, 90.0),
                               "Amundsen": (-120.0, -100.0)}.items():
        lon_e = np.mod(lon - west, 360.0)
        sector = slope & (lon_e < np.mod(east - west, 360.0))
        assert sector.sum() > 20, name
        assert np.mean(ccw[sector] > 0) > 0.85, name
        assert np.median(ccw[sector]) > 0.5 * asc.slope_speed, name
    assert speed.max() <= max(asc.slope_speed, asc.coastal_speed) + 1e-12
    wap = slope & (lon > -76) & (lon < -62) & (lat > -68) & (jets["coast_distance"] > 100e3)
    assert wap.sum() > 5 and np.all(speed[wap] < 1e-3)
    none = default_fields.slope_current_overlay(inputs, AntarcticSlopeCurrent(slope_speed=0.0,
                                                                     coastal_speed=0.0))
    assert np.all(none["u_east"].values == 0) and np.all(none["v_north"].values == 0)


@needs_ferret
def test_currents_have_no_false_slope_jets(env):
    speed = np.hypot(env["current_x"].values, env["current_y"].values)
    assert np.nanmax(speed) < 0.5  # the thesis's maximum is 0.5 m s-1 (Drake Passage)


def test_pairwise_reference_gives_no_flow_over_a_slope_without_gradients():
    """Uniform T/S over a sloping seabed: no pressure gradient, no current. Referencing each
    column to its own bottom would give a false jet; each pair's common level gives none."""
    z = np.array([0.0, 10, 20, 30, 50, 75, 100, 150, 200, 300, 400, 600, 800, 1000, 1200])
    lat = np.arange(-70.5, -59.0, 1.0)
    lon = np.arange(0.5, 360.0, 1.0)
    t_prof = np.linspace(2.0, -1.0, z.size)[:, None, None]
    s_prof = np.linspace(33.8, 34.7, z.size)[:, None, None]
    temp = np.broadcast_to(t_prof, (z.size, lat.size, lon.size)).copy()
    salt = np.broadcast_to(s_prof, temp.shape).copy()
    bottom = 4 + (np.arange(lat.size) % 8)  # columns of different depths, row by row
    bottom = np.broadcast_to(bottom[:, None], (lat.size, lon.size)).copy()
    bottom[:, ::7] = 3
    mask = np.arange(z.size)[:, None, None] < bottom[None]
    temp[~mask] = np.nan
    salt[~mask] = np.nan
    ds = xr.Dataset({"TEMP": (("Z", "Y", "X"), temp), "SALT": (("Z", "Y", "X"), salt)},
                    coords={"Z": z, "Y": lat, "X": lon})
    u, v, info = geostrophic_surface_current(ds, 1000.0)
    # residual < 0.2 mm s-1 from the location dependence of TEOS-10 S_A and p(z) and gsw's
    # pchip interpolation; an own-bottom reference would give jets of order 0.1-1 m s-1
    assert np.nanmax(np.abs(u)) < 1e-3 and np.nanmax(np.abs(v)) < 1e-3
    assert np.isfinite(u[1:-1]).all()
    assert info["reference_level"] == 1000.0


def test_geostrophic_current_of_a_sloping_density_surface():
    """Warmer water to the north above 1000 dbar: eastward flow in the south (thermal wind)."""
    z = np.array([0.0, 50, 100, 200, 400, 600, 800, 1000, 1500])
    lat = np.arange(-62.5, -55.0, 1.0)
    lon = np.arange(0.5, 360.0, 1.0)
    shape = (z.size, lat.size, lon.size)
    warm = (lat - lat[0])[None, :, None] * 0.2 * (1 - z / 1000.0).clip(0)[:, None, None]
    temp = np.broadcast_to(1.0 + warm, shape).copy()
    salt = np.full(shape, 34.5)
    ds = xr.Dataset({"TEMP": (("Z", "Y", "X"), temp), "SALT": (("Z", "Y", "X"), salt)},
                    coords={"Z": z, "Y": lat, "X": lon})
    u, v, _ = geostrophic_surface_current(ds, 1000.0)
    assert np.all(u[1:-1] > 0.005) and np.nanmax(np.abs(v)) < 0.1 * np.nanmin(u[1:-1])


def test_ekman_drift_is_45_degrees_left_in_the_south():
    ue, vn = ekman_surface_drift(10.0, 0.0, -60.0)
    speed = 0.0127 * 10.0 / np.sqrt(np.sin(np.deg2rad(60.0)))
    assert np.hypot(ue, vn) == pytest.approx(speed)
    assert np.degrees(np.arctan2(vn, ue)) == pytest.approx(45.0)  # north-east: left of east
    ue_n, vn_n = ekman_surface_drift(10.0, 0.0, 60.0)
    assert np.degrees(np.arctan2(vn_n, ue_n)) == pytest.approx(-45.0)


def test_ekman_layer_mean_over_a_thin_layer_is_the_surface_drift():
    from featherstar.environment.currents import ekman_layer_mean_drift

    for lat in (-60.0, 45.0):
        ue0, vn0 = ekman_surface_drift(8.0, -3.0, lat)
        ue, vn = ekman_layer_mean_drift(8.0, -3.0, lat, layer_depth=1e-5)
        assert ue == pytest.approx(ue0, rel=1e-5) and vn == pytest.approx(vn0, rel=1e-5)


def test_ekman_layer_mean_over_a_thick_layer_is_the_transport_over_h_at_90_degrees():
    from featherstar.environment.currents import ekman_depth, ekman_layer_mean_drift

    wind, lat, h = 10.0, -65.0, 5000.0  # D_E = 45 m << H
    d_e = ekman_depth(wind, 0.0, lat)
    assert d_e == pytest.approx(4.3 * wind / np.sqrt(np.sin(np.deg2rad(65.0))))
    ue, vn = ekman_layer_mean_drift(wind, 0.0, lat, layer_depth=h)
    # transport of the spiral: V0 D_E / (sqrt(2) pi), 90 degrees left of an eastward wind
    v0 = 0.0127 * wind / np.sqrt(np.sin(np.deg2rad(65.0)))
    assert np.hypot(ue, vn) * h == pytest.approx(v0 * d_e / (np.sqrt(2) * np.pi), rel=1e-6)
    assert np.degrees(np.arctan2(vn, ue)) == pytest.approx(90.0, abs=1e-6)
    ue_n, vn_n = ekman_layer_mean_drift(wind, 0.0, -lat, layer_depth=h)
    assert np.degrees(np.arctan2(vn_n, ue_n)) == pytest.approx(-90.0, abs=1e-6)


def test_ekman_layer_mean_matches_the_integrated_spiral():
    """The closed form equals a numerical mean of the spiral w0 exp(-(1 - i) pi z / D_E)."""
    from featherstar.environment.currents import ekman_depth, ekman_layer_mean_drift

    wind_u, wind_v, lat, h = -6.0, 2.0, -68.0, 30.0
    ue0, vn0 = ekman_surface_drift(wind_u, wind_v, lat)
    d_e = ekman_depth(wind_u, wind_v, lat)
    z = np.linspace(0.0, h, 20001)
    w = (ue0 + 1j * vn0) * np.exp(-(1 - 1j) * np.pi * z / d_e)
    mean = np.trapezoid(w, z) / h
    ue, vn = ekman_layer_mean_drift(wind_u, wind_v, lat, layer_depth=h)
    assert ue == pytest.approx(mean.real, rel=1e-6) and vn == pytest.approx(mean.imag, rel=1e-6)
    # weaker than the surface drift and turned further left (counter-clockwise)
    assert np.hypot(ue, vn) < np.hypot(ue0, vn0)
    turn = np.angle((ue + 1j * vn) / (ue0 + 1j * vn0))
    assert 0.0 < turn < np.pi / 2
    assert ekman_layer_mean_drift(0.0, 0.0, lat) == (0.0, 0.0)
    with pytest.raises(InputError):
        ekman_layer_mean_drift(1.0, 0.0, lat, layer_depth=0.0)


# --------------------------------------------------------------------------------------------
# Light, production and food (Figs 5.20-5.31)
# --------------------------------------------------------------------------------------------
@needs_ferret
def test_npp_and_seabed_energy_are_plausible(env):
    ocean = env["ocean"].values
    npp = env["npp"].values[ocean]
    # thesis Sec 5.7: 0.0016 to 0.6 g_C m-2 d-1 (measured here 0.0008-0.66, mean 0.19)
    assert npp.min() >= 0.0 and npp.min() < 0.01
    assert 0.3 < npp.max() < 1.5
    assert 0.1 < npp.mean() < 0.3
    assert np.nanmax(env["npp_ice"].values) < 0.1 * np.nanmax(env["npp_ocean"].values)
    energy = env["seabed_energy"].values[ocean]
    assert energy.max() < 20_000.0  # thesis: up to 14 kcal m-2 d-1
    assert (energy >= habitability_threshold()).any()
    # ASPeCt thickness (at most 2.14 m, Bellingshausen-Amundsen summer) x cover: the
    # perennial ice of the western Weddell Sea is the thickest mean (Fig 5.20a: 2.4 m)
    thick = env["ice_thickness_mean"]
    assert 0.8 < float(thick.max()) <= 2.14
    lon = env["lon"].values
    weddell = (lon > -60) & (lon < -45) & (env["lat"].values < -65) & ocean
    assert np.nanmax(thick.values[weddell]) > 0.9 * float(thick.max())


@needs_ferret
def test_demo_inputs_ferret_fields(inputs):
    ocean = inputs["ocean"].values
    cloud = inputs["cloud_fraction"].values
    assert np.isfinite(cloud[:, ocean]).all()
    assert np.nanmin(cloud) >= 0 and np.nanmax(cloud) <= 1
    assert 0.6 < np.nanmean(cloud[:, ocean]) < 0.95
    cover = inputs["coads_ice_cover"].values
    assert np.nanmax(cover) > 0.8 and np.nanmin(cover) == pytest.approx(0.0)
    weight = inputs["coads_weight"].values
    assert weight.min() >= 0 and weight.max() <= 1 and (weight > 0.5).any()
    assert 0.2 < ocean.mean() < 0.9
    assert inputs["geostrophic_valid"].values[ocean].mean() > 0.8
    assert "ETOPO5" in inputs["depth"].attrs["provenance"]


@needs_ferret
def test_monthly_chlorophyll_is_realistic(inputs):
    settings = BuildConfig(resolution=RES, years=(2003, 2003))
    chl, cloud, thickness, cover = default_fields.default_monthly(inputs, settings)
    chl, cover, thickness = (a.compute() for a in (chl, cover, thickness))
    depth = inputs["depth"].values
    deep = depth > 3000
    open_july = chl.sel(time="2003-07").values[0][deep]
    open_jan = chl.sel(time="2003-01").values[0][deep]
    assert 0.15 < np.nanmedian(open_july) < 0.3 and 0.25 < np.nanmedian(open_jan) < 0.45
    shelf = depth < 500
    bloom = chl.sel(time="2003-01").values[0][shelf]
    assert np.nanmedian(bloom) > 2.0  # shelf blooms of a few mg m-3 in summer
    winter = chl.sel(time="2003-07").values[0][shelf]
    assert np.nanmax(winter) < 1.0 if np.isfinite(winter).any() else True
    ice = cover.values >= 0.5
    assert np.all(np.isnan(chl.values[ice]))  # no satellite chlorophyll under ice
    assert np.all(thickness.values[~ice & (cover.values == 0)] == 0)
    assert "synthetic" in chl.attrs["provenance"]


@needs_ferret
def test_years_vary_with_the_circumpolar_wave_and_not_without_it():
    from featherstar.environment.builder import build_environment
    from featherstar.environment.sources import EnvironmentSources

    parametric = EnvironmentSources(chlorophyll="parametric", ice="parametric")
    kw = dict(resolution=200_000.0, years=(2003, 2006), sources=parametric)
    varying = build_environment(BuildConfig(**kw, physics=FieldPhysics(tide_days=2.0)))
    flat = build_environment(BuildConfig(**kw, physics=FieldPhysics(
        tide_days=2.0, variation=InterannualVariation(chlorophyll_amplitude=0.0,
                                                      ice_edge_amplitude=0.0))))
    a = varying["seabed_energy_annual"].values
    b = flat["seabed_energy_annual"].values
    rel_a = np.nanmax(np.abs(a[1:] / a[:1] - 1.0))
    rel_b = np.nanmax(np.abs(b[1:] / b[:1] - 1.0))
    assert rel_a > 0.1  # the wave: +-15 % chlorophyll, +-1 degree ice edge
    assert rel_b < 0.02  # repeated months: only the calendar (leap year) changes PAR


# --------------------------------------------------------------------------------------------
# Tides (Figs 5.33-5.34)
# --------------------------------------------------------------------------------------------
@needs_ferret
def test_tidal_speeds_from_mm_in_the_deep_to_m_on_shallow_shelves(env):
    ocean = env["ocean"].values
    speed = env["tidal_speed"].values
    depth = env["depth"].values
    assert np.nanmedian(speed[ocean & (depth > 3000)]) < 0.01
    assert np.nanmax(speed[ocean]) > 0.3
    axis = env["tidal_axis"].values[ocean]
    assert np.all((axis >= -np.pi / 2) & (axis < np.pi / 2))


def test_tidal_climatology_magnitudes():
    tc = TidalClimatology()
    assert tc.speed_scale(4000.0) == pytest.approx(30.0 / 4015.0)
    assert tc.speed_scale(0.0) == pytest.approx(2.0)
    assert sum(q for _, q in tc.shares) == pytest.approx(1.0)
    depth = np.full((5, 5), 100.0)
    axis = tc.axis(depth, 1000.0, np.zeros((5, 5)))
    np.testing.assert_allclose(axis, 0.0, atol=1e-12)  # flat: along the parallels
    slope = np.tile(np.arange(5.0) * 100.0, (5, 1))  # deepening along +x: isobaths along y
    axis = tc.axis(slope, 1000.0, np.zeros((5, 5)))
    assert np.all(np.abs(np.abs(axis) - np.pi / 2) < 0.1)


# --------------------------------------------------------------------------------------------
# Parametric climatologies
# --------------------------------------------------------------------------------------------
def test_chlorophyll_climatology_formula():
    c = ChlorophyllClimatology()
    assert c(6.5, 4000.0) == pytest.approx(0.20, abs=0.01)  # July, open ocean
    assert c(0.5, 4000.0) == pytest.approx(0.20 + 0.15 * np.exp(-0.5 * (0.5 / 1.5) ** 2))
    jan = c(0.5, 100.0)
    assert 2.5 < jan < 4.0 and 0.8 < c(1.5, 100.0) - c(1.5, 4000.0) < 1.2
    assert c.shelf_weight(np.nan) == 0.0
    assert month_distance(11.5, 0.0) == pytest.approx(0.5)


def test_sea_ice_climatology():
    ice = SeaIceClimatology()
    months = np.arange(12) + 0.5
    centre = ice.weddell_centre
    mean = np.mean([ice.effective_thickness(t, *centre) for t in months])
    assert mean == pytest.approx(2.4)
    w = seasonal_ice_cycle(months)
    assert np.argmin(w) == 1 and np.argmax(w) == 8  # February minimum, September maximum
    assert ice.cover(8.5, 90.0, -58.0) == 0.0 and ice.cover(8.5, 90.0, -66.0) == 1.0
    assert ice.cover(1.5, 90.0, -67.0) == 0.0  # East Antarctic coast ice-free in February
    var = InterannualVariation()
    assert var.chlorophyll_factor(0.0, 2003.0) == pytest.approx(1.15)
    assert var.ice_edge_shift(0.0, 2005.0) == pytest.approx(1.0)  # half a period later


def test_coastal_polynyas_open_the_summer_ice_next_to_the_coast():
    ice = SeaIceClimatology()
    lon, lat = -106.6, -74.0  # Amundsen Sea: perennial pack in the parametric cover
    assert ice.cover(0.5, lon, lat) == 1.0
    assert ice.cover(0.0, lon, lat, coast_distance=0.0) == pytest.approx(0.2, abs=1e-9)
    assert ice.cover(0.5, lon, lat, coast_distance=500e3) > 0.99  # offshore pack stays
    assert ice.cover(6.5, lon, lat, coast_distance=0.0) > 0.99    # no polynya in winter


def test_cloud_climatology_fills_south_by_latitude():
    lat = np.array([-90.0, -86.0, -82.0, -78.0, -74.0, -70.0, -66.0])
    lon = np.arange(0.0, 360.0, 5.0)
    values = np.full((12, lat.size, lon.size), np.nan)
    values[:, 5] = 0.8
    values[:, 6] = 0.7
    values[:, 6, 3] = np.nan
    ds = xr.Dataset({"CLD": (("T", "Y", "X"), values)}, coords={"Y": lat, "X": lon})
    cld, _, _ = cloud_climatology(ds)
    np.testing.assert_allclose(cld[:, :6], 0.8)
    np.testing.assert_allclose(cld[:, 6], 0.7)


# --------------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------------
def test_missing_ferret_files_say_how_to_install(tmp_path, monkeypatch):
    monkeypatch.setattr(ferret, "FERRET_DATA", tmp_path)
    with pytest.raises(InputError) as err:
        demo_environment(BuildConfig(resolution=500_000.0))
    text = str(err.value)
    assert "apt-get install -y --no-install-recommends ferret-datasets" in text
    assert "etopo5.cdf" in text and "levitus_climatology.cdf" in text
    (tmp_path / "etopo5.cdf").write_bytes(b"not a netcdf file")
    with pytest.raises(InputError, match="levitus_climatology.cdf"):
        ferret_paths(tmp_path)


def test_corrupt_ferret_file_is_named(tmp_path):
    for name in ferret.FERRET_FILES.values():
        (tmp_path / name).write_bytes(b"garbage")
    with pytest.raises(InputError, match="etopo5.cdf.*cannot be read"):
        default_fields.demo_inputs(BuildConfig(resolution=500_000.0), folder=tmp_path)


def test_parse_years():
    assert parse_years("2003-2018") == (2003, 2018)
    assert parse_years("2010") == (2010, 2010)
    assert parse_years((2004, 2005)) == (2004, 2005)
    for bad in ("2018-2003", "x", "1-2-3"):
        with pytest.raises(InputError):
            parse_years(bad)


def test_real_build_names_every_missing_file(tmp_path):
    with pytest.raises(InputError) as err:
        real_fields.real_input_files(tmp_path, (2003, 2004))
    text = str(err.value)
    for piece in ("IBCSO_v2_ice-surface.tif",
                  "AQUA_MODIS.20030101_20030131.L3m.MO.CHL.chlor_a.9km.nc",
                  "AQUA_MODIS.20041201_20041231.L3m.MO.CHL.chlor_a.9km.nc",
                  "tcdc.eatm.mon.mean.nc", "heff.H2003", "grid.dat",
                  "oscar_vel2004.nc", "icemotion_daily_sh_25km_2003", "CATS2008",
                  "featherstar data fetch ncep_cloud_cover", "needs a login"):
        assert piece in text, piece


# --------------------------------------------------------------------------------------------
# The real-data build, end to end on small files in the real formats
# --------------------------------------------------------------------------------------------
def _real_files(root, year=2003):
    import pandas as pd
    import rasterio
    from rasterio.transform import from_origin

    def tif(path, data, crs, transform):
        path.parent.mkdir(parents=True, exist_ok=True)
        with rasterio.open(path, "w", driver="GTiff", width=data.shape[1],
                           height=data.shape[0], count=1, dtype=data.dtype, crs=crs,
                           transform=transform) as dst:
            dst.write(data, 1)

    # IBCSO v2 (EPSG:9354), 100 km: a 400 km-radius continent, 3000 m deep sea, a 400 m shelf
    half, res = 3_500_000.0, 100_000.0
    n = int(2 * half / res)
    x = -half + res * (np.arange(n) + 0.5)
    xx, yy = np.meshgrid(x, x[::-1])
    r = np.hypot(xx, yy)
    elev = np.where(r < 1_500_000, 500.0, np.where(r < 1_800_000, -400.0, -3000.0))
    tif(root / "ibcso_v2" / "IBCSO_v2_ice-surface.tif", elev.astype("float32"), "EPSG:9354",
        from_origin(-half, half, res, res))
    # NEO chlorophyll and cloud fraction, 1 degree float GeoTIFFs
    for m in range(1, 13):
        chl = np.full((180, 360), 0.3, "float32")
        tif(root / "neo_chlorophyll" / f"MY1DMM_CHLORA_{year}-{m:02d}.FLOAT.TIFF", chl,
            "EPSG:4326", from_origin(-180, 90, 1, 1))
        cld = np.full((180, 360), 75.0, "float32")
        tif(root / "neo_cloud_fraction" / f"MODAL2_M_CLD_FR_{year}-{m:02d}.FLOAT.TIFF", cld,
            "EPSG:4326", from_origin(-180, 90, 1, 1))
    # GIOMAS binary year and grid
    g = root / "giomas"
    g.mkdir()
    shape = (276, 360)  # the real GIOMAS grid
    glon = np.linspace(0, 360, shape[1], endpoint=False)[None, :] + 0 * np.arange(
        shape[0])[:, None]
    glat = np.linspace(-89, 89, shape[0])[:, None] + 0 * glon
    np.savetxt(g / "grid.dat", np.concatenate([glon.ravel(), glat.ravel()]).reshape(-1, 8))
    heff = np.where(glat < -70, 1.0, 0.0)[None].repeat(12, 0).astype("<f4")
    (g / f"heff.H{year}").write_bytes(heff.tobytes())
    # OSCAR v1: one field a month, 0.1 m/s eastward
    olat = np.arange(79.5, -80, -1.0)
    olon = np.arange(20.5, 420, 1.0)
    times = pd.date_range(f"{year}-01-15", periods=12, freq="MS") + pd.Timedelta(days=14)
    u = np.full((12, 1, olat.size, olon.size), 0.1, "float32")
    u[:, :, olat < -65] = np.nan  # under the ice: filled by the ice drift
    (root / "oscar_v1").mkdir()
    xr.Dataset({"u": (("time", "depth", "latitude", "longitude"), u, {"units": "meter/sec"}),
                "v": (("time", "depth", "latitude", "longitude"), 0 * u,
                      {"units": "meter/sec"})},
               coords={"time": times, "depth": [15.0], "latitude": olat,
                       "longitude": olon}).to_netcdf(root / "oscar_v1" / f"oscar_vel{year}.nc")
    # NSIDC ice motion (EASE grid, cm/s, grid components)
    crs = pyproj.CRS("EPSG:3409")
    ex = np.arange(-4e6, 4.01e6, 4e5)
    (root / "nsidc_icemotion").mkdir()
    zeros = np.zeros((12, ex.size, ex.size), "float32")
    xr.Dataset({"u": (("time", "y", "x"), zeros + 2.0, {"units": "cm/s", "grid_mapping": "crs"}),
                "v": (("time", "y", "x"), zeros, {"units": "cm/s", "grid_mapping": "crs"}),
                "crs": ((), 0, crs.to_cf())},
               coords={"time": times, "x": ex, "y": ex[::-1]}).to_netcdf(
        root / "nsidc_icemotion" / f"icemotion_daily_sh_25km_{year}0101_{year}1231_v4.1.nc")
    # CATS2008 (OTIS binaries) as in test_readers
    from test_readers import _write_otis

    _write_otis(root / "cats2008" / "CATS2008")


def test_real_environment_end_to_end_on_real_format_files(tmp_path):
    _real_files(tmp_path)
    env = builder.real_environment(tmp_path, (2003, 2003), resolution=250_000.0)
    for name in ENV_REQUIRED_VARIABLES:
        assert name in env and env[name].dims == ("y", "x"), name
        assert env[name].attrs.get("provenance"), name
    ocean = env["ocean"].values
    lat = env["lat"].values
    assert ocean.any() and not ocean.all()
    assert env.attrs["source"] == "real"
    depth = env["depth"].values
    assert np.nanmax(depth) == pytest.approx(3000.0, rel=0.05)
    assert np.isfinite(env["npp"].values[ocean]).all()
    assert "NEO" in env["npp"].attrs["provenance"] or "MY1DMM" in env["npp"].attrs["provenance"]
    # OSCAR 0.1 m/s eastward north of 65 S, ice drift (0.02 m/s) fills the gap south of it
    ue, vn = _east_north(env)
    north = ocean & (lat > -63) & np.isfinite(ue)
    np.testing.assert_allclose(np.hypot(ue, vn)[north], 0.1, rtol=0.05)
    assert env.sizes["year"] == 1
