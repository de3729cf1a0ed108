"""``featherstar scenarios`` (issue 4 items 5, 8) and ``disperse --checkpoint``: outputs, JSON,
resume, and one-line errors, on a tiny world."""

import json
import textwrap

import numpy as np
import pandas as pd
import pytest
import typer
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli import dispersal as cli_dispersal

from .conftest import world

runner = CliRunner()

CONFIG = """
[defaults]
years = 15
[[scenario]]
name = "pole"
origins = [[-90.0, 0.0]]
[[scenario]]
name = "off-drift"
origins = [[-88.0, 45.0]]
swim = false
[[sweep]]
name = "larvae"
[sweep.base]
origins = [[-88.0, -90.0]]
[sweep.vary]
pelagic_days = [10, 30]
"""


def _app():
    app = typer.Typer()
    cli_dispersal.register(app)
    return app


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    base = tmp_path_factory.mktemp("cli")
    env = base / "ENV.nc"
    world(current=(0.02, 0.01), tidal_speed=0.05).to_netcdf(env)
    config = base / "set.toml"
    config.write_text(textwrap.dedent(CONFIG), encoding="utf-8")
    return env, config


def _lines(text):
    return [line for line in (text or "").splitlines() if line.strip()]


def test_scenarios_serial_writes_everything_and_resumes(files, tmp_path):
    env, config = files
    out = tmp_path / "out"
    args = ["scenarios", str(config), "--env", str(env), "--out", str(out), "--serial"]
    res = runner.invoke(_app(), [*args, "--json"])
    assert res.exit_code == 0, res.output
    report = json.loads(res.stdout)
    names = [row["scenario"] for row in report["scenarios"]]
    assert names == ["pole", "off-drift", "larvae-pelagic_days=10", "larvae-pelagic_days=30"]
    for name in ("ensemble.nc", "comparison.csv", "comparison.md", "panel.png"):
        assert (out / name).is_file()
    assert sorted(p.stem for p in (out / "runs").glob("*.nc")) == sorted(names)
    with xr.open_dataset(out / "ensemble.nc") as ens:
        first = ens.arrival_time.values.copy()
        assert ens.arrival_time.dims == ("scenario", "y", "x") and ens.sizes["scenario"] == 4
    stamp = {p.name: p.stat().st_mtime_ns for p in (out / "runs").glob("*.nc")}
    res = runner.invoke(_app(), [*args, "--no-panel"])   # rerun: every run file is reused
    assert res.exit_code == 0, res.output
    assert "wrote" in res.stdout and "pole: colonised share" in res.stdout
    assert stamp == {p.name: p.stat().st_mtime_ns for p in (out / "runs").glob("*.nc")}
    with xr.open_dataset(out / "ensemble.nc") as ens:
        np.testing.assert_array_equal(ens.arrival_time.values, first)


def test_scenarios_on_a_local_cluster(files, tmp_path):
    env, config = files
    serial, dist = tmp_path / "serial", tmp_path / "dist"
    for out, extra in ((serial, ["--serial"]), (dist, ["--workers", "2"])):
        res = runner.invoke(_app(), ["scenarios", str(config), "--env", str(env), "--out",
                                     str(out), "--no-panel", "--no-progress", *extra])
        assert res.exit_code == 0, res.output
    assert pd.read_csv(serial / "comparison.csv").equals(pd.read_csv(dist / "comparison.csv"))
    with xr.open_dataset(serial / "ensemble.nc") as a, xr.open_dataset(dist / "ensemble.nc") as b:
        xr.testing.assert_identical(a.load(), b.load())


@pytest.mark.parametrize("text, needle", [
    ("[[scenario]]\nname = 'a'\norigins = ['XX']\n", "scenario[0].origins: unknown origin"),
    ("[[scenario]]\nname = 'a'\npelagic_days = -1\n", "scenario[0].pelagic_days"),
    ("[[scenario]]\nname = 'a'\nwings = 2\n", "unknown key 'wings'"),
])
def test_bad_config_fails_with_one_clear_line(files, tmp_path, text, needle):
    env, _ = files
    bad = tmp_path / "bad.toml"
    bad.write_text(text, encoding="utf-8")
    res = runner.invoke(_app(), ["scenarios", str(bad), "--env", str(env), "--out",
                                 str(tmp_path / "out"), "--serial"])
    assert res.exit_code == 2
    lines = _lines(res.stderr)
    assert len(lines) == 1 and lines[0].startswith("error:") and needle in lines[0]
    assert "bad.toml" in lines[0] and not (tmp_path / "out").exists()


def test_bad_environment_fails_with_one_clear_line(files, tmp_path):
    _, config = files
    bad = tmp_path / "BAD.nc"
    world().drop_vars("current_x").to_netcdf(bad)
    res = runner.invoke(_app(), ["scenarios", str(config), "--env", str(bad), "--out",
                                 str(tmp_path / "out"), "--serial"])
    assert res.exit_code == 2
    lines = _lines(res.stderr)
    assert len(lines) == 1 and "BAD.nc" in lines[0] and "current_x" in lines[0]
    res = runner.invoke(_app(), ["scenarios", str(config), "--env", str(bad), "--out",
                                 str(tmp_path / "out"), "--serial", "--scheduler", "tcp://x:1"])
    assert res.exit_code == 2 and "exclude" in res.stderr


def test_disperse_checkpoint_option(files, tmp_path):
    env, _ = files
    ckpt = tmp_path / "run.ckpt.npz"
    out = tmp_path / "RUN.nc"
    res = runner.invoke(_app(), ["disperse", "--env", str(env), "--origin", "-90,0", "--years",
                                 "5", "--out", str(out), "--checkpoint", str(ckpt),
                                 "--checkpoint-every", "1"])
    assert res.exit_code == 0, res.output
    assert out.is_file() and not ckpt.exists()


def test_registered_on_the_main_app():
    from featherstar.cli.main import app

    assert {"disperse", "scenarios"} <= {c.name for c in app.registered_commands}
