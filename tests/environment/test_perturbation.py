"""What-if environments (issue 19 item 2): Perturbation, perturb_environment, build_config."""

import json

import numpy as np
import pytest

from featherstar.environment.builder import build_environment
from featherstar.environment.config import BuildConfig
from featherstar.environment.contract import open_environment, write_environment
from featherstar.environment.defaults import FieldPhysics
from featherstar.environment.perturbation import Perturbation, parse_factor, parse_shift
from featherstar.environment.production import antoine_morel_chl_tot
from featherstar.environment.readers import ferret
from featherstar.environment.whatif import (
    check_edge_over_ocean,
    perturb_environment,
    read_build_config,
)
from featherstar.errors import InputError

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())
needs_ferret = pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")


@pytest.fixture(scope="module")
def original(tmp_path_factory):
    if not HAVE_FERRET:
        pytest.skip("ferret-datasets not installed")
    path = tmp_path_factory.mktemp("whatif") / "ENV.nc"
    write_environment(build_environment(BuildConfig(resolution=100_000.0,
                                                    years=(2003, 2004))), path)
    return path, open_environment(path, load=True)


@pytest.fixture(scope="module")
def identity(original):
    path, env = original
    return perturb_environment(env, Perturbation(), source=path)


@pytest.fixture(scope="module")
def north(original):
    path, env = original
    return perturb_environment(env, Perturbation(ice_edge_shift=2.0), source=path)


@pytest.fixture(scope="module")
def scaled(original):
    path, env = original
    return perturb_environment(env, Perturbation(chlorophyll_factor=0.8,
                                                 current_speed_factor=1.2), source=path)


# --------------------------------------------------------------------------------------------
# The request
# --------------------------------------------------------------------------------------------
def test_cli_spellings_parse():
    p = Perturbation.from_options("+2deg", "x0.8", "x1.2", "off")
    assert (p.ice_edge_shift, p.chlorophyll_factor, p.current_speed_factor,
            p.slope_current) == (2.0, 0.8, 1.2, False)
    assert parse_shift("-1.5 deg") == -1.5 and parse_shift("3°") == 3.0
    assert parse_factor("*1.5", "--x") == 1.5 and parse_factor("0.25", "--x") == 0.25
    assert Perturbation().is_identity and Perturbation().describe() == "none"
    assert "ice edge +2 deg" in p.describe() and "off" in p.describe()


@pytest.mark.parametrize("kwargs, option, words", [
    ({"chlorophyll_factor": -0.5}, "--chlorophyll", "0 ... 10"),
    ({"current_speed_factor": float("nan")}, "--current-speed", "not finite"),
    ({"current_speed_factor": float("inf")}, "--current-speed", "not finite"),
    ({"ice_edge_shift": 10.5}, "--ice-edge", "-10 ... +10"),
    ({"ice_edge_shift": -11}, "--ice-edge", "-10 ... +10"),
    ({"ice_edge_shift": "north"}, "--ice-edge", "not a number"),
])
def test_invalid_requests_are_one_line_errors(kwargs, option, words):
    with pytest.raises(InputError) as err:
        Perturbation(**kwargs)
    text = str(err.value)
    assert "\n" not in text and text.startswith(option) and words in text


@pytest.mark.parametrize("call, option", [
    (lambda: parse_factor("half", "--chlorophyll"), "--chlorophyll"),
    (lambda: parse_shift("2 km"), "--ice-edge"),
    (lambda: Perturbation.from_options(slope_current="maybe"), "--slope-current"),
])
def test_invalid_spellings_are_one_line_errors(call, option):
    with pytest.raises(InputError, match=f"^{option}") as err:
        call()
    assert "\n" not in str(err.value)


def test_an_edge_moved_onto_land_everywhere_is_refused():
    lat, lon = np.meshgrid(np.linspace(-70, -60, 11), np.linspace(-180, 170, 36), indexing="ij")
    ocean = lat > -66.0                       # the coast at 66 S everywhere
    edge = np.full((12, 360), -64.0)
    edge_lon = np.arange(-180.0, 180.0)
    check_edge_over_ocean(edge, edge_lon, lat, lon, ocean, -1.0)       # still over ocean
    with pytest.raises(InputError, match="onto land everywhere") as err:
        check_edge_over_ocean(edge, edge_lon, lat, lon, ocean, -3.0)
    assert "\n" not in str(err.value)


# --------------------------------------------------------------------------------------------
# The build record
# --------------------------------------------------------------------------------------------
@needs_ferret
def test_the_build_records_what_a_rebuild_needs(original):
    path, env = original
    cfg = json.loads(env.attrs["build_config"])
    assert cfg["resolution"] == 100_000.0 and cfg["years"] == [2003, 2004]
    assert cfg["sources"]["ice"] == "default"
    assert cfg["physics"]["shelf_currents"] == "parametric"
    config = read_build_config(env, path)
    assert config.years == (2003, 2004) and config.half_width == cfg["half_width"]
    assert config.sources.describe() == env.attrs["field_sources"]
    assert config.physics.slope_current == FieldPhysics().slope_current  # tuples survive JSON


@needs_ferret
def test_a_file_without_build_record_is_refused(original):
    _, env = original
    old = env.copy()
    old.attrs = {k: v for k, v in env.attrs.items() if k != "build_config"}
    with pytest.raises(InputError, match="rebuild it") as err:
        perturb_environment(old, Perturbation(chlorophyll_factor=0.5), source="old.nc")
    assert "\n" not in str(err.value) and "old.nc" in str(err.value)


# --------------------------------------------------------------------------------------------
# The rebuild
# --------------------------------------------------------------------------------------------
MAPS = ("npp", "npp_ocean", "npp_ice", "ice_cover_mean", "seabed_energy",
        "seabed_energy_max", "seabed_energy_min", "current_x", "current_y", "current_speed",
        "tidal_speed", "years_habitable", "seabed_energy_annual")


@needs_ferret
def test_the_identity_reproduces_the_original_maps(original, identity):
    _, env = original
    for name in MAPS:
        a = np.asarray(env[name].values, float)
        b = np.asarray(identity[name].values, float)
        np.testing.assert_allclose(b, a, rtol=2e-5, atol=1e-7, equal_nan=True, err_msg=name)
    np.testing.assert_allclose(identity["habitable_share"].values,
                               env["habitable_share"].values, rtol=1e-6)  # float32 on disk
    assert identity.attrs["perturbation"] == "none"


@needs_ferret
def test_ice_edge_north_more_ice_less_ocean_npp(original, north):
    _, env = original
    ocean = env["ocean"].values
    assert north["ice_cover_mean"].values[ocean].mean() > \
        env["ice_cover_mean"].values[ocean].mean() + 0.02
    # the ocean NPP of the months the ice now covers gives way to the (smaller) ice-algae NPP;
    # npp_ocean itself is the mean of the months seen, which the longer ice season selects
    assert np.nanmean(north["npp"].values[ocean]) < 0.97 * np.nanmean(env["npp"].values[ocean])
    assert np.nanmean(north["seabed_energy"].values[ocean]) < \
        np.nanmean(env["seabed_energy"].values[ocean])
    assert np.nanmean(north["npp_ice"].values[ocean]) > np.nanmean(env["npp_ice"].values[ocean])
    np.testing.assert_array_equal(north["tidal_speed"].values, env["tidal_speed"].values)
    np.testing.assert_allclose(north["current_speed"].values, env["current_speed"].values,
                               rtol=1e-6, equal_nan=True)
    assert "+2 deg" in north.attrs["perturbation"]
    assert "what-if: ice edge +2 deg" in north["npp"].attrs["provenance"]
    assert "what-if" not in north["current_speed"].attrs["provenance"]
    assert "reused from the original" in north["tidal_speed"].attrs["provenance"]


@needs_ferret
def test_chlorophyll_factor_lowers_ocean_npp_where_ice_free(original, scaled):
    _, env = original
    ice_free = env["ocean"].values & (env["ice_cover_mean"].values == 0.0)
    assert ice_free.sum() > 50
    ratio = np.nanmedian(scaled["npp_ocean"].values[ice_free] / env["npp_ocean"].values[ice_free])
    # NPP is proportional to the column chlorophyll (Eq 4.85), which the Antoine-Morel fit
    # makes grow like Chl_sat**~0.45: a 20 % lower surface chlorophyll is ~9-11 % less NPP
    chl = np.geomspace(0.05, 3.0, 50)
    expect = antoine_morel_chl_tot(0.8 * chl) / antoine_morel_chl_tot(chl)
    assert expect.min() - 0.01 < ratio < expect.max() + 0.01, (ratio, expect.min(), expect.max())
    assert ratio < 0.95
    np.testing.assert_allclose(scaled["ice_cover_mean"].values, env["ice_cover_mean"].values,
                               rtol=1e-6, equal_nan=True)


@needs_ferret
def test_current_factor_scales_the_current_speed(original, scaled):
    _, env = original
    ocean = env["ocean"].values & (env["current_speed"].values > 1e-4)
    np.testing.assert_allclose(scaled["current_speed"].values[ocean],
                               1.2 * env["current_speed"].values[ocean], rtol=1e-5)
    np.testing.assert_allclose(scaled["current_bearing"].values[ocean],
                               env["current_bearing"].values[ocean], atol=1e-3)
    assert "surface currents x1.2" in scaled["current_x"].attrs["provenance"]


@needs_ferret
def test_slope_current_off_changes_only_the_margin(original):
    path, env = original
    off = perturb_environment(env, Perturbation(slope_current=False), source=path)
    diff = np.abs(off["current_speed"].values - env["current_speed"].values)
    ocean = env["ocean"].values
    deep = ocean & (env["depth"].values > 4000.0)
    assert np.nanmax(diff[ocean]) > 0.01          # the jets are gone somewhere
    assert np.nanmax(diff[deep]) < 0.01           # the open ocean is the background
    np.testing.assert_array_equal(off["npp"].values, env["npp"].values)
