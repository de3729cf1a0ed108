"""What the dispersal engine takes from an environment: a productivity mode's seabed-energy maps.

The ENV.nc contract itself — variables, ranges, opening and validation — is
:mod:`featherstar.environment.contract` (:func:`~featherstar.environment.contract.
load_environment`, :func:`~featherstar.environment.contract.validate_environment`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .._typing import Productivity
from ..environment.contract import annual_energy, validate_environment

__all__ = ["energy_maps"]


def energy_maps(env: xr.Dataset, productivity: Productivity
                ) -> tuple[np.ndarray, np.ndarray | None]:
    """Seabed-energy maps of a productivity mode, cal m-2 d-1.

    Parameters
    ----------
    env : xarray.Dataset
        Validated environment.
    productivity : {"max", "mean", "min", "cycle"}
        Mode (:data:`featherstar.dispersal.scenario.PRODUCTIVITY_MODES`).

    Returns
    -------
    maps : numpy.ndarray
        (n_maps, ny, nx): one map for max/mean/min, one per year for ``"cycle"``; NaN and land
        are set to 0 (not habitable).
    years : numpy.ndarray or None
        The year labels of the cycling maps (None otherwise).
    """
    ocean = np.asarray(env["ocean"].values).astype(bool)
    if productivity == "cycle":
        annual = annual_energy(env)
        if annual is None:
            validate_environment(env, productivity="cycle")
        maps = np.asarray(annual.values, dtype=float)
        years = np.asarray(annual["year"].values) if "year" in annual.coords else np.arange(
            maps.shape[0])
    else:
        maps = np.asarray(env[f"seabed_energy_{productivity}"].transpose("y", "x").values,
                          dtype=float)[None]
        years = None
    maps = np.where(np.isfinite(maps) & ocean[None], maps, 0.0)
    return maps, years
