"""All scenarios of an ensemble in one figure (Figs 5.36-5.38 of the thesis; issue 4 item 3).

Every panel is an arrival map in the style of :func:`~featherstar.dispersal.plot_arrival_map`:
colonised cells yellow (0 %) → red (100 %) by their arrival time relative to the scenario's
last arrival, over the bathymetry (cmocean ``deep``), land from the environment's own ocean
mask (offline: no Natural Earth), the snapped origins as red stars; the panel title gives the
scenario and its 100 % time in years with the × ``time_scale`` time in brackets, as in the
thesis's legends.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import InputError
from ..io import atomic_path
from .outputs import _extent, _star_origins, progress_cmap

__all__ = ["plot_scenario_panel"]


def _runs(results) -> list[tuple[str, np.ndarray, dict, float]]:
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


def plot_scenario_panel(results, env: xr.Dataset, path, *, ncols: int | None = None,
                        title: str | None = None, panel_size: float = 3.2) -> Path:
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
    import cartopy.crs as ccrs
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    with warnings.catch_warnings():  # cmocean 4.0 uses a deprecated ListedColormap argument
        warnings.simplefilter("ignore", DeprecationWarning)
        import cmocean

    runs = _runs(results)
    if not runs:
        raise InputError("no scenario to plot", variable="results")
    n = len(runs)
    ncols = max(1, min(int(ncols or 5), n))
    nrows = math.ceil(n / ncols)
    proj = ccrs.SouthPolarStereo(true_scale_latitude=-71.0)
    fig = Figure(figsize=(panel_size * ncols + 0.8, panel_size * nrows + 0.6), dpi=150)
    extent = _extent(env)
    origin = "upper" if env["y"].values[0] > env["y"].values[-1] else "lower"
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    depth = np.where(ocean, np.asarray(env["depth"].transpose("y", "x").values, float), np.nan)
    vmax = max(float(np.nanmax(depth)) if np.isfinite(depth).any() else 1.0, 1.0)
    land = np.where(ocean, np.nan, 1.0)
    axes = []
    cmap = progress_cmap()
    for k, (name, t, attrs, scale) in enumerate(runs):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection=proj)
        axes.append(ax)
        kw = dict(extent=extent, origin=origin, transform=proj, interpolation="nearest")
        ax.imshow(depth, cmap=cmocean.cm.deep, vmin=0.0, vmax=vmax, zorder=0, **kw)
        ax.imshow(land, cmap="Greys", vmin=0.0, vmax=1.6, zorder=1, **kw)
        total = float(np.nanmax(t)) if np.isfinite(t).any() else 0.0
        progress = np.where(np.isfinite(t), t / total if total > 0 else 0.0, np.nan)
        ax.imshow(progress, cmap=cmap, vmin=0.0, vmax=1.0, zorder=2, **kw)
        ax.set_extent(extent, crs=proj)
        ax.gridlines(color="0.5", linewidth=0.3, alpha=0.6)
        _star_origins(ax, xr.Dataset(attrs=attrs), proj)
        ax.set_title(f"{name}\n100 % = {total:.4g} years [{total * scale:.4g}]", fontsize=8)
    fig.colorbar(ScalarMappable(Normalize(0.0, 1.0), cmap=cmap), ax=axes, shrink=0.6,
                 pad=0.02, label="relative progress (1 = the panel's time)")
    if title:
        fig.suptitle(title, fontsize=11)
    path = Path(path)
    with atomic_path(path, suffix=path.suffix or ".png") as tmp:
        fig.savefig(tmp, format=(path.suffix.lstrip(".") or "png"), bbox_inches="tight")
    return path
