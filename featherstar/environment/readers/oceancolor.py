"""NASA OceanColor Level-3 mapped (L3m) NetCDF chlorophyll.

L3m files (e.g. ``AQUA_MODIS.20150101_20150131.L3m.MO.CHL.chlor_a.9km.nc``) are NetCDF-4 on
an equidistant cylindrical (plate carrée) grid with 1-D ``lat`` (decreasing, cell centres) and
``lon`` (−180…180), the variable ``chlor_a`` (mg m⁻³, fill −32767) and global attributes such
as ``time_coverage_start``, ``platform``, ``instrument`` and ``processing_version``. An
alternative to NEO for the ocean chlorophyll of thesis Sec 4.7.1.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import date_from_name, finish, geographic, open_netcdf, require_variables

__all__ = ["read_oceancolor_l3m"]


def read_oceancolor_l3m(path: PathLike, variable: str = "chlor_a") -> xr.DataArray:
    """Read an OceanColor L3m file as a DataArray ``(lat, lon)`` on EPSG:4326.

    Parameters
    ----------
    path : str or Path
        L3m NetCDF file.
    variable : str, default ``"chlor_a"``
        Mapped variable (mg m⁻³ for chlorophyll).

    Returns
    -------
    xarray.DataArray
        Values with NaN where fill, scalar ``time`` from ``time_coverage_start`` (or the file
        name), CF attributes and provenance.
    """
    path = Path(path)
    ds = open_netcdf(path, "oceancolor_l3m_chl")
    require_variables(ds, [variable, "lat", "lon"], source=path)
    da = ds[variable]
    if set(da.dims) != {"lat", "lon"}:
        raise InputError(f"expected dims (lat, lon), found {da.dims}", source=path,
                         variable=variable, fix="is this a Level-3 mapped (L3m) file?")
    da = da.transpose("lat", "lon").astype("float32")
    da = da.where(np.isfinite(da) & (da > -32767))
    if not np.isfinite(da.values).any():
        raise InputError("no valid pixel (all fill values)", source=path, variable=variable)
    da = geographic(da)
    start = ds.attrs.get("time_coverage_start")
    date = np.datetime64(str(start)[:10]) if start else date_from_name(path)
    if date is not None:
        da = da.assign_coords(time=date)
    version = str(ds.attrs.get("processing_version", ds.attrs.get("date_created", "unknown")))
    mission = f"{ds.attrs.get('platform', '')} {ds.attrs.get('instrument', '')}".strip()
    prov = provenance(f"NASA OceanColor L3m {mission} ({path.name})", version,
                      f"{variable}, fill -32767 -> NaN")
    units = ds[variable].attrs.get("units", "mg m^-3").replace("^", "")
    return finish(da, variable, units=units,
                  long_name=ds[variable].attrs.get("long_name", variable), prov=prov,
                  standard_name=ds[variable].attrs.get("standard_name"))
