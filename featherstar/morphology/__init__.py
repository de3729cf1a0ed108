"""Virtual crinoid built from morphological regressions (thesis Sec 4.1, 5.1; SPEC §2)."""

from .crinoid import VirtualCrinoid, brachial_dimensions, cylinder_volume, virtual_crinoid
from .species import PRESETS, Species, load_species, species_from_dict

__all__ = [
    "PRESETS",
    "Species",
    "VirtualCrinoid",
    "brachial_dimensions",
    "cylinder_volume",
    "load_species",
    "species_from_dict",
    "virtual_crinoid",
]
