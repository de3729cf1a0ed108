"""GIOMAS monthly sea-ice thickness (Zhang & Rothrock 2003) on its curvilinear grid.

The thesis uses GIOMAS monthly effective ice thickness for 2003–2018, trimmed to 60°S and
reprojected to EPSG:3031 with GDAL (Sec 4.7.1). The Polar Science Center distributes it as

* yearly binary files ``heff.H{YYYY}`` (optionally gzipped): headerless 32-bit floats,
  little-endian, 12 months × ny × nx (nx = 360 fastest, ny = 276), effective thickness in m;
* a text grid file (``grid.dat``) with the 2-D longitudes followed by the 2-D latitudes of the
  scalar points, whitespace-separated, ``nx`` fastest;
* or NetCDF (``heff.HYYYY.nc``, optionally gzipped): ``heff(n, j, i)`` with no time variable,
  1-D ``year(n)`` and ``month(n)`` giving the dates, and 2-D ``lon_scaler``/``lat_scaler``.

The readers return ``sea_ice_thickness`` with dims ``(time, j, i)`` and 2-D ``lon``/``lat``
coordinates; :func:`..regrid_to` interpolates it to the model grid.

Reference
---------
Zhang, J. & Rothrock, D. A. (2003). Modeling global sea ice with a thickness and enthalpy
distribution model in generalized curvilinear coordinates. Mon. Wea. Rev. 131, 845–861.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import FloatArray, PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import open_netcdf, read_bytes, require_file

__all__ = ["GIOMAS_SHAPE", "read_giomas", "read_giomas_grid"]

#: (ny, nx) of the GIOMAS scalar grid.
GIOMAS_SHAPE = (276, 360)


def read_giomas_grid(path: PathLike, shape: tuple[int, int] = GIOMAS_SHAPE
                     ) -> tuple[FloatArray, FloatArray]:
    """2-D longitudes and latitudes (degrees) from a GIOMAS text grid file."""
    path = require_file(path, "giomas")
    text = read_bytes(path, "GIOMAS").decode("ascii", errors="replace")
    try:
        values = np.array(text.split(), dtype=float)
    except ValueError:
        raise InputError("grid file is not a list of numbers", source=path,
                         fix="expected the GIOMAS grid.dat (lon then lat)") from None
    n = shape[0] * shape[1]
    if values.size < 2 * n:
        raise InputError(f"grid file has {values.size} numbers, expected {2 * n} for {shape}",
                         source=path, fix="pass shape=(ny, nx) of the grid")
    lon = values[:n].reshape(shape)
    lat = values[n : 2 * n].reshape(shape)
    if np.nanmax(np.abs(lat)) > 90.0:
        raise InputError("latitudes beyond ±90°", source=path, variable="lat")
    return lon, lat


def _finish(heff: np.ndarray, lon: np.ndarray, lat: np.ndarray, times: np.ndarray, path: Path,
            how: str) -> xr.DataArray:
    heff = np.where(np.isfinite(heff) & (heff >= 0) & (heff < 100), heff, np.nan)
    da = xr.DataArray(
        heff.astype("float32"), dims=("time", "j", "i"),
        coords={"time": times, "lon": (("j", "i"), lon), "lat": (("j", "i"), lat)},
        name="sea_ice_thickness",
    )
    empty = [str(t)[:7] for t, ok in zip(times, np.isfinite(heff).any(axis=(1, 2)), strict=True)
             if not ok]
    if empty:
        raise InputError(f"month(s) with no valid value: {', '.join(empty)}", source=path,
                         variable="heff", fix="check the file; GIOMAS has data every month")
    da.attrs = {
        "standard_name": "sea_ice_thickness", "units": "m",
        "long_name": "GIOMAS effective sea-ice thickness (volume per area)",
        "provenance": provenance(f"GIOMAS ({path.name})", str(times[0])[:4], how),
    }
    da["lon"].attrs = {"standard_name": "longitude", "units": "degrees_east"}
    da["lat"].attrs = {"standard_name": "latitude", "units": "degrees_north"}
    return da


def _is_netcdf(path: Path) -> bool:
    name = path.name.lower().removesuffix(".gz")
    return name.endswith((".nc", ".nc4"))


def _year_from_name(path: Path) -> int | None:
    """Year of ``heff.HYYYY[.nc][.gz]`` (None when the name has none)."""
    match = re.search(r"\.H((?:19|20)\d\d)(?!\d)", path.name)
    return int(match.group(1)) if match else None


def _netcdf_times(ds: xr.Dataset, name: str, n: int, path: Path, year: int | None
                  ) -> np.ndarray:
    """Month dates of the *n* steps of GIOMAS ``heff``.

    The PSC NetCDF files (``heff.HYYYY.nc``) carry ``heff(n, j, i)`` with no time variable
    but 1-D ``year`` and ``month`` along ``n``; those give the dates. Failing them, a decoded
    ``time`` coordinate, else the year of the argument or of the file name with months 1…n.
    """
    step = ds[name].dims[0]
    if "year" in ds.variables and "month" in ds.variables:
        years = np.asarray(ds["year"].values).astype(int).ravel()
        months = np.asarray(ds["month"].values).astype(int).ravel()
        if years.size == n and months.size == n and ((months >= 1) & (months <= 12)).all():
            return np.array([np.datetime64(f"{y:04d}-{m:02d}-01") for y, m in
                             zip(years, months, strict=True)])
    if step in ds.coords and np.issubdtype(ds[step].dtype, np.datetime64):
        return ds[step].values
    year = year if year is not None else _year_from_name(path)
    if year is None:
        raise InputError(f"no dates: no year/month variables along '{step}' and no year in "
                         "the file name", source=path, variable="year",
                         fix="pass year=YYYY or keep the name heff.HYYYY.nc")
    if n > 12:
        raise InputError(f"{n} steps along '{step}' for one year", source=path,
                         variable=name, fix="expected 12 months (or pass year/month vars)")
    return np.array([np.datetime64(f"{year}-{m + 1:02d}-01") for m in range(n)])


def _read_giomas_netcdf(path: Path, year: int | None) -> xr.DataArray:
    """GIOMAS NetCDF (``heff.HYYYY.nc``, or gzip'd ``.nc.gz``) as ``sea_ice_thickness``."""
    if path.suffix == ".gz":
        with tempfile.TemporaryDirectory() as tmp:
            plain = Path(tmp) / path.name.removesuffix(".gz")
            plain.write_bytes(read_bytes(path, "GIOMAS"))
            with open_netcdf(plain, "giomas") as ds:
                return _giomas_from_dataset(ds.load(), path, year)
    with open_netcdf(path, "giomas") as ds:
        return _giomas_from_dataset(ds.load(), path, year)


def _giomas_from_dataset(ds: xr.Dataset, path: Path, year: int | None) -> xr.DataArray:
    name = next((v for v in ("heff", "sea_ice_thickness", "hi") if v in ds), None)
    lon = next((v for v in ("lon_scaler", "lon", "longitude") if v in ds.variables), None)
    lat = next((v for v in ("lat_scaler", "lat", "latitude") if v in ds.variables), None)
    if name is None or lon is None or lat is None:
        missing = "heff" if name is None else "lon_scaler" if lon is None else "lat_scaler"
        raise InputError("variable missing", source=path, variable=missing,
                         fix="expected GIOMAS heff with 2-D lon_scaler/lat_scaler")
    da = ds[name]
    if da.ndim == 2:
        da = da.expand_dims("n")
    times = _netcdf_times(ds, name, da.shape[0], path, year)
    return _finish(da.values.astype(float), ds[lon].values, ds[lat].values, times, path,
                   f"NetCDF variable {name}")


def read_giomas(path: PathLike, grid_file: PathLike | None = None, year: int | None = None,
                shape: tuple[int, int] = GIOMAS_SHAPE) -> xr.DataArray:
    """Read a year of GIOMAS monthly ice thickness (binary ``heff.HYYYY[.gz]`` or NetCDF).

    Parameters
    ----------
    path : str or Path
        Binary (``heff.HYYYY[.gz]``) or NetCDF (``heff.HYYYY.nc[.gz]``) file.
    grid_file : str or Path, optional
        Text grid file, required for the binary format.
    year : int, optional
        Year of the file; parsed from ``heff.HYYYY`` when omitted (a NetCDF file with
        ``year``/``month`` variables takes its dates from them).
    shape : (int, int)
        (ny, nx) of the grid.

    Returns
    -------
    xarray.DataArray
        ``sea_ice_thickness`` (m), dims ``(time, j, i)``, 2-D ``lon``/``lat``.
    """
    path = require_file(Path(path), "giomas")
    if _is_netcdf(path):
        return _read_giomas_netcdf(path, year)
    if grid_file is None:
        raise InputError("the binary GIOMAS format needs its grid file", source=path,
                         variable="grid_file", fix="pass grid_file='grid.dat'")
    lon, lat = read_giomas_grid(grid_file, shape)
    raw = read_bytes(path, "GIOMAS")
    n = shape[0] * shape[1] * 4
    if len(raw) == 0 or len(raw) % n:
        raise InputError(f"size {len(raw)} bytes is not a whole number of {shape} float32 "
                         "months", source=path, variable="heff",
                         fix="truncated download or another grid: fetch it again")
    months = len(raw) // n
    heff = np.frombuffer(raw, dtype="<f4").reshape(months, *shape).astype(float)
    finite = heff[np.isfinite(heff)]
    if finite.size and np.nanmax(np.abs(finite)) > 1e6:  # not little-endian: try big-endian
        heff = np.frombuffer(raw, dtype=">f4").reshape(months, *shape).astype(float)
    year = year if year is not None else _year_from_name(path)
    if year is None:
        raise InputError("no year in the file name", source=path, variable="year",
                         fix="pass year=YYYY or keep the name heff.HYYYY")
    times = np.array([np.datetime64(f"{year}-{m + 1:02d}-01") for m in range(months)])
    return _finish(heff, lon, lat, times, path, "binary float32, 12 months x ny x nx")
