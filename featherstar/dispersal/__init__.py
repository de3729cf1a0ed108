"""Dispersal engine: energy-limited swimming and yearly larval drift (SPEC §9, Sec 4.8, 5.8).

* :mod:`.scenario` — the frozen, validated :class:`Scenario` (Tab 5.9-5.10 defaults);
* :mod:`.environment` — the ENV.nc contract and its validation;
* :mod:`.graph` — 8-neighbour swimming and drift graphs (sparse, vectorised);
* :mod:`.origins` — origins placed on the grid; :mod:`.reach` — one larval release;
* :mod:`.simulate` — the pure, deterministic :func:`simulate` (exact earliest arrival);
* :mod:`.run` — the entries :func:`disperse` (one run, footprints to files) and
  :func:`connectivity` (the larval connectivity matrices);
* :mod:`.outputs` — RUN.nc, GeoTIFF and the summary (the maps of Fig 5.35-5.38 are in
  :mod:`featherstar.report.dispersal_maps`);
* :mod:`.scenario_files` — scenario files (TOML, sweeps); :mod:`.ensemble` — ensembles on
  dask.distributed (plan, executor, writer; :mod:`.cluster` — the dask client);
  :mod:`.comparison` — the comparison table; :mod:`.checkpoint` — run keys
  and resumable checkpoints; :mod:`.years` — the per-year table of a years sweep;
* :mod:`.lagrangian` — Lagrangian larval drift (field, engines, footprints, grid cross-check).

The face (``__all__``) is what a run needs: the scenario, :func:`simulate` and its outputs,
ensembles and their comparison, the drift-reachable habitat. The graphs, origins and run
keys are the engine's parts: import them from their modules (``featherstar.dispersal.graph``).
"""

from .cluster import dask_client
from .comparison import comparison_markdown, comparison_table
from .ensemble import run_ensemble, write_ensemble
from .env_compare import EnvironmentComparison, compare_environments
from .outputs import RunSummary, summarise, write_geotiff, write_run
from .reach import drift_reachable
from .run import ConnectivityResult, DisperseResult, connectivity, disperse
from .scenario import NAMED_ORIGINS, Scenario
from .scenario_files import expand_env_years, load_scenarios, thesis_scenarios_path
from .simulate import simulate
from .years import write_years_table, years_table

__all__ = [
    "ConnectivityResult",
    "DisperseResult",
    "EnvironmentComparison",
    "NAMED_ORIGINS",
    "RunSummary",
    "Scenario",
    "compare_environments",
    "comparison_markdown",
    "comparison_table",
    "connectivity",
    "dask_client",
    "disperse",
    "drift_reachable",
    "expand_env_years",
    "load_scenarios",
    "run_ensemble",
    "simulate",
    "summarise",
    "thesis_scenarios_path",
    "write_ensemble",
    "write_geotiff",
    "write_run",
    "write_years_table",
    "years_table",
]
