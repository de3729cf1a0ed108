"""Issue 17, item 5: an estimate before long work; --workers must be >= 1."""

import pytest
from typer.testing import CliRunner

from featherstar.cli import dispersal as cli_dispersal
from featherstar.cli.main import app
from featherstar.dispersal import Scenario
from featherstar.dispersal.ensemble import ensemble_estimate
from featherstar.environment.synthetic import synthetic_environment

SET = """
[defaults]
years = 4
[[sweep]]
name = "s"
[sweep.base]
origins = [[-90.0, 0.0]]
drift = "grid"
[sweep.vary]
pelagic_days = [10, 20, 30]
"""


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("est")
    synthetic_environment(resolution=100_000.0, half_width=500_000.0).to_netcdf(root / "e.nc")
    (root / "set.toml").write_text(SET, encoding="utf-8")
    return root


def _run(args):
    return CliRunner().invoke(app, [str(a) for a in args])


def test_the_estimate_is_printed_and_a_sweep_over_the_bound_needs_yes(files, tmp_path,
                                                                     monkeypatch):
    base = ["scenarios", files / "set.toml", "--env", files / "e.nc", "--serial",
            "--no-panel"]
    monkeypatch.setattr(cli_dispersal, "MAX_RUNS", 2)
    refused = _run([*base, "--out", tmp_path / "a"])
    assert refused.exit_code == 2, refused.output
    assert "scenarios: 3 runs on 100 cells" in refused.stderr
    line = refused.stderr.strip().splitlines()[-1]
    assert line.startswith("error: ") and "over the bound" in line and "--yes" in line
    assert not (tmp_path / "a" / "runs").exists()               # nothing ran
    done = _run([*base, "--out", tmp_path / "b", "--yes"])
    assert done.exit_code == 0, done.output
    assert (tmp_path / "b" / "ensemble.nc").is_file()


def test_the_estimate_grows_with_runs_cells_and_shrinks_with_workers():
    small = synthetic_environment(resolution=100_000.0, half_width=500_000.0)
    big = synthetic_environment(resolution=50_000.0, half_width=500_000.0)
    one = [Scenario(origins=[(-90.0, 0.0)], name="a", drift="grid")]
    many = [Scenario(origins=[(-90.0, 0.0)], name=f"a{i}", drift="grid") for i in range(10)]
    a, b = ensemble_estimate(small, one), ensemble_estimate(small, many)
    c, d = ensemble_estimate(big, many), ensemble_estimate(big, many, workers=4)
    assert b["runs"] == 10 and b["seconds"] > a["seconds"] and b["memory"] > a["memory"]
    assert c["seconds"] > b["seconds"] and d["seconds"] < c["seconds"]


@pytest.mark.parametrize("args", [
    ["mrv", "--workers", "0"], ["mrv", "--workers", "-1"],
    ["reference-stroke", "fit", "--workers", "0", "--no-write"],
    ["reference-stroke", "ensemble", "--workers", "-2"],
    ["scenarios", "X.toml", "--env", "e.nc", "--out", "o", "--workers", "0"],
    ["connectivity", "--env", "e.nc", "--out", "c.nc", "--workers", "0"],
], ids=["mrv-0", "mrv-neg", "fit", "ensemble", "scenarios", "connectivity"])
def test_workers_below_one_are_refused_in_one_line(args):
    result = _run(args)
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert lines[0].startswith("error: --workers: must be in [1, 1024]")
