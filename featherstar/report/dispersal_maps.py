"""Dispersal maps: arrival times (Figs 5.36-5.38), habitat and drift reach (Fig 5.35), panels.

* :func:`plot_arrival_map` — colonised cells yellow (0 %) → red (100 %) by their arrival time
  relative to the last arrival (the thesis's "relative progress"), over the bathymetry, the
  origins as red stars; the legend gives 100 % in years and, in brackets, × ``time_scale``;
* :func:`plot_habitat_map` — habitable (yellow) and drift-reachable (olive) cells;
* :func:`plot_scenario_panel` — every scenario of an ensemble in one figure.

Land comes from the environment's own ocean mask (offline), bathymetry with cmocean's
``deep`` (:mod:`.maps`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ..dispersal.scenario import NAMED_ORIGINS
from ..errors import InputError
from .maps import (
    draw_backdrop,
    grid_extent,
    image_origin,
    mark_points,
    polar_axes,
    save_figure,
)

if TYPE_CHECKING:
    import cartopy.crs as ccrs
    from cartopy.mpl.geoaxes import GeoAxes
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure

    from .._typing import PathLike

__all__ = ["plot_arrival_map", "plot_habitat_map", "plot_scenario_panel", "progress_cmap"]


def progress_cmap() -> ListedColormap:
    """Yellow -> red colour map of relative colonisation progress (Figs 5.36-5.38).

    Matplotlib's ``YlOrRd`` without its palest third, so that the earliest arrivals stay
    visible over the pale shallow shelf of the bathymetry.
    """
    from matplotlib import colormaps
    from matplotlib.colors import ListedColormap

    return ListedColormap(colormaps["YlOrRd"](np.linspace(0.3, 1.0, 256)), name="progress")


def _origin_points(attrs: Mapping) -> dict:
    """{label: (lat, lon)} of the cells a run's origins were placed in."""
    return {o["label"]: (o["cell_lat"], o["cell_lon"])
            for o in json.loads(attrs.get("origins", "[]") or "[]")}


def _single_map(env: xr.Dataset,
                title: str | None) -> tuple[Figure, GeoAxes, ccrs.SouthPolarStereo]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 7.0), dpi=150)
    ax, proj = polar_axes(fig, 1, 1, 1, env)
    draw_backdrop(ax, proj, env)
    if title:
        ax.set_title(title, fontsize=10)
    return fig, ax, proj


def plot_arrival_map(run: xr.Dataset, env: xr.Dataset, path: PathLike, *, title: str | None = None,
                     time_scale: float | None = None) -> Path:
    """Arrival map in the style of Fig 5.36-5.38, written atomically as PNG.

    Parameters
    ----------
    run : xarray.Dataset
        Result of :func:`~featherstar.dispersal.simulate`.
    env : xarray.Dataset
        Its environment (bathymetry and land).
    path : str or path
        Output image (PNG).
    title : str, optional
        Figure title (default: scenario name and origins).
    time_scale : float, optional
        Factor of the bracketed time in the legend (default: the scenario's, 16).

    Returns
    -------
    pathlib.Path

    Notes
    -----
    Colonised cells are coloured yellow (0 %) to red (100 %) by their arrival time relative
    to the last arrival (the thesis's "relative progress"); the legend gives 100 % in years and,
    in brackets, × ``time_scale``. The origin is a red star.
    """
    scenario = json.loads(run.attrs.get("scenario", "{}") or "{}")
    time_scale = float(scenario.get("time_scale", 16.0)) if time_scale is None else time_scale
    t = np.asarray(run["arrival_time"].values, float)
    total = float(np.nanmax(t)) if np.isfinite(t).any() else 0.0
    if title is None:
        labels = "+".join(str(o["label"]) for o in json.loads(run.attrs.get("origins", "[]")))
        title = f"{scenario.get('name') or 'dispersal'} from {labels}"
    fig, ax, proj = _single_map(env, title)
    progress = np.where(np.isfinite(t), t / total if total > 0 else 0.0, np.nan)
    im = ax.imshow(progress, extent=grid_extent(env), origin=image_origin(env), transform=proj,
                   cmap=progress_cmap(), vmin=0.0, vmax=1.0, interpolation="nearest", zorder=2)
    mark_points(ax, _origin_points(run.attrs))
    cbar = fig.colorbar(im, ax=ax, shrink=0.7, pad=0.03)
    cbar.set_label(f"relative progress (1 = {total:.4g} years [{total * time_scale:.4g}])")
    return save_figure(fig, path)


def plot_habitat_map(reach: xr.Dataset, env: xr.Dataset, path: PathLike, *,
                     title: str | None = None,
                     origins: Mapping[str, tuple[float, float]] | None = None) -> Path:
    """Habitable (yellow) and drift-reachable (olive) cells as in Fig 5.35, PNG (atomic).

    Parameters
    ----------
    reach : xarray.Dataset
        Result of :func:`~featherstar.dispersal.drift_reachable` (``habitable``,
        ``drift_reachable``).
    env : xarray.Dataset
        The environment (bathymetry and land).
    path : str or path
        Output image (PNG).
    title : str, optional
        Figure title.
    origins : dict, optional
        {label: (lat, lon)} to mark with stars (default: the five origins of Tab 5.10).

    Returns
    -------
    pathlib.Path
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    fig, ax, proj = _single_map(env, title or "habitable and drift-reachable")
    hab = np.asarray(reach["habitable"].values).astype(bool)
    drift = np.asarray(reach["drift_reachable"].values).astype(bool)
    classes = np.where(hab, 2.0, np.where(drift, 1.0, np.nan))
    cmap = ListedColormap(["#808000", "#ffd700"])
    ax.imshow(classes, extent=grid_extent(env), origin=image_origin(env), transform=proj,
              cmap=cmap, vmin=0.5, vmax=2.5, interpolation="nearest", zorder=2)
    mark_points(ax, origins if origins is not None else NAMED_ORIGINS, markersize=12)
    ax.legend(handles=[Patch(color="#ffd700", label="habitable"),
                       Patch(color="#808000", label="reachable by larval drift")],
              loc="lower left", fontsize=8)
    return save_figure(fig, path)


def _runs(results: xr.Dataset | Sequence[xr.Dataset]) -> list[tuple[str, np.ndarray, dict, float]]:
    """(name, arrival years (y, x), run attrs, time scale) per scenario."""
    if isinstance(results, xr.Dataset):
        if "scenario" not in results["arrival_time"].dims:
            results = [results]
        else:
            origins = json.loads(results.attrs.get("origins", "[]"))
            scales = (results["time_scale"].values if "time_scale" in results
                      else np.full(results.sizes["scenario"], 16.0))
            return [(str(name), np.asarray(results["arrival_time"].isel(scenario=k).transpose(
                "y", "x").values, float), {"origins": json.dumps(origins[k] if k < len(
                    origins) else [])}, float(scales[k]))
                for k, name in enumerate(results["scenario"].values)]
    out = []
    for run in results:
        scenario = json.loads(run.attrs.get("scenario", "{}"))
        out.append((str(scenario.get("name") or run.attrs.get("title", "run")),
                    np.asarray(run["arrival_time"].transpose("y", "x").values, float),
                    dict(run.attrs), float(scenario.get("time_scale", 16.0))))
    return out


def plot_scenario_panel(results: xr.Dataset | Sequence[xr.Dataset], env: xr.Dataset,
                        path: PathLike, *, ncols: int | None = None, title: str | None = None,
                        panel_size: float = 3.2) -> Path:
    """Arrival maps of all scenarios in one figure (Figs 5.36-5.38), PNG written atomically.

    Parameters
    ----------
    results : xarray.Dataset or list of xarray.Dataset
        An ensemble (:func:`~featherstar.dispersal.ensemble.run_ensemble`, with a
        ``scenario`` dimension) or a list of :func:`~featherstar.dispersal.simulate` results.
    env : xarray.Dataset
        Their environment (bathymetry, land).
    path : str or path
        Output image (PNG, or any format matplotlib writes).
    ncols : int, optional
        Panels per row (default 5, the five origins of Tab 5.10, or fewer scenarios).
    title : str, optional
        Figure title.
    panel_size : float, optional
        Width of one panel, inches.

    Returns
    -------
    pathlib.Path
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    runs = _runs(results)
    if not runs:
        raise InputError("no scenario to plot", variable="results")
    n = len(runs)
    ncols = max(1, min(int(ncols or 5), n))
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(panel_size * ncols + 0.8, panel_size * nrows + 0.6), dpi=150)
    kw = dict(extent=grid_extent(env), origin=image_origin(env), interpolation="nearest")
    axes = []
    cmap = progress_cmap()
    for k, (name, t, attrs, scale) in enumerate(runs):
        ax, proj = polar_axes(fig, nrows, ncols, k + 1, env)
        axes.append(ax)
        draw_backdrop(ax, proj, env)
        total = float(np.nanmax(t)) if np.isfinite(t).any() else 0.0
        progress = np.where(np.isfinite(t), t / total if total > 0 else 0.0, np.nan)
        ax.imshow(progress, cmap=cmap, vmin=0.0, vmax=1.0, zorder=2, transform=proj, **kw)
        mark_points(ax, _origin_points(attrs))
        ax.set_title(f"{name}\n100 % = {total:.4g} years [{total * scale:.4g}]", fontsize=8)
    fig.colorbar(ScalarMappable(Normalize(0.0, 1.0), cmap=cmap), ax=axes, shrink=0.6,
                 pad=0.02, label="relative progress (1 = the panel's time)")
    if title:
        fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)
