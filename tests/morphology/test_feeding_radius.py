"""One name (``feeding_radius``) and one source (the species preset) per dispersal quantity."""

import math
import tomllib
from types import MappingProxyType

import pytest

from featherstar.dispersal.scenario import Scenario
from featherstar.environment.config import BuildConfig
from featherstar.environment.food import habitability_threshold
from featherstar.errors import InputError
from featherstar.morphology import species as species_module
from featherstar.morphology.species import (
    SwimPerformance,
    load_species,
    preset_defaults,
    species_text,
)


def test_preset_defaults_are_the_preset_files_numbers():
    text, _ = species_text()
    data = tomllib.loads(text)
    d = preset_defaults()
    assert d["feeding_radius"] == data["energetics"]["feeding_radius"]
    assert d["swim_cost"] == data["performance"]["swim_cost"]
    assert Scenario().feeding_radius == load_species().feeding_radius == d["feeding_radius"]
    assert math.pi * d["feeding_radius"] ** 2 == pytest.approx(0.0633, abs=5e-5)  # Tab 5.9


@pytest.fixture
def other_preset(monkeypatch):
    """The default preset with other numbers: every default must follow it."""
    values = dict(preset_defaults(), feeding_radius=0.2, metabolic_cost=3.0,
                  reproductive_cost=1.0, swim_speed=0.05, swim_cost=20.0)
    monkeypatch.setattr(species_module, "preset_defaults", lambda: MappingProxyType(values))
    return values


def test_scenario_and_build_defaults_follow_the_preset(other_preset):
    s = Scenario()
    assert (s.feeding_radius, s.metabolic_cost, s.reproductive_cost, s.swim_speed,
            s.swim_cost) == (0.2, 3.0, 1.0, 0.05, 20.0)
    assert Scenario(feeding_radius=0.1).feeding_radius == 0.1  # explicit still wins
    config = BuildConfig()
    assert config.feeding_radius is None  # None: the species preset, resolved by the build
    threshold = habitability_threshold(config.feeding_radius, config.cost_of_living)
    assert threshold == pytest.approx(4.0 / (math.pi * 0.2**2))
    assert SwimPerformance().swim_speed == 0.05


def test_species_file_without_costs_takes_the_preset(other_preset, tmp_path):
    text, _ = species_text()
    lines = [ln for ln in text.splitlines()
             if not ln.startswith(("metabolic_cost", "[performance]", "swim_speed", "swim_cost",
                                   "stroke", "source", "date"))]
    path = tmp_path / "bare.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    sp = load_species(path)
    assert sp.metabolic_cost == 3.0 and sp.reproductive_cost == 0.8  # file's own value kept
    assert (sp.swim_speed, sp.swim_cost) == (0.05, 20.0)


def test_old_name_arm_length_is_read_as_feeding_radius(tmp_path):
    assert Scenario.from_dict({"arm_length": 0.1}).feeding_radius == 0.1
    with pytest.raises(InputError, match="old name"):
        Scenario.from_dict({"arm_length": 0.1, "feeding_radius": 0.2})
    build = tmp_path / "build.toml"
    build.write_text("[habitability]\narm_length = 0.2\n", encoding="utf-8")
    assert BuildConfig.from_toml(build).feeding_radius == 0.2
    build.write_text("[habitability]\narm_length = 0.2\nfeeding_radius = 0.1\n",
                     encoding="utf-8")
    with pytest.raises(InputError, match="old name"):
        BuildConfig.from_toml(build)
    text, _ = species_text()
    path = tmp_path / "old.toml"
    path.write_text(text.replace("feeding_radius = 0.142", "arm_length = 0.15"),
                    encoding="utf-8")
    assert load_species(path).feeding_radius == 0.15
    assert load_species(path).arm_length == 0.140  # the body's arm is another quantity


def test_outputs_use_feeding_radius():
    s = Scenario().to_dict()
    assert "feeding_radius" in s and "arm_length" not in s
    hab = BuildConfig(feeding_radius=0.15).to_dict()["habitability"]
    assert hab == {"feeding_radius": 0.15}
    scenarios = tomllib.loads(
        (species_module.resources.files("featherstar") / "data" / "thesis_scenarios.toml")
        .read_text(encoding="utf-8"))
    assert "arm_length" not in str(scenarios)
