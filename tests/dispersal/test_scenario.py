"""Scenario validation (bad configs fail with one clear InputError)."""

import pickle

import pytest

from featherstar.dispersal.scenario import NAMED_ORIGINS, Scenario, parse_origin
from featherstar.errors import InputError


def test_defaults_are_the_tab_5_9_preset():
    s = Scenario()
    assert s.swim_speed == 0.029 and s.swim_cost == 12.3
    assert s.cost_of_living == pytest.approx(3.5)
    assert s.feeding_area == pytest.approx(0.0633, abs=1e-4)
    assert s.pelagic_days == 75 and s.tides == "zigzag" and s.currents
    assert s.spawning_date == (12, 1) and s.spawning_offset == 334.0
    assert s.origins == ("AS",)


def test_frozen_hashable_and_picklable():
    s = Scenario(origins=["ap", (-70, 10)])
    assert s.origins == ("AP", (-70.0, 10.0))
    with pytest.raises(AttributeError):
        s.years = 3
    assert hash(s) == hash(pickle.loads(pickle.dumps(s)))
    assert Scenario.from_dict(s.to_dict()) == s


def test_bare_pair_and_string_origins():
    assert Scenario(origins=(-70.0, 10.0)).origins == ((-70.0, 10.0),)
    assert Scenario(origins="-70,190").origins == ((-70.0, -170.0),)
    assert parse_origin(" ws ") == "WS"
    assert set(NAMED_ORIGINS) == {"AP", "AS", "KP", "RS", "WS"}


@pytest.mark.parametrize("kwargs, variable", [
    ({"origins": "XX"}, "origin"),
    ({"origins": "-95,0"}, "origin"),
    ({"origins": ()}, "origins"),
    ({"pelagic_days": -1}, "pelagic_days"),
    ({"swim_speed": -0.1}, "swim_speed"),
    ({"swim_cost": 0}, "swim_cost"),
    ({"feeding_radius": 0}, "feeding_radius"),
    ({"tides": "sometimes"}, "tides"),
    ({"productivity": "median"}, "productivity"),
    ({"years": 0}, "years"),
    ({"years": 2.5}, "years"),
    ({"spawning_date": "02-30"}, "spawning_date"),
    ({"maturity_delay": -3}, "maturity_delay"),
    ({"currents": "yes"}, "currents"),
])
def test_bad_values_raise_one_clear_error(kwargs, variable):
    with pytest.raises(InputError) as err:
        Scenario(**kwargs)
    assert err.value.variable == variable
    assert "\n" not in str(err.value)


def test_unknown_key_in_dict():
    with pytest.raises(InputError, match="unknown scenario key"):
        Scenario.from_dict({"origin": "AS"})


def test_from_species_takes_the_preset_and_a_users_file(tmp_path):
    """Species is the single source: the preset reproduces Tab 5.9, a user's file its own."""
    from featherstar.morphology import load_species
    from featherstar.morphology.species import species_text

    preset = Scenario.from_species()
    sp = load_species()
    assert (preset.swim_speed, preset.swim_cost) == (sp.swim_speed, sp.swim_cost)
    assert (preset.feeding_radius, preset.cost_of_living) == (sp.feeding_radius, sp.cost_of_living)
    assert preset == Scenario()          # the defaults are the preset's numbers (Tab 5.9)
    text, _ = species_text()
    text = text.replace("swim_speed = 0.029", "swim_speed = 0.018").replace(
        "swim_cost = 12.3", "swim_cost = 2.35")
    path = tmp_path / "mine.toml"
    path.write_text(text, encoding="utf-8")
    mine = Scenario.from_species(path, origins=["AP"], pelagic_days=10)
    assert (mine.swim_speed, mine.swim_cost, mine.pelagic_days) == (0.018, 2.35, 10.0)
    assert mine.origins == ("AP",)
