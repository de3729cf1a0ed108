"""The model grid: a square on the South Polar Stereographic projection (EPSG:3031).

Thesis Sec 4.7 computes every environmental field on one uniformly spaced grid in EPSG:3031,
801 × 801 cells of 8 322.3 m with edges at ±3 333 076.28 m (SPEC §8). This module builds that
grid for any resolution, with the geographic coordinates of the cell centres, the true cell
areas on the WGS 84 ellipsoid, the grid convergence used to rotate east/north vectors into grid
axes, the 60°S domain mask and a CF grid-mapping variable.

Conventions
-----------
* ``x`` increases eastwards from the South Pole along the 90°E meridian; ``y`` *decreases* with
  the row index (row 0 is the top edge, ``y = +half_width``), as in GeoTIFF rasters. This is the
  north-up layout that rasterio/GDAL expect, so regridding never flips the arrays.
* ``grid_convergence`` γ (rad) is the angle, counter-clockwise, from the grid +x axis to local
  east. A vector with east/north components (u, v) has grid components
  ``u_x = u cos γ − v sin γ``, ``u_y = u sin γ + v cos γ`` (:func:`rotate_to_grid`). On EPSG:3031
  γ = −λ (longitude).
* ``cell_area`` (m²) is ``resolution² / k²`` with k the point scale factor of the conformal
  projection at the cell centre (Snyder 1987, Eq 21-32), evaluated by PROJ.

References
----------
Snyder, J. P. (1987). Map Projections — A Working Manual. USGS Professional Paper 1395.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Iterable
from pathlib import Path
from typing import overload

import numpy as np
import pyproj
import rioxarray  # noqa: F401  (registers the .rio accessor)
import xarray as xr
from numpy.typing import NDArray

from .._typing import ArrayLike, FloatArray, Numeric, PathLike
from ..errors import InputError
from ..io import atomic_path

__all__ = [
    "DEFAULT_HALF_WIDTH",
    "DEFAULT_RESOLUTION",
    "GRID_CRS",
    "check_grid",
    "convergence_angle",
    "grid_template",
    "polar_stereographic_grid",
    "provenance",
    "rotate_from_grid",
    "rotate_to_grid",
    "write_netcdf",
]

#: EPSG code of the model grid (WGS 84 / Antarctic Polar Stereographic, true scale at 71°S).
GRID_CRS = "EPSG:3031"
#: Default cell size (m), SPEC §8.
DEFAULT_RESOLUTION = 8322.29
#: Default distance from the centre (South Pole) to the outer cell edges (m), SPEC §8.
DEFAULT_HALF_WIDTH = 3333076.28
#: Latitude (degrees) of the northern limit of the thesis's study area (Sec 4.7).
DOMAIN_LATITUDE = -60.0


def provenance(source: str, version: str | None = None, processing: str | None = None) -> str:
    """Format a ``provenance`` attribute: source, version/date and processing, one string.

    Parameters
    ----------
    source : str
        Dataset, file or function the values come from.
    version : str, optional
        Version or date of the source; today's date (UTC) when omitted.
    processing : str, optional
        What was done to the values.

    Returns
    -------
    str
        ``"source: …; version: …; processing: …"`` (NetCDF attributes must be strings).
    """
    version = version or _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d")
    text = f"source: {source}; version: {version}"
    if processing:
        text += f"; processing: {processing}"
    return text


def _cell_count(resolution: float, half_width: float) -> int:
    if not (np.isfinite(resolution) and resolution > 0):
        raise InputError(
            f"grid resolution must be a positive number of metres, got {resolution!r}",
            variable="resolution",
            fix="pass e.g. --resolution 8322.29",
        )
    if not (np.isfinite(half_width) and half_width > 0):
        raise InputError(
            f"grid half-width must be a positive number of metres, got {half_width!r}",
            variable="half_width",
            fix="pass e.g. --half-width 3333076.28",
        )
    n = int(round(2.0 * half_width / resolution))
    if n < 1:
        raise InputError(
            f"resolution {resolution} m is coarser than the whole grid (2 × {half_width} m)",
            variable="resolution",
            fix="choose a resolution smaller than twice the half-width",
        )
    return n


def convergence_angle(crs: object, x: ArrayLike, y: ArrayLike) -> FloatArray:
    """Grid convergence γ (rad) of a projected CRS at projected points (x, y).

    γ is the counter-clockwise angle from the grid +x axis to local east, found by stepping
    1e-4° north from each point with PROJ (vectorised; works for any projected CRS, e.g. the
    EASE grid of the NSIDC ice-motion product).

    Parameters
    ----------
    crs : anything accepted by :meth:`pyproj.CRS.from_user_input`
    x, y : array_like
        Projected coordinates (CRS units), broadcastable.

    Returns
    -------
    numpy.ndarray
        γ in radians, in (−π, π].
    """
    crs = pyproj.CRS.from_user_input(crs)
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    to_geo = pyproj.Transformer.from_crs(crs, crs.geodetic_crs, always_xy=True)
    to_map = pyproj.Transformer.from_crs(crs.geodetic_crs, crs, always_xy=True)
    lon, lat = to_geo.transform(x, y)
    step = 1e-4
    lat2 = np.where(lat > 90.0 - 2 * step, lat - step, lat + step)
    sign = np.where(lat > 90.0 - 2 * step, -1.0, 1.0)
    x2, y2 = to_map.transform(lon, lat2)
    north = np.arctan2(sign * (y2 - y), sign * (x2 - x))
    gamma = north - np.pi / 2.0
    return np.angle(np.exp(1j * gamma))


def polar_stereographic_grid(
    resolution: float = DEFAULT_RESOLUTION, half_width: float = DEFAULT_HALF_WIDTH
) -> xr.Dataset:
    """Build the model grid on EPSG:3031 (thesis Sec 4.7, SPEC §8).

    Parameters
    ----------
    resolution : float, default 8322.29
        Requested cell size (m). The number of cells per side is ``round(2·half_width /
        resolution)`` and the actual cell size is adjusted so that the outer edges lie exactly
        at ±half_width (8 322.288 m for the default 801 × 801 grid); it is stored in the
        ``resolution`` attribute.
    half_width : float, default 3333076.28
        Distance (m) from the centre (the South Pole, x = y = 0) to the outer cell edges.

    Returns
    -------
    xarray.Dataset
        Coordinates ``x``, ``y`` (m, cell centres, y decreasing), 2-D ``lon``, ``lat``
        (degrees), the CF grid mapping ``spatial_ref``, and variables ``cell_area`` (m²),
        ``grid_convergence`` (rad) and ``south_of_60`` (bool). Every variable carries a
        ``provenance`` attribute.

    Raises
    ------
    InputError
        For a non-positive resolution or half-width, or a resolution coarser than the grid.
    """
    n = _cell_count(float(resolution), float(half_width))
    res = 2.0 * half_width / n
    x = -half_width + res * (np.arange(n) + 0.5)
    y = half_width - res * (np.arange(n) + 0.5)
    xx, yy = np.meshgrid(x, y)
    to_geo = pyproj.Transformer.from_crs(GRID_CRS, "EPSG:4326", always_xy=True)
    lon, lat = to_geo.transform(xx, yy)
    factors = pyproj.Proj(GRID_CRS).get_factors(lon, lat)
    area = res**2 / np.asarray(factors.areal_scale)
    gamma = convergence_angle(GRID_CRS, xx, yy)

    prov = provenance(
        "featherstar.environment.grid", processing=f"EPSG:3031 {n}x{n} cells of {res:.3f} m"
    )
    ds = xr.Dataset(
        data_vars={
            "cell_area": (("y", "x"), area, {
                "long_name": "true cell area on the WGS 84 ellipsoid",
                "standard_name": "cell_area",
                "units": "m2",
                "provenance": prov + "; resolution**2 / PROJ areal scale factor",
            }),
            "grid_convergence": (("y", "x"), gamma, {
                "long_name": "angle from grid x axis to local east, counter-clockwise",
                "units": "rad",
                "provenance": prov + "; PROJ finite difference along the meridian",
            }),
            "south_of_60": (("y", "x"), lat <= DOMAIN_LATITUDE, {
                "long_name": "cell centre at or south of 60 S",
                "provenance": prov,
            }),
        },
        coords={
            "x": ("x", x, {
                "standard_name": "projection_x_coordinate",
                "long_name": "x coordinate of projection (cell centre)",
                "units": "m",
                "axis": "X",
                "provenance": prov,
            }),
            "y": ("y", y, {
                "standard_name": "projection_y_coordinate",
                "long_name": "y coordinate of projection (cell centre), decreasing",
                "units": "m",
                "axis": "Y",
                "provenance": prov,
            }),
            "lon": (("y", "x"), lon, {
                "standard_name": "longitude", "units": "degrees_east", "provenance": prov,
            }),
            "lat": (("y", "x"), lat, {
                "standard_name": "latitude", "units": "degrees_north", "provenance": prov,
            }),
        },
        attrs={
            "title": "FeatherStar model grid (EPSG:3031)",
            "Conventions": "CF-1.8",
            "resolution": res,
            "half_width": float(half_width),
            "references": "thesis Sec 4.7; SPEC section 8",
        },
    )
    ds = ds.rio.write_crs(GRID_CRS)
    ds["spatial_ref"].attrs["provenance"] = prov
    for name in ds.data_vars:  # the CF attribute, once (rioxarray also puts it in encoding)
        ds[name].encoding.pop("grid_mapping", None)
        ds[name].attrs["grid_mapping"] = "spatial_ref"
    return ds


def _without_encoding_clashes(ds: xr.Dataset) -> xr.Dataset:
    """A shallow copy of *ds* whose variables' encodings repeat none of their attributes.

    xarray refuses to write a variable that has e.g. ``grid_mapping`` both as an attribute
    and in its encoding (rioxarray's ``write_crs`` puts it in the encoding); the attribute is
    kept.
    """
    out = ds.copy(deep=False)
    for name in out.variables:
        var = out.variables[name]
        clashes = set(var.encoding) & set(var.attrs)
        if clashes:
            var.encoding = {k: v for k, v in var.encoding.items() if k not in clashes}
    return out


def grid_template(grid: xr.Dataset) -> xr.DataArray:
    """A float DataArray on *grid* with its CRS, as the target of reprojection."""
    check_grid(grid, source="grid")
    template = xr.DataArray(
        np.zeros((grid.sizes["y"], grid.sizes["x"]), dtype="float32"),
        coords={"y": grid["y"].values, "x": grid["x"].values},
        dims=("y", "x"),
    )
    return template.rio.write_crs(grid.rio.crs)


def _angle(grid: xr.Dataset | xr.DataArray | ArrayLike) -> xr.DataArray | ArrayLike:
    if isinstance(grid, xr.Dataset):
        if "grid_convergence" not in grid:
            raise InputError(
                "grid has no grid_convergence variable",
                variable="grid_convergence",
                fix="build the grid with featherstar.environment.grid.polar_stereographic_grid",
            )
        return grid["grid_convergence"]
    return grid


@overload
def rotate_to_grid(u_east: xr.DataArray, v_north: xr.DataArray,
                   grid: xr.Dataset | xr.DataArray | ArrayLike
                   ) -> tuple[xr.DataArray, xr.DataArray]: ...
@overload
def rotate_to_grid(u_east: Numeric | NDArray[np.complexfloating],
                   v_north: Numeric | NDArray[np.complexfloating],
                   grid: xr.Dataset | xr.DataArray | ArrayLike
                   ) -> tuple[np.ndarray | xr.DataArray, np.ndarray | xr.DataArray]: ...
def rotate_to_grid(u_east: Numeric | NDArray[np.complexfloating],
                   v_north: Numeric | NDArray[np.complexfloating],
                   grid: xr.Dataset | xr.DataArray | ArrayLike
                   ) -> tuple[np.ndarray | xr.DataArray, np.ndarray | xr.DataArray]:
    """Rotate east/north vector components into grid x/y axes.

    Parameters
    ----------
    u_east, v_north : float, ndarray or DataArray
        Eastward and northward components (any unit, e.g. m s⁻¹; real, or complex harmonic
        constants).
    grid : xarray.Dataset or array_like
        A grid from :func:`polar_stereographic_grid` (its ``grid_convergence``) or the
        convergence angle γ itself (rad).

    Returns
    -------
    (u_x, u_y) : ndarray or DataArray
        Components along grid +x and +y, same unit and kind (real or complex):
        u_x = u cos γ − v sin γ, u_y = u sin γ + v cos γ.
    """
    gamma = _angle(grid)
    c, s = np.cos(gamma), np.sin(gamma)
    return u_east * c - v_north * s, u_east * s + v_north * c


def rotate_from_grid(u_x: Numeric | NDArray[np.complexfloating],
                     u_y: Numeric | NDArray[np.complexfloating],
                     grid: xr.Dataset | xr.DataArray | ArrayLike
                     ) -> tuple[np.ndarray | xr.DataArray, np.ndarray | xr.DataArray]:
    """Inverse of :func:`rotate_to_grid`: grid x/y components to east/north."""
    gamma = _angle(grid)
    c, s = np.cos(gamma), np.sin(gamma)
    return u_x * c + u_y * s, -u_x * s + u_y * c


def _regular(values: FloatArray, name: str, source: PathLike | None) -> float:
    if values.ndim != 1 or values.size < 1:
        raise InputError(f"coordinate {name} must be 1-D", source=source, variable=name)
    if not np.all(np.isfinite(values)):
        raise InputError(f"coordinate {name} has NaN values", source=source, variable=name)
    if values.size == 1:
        return 0.0
    steps = np.diff(values)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        raise InputError(
            f"coordinate {name} is not monotonic", source=source, variable=name,
            fix="sort the coordinate or rebuild the field on the model grid",
        )
    if np.max(np.abs(steps - steps.mean())) > 1e-6 * abs(steps.mean()) + 1e-6:
        raise InputError(
            f"coordinate {name} is not evenly spaced", source=source, variable=name,
            fix="regrid the field with featherstar.environment.readers.regrid_to",
        )
    return float(steps.mean())


def check_grid(ds: xr.Dataset | xr.DataArray, source: PathLike | None = None, *,
               crs: str | None = GRID_CRS, like: xr.Dataset | xr.DataArray | None = None,
               require: Iterable[str] = ()) -> None:
    """Validate that *ds* is on a regular grid in *crs* (and, optionally, the same as *like*).

    Parameters
    ----------
    ds : xarray.Dataset or xarray.DataArray
        Field to check.
    source : str or path, optional
        File the field came from, named in the error.
    crs : str, default ``"EPSG:3031"``
        Required CRS; ``None`` skips the CRS check.
    like : xarray.Dataset or DataArray, optional
        Reference grid: the ``x``/``y`` coordinates must match it (to 1 mm).
    require : iterable of str
        Variables that must be present (Dataset only).

    Raises
    ------
    InputError
        Naming the file, the variable and the fix, for a missing coordinate or variable,
        a wrong or missing CRS, irregular coordinates or a grid that differs from *like*.
    """
    for name in ("x", "y"):
        if name not in ds.coords:
            raise InputError(
                f"no '{name}' coordinate: not a projected grid", source=source, variable=name,
                fix="regrid the field to the model grid with readers.regrid_to",
            )
    dx = _regular(np.asarray(ds["x"].values, float), "x", source)
    dy = _regular(np.asarray(ds["y"].values, float), "y", source)
    if ds["x"].size > 1 and ds["y"].size > 1 and abs(abs(dx) - abs(dy)) > 1e-6 * abs(dx):
        raise InputError(
            f"cells are not square (dx = {dx} m, dy = {dy} m)", source=source, variable="x",
        )
    if crs is not None:
        found = ds.rio.crs
        if found is None:
            raise InputError(
                "no coordinate reference system (no grid mapping / spatial_ref)",
                source=source, variable="spatial_ref",
                fix=f"write one with ds.rio.write_crs('{crs}') if the data are on {crs}",
            )
        if pyproj.CRS.from_user_input(found) != pyproj.CRS.from_user_input(crs):
            raise InputError(
                f"wrong CRS {found.to_string()} (expected {crs})", source=source,
                variable="spatial_ref", fix=f"reproject to {crs} with readers.regrid_to",
            )
    if like is not None:
        for name in ("x", "y"):
            a, b = np.asarray(ds[name].values, float), np.asarray(like[name].values, float)
            if a.shape != b.shape or not np.allclose(a, b, rtol=0, atol=1e-3):
                raise InputError(
                    f"grid mismatch in '{name}': {a.size} cells from {a[0]:.1f} to {a[-1]:.1f} m"
                    f" vs {b.size} cells from {b[0]:.1f} to {b[-1]:.1f} m"
                    if a.size and b.size else f"grid mismatch in '{name}'",
                    source=source, variable=name,
                    fix="build all inputs on the same grid (same --resolution)",
                )
    missing = [v for v in require if v not in ds.variables]
    if missing:
        raise InputError(
            f"missing variable(s) {', '.join(missing)}", source=source, variable=missing[0],
        )


def write_netcdf(ds: xr.Dataset, path: PathLike, *, check: bool = True,
                 encoding: dict[str, dict] | None = None) -> Path:
    """Write *ds* to NetCDF-4 atomically: into a temporary file next to *path*, then renamed.

    A failed write leaves neither a partial *path* nor the temporary file behind.

    Parameters
    ----------
    ds : xarray.Dataset
        Fields on the model grid.
    path : str or Path
        Output file.
    check : bool, default True
        Validate the grid and CRS with :func:`check_grid` first.
    encoding : dict, optional
        Passed to :meth:`xarray.Dataset.to_netcdf`.

    Returns
    -------
    Path
    """
    path = Path(path)
    if check:
        check_grid(ds, source=path)
    with atomic_path(path, suffix=".nc") as tmp:
        _without_encoding_clashes(ds).to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return path
