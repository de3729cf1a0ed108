"""Compare two environments: habitat by sector, cells gained and lost, runs and connectivity.

:func:`compare_environments` answers "what does this species lose in environment B (a lean
year, a what-if of :mod:`featherstar.environment.perturbation`) against A?" side by side:

* the **habitat** of each (the habitable cells of the scenario productivity mode, by default
  the thesis's best-year map), its share of the ocean and its area by named sector
  (:data:`~.outputs.NAMED_SECTORS`) and in all, and the cells **gained** (habitable in B, not
  in A) and **lost**;
* the **colonised share and ring closure** of the thesis scenarios (or any list) on each —
  the runs of :func:`~.simulate.simulate` with the drift rule the scenarios pin (the thesis
  file pins the grid rule); ``scenarios=None`` skips them;
* the **region connectivity** of each (:func:`~.lagrangian.regions.region_matrix` of the
  larval footprints of every habitable cell over the named sectors) and its change B − A;
  ``connectivity=False`` skips it.

The two environments must share the grid. The figure and the tables are written by
:func:`featherstar.report.environment_compare.write_comparison`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from .._typing import BoolArray, FloatArray, PathLike, Productivity
from ..errors import InputError
from .scenario import Scenario

__all__ = ["EnvironmentComparison", "compare_environments", "habitat_mask",
           "sector_habitat"]


@dataclass
class EnvironmentComparison:
    """What :func:`compare_environments` found (JSON: :meth:`as_dict`).

    Attributes
    ----------
    labels : (str, str)
        Names of A and B.
    productivity : (str, str)
        The productivity mode of the habitat of A and of B.
    sectors : list of dict
        One row per named sector and ``"all"``: ``sector``, ``ocean_cells``,
        ``habitable_a``/``_b`` (cells), ``share_a``/``_b`` (of the sector's ocean cells),
        ``area_a_km2``/``_b``, ``gained``, ``lost`` (cells).
    habitable_a, habitable_b : ndarray of bool (y, x)
        The habitable cells of A and of B.
    gained, lost : ndarray of bool (y, x)
        Cells habitable in B and not in A, and the reverse.
    scenarios : list of dict or None
        One row per scenario: ``scenario``, ``origins``, ``colonised_share_a``/``_b``,
        ``ring_closed_years_a``/``_b`` (None: the ring never closes).
    connectivity : dict or None
        ``regions`` (names), ``a``, ``b``, ``difference`` ((R, R) share of the source cells of
        the row region whose larvae reach the column region; B − A), ``pelagic_days``.
    environments : dict
        Per label the ``source``, ``years``, ``perturbation`` and ``path`` of the file.
    """

    labels: tuple[str, str]
    productivity: tuple[str, str]
    sectors: list[dict[str, Any]]
    habitable_a: BoolArray
    habitable_b: BoolArray
    gained: BoolArray
    lost: BoolArray
    scenarios: list[dict[str, Any]] | None = None
    connectivity: dict[str, Any] | None = None
    environments: dict[str, dict[str, Any]] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """JSON-able summary (the maps as counts; the matrices as nested lists)."""
        conn = None
        if self.connectivity is not None:
            conn = {k: (np.asarray(v).tolist() if isinstance(v, np.ndarray) else v)
                    for k, v in self.connectivity.items()}
        return {"labels": list(self.labels), "productivity": list(self.productivity),
                "environments": self.environments, "sectors": self.sectors,
                "gained_cells": int(self.gained.sum()), "lost_cells": int(self.lost.sum()),
                "scenarios": self.scenarios, "connectivity": conn}


def habitat_mask(env: xr.Dataset, scenario: Scenario | None = None) -> BoolArray:
    """Habitable cells (y, x) of *env* for *scenario*'s species and productivity mode.

    ``"cycle"`` counts a cell habitable when it is in any year.
    """
    from .environment import scenario_energy_maps
    from .graph import habitable_cells

    scenario = scenario or Scenario()
    maps, _ = scenario_energy_maps(env, scenario)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    hab = habitable_cells(maps, ocean[None],
                          feeding_radius=float(np.sqrt(scenario.feeding_area / np.pi)),
                          cost_of_living=scenario.cost_of_living)
    return np.asarray(hab, bool).any(axis=0)  # type: ignore[return-value]  # numpy stubs


def sector_habitat(env: xr.Dataset, hab_a: BoolArray, hab_b: BoolArray
                   ) -> list[dict[str, Any]]:
    """The sector rows of :class:`EnvironmentComparison` (named sectors, then ``"all"``)."""
    from .lagrangian.regions import sector_regions

    names, masks = sector_regions(env)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    area = np.asarray(env["cell_area"].transpose("y", "x").values, float) / 1e6
    rows = []
    for name, sel in [*zip(names, masks, strict=True), ("all", np.ones_like(ocean))]:
        sea = sel & ocean
        n = int(sea.sum())
        a, b = hab_a & sea, hab_b & sea
        rows.append({"sector": name, "ocean_cells": n,
                     "habitable_a": int(a.sum()), "habitable_b": int(b.sum()),
                     "share_a": float(a.sum() / n) if n else None,
                     "share_b": float(b.sum() / n) if n else None,
                     "area_a_km2": float(area[a].sum()), "area_b_km2": float(area[b].sum()),
                     "gained": int((b & ~a).sum()), "lost": int((a & ~b).sum())})
    return rows


def _check_same_grid(a: xr.Dataset, b: xr.Dataset, labels: tuple[str, str]) -> None:
    same = (a.sizes.get("y") == b.sizes.get("y") and a.sizes.get("x") == b.sizes.get("x")
            and np.allclose(a["x"].values, b["x"].values)
            and np.allclose(a["y"].values, b["y"].values))
    if not same:
        raise InputError(f"{labels[1]} is on another grid than {labels[0]} "
                         f"({b.sizes.get('y')} x {b.sizes.get('x')} against "
                         f"{a.sizes.get('y')} x {a.sizes.get('x')} cells)", source=labels[1],
                         fix="compare environments built at the same --resolution")


def _runs(a: xr.Dataset, b: xr.Dataset, scenarios: Sequence[Scenario],
          productivity_b: Productivity | None) -> list[dict[str, Any]]:
    from .graph import edge_geometry
    from .outputs import summarise
    from .simulate import simulate

    geom_a, geom_b = edge_geometry(a), edge_geometry(b)
    rows = []
    for s in scenarios:
        s_b = s if productivity_b is None else dataclasses.replace(s, productivity=productivity_b)
        out_a = summarise(simulate(a, s, geometry=geom_a))
        out_b = summarise(simulate(b, s_b, geometry=geom_b))
        rows.append({"scenario": s.name, "origins": [str(o) for o in s.origins],
                     "colonised_share_a": out_a["colonised_share"],
                     "colonised_share_b": out_b["colonised_share"],
                     "ring_closed_years_a": out_a["ring_closed_years"],
                     "ring_closed_years_b": out_b["ring_closed_years"]})
    return rows


def _region_share(env: xr.Dataset, path: PathLike | None, masks: np.ndarray,
                  pelagic_days: float, scenario: Scenario,
                  habitat: BoolArray | None) -> FloatArray:
    from .lagrangian import cached_footprints
    from .lagrangian.regions import region_matrix, yearly_region_matrices

    fp = cached_footprints(env, path, pelagic_days=pelagic_days,
                           feeding_area=scenario.feeding_area,
                           cost_of_living=scenario.cost_of_living)
    if habitat is None:
        return region_matrix(fp, masks)[0]
    return np.asarray(yearly_region_matrices(fp, habitat[None], masks)[0][0], float)


def compare_environments(a: xr.Dataset, b: xr.Dataset, *,
                         labels: tuple[str, str] = ("A", "B"),
                         paths: tuple[PathLike | None, PathLike | None] = (None, None),
                         productivity: Productivity = "max",
                         productivity_b: Productivity | None = None,
                         scenarios: Sequence[Scenario] | None = None,
                         connectivity: bool = True,
                         pelagic_days: float = 75.0) -> EnvironmentComparison:
    """Environment B against A: habitat by sector, gained / lost cells, runs, connectivity.

    Parameters
    ----------
    a, b : xarray.Dataset
        Two environments on the same grid (ENV.nc contract).
    labels : (str, str)
        Their names in the tables (e.g. the file names).
    paths : (path, path), optional
        The files they were read from: the footprint caches live next to them.
    productivity : str
        Productivity mode of the habitat and of the runs (``"max"``: the best year, the
        thesis's choice; ``"leanest"``, ``"mean"`` …).
    productivity_b : str, optional
        Another mode for B (e.g. A = B = one file, ``"max"`` against ``"leanest"``).
    scenarios : sequence of Scenario, optional
        Runs to compare (e.g. :func:`~.scenario_files.load_scenarios` of the thesis file);
        their own productivity is replaced by *productivity* (A) and *productivity_b* (B)
        when those differ from ``"max"``. None: no runs.
    connectivity : bool
        Compare the region connectivity matrices (particle-tracking footprints of every
        habitable cell; cached next to *paths*).
    pelagic_days : float
        Larval drift of the footprints, d (75).

    Returns
    -------
    EnvironmentComparison

    Raises
    ------
    InputError
        Environments on different grids, or as the dispersal engine (a mode that needs
        annual maps the file lacks, …).
    """
    from ..environment.contract import validate_environment

    for env, label in zip((a, b), labels, strict=True):
        validate_environment(env, productivity=productivity if env is a else
                             (productivity_b or productivity), source=label)
    _check_same_grid(a, b, labels)
    p_b = productivity_b or productivity
    hab_a = habitat_mask(a, Scenario(productivity=productivity))
    hab_b = habitat_mask(b, Scenario(productivity=p_b))
    rows = sector_habitat(a, hab_a, hab_b)
    runs = None
    if scenarios is not None:
        chosen = [s if productivity == "max" else dataclasses.replace(s, productivity=productivity)
                  for s in scenarios]
        runs = _runs(a, b, chosen, None if p_b == productivity else p_b)
    conn = None
    if connectivity:
        from .lagrangian.regions import sector_regions

        names, masks = sector_regions(a)
        species = Scenario()
        # the footprints are those of every cell habitable in any year; the matrix is
        # restricted to the habitat compared (one map per side)
        share_a = _region_share(a, paths[0], masks, pelagic_days, species, hab_a)
        share_b = _region_share(b, paths[1], masks, pelagic_days, species, hab_b)
        both_nan = ~np.isfinite(share_a) & ~np.isfinite(share_b)
        diff = np.where(both_nan, np.nan, np.nan_to_num(share_b) - np.nan_to_num(share_a))
        conn = {"regions": names, "a": share_a, "b": share_b, "difference": diff,
                "pelagic_days": float(pelagic_days)}
    meta = {}
    for env, label, path in zip((a, b), labels, paths, strict=True):
        meta[label] = {"path": None if path is None else str(path),
                       "source": env.attrs.get("source"), "years": env.attrs.get("years"),
                       "perturbation": env.attrs.get("perturbation", "none")}
    return EnvironmentComparison(labels=(labels[0], labels[1]), productivity=(productivity, p_b),
                                 sectors=rows, habitable_a=hab_a, habitable_b=hab_b,
                                 gained=hab_b & ~hab_a, lost=hab_a & ~hab_b,
                                 scenarios=runs, connectivity=conn, environments=meta)
