"""Simulation on analytic worlds (issue 4 acceptance): front speed, drift strip, upstream
barrier, mirror symmetry, snapping, maturity delay, productivity modes."""

import json
import warnings

import numpy as np
import pyproj
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.dispersal import Scenario, drift_reachable, simulate
from featherstar.dispersal.reach import drift_times
from featherstar.dispersal.scenario import DAYS_PER_YEAR
from featherstar.dispersal.simulate import (
    MECHANISM_DRIFT,
    MECHANISM_NEVER,
    MECHANISM_ORIGIN,
    MECHANISM_SWIM,
)
from featherstar.errors import InputError

from .conftest import CENTRE, random_world, set_energy, world

GEOD = pyproj.Geod(ellps="WGS84")
#: Largest excess of an 8-neighbour shortest path over the straight line: sec(π/8) ≈ 1.0824.
OCTILE_BOUND = 1.0 / np.cos(np.pi / 8.0)


def _swim_speed_per_day(env, s: Scenario) -> float:
    energy = float(env["seabed_energy_max"].values[0, 0])
    hours = (s.feeding_area * energy - s.cost_of_living) / s.swim_cost
    return s.swim_speed * 3600.0 * hours  # m d-1


def _run(env, **kw):
    """One run of the grid rule (the drift graph this module tests; ``drift`` overrides)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # no snapping on cell-centred origins
        return simulate(env, Scenario(**{"drift": "grid", **kw}))


def test_front_speed_in_still_water_with_bounded_anisotropy(still_world, pole):
    """Still water, uniform food: the front advances at U_s·h per day in every direction.

    The 8-neighbour graph measures distance along octile paths: to a cell at grid offset
    (a, b), a ≥ b ≥ 0, the path has (a − b) straight and b diagonal steps, longer than the
    straight line by cos θ + (√2 − 1)·sin θ, θ = atan(b/a). The excess is 0 along the grid
    axes and diagonals and at most sec(π/8) − 1 = 8.24 % at θ = 22.5°: the front is an octagon
    inscribed between the circles of radius U_s·h·t and U_s·h·t·cos(π/8). So the arrival time
    t over the isotropic d/(U_s·h) lies in [1, sec(π/8)] (asserted to 1e-6).
    """
    s = Scenario(origins=(pole,), pelagic_days=0, years=100)
    run = _run(still_world, origins=(pole,), pelagic_days=0, years=100)
    v = _swim_speed_per_day(still_world, s)
    lon, lat = still_world.lon.values, still_world.lat.values
    _, _, d = GEOD.inv(np.zeros_like(lon), np.full_like(lat, -90.0), lon, lat)
    t = run.arrival_time.values * DAYS_PER_YEAR
    ratio = np.where(d > 0, t / np.where(d > 0, d, 1.0) * v, 1.0)
    assert np.all(np.isfinite(t))
    assert ratio.min() >= 1.0 - 1e-6
    assert ratio.max() <= OCTILE_BOUND * (1.0 + 1e-6)
    assert ratio.max() >= OCTILE_BOUND * (1.0 - 2e-3)     # the bound is attained near 22.5°
    r, c = CENTRE
    np.testing.assert_allclose(ratio[r, c + 1:], 1.0, rtol=1e-6)       # along the axes ...
    np.testing.assert_allclose(ratio[r + 1:, c], 1.0, rtol=1e-6)
    np.testing.assert_allclose(np.diagonal(ratio[r + 1:, c + 1:]), 1.0, rtol=1e-6)  # diagonal
    mech = run.mechanism.values
    assert mech[r, c] == MECHANISM_ORIGIN and (mech == MECHANISM_SWIM).sum() == mech.size - 1


def test_uniform_current_passive_footprint_is_downstream_strip(pole):
    """No swimming, U_c along +x: after one release the larvae cover the strip of length U_c·P."""
    u, days = 0.05, 75.0
    env = world(current=(u, 0.0))
    run = _run(env, origins=(pole,), swim=False, pelagic_days=days, spawning_date="03-01",
               years=1)
    r, c = CENTRE
    t = run.arrival_time.values
    lon, lat = env.lon.values[r], env.lat.values[r]
    _, _, step = GEOD.inv(lon[c:-1], lat[c:-1], lon[c + 1:], lat[c + 1:])
    cum = np.cumsum(step)
    inside = cum <= u * days * 86400.0
    n = int(inside.sum())
    assert n == 12 and cum[n - 1] <= u * days * 86400.0 < cum[n]   # 324 km of ~25.7 km cells
    expected = np.full(t.shape, np.nan)
    expected[r, c] = 0.0
    expected[r, c + 1:c + 1 + n] = (59.0 + cum[:n] / u / 86400.0) / DAYS_PER_YEAR
    np.testing.assert_allclose(t, expected, rtol=1e-12, equal_nan=True)
    assert (run.mechanism.values == MECHANISM_DRIFT).sum() == n


def test_swimming_against_a_current_faster_than_us_colonises_nothing_upstream(pole):
    env = world(current=(-0.05, 0.0))          # faster than U_s = 0.029 m s-1, towards −x
    run = _run(env, origins=(pole,), years=40)
    r, c = CENTRE
    reached = np.isfinite(run.arrival_time.values)
    assert not reached[:, c + 1:].any()                  # nothing upstream
    assert reached[:, :c].sum() > 5                      # downstream spreads
    # a current of 0.05 sweeps all diagonal and cross-stream swimming too (|u_c| > U_s)
    mech = run.mechanism.values
    assert set(np.unique(mech[reached])) <= {MECHANISM_ORIGIN, MECHANISM_SWIM, MECHANISM_DRIFT}


def _patchy_world():
    env = world(tidal_speed=0.02)
    ny, nx = env.sizes["y"], env.sizes["x"]
    row, col = np.meshgrid(np.arange(ny), np.arange(nx), indexing="ij")
    energy = 110.0 + 90.0 * row / ny + 50.0 * np.sin(col / 4.0) * np.cos(row / 6.0)
    energy[:, 14:16] = 30.0                              # an uninhabitable band
    env = set_energy(env, energy)
    ocean = np.ones((ny, nx), bool)
    ocean[25:29, 5:9] = False
    depth = np.where(ocean, 300.0 + 8.0 * col + 3.0 * row, np.nan)
    env["ocean"] = env["ocean"].copy(data=ocean)
    env["depth"] = env["depth"].copy(data=depth)
    env["current_x"] = env["current_x"].copy(data=0.012 + 0.012 * np.cos(row / 7.0 + col / 9.0))
    env["current_y"] = env["current_y"].copy(data=0.015 * np.sin(col / 6.0))
    env["tidal_axis"] = env["tidal_axis"].copy(data=0.3 + 0.04 * col)
    return env


def _mirror(env):
    out = env.copy()
    for name in ("depth", "ocean", "seabed_energy", "seabed_energy_max", "seabed_energy_mean",
                 "seabed_energy_min", "current_x", "current_y", "tidal_speed", "tidal_axis"):
        out[name] = env[name].copy(data=env[name].values[:, ::-1])
    out["current_x"] = -out["current_x"]
    out["tidal_axis"] = np.pi - out["tidal_axis"]
    return out


def test_mirrored_scenario_gives_mirrored_map():
    env = _patchy_world()
    mirrored = _mirror(env)
    r, c = 10, 8
    nx = env.sizes["x"]
    origin = (float(env.lat.values[r, c]), float(env.lon.values[r, c]))
    image = (float(env.lat.values[r, nx - 1 - c]), float(env.lon.values[r, nx - 1 - c]))
    a = _run(env, origins=(origin,), years=60)
    b = _run(mirrored, origins=(image,), years=60)
    ta, tb = a.arrival_time.values, b.arrival_time.values[:, ::-1]
    assert np.isfinite(ta).sum() > 200 and np.isnan(ta).sum() > 20
    np.testing.assert_allclose(ta, tb, rtol=1e-9, atol=1e-12, equal_nan=True)
    np.testing.assert_array_equal(a.mechanism.values, b.mechanism.values[:, ::-1])
    assert (a.mechanism.values == MECHANISM_DRIFT).any()


def _barren_disc(env, radius_cells):
    """*env* with no food within *radius_cells* of the centre cell (20, 20)."""
    rr, cc = np.mgrid[:41, :41]
    energy = np.where(np.hypot(rr - 20, cc - 20) <= radius_cells, 0.0, 178.8)
    return set_energy(env, energy)


def test_origin_snaps_to_the_nearest_habitable_cell_within_the_radius(still_world):
    env = _barren_disc(still_world, 1)   # the pole cell and its 4 axis neighbours barren
    with pytest.warns(UserWarning, match="not in a habitable cell; snapped"):
        run = simulate(env, Scenario(origins=[(-90.0, 0.0)], years=1, pelagic_days=0))
    r, c = np.argwhere(run.mechanism.values == MECHANISM_ORIGIN)[0]
    assert max(abs(r - 20), abs(c - 20)) == 1 and abs(r - 20) + abs(c - 20) == 2
    origin = json.loads(run.attrs["origins"])[0]
    assert origin["snapped"] and not origin["seeded"]
    # geodesic metres: EPSG:3031 is true to scale at 71°S, 3 % long at the pole
    assert origin["distance"] == pytest.approx(np.sqrt(2) * 25e3, rel=0.04)


def test_origin_beyond_the_radius_seeds_its_own_cell(still_world):
    env = _barren_disc(still_world, 3)   # nearest food ≥ 4 cells = 100 km away
    with pytest.warns(UserWarning, match=r"no habitable cell within 50 km.*seeded.*"
                                         r"seabed energy 0.0 against the threshold 55.25"):
        run = simulate(env, Scenario(origins=[(-90.0, 0.0)], years=5, pelagic_days=0))
    assert run.mechanism.values[20, 20] == MECHANISM_ORIGIN
    assert json.loads(run.attrs["origins"])[0]["seeded"]
    # it cannot swim on its own food: nothing else is colonised without drift
    assert (run.mechanism.values >= 0).sum() == 1
    # a wider radius snaps instead
    with pytest.warns(UserWarning, match="snapped"):
        run = simulate(env, Scenario(origins=[(-90.0, 0.0)], years=1, pelagic_days=0,
                                     snap_radius=150))
    assert run.mechanism.values[20, 20] == MECHANISM_NEVER


def test_seeded_origin_spawns_larvae(still_world):
    env = _barren_disc(world(current=(0.05, 0.0)), 3)
    with pytest.warns(UserWarning, match="seeded"):
        run = simulate(env, Scenario(origins=[(-90.0, 0.0)], years=3, pelagic_days=75,
                                     swim=False))
    assert (run.mechanism.values == MECHANISM_DRIFT).any()


def test_origins_off_the_grid_or_on_land_are_errors(still_world):
    with pytest.raises(InputError, match="outside the model grid.*nearest habitable"):
        simulate(still_world, Scenario(origins="AS", years=1))
    with pytest.raises(InputError, match="outside the model grid"):
        simulate(still_world, Scenario(origins=[(60.0, 0.0)], years=1))
    env = still_world.copy()
    ocean = env["ocean"].values.copy()
    rr, cc = np.mgrid[:41, :41]
    ocean[np.hypot(rr - 20, cc - 20) <= 3] = False
    env["ocean"] = env["ocean"].copy(data=ocean)
    with pytest.raises(InputError, match="on land.*snap radius of 50 km"):
        simulate(env, Scenario(origins=[(-90.0, 0.0)], years=1))


@pytest.mark.parametrize("radius", [-1.0, 5000.0, float("nan")])
def test_bad_snap_radius(radius):
    with pytest.raises(InputError, match="snap_radius"):
        Scenario(snap_radius=radius)


def test_deterministic_and_multiple_origins_are_the_minimum():
    env = _patchy_world()
    cells = [(10, 8), (30, 30)]
    origins = [(float(env.lat.values[r, c]), float(env.lon.values[r, c])) for r, c in cells]
    both = _run(env, origins=origins, years=40)
    again = _run(env, origins=origins, years=40)
    xr.testing.assert_identical(both, again)
    one = [_run(env, origins=(o,), years=40).arrival_time.values for o in origins]
    np.testing.assert_allclose(both.arrival_time.values, np.fmin(*one), rtol=1e-12,
                               equal_nan=True)


def test_maturity_delay_holds_back_the_next_release(pole):
    env = world(current=(0.05, 0.0))
    kw = dict(origins=(pole,), swim=False, spawning_date="03-01", years=2)
    fast = _run(env, **kw)
    slow = _run(env, maturity_delay=400.0, **kw)
    n_fast = np.isfinite(fast.arrival_time.values).sum()
    n_slow = np.isfinite(slow.arrival_time.values).sum()
    assert n_slow == 13 and n_fast == 21                # 1 + 12 vs the strip to the edge
    np.testing.assert_array_equal(np.isfinite(slow.arrival_time.values[:, :21]),
                                  np.isfinite(fast.arrival_time.values[:, :21]))


def test_nothing_moves_without_swimming_or_currents(still_world, pole):
    run = _run(still_world, origins=(pole,), swim=False, years=5)
    assert np.isfinite(run.arrival_time.values).sum() == 1
    assert run.attrs["converged"] == 1


def _with_annual(env, maps):
    years = np.arange(2003, 2003 + len(maps))
    env = env.copy()
    env["seabed_energy_annual"] = xr.DataArray(np.asarray(maps, float), dims=("year", "y", "x"),
                                               coords={"year": years})
    return env


def test_cycle_mode(still_world, pole):
    rich = np.full((41, 41), 1000.0)       # h ≈ 4.9 h d-1: edges take ~50 d
    env = set_energy(still_world, rich)
    kw = dict(origins=(pole,), pelagic_days=0, years=20)
    ref = _run(env, productivity="max", **kw)
    same = _run(_with_annual(env, [rich, rich]), productivity="cycle", **kw)
    np.testing.assert_allclose(same.arrival_time.values, ref.arrival_time.values, rtol=1e-12)
    lean = np.full((41, 41), 20.0)         # below the 55.25 cal m-2 d-1 threshold
    alt = _run(_with_annual(env, [rich, lean]), productivity="cycle", **kw)
    t_ref, t_alt = ref.arrival_time.values, alt.arrival_time.values
    assert np.all(t_alt >= t_ref - 1e-9)
    far = t_ref > 2.0
    # swimming every other year; < 2 because an edge started in a rich year is finished
    # at that year's pace (departure-year rule)
    assert 1.3 < np.median(t_alt[far] / t_ref[far]) < 2.0
    odd = np.floor(t_alt[np.isfinite(t_alt) & (t_alt > 0)]).astype(int) % 2
    assert (odd == 0).mean() > 0.75                           # arrivals mostly in rich years
    with pytest.raises(InputError, match="seabed_energy_annual"):
        simulate(env, Scenario(origins=(pole,), productivity="cycle"))


def test_environment_missing_variable_fails_clearly(still_world, pole):
    with pytest.raises(InputError) as err:
        simulate(still_world.drop_vars("current_y"), Scenario(origins=(pole,)))
    assert err.value.variable == "current_y" and "\n" not in str(err.value)


def test_drift_reachable_footprint(pole):
    env = world(current=(0.05, 0.0))
    energy = np.zeros((41, 41))
    energy[20, 20] = 178.8
    env = set_energy(env, energy)
    out = drift_reachable(env, Scenario(pelagic_days=75.0))
    assert out["habitable"].values.sum() == 1
    reach = out["drift_reachable"].values
    assert reach.sum() == 13 and reach[20, 20:33].all()


def test_drift_times_from_a_source_mask(pole):
    u = 0.05
    env = world(current=(u, 0.0))
    src = np.zeros((41, 41), bool)
    src[5, 3] = True
    tau = drift_times(env, src, Scenario(pelagic_days=75.0))
    assert tau.attrs["units"] == "d" and tau.values[5, 3] == 0.0
    reached = np.isfinite(tau.values)
    assert reached[5].sum() == reached.sum() and 10 <= reached.sum() <= 14
    assert np.nanmax(tau.values) <= 75.0
    with pytest.raises(InputError, match="source mask"):
        drift_times(env, src[:3], Scenario())


def test_drift_times_from_each_cell_equal_one_release_per_cell():
    """One graph and one multi-source search give each cell's own drift_times."""
    from featherstar.dispersal.reach import drift_times_from_each

    env = random_world(np.random.default_rng(3), current=0.06, tide=0.2)
    rows, cols = [5, 20, 33, 20], [3, 20, 30, 20]            # a repeated cell too
    scenario = Scenario(pelagic_days=40.0)
    each = drift_times_from_each(env, rows, cols, scenario)
    assert each.shape == (4, 41, 41)
    for k, (r, c) in enumerate(zip(rows, cols, strict=True)):
        src = np.zeros((41, 41), bool)
        src[r, c] = True
        np.testing.assert_array_equal(each[k], drift_times(env, src, scenario).values)
    assert drift_times_from_each(env, [], [], scenario).shape == (0, 41, 41)


def test_cycle_mode_larvae_settle_when_the_target_turns_habitable(pole):
    env = world(current=(0.05, 0.0))
    barren = np.zeros((41, 41))
    barren[20, 20] = 178.8                     # only the origin lives in year 0
    rich = np.full((41, 41), 178.8)
    env = _with_annual(set_energy(env, rich), [barren, rich])
    run = _run(env, origins=(pole,), swim=False, productivity="cycle", spawning_date="03-01",
               years=2)
    t = run.arrival_time.values
    row = t[20, 21:]
    reached = np.isfinite(row)
    assert reached[:12].all() and not reached[12:].any() and np.isfinite(t).sum() == 13
    assert np.all(row[reached] > 1.0 + 59.0 / DAYS_PER_YEAR)   # settled in the rich year 1


def test_more_abilities_never_delay_arrival():
    env = _patchy_world()
    r, c = 10, 8
    origin = (float(env.lat.values[r, c]), float(env.lon.values[r, c]))
    full = _run(env, origins=(origin,), years=40).arrival_time.values
    short = _run(env, origins=(origin,), years=40, pelagic_days=10).arrival_time.values
    drift = _run(env, origins=(origin,), years=40, swim=False).arrival_time.values
    late = np.where(np.isnan(short), np.inf, short)
    assert np.all(np.where(np.isnan(full), np.inf, full) <= late + 1e-12)
    assert np.all(np.where(np.isnan(full), np.inf, full)
                  <= np.where(np.isnan(drift), np.inf, drift) + 1e-12)
    assert np.isfinite(full).sum() > np.isfinite(drift).sum()


def test_environment_on_another_crs_is_refused(still_world, pole):
    env = still_world.rio.write_crs("EPSG:4326")
    with pytest.raises(InputError, match="EPSG:3031"):
        simulate(env, Scenario(origins=(pole,)))


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_tides_never_delay_an_arrival(seed):
    """SPEC §9: tides only widen what is reachable, on random worlds, every scenario kind
    and both drift engines."""
    rng = np.random.default_rng(seed)
    env = random_world(rng, current=0.06, tide=0.2)
    env = set_energy(env, rng.uniform(0.0, 300.0, env["current_x"].shape))
    origin = (float(env.lat.values[20, 20]), float(env.lon.values[20, 20]))
    from featherstar.dispersal.lagrangian import cached_footprints

    species = Scenario()
    matrices = {("lagrangian", tide): cached_footprints(
        env, None, pelagic_days=75.0, tides=tide, feeding_area=species.feeding_area,
        cost_of_living=species.cost_of_living, env_fingerprint="") for tide in (False, True)}
    for swim, days, drift in ((True, 75.0, "grid"), (True, 10.0, "grid"),
                              (False, 75.0, "grid"), (True, 75.0, "lagrangian"),
                              (False, 75.0, "lagrangian")):
        base = Scenario(origins=[origin], swim=swim, pelagic_days=days, years=30,
                        snap_radius=1000, drift=drift)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            off = simulate(env, base.replace(tides="off"),
                           footprints=matrices.get((drift, False))).arrival_time.values
            for mode in ("zigzag", "slack"):
                on = simulate(env, base.replace(tides=mode),
                              footprints=matrices.get((drift, True))).arrival_time.values
                reached = np.isfinite(off)
                assert np.all(np.isfinite(on[reached]))
                assert np.all(on[reached] <= off[reached] + 1e-12)
