"""Compare two environments (issue 19 item 4): habitat by sector, gained / lost, runs and
the change of the region connectivity matrix; the figure and the tables."""

import json

import numpy as np
import pytest

from featherstar.dispersal import Scenario, compare_environments
from featherstar.dispersal.outputs import NAMED_SECTORS
from featherstar.errors import InputError
from featherstar.report.environment_compare import write_comparison

from .conftest import CENTRE, set_energy, world
from .test_years import year_world

RUNS = [Scenario(name="pole", origins=[(-90.0, 0.0)], drift="grid", years=20,
                 pelagic_days=0)]


def _moving(env):
    env = env.copy()
    env["current_x"] = env["current_x"].copy(data=np.full(env["ocean"].shape, 0.05))
    return env


def test_an_environment_against_itself_changes_nothing(tmp_path):
    env = _moving(world())
    env.to_netcdf(tmp_path / "ENV.nc")
    c = compare_environments(env, env, paths=(tmp_path / "ENV.nc", tmp_path / "ENV.nc"),
                             scenarios=RUNS)
    assert not c.gained.any() and not c.lost.any()
    assert [r["sector"] for r in c.sectors] == [*NAMED_SECTORS, "all"]
    assert all(r["share_a"] == r["share_b"] and r["gained"] == r["lost"] == 0
               for r in c.sectors)
    diff = c.connectivity["difference"]
    assert np.isfinite(diff).any() and np.all(diff[np.isfinite(diff)] == 0.0)
    assert np.nanmax(c.connectivity["a"]) > 0.0          # there are links to compare
    run = c.scenarios[0]
    assert run["colonised_share_a"] == run["colonised_share_b"] > 0.0


def test_lost_cells_are_counted_by_sector_and_area():
    a = world()
    cols = np.arange(41)[None, :].repeat(41, axis=0)
    b = set_energy(a, np.where(cols <= CENTRE[1], 1000.0, 0.0))
    c = compare_environments(a, b, labels=("rich", "half"), connectivity=False,
                             scenarios=RUNS)
    total = c.sectors[-1]
    assert not c.gained.any()
    np.testing.assert_array_equal(c.lost, cols > CENTRE[1])
    assert total["lost"] == int((cols > CENTRE[1]).sum())
    assert total["habitable_a"] == 41 * 41 and total["habitable_b"] == 41 * 21
    area = a["cell_area"].values / 1e6
    assert total["area_b_km2"] == pytest.approx(area[cols <= CENTRE[1]].sum())
    assert sum(r["lost"] for r in c.sectors[:-1]) == total["lost"]  # sectors tile the grid
    run = c.scenarios[0]
    assert 0.0 < run["colonised_share_a"] and 0.0 < run["colonised_share_b"]
    assert c.connectivity is None
    # swapped: the same cells are gained
    back = compare_environments(b, a, connectivity=False)
    np.testing.assert_array_equal(back.gained, c.lost)


def test_best_year_against_the_leanest_year_of_one_file():
    env = year_world()
    c = compare_environments(env, env, productivity="max", productivity_b="leanest",
                             connectivity=False)
    cols = np.arange(41)[None, :].repeat(41, axis=0)
    np.testing.assert_array_equal(c.lost, cols > CENTRE[1])   # 2002 feeds the west only
    assert c.productivity == ("max", "leanest")


def test_environments_on_different_grids_are_refused():
    a = world()
    from featherstar.environment.synthetic import synthetic_environment

    b = synthetic_environment(resolution=50_000.0, half_width=512_500.0)
    with pytest.raises(InputError, match="another grid") as err:
        compare_environments(a, b, labels=("a.nc", "b.nc"), connectivity=False)
    assert "\n" not in str(err.value)


def test_the_figure_and_tables_are_written(tmp_path):
    a = _moving(world())
    cols = np.arange(41)[None, :].repeat(41, axis=0)
    b = set_energy(a, np.where(cols <= CENTRE[1], 1000.0, 0.0))
    c = compare_environments(a, b, labels=("A.nc", "B.nc"), scenarios=RUNS)
    written = write_comparison(c, a, tmp_path / "cmp", dpi=60)
    assert written["figure"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads(written["json"].read_text())
    assert data["lost_cells"] == int((cols > CENTRE[1]).sum()) and data["gained_cells"] == 0
    assert len(data["connectivity"]["difference"]) == len(NAMED_SECTORS)
    text = written["markdown"].read_text()
    for heading in ("Habitat by sector", "Scenarios", "Region connectivity, B.nc − A.nc"):
        assert heading in text
    assert "comparison.png" in text
    assert not list((tmp_path / "cmp").glob("*.tmp*"))
