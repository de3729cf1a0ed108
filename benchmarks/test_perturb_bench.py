"""Benchmark: a what-if environment (``env perturb``) at 801 x 801.

Issue 19: a perturbed environment at 801 x 801 in at most 60 s. The original ENV.nc is built
first (untimed); the timed work is :func:`featherstar.environment.whatif.
perturb_environment` with every perturbation at once (ice edge +2°, chlorophyll x0.8, currents
x1.2, slope current off) — the default fields re-read and regridded, 192 months of light, NPP
and seabed energy, statistics and mean currents, the tides reused — plus writing the file.
Measured on the shared 2-core development machine (load ~5): 58 s. Profile (ice edge only,
60 s under cProfile): the dask NPP chain of the 192 months ~31 s, the eager cloud-factor clip
of :func:`.light.antoine_morel_cloud_factor` ~7 s, the observed chlorophyll climatology and
regridding ~11 s, the ferret inputs ~4 s, the grid ~2 s.
"""

import time

import numpy as np
import pytest

from featherstar.environment import builder
from featherstar.environment.config import BuildConfig
from featherstar.environment.contract import open_environment, write_environment
from featherstar.environment.perturbation import Perturbation
from featherstar.environment.readers import ferret
from featherstar.environment.whatif import perturb_environment

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())


@pytest.fixture(scope="module")
def original(tmp_path_factory):
    path = tmp_path_factory.mktemp("perturb") / "ENV.nc"
    write_environment(builder.demo_environment(BuildConfig(workers=2)), path)
    return path


def _perturb_and_write(path, out):
    p = Perturbation(ice_edge_shift=2.0, chlorophyll_factor=0.8, current_speed_factor=1.2,
                     slope_current=False)
    with open_environment(path) as env:
        what_if = perturb_environment(env.load(), p, source=path, workers=2)
    write_environment(what_if, out)
    return what_if


@pytest.mark.slow
@pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")
def test_perturbed_environment_801x801(benchmark, original, tmp_path):
    t0 = time.perf_counter()
    env = benchmark.pedantic(_perturb_and_write, args=(original, tmp_path / "what_if.nc"),
                             rounds=1, iterations=1)
    elapsed = time.perf_counter() - t0
    assert env.sizes["y"] == env.sizes["x"] == 801
    assert np.isfinite(env["npp"].values[env["ocean"].values]).all()
    assert "ice edge +2" in env.attrs["perturbation"]
    benchmark.extra_info.update({"seconds": elapsed})
    assert elapsed < 60.0, f"801 x 801 perturbation took {elapsed:.1f} s (target <= 60 s)"
