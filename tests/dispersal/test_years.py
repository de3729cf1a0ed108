"""The years axis (issue 19 item 1-2): one named year, the leanest / richest year, the years
sweep of an ensemble, its per-year table and the share of years of each region link."""

import json
import textwrap
import warnings

import numpy as np
import pytest
import xarray as xr

from featherstar.dispersal import Scenario, simulate, summarise
from featherstar.dispersal.environment import scenario_year, yearly_habitable_share
from featherstar.errors import InputError

from .conftest import CENTRE, world

YEARS = [2001, 2002, 2003]
RICH, BARREN = 1000.0, 0.0  # cal m-2 d-1: far above / below the 55 cal m-2 d-1 threshold


def year_world(masks=None):
    """A still 41 x 41 polar world with three annual maps: 2001 rich everywhere, 2002 rich
    only in the western half (columns <= the pole's), 2003 in the western three quarters."""
    env = world()
    ny, nx = env["ocean"].shape
    cols = np.arange(nx)[None, :].repeat(ny, axis=0)
    if masks is None:
        masks = [np.ones((ny, nx), bool), cols <= CENTRE[1], cols <= 30]
    annual = np.stack([np.where(m, RICH, BARREN) for m in masks])
    env = env.assign_coords(year=("year", np.asarray(YEARS[:len(masks)])))
    env["seabed_energy_annual"] = (("year", "y", "x"), annual, {"units": "cal m-2 d-1"})
    for stat in ("max", "mean", "min"):
        env[f"seabed_energy_{stat}"] = env[f"seabed_energy_{stat}"].copy(
            data=getattr(annual, stat)(axis=0))
    env["seabed_energy"] = env["seabed_energy_max"].copy()
    return env


def _run(env, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the pole origin is habitable in every year
        return simulate(env, Scenario(**{"origins": [(-90.0, 0.0)], "drift": "grid",
                                         "years": 60, "pelagic_days": 0, **kw}))


def test_a_named_year_colonises_only_where_that_year_feeds():
    env = year_world()
    west = np.arange(41)[None, :].repeat(41, axis=0) <= CENTRE[1]
    run = _run(env, env_year=2002)
    assert run.attrs["environment_year"] == 2002
    np.testing.assert_array_equal(run["habitable"].values, west)
    reached = np.isfinite(run["arrival_time"].values)
    assert reached.sum() > 1 and not reached[~west].any()
    best = _run(env)                       # the best-year map: every cell feeds
    assert "environment_year" not in best.attrs
    assert np.isfinite(best["arrival_time"].values[~west]).any()
    assert summarise(best)["n_habitable"] == 41 * 41 > summarise(run)["n_habitable"]


def test_leanest_and_richest_years_are_ranked_by_the_habitable_share():
    env = year_world()
    s = Scenario()
    years, share = yearly_habitable_share(env, feeding_area=s.feeding_area,
                                          cost_of_living=s.cost_of_living)
    np.testing.assert_array_equal(years, YEARS)
    np.testing.assert_allclose(share, [1.0, 21 / 41, 31 / 41])
    kw = dict(feeding_area=s.feeding_area, cost_of_living=s.cost_of_living)
    assert scenario_year(env, "leanest", **kw) == 2002
    assert scenario_year(env, "richest", **kw) == 2001
    assert scenario_year(env, "max", **kw) is None
    lean = _run(env, productivity="leanest")
    assert lean.attrs["environment_year"] == 2002
    np.testing.assert_array_equal(lean["arrival_time"].values,
                                  _run(env, env_year=2002)["arrival_time"].values)
    assert _run(env, productivity="richest").attrs["environment_year"] == 2001


def test_year_errors_are_one_line_and_name_the_years():
    env = year_world()
    with pytest.raises(InputError, match=r"env_year 1999 is not a year .*2001-2003"):
        _run(env, env_year=1999)
    with pytest.raises(InputError, match="conflicts with productivity 'cycle'"):
        Scenario(env_year=2002, productivity="cycle")
    with pytest.raises(InputError, match="years sweep"):
        _run(env, env_year="each")
    with pytest.raises(InputError, match="env_year"):
        Scenario(env_year=2002.5)
    bare = world()                         # no annual maps
    with pytest.raises(InputError, match="annual seabed-energy"):
        _run(bare, env_year=2002)
    with pytest.raises(InputError, match="annual seabed-energy"):
        _run(bare, productivity="leanest")
    assert Scenario(env_year="2014").env_year == 2014
    assert Scenario(env_year="EACH").env_year == "each"
    assert Scenario().to_dict()["env_year"] is None


def test_year_of_an_xarray_environment_round_trips(tmp_path):
    env = year_world()
    env.to_netcdf(tmp_path / "env.nc")
    back = xr.load_dataset(tmp_path / "env.nc")
    np.testing.assert_array_equal(_run(back, env_year=2003)["habitable"].values,
                                  _run(env, env_year=2003)["habitable"].values)


# ---- item 2: the years sweep of an ensemble ------------------------------------------------
def test_env_year_each_loads_as_a_placeholder_and_expands_to_one_run_per_year(tmp_path):
    from featherstar.dispersal import load_scenarios
    from featherstar.dispersal.scenario_files import expand_env_years

    path = tmp_path / "s.toml"
    path.write_text(textwrap.dedent('''
        [defaults]
        years = 40
        [[scenario]]
        name = "pole"
        env_year = "each"
        [[scenario]]
        name = "best"
        [[sweep]]
        name = "sw"
        [sweep.vary]
        env_year = "each"
        pelagic_days = [0, 10]
        [[sweep]]
        name = "two"
        [sweep.vary]
        env_year = [2001, 2003]
        '''))
    loaded = load_scenarios(path)
    assert [s.name for s in loaded] == ["pole", "best", "sw-pelagic_days=0",
                                        "sw-pelagic_days=10", "two-env_year=2001",
                                        "two-env_year=2003"]
    assert [s.env_year for s in loaded] == ["each", None, "each", "each", 2001, 2003]
    runs = expand_env_years(loaded, YEARS)
    assert len(runs) == 3 + 1 + 3 + 3 + 2
    assert [s.name for s in runs[:4]] == ["pole-env_year=2001", "pole-env_year=2002",
                                          "pole-env_year=2003", "best"]
    assert [s.env_year for s in runs[:3]] == YEARS
    assert all(s.years == 40 for s in runs)


def test_years_sweep_ensemble_writes_the_per_year_table(tmp_path):
    import pandas as pd

    from featherstar.dispersal import run_ensemble

    env = year_world()
    env["habitable_share_south_of_60"] = ("year", np.array([1.0, 0.5, 0.75]))
    pole = Scenario(origins=[(-90.0, 0.0)], drift="grid", years=60, pelagic_days=0,
                    name="pole")
    ens = run_ensemble(env, [pole.replace(env_year="each"), pole.replace(name="pole-best")],
                       out_dir=tmp_path, serial=True, progress=False)
    assert list(ens["scenario"].values) == ["pole-env_year=2001", "pole-env_year=2002",
                                            "pole-env_year=2003", "pole-best"]
    assert list(ens["env_year"].values) == [2001, 2002, 2003, -1]
    table = pd.read_csv(tmp_path / "years.csv")
    assert list(table["env_year"]) == YEARS
    np.testing.assert_allclose(table["habitable_share_south_of_60"], [1.0, 0.5, 0.75])
    for row in table.itertuples():
        run = _run(env, env_year=int(row.env_year))
        summary = summarise(run)
        assert row.colonised_share == pytest.approx(summary["colonised_share"])
        reached = [k for k, v in summary["sectors"].items() if v is not None]
        assert row.sectors_reached == len(reached)
        assert row.ring_closed == (summary["ring_closed_years"] is not None)
    # 2002 feeds only the western half: the eastern sectors are never reached
    lean = table.set_index("env_year").loc[2002]
    assert "Indian Ocean" not in lean["sectors"] and "Western Pacific" not in lean["sectors"]
    assert lean["sectors_reached"] < table.set_index("env_year").loc[2001, "sectors_reached"]
    assert "| pole-env_year=2002 | 2002 | 0.500 |" in (tmp_path / "years.md").read_text()
    doc = json.loads((tmp_path / "years.json").read_text())
    assert [r["env_year"] for r in doc["runs"]] == YEARS


def test_a_years_sweep_needs_the_annual_maps():
    from featherstar.dispersal import run_ensemble

    with pytest.raises(InputError, match="annual seabed-energy"):
        run_ensemble(world(), [Scenario(name="a", env_year="each", drift="grid")],
                     serial=True, progress=False)
    with pytest.raises(InputError, match="not a year .*2001-2003"):
        run_ensemble(year_world(), [Scenario(name="a", env_year=1990, drift="grid")],
                     serial=True, progress=False)


def test_link_share_of_years_is_exact():
    from featherstar.dispersal.lagrangian.regions import link_share_of_years

    nan = np.nan
    m = np.array([[[1.0, 0.2], [0.0, 1.0]],
                  [[1.0, 0.0], [0.0, nan]],
                  [[0.5, 0.1], [0.3, 1.0]],
                  [[nan, nan], [0.0, 1.0]]])
    np.testing.assert_array_equal(link_share_of_years(m), [[0.75, 0.5], [0.25, 0.75]])
    np.testing.assert_array_equal(link_share_of_years(m, threshold=0.15),
                                  [[0.75, 0.25], [0.25, 0.75]])
    with pytest.raises(InputError, match="expected"):
        link_share_of_years(np.zeros((2, 2, 3)))


def test_yearly_region_matrices_use_each_years_habitat():
    """An eastward current carries larvae from the western into the eastern half: the link
    exists in the years the eastern half feeds and not in the year it does not."""
    from featherstar.dispersal.lagrangian import lagrangian_connectivity
    from featherstar.dispersal.lagrangian.regions import (
        link_share_of_years,
        region_matrix,
        yearly_region_matrices,
    )

    env = world(current=(0.1, 0.0))
    cols = np.arange(41)[None, :].repeat(41, axis=0)
    west, east = cols <= 20, cols > 20
    everywhere = np.ones((41, 41), bool)
    fp = lagrangian_connectivity(env, everywhere, pelagic_days=20, tides=False,
                                 env_fingerprint="")
    habitat = np.stack([everywhere, west, everywhere])
    share, first = yearly_region_matrices(fp, habitat, np.stack([west, east]))
    assert share[0, 0, 1] > 0 and share[1, 0, 1] == 0 and share[2, 0, 1] > 0
    assert np.isnan(share[1, 1]).all()      # no eastern habitat in year 2: no source there
    np.testing.assert_array_equal(link_share_of_years(share)[0], [1.0, 2 / 3])
    # restricting the footprints equals tracking on the smaller habitat
    small = lagrangian_connectivity(env, west, pelagic_days=20, tides=False,
                                    env_fingerprint="")
    np.testing.assert_array_equal(region_matrix(small, np.stack([west, east]))[0], share[1])
    a, b = fp.restricted(west), small
    np.testing.assert_array_equal(a.sources, b.sources)
    np.testing.assert_array_equal(a.indptr, b.indptr)
    np.testing.assert_array_equal(a.targets, b.targets)
    np.testing.assert_array_equal(a.days, b.days)


# ---- the command line -----------------------------------------------------------------------
def _app():
    import typer

    from featherstar.cli import dispersal as cli_dispersal

    app = typer.Typer()
    cli_dispersal.register(app)
    app.command("noop")(lambda: None)
    return app


def test_cli_disperse_env_year_and_connectivity_env_years(tmp_path):
    from typer.testing import CliRunner

    runner = CliRunner()
    env = year_world()
    env["current_x"] = env["current_x"].copy(data=np.full((41, 41), 0.05))
    env.to_netcdf(tmp_path / "ENV.nc")
    res = runner.invoke(_app(), ["disperse", "--env", str(tmp_path / "ENV.nc"), "--origin",
                                 "-90,0", "--years", "20", "--pelagic-days", "0",
                                 "--env-year", "2002", "--out", str(tmp_path / "r.nc"),
                                 "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["n_habitable"] == 41 * 21
    res = runner.invoke(_app(), ["disperse", "--env", str(tmp_path / "ENV.nc"), "--origin",
                                 "-90,0", "--env-year", "1999", "--out",
                                 str(tmp_path / "r2.nc")])
    assert res.exit_code != 0 and "2001-2003" in res.output
    res = runner.invoke(_app(), ["connectivity", "--env", str(tmp_path / "ENV.nc"),
                                 "--pelagic-days", "10", "--env-years", "each", "--out",
                                 str(tmp_path / "CONN.nc"), "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["years"] == YEARS
    share = np.array(doc["link_share_of_years"], dtype=float)
    assert share.shape == (5, 5) and ((share >= 0) & (share <= 1)).all()
    # Indian Ocean (east of the pole) is habitable only in 2001 and 2003 of three years
    k = doc["regions"].index("Indian Ocean")
    assert share[k, k] == pytest.approx(2 / 3)
    with xr.open_dataset(tmp_path / "CONN.nc") as conn:
        assert conn["region_connected_share_by_year"].shape == (3, 5, 5)
