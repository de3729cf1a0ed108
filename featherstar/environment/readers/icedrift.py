"""Sea-ice drift: NSIDC Polar Pathfinder Daily 25 km EASE-Grid Sea Ice Motion Vectors (v4).

Used to fill the OSCAR currents under sea ice (thesis Sec 5.7; SPEC §8). The yearly files
``icemotion_daily_sh_25km_YYYY0101_YYYY1231_v4.1.nc`` hold ``u``, ``v`` (cm s⁻¹) with dims
``(time, y, x)`` on the Southern-Hemisphere EASE grid (321 × 321 cells of 25 km), 2-D
``latitude``/``longitude`` and a CF grid-mapping variable ``crs``. The components are along the
grid's +x and +y axes, not east/north: they are rotated with the grid convergence of the
file's own CRS (:func:`..grid.convergence_angle`).

Reference
---------
Tschudi, M., Meier, W. N., Stewart, J. S., Fowler, C. & Maslanik, J. (2019). Polar Pathfinder
Daily 25 km EASE-Grid Sea Ice Motion Vectors, Version 4. NSIDC-0116, doi:10.5067/INAWUWO7QH7B
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyproj
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import convergence_angle, provenance, rotate_from_grid
from ._common import open_netcdf, require_variables

__all__ = ["EASE_SOUTH_CRS", "read_nsidc_icemotion"]

#: Original EASE-Grid South (Lambert azimuthal equal-area on the 6 371 228 m sphere), the
#: grid of NSIDC-0116 v4, used when the file carries no grid mapping.
EASE_SOUTH_CRS = "EPSG:3409"


def _crs(ds: xr.Dataset, name: str) -> pyproj.CRS:
    gm = ds[name].attrs.get("grid_mapping", "crs")
    if gm in ds.variables and ds[gm].attrs:
        attrs = ds[gm].attrs
        for key in ("crs_wkt", "spatial_ref", "proj4text", "srid"):
            if key in attrs:
                text = str(attrs[key])
                for candidate in (text, text.replace("urn:ogc:def:crs:", "").replace("::", ":")):
                    try:
                        return pyproj.CRS.from_user_input(candidate)
                    except pyproj.exceptions.CRSError:
                        pass
        try:
            return pyproj.CRS.from_cf(attrs)
        except (pyproj.exceptions.CRSError, KeyError):
            pass
    return pyproj.CRS.from_user_input(EASE_SOUTH_CRS)


def read_nsidc_icemotion(path: PathLike) -> xr.Dataset:
    """Read NSIDC-0116 v4 daily sea-ice motion as east/north drift (m s⁻¹).

    Parameters
    ----------
    path : str or Path
        Yearly NetCDF file.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` (m s⁻¹), dims ``(time, y, x)`` on the native EASE grid (CRS
        written), 2-D ``lon``/``lat``.
    """
    path = Path(path)
    ds = open_netcdf(path, "nsidc_icemotion")
    require_variables(ds, ["u", "v", "x", "y"], source=path)
    crs = _crs(ds, "u")
    u, v = ds["u"], ds["v"]
    if "time" not in u.dims:
        u, v = u.expand_dims("time"), v.expand_dims("time")
    u, v = u.transpose("time", "y", "x"), v.transpose("time", "y", "x")
    scale = 0.01 if str(ds["u"].attrs.get("units", "cm/s")).lower().startswith("cm") else 1.0
    x, y = ds["x"].values.astype(float), ds["y"].values.astype(float)
    if str(ds["x"].attrs.get("units", "m")).lower().startswith("k"):  # km in older files
        x, y = x * 1000.0, y * 1000.0
    xx, yy = np.meshgrid(x, y)
    gamma = convergence_angle(crs, xx, yy)
    ue, vn = rotate_from_grid(u.values * scale, v.values * scale, gamma)
    if not np.isfinite(ue).any():
        raise InputError("u is NaN everywhere", source=path, variable="u")
    to_geo = pyproj.Transformer.from_crs(crs, crs.geodetic_crs, always_xy=True)
    lon, lat = to_geo.transform(xx, yy)
    coords = {"time": u["time"].values, "y": y, "x": x, "lon": (("y", "x"), lon),
              "lat": (("y", "x"), lat)}
    prov = provenance(f"NSIDC-0116 Polar Pathfinder ice motion ({path.name})",
                      str(ds.attrs.get("version", ds.attrs.get("product_version", "4"))),
                      "cm/s -> m/s; grid components rotated to east/north")
    out = xr.Dataset(
        {"u_east": (("time", "y", "x"), ue.astype("float32"), {
            "long_name": "eastward sea-ice drift", "units": "m s-1",
            "standard_name": "eastward_sea_ice_velocity", "provenance": prov}),
         "v_north": (("time", "y", "x"), vn.astype("float32"), {
            "long_name": "northward sea-ice drift", "units": "m s-1",
            "standard_name": "northward_sea_ice_velocity", "provenance": prov})},
        coords=coords,
    )
    return out.rio.write_crs(crs)
