"""Readers for the thesis's real datasets, and :func:`regrid_to` (thesis Sec 4.7).

Each reader returns xarray objects on the native grid with CF attributes, a CRS and a
``provenance`` attribute; :func:`regrid_to` brings them onto the model grid.

One module per family: :mod:`.bathymetry` (IBCSO v1/v2, GEBCO), :mod:`.gebco` (GEBCO's
global grid in windows), :mod:`.bedmachine`, :mod:`.neo` (NEO chlorophyll and cloud fraction),
:mod:`.oceancolor` (L3m chlorophyll), :mod:`.ncep` (NCEP/NCAR R1 cloud cover), :mod:`.giomas`
(sea-ice thickness), :mod:`.oscar` (surface currents), :mod:`.glorys` (the GLORYS12V1
bottom-layer current), :mod:`.icedrift` (NSIDC sea-ice motion),
:mod:`.cats2008` (tide model files for pyTMD), :mod:`.pop` (CCSM POP velocity of
libncarg-data) and :mod:`.ferret` (the ferret-datasets climatologies of
the offline default environment). Every problem with
an input raises :class:`featherstar.errors.InputError` naming the file, variable and fix.
"""

from __future__ import annotations

from ._common import (
    RESAMPLING,
    check_no_empty_months,
    check_positive_depth,
    open_netcdf,
    open_raster,
    pad_longitudes,
    regrid_to,
    require_file,
    require_variables,
)
from .bathymetry import depth_from_elevation, read_bathymetry_npz, read_gebco, read_ibcso
from .bedmachine import ice_shelf_mask, read_bedmachine
from .cats2008 import cats2008_model, find_cats2008
from .ferret import (
    FERRET_DATA,
    FERRET_FILES,
    FERRET_INSTALL,
    cloud_climatology,
    coads_ice_cover,
    ferret_paths,
    monthly_winds,
    read_etopo5,
    read_ferret,
)
from .gebco import gebco_on_grid
from .giomas import read_giomas, read_giomas_grid
from .glorys import GLORYS_DATASET_ID, GLORYS_DEPTHS, GLORYS_NAME, read_glorys_bottom
from .icedrift import read_nsidc_icemotion
from .ncep import NCEP_CLOUD_FILE, read_ncep_cloud_cover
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
    "FERRET_DATA",
    "FERRET_FILES",
    "FERRET_INSTALL",
    "NCEP_CLOUD_FILE",
    "GLORYS_DATASET_ID",
    "GLORYS_DEPTHS",
    "GLORYS_NAME",
    "NEO_CHL_PALETTE",
    "NEO_CLOUD_PALETTE",
    "POP_FILE",
    "POP_INSTALL",
    "RESAMPLING",
    "PaletteScale",
    "cats2008_model",
    "check_no_empty_months",
    "check_positive_depth",
    "cloud_climatology",
    "coads_ice_cover",
    "depth_from_elevation",
    "ferret_paths",
    "find_cats2008",
    "gebco_on_grid",
    "ice_shelf_mask",
    "open_netcdf",
    "monthly_winds",
    "open_raster",
    "pad_longitudes",
    "read_bathymetry_npz",
    "read_bedmachine",
    "read_etopo5",
    "read_ferret",
    "read_gebco",
    "read_giomas",
    "read_giomas_grid",
    "read_glorys_bottom",
    "read_ibcso",
    "read_neo_csv",
    "read_neo_geotiff",
    "read_ncep_cloud_cover",
    "read_neo_series",
    "read_nsidc_icemotion",
    "read_oceancolor_l3m",
    "read_oscar",
    "read_pop_velocity",
    "regrid_to",
    "require_file",
    "require_variables",
]
