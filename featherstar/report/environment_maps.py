"""Maps of an environment (ENV.nc): the Fig 5.20-5.35 family, South Polar Stereographic.

Drawn with cartopy and cmocean, offline: land and ice shelves come from the environment's own
fields, never from Natural Earth downloads.
"""

from __future__ import annotations

from pathlib import Path

from .maps import cmocean as cmocean_module
from .maps import grid_extent, polar_axes, save_figure


def _panel(fig, n, index, ds, values, *, title, cmap, label, norm=None, vmin=None, vmax=None,
           arrows=None):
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


def _direction_arrows(ax, proj, x, y, ocean, u_x, u_y, n_arrows: int = 45):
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


def _plate_carree():
    import cartopy.crs as ccrs

    return ccrs.PlateCarree()


def _locator(values):
    import matplotlib.ticker as mticker

    return mticker.FixedLocator(values)


def plot_environment(ds, out_dir: Path, *, dpi: int = 110) -> list[Path]:  # noqa: C901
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
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.colors as mcolors
    import matplotlib.pyplot as plt
    import numpy as np

    from ..environment.food import habitability_threshold
    from ..environment.grid import rotate_from_grid
    from ..validation import check_memory, check_number

    cmocean = cmocean_module()
    dpi = check_number(dpi, "dpi", low=10, high=2400, integer=True,
                       fix="give --dpi between 10 and 2400, e.g. 110")
    widest = 5.2 * 4 * 4.6 * dpi**2  # pixels of the widest figure (four panels)
    check_memory(widest * 4 * 3, f"figures at {dpi} dpi", variable="dpi")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    threshold = float(ds.attrs.get("habitability_threshold", habitability_threshold()))

    def has(*names):
        return all(n in ds for n in names)

    def val(name):
        return np.asarray(ds[name].values, dtype=float)

    def lognorm(a, floor):
        a = a[np.isfinite(a) & (a > 0)]
        lo = max(float(np.percentile(a, 1)) if a.size else floor, floor)
        hi = max(float(a.max()) if a.size else 1.0, lo * 10)
        return mcolors.LogNorm(lo, hi)

    def save(fig, name):
        written.append(save_figure(fig, out_dir / name, dpi=dpi))
        plt.close(fig)

    def maps(name, panels, suptitle):
        fig = plt.figure(figsize=(5.2 * len(panels), 4.6))
        for i, p in enumerate(panels, start=1):
            _panel(fig, len(panels), i, ds, **p)
        fig.suptitle(suptitle, fontsize=11)
        save(fig, name)

    maps("bathymetry.png", [dict(values=val("depth"), title="depth", cmap=cmocean.cm.deep,
                                 label="m", vmin=0)], "Bathymetry (land from the ocean mask)")
    if has("ice_thickness_mean"):
        panels = [dict(values=val("ice_thickness_mean"), title="a mean", cmap=cmocean.cm.ice,
                       label="m", vmin=0)]
        if has("ice_thickness_std"):
            panels.append(dict(values=val("ice_thickness_std"), title="b standard deviation",
                               cmap=cmocean.cm.ice, label="m", vmin=0))
        maps("fig5_20_sea_ice_thickness.png", panels, "Fig 5.20 Sea-ice thickness")
    if has("chl_tot_mean"):
        a = val("chl_tot_mean") / 1e3
        maps("fig5_21_chlorophyll_ocean.png", [dict(values=a, title="mean", label="g m-2",
                                                    cmap=cmocean.cm.algae,
                                                    norm=lognorm(a, 1e-3))],
             "Fig 5.21 Oceanic chlorophyll (column)")
    if has("chl_ice_mean"):
        maps("fig5_22_chlorophyll_ice.png", [dict(values=val("chl_ice_mean") / 1e3,
                                                  title="mean", label="g m-2",
                                                  cmap=cmocean.cm.algae, vmin=0)],
             "Fig 5.22 Ice chlorophyll")
    if has("cloud_fraction_mean"):
        maps("fig5_23_cloud_fraction.png", [dict(values=100 * val("cloud_fraction_mean"),
                                                 title="mean", label="%", cmap=cmocean.cm.gray,
                                                 vmin=0, vmax=100)], "Fig 5.23 Cloud fraction")
    if has("par_mean"):
        maps("fig5_24_par.png", [dict(values=val("par_mean"), title="mean", cmap=cmocean.cm.solar,
                                      label="J m-2 d-1", vmin=0)], "Fig 5.24 Light (PAR)")
    if has("npp_ocean"):
        maps("fig5_25_npp_ocean.png", [dict(values=val("npp_ocean"), title="mean",
                                            label="g_C m-2 d-1", cmap=cmocean.cm.algae,
                                            norm=lognorm(val("npp_ocean"), 1e-4))],
             "Fig 5.25 Oceanic NPP")
    if has("npp_ice"):
        maps("fig5_26_npp_ice.png", [dict(values=val("npp_ice"), title="mean",
                                          label="g_C m-2 d-1", cmap=cmocean.cm.algae, vmin=0)],
             "Fig 5.26 Sea-ice NPP")
    panels = [dict(values=val("npp"), title="a mean", label="g_C m-2 d-1",
                   cmap=cmocean.cm.algae, norm=lognorm(val("npp"), 1e-4))]
    if has("npp_std"):
        panels.append(dict(values=val("npp_std"), title="b standard deviation",
                           label="g_C m-2 d-1", cmap=cmocean.cm.algae, vmin=0))
    maps("fig5_27_npp.png", panels, "Fig 5.27 Net primary production (combined)")
    e = val("seabed_energy") / 1e3
    panels = [dict(values=e, title="a mean", label="kcal m-2 d-1", cmap=cmocean.cm.matter,
                   norm=lognorm(e, 1e-4))]
    if has("seabed_energy_std"):
        panels.append(dict(values=val("seabed_energy_std") / 1e3, title="b standard deviation",
                           label="kcal m-2 d-1", cmap=cmocean.cm.matter,
                           norm=lognorm(val("seabed_energy_std") / 1e3, 1e-4)))
    maps("fig5_28_seabed_energy.png", panels, "Fig 5.28 Available energy at the seabed")

    if has("habitable_share", "habitable_share_south_of_60") and "year" in ds.dims:
        years = ds["year"].values
        fig, ax = plt.subplots(figsize=(7, 3.6))
        w = 0.4
        ax.bar(years - w / 2, 100 * val("habitable_share"), w, label="all ocean of the grid",
               color="#3b7ea1")
        ax.bar(years + w / 2, 100 * val("habitable_share_south_of_60"), w,
               label="ocean south of 60 S", color="#c9a227")
        ax.set_xlabel("year")
        ax.set_ylabel("habitable share, %")
        ax.set_title(f"Fig 5.30 Share of ocean with seabed energy >= {threshold:.2f} "
                     "cal m-2 d-1", fontsize=9)
        ax.legend(fontsize=8)
        save(fig, "fig5_30_habitable_share.png")
    if has("years_habitable"):
        yh = val("years_habitable")
        n = int(ds.sizes.get("year", np.nanmax(yh) if np.isfinite(yh).any() else 1))
        maps("fig5_31_years_habitable.png", [dict(values=np.where(yh > 0, yh, np.nan),
                                                  title=f"years habitable (of {n})",
                                                  label="years", cmap=cmocean.cm.thermal_r,
                                                  vmin=1, vmax=max(n, 1))],
             "Fig 5.31 Frequency of available energy above the cost of living")

    ue, vn = rotate_from_grid(val("current_x"), val("current_y"), val("grid_convergence")
                              if "grid_convergence" in ds else 0.0)
    speed = np.hypot(ue, vn)
    bearing = np.degrees(np.arctan2(ue, vn)) % 360.0
    east_max = float(np.nanpercentile(np.abs(ue[np.isfinite(ue)]), 99)) if np.isfinite(
        ue).any() else 1.0
    maps("fig5_32_currents.png", [
        dict(values=np.where(speed > 0, bearing, np.nan), title="a direction (from north)",
             label="degree", cmap=cmocean.cm.phase, vmin=0, vmax=360),
        dict(values=speed, title="b speed and direction", label="m s-1",
             cmap=cmocean.cm.speed, vmin=0, arrows=(val("current_x"), val("current_y"))),
        dict(values=ue, title="c eastward component (westward < 0)", label="m s-1",
             cmap=cmocean.cm.balance, vmin=-east_max, vmax=east_max)],
        "Fig 5.32 Surface currents")

    ts = val("tidal_speed")
    panels = [dict(values=ts, title="a speed", label="m s-1", cmap=cmocean.cm.amp,
                   norm=lognorm(ts, 1e-4))]
    if has("tidal_speed_std"):
        panels.append(dict(values=val("tidal_speed_std"), title="b standard deviation",
                           label="m s-1", cmap=cmocean.cm.amp,
                           norm=lognorm(val("tidal_speed_std"), 1e-5)))
    if has("tidal_axis_bearing"):
        panels.append(dict(values=val("tidal_axis_bearing") % 180.0,
                           title="c principal axis (bearing mod 180)", label="degree",
                           cmap=cmocean.cm.phase, vmin=0, vmax=180))
    else:
        panels.append(dict(values=np.degrees(val("tidal_axis")), title="c principal axis",
                           label="degree from grid x", cmap=cmocean.cm.phase, vmin=-90,
                           vmax=90))
    maps("fig5_33_tides.png", panels, "Fig 5.33 Tidal currents")

    scen = []
    for stat, title in (("max", "a most productive"), ("mean", "b mean"),
                        ("min", "c least productive")):
        hab = val(f"seabed_energy_{stat}") >= threshold
        scen.append(dict(values=np.where(hab, 1.0, np.nan), title=f"{title} (habitable)",
                         label="habitable", cmap=mcolors.ListedColormap(["#e8c33a"]),
                         vmin=0, vmax=1))
    maps("fig5_35_habitable_scenarios.png", scen,
         "Fig 5.35 Habitable seabed of the max / mean / min year maps")
    return written
