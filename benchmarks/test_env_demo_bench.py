"""Benchmark: the full default environment (``env build --source demo``) at 801 x 801.

Target: at most 2.5 minutes at 801 x 801 on two cores. The timed work is
:func:`featherstar.environment.builder.demo_environment` with the defaults — the packaged
MODIS chlorophyll and NSIDC ice edge on the grid, ferret-datasets regridding, Levitus
geostrophy and Ekman drift, the 16 observed ice years (192 months) of light, NPP and seabed
energy with dask, productivity statistics, mean currents and 28 days of hourly tides at every
ocean cell — plus writing ENV.nc. Measured on the 2-core development machine (otherwise
loaded): about 105 s for the build.
"""

import time

import numpy as np
import pytest

from featherstar.environment import builder
from featherstar.environment.config import BuildConfig
from featherstar.environment.contract import environment_info, write_environment
from featherstar.environment.readers import ferret

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())


def _build_and_write(path):
    env = builder.demo_environment(BuildConfig(workers=2))
    write_environment(env, path)
    return env


@pytest.mark.slow
@pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")
def test_demo_environment_801x801(benchmark, tmp_path):
    t0 = time.perf_counter()
    env = benchmark.pedantic(_build_and_write, args=(tmp_path / "ENV.nc",), rounds=1,
                             iterations=1)
    elapsed = time.perf_counter() - t0
    assert env.sizes["y"] == env.sizes["x"] == 801
    info = environment_info(env)
    ocean = env["ocean"].values
    assert np.isfinite(env["npp"].values[ocean]).all()
    assert 0.0 < info["habitable_share"] < 0.3
    benchmark.extra_info.update({
        "seconds": elapsed, "habitable_share": info["habitable_share"],
        "habitable_share_south_of_60": info["habitable_share_south_of_60"],
        "mean_npp": info["mean_npp"], "current_speed_p50": info["current_speed_p50"]})
    assert elapsed < 120.0, f"801 x 801 demo build took {elapsed:.1f} s (target < 120 s)"
