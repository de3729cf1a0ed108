"""South Polar Stereographic map helpers shared by every map of the project (EPSG:3031).

One place for the map set-up: the extent of a grid, its image origin, a cartopy
``SouthPolarStereo`` axes true to scale at 71°S (= EPSG:3031), the bathymetry-and-land
backdrop drawn from the environment's own fields (offline: no Natural Earth download), origin
stars and the atomic save. Used by :mod:`.environment_maps` (Figs 5.20-5.35) and
:mod:`.dispersal_maps` (Figs 5.35-5.38).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from ..io import atomic_path

if TYPE_CHECKING:
    import cartopy.crs as ccrs
    from cartopy.mpl.geoaxes import GeoAxes
    from matplotlib.figure import Figure
    from matplotlib.image import AxesImage

    from .._typing import PathLike

__all__ = [
    "cmocean",
    "draw_backdrop",
    "grid_extent",
    "image_origin",
    "mark_points",
    "polar_axes",
    "polar_projection",
    "save_figure",
]


def cmocean() -> ModuleType:
    """The cmocean module, imported without its matplotlib deprecation noise (cmocean 4.0)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import cmocean as cmo

    return cmo


def polar_projection() -> ccrs.SouthPolarStereo:
    """Cartopy's SouthPolarStereo with true scale at 71°S: EPSG:3031."""
    import cartopy.crs as ccrs

    return ccrs.SouthPolarStereo(true_scale_latitude=-71.0)


def grid_extent(ds: xr.Dataset) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) of the cell edges of *ds*'s ``x``/``y`` grid, m."""
    x = np.asarray(ds["x"].values, float)
    y = np.asarray(ds["y"].values, float)
    hx = abs(x[1] - x[0]) / 2.0 if x.size > 1 else 1.0
    hy = abs(y[1] - y[0]) / 2.0 if y.size > 1 else 1.0
    return (x.min() - hx, x.max() + hx, y.min() - hy, y.max() + hy)


def image_origin(ds: xr.Dataset) -> str:
    """``imshow`` origin of *ds*'s rows: "upper" when y decreases down the rows."""
    y = ds["y"].values
    return "upper" if y.size < 2 or y[0] > y[-1] else "lower"


def polar_axes(fig: Figure, nrows: int, ncols: int, index: int,
               ds: xr.Dataset) -> tuple[GeoAxes, ccrs.SouthPolarStereo]:
    """A polar-stereographic subplot of *fig* set to the extent of *ds*; returns (ax, proj)."""
    proj = polar_projection()
    ax = fig.add_subplot(nrows, ncols, index, projection=proj)
    ax.set_extent(grid_extent(ds), crs=proj)
    return ax, proj


def draw_backdrop(ax: GeoAxes, proj: ccrs.Projection, env: xr.Dataset) -> AxesImage:
    """Bathymetry (cmocean ``deep``, m) and land (grey) of *env* under the data layers."""
    kw = dict(extent=grid_extent(env), origin=image_origin(env), transform=proj,
              interpolation="nearest")
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    depth = np.where(ocean, np.asarray(env["depth"].transpose("y", "x").values, float), np.nan)
    vmax = max(float(np.nanmax(depth)) if np.isfinite(depth).any() else 1.0, 1.0)
    bathy = ax.imshow(depth, cmap=cmocean().cm.deep, vmin=0.0, vmax=vmax, zorder=0, **kw)
    ax.imshow(np.where(ocean, np.nan, 1.0), cmap="Greys", vmin=0.0, vmax=1.6, zorder=1, **kw)
    ax.gridlines(color="0.5", linewidth=0.3, alpha=0.6)
    return bathy


def mark_points(ax: GeoAxes, points: Mapping[str, tuple[float, float]], *,
                markersize: float = 14) -> None:
    """Red stars with labels at {label: (lat, lon)} (degrees)."""
    import cartopy.crs as ccrs

    geo = ccrs.PlateCarree()
    for label, (lat, lon) in points.items():
        ax.plot(lon, lat, marker="*", color="red", markersize=markersize,
                markeredgecolor="black", transform=geo, zorder=5)
        ax.annotate(label, xy=(lon, lat), xycoords=geo._as_mpl_transform(ax), xytext=(6, 6),
                    textcoords="offset points", fontsize=8, zorder=6)


def save_figure(fig: Figure, path: PathLike, **kwargs: Any) -> Path:
    """Write *fig* atomically (temporary file, then rename) in the format of *path*'s suffix."""
    path = Path(path)
    with atomic_path(path, suffix=path.suffix or ".png") as tmp:
        fig.savefig(tmp, format=(path.suffix.lstrip(".") or "png"), bbox_inches="tight",
                    **kwargs)
    return path
