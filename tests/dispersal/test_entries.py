"""The library entries of the dispersal chains (issue 18 item 3): :func:`disperse`,
:func:`connectivity`, and :func:`run_ensemble` as plan, executor and writer."""

import numpy as np
import pytest
import xarray as xr

import featherstar as fs
from featherstar.dispersal import (
    ConnectivityResult,
    DisperseResult,
    Scenario,
    connectivity,
    disperse,
    run_ensemble,
    simulate,
    summarise,
)
from featherstar.dispersal.ensemble import execute_plan, plan_ensemble, write_plan
from featherstar.errors import InputError
from featherstar.io import write_text_atomic

from .conftest import world

GRID = dict(origins=((-90.0, 0.0),), years=5, drift="grid")


@pytest.fixture
def env_file(tmp_path):
    path = tmp_path / "ENV.nc"
    world(current=(0.02, 0.0), tidal_speed=0.05).to_netcdf(path)
    return path


def test_disperse_in_memory_is_simulate_and_summarise():
    env = world(current=(0.02, 0.0))
    s = Scenario(**GRID)
    result = disperse(env, s)
    assert isinstance(result, DisperseResult) and result.written == []
    np.testing.assert_array_equal(result.run["arrival_time"].values,
                                  simulate(env, s)["arrival_time"].values)
    assert result.summary == summarise(result.run)
    assert fs.disperse is disperse


def _draw(run, env, path):
    return write_text_atomic(path, f"{int(run['habitable'].sum())} cells")


def test_disperse_writes_every_output_and_removes_the_checkpoint(env_file, tmp_path):
    out, fig, ckpt = tmp_path / "RUN.nc", tmp_path / "map.png", tmp_path / "run.ckpt.npz"
    result = disperse(env_file, Scenario(**GRID), out=out, geotiff=True, figures={fig: _draw},
                      checkpoint=ckpt, checkpoint_every_years=1.0)
    assert result.written == [out, tmp_path / "RUN_arrival_time.tif",
                              tmp_path / "RUN_mechanism.tif", fig]
    assert all(p.is_file() for p in result.written) and not ckpt.exists()
    assert fig.read_text() == f"{int(result.run['habitable'].sum())} cells"
    with xr.open_dataset(out) as run:
        np.testing.assert_array_equal(run["arrival_time"].values,
                                      result.run["arrival_time"].values)


def test_a_failing_output_replaces_nothing_and_keeps_the_checkpoint(env_file, tmp_path):
    out, ckpt = tmp_path / "RUN.nc", tmp_path / "run.ckpt.npz"

    def broken(run, env, path):
        raise RuntimeError("no figure")

    with pytest.raises(RuntimeError, match="no figure"):
        disperse(env_file, Scenario(**GRID), out=out, figures={tmp_path / "m.png": broken},
                 checkpoint=ckpt, checkpoint_every_years=1.0)
    assert not out.exists() and ckpt.is_file()


def test_disperse_names_its_parameters_by_the_labels_given(env_file):
    with pytest.raises(InputError, match="out") as plain:
        disperse(env_file, Scenario(**GRID), out=env_file)
    assert "--out" not in str(plain.value)
    with pytest.raises(InputError, match="--out") as cli:
        disperse(env_file, Scenario(**GRID), out=env_file,
                 labels={"out": "--out", "env": "--env"})
    assert "--env" in str(cli.value)
    with pytest.raises(InputError, match="footprints"):
        disperse(env_file, Scenario(**{**GRID, "drift": "lagrangian"}), footprints="maybe")


def test_footprints_from_the_cache_or_built_in_memory(env_file, tmp_path):
    s = Scenario(**{**GRID, "drift": "lagrangian", "pelagic_days": 5.0, "tides": "off"})
    built = disperse(env_file, s, footprints="build", cache_dir=tmp_path / "none")
    assert not (tmp_path / "none").exists()
    cached = disperse(env_file, s, cache_dir=tmp_path / "cache")
    assert any((tmp_path / "cache").rglob("*"))
    np.testing.assert_array_equal(built.run["arrival_time"].values,
                                  cached.run["arrival_time"].values)


def test_connectivity_entry(env_file, tmp_path):
    out = tmp_path / "CONN.nc"
    result = connectivity(env_file, pelagic_days=5.0, particles=1, tides="off", out=out,
                          cache_dir=tmp_path / "cache")
    assert isinstance(result, ConnectivityResult) and fs.connectivity is connectivity
    assert result.written == [out, out.with_suffix(".png"), out.with_suffix(".json")]
    assert len(result.regions) == len(result.region_cells) == 5
    assert sum(result.region_cells) == result.footprints.sources.size
    assert result.years is None and "region_link_share_of_years" not in result.dataset
    memory = connectivity(xr.open_dataset(env_file).load(), pelagic_days=5.0, particles=1,
                          tides="off")
    assert memory.written == []
    xr.testing.assert_equal(memory.dataset.region_connected_share,
                            result.dataset.region_connected_share)
    with pytest.raises(InputError, match="--env-years"):
        connectivity(env_file, env_years="some", labels={"env_years": "--env-years"})


def test_run_ensemble_is_plan_execute_write(tmp_path):
    env = world(current=(0.02, 0.0))
    scen = [Scenario(**GRID, name="a"), Scenario(**{**GRID, "pelagic_days": 10.0}, name="b")]
    plan = plan_ensemble(env, scen, out_dir=tmp_path)
    assert plan.todo == [0, 1] and len(set(plan.keys)) == 2
    with pytest.raises(InputError, match="not computed"):
        write_plan(plan)
    assert isinstance(execute_plan(plan, progress=False), list)
    assert plan.todo == [] and all(p.is_file() for p in plan.paths)
    ensemble = write_plan(plan)
    assert (tmp_path / "ensemble.nc").is_file()
    assert plan_ensemble(env, scen, out_dir=tmp_path).todo == []  # resumed from runs/
    again = run_ensemble(env, scen, out_dir=tmp_path, serial=True, progress=False)
    xr.testing.assert_identical(again["arrival_time"], ensemble["arrival_time"])


def test_connectivity_checks_workers_before_starting_a_cluster(env_file):
    with pytest.raises(InputError, match="workers"):
        connectivity(env_file, pelagic_days=5.0, particles=1, workers=0)
