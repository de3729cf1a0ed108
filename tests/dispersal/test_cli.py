"""``featherstar disperse`` (issue 4 item 8): a run, its JSON, and one-line errors."""

import json

import numpy as np
import pytest
import typer
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli import dispersal as cli_dispersal

from .conftest import world

runner = CliRunner()


def _app():
    app = typer.Typer()
    cli_dispersal.register(app)

    @app.command("noop")
    def noop():  # a second command keeps `disperse` a named sub-command
        pass

    return app


@pytest.fixture
def env_file(tmp_path):
    path = tmp_path / "ENV.nc"
    world(current=(0.02, 0.0), tidal_speed=0.05).to_netcdf(path)
    return path


def _stderr(res):
    return [line for line in (res.stderr or "").splitlines() if line.strip()]


def test_disperse_writes_run_and_json(env_file, tmp_path):
    out = tmp_path / "RUN.nc"
    res = runner.invoke(_app(), ["disperse", "--env", str(env_file), "--origin", "-90,0",
                                 "--years", "20", "--out", str(out), "--json", "--geotiff"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    for key in ("colonised_share", "years_to_50", "years_to_90", "years_to_all",
                "ring_closed_years", "sectors"):
        assert key in summary
    assert set(summary["sectors"]) == {"Weddell Sea", "Indian Ocean", "Western Pacific Ocean",
                                       "Ross Sea", "Bellingshausen-Amundsen Seas"}
    assert summary["scenario"]["swim_speed"] == 0.029 and summary["scenario"][
        "pelagic_days"] == 75.0
    with xr.open_dataset(out) as run:
        t = run["arrival_time"].values
        mech = run["mechanism"].values
        assert run["arrival_time"].dims == ("y", "x") and run.attrs["converged"] in (0, 1)
        assert mech.dtype == np.int8 and set(np.unique(mech)) <= {-1, 0, 1, 2}
        assert np.array_equal(np.isnan(t), mech == -1)
    assert (tmp_path / "RUN_arrival_time.tif").is_file()
    assert (tmp_path / "RUN_mechanism.tif").is_file()


def test_disperse_no_swim_and_seeding_warning(env_file, tmp_path):
    out = tmp_path / "RUN.nc"
    env = xr.load_dataset(env_file)
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean",
                 "seabed_energy_min"):
        values = env[name].values.copy()
        values[15:26, 15:26] = 0.0                 # no food within 125 km of the pole
        env[name] = env[name].copy(data=values)
    barren = tmp_path / "BARREN.nc"
    env.to_netcdf(barren)
    res = runner.invoke(_app(), ["disperse", "--env", str(barren), "--origin", "-90,0",
                                 "--no-swim", "--tides", "off", "--years", "3",
                                 "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "seeded as a source population" in res.stderr and "wrote" in res.stdout
    with xr.open_dataset(out) as run:
        assert not (run["mechanism"].values == 1).any()


@pytest.mark.parametrize("args, needle", [
    (["--origin", "XX"], "unknown origin"),
    (["--origin", "AS", "--pelagic-days", "-1"], "pelagic_days"),
    (["--origin", "AS", "--tides", "maybe"], "tides"),
    (["--origin", "AS", "--tides", "favourable"], "withdrawn"),
    (["--origin", "AS", "--snap-radius", "-5"], "snap_radius"),
    (["--origin", "AS", "--snap-radius", "1e9"], "snap_radius"),
    (["--origin", "AS"], "outside the model grid"),
    (["--origin", "AS", "--productivity", "cycle"], "seabed_energy_annual"),
])
def test_bad_configs_fail_with_one_clear_line(env_file, tmp_path, args, needle):
    out = tmp_path / "RUN.nc"
    res = runner.invoke(_app(), ["disperse", "--env", str(env_file), "--out", str(out), *args])
    assert res.exit_code == 2
    lines = _stderr(res)
    assert len(lines) == 1 and needle in lines[0] and lines[0].startswith("error:")
    assert not out.exists()


def test_env_missing_a_variable_fails_with_one_clear_line(tmp_path):
    bad = tmp_path / "BAD.nc"
    world().drop_vars("tidal_axis").to_netcdf(bad)
    res = runner.invoke(_app(), ["disperse", "--env", str(bad), "--origin", "AS",
                                 "--out", str(tmp_path / "RUN.nc")])
    assert res.exit_code == 2
    lines = _stderr(res)
    assert len(lines) == 1 and "BAD.nc" in lines[0] and "tidal_axis" in lines[0]
    res = runner.invoke(_app(), ["disperse", "--env", str(tmp_path / "none.nc"), "--origin",
                                 "AS", "--out", str(tmp_path / "RUN.nc")])
    assert res.exit_code == 2 and len(_stderr(res)) == 1 and "not found" in res.stderr


def test_registered_on_the_main_app():
    from featherstar.cli.main import app

    names = {c.name for c in app.registered_commands}
    assert "disperse" in names
