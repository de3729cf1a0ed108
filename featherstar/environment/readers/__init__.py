"""Readers for the thesis's real datasets, each returning xarray objects on the native grid
with CF attributes, a CRS and a ``provenance`` attribute, and :func:`regrid_to` to bring them
onto the model grid (thesis Sec 4.7).

One module per family: :mod:`.bathymetry` (IBCSO v1/v2, GEBCO), :mod:`.bedmachine`,
:mod:`.neo` (NEO chlorophyll and cloud fraction), :mod:`.oceancolor` (L3m chlorophyll),
:mod:`.giomas` (sea-ice thickness), :mod:`.oscar` (surface currents), :mod:`.icedrift`
(NSIDC sea-ice motion) and :mod:`.cats2008` (tide model files for pyTMD). Every problem with
an input raises :class:`featherstar.errors.InputError` naming the file, variable and fix.
"""

from ._common import (
    RESAMPLING,
    check_no_empty_months,
    check_positive_depth,
    open_netcdf,
    open_raster,
    regrid_to,
    require_file,
    require_variables,
)
from .bathymetry import depth_from_elevation, read_bathymetry_npz, read_gebco, read_ibcso
from .bedmachine import ice_shelf_mask, read_bedmachine
from .cats2008 import cats2008_model, find_cats2008
from .giomas import read_giomas, read_giomas_grid
from .icedrift import read_nsidc_icemotion
from .neo import (
    NEO_CHL_PALETTE,
    NEO_CLOUD_PALETTE,
    PaletteScale,
    read_neo_csv,
    read_neo_geotiff,
    read_neo_series,
)
from .oceancolor import read_oceancolor_l3m
from .oscar import read_oscar
from .pop import POP_FILE, POP_INSTALL, read_pop_velocity

__all__ = [
    "NEO_CHL_PALETTE",
    "NEO_CLOUD_PALETTE",
    "POP_FILE",
    "POP_INSTALL",
    "RESAMPLING",
    "PaletteScale",
    "cats2008_model",
    "check_no_empty_months",
    "check_positive_depth",
    "depth_from_elevation",
    "find_cats2008",
    "ice_shelf_mask",
    "open_netcdf",
    "open_raster",
    "read_bathymetry_npz",
    "read_bedmachine",
    "read_gebco",
    "read_giomas",
    "read_giomas_grid",
    "read_ibcso",
    "read_neo_csv",
    "read_neo_geotiff",
    "read_neo_series",
    "read_nsidc_icemotion",
    "read_oceancolor_l3m",
    "read_oscar",
    "read_pop_velocity",
    "regrid_to",
    "require_file",
    "require_variables",
]
