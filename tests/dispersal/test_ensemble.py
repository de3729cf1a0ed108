"""Scenario files, sweeps and ensembles (issue 4 items 4-6): the thesis's 15 scenarios, clear
errors at load, the distributed run equal to the serial one, and resume after a kill."""

import importlib
import json
import textwrap
import warnings

import numpy as np
import pandas as pd
import pyproj
import pytest
import xarray as xr

from featherstar.dispersal import (
    NAMED_ORIGINS,
    Scenario,
    comparison_table,
    load_scenarios,
    run_ensemble,
    simulate,
    summarise,
    thesis_scenarios_path,
)
from featherstar.errors import InputError
from featherstar.report.dispersal_maps import plot_scenario_panel

from .conftest import set_energy, world

ensemble_module = importlib.import_module("featherstar.dispersal.ensemble")

SMALL = [Scenario(origins=[(-90.0, 0.0)], name="pole-swim75", years=25),
         Scenario(origins=[(-87.0, -100.0)], name="ring-swim10", years=25, pelagic_days=10),
         Scenario(origins=[(-88.0, -90.0)], name="off-drift75", years=25, swim=False)]


@pytest.fixture(scope="module")
def env():
    """A drifting world whose cell under the off-drift75 origin is barren (it snaps)."""
    env = world(current=(0.02, 0.01), tidal_speed=0.05)
    x, y = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:3031", always_xy=True).transform(
        -90.0, -88.0)
    c = int(np.argmin(np.abs(env.x.values - x)))
    r = int(np.argmin(np.abs(env.y.values - y)))
    energy = env["seabed_energy"].values.copy()
    energy[r, c] = 0.0
    return set_energy(env, energy)


def _write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


# ---- scenario files ------------------------------------------------------------------------

def test_thesis_file_has_the_15_scenarios_of_tab_5_9_and_5_10():
    scenarios = load_scenarios(thesis_scenarios_path())
    assert len(scenarios) == 15 and len({s.name for s in scenarios}) == 15
    combos = {(s.origins, s.swim, s.pelagic_days) for s in scenarios}
    expected = {((o,), swim, days) for o in NAMED_ORIGINS
                for swim, days in ((True, 75.0), (True, 10.0), (False, 75.0))}
    assert combos == expected
    for s in scenarios:  # the preset of Tab 5.9
        assert (s.swim_speed, s.swim_cost, s.metabolic_cost, s.reproductive_cost,
                s.feeding_radius) == (0.029, 12.3, 2.7, 0.8, 0.142)
        assert s.tides == "zigzag" and s.currents and s.productivity == "max"
        assert s.time_scale == 16.0 and s.spawning_date == (12, 1)
    assert "thesis_scenarios.toml" in str(thesis_scenarios_path())


def test_sweeps_expand_to_the_cartesian_product(tmp_path):
    path = _write(tmp_path, """
        [defaults]
        years = 50
        [[scenario]]
        name = "one"
        origins = ["AP"]
        [[sweep]]
        name = "larvae"
        [sweep.base]
        origins = ["AS"]
        [sweep.vary]
        pelagic_days = [60, 75, 90]
        swim_speed_scale = [0.7, 1.0, 1.3]
        [[sweep]]
        name = "grid"
        [sweep.vary]
        origin_grid = { lat = [-72.0, -66.0], lon = [0.0, 90.0] }
    """)
    s = load_scenarios(path)
    assert len(s) == 1 + 9 + 4 and all(x.years == 50 for x in s)
    larvae = s[1:10]
    assert [x.pelagic_days for x in larvae] == [60.0] * 3 + [75.0] * 3 + [90.0] * 3
    np.testing.assert_allclose([x.swim_speed for x in larvae[:3]],
                               [0.029 * 0.7, 0.029, 0.029 * 1.3])
    assert larvae[0].name == "larvae-pelagic_days=60-swim_speed_scale=0.7"
    assert all(x.origins == ("AS",) for x in larvae)
    assert [x.origins for x in s[10:]] == [((-72.0, 0.0),), ((-72.0, 90.0),),
                                           ((-66.0, 0.0),), ((-66.0, 90.0),)]
    assert s[10].name == "grid-origin=-72,0"


@pytest.mark.parametrize("text, key, needle", [
    ("[[scenario]]\nname = 'a'\norigins = ['XX']\n", "scenario[0].origins", "unknown origin"),
    ("[[scenario]]\nname = 'a'\npelagic_days = -5\n", "scenario[0].pelagic_days", "≥ 0"),
    ("[[scenario]]\nname = 'a'\nswim_sped = 0.03\n", "scenario[0].swim_sped", "unknown key"),
    ("[defaults]\ncolour = 'red'\n[[scenario]]\nname = 'a'\n", "defaults.colour",
     "unknown key"),
    ("[scenarios]\nname = 'a'\n", "scenarios", "unknown key"),
    ("[[scenario]]\norigins = ['AS']\n", "scenario[0].name", "missing name"),
    ("[[scenario]]\nname = 'a'\n[[scenario]]\nname = 'a'\n", "name", "duplicate"),
    ("[[sweep]]\nname = 'w'\n[sweep.vary]\npelagic_days = [10, -1]\n",
     "sweep[0].pelagic_days", "≥ 0"),
    ("[[sweep]]\nname = 'w'\n[sweep.vary]\nspeed = [1]\n", "sweep[0].vary.speed",
     "unknown key"),
    ("[[sweep]]\nname = 'w'\n[sweep.vary]\npelagic_days = 10\n", "sweep[0].vary.pelagic_days",
     "non-empty list"),
    ("[[scenario]]\nname = 'a'\ntides = 'maybe'\n", "scenario[0].tides", "unknown tides"),
    ("[[scenario]\n", None, "invalid TOML"),
    ("title = 'empty'\n", "scenario", "no scenario"),
])
def test_bad_files_name_the_file_and_the_key(tmp_path, text, key, needle):
    path = _write(tmp_path, text, "bad.toml")
    with pytest.raises(InputError) as err:
        load_scenarios(path)
    msg = str(err.value)
    assert msg.startswith(str(path)) and needle in msg and "\n" not in msg
    if key is not None:
        assert f" {key}: " in msg


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_scenarios(tmp_path / "none.toml")


# ---- ensembles -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def serial(env, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run_ensemble(env, SMALL, out_dir=out, serial=True, progress=False), out


def test_serial_ensemble_equals_single_runs(env, serial):
    ens, out = serial
    assert ens.sizes["scenario"] == 3 and list(ens.scenario.values) == [s.name for s in SMALL]
    for k, s in enumerate(SMALL):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run = simulate(env, s)
        np.testing.assert_array_equal(ens.arrival_time.values[k], run.arrival_time.values)
        np.testing.assert_array_equal(ens.mechanism.values[k], run.mechanism.values)
        summary = summarise(run)
        for var in ("colonised_share", "years_to_50", "years_to_90", "years_to_all"):
            assert ens[var].values[k] == pytest.approx(summary[var], nan_ok=True)
        assert (out / "runs" / f"{s.name}.nc").is_file()
    for name in ("ensemble.nc", "comparison.csv", "comparison.md"):
        assert (out / name).is_file()
    with xr.open_dataset(out / "ensemble.nc") as disk:
        np.testing.assert_array_equal(disk.arrival_time.values, ens.arrival_time.values)
        assert disk.arrival_time.dims == ("scenario", "y", "x")
    table = pd.read_csv(out / "comparison.csv")
    assert list(table.scenario) == [s.name for s in SMALL]
    assert "years_to_all x16" in table.columns and "sector Ross Sea x16" in table.columns
    np.testing.assert_allclose(table["years_to_50 x16"], 16 * table["years_to_50"])
    md = (out / "comparison.md").read_text()
    assert md.count("\n| ") == 4 and "×16" in md and "pole-swim75" in md


def test_distributed_ensemble_equals_serial(env, serial, tmp_path):
    """LocalCluster with 2 worker processes: the very same numbers as the serial run."""
    ens, out = serial
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        dist = run_ensemble(env, SMALL, out_dir=tmp_path, workers=2, progress=False)
    xr.testing.assert_identical(dist, ens)
    assert any("snapped" in str(w.message) for w in caught)  # the workers' warnings, relayed
    assert pd.read_csv(tmp_path / "comparison.csv").equals(pd.read_csv(out / "comparison.csv"))


def test_killed_ensemble_resumes_with_identical_results(env, serial, tmp_path, monkeypatch):
    ens, _ = serial
    calls = []
    real = ensemble_module._simulate_task

    def task(env_, geom, scenario, *args):
        calls.append(scenario.name)
        if scenario.name == SMALL[2].name and len(calls) == 3:
            raise KeyboardInterrupt  # the ensemble is killed while running the last scenario
        return real(env_, geom, scenario, *args)

    monkeypatch.setattr(ensemble_module, "_simulate_task", task)
    with warnings.catch_warnings(), pytest.raises(KeyboardInterrupt):
        warnings.simplefilter("ignore")
        run_ensemble(env, SMALL, out_dir=tmp_path, serial=True, progress=False)
    assert sorted(p.name for p in (tmp_path / "runs").glob("*.nc")) == sorted(
        f"{s.name}.nc" for s in SMALL[:2])
    assert not (tmp_path / "ensemble.nc").exists()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resumed = run_ensemble(env, SMALL, out_dir=tmp_path, serial=True, progress=False)
    assert calls[3:] == [SMALL[2].name]          # only the missing scenario was run
    xr.testing.assert_identical(resumed, ens)
    with xr.open_dataset(tmp_path / "runs" / f"{SMALL[0].name}.nc") as run:
        assert len(run.attrs["run_key"]) == 64 and "summary" in run.attrs


def test_changed_or_corrupt_run_files_are_recomputed(env, serial, tmp_path, monkeypatch):
    ens, out = serial
    runs = tmp_path / "runs"
    runs.mkdir()
    for s in SMALL:
        (runs / f"{s.name}.nc").write_bytes((out / "runs" / f"{s.name}.nc").read_bytes())
    (runs / f"{SMALL[1].name}.nc").write_bytes(b"truncated")
    changed = [SMALL[0], SMALL[1], SMALL[2].replace(pelagic_days=60)]
    calls = []
    real = ensemble_module._simulate_task
    monkeypatch.setattr(ensemble_module, "_simulate_task",
                        lambda e, g, s, *a: calls.append(s.name) or real(e, g, s, *a))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        again = run_ensemble(env, changed, out_dir=tmp_path, serial=True, progress=False)
    assert calls == [SMALL[1].name, SMALL[2].name]
    np.testing.assert_array_equal(again.arrival_time.values[:2], ens.arrival_time.values[:2])
    assert json.loads(again.attrs["scenarios"])[2]["pelagic_days"] == 60.0


def test_ensemble_input_errors(env, tmp_path):
    with pytest.raises(InputError, match="duplicate"):
        run_ensemble(env, [SMALL[0], SMALL[0]], out_dir=tmp_path, serial=True, progress=False)
    with pytest.raises(InputError, match="seabed_energy_annual"):
        run_ensemble(env, [SMALL[0].replace(productivity="cycle")], out_dir=tmp_path,
                     serial=True, progress=False)
    with pytest.raises(InputError, match="not found"):
        run_ensemble(tmp_path / "none.nc", SMALL, out_dir=tmp_path, serial=True)


def test_comparison_table_and_panel(env, serial, tmp_path):
    ens, _ = serial
    table = comparison_table(ens)
    assert table.shape[0] == 3 and bool(table.swim.iloc[2]) is False
    path = plot_scenario_panel(ens, env, tmp_path / "panel.png", title="three")
    assert path.stat().st_size > 10_000
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runs = [simulate(env, s) for s in SMALL[:2]]
    assert plot_scenario_panel(runs, env, tmp_path / "two.png").is_file()


def test_in_memory_ensemble_writes_nothing_and_equals_the_files(env, serial, tmp_path,
                                                                  monkeypatch):
    ens, _ = serial
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mem = run_ensemble(env, SMALL, serial=True, progress=False)
    assert list(tmp_path.iterdir()) == []
    np.testing.assert_array_equal(mem.arrival_time.values, ens.arrival_time.values)
    np.testing.assert_array_equal(mem.colonised_share.values, ens.colonised_share.values)
    with pytest.raises(InputError, match="output folder"):
        run_ensemble(env, SMALL, serial=True, progress=False, checkpoint_every_years=5)


def test_a_folder_in_use_by_another_process_is_refused(env, tmp_path):
    """The library call locks its output folder too, not only the CLI."""
    import os
    import signal
    import subprocess
    import sys

    code = ("import sys, time\nfrom featherstar.io import output_lock\n"
            "with output_lock(sys.argv[1]):\n    print('locked', flush=True)\n    time.sleep(60)")
    with subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE,
                          text=True) as holder:
        try:
            assert holder.stdout.readline().strip() == "locked"
            with pytest.raises(InputError, match=f"pid {holder.pid}"):
                run_ensemble(env, SMALL[:1], out_dir=tmp_path, serial=True, progress=False)
        finally:
            os.kill(holder.pid, signal.SIGKILL)
    assert not (tmp_path / "runs").exists()
