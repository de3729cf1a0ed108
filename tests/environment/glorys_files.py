"""Small files in the exact layout of CMEMS GLORYS12V1 monthly means (uo, vo).

``cmems_mod_glo_phy_my_0.083deg_P1M-m``: dims ``(time, depth, latitude, longitude)``, the
50 real depth levels, 1/12° latitude/longitude (latitude from -80, longitude from -180),
time on the first of each month, nothing below the seabed. ``encoding="subset"`` is what
``copernicusmarine subset`` writes (float32, ``_FillValue`` NaN, seconds since 1970),
``"native"`` the original files (int16 with ``scale_factor`` 6.10370188951492e-4,
``add_offset`` 0, ``_FillValue`` -32767, hours since 1950-01-01).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from featherstar.environment.readers.glorys import GLORYS_DEPTHS

STEP = 1.0 / 12.0
SCALE = 6.10370188951492e-04
FILL = -32767


def axis(first: float, n: int) -> np.ndarray:
    """*n* values of a GLORYS axis from *first* at 1/12° (float32 like the files)."""
    return (first + STEP * np.arange(n)).astype(np.float32)


def write_glorys(path, u, v, *, lat, lon, months, encoding="subset"):
    """Write *u*, *v* (time, depth, lat, lon; NaN below the seabed) in the GLORYS layout."""
    time = pd.DatetimeIndex(months)
    depth = np.asarray(GLORYS_DEPTHS, dtype=np.float32)
    coords = {
        "time": ("time", time, {"standard_name": "time", "long_name": "Time", "axis": "T"}),
        "depth": ("depth", depth, {"standard_name": "depth", "long_name": "Depth",
                                   "units": "m", "positive": "down", "axis": "Z"}),
        "latitude": ("latitude", np.asarray(lat, np.float32), {
            "standard_name": "latitude", "long_name": "Latitude", "units": "degrees_north",
            "axis": "Y"}),
        "longitude": ("longitude", np.asarray(lon, np.float32), {
            "standard_name": "longitude", "long_name": "Longitude", "units": "degrees_east",
            "axis": "X"}),
    }
    dims = ("time", "depth", "latitude", "longitude")
    ds = xr.Dataset({
        "uo": (dims, np.asarray(u, np.float32), {
            "standard_name": "eastward_sea_water_velocity", "long_name": "Eastward velocity",
            "units": "m s-1", "unit_long": "Meters per second", "valid_min": -3123,
            "valid_max": 4314, "cell_methods": "area: mean"}),
        "vo": (dims, np.asarray(v, np.float32), {
            "standard_name": "northward_sea_water_velocity", "long_name": "Northward velocity",
            "units": "m s-1", "unit_long": "Meters per second", "valid_min": -3680,
            "valid_max": 3639, "cell_methods": "area: mean"}),
    }, coords=coords, attrs={"title": "Monthly mean fields for product "
                                      "GLOBAL_MULTIYEAR_PHY_001_030",
                             "institution": "Mercator Ocean International",
                             "source": "MERCATOR GLORYS12V1", "Conventions": "CF-1.4",
                             "references": "http://www.mercator-ocean.eu"})
    if encoding == "native":
        for name in ("uo", "vo"):
            del ds[name].attrs["valid_min"], ds[name].attrs["valid_max"]
        enc = {n: {"dtype": "int16", "scale_factor": SCALE, "add_offset": 0.0,
                   "_FillValue": np.int16(FILL), "zlib": True} for n in ("uo", "vo")}
        enc["time"] = {"units": "hours since 1950-01-01", "calendar": "gregorian",
                       "dtype": "float64"}
    else:
        for name in ("uo", "vo"):
            del ds[name].attrs["valid_min"], ds[name].attrs["valid_max"]
        enc = {n: {"dtype": "float32", "_FillValue": np.float32(np.nan), "zlib": True}
               for n in ("uo", "vo")}
        enc["time"] = {"units": "seconds since 1970-01-01 00:00:00", "calendar": "gregorian",
                       "dtype": "float64"}
    ds.to_netcdf(path, encoding=enc)
    return path


def columns(levels: np.ndarray, value_above: float, value_bottom: float,
            n_time: int = 1) -> np.ndarray:
    """(time, depth, lat, lon) profiles: *value_bottom* at the deepest valid level of each
    column (``levels`` valid levels, 0: land), *value_above* above it, NaN below."""
    levels = np.asarray(levels)
    k = np.arange(len(GLORYS_DEPTHS))[:, None, None]
    out = np.where(k < levels - 1, value_above, value_bottom).astype(float)
    out = np.where(k < levels, out, np.nan)
    return np.broadcast_to(out, (n_time, *out.shape)).copy()
