"""Maps of an environment (ENV.nc): the Fig 5.20-5.35 family, South Polar Stereographic.

Drawn with cartopy and cmocean, offline: land and ice shelves come from the environment's own
fields, never from Natural Earth downloads.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from .maps import cmocean as cmocean_module
from .maps import grid_extent, polar_axes, save_figure

if TYPE_CHECKING:
    import cartopy.crs as ccrs
    import xarray as xr
    from cartopy.mpl.geoaxes import GeoAxes
    from matplotlib.colors import Colormap, LogNorm, Normalize
    from matplotlib.figure import Figure
    from matplotlib.ticker import FixedLocator

    from .._typing import ArrayLike, BoolArray, FloatArray


def _panel(fig: Figure, n: int, index: int, ds: xr.Dataset, values: ArrayLike, *, title: str,
           cmap: Colormap, label: str, norm: Normalize | None = None, vmin: float | None = None,
           vmax: float | None = None,
           arrows: tuple[ArrayLike, ArrayLike] | None = None) -> GeoAxes:
    """One South-Polar-Stereographic map panel; land and ice shelves from the fields.

    ``arrows``: optional (u_x, u_y) in grid axes (EPSG:3031 = the map's axes), drawn as unit
    direction arrows on a coarse subsample of the ocean cells.
    """
    import matplotlib.colors as mcolors
    import numpy as np

    x, y = ds["x"].values, ds["y"].values
    extent = grid_extent(ds)
    ax, proj = polar_axes(fig, 1, n, index, ds)
    ocean = np.asarray(ds["ocean"].values).astype(bool)
    land = np.where(ocean, np.nan, 1.0)
    ax.imshow(land, extent=extent, transform=proj, origin="upper",
              cmap=mcolors.ListedColormap(["#d9d4c7"]), interpolation="nearest", zorder=0)
    if "ice_shelf" in ds:
        shelf = np.where(np.asarray(ds["ice_shelf"].values).astype(bool), 1.0, np.nan)
        ax.imshow(shelf, extent=extent, transform=proj, origin="upper",
                  cmap=mcolors.ListedColormap(["#f4f8fb"]), interpolation="nearest", zorder=1)
    image = ax.imshow(np.where(ocean, values, np.nan), extent=extent, transform=proj,
                      origin="upper", cmap=cmap, norm=norm, vmin=None if norm else vmin,
                      vmax=None if norm else vmax, interpolation="nearest", zorder=2)
    if ocean.any() and not ocean.all():
        ax.contour(x, y, ocean.astype(float), levels=[0.5], colors="0.35", linewidths=0.4,
                   transform=proj, zorder=3)
    if arrows is not None:
        _direction_arrows(ax, proj, x, y, ocean, *arrows)
    gl = ax.gridlines(crs=_plate_carree(), linewidth=0.3, color="0.5", alpha=0.6,
                      linestyle=":")
    gl.ylocator = _locator([-80, -70, -60, -50])
    ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=ax, shrink=0.75, pad=0.02, label=label)
    return ax


def _direction_arrows(ax: GeoAxes, proj: ccrs.Projection, x: FloatArray, y: FloatArray,
                      ocean: BoolArray, u_x: ArrayLike, u_y: ArrayLike,
                      n_arrows: int = 45) -> None:
    """Unit arrows of the flow direction on about ``n_arrows`` x ``n_arrows`` ocean cells."""
    import numpy as np

    step = max(1, int(round(max(x.size, y.size) / n_arrows)))
    sl = (slice(step // 2, None, step), slice(step // 2, None, step))
    xx, yy = np.meshgrid(x, y)
    ux, uy = np.asarray(u_x, float)[sl], np.asarray(u_y, float)[sl]
    speed = np.hypot(ux, uy)
    ok = np.asarray(ocean)[sl] & np.isfinite(speed) & (speed > 0)
    ax.quiver(xx[sl][ok], yy[sl][ok], (ux / np.where(ok, speed, 1.0))[ok],
              (uy / np.where(ok, speed, 1.0))[ok], transform=proj, color="0.15",
              scale=n_arrows * 1.3, width=0.0022, headwidth=3.5, zorder=4)


def _plate_carree() -> ccrs.PlateCarree:
    import cartopy.crs as ccrs

    return ccrs.PlateCarree()


def _locator(values: Sequence[float]) -> FixedLocator:
    import matplotlib.ticker as mticker

    return mticker.FixedLocator(values)


def plot_environment(ds: xr.Dataset, out_dir: Path, *, dpi: int = 110) -> list[Path]:
    """Write the Fig 5.20-5.35 family of maps of an ENV.nc dataset (PNG, offline).

    Land (and ice shelves, when an ``ice_shelf`` variable exists) are drawn from the
    environment's own ``ocean`` field: no Natural Earth or other cartopy downloads.

    Parameters
    ----------
    ds : xarray.Dataset
        ENV.nc (contract variables; the optional demo/real extras add panels).
    out_dir : Path
        Folder for the PNG files (created).
    dpi : int
        Resolution of the images.

    Returns
    -------
    list of Path
        The files written.
    """
    from ..environment.food import habitability_threshold
    from ..validation import check_memory, check_number

    dpi = check_number(dpi, "dpi", low=10, high=2400, integer=True,
                       fix="give --dpi between 10 and 2400, e.g. 110")
    widest = 5.2 * 4 * 4.6 * dpi**2  # pixels of the widest figure (four panels)
    check_memory(widest * 4 * 3, f"figures at {dpi} dpi", variable="dpi")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    w = _MapWriter(ds, out_dir, dpi)
    threshold = float(ds.attrs.get("habitability_threshold", habitability_threshold()))
    for section in (_ice_light_and_production_maps, _food_maps):
        section(w)
    _habitability_maps(w, threshold)
    _current_maps(w)
    _tide_maps(w)
    _habitable_scenario_maps(w, threshold)
    return w.written


class _MapWriter:
    """The figures of one :func:`plot_environment` call: field access, norms, saving."""

    def __init__(self, ds: xr.Dataset, out_dir: Path, dpi: int) -> None:
        self.ds, self.out_dir, self.dpi = ds, out_dir, dpi
        self.cm = cmocean_module().cm
        self.written: list[Path] = []

    def has(self, *names: str) -> bool:
        return all(n in self.ds for n in names)

    def val(self, name: str) -> FloatArray:
        import numpy as np

        return np.asarray(self.ds[name].values, dtype=float)

    @staticmethod
    def lognorm(a: FloatArray, floor: float) -> LogNorm:
        import matplotlib.colors as mcolors
        import numpy as np

        a = a[np.isfinite(a) & (a > 0)]
        lo = max(float(np.percentile(a, 1)) if a.size else floor, floor)
        hi = max(float(a.max()) if a.size else 1.0, lo * 10)
        return mcolors.LogNorm(lo, hi)

    def save(self, fig: Figure, name: str) -> None:
        self.written.append(save_figure(fig, self.out_dir / name, dpi=self.dpi))

    def maps(self, name: str, panels: list[dict], suptitle: str) -> None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(5.2 * len(panels), 4.6))
        for i, p in enumerate(panels, start=1):
            _panel(fig, len(panels), i, self.ds, **p)
        fig.suptitle(suptitle, fontsize=11)
        self.save(fig, name)


def _mean_and_std(w: _MapWriter, mean: str, std: str, **kw: object) -> list[dict]:
    """Panels "a mean" (and "b standard deviation" when *std* is in the dataset)."""
    panels = [dict(values=w.val(mean), title="a mean", **kw)]
    if w.has(std):
        panels.append(dict(values=w.val(std), title="b standard deviation", **kw))
    return panels


def _ice_light_and_production_maps(w: _MapWriter) -> None:
    """Bathymetry and Figs 5.20-5.27: ice, chlorophyll, clouds, PAR and NPP."""
    cm = w.cm
    w.maps("bathymetry.png", [dict(values=w.val("depth"), title="depth", cmap=cm.deep,
                                   label="m", vmin=0)], "Bathymetry (land from the ocean mask)")
    if w.has("ice_thickness_mean"):
        w.maps("fig5_20_sea_ice_thickness.png",
               _mean_and_std(w, "ice_thickness_mean", "ice_thickness_std", cmap=cm.ice,
                             label="m", vmin=0), "Fig 5.20 Sea-ice thickness")
    if w.has("chl_tot_mean"):
        a = w.val("chl_tot_mean") / 1e3
        w.maps("fig5_21_chlorophyll_ocean.png", [dict(values=a, title="mean", label="g m-2",
                                                      cmap=cm.algae,
                                                      norm=w.lognorm(a, 1e-3))],
               "Fig 5.21 Oceanic chlorophyll (column)")
    singles = (
        ("chl_ice_mean", "fig5_22_chlorophyll_ice.png", "Fig 5.22 Ice chlorophyll",
         1e-3, dict(label="g m-2", cmap=cm.algae, vmin=0)),
        ("cloud_fraction_mean", "fig5_23_cloud_fraction.png", "Fig 5.23 Cloud fraction",
         100.0, dict(label="%", cmap=cm.gray, vmin=0, vmax=100)),
        ("par_mean", "fig5_24_par.png", "Fig 5.24 Light (PAR)", 1.0,
         dict(cmap=cm.solar, label="J m-2 d-1", vmin=0)),
    )
    for name, file, title, factor, kw in singles:
        if w.has(name):
            w.maps(file, [dict(values=factor * w.val(name), title="mean", **kw)], title)
    if w.has("npp_ocean"):
        w.maps("fig5_25_npp_ocean.png", [dict(values=w.val("npp_ocean"), title="mean",
                                              label="g_C m-2 d-1", cmap=cm.algae,
                                              norm=w.lognorm(w.val("npp_ocean"), 1e-4))],
               "Fig 5.25 Oceanic NPP")
    if w.has("npp_ice"):
        w.maps("fig5_26_npp_ice.png", [dict(values=w.val("npp_ice"), title="mean",
                                            label="g_C m-2 d-1", cmap=cm.algae, vmin=0)],
               "Fig 5.26 Sea-ice NPP")
    panels = [dict(values=w.val("npp"), title="a mean", label="g_C m-2 d-1",
                   cmap=cm.algae, norm=w.lognorm(w.val("npp"), 1e-4))]
    if w.has("npp_std"):
        panels.append(dict(values=w.val("npp_std"), title="b standard deviation",
                           label="g_C m-2 d-1", cmap=cm.algae, vmin=0))
    w.maps("fig5_27_npp.png", panels, "Fig 5.27 Net primary production (combined)")


def _food_maps(w: _MapWriter) -> None:
    """Fig 5.28: energy at the seabed and its standard deviation."""
    cm = w.cm
    e = w.val("seabed_energy") / 1e3
    panels = [dict(values=e, title="a mean", label="kcal m-2 d-1", cmap=cm.matter,
                   norm=w.lognorm(e, 1e-4))]
    if w.has("seabed_energy_std"):
        sd = w.val("seabed_energy_std") / 1e3
        panels.append(dict(values=sd, title="b standard deviation", label="kcal m-2 d-1",
                           cmap=cm.matter, norm=w.lognorm(sd, 1e-4)))
    w.maps("fig5_28_seabed_energy.png", panels, "Fig 5.28 Available energy at the seabed")


def _habitability_maps(w: _MapWriter, threshold: float) -> None:
    """Fig 5.30 (habitable share per year) and Fig 5.31 (years habitable)."""
    import numpy as np
    from matplotlib.figure import Figure

    ds = w.ds
    if w.has("habitable_share", "habitable_share_south_of_60") and "year" in ds.dims:
        years = ds["year"].values
        fig = Figure(figsize=(7, 3.6))
        ax = fig.subplots()
        width = 0.4
        ax.bar(years - width / 2, 100 * w.val("habitable_share"), width,
               label="all ocean of the grid", color="#3b7ea1")
        ax.bar(years + width / 2, 100 * w.val("habitable_share_south_of_60"), width,
               label="ocean south of 60 S", color="#c9a227")
        ax.set_xlabel("year")
        ax.set_ylabel("habitable share, %")
        ax.set_title(f"Fig 5.30 Share of ocean with seabed energy >= {threshold:.2f} "
                     "cal m-2 d-1", fontsize=9)
        ax.legend(fontsize=8, loc="lower right")
        w.save(fig, "fig5_30_habitable_share.png")
    if w.has("years_habitable"):
        yh = w.val("years_habitable")
        n = int(ds.sizes.get("year", np.nanmax(yh) if np.isfinite(yh).any() else 1))
        w.maps("fig5_31_years_habitable.png", [dict(values=np.where(yh > 0, yh, np.nan),
                                                    title=f"years habitable (of {n})",
                                                    label="years", cmap=w.cm.thermal_r,
                                                    vmin=1, vmax=max(n, 1))],
               "Fig 5.31 Frequency of available energy above the cost of living")


def _current_maps(w: _MapWriter) -> None:
    """Fig 5.32: direction, speed (with arrows) and the eastward component."""
    import numpy as np

    from ..environment.grid import rotate_from_grid

    cm = w.cm
    ue, vn = rotate_from_grid(w.val("current_x"), w.val("current_y"),
                              w.val("grid_convergence") if w.has("grid_convergence") else 0.0)
    speed = np.hypot(ue, vn)
    bearing = np.degrees(np.arctan2(ue, vn)) % 360.0
    east_max = float(np.nanpercentile(np.abs(ue[np.isfinite(ue)]), 99)) if np.isfinite(
        ue).any() else 1.0
    w.maps("fig5_32_currents.png", [
        dict(values=np.where(speed > 0, bearing, np.nan), title="a direction (from north)",
             label="degree", cmap=cm.phase, vmin=0, vmax=360),
        dict(values=speed, title="b speed and direction", label="m s-1",
             cmap=cm.speed, vmin=0, arrows=(w.val("current_x"), w.val("current_y"))),
        dict(values=ue, title="c eastward component (westward < 0)", label="m s-1",
             cmap=cm.balance, vmin=-east_max, vmax=east_max)],
        "Fig 5.32 Surface currents")


def _tide_maps(w: _MapWriter) -> None:
    """Fig 5.33: tidal speed, its standard deviation and the principal axis."""
    import numpy as np

    cm = w.cm
    ts = w.val("tidal_speed")
    panels = [dict(values=ts, title="a speed", label="m s-1", cmap=cm.amp,
                   norm=w.lognorm(ts, 1e-4))]
    if w.has("tidal_speed_std"):
        panels.append(dict(values=w.val("tidal_speed_std"), title="b standard deviation",
                           label="m s-1", cmap=cm.amp,
                           norm=w.lognorm(w.val("tidal_speed_std"), 1e-5)))
    if w.has("tidal_axis_bearing"):
        panels.append(dict(values=w.val("tidal_axis_bearing") % 180.0,
                           title="c principal axis (bearing mod 180)", label="degree",
                           cmap=cm.phase, vmin=0, vmax=180))
    else:
        panels.append(dict(values=np.degrees(w.val("tidal_axis")), title="c principal axis",
                           label="degree from grid x", cmap=cm.phase, vmin=-90, vmax=90))
    w.maps("fig5_33_tides.png", panels, "Fig 5.33 Tidal currents")


def _habitable_scenario_maps(w: _MapWriter, threshold: float) -> None:
    """Fig 5.35: the habitable seabed of the max / mean / min year maps."""
    import matplotlib.colors as mcolors
    import numpy as np

    scen = []
    for stat, title in (("max", "a most productive"), ("mean", "b mean"),
                        ("min", "c least productive")):
        hab = w.val(f"seabed_energy_{stat}") >= threshold
        scen.append(dict(values=np.where(hab, 1.0, np.nan), title=f"{title} (habitable)",
                         label="habitable", cmap=mcolors.ListedColormap(["#e8c33a"]),
                         vmin=0, vmax=1))
    w.maps("fig5_35_habitable_scenarios.png", scen,
           "Fig 5.35 Habitable seabed of the max / mean / min year maps")
