"""NCEP/NCAR Reanalysis 1 monthly total cloud cover (``tcdc.eatm.mon.mean.nc``).

The clouds of a real build since NASA NEO's retirement (Sept 2026): NOAA PSL distributes the
monthly means of the reanalysis's total cloud cover of the entire atmosphere as one open
NetCDF file, 1948 to the present, on the T62 Gaussian grid: ``tcdc(time, lat, lon)`` in %,
94 Gaussian latitudes from 88.542°N to 88.542°S, 192 longitudes 0–358.125°E every 1.875°,
``time`` in hours since 1800-01-01. It is a model diagnostic, not the MODIS retrieval the thesis
used (Sec 4.7.1); the provenance says so.

Reference
---------
Kalnay, E. et al. (1996). The NCEP/NCAR 40-year reanalysis project. Bull. Amer. Meteor. Soc.
77, 437–471.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import check_no_empty_months, finish, geographic, open_netcdf, require_variables

__all__ = ["NCEP_CLOUD_FILE", "read_ncep_cloud_cover"]

#: File name of the NCEP/NCAR R1 monthly total cloud cover at NOAA PSL.
NCEP_CLOUD_FILE = "tcdc.eatm.mon.mean.nc"


def read_ncep_cloud_cover(path: PathLike, years: tuple[int, int] | None = None
                          ) -> xr.DataArray:
    """Monthly cloud fraction (0–1) of NCEP/NCAR R1 on a regular lon/lat grid (EPSG:4326).

    Parameters
    ----------
    path : str or Path
        ``tcdc.eatm.mon.mean.nc``.
    years : (int, int), optional
        First and last year to keep (default all).

    Returns
    -------
    xarray.DataArray
        ``cloud_fraction`` (time, lat, lon), latitudes interpolated linearly from the Gaussian
        to an evenly spaced grid with the same end points (GDAL needs a regular grid; the
        Gaussian spacing departs from even by < 0.1 %), longitudes wrapped to [−180, 180).
    """
    path = Path(path)
    ds = open_netcdf(path, "ncep_cloud_cover")
    require_variables(ds, ["tcdc", "lat", "lon", "time"], source=path)
    da = ds["tcdc"]
    if da.dims != ("time", "lat", "lon"):
        raise InputError(f"expected dims (time, lat, lon), found {da.dims}", source=path,
                         variable="tcdc", fix="expected the PSL tcdc.eatm.mon.mean.nc")
    if years is not None:
        first, last = years
        keep = (da["time"].dt.year >= first) & (da["time"].dt.year <= last)
        da = da.isel(time=np.flatnonzero(keep.values))
        if da.sizes["time"] == 0:
            raise InputError(f"no month of {first}–{last} in the file", source=path,
                             variable="time", fix="download the current file again")
    units = str(da.attrs.get("units", "%")).strip()
    da = da.astype("float32").load()
    top = 100.0 if units == "%" else 1.0
    da = da.where((da >= 0) & (da <= top))
    if units == "%":
        da = da / 100.0
    lat = np.asarray(da["lat"].values, float)
    even = np.linspace(lat[0], lat[-1], lat.size)
    da = da.interp(lat=even)
    da = geographic(da)
    check_no_empty_months(da.rename("tcdc"), source=path)
    prov = provenance(f"NCEP/NCAR Reanalysis 1 total cloud cover ({path.name})",
                      str(ds.attrs.get("history", ""))[:40] or "R1",
                      "monthly mean tcdc (entire atmosphere) % -> fraction; Gaussian "
                      "latitudes interpolated to even spacing; a reanalysis diagnostic, not "
                      "the MODIS cloud fraction of the thesis")
    return finish(da, "cloud_fraction", units="1", long_name="total cloud fraction",
                  prov=prov, standard_name="cloud_area_fraction")
