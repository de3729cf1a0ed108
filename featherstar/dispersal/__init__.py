"""Dispersal engine: energy-limited swimming and yearly larval drift (SPEC §9, Sec 4.8, 5.8).

* :mod:`.scenario` — the frozen, validated :class:`Scenario` (Tab 5.9-5.10 defaults);
* :mod:`.environment` — the ENV.nc contract and its validation;
* :mod:`.graph` — 8-neighbour swimming and drift graphs (sparse, vectorised);
* :mod:`.origins` — origins placed on the grid; :mod:`.reach` — one larval release;
* :mod:`.simulate` — the pure, deterministic :func:`simulate` (exact earliest arrival);
* :mod:`.outputs` — RUN.nc, GeoTIFF and the summary (the maps of Fig 5.35-5.38 are in
  :mod:`featherstar.report.dispersal_maps`);
* :mod:`.scenario_files` — scenario files (TOML, sweeps); :mod:`.ensemble` — ensembles on
  dask.distributed; :mod:`.comparison` — the comparison table; :mod:`.checkpoint` — run keys
  and resumable checkpoints; :mod:`.years` — the per-year table of a years sweep;
* :mod:`.lagrangian` — Lagrangian larval drift (field, engines, footprints, grid cross-check);
"""

from ..environment.contract import load_environment, validate_environment
from .checkpoint import environment_fingerprint, run_key
from .comparison import comparison_markdown, comparison_table
from .ensemble import ensemble_dataset, run_ensemble, write_ensemble
from .graph import EdgeGeometry, drift_graph, edge_geometry, swim_graph
from .origins import resolve_origins
from .outputs import (
    NAMED_SECTORS,
    RING_SECTORS,
    summarize,
    write_geotiff,
    write_run,
)
from .reach import drift_reachable, drift_times
from .scenario import DAYS_PER_YEAR, NAMED_ORIGINS, Scenario
from .scenario_files import expand_env_years, load_scenarios, thesis_scenarios_path
from .simulate import simulate
from .years import write_years_table, years_table

__all__ = [
    "DAYS_PER_YEAR",
    "NAMED_ORIGINS",
    "NAMED_SECTORS",
    "RING_SECTORS",
    "EdgeGeometry",
    "Scenario",
    "comparison_markdown",
    "comparison_table",
    "drift_graph",
    "drift_reachable",
    "drift_times",
    "edge_geometry",
    "ensemble_dataset",
    "environment_fingerprint",
    "expand_env_years",
    "load_environment",
    "load_scenarios",
    "resolve_origins",
    "run_ensemble",
    "run_key",
    "simulate",
    "summarize",
    "swim_graph",
    "thesis_scenarios_path",
    "validate_environment",
    "write_ensemble",
    "write_geotiff",
    "write_run",
    "write_years_table",
    "years_table",
]
