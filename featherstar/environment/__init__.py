"""Southern Ocean environment on the model grid (thesis Sec 4.7, 5.7; SPEC §8).

The public face: the builders (:func:`build_environment` with a per-field
:class:`EnvironmentSources`, :func:`demo_environment`, :func:`real_environment`; one
configuration per build :class:`BuildConfig` with its physics :class:`FieldPhysics`, TOML
:meth:`BuildConfig.from_toml` / :func:`load_sources`) and the ENV.nc contract
(:func:`open_environment`, :func:`load_environment`, :func:`validate_environment`,
:func:`environment_info`, :func:`write_environment`) and the model grid
(:func:`polar_stereographic_grid`, :data:`GRID_CRS`) and the what-if environments
(:class:`Perturbation`, :func:`perturb_environment`). Behind it: the grid helpers
(:mod:`.grid`), one reader per dataset (:mod:`.readers`) and their catalogue
(:mod:`.catalog`), the models in their topic modules (light, production, food, currents,
tides), the offline default fields (:mod:`.default_fields`), the real ones
(:mod:`.real_fields`) and the chain (:mod:`.builder`).
"""

from .builder import build_environment, demo_environment, real_environment
from .config import BuildConfig, load_sources
from .contract import (
    ENV_REQUIRED_VARIABLES,
    environment_info,
    load_environment,
    open_environment,
    validate_environment,
    write_environment,
)
from .defaults import FieldPhysics
from .grid import GRID_CRS, polar_stereographic_grid
from .perturbation import Perturbation
from .sources import EnvironmentSources
from .whatif import perturb_environment

__all__ = [
    "ENV_REQUIRED_VARIABLES",
    "GRID_CRS",
    "BuildConfig",
    "EnvironmentSources",
    "FieldPhysics",
    "Perturbation",
    "build_environment",
    "demo_environment",
    "environment_info",
    "load_environment",
    "load_sources",
    "open_environment",
    "perturb_environment",
    "polar_stereographic_grid",
    "real_environment",
    "validate_environment",
    "write_environment",
]
