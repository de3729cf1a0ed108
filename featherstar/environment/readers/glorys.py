"""CMEMS GLORYS12V1 monthly means: the current of the deepest valid level (the bottom layer).

GLORYS12V1 (product GLOBAL_MULTIYEAR_PHY_001_030, dataset
``cmems_mod_glo_phy_my_0.083deg_P1M-m``; Lellouche et al. 2021) is the Mercator/CMEMS
1/12° eddy-resolving reanalysis on 50 fixed z-levels (0.494 m … 5727.9 m). Its files hold
``uo``, ``vo`` (m s-1, ``eastward_sea_water_velocity`` / ``northward_sea_water_velocity``)
with dims ``(time, depth, latitude, longitude)``, latitude -80 … 90 and longitude
-180 … 179.917 at 1/12°, time the first day of each month, and no value below the seabed.
Two encodings exist and both are read (xarray applies the CF rules):

* ``copernicusmarine subset`` (the ARCO store): float32, ``_FillValue`` NaN, time in
  ``seconds since 1970-01-01``;
* the native files (``copernicusmarine get``): int16 packed with ``scale_factor``
  6.10370188951492e-4, ``add_offset`` 0, ``_FillValue`` -32767, time in
  ``hours since 1950-01-01``.

GLORYS has a bottom temperature (``bottomT``) but no bottom velocity, so the bottom layer is
built here: in every column and month the velocity of the deepest level where both ``uo``
and ``vo`` are valid, then the mean of those monthly vectors over the months asked for
(:func:`read_glorys_bottom`). Regridding and the rotation to grid axes are in
:mod:`featherstar.environment.bottom_currents`.

Reference
---------
Lellouche, J.-M. et al. (2021). The Copernicus Global 1/12° Oceanic and Sea Ice GLORYS12
Reanalysis. Front. Earth Sci. 9, 698876. E.U. Copernicus Marine Service Information,
doi:10.48670/moi-00021.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import geographic, open_netcdf, require_variables

__all__ = ["GLORYS_DATASET_ID", "GLORYS_DEPTHS", "GLORYS_NAME", "read_glorys_bottom"]

#: The CMEMS dataset of the monthly means (GLOBAL_MULTIYEAR_PHY_001_030).
GLORYS_DATASET_ID = "cmems_mod_glo_phy_my_0.083deg_P1M-m"
#: Catalogue name of the dataset (:mod:`featherstar.environment.catalog`).
GLORYS_NAME = "glorys12_monthly"
#: The 50 depth levels of GLORYS12V1, m (positive down).
GLORYS_DEPTHS = (
    0.494025, 1.541375, 2.645669, 3.819495, 5.078224, 6.440614, 7.92956, 9.572997, 11.405,
    13.46714, 15.81007, 18.49556, 21.59882, 25.21141, 29.44473, 34.43415, 40.34405, 47.37369,
    55.76429, 65.80727, 77.85385, 92.32607, 109.7293, 130.666, 155.8507, 186.1256, 222.4752,
    266.0403, 318.1274, 380.213, 453.9377, 541.0889, 643.5668, 763.3333, 902.3393, 1062.44,
    1245.291, 1452.251, 1684.284, 1941.893, 2225.078, 2533.336, 2865.703, 3220.82, 3597.032,
    3992.484, 4405.224, 4833.291, 5274.784, 5727.917,
)
_DIMS = ("time", "depth", "latitude", "longitude")
_UNITS = {"m s-1": 1.0, "m/s": 1.0, "m.s-1": 1.0, "m s**-1": 1.0, "cm s-1": 0.01,
          "cm/s": 0.01}


def _factor(da: xr.DataArray, path: Path) -> float:
    units = str(da.attrs.get("units", "m s-1")).strip().lower()
    if units not in _UNITS:
        raise InputError(f"units {units!r} (expected m s-1)", source=path, variable=str(da.name),
                         fix="is this the GLORYS12V1 uo/vo?")
    return _UNITS[units]


def _open(path: Path) -> xr.Dataset:
    ds = open_netcdf(path, GLORYS_NAME, decode_times=True)
    require_variables(ds, ["uo", "vo"], source=path)
    for name in ("uo", "vo"):
        dims = ds[name].dims
        if "time" not in dims and set(dims) == set(_DIMS[1:]):
            ds[name] = ds[name].expand_dims("time")
        if set(ds[name].dims) != set(_DIMS):
            raise InputError(f"dims {dims} (expected {_DIMS})", source=path, variable=name,
                             fix=f"expected the GLORYS12V1 layout of {GLORYS_DATASET_ID}")
    if "time" not in ds.coords:
        raise InputError("no time coordinate", source=path, variable="time",
                         fix=f"expected the monthly means of {GLORYS_DATASET_ID}")
    depth = np.asarray(ds["depth"].values, dtype=float)
    if depth.size == 0 or np.any(~np.isfinite(depth)) or np.any(depth < 0):
        raise InputError("depth levels must be finite and positive down", source=path,
                         variable="depth", fix="is this the GLORYS12V1 file?")
    return ds.sortby("depth")


def _months_wanted(times: np.ndarray, years: tuple[int, int] | None) -> np.ndarray:
    stamps = times.astype("datetime64[M]")
    if years is None:
        return np.ones(stamps.size, dtype=bool)
    year = stamps.astype("datetime64[Y]").astype(int) + 1970
    return (year >= years[0]) & (year <= years[1])


def read_glorys_bottom(paths: PathLike | Sequence[PathLike],
                       years: tuple[int, int] | None = None) -> xr.Dataset:
    """Mean current of the deepest valid level of GLORYS12V1 monthly means, east/north.

    Parameters
    ----------
    paths : path or sequence of paths
        NetCDF files of ``cmems_mod_glo_phy_my_0.083deg_P1M-m`` (``uo``, ``vo``; module
        docstring); months found twice are used once.
    years : (int, int), optional
        First and last year averaged; every month of them must be in the files. Default:
        every month of the files.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` (m s-1): in every column the velocity of the deepest level
        where both ``uo`` and ``vo`` are valid, averaged over the months (NaN on land);
        ``bottom_level_depth`` (m, depth of that level, from the last month) and
        ``bottom_months`` (number of months in the mean); dims ``(lat, lon)``, longitude in
        [-180, 180), latitude decreasing, CRS EPSG:4326, CF attributes and provenance.

    Raises
    ------
    InputError
        A file that is missing or not in the layout, wrong units, a month of *years* that no
        file holds, or no valid value at all.
    """
    files = [Path(p) for p in ([paths] if isinstance(paths, str | os.PathLike) else paths)]
    if not files:
        raise InputError("no GLORYS file given", variable="paths",
                         fix=f"download {GLORYS_DATASET_ID} (see `featherstar data list`)")
    seen: set = set()
    total = count = level = None
    lat = lon = None
    for path in files:
        ds = _open(path)
        with ds:
            uo, vo = ds["uo"].transpose(*_DIMS), ds["vo"].transpose(*_DIMS)
            fu, fv = _factor(uo, path), _factor(vo, path)
            if lat is None or lon is None or total is None or count is None:  # the first file
                lat, lon = ds["latitude"].values, ds["longitude"].values
                shape = (lat.size, lon.size)
                total, count = np.zeros((2, *shape)), np.zeros(shape, dtype=np.int64)
                level = np.full(shape, np.nan)
            elif not (np.array_equal(ds["latitude"].values, lat)
                      and np.array_equal(ds["longitude"].values, lon)):
                raise InputError("latitudes/longitudes differ from the first file's",
                                 source=path, variable="latitude",
                                 fix="download every year with the same subset box")
            times = np.asarray(ds["time"].values).astype("datetime64[M]")
            depth = np.asarray(ds["depth"].values, dtype=float)
            for t in np.flatnonzero(_months_wanted(times, years)):
                if times[t] in seen:
                    continue
                seen.add(times[t])
                ub = np.full(shape, np.nan)
                vb = np.full(shape, np.nan)
                zb = np.full(shape, np.nan)
                for k in range(depth.size):  # deeper valid levels overwrite shallower ones
                    u = np.asarray(uo[t, k].values, dtype=float) * fu
                    v = np.asarray(vo[t, k].values, dtype=float) * fv
                    ok = np.isfinite(u) & np.isfinite(v)
                    ub[ok], vb[ok], zb[ok] = u[ok], v[ok], depth[k]
                ok = np.isfinite(ub)
                total[0][ok] += ub[ok]
                total[1][ok] += vb[ok]
                count += ok
                level = zb
    if years is not None:
        want = np.arange(np.datetime64(f"{years[0]}-01"), np.datetime64(f"{years[1] + 1}-01"))
        missing = [str(m) for m in want if m not in seen]
        if missing:
            shown = ", ".join(missing[:6]) + (" …" if len(missing) > 6 else "")
            raise InputError(f"{len(missing)} month(s) of {years[0]}-{years[1]} in no file: "
                             f"{shown}", source=files[0].parent, variable="time",
                             fix=f"download {GLORYS_DATASET_ID} for those months (see "
                                 "`featherstar data list`) or build other --years")
    if not seen or count is None or total is None or not count.any():
        raise InputError("no valid uo/vo value in the months asked for", source=files[0],
                         variable="uo", fix="check the files and the years")
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    months = sorted(seen)
    prov = provenance(
        f"CMEMS GLORYS12V1 {GLORYS_DATASET_ID} ({', '.join(p.name for p in files[:3])}"
        f"{' …' if len(files) > 3 else ''})", f"{months[0]} … {months[-1]}",
        f"velocity of the deepest valid level of each column (the bottom layer; GLORYS has "
        f"no bottom velocity), mean of {len(months)} monthly means; E.U. Copernicus Marine "
        "Service Information, doi:10.48670/moi-00021")
    coords = {"lat": ("lat", np.asarray(lat, dtype=float)),
              "lon": ("lon", np.asarray(lon, dtype=float))}
    out = xr.Dataset({
        "u_east": (("lat", "lon"), mean[0], {
            "standard_name": "eastward_sea_water_velocity", "units": "m s-1",
            "long_name": "mean eastward current of the deepest valid level",
            "provenance": prov}),
        "v_north": (("lat", "lon"), mean[1], {
            "standard_name": "northward_sea_water_velocity", "units": "m s-1",
            "long_name": "mean northward current of the deepest valid level",
            "provenance": prov}),
        "bottom_level_depth": (("lat", "lon"), level, {
            "units": "m", "positive": "down", "provenance": prov,
            "long_name": "depth of the deepest valid GLORYS level"}),
        "bottom_months": (("lat", "lon"), count.astype(np.int32), {
            "units": "1", "long_name": "months in the mean", "provenance": prov}),
    }, coords=coords)
    out = geographic(out)
    out.attrs = {"source_files": ", ".join(p.name for p in files), "provenance": prov,
                 "months": f"{months[0]} … {months[-1]} ({len(months)})"}
    return out
