"""Benchmarks of the particle-tracking drift engine (issue 9 speed targets).

* footprints of every habitable cell of the default 801 × 801 environment, K = 4, 75 d,
  hourly RK4 with the tide: ≤ 60 s on the 2-core machine (about 0.4 × 10⁹ particle-steps);
* particle-steps per second of the built-in (numba) kernel against Parcels v4 on the same
  field, particles and RK4 scheme, side by side: goal ≥ 30×;
* the 15 thesis scenarios through the 2-worker ensemble with ``drift="lagrangian"`` (the
  footprints cached beforehand) against the same ensemble with the grid drift: ≤ 1.5×.

Run with ``pytest benchmarks/test_connectivity_bench.py --benchmark-only -s``.
"""

import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from featherstar.dispersal import Scenario, load_scenarios, run_ensemble, thesis_scenarios_path
from featherstar.dispersal.lagrangian import (
    cached_footprints,
    footprint_targets,
    lagrangian_connectivity,
    lagrangian_field,
)
from featherstar.dispersal.lagrangian.connectivity import _cell_ids, release_in_cells
from featherstar.dispersal.lagrangian.engines import advect_parcels
from featherstar.dispersal.lagrangian.kernel import track_first_visits

sys.path.insert(0, str(Path(__file__).parent))
from test_drift_compare_bench import _ring_world  # noqa: E402

FOOTPRINT_SECONDS = 60.0
PARCELS_RATIO = 30.0
ENSEMBLE_RATIO = 1.5
SPECIES = Scenario()


@pytest.fixture(scope="module")
def default_env():
    from featherstar.environment.demo import demo_environment

    return demo_environment()


def _targets(env):
    return footprint_targets(env, feeding_area=SPECIES.feeding_area,
                             cost_of_living=SPECIES.cost_of_living)


def test_footprints_of_all_habitable_cells_801(benchmark, default_env):
    targets = _targets(default_env)
    lagrangian_connectivity(default_env, targets, sources=np.flatnonzero(targets)[:8],
                            pelagic_days=1.0, env_fingerprint="")  # compile (numba cache)

    def run():
        return lagrangian_connectivity(default_env, targets, pelagic_days=75.0,
                                       particles_per_cell=4, dt=3600.0, tides=True,
                                       env_fingerprint="")

    start = time.perf_counter()
    fp = benchmark.pedantic(run, rounds=1, iterations=1)
    elapsed = time.perf_counter() - start
    steps = fp.sources.size * 4 * 75 * 24
    benchmark.extra_info.update({"seconds": elapsed, "sources": int(fp.sources.size),
                                 "links": fp.nnz, "particle_steps": steps,
                                 "particle_steps_per_second": steps / elapsed})
    print(f"\nfootprints of {fp.sources.size} habitable cells (K = 4, 75 d, hourly, tide): "
          f"{elapsed:.1f} s (target {FOOTPRINT_SECONDS:g} s), {steps / 1e9:.2f}e9 "
          f"particle-step budget, {steps / elapsed / 1e6:.1f} M/s; {fp.nnz} links")
    assert elapsed <= FOOTPRINT_SECONDS


def test_particle_steps_per_second_against_parcels(benchmark):
    """Same field (the ring world with a tide), same ~6 300 particles (4 in every other
    ring cell), same RK4 scheme, 10 d of hourly steps; Parcels runs them in one ``execute``
    call (its best case) and only advects, the built-in engine also records the visits."""
    pytest.importorskip("parcels", minversion="4")
    env = _ring_world()
    env["tidal_speed"] = env["tidal_speed"].copy(data=np.full(env["tidal_speed"].shape, 0.08))
    env["tidal_axis"] = env["tidal_axis"].copy(data=np.full(env["tidal_axis"].shape, 0.7))
    targets = _targets(env)
    nodes = np.flatnonzero(targets)[::2][:2000]
    field = lagrangian_field(env, tides=True)
    nx = env.sizes["x"]
    px, py, _ = release_in_cells(field, nodes // nx, nodes % nx, 4)
    days = 10.0
    steps = int(days * 24)
    ids = _cell_ids(field, targets)
    track_first_visits(field, px[:8], py[:8], n_steps=2, dt=3600.0, tide=True, cell_id=ids)

    def built_in():
        return track_first_visits(field, px, py, n_steps=steps, dt=3600.0, tide=True,
                                  cell_id=ids)

    def parcels():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return advect_parcels(field, px, py, pelagic_days=days, dt=3600.0,
                                  record_interval=days * 86400.0)

    start = time.perf_counter()
    for _ in range(5):
        built_in()
    ours = (time.perf_counter() - start) / 5
    start = time.perf_counter()
    benchmark.pedantic(parcels, rounds=1, iterations=1)
    theirs = time.perf_counter() - start
    n = px.size * steps
    ratio = theirs / ours
    benchmark.extra_info.update({"particle_steps": n, "built_in_per_second": n / ours,
                                 "parcels_per_second": n / theirs, "ratio": ratio})
    print(f"\n{px.size} particles x {steps} steps: built-in {n / ours / 1e6:.2f} M "
          f"particle-steps/s, Parcels {n / theirs / 1e3:.1f} k/s: {ratio:.0f}x "
          f"(goal {PARCELS_RATIO:g}x)")
    assert ratio >= PARCELS_RATIO


@pytest.mark.slow
def test_lagrangian_ensemble_against_grid_ensemble(benchmark, default_env, tmp_path):
    """15 thesis scenarios, 2 workers: grid drift vs drift="lagrangian" (footprints cached
    next to ENV.nc before the timing, as every later run finds them)."""
    env_path = tmp_path / "ENV.nc"
    default_env.to_netcdf(env_path)
    base = load_scenarios(thesis_scenarios_path())
    lag = [s.replace(drift="lagrangian") for s in base]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for days in sorted({s.pelagic_days for s in lag}):
            cached_footprints(default_env, env_path, pelagic_days=days, tides=True,
                              feeding_area=SPECIES.feeding_area,
                              cost_of_living=SPECIES.cost_of_living)

    def ensemble(scenarios, name):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            start = time.perf_counter()
            run_ensemble(default_env, scenarios, out_dir=tmp_path / name, workers=2,
                         progress=False, footprint_cache=env_path)
            return time.perf_counter() - start

    grid = ensemble(base, "grid")
    lagr = benchmark.pedantic(lambda: ensemble(lag, "lagrangian"), rounds=1, iterations=1)
    ratio = lagr / grid
    benchmark.extra_info.update({"grid_seconds": grid, "lagrangian_seconds": lagr,
                                 "ratio": ratio})
    print(f"\n15 scenarios, 2 workers: grid drift {grid:.1f} s, lagrangian {lagr:.1f} s "
          f"(cached footprints): {ratio:.2f}x (target <= {ENSEMBLE_RATIO:g}x)")
    assert ratio <= ENSEMBLE_RATIO


def test_engines_agree_on_the_ring_origins(benchmark):
    """Issue 9 item 4 on the ring benchmark's world and five origins (K = 4, 75 d, hourly,
    tide 0.08 m s-1): the built-in engine's footprints against Parcels' (same kernel, same
    field), counted as cells outside the other's one-cell neighbourhood (target 0)."""
    pytest.importorskip("parcels", minversion="4")
    from scipy.ndimage import binary_dilation
    from test_drift_compare_bench import _origins

    from featherstar.dispersal.lagrangian import lagrangian_footprints
    from featherstar.dispersal.simulate import resolve_origins

    env = _ring_world()
    env["tidal_speed"] = env["tidal_speed"].copy(data=np.full(env["tidal_speed"].shape, 0.08))
    env["tidal_axis"] = env["tidal_axis"].copy(data=np.full(env["tidal_axis"].shape, 0.7))
    targets = _targets(env)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cells = resolve_origins(env, _origins(), targets)
    nx = env.sizes["x"]
    nodes = [c.row * nx + c.col for c in cells]
    fp = lagrangian_connectivity(env, targets, sources=nodes, tides=True, env_fingerprint="")

    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return lagrangian_footprints(env, [c.row for c in cells], [c.col for c in cells],
                                         engine="parcels", particles_per_cell=4,
                                         record_interval=3600.0, tides=True)

    ref = benchmark.pedantic(run, rounds=1, iterations=1) & targets[None]
    box = np.ones((3, 3), bool)
    rows = []
    for k, node in enumerate(nodes):
        mine = np.zeros(targets.size, bool)
        mine[fp.rows([node])[1]] = True
        mine = mine.reshape(targets.shape)
        rows.append((cells[k].label, int(mine.sum()), int(ref[k].sum()),
                     int((mine ^ ref[k]).sum()),
                     int((mine & ~binary_dilation(ref[k], box)).sum()
                         + (ref[k] & ~binary_dilation(mine, box)).sum())))
    benchmark.extra_info["origins"] = rows
    print("\nbuilt-in vs Parcels footprints (label, cells, cells, differing, beyond one cell): "
          + "; ".join(str(r) for r in rows))
    assert all(r[4] == 0 for r in rows)
