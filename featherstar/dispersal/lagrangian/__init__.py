"""Lagrangian larval drift: field, engines, footprints and the grid cross-check (SPEC §9).

The grid engine (:func:`~featherstar.dispersal.simulate.drift_times`) moves larvae along the
8-neighbour drift graph: an edge i→j exists when the mean current carries a particle from
i's centre into j, and its time is L/u_a. This module integrates the same physics the
Lagrangian way — particles advected through the bilinearly interpolated current field — and
compares the two 75-day settlement footprints.

Engines
-------
``"parcels"``
    OceanParcels v4 (``parcels>=4``; Lange & van Sebille 2017, Delandmeter & van Sebille
    2019): a flat-mesh SGRID A-grid :class:`parcels.FieldSet` with the velocities on the cell
    centres, :class:`parcels.ParticleSet` and the :func:`parcels.kernels.AdvectionRK4` kernel
    with a fixed time step; particles that leave the grid are deleted by a kernel. Optional:
    it raises :class:`~featherstar.errors.InputError` when Parcels is not installed.
``"rk4"``
    The same classical fixed-step 4th-order Runge-Kutta scheme on the same bilinear field,
    vectorised with NumPy (no extra dependency; also the reference the Parcels run is checked
    against in the tests).

Common definitions (both engines)
---------------------------------
* **Field**: ``current_x``, ``current_y`` of ENV.nc (m s-1 along the EPSG:3031 grid axes,
  NaN/land = 0, as in :func:`~featherstar.dispersal.graph.edge_geometry`), multiplied by the
  point scale factor k of the polar stereographic projection (EPSG:3031 is conformal, k is
  0.973 at the pole and 1 at 71°S) so that grid coordinates advance at dx/dt = k·u: the
  particles travel true metres, as the geodesic edge lengths of the grid engine do. Values
  sit on the cell centres; the domain is the hull of the centres (a particle beyond it leaves
  the grid, and its track ends at its last recorded position inside, for both engines).
* **Release**: at the centre of every source cell, or on an n×n lattice of sub-cell centres
  (``particles_per_cell = n**2``), at t = 0, advected for ``pelagic_days``.
* **Land**: a particle that enters a land cell (``ocean`` False) is beached — its track ends
  there, like a deleted particle; the current itself is 0 on land.
* **Footprint** = the habitable cells *visited* along the tracks within the budget (not only
  the final positions), matching the grid engine's edges "drift carries a particle from i's
  centre into j": positions are recorded every ``record_interval`` and the straight segments
  between records are sampled at ≤ 1/4 cell, so no cell crossed is missed (up to corner
  cuts shorter than a quarter cell). The source cell is always in the footprint.

References
----------
Lange, M. & van Sebille, E. (2017) Parcels v0.9: prototyping a Lagrangian ocean analysis
framework for the petascale age. Geosci. Model Dev. 10, 4175-4186.
Delandmeter, P. & van Sebille, E. (2019) The Parcels v2.0 Lagrangian framework: new field
interpolation schemes. Geosci. Model Dev. 12, 3571-3584.
"""

from .cache import cached_footprints, footprint_cache_path, load_footprints, save_footprints
from .compare import DEFAULT_ORIGINS, compare_drift, jaccard, jaccard_within_one_cell
from .connectivity import (
    DEFAULT_PARTICLES,
    Footprints,
    footprint_targets,
    lagrangian_connectivity,
)
from .engines import ENGINES, advect_parcels, advect_rk4, parcels_version
from .field import LagrangianField, lagrangian_field, release_positions
from .footprints import lagrangian_footprints, visited_cells

__all__ = [
    "DEFAULT_ORIGINS",
    "DEFAULT_PARTICLES",
    "Footprints",
    "cached_footprints",
    "footprint_cache_path",
    "footprint_targets",
    "lagrangian_connectivity",
    "load_footprints",
    "save_footprints",
    "ENGINES",
    "LagrangianField",
    "advect_parcels",
    "advect_rk4",
    "compare_drift",
    "jaccard",
    "jaccard_within_one_cell",
    "lagrangian_field",
    "lagrangian_footprints",
    "parcels_version",
    "release_positions",
    "visited_cells",
]
