"""`featherstar env perturb` and `featherstar compare-environments` end to end (issue 19)."""

import json

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.environment.readers import ferret

runner = CliRunner()

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    if not HAVE_FERRET:
        pytest.skip("ferret-datasets not installed")
    folder = tmp_path_factory.mktemp("whatif_cli")
    env, what_if = folder / "ENV.nc", folder / "what_if.nc"
    res = runner.invoke(app, ["env", "build", "--source", "demo", "--resolution", "100000",
                              "--years", "2003-2004", "--out", str(env)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["env", "perturb", str(env), "--ice-edge", "+2deg",
                              "--chlorophyll", "x0.8", "--current-speed", "x1.2",
                              "--slope-current", "off", "--out", str(what_if)])
    assert res.exit_code == 0, res.output
    assert "habitable share" in res.output and "ice edge +2 deg" in res.output
    return folder, env, what_if


def test_perturb_writes_a_recorded_what_if(files):
    _, env, what_if = files
    with xr.open_dataset(env) as a, xr.open_dataset(what_if) as b:
        assert "chlorophyll x0.8" in b.attrs["perturbation"]
        assert json.loads(b.attrs["perturbation_json"])["slope_current"] is False
        assert b.attrs["perturbed_from"] == str(env)
        assert b.attrs["build_config"] == a.attrs["build_config"]   # perturbable again
        ocean = a["ocean"].values
        assert float(b["npp"].values[ocean].mean()) < float(a["npp"].values[ocean].mean())
        np.testing.assert_array_equal(b["tidal_speed"].values, a["tidal_speed"].values)


def test_compare_environments_writes_figure_and_tables(files):
    folder, env, what_if = files
    out = folder / "cmp"
    res = runner.invoke(app, ["compare-environments", str(env), str(what_if), "--out",
                              str(out), "--dpi", "60"])
    assert res.exit_code == 0, res.output
    data = json.loads((out / "comparison.json").read_text())
    assert len(data["scenarios"]) == 15
    assert data["lost_cells"] > 0
    assert data["sectors"][-1]["habitable_b"] < data["sectors"][-1]["habitable_a"]
    assert (out / "comparison.png").stat().st_size > 1000
    assert "| Weddell Sea |" in (out / "comparison.md").read_text()


def test_compare_an_environment_with_itself_fast(files):
    folder, env, _ = files
    out = folder / "self"
    res = runner.invoke(app, ["compare-environments", str(env), str(env), "--out", str(out),
                              "--no-scenarios", "--dpi", "60"])
    assert res.exit_code == 0, res.output
    data = json.loads((out / "comparison.json").read_text())
    assert data["gained_cells"] == data["lost_cells"] == 0 and data["scenarios"] is None
    diff = np.asarray(data["connectivity"]["difference"], dtype=float)
    assert np.all(diff[np.isfinite(diff)] == 0.0)


def test_a_what_if_of_a_what_if_keeps_both(files):
    folder, env, what_if = files
    twice = folder / "twice.nc"
    res = runner.invoke(app, ["env", "perturb", str(what_if), "--chlorophyll", "x0.5",
                              "--ice-edge", "-1deg", "--out", str(twice)])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(twice) as ds:
        p = json.loads(ds.attrs["perturbation_json"])
    assert p["chlorophyll_factor"] == pytest.approx(0.4) and p["ice_edge_shift"] == 1.0
    assert p["current_speed_factor"] == 1.2 and p["slope_current"] is False


@pytest.mark.parametrize("args, words", [
    (["--chlorophyll", "x-1"], "--chlorophyll"),
    (["--ice-edge", "+12deg"], "--ice-edge"),
    (["--slope-current", "sometimes"], "--slope-current"),
])
def test_perturb_refuses_bad_requests_in_one_line(files, args, words):
    folder, env, _ = files
    res = runner.invoke(app, ["env", "perturb", str(env), *args, "--out",
                              str(folder / "bad.nc")])
    assert res.exit_code != 0
    lines = [x for x in res.output.splitlines() if x.strip()]
    assert len(lines) == 1 and words in lines[0], res.output
    assert not (folder / "bad.nc").exists()


def test_perturb_refuses_an_old_file_and_its_own_input(files, tmp_path):
    folder, env, _ = files
    with xr.open_dataset(env) as ds:
        old = ds.load()
    del old.attrs["build_config"]
    old.to_netcdf(tmp_path / "old.nc")
    res = runner.invoke(app, ["env", "perturb", str(tmp_path / "old.nc"), "--chlorophyll",
                              "x0.5", "--out", str(tmp_path / "new.nc")])
    assert res.exit_code != 0 and "rebuild it" in res.output
    assert len(res.output.strip().splitlines()) == 1
    res = runner.invoke(app, ["env", "perturb", str(env), "--chlorophyll", "x0.5", "--out",
                              str(env)])
    assert res.exit_code != 0 and "also the input" in res.output
