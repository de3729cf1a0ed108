"""The years axis (issue 19 item 1-2): one named year, the leanest / richest year, the years
sweep of an ensemble, its per-year table and the share of years of each region link."""

import warnings

import numpy as np
import pytest
import xarray as xr

from featherstar.dispersal import Scenario, simulate, summarize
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
    assert summarize(best)["n_habitable"] == 41 * 41 > summarize(run)["n_habitable"]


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
