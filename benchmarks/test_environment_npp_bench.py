"""Benchmark: 16 years (192 months) of NPP on the 801 x 801 grid with dask (issue 3 acceptance).

Target: under 2 minutes on two cores, memory under 8 GB. Inputs are smooth synthetic fields
built lazily by dask (no data files); the timed work is the whole monthly chain of
:func:`featherstar.environment.production.monthly_npp` (clear-sky PAR, clouds, ocean and ice
chlorophyll, NPP) plus the seabed energy and its annual means, reduced to the per-year maps.
"""

import time

import dask
import dask.array as da
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from featherstar.environment.food import annual_mean, seabed_energy
from featherstar.environment.grid import polar_stereographic_grid
from featherstar.environment.production import monthly_npp

N_MONTHS = 192
CHUNKS = {"time": 12, "y": 801, "x": 401}


def _inputs():
    grid = polar_stereographic_grid()  # 801 x 801
    ny, nx = grid.sizes["y"], grid.sizes["x"]
    time = pd.date_range("2003-01-01", periods=N_MONTHS, freq="MS")
    dims = ("time", "y", "x")
    shape = (N_MONTHS, ny, nx)
    chunks = (CHUNKS["time"], CHUNKS["y"], CHUNKS["x"])
    rs = da.random.default_rng(42)
    coords = {"time": time, "y": grid["y"], "x": grid["x"]}
    chl = xr.DataArray(rs.lognormal(-1.2, 0.8, shape, chunks=chunks), dims=dims, coords=coords)
    ice = xr.DataArray(rs.uniform(0.0, 2.4, shape, chunks=chunks), dims=dims, coords=coords)
    chl = chl.where(ice < 0.6)
    cloud = xr.DataArray(rs.uniform(0.5, 1.0, shape, chunks=chunks), dims=dims, coords=coords)
    lat = grid["lat"].drop_vars(["lon", "lat"]).chunk({"y": CHUNKS["y"], "x": CHUNKS["x"]})
    depth = xr.DataArray(np.full((ny, nx), 500.0), dims=("y", "x")).chunk(
        {"y": CHUNKS["y"], "x": CHUNKS["x"]})
    return chl, cloud, ice, lat, depth


def _build(chl, cloud, ice, lat, depth):
    ds = monthly_npp(chl, cloud, ice, lat)
    energy = seabed_energy(ds["npp"], depth)
    annual = annual_mean(energy)
    out = xr.Dataset({
        "npp_mean": ds["npp"].mean("time"),
        "seabed_energy_annual": annual,
    })
    with dask.config.set(scheduler="threads", num_workers=2):
        return out.compute()


@pytest.mark.slow
def test_npp_192_months_801x801(benchmark):
    inputs = _inputs()
    t0 = time.perf_counter()
    result = benchmark.pedantic(_build, args=inputs, rounds=1, iterations=1)
    elapsed = time.perf_counter() - t0
    assert result["seabed_energy_annual"].shape == (16, 801, 801)
    assert np.isfinite(result["npp_mean"].values).all()
    assert 0.0 < float(result["npp_mean"].mean()) < 1.0
    assert elapsed < 120.0, f"192-month NPP build took {elapsed:.1f} s (target < 120 s)"
