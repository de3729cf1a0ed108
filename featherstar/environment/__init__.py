"""Southern Ocean environment on the model grid (thesis Sec 4.7, 5.7; SPEC §8).

The grid (:mod:`.grid`), readers for the thesis's real datasets (:mod:`.readers`) and the
catalogue of those datasets with their download (:mod:`.catalog`). Light, production, food,
currents and tides live in their own modules of this package.
"""

from .grid import (
    DEFAULT_HALF_WIDTH,
    DEFAULT_RESOLUTION,
    GRID_CRS,
    check_grid,
    convergence_angle,
    polar_stereographic_grid,
    provenance,
    rotate_from_grid,
    rotate_to_grid,
    write_netcdf,
)

__all__ = [
    "DEFAULT_HALF_WIDTH",
    "DEFAULT_RESOLUTION",
    "GRID_CRS",
    "check_grid",
    "convergence_angle",
    "polar_stereographic_grid",
    "provenance",
    "rotate_from_grid",
    "rotate_to_grid",
    "write_netcdf",
]
