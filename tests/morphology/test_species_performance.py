"""The species file's [performance] table: the feed into dispersal (issue 11 item 5)."""

import tomllib

import pytest

from featherstar.errors import InputError
from featherstar.morphology import (
    SwimPerformance,
    load_species,
    species_toml_with_performance,
    write_species_with_performance,
)
from featherstar.morphology.species import species_text


def test_preset_carries_tab_5_9_and_the_costs_of_living():
    sp = load_species()
    assert sp.swim_speed == 0.029 and sp.swim_cost == 12.3
    assert sp.performance.stroke == "thesis" and "5.9" in sp.performance.source
    assert sp.metabolic_cost == 2.7 and sp.reproductive_cost == 0.8


def test_written_performance_round_trips(tmp_path):
    perf = SwimPerformance(swim_speed=0.0176, swim_cost=2.5, stroke="speed-calibrated",
                           source="featherstar test", date="2026-12-16",
                           swim_speed_range=(0.015, 0.019), swim_cost_range=(1.0, 4.0))
    out = write_species_with_performance(None, perf, tmp_path / "mine.toml")
    sp = load_species(out)
    assert sp.performance == perf
    assert sp.swim_speed == 0.0176
    # everything else is the preset's
    ref = load_species()
    assert (sp.arm_length, sp.arms, sp.metabolic_cost) == (ref.arm_length, ref.arms,
                                                          ref.metabolic_cost)
    text = out.read_text()
    assert text.count("[performance]") == 1
    assert "# Species preset" in text  # comments kept


def _with(tmp_path, table: str, energetics_extra: str = ""):
    text, _ = species_text()
    text = species_toml_with_performance(text, SwimPerformance())
    head, _, _ = text.partition("[performance]")
    head = head.replace("[energetics]\n", "[energetics]\n" + energetics_extra)
    p = tmp_path / "s.toml"
    p.write_text(head + table)
    return p


@pytest.mark.parametrize("table, needle", [
    ("[performance]\nswim_speed = 29.0\nswim_cost = 12.3\n", "0.029, not 29"),
    ("[performance]\nswim_speed = -0.01\nswim_cost = 12.3\n", "outside"),
    ("[performance]\nswim_cost = 12.3\n", "missing key 'swim_speed'"),
    ("[performance]\nswim_speed = 0.03\nswim_cost = 12.3\nswim_sped = 1\n", "unknown key"),
    ("[performance]\nswim_speed = 0.03\nswim_cost = 12.3\nswim_speed_range = [0.04, 0.02]\n",
     "not a range"),
    ("[performance]\nswim_speed = 0.03\nswim_cost = 12.3\nstroke = 3\n", "must be a string"),
])
def test_bad_performance_tables_are_rejected(tmp_path, table, needle):
    with pytest.raises(InputError, match=needle):
        load_species(_with(tmp_path, table))


def test_both_tables_is_ambiguous(tmp_path):
    p = _with(tmp_path, "[performance]\nswim_speed = 0.03\nswim_cost = 12.3\n",
              "swim_speed = 0.02\n")
    with pytest.raises(InputError, match="both"):
        load_species(p)


def test_old_files_with_energetics_swim_speed_still_load(tmp_path):
    p = _with(tmp_path, "", "swim_speed = 0.02\nswim_cost = 5.0\n")
    sp = load_species(p)
    assert (sp.swim_speed, sp.swim_cost, sp.performance.stroke) == (0.02, 5.0, "unknown")
    assert "performance" not in tomllib.loads(p.read_text())
