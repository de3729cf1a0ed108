"""Locomotion speed targets: one analysis; the 10-frequency sweep with MRV (issue 11 target
<= 0.2 s, was 0.49 s: the per-pose ArmThrust and the self-consistent pose stop); a 20-stroke
ensemble sweep (issue 11 target <= 5 s) on the two-core machine. Run with ``make bench``."""

import pytest

from featherstar.kinematics.reference_data import load_reference_tracks
from featherstar.locomotion import analyse, build_model, frequency_sweep


@pytest.fixture(scope="module")
def model():
    return build_model(load_reference_tracks().arm())


def test_bench_build_model(benchmark):
    arm = load_reference_tracks().arm()
    m = benchmark(build_model, arm)
    assert m.kinematics.n_segments == 79


def test_bench_one_analysis(benchmark, model):
    a = benchmark(analyse, model)
    assert a.performance.vertical_speed > 0


def test_bench_sweep_with_mrv(benchmark, model):
    s = benchmark.pedantic(frequency_sweep, args=(model,), rounds=3, iterations=1)
    assert s.mrv is not None and len(s.analyses) == 10


ENSEMBLE_STROKES = 20


@pytest.fixture(scope="module")
def ensemble20():
    """20 strokes of the shipped ensemble (cycled when it has fewer members)."""
    from featherstar.locomotion import StrokeEnsemble, load_stroke_ensemble

    ens = load_stroke_ensemble()
    pick = [k % len(ens) for k in range(ENSEMBLE_STROKES)]
    return StrokeEnsemble(members=tuple(ens.members[k] for k in pick),
                          info=tuple(ens.info[k] for k in pick), criterion=ens.criterion)


def test_bench_ensemble_sweep(benchmark, ensemble20):
    """Issue 11 target: a 20-stroke ensemble sweep (model, 10 frequencies and the MRV each,
    summarised) <= 5 s on the two-core machine (two worker processes)."""
    from featherstar.locomotion import ensemble_mrv

    out = benchmark.pedantic(ensemble_mrv, args=(ensemble20,), kwargs={"workers": 2},
                             rounds=1, iterations=1)
    assert out["members"] == ENSEMBLE_STROKES and out["v_mrv_mm_s"]["n"] == ENSEMBLE_STROKES
