"""Map of the dispersal habitat with occurrence records on it (``env check-occurrences``).

The habitable cells of :func:`featherstar.dispersal.habitat_check.check_occurrences` in gold
over the bathymetry and land of the environment (:mod:`.maps`), the records as dots: dark
green in a habitable cell, magenta in an ocean cell that is not; black crosses on land and off
the grid, grey plus signs north of 60°S (where the map reaches them); absences as open white
circles. The legend counts each class.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dispersal.habitat_check import STATUS, HabitatCheck
from .maps import draw_backdrop, grid_extent, image_origin, polar_axes, save_figure

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.artist import Artist

    from .._typing import PathLike

__all__ = ["plot_occurrence_map"]

#: Marker style per record status (records without a position are not drawn).
_STYLE: dict[str, dict[str, Any]] = {
    "habitable": dict(marker="o", color="#1b7837", markeredgecolor="white", markersize=4.5),
    "not habitable": dict(marker="o", color="#c51b7d", markeredgecolor="white",
                          markersize=4.5),
    "on land": dict(marker="x", color="black", markersize=5),
    "off the grid": dict(marker="x", color="0.4", markersize=5),
    "north of 60S": dict(marker="+", color="0.25", markersize=6),
}


def plot_occurrence_map(check: HabitatCheck, env: xr.Dataset, path: PathLike, *,
                        title: str | None = None, dpi: int = 150) -> Path:
    """Habitat (gold) with the occurrence records on it, PNG written atomically.

    Parameters
    ----------
    check : HabitatCheck
        Result of :func:`~featherstar.dispersal.habitat_check.check_occurrences`.
    env : xarray.Dataset
        Its environment (bathymetry and land).
    path : str or path
        Output image (PNG, or any format matplotlib writes).
    title : str, optional
        Figure title (default: the share of the records in habitable cells and the chance
        rate).
    dpi : int, optional
        Image resolution.

    Returns
    -------
    pathlib.Path
    """
    import cartopy.crs as ccrs
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig = Figure(figsize=(7.5, 7.0), dpi=150)
    ax, proj = polar_axes(fig, 1, 1, 1, env)
    draw_backdrop(ax, proj, env)
    ax.imshow(np.where(check.habitable, 1.0, np.nan), extent=grid_extent(env),
              origin=image_origin(env), transform=proj, cmap=ListedColormap(["#ffd700"]),
              vmin=0.0, vmax=1.0, interpolation="nearest", zorder=2)
    geo = ccrs.PlateCarree()
    n_habitable = int(check.habitable.sum())
    handles: list[Artist] = [Patch(color="#ffd700", label=f"habitable ({n_habitable} cells)")]
    for name, style in _STYLE.items():
        sel = check.status == STATUS.index(name)
        if not sel.any():
            continue
        ax.plot(check.lon[sel], check.lat[sel], linestyle="none", transform=geo, zorder=4,
                **style)
        handles.append(Line2D([], [], linestyle="none", label=f"record, {name} "
                              f"({int(sel.sum())})", **style))
    if (check.absence_status is not None and check.absence_lon is not None
            and check.absence_lat is not None):  # all three or none (habitat_check)
        sel = check.absence_status <= STATUS.index("not habitable")
        if sel.any():
            style = dict(marker="o", markerfacecolor="none", markeredgecolor="white",
                         markersize=5)
            ax.plot(check.absence_lon[sel], check.absence_lat[sel], linestyle="none",
                    transform=geo, zorder=3, **style)
            handles.append(Line2D([], [], linestyle="none", label=f"absence ({int(sel.sum())})",
                                  **style))
    if title is None:
        block = check.summary["all"]
        title = (f"{block['n_records']} records: {block['share_habitable']:.0%} in habitable "
                 f"cells (chance {block['chance_habitable_ocean']:.0%} of the ocean, "
                 f"{block['chance_habitable_shelf'] or 0:.0%} of the shelf)")
    ax.set_title(title, fontsize=9)
    ax.legend(handles=handles, loc="lower left", fontsize=7, framealpha=0.85)
    return save_figure(fig, path, dpi=dpi)
