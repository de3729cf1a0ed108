"""Locomotion speed targets (issue 2): one analysis, and the 10-frequency sweep with MRV
(target: under 2 s on the two-core machine). Run with ``make bench``."""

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
