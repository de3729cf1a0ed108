"""Shared pieces of the readers: opening files with clear errors, CF attributes, regridding."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar, cast

import numpy as np
import pyproj
import rioxarray  # noqa: F401  (registers the .rio accessor)
import xarray as xr
from rasterio.enums import Resampling
from scipy import interpolate as _interp
from scipy import spatial as _spatial

from ..._typing import PathLike
from ...errors import InputError
from ..grid import GRID_CRS, check_grid, grid_template, provenance

#: A DataArray or a Dataset, given and returned alike (geographic, regrid_to).
_Field = TypeVar("_Field", xr.DataArray, xr.Dataset)

__all__ = [
    "RESAMPLING",
    "check_no_empty_months",
    "check_positive_depth",
    "open_netcdf",
    "open_raster",
    "regrid_to",
    "require_file",
    "require_variables",
]

#: Resampling methods of :func:`regrid_to` (rasterio/GDAL names). The thesis resampled the
#: bathymetry and ice thickness with cubic splines (Sec 4.7); the other fields bilinearly.
RESAMPLING = {
    "bilinear": Resampling.bilinear,
    "cubic": Resampling.cubic,
    "cubic_spline": Resampling.cubic_spline,
    "nearest": Resampling.nearest,
    "average": Resampling.average,
}


def require_file(path: PathLike, dataset: str | None = None) -> Path:
    """Return *path* as a Path, or raise :class:`InputError` saying how to get the file.

    Parameters
    ----------
    path : str or Path
        File that must exist.
    dataset : str, optional
        Catalogue name of the dataset the file belongs to (see :mod:`..catalog`); the error
        then tells the ``featherstar data fetch NAME`` command or the registration URL.
    """
    path = Path(path)
    if path.exists():
        return path
    fix = "check the path"
    if dataset is not None:
        from ..catalog import how_to_get

        fix = how_to_get(dataset)
    raise InputError("file not found", source=path, fix=fix)


def read_bytes(path: PathLike, dataset: str) -> bytes:
    """Whole content of a binary model file, gunzipped when it ends in ``.gz``.

    Raises an :class:`InputError` naming the file when it is corrupt or truncated.
    """
    import gzip

    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    try:
        with opener(path, "rb") as fh:
            return fh.read()
    except (OSError, EOFError) as exc:
        raise InputError(f"cannot be read ({exc})", source=path,
                         fix=f"corrupt or truncated: download {dataset} again") from None


def open_netcdf(path: PathLike, dataset: str | None = None, **kwargs: Any) -> xr.Dataset:
    """Open a NetCDF file with xarray, turning unreadable files into :class:`InputError`."""
    path = require_file(path, dataset)
    try:
        return xr.open_dataset(path, **kwargs)
    except (OSError, ValueError, RuntimeError, KeyError, TypeError) as exc:
        raise InputError(
            f"cannot be read as NetCDF ({type(exc).__name__}: {exc})",
            source=path,
            fix="the file is corrupt, truncated or of another format: download it again",
        ) from None


def open_raster(path: PathLike, dataset: str | None = None, **kwargs: Any) -> xr.DataArray:
    """Open a GeoTIFF (or any GDAL raster) with rioxarray as a DataArray ``(band, y, x)``."""
    path = require_file(path, dataset)
    try:
        da = rioxarray.open_rasterio(path, **kwargs)
    except Exception as exc:  # rasterio raises RasterioIOError, CPLE_* and others
        raise InputError(
            f"cannot be read as a raster ({type(exc).__name__}: {exc})",
            source=path,
            fix="the file is corrupt, truncated or of another format: download it again",
        ) from None
    if isinstance(da, list):
        da = da[0]
    # a raster band opens as a DataArray (a Dataset only for multi-variable NetCDF/HDF files)
    return cast(xr.DataArray, da)


def require_variables(ds: xr.Dataset, names: Sequence[str], source: PathLike | None = None
                      ) -> None:
    """Raise :class:`InputError` naming the first of *names* missing from *ds*."""
    for name in names:
        if name not in ds.variables:
            raise InputError(
                f"variable '{name}' not in file (has: {', '.join(map(str, ds.variables))})",
                source=source,
                variable=name,
                fix="is this the right product and version?",
            )


def first_variable(ds: xr.Dataset, candidates: Sequence[str], source: PathLike | None = None
                   ) -> str:
    """Name of the first of *candidates* present in *ds*, else :class:`InputError`."""
    for name in candidates:
        if name in ds.data_vars:
            return name
    raise InputError(
        f"none of the variables {', '.join(candidates)} in file"
        f" (has: {', '.join(map(str, ds.data_vars))})",
        source=source,
        variable=candidates[0],
        fix="is this the right product and version?",
    )


def finish(
    da: xr.DataArray,
    name: str,
    *,
    units: str,
    long_name: str,
    prov: str,
    standard_name: str | None = None,
) -> xr.DataArray:
    """Name *da* and set its CF attributes and provenance (keeps the CRS)."""
    crs = da.rio.crs
    da = da.rename(name)
    attrs = {"long_name": long_name, "units": units, "provenance": prov}
    if standard_name:
        attrs["standard_name"] = standard_name
    da.attrs = attrs
    da.encoding = {}
    if crs is not None:
        da = da.rio.write_crs(crs)
    return da


def date_from_name(path: PathLike) -> np.datetime64 | None:
    """Date coded in a file name (``YYYY-MM-DD``, ``YYYY-MM``, ``YYYYMMDD``), else None."""
    name = Path(path).name
    m = re.search(r"(19|20)(\d\d)-(\d\d)(?:-(\d\d))?", name)
    if m:
        day = m.group(4) or "01"
        return np.datetime64(f"{m.group(1)}{m.group(2)}-{m.group(3)}-{day}")
    m = re.search(r"(?<!\d)((?:19|20)\d\d)(\d\d)(\d\d)(?!\d)", name)
    if m:
        return np.datetime64(f"{m.group(1)}-{m.group(2)}-{m.group(3)}")
    return None


def geographic(da: _Field, lat: str = "lat", lon: str = "lon") -> _Field:
    """Put a regular lat/lon field into the layout GDAL expects, with CRS EPSG:4326.

    Longitudes wrapped to [−180, 180) and sorted, latitudes decreasing. A grid spanning more
    than 360° (OSCAR v1's 20–420°E, the first 20° repeated) loses its repeated overlap by
    position: every column at or beyond ``west + 360° − step/2`` is dropped before wrapping,
    so no equality of floats is needed (at 1/3°, 380 + k/3 − 360 and 20 + k/3 differ in the
    last bits). Longitudes are then rounded to 1e-9° so that the wrapped values sort cleanly.
    """
    da = da.isel({lon: _within_one_turn(np.asarray(da[lon].values, float))})
    lon_values = np.round(((da[lon].values + 180.0) % 360.0) - 180.0, 9)
    da = da.assign_coords({lon: lon_values})
    _, keep = np.unique(lon_values, return_index=True)
    da = da.isel({lon: np.sort(keep)}).sortby(lon)
    da = da.sortby(lat, ascending=False)
    da[lon].attrs = {"standard_name": "longitude", "units": "degrees_east", "axis": "X"}
    da[lat].attrs = {"standard_name": "latitude", "units": "degrees_north", "axis": "Y"}
    da = da.rio.set_spatial_dims(x_dim=lon, y_dim=lat)
    return da.rio.write_crs("EPSG:4326")


def _within_one_turn(lon: np.ndarray) -> np.ndarray:
    """Indices of the columns of *lon* (degrees) inside one turn from the westernmost.

    Columns at or beyond ``west + 360° − step/2`` repeat columns already present (OSCAR v1's
    380–420°E) and are left out; a grid of less than one turn keeps every column.
    """
    if lon.size < 2:
        return np.arange(lon.size)
    step = float(np.median(np.abs(np.diff(np.sort(lon)))))
    west = float(np.nanmin(lon))
    return np.flatnonzero(lon < west + 360.0 - 0.5 * step)


def pad_longitudes(da: xr.DataArray, pad: int | None = None, degrees: float = 10.0
                   ) -> xr.DataArray:
    """Repeat columns of a global [−180, 180) lon/lat field beyond each side.

    GDAL's warping then has source pixels on both sides of the antimeridian; without them the
    grid column on 180° gets NaN or edge values. When downsampling, GDAL widens its bilinear
    and cubic kernels to the footprint of the destination cell (a 250 km cell at 78°S spans
    ≈ 10° of longitude), so a pad of a few source columns biases the cells along 180°: the
    default pad covers *degrees* of longitude.

    Parameters
    ----------
    da : xarray.DataArray
        Global field with a sorted ``lon`` dim (output of :func:`geographic`).
    pad : int, optional
        Columns repeated on each side; default enough for *degrees* (at least 2).
    degrees : float, default 10
        Longitude span of the default pad.
    """
    if pad is None:
        step = float(np.median(np.diff(da["lon"].values))) if da.sizes["lon"] > 1 else 1.0
        pad = max(2, int(np.ceil(degrees / step)))
    pad = min(pad, da.sizes["lon"])
    attrs, name = dict(da.attrs), da.name
    lon_sorted = da["lon"].values
    left = da.isel(lon=slice(-pad, None)).assign_coords(lon=lon_sorted[-pad:] - 360.0)
    right = da.isel(lon=slice(0, pad)).assign_coords(lon=lon_sorted[:pad] + 360.0)
    out = xr.concat([left, da, right], dim="lon", combine_attrs="override")
    out["lon"].attrs = {"standard_name": "longitude", "units": "degrees_east", "axis": "X"}
    out = out.rio.set_spatial_dims(x_dim="lon", y_dim="lat").rio.write_crs("EPSG:4326")
    out.attrs = attrs
    if name is not None:
        out.name = name
    return out


def check_positive_depth(depth: xr.DataArray, source: PathLike | None = None) -> None:
    """Raise :class:`InputError` if a depth field (m, positive down) has negative values."""
    values = np.asarray(depth.values, float)
    bad = np.isfinite(values) & (values < 0)
    if bad.any():
        raise InputError(
            f"{int(bad.sum())} negative depth value(s) (min {np.nanmin(values):.1f} m) where "
            "depths positive down are expected",
            source=source,
            variable=str(depth.name or "depth"),
            fix="this looks like elevation (positive up): convert with "
            "readers.bathymetry.depth_from_elevation",
        )


def check_no_empty_months(da: xr.DataArray, source: PathLike | None = None,
                          dim: str = "time") -> None:
    """Raise :class:`InputError` listing the steps of *dim* where *da* is NaN everywhere."""
    if dim not in da.dims:
        if not np.isfinite(np.asarray(da.values, float)).any():
            raise InputError("no valid value (NaN everywhere)", source=source,
                             variable=str(da.name), fix="check the file or drop it")
        return
    other = [d for d in da.dims if d != dim]
    # np.isfinite of a DataArray is a DataArray (__array_ufunc__), numpy's stubs say ndarray
    empty = ~np.isfinite(da).any(dim=other).values  # type: ignore[call-overload]
    if empty.any():
        labels = [str(t)[:10] for t in da[dim].values[empty]] if dim in da.coords else [
            str(i) for i in np.flatnonzero(empty)]
        raise InputError(
            f"{int(empty.sum())} {dim} step(s) with no valid value: {', '.join(labels[:12])}",
            source=source, variable=str(da.name),
            fix="drop these months or fill them (e.g. climatology) before building",
        )


def _spatial_dims(field: xr.DataArray) -> tuple[str, str] | None:
    for y, x in (("y", "x"), ("lat", "lon"), ("latitude", "longitude")):
        if y in field.dims and x in field.dims:
            return y, x
    return None


def _regrid_curvilinear(field: xr.DataArray, grid: xr.Dataset, method: str) -> xr.DataArray:
    """Scattered-point interpolation (scipy) of a field with 2-D ``lon``/``lat`` coordinates.

    The interpolation is done in grid x/y so that the antimeridian and the pole need no
    special case.
    """
    lon, lat = field["lon"].values, field["lat"].values
    ydim, xdim = field["lon"].dims
    to_grid = pyproj.Transformer.from_crs("EPSG:4326", grid.rio.crs, always_xy=True)
    sx, sy = to_grid.transform(lon, lat)
    half = float(max(abs(grid.x).max(), abs(grid.y).max())) * 1.5 + 1e5
    near = np.isfinite(sx) & np.isfinite(sy) & (np.abs(sx) < half) & (np.abs(sy) < half)
    near &= lat < 0
    gx, gy = np.meshgrid(grid.x.values, grid.y.values)
    other = [d for d in field.dims if d not in (ydim, xdim)]
    stacked = field.transpose(*other, ydim, xdim).values.reshape(-1, *lon.shape)
    out = np.full((stacked.shape[0],) + gx.shape, np.nan)
    pts = np.column_stack([sx[near], sy[near]])
    triangulations: dict = {}  # one Delaunay triangulation per distinct mask of valid points
    for k, layer in enumerate(stacked):  # one interpolation per month, vectorised in space
        vals = layer[near]
        ok = np.isfinite(vals)
        if ok.sum() < 3:
            continue
        key = ok.tobytes()
        if key not in triangulations:
            triangulations = {key: _spatial.Delaunay(pts[ok])}  # keep only the latest
        tri = triangulations[key]
        if method == "nearest":
            f = _interp.NearestNDInterpolator(pts[ok], vals[ok])
            res = f(gx, gy)
            lin = _interp.LinearNDInterpolator(tri, vals[ok])(gx, gy)
            res = np.where(np.isfinite(lin), res, np.nan)
        elif method in ("cubic", "cubic_spline"):
            res = _interp.CloughTocher2DInterpolator(tri, vals[ok])(gx, gy)
        else:
            res = _interp.LinearNDInterpolator(tri, vals[ok])(gx, gy)
        out[k] = res
    shape = [field.sizes[d] for d in other] + list(gx.shape)
    coords = {d: field[d] for d in other if d in field.coords}
    coords.update(y=grid.y.values, x=grid.x.values)
    return xr.DataArray(out.reshape(shape), dims=(*other, "y", "x"), coords=coords)


def regrid_to(field: _Field, grid: xr.Dataset, method: str = "bilinear") -> _Field:
    """Reproject and resample a field onto the model grid.

    Uses rasterio/GDAL warping (``rio.reproject_match``) for fields on a regular grid in
    any CRS (what the thesis did with gdalwarp, Sec 4.7), and scipy scattered-data
    interpolation in grid coordinates for curvilinear fields with 2-D ``lon``/``lat``
    (GIOMAS).

    Parameters
    ----------
    field : xarray.DataArray or xarray.Dataset
        Field with a CRS (``field.rio.crs``) and spatial dims ``y``/``x``, ``lat``/``lon`` or
        ``latitude``/``longitude``; at most one further dim (e.g. ``time``). Or a curvilinear
        field with 2-D ``lon``/``lat`` coordinates.
    grid : xarray.Dataset
        Target grid from :func:`..grid.polar_stereographic_grid`.
    method : {"bilinear", "cubic", "cubic_spline", "nearest", "average"}
        Resampling (GDAL's kernels; "cubic" where the thesis says cubic: bathymetry, ice).

    Returns
    -------
    Same type as *field*, dims ``(…, y, x)`` on *grid*, NaN outside the source; attributes
    kept and the provenance extended with the regridding step.

    Raises
    ------
    InputError
        Unknown method, missing CRS or spatial dims.
    """
    if method not in RESAMPLING:
        raise InputError(
            f"unknown resampling method '{method}'", variable="method",
            fix=f"use one of {', '.join(RESAMPLING)}",
        )
    if isinstance(field, xr.Dataset):
        ds = xr.Dataset({k: regrid_to(v, grid, method) for k, v in field.data_vars.items()})
        ds.attrs = dict(field.attrs)
        return ds.rio.write_crs(grid.rio.crs)
    check_grid(grid, source="grid", crs=None)
    source = field.attrs.get("provenance", field.name)
    step = f"regridded ({method}) to {GRID_CRS} {grid.sizes['x']}x{grid.sizes['y']}"
    dims = _spatial_dims(field)
    if dims is None and "lon" in field.coords and field["lon"].ndim == 2:
        out = _regrid_curvilinear(field.astype(float), grid, method)
    else:
        if dims is None:
            raise InputError(
                f"field {field.name!r} has no spatial dims (y/x or lat/lon): {field.dims}",
                variable=str(field.name), fix="is this a gridded field?",
            )
        if field.rio.crs is None:
            raise InputError(
                f"field {field.name!r} has no CRS", variable=str(field.name),
                source=source, fix="write one with field.rio.write_crs(...)",
            )
        crs = field.rio.crs
        src = field.rio.set_spatial_dims(x_dim=dims[1], y_dim=dims[0])
        drop = [c for c in src.coords if c not in src.dims and c != "spatial_ref"]
        src = src.drop_vars(drop)
        if src.ndim > 3:
            raise InputError(
                f"field {field.name!r} has more than one non-spatial dim: {field.dims}",
                variable=str(field.name), fix="select one level first (e.g. .isel(depth=0))",
            )
        if not np.issubdtype(src.dtype, np.floating):
            src = src.astype("float32")
        src = src.rio.write_crs(crs).rio.write_nodata(np.nan, encoded=False)
        out = src.rio.reproject_match(grid_template(grid), resampling=RESAMPLING[method])
        out = out.assign_coords(x=grid.x.values, y=grid.y.values)
    out = out.rename(field.name)
    out.attrs = {k: v for k, v in field.attrs.items() if k not in ("_FillValue", "grid_mapping")}
    out.attrs["provenance"] = (field.attrs.get("provenance") or provenance(str(field.name)))
    out.attrs["provenance"] += f"; {step}"
    out.encoding = {}
    out = out.rio.write_crs(grid.rio.crs)
    out = out.assign_coords(lon=grid["lon"], lat=grid["lat"]) if "lon" in grid.coords else out
    return out
