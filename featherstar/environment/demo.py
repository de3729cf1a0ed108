"""Old import path of the environment build (split into the modules below; kept for notebooks).

The build is now :mod:`.builder` (:func:`~.builder.build_environment`,
:func:`~.builder.demo_environment`, :func:`~.builder.real_environment`,
:func:`~.builder.assemble_environment`), its configuration :mod:`.config` (physics
:mod:`.defaults`), the offline default fields :mod:`.default_fields`, the real ones
:mod:`.real_fields`, the ferret-datasets readers :mod:`.readers.ferret` and the geostrophy
and Ekman physics :mod:`.currents`.
"""

from __future__ import annotations

from .builder import assemble_environment, build_environment, demo_environment, real_environment
from .config import BuildConfig
from .currents import (
    ekman_depth,
    ekman_layer_mean_drift,
    ekman_surface_drift,
    geostrophic_surface_current,
)
from .default_fields import demo_inputs, slope_current_overlay
from .defaults import FieldPhysics, parse_years
from .readers.ferret import FERRET_DATA, FERRET_FILES, FERRET_INSTALL, ferret_paths
from .real_fields import real_input_files

__all__ = [
    "BuildConfig",
    "FERRET_DATA",
    "FERRET_FILES",
    "FERRET_INSTALL",
    "assemble_environment",
    "build_environment",
    "demo_environment",
    "demo_inputs",
    "ekman_depth",
    "ekman_layer_mean_drift",
    "ekman_surface_drift",
    "FieldPhysics",
    "ferret_paths",
    "geostrophic_surface_current",
    "parse_years",
    "real_environment",
    "real_input_files",
    "slope_current_overlay",
]
