"""Benchmark: one dispersal scenario on an 801 x 801 synthetic world (issue 4 acceptance).

Target: under 60 s for a single scenario, end to end (edge geometry with pyproj.Geod, graphs,
exact earliest-arrival search with yearly larval drift). Two worlds on the default grid
(801 x 801 cells of 8 322.29 m, SPEC §8):

* ``uniform``: :func:`synthetic_environment` with a uniform current (0.02, 0.01) m s-1 and
  0.05 m s-1 tides; every cell habitable, so the search touches all 641 601 cells;
* ``ring``: a habitable annulus (1.2-1.6 Mm from the pole, a "shelf") in an uninhabitable
  ocean, with a 0.03 m s-1 circumpolar current along it — the circum-Antarctic case.

Both use the full Tab 5.9 preset (swim + 75 pelagic days, tides zigzag) with the grid drift
rule (``drift="grid"``, the engine this target is for). The particle-tracking drift, the
library default, is timed by ``test_connectivity_bench.py``: on the ``uniform`` world every
one of the 641 601 cells is a habitable source, and building its footprints in memory takes
about six minutes on two cores (measured 367 s), so a user of such a world builds them once
with ``featherstar connectivity`` and reuses the cache.
"""

import time
import warnings

import pytest

from featherstar.dispersal import Scenario, simulate, summarise
from featherstar.environment.grid import DEFAULT_HALF_WIDTH, DEFAULT_RESOLUTION
from featherstar.environment.synthetic import synthetic_environment

TARGET_SECONDS = 60.0


def _uniform():
    return synthetic_environment(DEFAULT_RESOLUTION, DEFAULT_HALF_WIDTH, current=(0.02, 0.01),
                                 tidal_speed=0.05)


@pytest.mark.parametrize("world, origin", [("uniform", (-70.0, 0.0)),
                                           ("ring", (-77.0, -106.6))])  # 1.42 Mm: on the ring
def test_single_scenario_801(benchmark, ring_world, world, origin):
    env = _uniform() if world == "uniform" else ring_world()
    scenario = Scenario(origins=(origin,), years=1000, drift="grid")

    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return simulate(env, scenario)

    start = time.perf_counter()
    result = benchmark.pedantic(run, rounds=1, iterations=1)
    elapsed = time.perf_counter() - start
    summary = summarise(result)
    benchmark.extra_info.update({
        "seconds": elapsed, "stopped_year": summary["stopped_year"],
        "colonised_share": summary["colonised_share"],
        "years_to_all": summary["years_to_all"],
        "ring_closed_years": summary["ring_closed_years"],
    })
    print(f"\n{world}: {elapsed:.1f} s, stopped at year {summary['stopped_year']:.1f}, "
          f"colonised share {summary['colonised_share']:.3f}, ring closed "
          f"{summary['ring_closed_years']}")
    assert summary["colonised_share"] > 0.0
    assert elapsed < TARGET_SECONDS
