"""What the dispersal engine takes from an environment: a productivity mode's seabed-energy maps.

The ENV.nc contract itself — variables, ranges, opening and validation — is
:mod:`featherstar.environment.contract` (:func:`~featherstar.environment.contract.
load_environment`, :func:`~featherstar.environment.contract.validate_environment`).

The years axis (issue 19): besides the per-cell max / mean / min maps and the cycled annual
maps, a run may use the whole annual map of one year — a named ``env_year``, or the
``"leanest"`` / ``"richest"`` year, ranked by :func:`yearly_habitable_share` (the share of
the ocean south of 60°S that is habitable for the scenario's species, as Fig 5.30 ranks the
years). :func:`scenario_year` says which year a scenario uses.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from .._typing import FloatArray, Productivity
from ..environment.contract import annual_energy, environment_years, validate_environment
from ..errors import InputError

if TYPE_CHECKING:
    from .scenario import Scenario

__all__ = ["energy_maps", "environment_years", "scenario_energy_maps", "scenario_year",
           "yearly_habitable_share", "yearly_habitat"]

#: Modes that pick one whole annual map, ranked by the habitable share south of 60°S.
_RANKED = {"leanest": np.argmin, "richest": np.argmax}


def yearly_habitat(env: xr.Dataset, *, feeding_area: float, cost_of_living: float
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The habitable cells of every year of the annual maps.

    Parameters
    ----------
    env : xarray.Dataset
        Environment with the annual maps (``seabed_energy_annual``).
    feeding_area : float
        π·l², m².
    cost_of_living : float
        E_living, cal d-1 (habitable: feeding area × energy ≥ cost, as in the run).

    Returns
    -------
    years : numpy.ndarray of int
    habitable : numpy.ndarray of bool
        (n_years, ny, nx).

    Raises
    ------
    InputError
        Without annual maps.
    """
    from .graph import habitable_cells

    years = environment_years(env)
    annual = annual_energy(env)
    assert annual is not None, "environment_years raises without the annual maps"
    maps = _clean(env, np.asarray(annual.values, dtype=float))
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    return years, habitable_cells(maps, ocean[None],
                                  feeding_radius=float(np.sqrt(feeding_area / np.pi)),
                                  cost_of_living=cost_of_living)


def yearly_habitable_share(env: xr.Dataset, *, feeding_area: float, cost_of_living: float
                           ) -> tuple[np.ndarray, FloatArray]:
    """Share of the ocean south of 60°S that is habitable, year by year.

    Parameters
    ----------
    env : xarray.Dataset
        Environment with the annual maps (``seabed_energy_annual``).
    feeding_area : float
        π·l², m².
    cost_of_living : float
        E_living, cal d-1 (habitable: feeding area × energy ≥ cost, as in the run).

    Returns
    -------
    years : numpy.ndarray of int
    share : numpy.ndarray
        (n_years,) habitable / ocean cells south of 60°S (of all ocean cells when the grid
        has none there).

    Raises
    ------
    InputError
        Without annual maps.
    """
    years, hab = yearly_habitat(env, feeding_area=feeding_area, cost_of_living=cost_of_living)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    south = ocean & (np.asarray(env["lat"].transpose("y", "x").values) <= -60.0)
    where = south if south.any() else ocean
    return years, hab[:, where].sum(axis=1) / max(int(where.sum()), 1)


def scenario_year(env: xr.Dataset, productivity: Productivity, env_year: int | None = None, *,
                  feeding_area: float, cost_of_living: float) -> int | None:
    """The environment year whose annual map a run uses (None: max/mean/min/cycle maps).

    *env_year* (validated against the environment's years) wins; ``"leanest"`` /
    ``"richest"`` pick the year of lowest / highest :func:`yearly_habitable_share` (the
    first such year on ties).

    Raises
    ------
    InputError
        Without annual maps, or for an *env_year* the environment does not hold.
    """
    if env_year is not None:
        environment_years(env, env_year=int(env_year))
        return int(env_year)
    if productivity not in _RANKED:
        return None
    years, share = yearly_habitable_share(env, feeding_area=feeding_area,
                                          cost_of_living=cost_of_living)
    return int(years[int(_RANKED[productivity](share))])


def _clean(env: xr.Dataset, maps: np.ndarray) -> np.ndarray:
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    return np.where(np.isfinite(maps) & ocean[None], maps, 0.0)


def energy_maps(env: xr.Dataset, productivity: Productivity, env_year: int | None = None, *,
                feeding_area: float | None = None, cost_of_living: float | None = None
                ) -> tuple[np.ndarray, np.ndarray | None]:
    """Seabed-energy maps of a productivity mode or of one year, cal m-2 d-1.

    Parameters
    ----------
    env : xarray.Dataset
        Validated environment.
    productivity : {"max", "mean", "min", "cycle", "leanest", "richest"}
        Mode (:data:`featherstar.dispersal.scenario.PRODUCTIVITY_MODES`).
    env_year : int, optional
        One year of the environment: its annual map (the mode must then be ``"max"``).
    feeding_area, cost_of_living : float, optional
        The species (m², cal d-1) ranking the years for ``"leanest"`` / ``"richest"``
        (default: the *P. kerguelensis* preset of :class:`~.scenario.Scenario`).

    Returns
    -------
    maps : numpy.ndarray
        (n_maps, ny, nx): one map for max/mean/min and a single year, one per year for
        ``"cycle"``; NaN and land are set to 0 (not habitable).
    years : numpy.ndarray or None
        The year labels of the maps: every year for ``"cycle"``, the one year of a single
        year's map, None for max/mean/min.

    Raises
    ------
    InputError
        Without annual maps for the modes that need them, or for a year not in *env*.
    """
    if productivity == "cycle":
        annual = annual_energy(env)
        if annual is None:
            validate_environment(env, productivity="cycle")
        assert annual is not None, "validate_environment raises without the annual maps"
        return _clean(env, np.asarray(annual.values, dtype=float)), environment_years(env)
    if env_year is not None or productivity in _RANKED:
        if feeding_area is None or cost_of_living is None:
            from .scenario import Scenario

            preset = Scenario()
            feeding_area, cost_of_living = preset.feeding_area, preset.cost_of_living
        year = scenario_year(env, productivity, env_year, feeding_area=feeding_area,
                             cost_of_living=cost_of_living)
        k = int(np.flatnonzero(environment_years(env) == year)[0])
        annual = annual_energy(env)
        assert annual is not None, "environment_years raises without the annual maps"
        maps = np.asarray(annual.isel(year=k).values, dtype=float)[None]
        return _clean(env, maps), np.asarray([year])
    maps = np.asarray(env[f"seabed_energy_{productivity}"].transpose("y", "x").values,
                      dtype=float)[None]
    return _clean(env, maps), None


def scenario_energy_maps(env: xr.Dataset, scenario: Scenario
                         ) -> tuple[np.ndarray, np.ndarray | None]:
    """:func:`energy_maps` of a scenario (its productivity mode or ``env_year``, its species).

    Raises
    ------
    InputError
        For the years-sweep placeholder ``env_year = "each"`` (expand it first:
        :func:`~featherstar.dispersal.scenario_files.expand_env_years`, done by
        :func:`~featherstar.dispersal.run_ensemble`), or as :func:`energy_maps`.
    """
    if isinstance(scenario.env_year, str):
        raise InputError(f"env_year = {scenario.env_year!r} is a years sweep, not one year "
                         f"(scenario {scenario.name!r})", variable="env_year",
                         fix="run it as an ensemble (featherstar scenarios / run_ensemble "
                             "expand it to one run per year), or give one year, e.g. 2014")
    return energy_maps(env, scenario.productivity, scenario.env_year,
                       feeding_area=scenario.feeding_area,
                       cost_of_living=scenario.cost_of_living)
