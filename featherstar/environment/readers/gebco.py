"""GEBCO's global 15-arc-second grid onto the model grid, in longitude sectors.

``GEBCO_2024.nc`` holds ``elevation(lat, lon)`` int16, 43 200 × 86 400 (7.5 GB as int16, 15 GB
as float32), latitudes increasing from 89.998°S, longitudes from 179.998°W, pixel-registered.
Loading it whole, as :func:`.bathymetry.read_gebco` does for small grids, is not possible on
an ordinary machine, and a global lon/lat grid warped without columns beyond ±180° leaves a
line of edge values along the antimeridian (a land wall across the Ross Sea).

:func:`gebco_on_grid` therefore reads, lazily through xarray, only the rows south of the model
grid's northern edge, in longitude sectors each padded on both sides (the sector over 180° is
read from both ends of the file and made continuous), warps each sector onto the grid and keeps
each grid cell from the sector whose core holds its longitude. A sector of 45° plus 2 × 10° of
pad south of 48°S is ≈ 160 M cells, 0.3 GB int16 and 0.6 GB float32.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import finish, first_variable, open_netcdf, regrid_to

__all__ = ["gebco_on_grid"]


def _columns(lon: np.ndarray, west: float, east: float) -> tuple[np.ndarray, np.ndarray]:
    """Columns of *lon* (sorted, in [−180, 180)) within [west, east), in that order.

    Returns their indices and their longitudes made continuous across ±180°.
    """
    shifted = ((lon - west) % 360.0) + west  # every longitude in [west, west + 360)
    inside = np.flatnonzero(shifted < east)
    order = np.argsort(shifted[inside], kind="stable")
    return inside[order], shifted[inside][order]


def _read_window(da: xr.DataArray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """``da[rows][:, cols]`` as float32, read from the file one contiguous run at a time.

    The runs of *cols* are read in their order (the sector over 180° is the file's east end
    then its west end), so only the rows need reordering.
    """
    def runs(idx: np.ndarray) -> list[np.ndarray]:
        return np.split(idx, np.flatnonzero(np.diff(idx) != 1) + 1)

    blocks = []
    for r in runs(np.sort(rows)):
        line = [da.isel(lat=slice(int(r[0]), int(r[-1]) + 1),
                        lon=slice(int(c[0]), int(c[-1]) + 1)).values.astype("float32")
                for c in runs(cols)]
        blocks.append(np.concatenate(line, axis=1))
    window = np.concatenate(blocks, axis=0)  # rows sorted, columns in the order of cols
    return window[np.searchsorted(np.sort(rows), rows)]


def gebco_on_grid(path: PathLike, grid: xr.Dataset, method: str = "cubic", *,
                  sector: float = 45.0, pad: float = 10.0, margin: float = 1.0
                  ) -> xr.DataArray:
    """GEBCO elevation (m, positive up) regridded onto *grid* without loading the globe.

    Parameters
    ----------
    path : str or Path
        GEBCO NetCDF grid (``GEBCO_2024.nc``: ``elevation(lat, lon)``, 1-D ``lat``, ``lon``).
    grid : xarray.Dataset
        Model grid (:func:`..grid.polar_stereographic_grid`) with 2-D ``lon``/``lat``.
    method : str, default "cubic"
        Resampling of :func:`..readers.regrid_to` (the thesis: cubic, Sec 4.7).
    sector : float, default 45
        Longitude width (degrees) of each sector; must divide 360.
    pad : float, default 10
        Longitude (degrees) read beyond each side of a sector (GDAL widens its kernels to the
        destination cell when downsampling: ≈ 10° for a 250 km cell at 78°S).
    margin : float, default 1
        Latitude (degrees) read north of the grid's northernmost cell centre.

    Returns
    -------
    xarray.DataArray
        ``elevation`` on *grid* (dims ``y``, ``x``) with provenance.
    """
    path = Path(path)
    if 360.0 % sector:
        raise InputError(f"sector {sector}° does not divide 360°", variable="sector",
                         fix="use e.g. 30, 45 or 60")
    ds = open_netcdf(path, "gebco_2024")
    name = first_variable(ds, ("elevation", "z", "Band1"), source=path)
    da = ds[name]
    dims = {"latitude": "lat", "longitude": "lon"}
    da = da.rename({d: n for d, n in dims.items() if d in da.dims})
    if set(da.dims) != {"lat", "lon"}:
        raise InputError(f"expected dims (lat, lon), found {da.dims}", source=path,
                         variable=name, fix="expected the GEBCO global NetCDF grid")
    lat = np.asarray(da["lat"].values, float)
    lon = ((np.asarray(da["lon"].values, float) + 180.0) % 360.0) - 180.0
    north = float(np.nanmax(grid["lat"].values)) + margin
    rows = np.flatnonzero(lat <= north)
    rows = rows[np.argsort(-lat[rows], kind="stable")]  # north-up
    glon = np.asarray(grid["lon"].values, float)
    out = np.full(glon.shape, np.nan, "float32")
    for west in np.arange(-180.0, 180.0, sector):
        cols, lons = _columns(lon, west - pad, west + sector + pad)
        part = _read_window(da, rows, cols)  # this window only, run by run
        piece = xr.DataArray(part, dims=("lat", "lon"), name="elevation", coords={
            "lat": ("lat", lat[rows], {"standard_name": "latitude", "axis": "Y"}),
            "lon": ("lon", lons, {"standard_name": "longitude", "axis": "X"})})
        piece = piece.rio.set_spatial_dims(x_dim="lon", y_dim="lat").rio.write_crs(
            "EPSG:4326")
        warped = regrid_to(piece, grid, method).values
        core = ((glon - west) % 360.0) < sector
        out[core] = warped[core]
        del part, piece, warped
    result = xr.DataArray(out, dims=("y", "x"), coords={"y": grid.y.values, "x": grid.x.values})
    result = result.rio.write_crs(grid.rio.crs)
    prov = provenance(f"GEBCO ({path.name})", str(ds.attrs.get("title", "2024"))[:60],
                      f"read south of {north:.2f}°N in {int(360 // sector)} sectors of "
                      f"{sector:g}° padded {pad:g}° (continuous across 180°); regridded "
                      f"({method}) to the model grid; read as elevation")
    return finish(result, "elevation", units="m",
                  long_name="GEBCO elevation (positive up)", prov=prov)
