"""BuildConfig: one validated configuration per environment build (issue 18 item 2)."""

import json
from pathlib import Path

import pytest
import xarray as xr

from featherstar.dispersal.scenario import Scenario
from featherstar.environment import builder
from featherstar.environment.config import BuildConfig, load_sources
from featherstar.environment.defaults import FieldPhysics
from featherstar.environment.slope_current import AntarcticSlopeCurrent
from featherstar.environment.sources import EnvironmentSources
from featherstar.errors import InputError


def _one_line(exc: pytest.ExceptionInfo) -> str:
    text = str(exc.value)
    assert "\n" not in text
    return text


# ---- validation at construction -------------------------------------------------------------
@pytest.mark.parametrize("kwargs, words", [
    ({"resolution": -5.0}, ["resolution", "-5"]),
    ({"resolution": 0.0}, ["resolution"]),
    ({"resolution": float("nan")}, ["resolution", "finite"]),
    ({"resolution": 4e6}, ["resolution", "3.33308e+06"]),  # coarser than the half-width
    ({"half_width": -1.0}, ["half_width"]),
    ({"years": "2018-2003"}, ["not in order"]),
    ({"years": "20x3"}, ["YEAR or FIRST-LAST"]),
    ({"years": (1950, 1960)}, ["years", "observed sea-ice years 1979-2018"]),
    ({"workers": 0}, ["workers", "≥ 1"]),
    ({"workers": 2.5}, ["workers", "whole number"]),
    ({"chunk_x": 0}, ["chunk_x"]),
    ({"feeding_radius": -0.1}, ["feeding_radius"]),
    ({"cost_of_living": -1.0}, ["cost_of_living"]),
    ({"bottom_currents": "hycom"}, ["bottom_currents", "glorys"]),
    ({"sources": "demo"}, ["sources", "EnvironmentSources"]),
    ({"physics": FieldPhysics(shelf_currents="pop"),
      "sources": EnvironmentSources(currents="oscar")}, ["shelf_currents", "default currents"]),
])
def test_bad_values_are_refused_with_one_line(kwargs, words):
    with pytest.raises(InputError) as exc:
        BuildConfig(**kwargs)
    text = _one_line(exc)
    for word in words:
        assert word in text, (word, text)


@pytest.mark.parametrize("kwargs, name", [
    ({"ekman_layer_depth": 0.0}, "physics.ekman_layer_depth"),
    ({"tide_days": -1.0}, "physics.tide_days"),
    ({"ekman_angle": 120.0}, "physics.ekman_angle"),
    ({"shelf_currents": "hycom"}, "physics.shelf_currents"),
    ({"suess_cap": "yes"}, "physics.suess_cap"),
    ({"slope_current": 0.06}, "physics.slope_current"),
])
def test_bad_physics_is_refused(kwargs, name):
    with pytest.raises(InputError, match=name.replace(".", r"\.")) as exc:
        FieldPhysics(**kwargs)
    _one_line(exc)


def test_years_outside_the_observed_ice_are_fine_with_other_ice():
    assert BuildConfig(years=(1950, 1960),
                       sources=EnvironmentSources(ice="parametric")).years == (1950, 1960)
    assert BuildConfig(years="2010").years == (2010, 2010)
    assert BuildConfig(years=[2003, 2004]).years == (2003, 2004)


# ---- dict and TOML ------------------------------------------------------------------------
def test_round_trip_through_json_is_equal(tmp_path):
    config = BuildConfig(
        resolution=50_000.0, years=(2005, 2007),
        sources=EnvironmentSources(bathymetry="ibcso", data_dir=tmp_path),
        physics=FieldPhysics(ekman_angle=40.0, shelf_currents="pop",
                             slope_current=AntarcticSlopeCurrent(wap_lon=(-80.0, -60.0))),
        feeding_radius=0.2, workers=2, chunk_x=64, bottom_currents="glorys")
    data = json.loads(json.dumps(config.to_dict()))
    assert data["physics"]["slope_current"]["wap_lon"] == [-80.0, -60.0]
    assert "cost_of_living" not in data["habitability"]  # None: the species preset
    assert BuildConfig.from_dict(data) == config
    assert BuildConfig.from_dict(BuildConfig().to_dict()) == BuildConfig()


def test_toml_file_with_every_table(tmp_path):
    path = tmp_path / "build.toml"
    path.write_text('resolution = 100000.0\nyears = "2004-2005"\ndata_dir = "/data"\n'
                    '[sources]\nchlorophyll = "parametric"\n'
                    '[physics]\nshelf_currents = "pop"\ntide_days = 2.0\n'
                    '[physics.slope_current]\nslope_speed = 0.08\n'
                    '[habitability]\nfeeding_radius = 0.2\ncost_of_living = 4.0\n'
                    '[execution]\nworkers = 3\n', encoding="utf-8")
    config = BuildConfig.from_toml(path)
    assert (config.resolution, config.years) == (100_000.0, (2004, 2005))
    assert config.sources.chlorophyll == "parametric"
    assert config.sources.data_dir == Path("/data")
    assert config.physics.shelf_currents == "pop" and config.physics.tide_days == 2.0
    assert config.physics.slope_current.slope_speed == 0.08
    assert config.physics.slope_current.coastal_speed == AntarcticSlopeCurrent().coastal_speed
    assert (config.feeding_radius, config.cost_of_living, config.workers) == (0.2, 4.0, 3)


@pytest.mark.parametrize("text, words", [
    ("resolutoin = 1000.0\n", ["build.toml", "resolutoin", "did you mean 'resolution'"]),
    ("[physics]\nekman_angel = 40.0\n", ["physics.ekman_angel", "'ekman_angle'"]),
    ("[execution]\nworkers = 0\n", ["build.toml", "execution.workers"]),
    ("resolution = -5.0\n", ["build.toml", "resolution", "-5"]),
    ('years = "2018-2003"\n', ["not in order"]),
    ('years = [1950, 1960]\n', ["build.toml", "years", "1979-2018"]),
    ('[sources]\nice = "cryosat"\n', ["build.toml", "ice", "giomas"]),
    ("resolution = \n", ["build.toml", "invalid TOML"]),
])
def test_bad_toml_is_one_line_naming_file_and_key(tmp_path, text, words):
    path = tmp_path / "build.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError) as exc:
        BuildConfig.from_toml(path)
    message = _one_line(exc)
    for word in words:
        assert word in message, (word, message)


def test_old_sources_files_still_load(tmp_path):
    path = tmp_path / "sources.toml"
    path.write_text('data_dir = "/d"\n[sources]\nbathymetry = "gebco"\n', encoding="utf-8")
    sources = load_sources(path, base=EnvironmentSources.preset("real"))
    assert sources.bathymetry == "gebco" and sources.currents == "real"
    assert sources.data_dir == Path("/d")


# ---- precedence ---------------------------------------------------------------------------
def test_preset_then_file_then_arguments(tmp_path):
    path = tmp_path / "build.toml"
    path.write_text('resolution = 100000.0\nyears = "2004-2005"\n'
                    '[sources]\nbathymetry = "ibcso"\n[execution]\nworkers = 3\n',
                    encoding="utf-8")
    preset = BuildConfig.resolve("real")
    assert preset.sources.kind == "real" and preset.resolution == BuildConfig().resolution
    from_file = BuildConfig.resolve("real", path)
    assert from_file.sources.bathymetry == "ibcso" and from_file.sources.tides == "real"
    assert (from_file.resolution, from_file.years, from_file.workers) == (
        100_000.0, (2004, 2005), 3)
    given = BuildConfig.resolve("real", path, resolution=200_000.0, bathymetry="gebco",
                                workers=None, years="2010", shelf_currents=None)
    assert (given.resolution, given.years, given.workers) == (200_000.0, (2010, 2010), 3)
    assert given.sources.bathymetry == "gebco"


def test_resolve_names_an_unknown_argument():
    with pytest.raises(InputError, match="did you mean 'resolution'") as exc:
        BuildConfig.resolve("demo", resolutoin=1.0)
    _one_line(exc)


def test_data_dir_is_the_ferret_folder_when_every_field_is_default(tmp_path):
    demo = BuildConfig.resolve("demo", data_dir=tmp_path)
    assert demo.sources.ferret_dir == tmp_path and demo.sources.data_dir is None
    mixed = BuildConfig.resolve("demo", data_dir=tmp_path, ice="giomas")
    assert mixed.sources.data_dir == tmp_path and mixed.sources.ferret_dir is None


# ---- memory -------------------------------------------------------------------------------
def test_memory_estimate_grows_with_cells_and_years():
    coarse = BuildConfig(resolution=100_000.0, years=(2003, 2003))
    fine = BuildConfig(resolution=50_000.0, years=(2003, 2003))
    longer = BuildConfig(resolution=100_000.0, years=(2003, 2012))
    assert fine.memory_estimate() > 3.5 * coarse.memory_estimate()
    assert longer.memory_estimate() > coarse.memory_estimate()
    assert coarse.cells == 67


def test_a_build_too_large_for_the_machine_is_refused_before_any_work(monkeypatch):
    monkeypatch.setattr("featherstar.validation.available_memory", lambda: 10 * 2**20)
    monkeypatch.setattr(builder, "_input_files", lambda *a: pytest.fail("work was done"))
    with pytest.raises(InputError, match="resolution.*GiB|GiB.*resolution") as exc:
        builder.build_environment(BuildConfig(resolution=10_000.0))
    _one_line(exc)


def test_build_environment_wants_a_build_config():
    with pytest.raises(InputError, match="BuildConfig"):
        builder.build_environment(EnvironmentSources())


# ---- Scenario: a pure parameter set ---------------------------------------------------------
def test_scenario_does_not_look_at_the_machine_but_simulate_does(monkeypatch):
    monkeypatch.setattr("featherstar.validation.available_memory", lambda: 2**20)
    scenario = Scenario(origins=["AS"], years=10**6)  # 400 MB of events: made anyway
    from featherstar.dispersal.ensemble import run_ensemble
    from featherstar.dispersal.simulate import simulate

    with pytest.raises(InputError, match="years.*memory"):
        simulate(xr.Dataset(), scenario)
    with pytest.raises(InputError, match="years.*memory"):
        run_ensemble(xr.Dataset(), [scenario], serial=True, progress=False)


# ---- the CLI: parse -> resolve -> build -> print --------------------------------------------
def test_cli_passes_preset_file_and_options_to_one_build_config(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from featherstar.cli.env import app

    seen = []

    def fake_build(config):
        seen.append(config)
        raise InputError("stop here")

    monkeypatch.setattr(builder, "build_environment", fake_build)
    path = tmp_path / "build.toml"
    path.write_text('resolution = 100000.0\nyears = "2004-2005"\n[physics]\ntide_days = 2.0\n',
                    encoding="utf-8")
    result = CliRunner().invoke(app, ["build", "--config", str(path), "--years", "2010",
                                      "--currents", "pop", "--out", str(tmp_path / "E.nc")])
    assert result.exit_code == 2 and "stop here" in result.output
    (config,) = seen
    assert (config.resolution, config.years) == (100_000.0, (2010, 2010))
    assert config.physics.tide_days == 2.0 and config.physics.shelf_currents == "pop"
    result = CliRunner().invoke(app, ["build", "--config", str(path), "--resolution", "-5",
                                      "--out", str(tmp_path / "E.nc")])
    assert result.exit_code == 2 and "resolution" in result.output and len(seen) == 1
