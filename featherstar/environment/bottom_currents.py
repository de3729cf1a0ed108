"""The bottom-layer current of ENV.nc (``bottom_current_x``, ``bottom_current_y``).

The thesis gave the bottom-dwelling adults the surface current (its own caveat, Sec 6.4).
A reanalysis's bottom layer can be added to an environment instead: the mean current of the
deepest valid level of CMEMS GLORYS12V1 (:func:`.readers.read_glorys_bottom`), brought to
the model grid the way the surface currents are (:func:`.readers.pad_longitudes`,
:func:`.readers.regrid_to` bilinear, then :func:`.currents.currents_on_grid`, i.e.
:func:`.grid.rotate_to_grid` with the grid convergence, and the same coastal boundary,
:func:`.currents.with_coastal_boundary`). Model ocean cells that the reanalysis has as land
or does not cover (its coast differs; GLORYS stops at 80°S) take the nearest reanalysis
value, counted in the provenance. The dispersal engine uses the layer when a scenario asks
for ``swim_layer = "bottom"``; larvae always drift in the surface current.

Layout: ``DATA_DIR/glorys12_monthly/*.nc`` (``featherstar data list`` gives the
``copernicusmarine subset`` command).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .._typing import ArrayLike, PathLike
from ..errors import InputError
from .contract import BOTTOM_CURRENTS

__all__ = ["BOTTOM_SOURCES", "add_bottom_currents", "bottom_currents_on_grid", "glorys_files"]

#: Sources of the bottom layer (``featherstar env build --bottom-currents``).
BOTTOM_SOURCES = ("glorys",)


def glorys_files(data_dir: PathLike | None = None) -> list[Path]:
    """The GLORYS12V1 files (``*.nc``) of the data directory, or how to get them.

    Raises
    ------
    InputError
        No ``.nc`` file in ``DATA_DIR/glorys12_monthly`` (the fix is the download command).
    """
    from .catalog import default_data_dir, get_source, how_to_get
    from .readers.glorys import GLORYS_NAME

    source = get_source(GLORYS_NAME)
    folder = Path(data_dir or default_data_dir()) / (source.folder or source.name)
    files = sorted(folder.glob("*.nc")) if folder.is_dir() else []
    if not files:
        raise InputError("no GLORYS12V1 file (*.nc) for the bottom currents", source=folder,
                         variable="--bottom-currents", fix=how_to_get(GLORYS_NAME))
    return files


def _nearest_fill(values: np.ndarray, where: np.ndarray) -> tuple[np.ndarray, int]:
    """*values* with the NaN cells of *where* set to the nearest finite value."""
    from scipy.ndimage import distance_transform_edt

    finite = np.isfinite(values)
    holes = where & ~finite
    if not holes.any() or not finite.any():
        return values, 0
    _, (iy, ix) = distance_transform_edt(~finite, return_indices=True)
    out = values.copy()
    out[holes] = values[iy[holes], ix[holes]]
    return out, int(holes.sum())


def bottom_currents_on_grid(layer: xr.Dataset, grid: xr.Dataset, ocean: ArrayLike, *,
                            coastal_boundary: bool = True,
                            coastal_width: float = 25e3) -> xr.Dataset:
    """East/north bottom currents on the model grid, in grid axes (the ENV.nc pair).

    Parameters
    ----------
    layer : xarray.Dataset
        ``u_east``, ``v_north`` (m s-1) on a regular lon/lat grid with a CRS, e.g.
        :func:`.readers.read_glorys_bottom`.
    grid : xarray.Dataset
        The model grid or an environment on it (``x``, ``y``, ``lon``, ``lat``, CRS; its
        ``grid_convergence`` when present).
    ocean : array_like of bool (y, x)
        Ocean cells of the model.
    coastal_boundary : bool, optional
        Remove the onshore component next to the coast, as for the surface current.
    coastal_width : float, optional
        e-folding distance of that condition beyond the first 1.5 cells, m.

    Returns
    -------
    xarray.Dataset
        ``bottom_current_x``, ``bottom_current_y`` (m s-1, grid axes, NaN on land) with CF
        attributes and provenance (including the number of nearest-filled cells).
    """
    from .currents import coast_distance_of, currents_on_grid, with_coastal_boundary
    from .readers import pad_longitudes, regrid_to

    ocean = np.asarray(ocean).astype(bool)
    lon = np.asarray(layer["lon"].values, dtype=float)
    field = xr.Dataset({k: layer[k] for k in ("u_east", "v_north")}, attrs=layer.attrs)
    if lon.size > 1 and lon.max() - lon.min() + abs(lon[1] - lon[0]) >= 359.9:
        field = xr.Dataset({k: pad_longitudes(v) for k, v in field.data_vars.items()},
                           attrs=layer.attrs)
    field = field.rio.write_crs(layer.rio.crs or "EPSG:4326")
    regridded = regrid_to(field, grid, "bilinear")
    coords = {"y": grid["y"].values, "x": grid["x"].values}
    mean = xr.Dataset(coords=coords)
    if not (np.isfinite(np.asarray(regridded["u_east"].values)) & ocean).any():
        raise InputError("the bottom-current field covers no ocean cell of the model grid",
                         source=layer.attrs.get("source_files"), variable="u_east",
                         fix="download the Southern Ocean box of `featherstar data list` "
                             "(south of 50°S, all longitudes)")
    filled = 0
    for name in ("u_east", "v_north"):
        values, n = _nearest_fill(np.asarray(regridded[name].values, dtype=float), ocean)
        filled = max(filled, n)
        mean[name] = (("y", "x"), values, dict(regridded[name].attrs))
    convergence = grid if "grid_convergence" in grid else None
    cur = currents_on_grid(mean, convergence)
    if coastal_boundary:
        res = abs(float(grid["x"][1] - grid["x"][0]))
        cur = with_coastal_boundary(cur, coast_distance_of(ocean, res), convergence=convergence,
                                    width=coastal_width)
    note = (f"; {filled} model ocean cells outside the reanalysis ocean took the nearest "
            "reanalysis value (before the rotation)") if filled else ""
    out = xr.Dataset(coords=coords)
    for name, axis, src in ((BOTTOM_CURRENTS[0], "x", "current_x"),
                            (BOTTOM_CURRENTS[1], "y", "current_y")):
        out[name] = (("y", "x"), np.where(ocean, cur[src].values, np.nan), {
            "long_name": f"mean bottom current along grid {axis} (EPSG:3031 "
                         f"{'easting' if axis == 'x' else 'northing'} axis)",
            "units": "m s-1", "grid_mapping": "spatial_ref",
            "provenance": cur[src].attrs.get("provenance", "") + note})
    return out


def add_bottom_currents(env: xr.Dataset, source: str = "glorys", *,
                        data_dir: PathLike | None = None,
                        years: tuple[int, int] | None = None,
                        files: Sequence[PathLike] | None = None,
                        coastal_boundary: bool = True,
                        coastal_width: float = 25e3) -> xr.Dataset:
    """*env* with ``bottom_current_x/y`` from a reanalysis's bottom layer.

    Parameters
    ----------
    env : xarray.Dataset
        An environment (ENV.nc contract) with its CRS.
    source : {"glorys"}
        The reanalysis (:data:`BOTTOM_SOURCES`).
    data_dir : str or Path, optional
        Data directory (default :func:`.catalog.default_data_dir`).
    years : (int, int), optional
        Years averaged (every month needed; default every month of the files).
    files : list of paths, optional
        The files themselves (default :func:`glorys_files` of *data_dir*).
    coastal_boundary, coastal_width
        As for the surface current (:func:`bottom_currents_on_grid`).

    Returns
    -------
    xarray.Dataset
        A copy of *env* with the pair and the global attributes ``bottom_currents_source``
        and ``provenance_bottom_currents``.

    Raises
    ------
    InputError
        Unknown source, missing files (with the download command), bad files or months.
    """
    from .readers import read_glorys_bottom

    kind = str(source).strip().lower()
    if kind not in BOTTOM_SOURCES:
        raise InputError(f"unknown bottom-current source {source!r}",
                         variable="--bottom-currents",
                         fix=f"use one of {', '.join(BOTTOM_SOURCES)}")
    paths = [Path(p) for p in files] if files is not None else glorys_files(data_dir)
    layer = read_glorys_bottom(paths, years)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    pair = bottom_currents_on_grid(layer, env, ocean, coastal_boundary=coastal_boundary,
                                   coastal_width=coastal_width)
    out = env.copy()
    for name in BOTTOM_CURRENTS:
        out[name] = pair[name].assign_coords(y=env["y"], x=env["x"])
        out[name].encoding.pop("grid_mapping", None)
    out.attrs = dict(env.attrs)
    out.attrs["bottom_currents_source"] = kind
    out.attrs["provenance_bottom_currents"] = (
        f"observed: CMEMS GLORYS12V1 monthly means, deepest valid level of each column, "
        f"months {layer.attrs.get('months', '')} ({paths[0].parent})")
    return out
