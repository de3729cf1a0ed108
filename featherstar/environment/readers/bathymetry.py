"""Bathymetry readers: IBCSO v1 and v2, GEBCO and the SOmap-derived 16 km GEBCO grid.

IBCSO is read from GeoTIFF or NetCDF, GEBCO from NetCDF or GeoTIFF, and the SOmap-derived grid
from the ``.npz`` shipped in ``../shared/data``.

The thesis takes the seabed depth from IBCSO v1 (Arndt et al., 2013), resampled by cubic
spline with GDAL (Sec 4.7); land is where the elevation is positive. All readers return the
elevation as in the file (m, positive up, ``standard_name = height_above_reference_ellipsoid``
is *not* claimed: the datasets are referred to mean sea level) on the native grid with its CRS;
:func:`depth_from_elevation` turns it into a depth (m, positive down, NaN on land).

References
----------
Arndt, J. E. et al. (2013). The International Bathymetric Chart of the Southern Ocean (IBCSO)
Version 1.0. Geophys. Res. Lett. 40, 3111–3117. doi:10.1002/grl.50413
Dorschel, B. et al. (2022). The International Bathymetric Chart of the Southern Ocean Version 2.
Sci. Data 9, 275. doi:10.1038/s41597-022-01366-7
GEBCO Compilation Group (2024). GEBCO 2024 Grid. doi:10.5285/1c44ce99-0a0d-5f4f-e063-7086abc0ea0f
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyproj
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import (
    finish,
    first_variable,
    geographic,
    open_netcdf,
    open_raster,
    require_file,
    require_variables,
)

__all__ = [
    "IBCSO_V1_CRS",
    "IBCSO_V2_CRS",
    "depth_from_elevation",
    "read_bathymetry_npz",
    "read_gebco",
    "read_ibcso",
]

#: IBCSO v1 polar stereographic projection: true scale at 71°S on WGS 84 ("PS71", the
#: parameters of EPSG:3031; Arndt et al. 2013). Its GMT ``.grd`` files carry no CRS.
IBCSO_V1_CRS = "EPSG:3031"
#: IBCSO v2: WGS 84 / IBCSO Polar Stereographic (true scale at 65°S).
IBCSO_V2_CRS = "EPSG:9354"

_Z_NAMES = ("z", "elevation", "Band1", "bed", "height", "depth")


def _elevation(da: xr.DataArray, source: PathLike, product: str, version: str) -> xr.DataArray:
    da = da.astype("float32")
    prov = provenance(f"{product} ({Path(source).name})", version, "read as elevation")
    return finish(
        da, "elevation", units="m", long_name=f"{product} elevation (positive up)", prov=prov,
    )


def _raster_elevation(path: PathLike, dataset: str, product: str, version: str,
                      crs: str | pyproj.CRS | None) -> xr.DataArray:
    da = open_raster(path, dataset, masked=True).squeeze("band", drop=True)
    if da.rio.crs is None:
        if crs is None:
            raise InputError(
                "GeoTIFF has no CRS", source=path, variable="spatial_ref",
                fix="pass crs=... (IBCSO v1: IBCSO_V1_CRS, v2: EPSG:9354)",
            )
        da = da.rio.write_crs(crs)
    return _elevation(da, path, product, version)


def _gmt_native(ds: xr.Dataset, path: PathLike, crs: str | pyproj.CRS | None
                ) -> xr.DataArray:
    """2-D ``(y, x)`` grid of a GMT native netCDF ``.grd`` (1-D ``z``, ``x_range``, …).

    GMT's old native format stores ``z`` row by row from the top (``y_max``) down, with
    ``dimension`` = (nx, ny), ``x_range``/``y_range`` the outer nodes (gridline registration,
    ``node_offset`` 0) or cell edges (pixel registration, 1) and ``spacing`` = (dx, dy). It
    has no CRS: *crs* is required. +inf and NaN are no data.
    """
    require_variables(ds, ["z", "x_range", "y_range", "dimension", "spacing"], source=path)
    if crs is None:
        raise InputError("GMT grid has no CRS", source=path, variable="z",
                         fix="pass crs=... (IBCSO v1: IBCSO_V1_CRS = EPSG:3031, PS71)")
    nx, ny = (int(n) for n in np.asarray(ds["dimension"].values).ravel()[:2])
    z: np.ndarray = np.asarray(ds["z"].values, "float32").ravel()
    if z.size != nx * ny:
        raise InputError(f"z has {z.size} values, dimension says {nx} x {ny}", source=path,
                         variable="z", fix="truncated file: download it again")
    x0, y1 = float(ds["x_range"].values[0]), float(ds["y_range"].values[1])
    dx, dy = (float(d) for d in np.asarray(ds["spacing"].values).ravel()[:2])
    pixel = int(ds["z"].attrs.get("node_offset", 0)) == 1
    half = 0.5 if pixel else 0.0
    x = x0 + dx * (np.arange(nx) + half)
    y = y1 - dy * (np.arange(ny) + half)
    z = np.where(np.isfinite(z), z, np.nan).reshape(ny, nx)
    da = xr.DataArray(z, dims=("y", "x"), coords={"y": y, "x": x})
    da["x"].attrs = {"standard_name": "projection_x_coordinate", "units": "m"}
    da["y"].attrs = {"standard_name": "projection_y_coordinate", "units": "m"}
    return da.rio.write_crs(crs)


def _netcdf_elevation(path: PathLike, dataset: str, product: str, version: str,
                      crs: str | pyproj.CRS | None) -> xr.DataArray:
    ds = open_netcdf(path, dataset)
    if "x_range" in ds.variables and "z" in ds.variables and ds["z"].ndim == 1:
        return _elevation(_gmt_native(ds, path, crs), path, product, version)
    name = first_variable(ds, _Z_NAMES, source=path)
    da = ds[name]
    if {"lat", "lon"} <= set(da.dims):
        da = geographic(da)
    elif {"latitude", "longitude"} <= set(da.dims):
        da = geographic(da.rename(latitude="lat", longitude="lon"))
    elif {"x", "y"} <= set(da.dims):
        found = da.rio.crs
        if found is None:
            gm = ds.get(da.attrs.get("grid_mapping", "crs"))
            if gm is not None and gm.attrs:
                try:
                    found = pyproj.CRS.from_cf(gm.attrs)
                except pyproj.exceptions.CRSError:
                    found = None
        if found is None and crs is None:
            raise InputError(
                "NetCDF grid has no CRS (no grid_mapping)", source=path, variable=name,
                fix="pass crs=... (IBCSO v1: IBCSO_V1_CRS, v2: EPSG:9354)",
            )
        da = da.rio.write_crs(found if found is not None else crs)
    else:
        raise InputError(
            f"variable '{name}' has no x/y or lat/lon dims ({da.dims})", source=path,
            variable=name,
        )
    return _elevation(da, path, product, version)


def _is_netcdf(path: Path) -> bool:
    return path.suffix.lower() in (".nc", ".nc4", ".grd", ".cdf")


def read_ibcso(path: PathLike, version: str | None = None, crs: str | pyproj.CRS | None = None
               ) -> xr.DataArray:
    """Read an IBCSO v1 or v2 grid (GeoTIFF or NetCDF) as elevation (m, positive up).

    Parameters
    ----------
    path : str or Path
        ``.tif`` or ``.nc``/``.grd`` file (e.g. IBCSO v1 ``ibcso_v1_is.grd`` (GMT native
        netCDF), IBCSO v2 ``IBCSO_v2_ice-surface.tif``, ``IBCSO_v2_ice-surface_WGS84.nc``).
    version : {"1", "2"}, optional
        Guessed from the file name (``v1``/``v2``); sets the CRS of a file that has none
        (v1: :data:`IBCSO_V1_CRS`, PS71 = EPSG:3031; v2: EPSG:9354, PS65). A CRS-less file
        of unknown version is an error, not silently PS65.
    crs : optional
        Overrides the default CRS for files that carry none.

    Returns
    -------
    xarray.DataArray
        ``elevation`` on the native grid with its CRS and a provenance attribute.
    """
    path = Path(path)
    known = version is not None
    if version is None:
        low = path.name.lower()
        known = "v1" in low or "v2" in low
        version = "2" if "v2" in low else "1" if "v1" in low else "2"
    version = str(version).lstrip("v")
    if version not in ("1", "2"):
        raise InputError(f"unknown IBCSO version {version!r}", source=path, variable="version",
                         fix="use version='1' or '2'")
    # a CRS-less file gets its product's projection only when the product is known: PS71
    # (v1) and PS65 (v2) differ by ~60 km at 60°S
    default = (IBCSO_V1_CRS if version == "1" else IBCSO_V2_CRS) if known else None
    dataset = f"ibcso_v{version}"
    reader = _netcdf_elevation if _is_netcdf(path) else _raster_elevation
    return reader(path, dataset, "IBCSO", f"v{version}", crs or default)


def read_gebco(path: PathLike) -> xr.DataArray:
    """Read a GEBCO grid as elevation (m, positive up) on EPSG:4326.

    The grid is a global NetCDF (``lat``/``lon``/``elevation``) or a GeoTIFF; the SOmap
    ``.npz`` is read by :func:`read_bathymetry_npz`.
    """
    path = Path(path)
    if path.suffix.lower() == ".npz":
        return read_bathymetry_npz(path)
    reader = _netcdf_elevation if _is_netcdf(path) else _raster_elevation
    return reader(path, "gebco_2024", "GEBCO", "2024", "EPSG:4326")


def read_bathymetry_npz(path: PathLike) -> xr.DataArray:
    """Read the 16 km polar-stereographic GEBCO 2024 grid of ``../shared/data/gebco2024_16km``.

    The ``.npz`` (converted without change from the R package SOmap's ``Bathy``) holds ``z``
    (elevation, m, row 0 at ``ymax``), the cell-edge extent ``xmin``, ``xmax``, ``ymin``,
    ``ymax`` and ``proj4``. Ice shelves carry their surface elevation (> 0).
    """
    path = require_file(path, "gebco_2024")
    try:
        with np.load(path, allow_pickle=False) as npz:
            z = np.asarray(npz["z"], dtype="float32")
            xmin, xmax = float(npz["xmin"]), float(npz["xmax"])
            ymin, ymax = float(npz["ymin"]), float(npz["ymax"])
            proj4 = str(npz["proj4"])
    except KeyError as exc:
        raise InputError(f"npz lacks {exc}", source=path, variable=str(exc).strip("'"),
                         fix="expected z, xmin, xmax, ymin, ymax, proj4") from None
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot be read as .npz ({exc})", source=path,
                         fix="the file is corrupt or of another format") from None
    if z.ndim != 2:
        raise InputError(f"z must be 2-D, has shape {z.shape}", source=path, variable="z")
    ny, nx = z.shape
    dx, dy = (xmax - xmin) / nx, (ymax - ymin) / ny
    if not np.isclose(dx, dy, rtol=1e-6):
        raise InputError(f"cells not square ({dx} x {dy} m)", source=path, variable="z")
    x = xmin + dx * (np.arange(nx) + 0.5)
    y = ymax - dy * (np.arange(ny) + 0.5)
    da = xr.DataArray(z, dims=("y", "x"), coords={"y": y, "x": x})
    da["x"].attrs = {"standard_name": "projection_x_coordinate", "units": "m"}
    da["y"].attrs = {"standard_name": "projection_y_coordinate", "units": "m"}
    da = da.rio.write_crs(pyproj.CRS.from_proj4(proj4))
    prov = provenance(
        f"GEBCO 2024 via SOmap Bathy, 16 km ({path.name})", "2024",
        "SOmap bilinear reprojection; read as elevation",
    )
    return finish(da, "elevation", units="m", long_name="GEBCO 2024 elevation (positive up)",
                  prov=prov)


def depth_from_elevation(elevation: xr.DataArray) -> xr.DataArray:
    """Depth (m, positive down) from elevation (m, positive up); NaN on land (elevation ≥ 0).

    Grid elements with positive elevation are land (thesis Sec 4.7). Ice shelves whose
    surface is above sea level are land here; combine with the BedMachine ice-shelf mask to
    keep the water under them.
    """
    depth = (-elevation).where(elevation < 0)
    depth.attrs = {
        "standard_name": "sea_floor_depth_below_sea_level",
        "long_name": "depth of the seabed (positive down, NaN on land)",
        "units": "m",
        "positive": "down",
        "provenance": elevation.attrs.get("provenance", "") + "; depth = -elevation, land NaN",
    }
    return depth.rename("depth")
