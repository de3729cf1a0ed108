"""Benchmark: tidal currents 28 days hourly at every ocean cell of the 801 x 801 grid.

Issue 3 acceptance: under 1 minute. Synthetic harmonic constants of the ten constituents of
thesis Tab 4.7 (no model files) on the cells south of 60 S with a random depth; the timed work
is :func:`featherstar.environment.tides.tidal_fields` (pyTMD basis with nodal corrections and
minor-constituent inference, prediction over (time, cells) in chunks, flood/ebb maxima and
principal axis).
"""

import time

import numpy as np
import pytest
import xarray as xr

from featherstar.environment import tides
from featherstar.environment.grid import polar_stereographic_grid


def _inputs():
    grid = polar_stereographic_grid()  # 801 x 801
    ny, nx = grid.sizes["y"], grid.sizes["x"]
    rng = np.random.default_rng(7)
    coords = {"y": grid["y"].values, "x": grid["x"].values}
    depth = xr.DataArray(rng.uniform(50.0, 5000.0, (ny, nx)), dims=("y", "x"), coords=coords)
    depth = depth.where(grid["south_of_60"].values)
    scale = {"m2": 40.0, "s2": 20.0, "n2": 8.0, "k2": 5.0, "k1": 30.0, "o1": 25.0, "p1": 8.0,
             "q1": 5.0, "mf": 2.0, "mm": 1.0}

    def transports():
        return xr.Dataset({
            c: xr.DataArray(s * (rng.normal(size=(ny, nx)) + 1j * rng.normal(size=(ny, nx))),
                            dims=("y", "x"), coords=coords, attrs={"units": "m^2/s"})
            for c, s in scale.items()})

    return transports(), transports(), depth, grid


@pytest.mark.slow
def test_tides_28_days_hourly_801x801(benchmark):
    tu, tv, depth, grid = _inputs()
    n_ocean = int(depth.notnull().sum())
    t0 = time.perf_counter()
    out = benchmark.pedantic(tides.tidal_fields, args=(tu, tv, depth),
                             kwargs={"convergence": grid}, rounds=1, iterations=1)
    elapsed = time.perf_counter() - t0
    assert out.attrs["tide_n_times"] == 672
    assert int(out["tidal_speed"].notnull().sum()) == n_ocean > 400_000
    assert float(out["tidal_speed"].min()) > 0.0
    assert elapsed < 60.0, f"tidal prediction took {elapsed:.1f} s (target < 60 s)"
