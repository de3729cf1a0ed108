"""OSCAR surface currents (NetCDF), versions 1 (third-degree) and 2.0.

The thesis averages monthly OSCAR currents and fills them under sea ice with ice drift
(Sec 4.7, 5.7; SPEC §8). Two layouts are read:

* OSCAR v1 (``oscar_vel2003.nc``, 1/3° or 1°): ``u``, ``v`` (m s⁻¹) with dims
  ``(time, depth, latitude, longitude)``, latitude decreasing from 80°N, longitude extended
  over 20–420°E (the first 20° repeated), time in days since 1992-10-05;
* OSCAR 2.0 (``oscar_currents_final_YYYYMMDD.nc``, 0.25°, daily): ``u``, ``v`` (and the
  geostrophic ``ug``, ``vg``) with dims ``(time, longitude, latitude)``, the coordinate values
  in ``lon(longitude)`` (0–359.75) and ``lat(latitude)`` (−89.75…89.75).

Both are returned as a Dataset of ``u_east``, ``v_north`` (m s⁻¹) with dims
``(time, lat, lon)``, longitude in [−180, 180), latitude decreasing, CRS EPSG:4326.

Reference
---------
Bonjean, F. & Lagerloef, G. S. E. (2002). Diagnostic model and analysis of the surface
currents in the tropical Pacific Ocean. J. Phys. Oceanogr. 32, 2938–2954.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import check_no_empty_months, geographic, open_netcdf, require_variables

__all__ = ["read_oscar"]


def _units_factor(da: xr.DataArray) -> float:
    units = str(da.attrs.get("units", "m/s")).lower().replace(" ", "")
    if units.startswith("cm"):
        return 0.01
    return 1.0


def _index_coordinates(ds: xr.Dataset) -> xr.Dataset:
    """Give ``latitude``/``longitude`` dims their values from ``lat``/``lon`` variables.

    OSCAR 2.0 files have the dims ``longitude``/``latitude`` without coordinate variables of
    those names, and the values in ``lon(longitude)``/``lat(latitude)``; OSCAR v1 has
    ``longitude(longitude)``/``latitude(latitude)``.
    """
    for dim, name in (("longitude", "lon"), ("latitude", "lat")):
        if dim in ds.dims and dim not in ds.variables and name in ds.variables \
                and ds[name].dims == (dim,):
            ds = ds.assign_coords({dim: ds[name].values}).drop_vars(name)
    return ds


def read_oscar(path: PathLike) -> xr.Dataset:
    """Read an OSCAR v1 or 2.0 file as east/north surface currents on EPSG:4326.

    Parameters
    ----------
    path : str or Path
        OSCAR NetCDF file.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` (m s⁻¹), dims ``(time, lat, lon)``; ``attrs['oscar_version']``
        is ``"1"`` or ``"2.0"``.
    """
    path = Path(path)
    ds = open_netcdf(path, "oscar_v2", decode_times=True)
    require_variables(ds, ["u", "v"], source=path)
    ds = _index_coordinates(ds)
    u, v = ds["u"], ds["v"]
    if u.dims != v.dims:
        raise InputError(f"u and v dims differ ({u.dims} vs {v.dims})", source=path,
                         variable="v")
    if "depth" in u.dims:
        u, v = u.isel(depth=0, drop=True), v.isel(depth=0, drop=True)
    rename = {d: n for d, n in (("latitude", "lat"), ("longitude", "lon")) if d in u.dims}
    u, v = u.rename(rename), v.rename(rename)
    for d in ("lat", "lon"):
        if d not in u.dims:
            raise InputError(f"no {d} dimension in u ({u.dims})", source=path, variable="u",
                             fix="expected the OSCAR v1 or 2.0 layout")
    v2 = "ug" in ds.variables or ds["u"].dims[-1] in ("latitude", "lat")
    version = "2.0" if v2 and "depth" not in ds["u"].dims else "1"
    if "time" not in u.dims:
        u, v = u.expand_dims("time"), v.expand_dims("time")
    u = u.transpose("time", "lat", "lon")
    v = v.transpose("time", "lat", "lon")
    out = xr.Dataset({"u_east": u * _units_factor(ds["u"]),
                      "v_north": v * _units_factor(ds["v"])})
    out = out.drop_vars([c for c in out.coords if c not in ("time", "lat", "lon")])
    out = geographic(out)
    check_no_empty_months(out["u_east"].rename("u"), source=path)
    prov = provenance(f"OSCAR v{version} ({path.name})",
                      str(ds.attrs.get("version", ds.attrs.get("date_created", version))),
                      "surface level; lon wrapped to [-180, 180)")
    for name, std, long in (("u_east", "eastward_sea_water_velocity", "eastward surface current"),
                            ("v_north", "northward_sea_water_velocity",
                             "northward surface current")):
        out[name].attrs = {"standard_name": std, "long_name": long, "units": "m s-1",
                           "provenance": prov}
    out.attrs = {"oscar_version": version, "source_file": path.name}
    return out.rio.write_crs("EPSG:4326")
