"""The dispersal habitat against occurrence records: known answers on built worlds (issue 16.4)."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.env import app
from featherstar.dispersal.habitat_check import (
    STATUS,
    check_occurrences,
    habitat_of,
    summary_lines,
)
from featherstar.dispersal.outputs import NAMED_SECTORS
from featherstar.dispersal.scenario import Scenario
from featherstar.environment.contract import write_environment
from featherstar.environment.occurrences import OccurrenceRecords
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError

from .conftest import set_energy, world

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "obis_promachocrinus_example.csv"
LAND_ROWS = slice(0, 4)      # rows 0-3 are land
DEEP_ROWS = slice(30, None)  # rows 30-40 are 3000 m deep, the rest is 500 m shelf
BLOCK = (slice(10, 15), slice(10, 15))  # the 5 x 5 habitable block
runner = CliRunner()


def block_world(energy=None):
    """41 x 41 pole world: land on top, a deep band at the bottom, a 5 x 5 habitable block."""
    env = world()
    if energy is None:
        energy = np.full((41, 41), 10.0)   # below the threshold of 55.25 cal m-2 d-1
        energy[BLOCK] = 200.0
    env = set_energy(env, energy)
    ocean = np.ones((41, 41), bool)
    ocean[LAND_ROWS] = False
    depth = np.full((41, 41), 500.0)
    depth[DEEP_ROWS] = 3000.0
    depth[~ocean] = np.nan
    env["ocean"] = env["ocean"].copy(data=ocean)
    env["depth"] = env["depth"].copy(data=depth)
    return env


def at(env, cells, **kw):
    """Records at the centres of the (row, col) *cells*."""
    lat = [float(env["lat"].values[r, c]) for r, c in cells]
    lon = [float(env["lon"].values[r, c]) for r, c in cells]
    return OccurrenceRecords.from_points(lat, lon, ids=[f"r{r}c{c}" for r, c in cells], **kw)


def n_ocean():
    return 41 * 41 - 4 * 41


def n_shelf():
    return n_ocean() - 11 * 41


IN_BLOCK = [(10, 10), (11, 13), (12, 12), (14, 11), (13, 14)]


def test_records_all_in_habitable_cells():
    env = block_world()
    res = check_occurrences(env, at(env, IN_BLOCK))
    s = res.summary["all"]
    assert s["n_records"] == 5 and s["n_cells"] == 5
    assert s["share_habitable"] == 1.0 and s["share_within_1"] == 1.0
    assert s["chance_habitable_ocean"] == pytest.approx(25 / n_ocean())
    assert s["chance_habitable_shelf"] == pytest.approx(25 / n_shelf())
    assert s["chance_within_1_ocean"] == pytest.approx(49 / n_ocean())    # 7 x 7 cells
    assert s["chance_within_3_ocean"] == pytest.approx(121 / n_ocean())   # 11 x 11 cells
    # presences score 200; the 25 block cells tie (half), every other ocean cell is lower
    n = n_ocean()
    assert s["auc_ocean"]["auc"] == pytest.approx((n - 25) / n + 0.5 * 25 / n)
    assert s["auc_ocean"]["n_background"] == n
    assert s["auc_shelf"]["n_background"] == n_shelf()
    assert (res.status == STATUS.index("habitable")).all()


def test_auc_is_one_but_for_the_record_cells_when_energy_is_highest_there():
    energy = np.full((41, 41), 10.0)
    energy[BLOCK] = 200.0
    for r, c in IN_BLOCK:
        energy[r, c] = 300.0
    env = block_world(energy)
    auc = check_occurrences(env, at(env, IN_BLOCK)).summary["all"]["auc_ocean"]["auc"]
    # only the 5 record cells themselves tie with the records
    assert auc == pytest.approx(1.0 - 0.5 * 5 / n_ocean())


def test_auc_matches_the_pairwise_definition_on_random_scores():
    rng = np.random.default_rng(3)
    energy = rng.uniform(0.0, 120.0, (41, 41)).round(0)   # rounding makes ties
    env = block_world(energy)
    cells = [(int(r), int(c)) for r, c in zip(rng.integers(4, 41, 30), rng.integers(0, 41, 30),
                                              strict=True)]
    s = check_occurrences(env, at(env, cells)).summary["all"]
    ocean = np.asarray(env["ocean"].values)
    pres = np.array([energy[r, c] for r, c in cells])[:, None]
    for key, bg in (("auc_ocean", energy[ocean]),
                    ("auc_shelf", energy[ocean & (np.asarray(env["depth"].values) < 1000)])):
        expected = ((pres > bg[None]).sum() + 0.5 * (pres == bg[None]).sum()) / (
            pres.size * bg.size)
        assert s[key]["auc"] == pytest.approx(expected)


def test_within_one_and_three_cells_diagonals_included():
    env = block_world()
    cells = [(9, 12), (9, 9), (7, 12), (5, 12)]   # 1 above, 1 diagonal, 3 above, 5 above
    res = check_occurrences(env, at(env, cells))
    s = res.summary["all"]
    assert s["share_habitable"] == 0.0
    assert s["share_within_1"] == pytest.approx(2 / 4)
    assert s["share_within_3"] == pytest.approx(3 / 4)
    assert (res.status == STATUS.index("not habitable")).all()


def test_records_not_used_are_counted_and_named():
    env = block_world()
    good = at(env, IN_BLOCK[:2])
    lat = [*good.lat, float(env["lat"].values[1, 20]), -75.0, -50.0, np.nan]
    lon = [*good.lon, float(env["lon"].values[1, 20]), 0.0, 0.0, 5.0]
    ids = ["a", "b", "land", "far", "north", "nowhere"]
    res = check_occurrences(env, OccurrenceRecords.from_points(lat, lon, ids=ids))
    rec = res.summary["records"]
    assert rec["n_rows"] == 6 and rec["n_used"] == 2
    nu = rec["not_used"]
    assert nu["on land"] == {"count": 1, "first": ["land"]}
    assert nu["off the grid"] == {"count": 1, "first": ["far"]}
    assert nu["north of 60S"] == {"count": 1, "first": ["north"]}
    assert nu["missing position"] == {"count": 1, "first": ["nowhere"]}
    assert [STATUS[k] for k in res.status] == ["habitable", "habitable", "on land",
                                               "off the grid", "north of 60S",
                                               "no usable position"]
    text = "\n".join(summary_lines(res.summary))
    assert "on land: 1 (first: land)" in text and "north of 60S: 1 (first: north)" in text


def test_no_usable_record_is_an_error_that_says_why():
    env = block_world()
    with pytest.raises(InputError, match="1 north of 60S; 1 on land"):
        check_occurrences(env, OccurrenceRecords.from_points(
            [-50.0, float(env["lat"].values[0, 0])], [0.0, float(env["lon"].values[0, 0])]))


def test_absences_as_a_background():
    env = block_world()
    outside = [(20, 5), (25, 30), (35, 12)]   # not habitable (score 10)
    res = check_occurrences(env, at(env, IN_BLOCK), absences=at(env, outside))
    assert res.summary["all"]["auc_absences"]["auc"] == 1.0
    assert res.summary["absences"]["n_used"] == 3
    same = check_occurrences(env, at(env, IN_BLOCK), absences=at(env, IN_BLOCK))
    assert same.summary["all"]["auc_absences"]["auc"] == 0.5


def test_sectors_split_the_records_and_the_cells_by_longitude():
    env = block_world()
    rng = np.random.default_rng(7)
    cells = [(int(r), int(c)) for r, c in zip(rng.integers(4, 41, 60), rng.integers(0, 41, 60),
                                              strict=True) if (r, c) != (20, 20)]
    res = check_occurrences(env, at(env, cells))
    sectors = res.summary["sectors"]
    assert list(sectors) == list(NAMED_SECTORS)
    assert sum(s["n_records"] for s in sectors.values()) == res.summary["all"]["n_records"]
    lon = np.asarray(env["lon"].values)
    ocean = np.asarray(env["ocean"].values)
    hab, _ = habitat_of(env)
    for name, (west, east) in NAMED_SECTORS.items():
        in_sector = ((lon - west) % 360.0) < ((east - west) % 360.0)
        cells_in = ocean & in_sector
        assert sectors[name]["chance_habitable_ocean"] == pytest.approx(
            hab[cells_in].mean() if cells_in.any() else None)


def test_habitat_follows_the_productivity_mode():
    env = block_world()
    mean = np.full((41, 41), 10.0)
    mean[30:35, 30:35] = 200.0
    env["seabed_energy_mean"] = env["seabed_energy_mean"].copy(data=mean)
    best, _ = habitat_of(env)
    average, energy = habitat_of(env, Scenario(productivity="mean"))
    assert best[12, 12] and not best[32, 32]
    assert average[32, 32] and not average[12, 12]
    assert energy[32, 32] == 200.0


# ---------------------------------------------------------------------------------------------
# The command
# ---------------------------------------------------------------------------------------------
def obis_like(path, env, cells, extra_rows=()):
    """An OBIS-like CSV (the fixture's header) with records at *cells* of *env*."""
    header = FIXTURE.read_text().splitlines()[0].split(",")
    lines = [",".join(header)]
    rows = [{"occurrenceID": f"occ{k}", "decimalLatitude": env["lat"].values[r, c],
             "decimalLongitude": env["lon"].values[r, c],
             "scientificName": "Promachocrinus kerguelensis"}
            for k, (r, c) in enumerate(cells)] + list(extra_rows)
    for row in rows:
        lines.append(",".join(str(row.get(h, "")) for h in header))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_command_writes_json_and_map_and_prints_the_same_json(tmp_path):
    env = block_world()
    env_file = write_environment(env, tmp_path / "ENV.nc")
    occ = obis_like(tmp_path / "occ.csv", env, IN_BLOCK,
                    [{"occurrenceID": "bad", "decimalLatitude": "n/a", "decimalLongitude": 3}])
    out = tmp_path / "check"
    result = runner.invoke(app, ["check-occurrences", str(env_file), "--records", str(occ),
                                 "--out", str(out), "--json", "--dpi", "60"])
    assert result.exit_code == 0, result.output
    printed = json.loads(result.output)
    written = json.loads((out / "occurrences.json").read_text())
    assert printed == written
    assert written["all"]["share_habitable"] == 1.0
    assert written["records"]["not_used"]["non-numeric position"]["count"] == 1
    assert "bad" in written["records"]["not_used"]["non-numeric position"]["first"][0]
    png = (out / "occurrences.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


def test_command_on_the_committed_obis_fixture(tmp_path):
    """The real-format fixture on a wide world where every cell is habitable."""
    env = synthetic_environment(resolution=200_000.0, half_width=3_400_000.0)
    env_file = write_environment(env, tmp_path / "ENV.nc")
    result = runner.invoke(app, ["check-occurrences", str(env_file), "--records",
                                 str(FIXTURE)])
    assert result.exit_code == 0, result.output
    assert "records: 12 rows, 10 used" in result.output
    assert "north of 60S: 2 (first: example:occ:011, example:occ:012)" in result.output
    assert "in habitable cells: 100.0 %" in result.output


def test_command_names_the_file_and_column_of_a_table_without_coordinates(tmp_path):
    env_file = write_environment(block_world(), tmp_path / "ENV.nc")
    occ = tmp_path / "occ.csv"
    occ.write_text("id,where\n1,somewhere\n")
    result = runner.invoke(app, ["check-occurrences", str(env_file), "--records", str(occ)])
    assert result.exit_code != 0
    assert "occ.csv" in result.output and "decimalLatitude" in result.output
