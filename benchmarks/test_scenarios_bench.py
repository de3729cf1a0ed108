"""Benchmark: the 15 thesis scenarios through the ensemble on an 801 x 801 world (issue 4).

Target (issue 4 acceptance): the 15 scenarios of Tab 5.9-5.10 (shipped
``featherstar/data/thesis_scenarios.toml``: AP, AS, KP, RS, WS × {swim + 75 d, swim + 10 d,
drift + 75 d}, 1000 years each at most) on the default 801 × 801 grid (8 322.29 m cells,
SPEC §8) finish in under 10 minutes on two cores: :func:`run_ensemble` on a LocalCluster of 2
worker processes × 1 thread, the environment and its edge geometry scattered once.

World: the ``ring`` world of ``benchmarks/conftest.py`` — a habitable annulus 1.2-1.6 Mm from
the pole (a "shelf") in an uninhabitable ocean with a 0.03 m s-1 circumpolar current and
0.05 m s-1 tides. The five Tab 5.10 origins lie 80-1 700 km off this idealised ring (beyond
SPEC §9's 50 km snap, so in place they would be seeded and spread nowhere): each scenario
starts instead at its origin's longitude on the middle of the ring (77.1°S, 1.41 Mm from the
pole), so the benchmark times real spreading round the ring. Warnings are silenced.

Not part of the default test run (``benchmarks/`` is outside ``testpaths``); run with
``make bench`` or ``pytest benchmarks/test_scenarios_bench.py -s``. Set
``FEATHERSTAR_BENCH_RESOLUTION`` (m) to time a coarser grid, e.g. 16644.58 for 401 × 401.
"""

import os
import time
import warnings

import pytest

from featherstar.dispersal import load_scenarios, run_ensemble, thesis_scenarios_path
from featherstar.environment.grid import DEFAULT_RESOLUTION

TARGET_SECONDS = 600.0
RESOLUTION = float(os.environ.get("FEATHERSTAR_BENCH_RESOLUTION", DEFAULT_RESOLUTION))


def _timed_ensemble(benchmark, env, scenarios, out_dir):
    """One quiet ensemble run on a 2-worker LocalCluster; returns (ensemble, seconds)."""

    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return run_ensemble(env, scenarios, out_dir=out_dir, workers=2, progress=False)

    start = time.perf_counter()
    ens = benchmark.pedantic(run, rounds=1, iterations=1)
    return ens, time.perf_counter() - start


def _on_the_ring(scenario):
    """The scenario with each origin moved to its longitude on the ring's middle (77.1°S)."""
    from featherstar.dispersal import NAMED_ORIGINS

    lons = [NAMED_ORIGINS[o][1] if isinstance(o, str) else o[1] for o in scenario.origins]
    return scenario.replace(origins=tuple((-77.1, lon) for lon in lons))


@pytest.mark.slow
def test_thesis_scenarios_ensemble_801(benchmark, ring_world, tmp_path):
    env = ring_world(RESOLUTION)
    scenarios = [_on_the_ring(s) for s in load_scenarios(thesis_scenarios_path())]
    assert len(scenarios) == 15

    ens, elapsed = _timed_ensemble(benchmark, env, scenarios, tmp_path / "ens")
    shape = (env.sizes["y"], env.sizes["x"])
    benchmark.extra_info.update({"seconds": elapsed, "grid": list(shape)})
    print(f"\n15 thesis scenarios on {shape[0]} x {shape[1]}, 2 workers: {elapsed:.1f} s")
    for name, share, full, ring in zip(ens.scenario.values, ens.colonised_share.values,
                                       ens.years_to_all.values, ens.ring_closed_years.values,
                                       strict=True):
        print(f"  {name}: share {share:.3f}, all {full:.4g} years, ring {ring:.4g} years")
    assert ens.sizes["scenario"] == 15 and (ens.colonised_share.values > 0).all()
    assert elapsed < TARGET_SECONDS * (RESOLUTION / DEFAULT_RESOLUTION) ** -2


#: Issue 12: on the default environment, now that far more cells spread.
DEFAULT_ENV_ONE_SECONDS = 10.0
DEFAULT_ENV_ALL_SECONDS = 120.0


@pytest.fixture(scope="module")
def default_env():
    from featherstar.environment.builder import demo_environment

    return demo_environment()


@pytest.mark.slow
def test_one_scenario_on_the_default_environment(benchmark, default_env):
    """Issue 12: one thesis scenario (AS swim + 75 d) at 801 x 801 in at most 10 s."""
    from featherstar.dispersal import simulate, summarise

    scenario = next(s for s in load_scenarios(thesis_scenarios_path())
                    if s.name == "AS-swim75")

    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return simulate(default_env, scenario)

    start = time.perf_counter()
    run_ds = benchmark.pedantic(run, rounds=1, iterations=1)
    elapsed = time.perf_counter() - start
    share = summarise(run_ds)["colonised_share"]
    benchmark.extra_info.update({"seconds": elapsed, "colonised_share": share})
    print(f"\nAS-swim75 on the default environment: {elapsed:.1f} s (target "
          f"{DEFAULT_ENV_ONE_SECONDS:g} s), colonised share {share:.3f}")
    assert elapsed < DEFAULT_ENV_ONE_SECONDS


@pytest.mark.slow
def test_thesis_scenarios_on_the_default_environment(benchmark, default_env, tmp_path):
    """The acceptance case itself: the 15 scenarios on the default environment (801 x 801)
    through the 2-worker ensemble in at most 2 minutes (issue 12)."""
    scenarios = load_scenarios(thesis_scenarios_path())

    ens, elapsed = _timed_ensemble(benchmark, default_env, scenarios, tmp_path / "ens")
    benchmark.extra_info.update({"seconds": elapsed})
    print(f"\n15 thesis scenarios on the default environment: {elapsed:.1f} s (target "
          f"{DEFAULT_ENV_ALL_SECONDS:g} s)")
    for name, share, full in zip(ens.scenario.values, ens.colonised_share.values,
                                 ens.years_to_all.values, strict=True):
        print(f"  {name}: colonised share {share:.4f}, all reached after {full:.4g} years")
    assert elapsed < DEFAULT_ENV_ALL_SECONDS


#: Issue 19: a years sweep of the 15 thesis scenarios (one run per year of the default
#: environment, 16 observed years) costs at most 16 × the single-map ensemble.
YEARS_SWEEP_FACTOR = 16.0


@pytest.mark.slow
def test_thesis_scenarios_years_sweep(benchmark, tmp_path):
    """The 15 thesis scenarios with ``env_year = "each"`` against the same 15 on the
    best-year map, both through the 2-worker ensemble on the default environment (at
    ``FEATHERSTAR_BENCH_RESOLUTION``; 801 x 801 by default)."""
    from featherstar.environment.builder import demo_environment
    from featherstar.environment.config import BuildConfig

    env = demo_environment(BuildConfig(resolution=RESOLUTION))
    base = load_scenarios(thesis_scenarios_path())
    _, single = _timed_ensemble(benchmark, env, base, tmp_path / "single")
    sweep = [s.replace(env_year="each") for s in base]
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ens = run_ensemble(env, sweep, out_dir=tmp_path / "years", workers=2,
                           progress=False)
    elapsed = time.perf_counter() - start
    n_years = int((ens["env_year"].values >= 0).sum()) // len(base)
    ratio = elapsed / single
    benchmark.extra_info.update({"single_seconds": single, "sweep_seconds": elapsed,
                                 "years": n_years, "ratio": ratio})
    print(f"\n15 thesis scenarios on {env.sizes['y']} x {env.sizes['x']}: best-year map "
          f"{single:.1f} s, years sweep ({n_years} years, {ens.sizes['scenario']} runs) "
          f"{elapsed:.1f} s = {ratio:.2f} x (target {YEARS_SWEEP_FACTOR:g} x)")
    assert ens.sizes["scenario"] == 15 * n_years and (tmp_path / "years" / "years.md").is_file()
    assert ratio <= YEARS_SWEEP_FACTOR
