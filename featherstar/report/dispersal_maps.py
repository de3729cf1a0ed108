"""Dispersal maps: arrival times (Figs 5.36-5.38), habitat and drift reach (Fig 5.35), panels.

* :func:`plot_arrival_map` — colonised cells yellow (0 %) → red (100 %) by their arrival time
  relative to the last arrival (the thesis's "relative progress"), over the bathymetry, the
  origins as red stars; the legend gives 100 % in years and, in brackets, × ``time_scale``;
* :func:`plot_habitat_map` — habitable (yellow) and drift-reachable (olive) cells;
* :func:`plot_scenario_panel` — every scenario of an ensemble in one figure: colonisation
  time over each map's time to 90 % (or in years on one log scale), over the habitat in grey.

Land comes from the environment's own ocean mask (offline), bathymetry with cmocean's
``deep`` (:mod:`.maps`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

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

__all__ = [
    "PANEL_COLOURS",
    "panel_colour_values",
    "panel_time_limits",
    "plot_arrival_map",
    "plot_habitat_map",
    "plot_scenario_panel",
    "progress_cmap",
    "time_to_share",
]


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


class _Run(NamedTuple):
    name: str
    arrival: np.ndarray           # (y, x) years, NaN never
    attrs: dict
    time_scale: float
    habitable: np.ndarray | None  # (y, x) bool


def _runs(results: xr.Dataset | Sequence[xr.Dataset]) -> list[_Run]:
    """Name, arrival years, run attrs, time scale and habitat of every scenario."""
    def hab(ds: xr.Dataset, **sel: int) -> np.ndarray | None:
        if "habitable" not in ds:
            return None
        da = ds["habitable"]
        da = da.isel({k: v for k, v in sel.items() if k in da.dims})
        return np.asarray(da.transpose("y", "x").values).astype(bool)

    if isinstance(results, xr.Dataset):
        if "scenario" not in results["arrival_time"].dims:
            results = [results]
        else:
            origins = json.loads(results.attrs.get("origins", "[]"))
            scales = (results["time_scale"].values if "time_scale" in results
                      else np.full(results.sizes["scenario"], 16.0))
            return [_Run(str(name), np.asarray(results["arrival_time"].isel(scenario=k)
                                               .transpose("y", "x").values, float),
                         {"origins": json.dumps(origins[k] if k < len(origins) else [])},
                         float(scales[k]), hab(results, scenario=k))
                    for k, name in enumerate(results["scenario"].values)]
    out = []
    for run in results:
        scenario = json.loads(run.attrs.get("scenario", "{}"))
        out.append(_Run(str(scenario.get("name") or run.attrs.get("title", "run")),
                        np.asarray(run["arrival_time"].transpose("y", "x").values, float),
                        dict(run.attrs), float(scenario.get("time_scale", 16.0)), hab(run)))
    return out


#: Colour scales of :func:`plot_scenario_panel`.
PANEL_COLOURS = ("t90", "log")


def panel_time_limits(arrivals: Sequence[np.ndarray]) -> tuple[float, float]:
    """Limits of the panel's logarithmic colour scale, years: from the data of every panel.

    The lower limit is the earliest arrival after t = 0 (the origins, at 0, take its colour),
    the upper the latest arrival of any panel; with no arrival after 0 anywhere, (0.1, 1).
    """
    times = np.concatenate([np.ravel(a) for a in arrivals]) if len(arrivals) else np.array([])
    times = times[np.isfinite(times) & (times > 0)]
    if times.size == 0:
        return 0.1, 1.0
    low, high = float(times.min()), float(times.max())
    return (low, high) if high > low else (low / 2.0, high * 2.0)


def time_to_share(arrival: np.ndarray, share: float) -> float:
    """Time by which ⌈share·n⌉ of the n colonised cells are colonised, years (NaN: none).

    The definition of the summary's ``years_to_90`` (:func:`~featherstar.dispersal.summarise`)
    applied to the colonised cells of one map.
    """
    t = np.sort(np.ravel(arrival)[np.isfinite(np.ravel(arrival))])
    return float(t[max(math.ceil(share * t.size) - 1, 0)]) if t.size else math.nan


def panel_colour_values(arrival: np.ndarray, colour: str = "t90",
                        limits: tuple[float, float] | None = None) -> np.ndarray:
    """The values :func:`plot_scenario_panel` colours a map by (NaN: not colonised).

    Parameters
    ----------
    arrival : numpy.ndarray
        Arrival times, years (NaN never).
    colour : {"t90", "log"}
        ``"t90"``: the time divided by the map's own :func:`time_to_share` (0.9), so the
        colour bar runs 0-1 in every map and the last 10 % are above 1; ``"log"``: the time
        in years, raised to the lower limit of *limits* (the origins at 0).
    limits : tuple of float, optional
        (low, high) of the log scale (:func:`panel_time_limits` of this map by default).
    """
    t = np.asarray(arrival, dtype=float)
    if colour == "t90":
        t90 = time_to_share(t, 0.9)
        return t / t90 if t90 > 0 else np.where(np.isfinite(t), 0.0, np.nan)
    if colour == "log":
        low = (limits or panel_time_limits([t]))[0]
        return np.where(np.isfinite(t), np.maximum(t, low), np.nan)
    raise InputError(f"unknown colour scale {colour!r}", variable="colour",
                     fix=f"use one of {', '.join(PANEL_COLOURS)}")


def _years(value: float) -> str:
    """A time in years for a title: 3 significant digits, whole years from 100 on."""
    return f"{value:.3g}" if abs(value) < 100 else f"{value:,.0f}".replace(",", " ")


def plot_scenario_panel(results: xr.Dataset | Sequence[xr.Dataset], env: xr.Dataset,
                        path: PathLike, *, ncols: int | None = None, title: str | None = None,
                        panel_size: float = 3.2, colour: str = "t90") -> Path:
    """Arrival maps of all scenarios in one figure (Figs 5.36-5.38), PNG written atomically.

    Parameters
    ----------
    results : xarray.Dataset or list of xarray.Dataset
        An ensemble (:func:`~featherstar.dispersal.ensemble.run_ensemble`, with a
        ``scenario`` dimension) or a list of :func:`~featherstar.dispersal.simulate` results.
    env : xarray.Dataset
        Their environment (depth, land).
    path : str or path
        Output image (PNG, or any format matplotlib writes).
    ncols : int, optional
        Panels per row (default 5, the five origins of Tab 5.10, or fewer scenarios).
    title : str, optional
        Figure title.
    panel_size : float, optional
        Width of one panel, inches.
    colour : {"t90", "log"}, optional
        Colour scale (:func:`panel_colour_values`): ``"t90"`` (default) each map's time over
        its own time to 90 % of its colonised cells, the last 10 % in dark brown; ``"log"``
        the time in years on one logarithmic scale shared by every panel, from the earliest
        to the latest arrival of any (:func:`panel_time_limits`), for comparing panels.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    Both scales show the spread inside a map: a circum-Antarctic ring 90 % colonised by 40
    years but finished at 300 is not one flat colour, as it is with the time relative to the
    last arrival. Under the colonised cells the run's habitat is light grey, over a pale
    bathymetry and grey land. Each title gives the number of colonised cells and the times
    to 90 % and to all of them, years; the colour-bar label states the scale and the factor
    of the thesis's years (× 16).
    """
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Colormap, ListedColormap, LogNorm, Normalize
    from matplotlib.figure import Figure

    if colour not in PANEL_COLOURS:
        raise InputError(f"unknown colour scale {colour!r}", variable="colour",
                         fix=f"use one of {', '.join(PANEL_COLOURS)}")
    runs = _runs(results)
    if not runs:
        raise InputError("no scenario to plot", variable="results")
    n = len(runs)
    ncols = max(1, min(int(ncols or 5), n))
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(panel_size * ncols + 0.8, panel_size * nrows + 0.9), dpi=150)
    kw = dict(extent=grid_extent(env), origin=image_origin(env), interpolation="nearest")
    cmap: Colormap = ListedColormap(colormaps["plasma"](np.linspace(0.0, 0.9, 256)),
                                    name="arrival")
    limits = panel_time_limits([r.arrival for r in runs])
    norm: Normalize
    if colour == "log":
        norm = LogNorm(*limits, clip=True)
    else:
        norm = Normalize(0.0, 1.0)
        cmap = cmap.with_extremes(over="#3b0f0f")  # the last 10 % of the colonised cells
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    depth = np.where(ocean, np.asarray(env["depth"].transpose("y", "x").values, float), np.nan)
    deepest = max(float(np.nanmax(depth)) if np.isfinite(depth).any() else 1.0, 1.0)
    pale = ListedColormap(colormaps["Blues"](np.linspace(0.05, 0.35, 64)))
    axes = []
    for k, run in enumerate(runs):
        ax, proj = polar_axes(fig, nrows, ncols, k + 1, env)
        axes.append(ax)
        ax.imshow(depth, cmap=pale, vmin=0.0, vmax=deepest, zorder=0, transform=proj, **kw)
        ax.imshow(np.where(ocean, np.nan, 1.0), cmap=ListedColormap(["#7f7f7f"]), zorder=1,
                  transform=proj, **kw)
        if run.habitable is not None:
            ax.imshow(np.where(run.habitable, 1.0, np.nan), cmap=ListedColormap(["#cfcfcf"]),
                      zorder=2, transform=proj, **kw)
        t = run.arrival
        ax.imshow(panel_colour_values(t, colour, limits), cmap=cmap, norm=norm, zorder=3,
                  transform=proj, **kw)
        mark_points(ax, _origin_points(run.attrs), markersize=9)
        n_col = int(np.isfinite(t).sum())
        if n_col > 1:
            t90, t100, f = time_to_share(t, 0.9), time_to_share(t, 1.0), run.time_scale
            text = (f"{run.name}: {n_col} cells\n90 % by {_years(t90)} y [{_years(t90 * f)}]"
                    f"\nall by {_years(t100)} y [{_years(t100 * f)}]")
        else:
            text = f"{run.name}:\n{'the origin only' if n_col else 'nothing colonised'}"
        ax.set_title(text, fontsize=7.5)
    scales = sorted({r.time_scale for r in runs})
    scale = f"× {scales[0]:g}" if len(scales) == 1 else "× each scenario's time scale"
    cbar = fig.colorbar(ScalarMappable(norm, cmap=cmap), ax=axes, shrink=0.6, pad=0.02,
                        extend="max" if colour == "t90" else "neither")
    if colour == "t90":
        label = ("colonisation time ÷ the map's time to 90 %\n"
                 f"of its colonised cells (titles: years [{scale}])\n"
                 "dark brown: the last 10 %; light grey: habitable")
    else:
        label = (f"colonisation time, years (log scale)\n(titles: years [{scale}])\n"
                 "light grey: habitable")
    cbar.set_label(label, fontsize=7)
    if title:
        fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)
