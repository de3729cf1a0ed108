r"""Surface currents on the polar-stereographic grid (thesis Sec 5.7, Fig 5.32; SPEC §8).

The thesis combines 192 monthly OSCAR surface currents (Bonjean & Lagerloef 2002) with sea-ice
drift where the satellite currents have gaps (under sea ice), averages the months and shows speed
and direction (Fig 5.32). The dispersal model needs the mean current in the axes of the EPSG:3031
grid, so the east/north components are rotated by the local grid convergence.

Conventions
-----------
* Inputs are monthly ``xarray.Dataset``\\ s on the target grid, dims ``(time, y, x)``, with the
  eastward and northward components (m s-1; ``cm s-1`` and ``km d-1`` are converted from their
  ``units`` attribute), NaN in gaps. A vector is valid only where both components are finite.
* Grid convergence ``gamma`` [rad] is that of :mod:`featherstar.environment.grid` (variable
  ``grid_convergence``): the counter-clockwise angle from grid +x to local east, which equals
  PROJ's ``Proj.get_factors(...).meridian_convergence`` (the clockwise angle from true north to
  grid north). Meridians of a polar stereographic projection are straight lines through the
  pole, so for EPSG:3031 (south pole, ``lon_0 = 0``) ``gamma = -lon`` exactly
  (:func:`convergence_from_longitude`); a vector of compass bearing ``b`` has grid bearing
  ``b - gamma``. Rotation uses :func:`featherstar.environment.grid.rotate_to_grid`.
* Output directions: ``current_direction`` in radians counter-clockwise from grid +x in
  (-pi, pi]; ``current_bearing`` in compass degrees clockwise from true north in [0, 360).

All functions are pure and vectorised; they work on NumPy- or dask-backed ``xarray`` objects
(only :func:`fill_with_ice_drift`'s check for empty months computes a small reduction).

References
----------
Bonjean, F. & Lagerloef, G. S. E. (2002). Diagnostic model and analysis of the surface currents
in the tropical Pacific Ocean. J. Phys. Oceanogr. 32, 2938-2954 (OSCAR).
Tschudi, M. et al. (2019). Polar Pathfinder Daily 25 km EASE-Grid Sea Ice Motion Vectors,
Version 4 (NSIDC-0116). NSIDC, Boulder (sea-ice drift).
Snyder, J. P. (1987). Map Projections - A Working Manual. USGS Prof. Paper 1395 (convergence).
"""

from .coast import (
    COASTAL_FULL_CELLS,
    COASTAL_WIDTH,
    coast_distance_of,
    coastal_boundary_weight,
    coastal_no_normal_flow,
    with_coastal_boundary,
)
from .ekman import ekman_depth, ekman_layer_mean_drift, ekman_surface_drift
from .geostrophy import geostrophic_surface_current
from .mean import (
    GRID_LON_0,
    MIN_MONTHS,
    SOURCE_FLAGS,
    angle_in_radians,
    convergence_from_longitude,
    convergence_on,
    currents_on_grid,
    fill_with_ice_drift,
    grid_angle_to_bearing,
    long_term_mean,
    mean_grid_currents,
    speed_and_direction,
)

__all__ = [
    "COASTAL_FULL_CELLS",
    "COASTAL_WIDTH",
    "GRID_LON_0",
    "MIN_MONTHS",
    "SOURCE_FLAGS",
    "angle_in_radians",
    "coast_distance_of",
    "coastal_boundary_weight",
    "coastal_no_normal_flow",
    "convergence_from_longitude",
    "convergence_on",
    "currents_on_grid",
    "ekman_depth",
    "ekman_layer_mean_drift",
    "ekman_surface_drift",
    "fill_with_ice_drift",
    "geostrophic_surface_current",
    "grid_angle_to_bearing",
    "long_term_mean",
    "mean_grid_currents",
    "speed_and_direction",
    "with_coastal_boundary",
]
