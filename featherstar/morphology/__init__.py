"""Virtual crinoid built from morphological regressions (thesis Sec 4.1, 5.1; SPEC §2)."""

from .crinoid import VirtualCrinoid, brachial_dimensions, cylinder_volume, virtual_crinoid
from .species import (
    PRESETS,
    Species,
    SwimPerformance,
    load_species,
    performance_from_dict,
    species_from_dict,
    species_toml_with_performance,
    write_species_with_performance,
)

__all__ = [
    "PRESETS",
    "Species",
    "SwimPerformance",
    "VirtualCrinoid",
    "brachial_dimensions",
    "cylinder_volume",
    "load_species",
    "performance_from_dict",
    "species_from_dict",
    "species_toml_with_performance",
    "virtual_crinoid",
    "write_species_with_performance",
]
