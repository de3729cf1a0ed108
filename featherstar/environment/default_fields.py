"""The offline default fields of the environment (``--source demo``; docs/decisions.md).

On the model grid from Debian's ``ferret-datasets`` (:mod:`.readers.ferret`) and the
parametric climatologies of :mod:`.parametric`, one function per field so that a build can
take any of them beside real datasets (:mod:`.builder`):

* **bathymetry and land** from ETOPO5 (5′, NGDC 1988), block-averaged to about the cell size
  and interpolated; land is where the elevation is ≥ 0 (ice shelves are land, as their surface
  is above sea level) — :func:`default_bathymetry`;
* **surface currents, "OSCAR-like"**: geostrophy of the Levitus 1° T/S
  (:func:`.currents.geostrophic_surface_current`) plus the 0–30 m Ekman drift of the FNOC
  monthly winds (:func:`.currents.ekman_layer_mean_drift`) — :func:`default_geostrophy_ekman`
  — plus the parametric Antarctic Slope and Coastal Current of :mod:`.slope_current`, which
  the 1° geostrophy cannot resolve (or CCSM POP in the shelf band) — :func:`default_currents`;
* **cloud fraction** from Esbensen & Kushnir (1981), filled south of 70°S by latitude —
  :func:`default_clouds`;
* **tidal transports** (:class:`.parametric.TidalClimatology`) — marked ``synthetic`` in
  their provenance.

The default **chlorophyll and sea ice** are observed (:mod:`.observed`: the packaged MODIS
months, the NSIDC ice edge of each year, the ASPeCt thickness). Their parametric
climatologies stay selectable for sensitivity runs (``--chlorophyll parametric``, ``--ice
parametric``; :data:`PARAMETRIC_FIELD_FILES`): the **sea-ice cover** from freezing COADS SST
where it has data, blended into :class:`.parametric.SeaIceClimatology` elsewhere, its
thickness from the parametric one, and the **chlorophyll** of
:class:`.parametric.ChlorophyllClimatology` (not seen where that ice cover is ≥ 0.5) —
:func:`default_coads_cover`, :func:`default_monthly`; marked ``synthetic``.

Years
-----
The ferret climatologies have one year (the winds 11, averaged to one). The parametric
fields span *synthetic years*: every year repeats the climatological months, modulated by
the Antarctic Circumpolar Wave of :class:`.parametric.InterannualVariation` (±15 %
chlorophyll, ±1° ice edge, wavenumber 2, 4-year period, White & Peterson 1996);
``InterannualVariation(chlorophyll_amplitude=0, ice_edge_amplitude=0)`` gives climatological
months repeated. The observed ice has the real years (:mod:`.observed`).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from .._typing import FloatArray, PathLike
from ..errors import InputError
from .config import BuildConfig
from .currents import ekman_layer_mean_drift, geostrophic_surface_current
from .defaults import COADS_BLEND, SHELF_CURRENTS, FieldPhysics
from .grid import polar_stereographic_grid, provenance, rotate_from_grid
from .parametric import SYNTHETIC_TAG
from .readers.ferret import (
    ETOPO5_SPACING,
    cloud_climatology,
    coads_ice_cover,
    ferret_geographic,
    ferret_paths,
    monthly_winds,
    read_etopo5,
    read_ferret,
)
from .slope_current import AntarcticSlopeCurrent

if TYPE_CHECKING:
    from dask.array import Array as DaskArray

__all__ = [
    "DEFAULT_FIELD_FILES",
    "PARAMETRIC_FIELD_FILES",
    "coast_distance",
    "default_bathymetry",
    "default_clouds",
    "default_coads_cover",
    "default_currents",
    "default_geostrophy_ekman",
    "default_monthly",
    "default_tide_transports",
    "demo_inputs",
    "monthly_time",
    "offline_files",
    "pop_shelf_band",
    "slope_current_overlay",
]

#: The ferret-datasets files each default field reads (the observed chlorophyll and ice and
#: the parametric tides read none).
DEFAULT_FIELD_FILES = {
    "bathymetry": ("etopo5",),
    "chlorophyll": (),
    "clouds": ("clouds",),
    "ice": (),
    "currents": ("levitus", "winds"),
    "tides": (),
}
#: The ferret-datasets files of the parametric chlorophyll and ice (the chlorophyll is masked
#: by the parametric ice cover, which blends in freezing COADS SST).
PARAMETRIC_FIELD_FILES = {"chlorophyll": ("coads",), "ice": ("coads",)}
_FERRET = "ferret-datasets"
_MONTH = np.arange(1, 13)


def _prov(source: str, processing: str, synthetic: bool = False) -> str:
    what = f"{SYNTHETIC_TAG} parametric climatology: " if synthetic else ""
    return provenance(source, f"featherstar {__version__}", what + processing)


def demo_inputs(config: BuildConfig | None = None, folder: PathLike | None = None, *,
                fields: Iterable[str] = tuple(DEFAULT_FIELD_FILES),
                depth: xr.DataArray | None = None,
                parametric: Iterable[str] = ()) -> xr.Dataset:
    """The ferret climatologies on the model grid (no monthly × yearly expansion yet).

    Parameters
    ----------
    config : BuildConfig, optional
        Grid and physical parameters (:class:`.config.BuildConfig`; its sources are not
        read: the folder and the fields are the arguments below).
    folder : str or Path, optional
        Folder of the ferret-datasets files (default :data:`.readers.ferret.FERRET_DATA`).
    fields : iterable of str, optional
        The default fields wanted (keys of :data:`DEFAULT_FIELD_FILES`; default all): only
        their files are required and read.
    depth : xarray.DataArray (y, x), optional
        Depth [m, positive down, NaN on land] of another source (a real bathymetry) on the
        same grid; required when ``"bathymetry"`` is not in *fields*.
    parametric : iterable of str, optional
        The fields of *fields* wanted as parametric climatologies (some of
        :data:`PARAMETRIC_FIELD_FILES`): their COADS cover is read too.

    Returns
    -------
    xarray.Dataset
        The grid (:func:`.grid.polar_stereographic_grid`) plus ``depth`` (m, NaN on land),
        ``ocean`` (bool) and, as *fields* ask: ``cloud_fraction`` (month, y, x),
        ``coads_ice_cover`` (month, y, x, smoothed, NaN without data near) and its blending
        weight ``coads_weight``, ``u_geostrophic``, ``v_geostrophic`` (y, x; east/north
        m s-1, 0 where the Levitus pairs give none), ``u_ekman``, ``v_ekman`` (month, y, x)
        and ``geostrophic_valid`` (bool).

    Raises
    ------
    InputError
        When a ferret file is missing (with the apt command) or unreadable.
    """
    config = config or BuildConfig()
    physics = config.physics
    fields = tuple(fields)
    unknown = sorted(set(fields) - set(DEFAULT_FIELD_FILES))
    if unknown:
        raise InputError(f"unknown default field(s) {', '.join(unknown)}", variable="fields",
                         fix=f"use some of {', '.join(DEFAULT_FIELD_FILES)}")
    parametric = tuple(parametric)
    grid = polar_stereographic_grid(config.resolution, config.half_width)
    keys = offline_files(fields, parametric)
    paths = ferret_paths(folder, keys)
    ds = grid.copy()
    ds = ds.assign_coords(month=("month", _MONTH, {"long_name": "calendar month"}))
    if "bathymetry" in fields:
        ds = ds.merge(default_bathymetry(grid, paths["etopo5"]))
    elif depth is None:
        raise InputError("the default fields need a depth when the bathymetry is not the "
                         "default", variable="depth", fix="pass depth= (y, x) in m")
    else:
        values = np.asarray(depth.transpose("y", "x").values, float)
        ocean = np.isfinite(values) & (values > 0)
        ds["depth"] = (("y", "x"), np.where(ocean, values, np.nan), dict(depth.attrs))
        ds["ocean"] = (("y", "x"), ocean, {"long_name": "ocean cell (not land; depth > 0)",
                                           "provenance": depth.attrs.get("provenance", "")})
    if "currents" in fields:
        ds = ds.merge(default_geostrophy_ekman(grid, paths["levitus"], paths["winds"],
                                               physics))
    if "clouds" in fields:
        ds = ds.merge(default_clouds(grid, paths["clouds"]))
    if parametric:
        ds = ds.merge(default_coads_cover(grid, paths["coads"], physics))
    ds.attrs = dict(grid.attrs)
    return ds


def offline_files(fields: Iterable[str], parametric: Iterable[str] = ()) -> set[str]:
    """The ferret-datasets keys the offline *fields* read (*parametric* ones included)."""
    keys = {k for f in fields for k in DEFAULT_FIELD_FILES[f]}
    return keys | {k for f in parametric for k in PARAMETRIC_FIELD_FILES[f]}


def default_bathymetry(grid: xr.Dataset, path: Path) -> xr.Dataset:
    """``depth`` [m, NaN on land] and ``ocean`` on *grid* from ETOPO5 (``etopo5.cdf``).

    Block mean to about the cell size, then bilinear (GDAL's "average" kernel mixes the whole
    parallel into cells centred on the antimeridian); land is where the elevation is ≥ 0.
    """
    from .readers import regrid_to

    etopo = read_etopo5(path)
    factor = max(1, int(grid.attrs["resolution"] // ETOPO5_SPACING))
    if factor > 1:
        attrs = dict(etopo.attrs)
        etopo = etopo.coarsen(lat=factor, lon=factor, boundary="trim").mean()
        etopo = etopo.rio.write_crs("EPSG:4326")
        etopo.attrs = dict(attrs, provenance=attrs["provenance"]
                           + f"; {factor}x{factor} block mean")
    elevation = regrid_to(etopo, grid, "bilinear")
    elev = np.asarray(elevation.values, float)
    ocean = np.isfinite(elev) & (elev < 0)
    depth = np.where(ocean, -elev, np.nan)
    eprov = elevation.attrs["provenance"] + "; depth = -elevation, land (elevation >= 0) NaN"
    dims = ("y", "x")
    coords = {"y": grid["y"].values, "x": grid["x"].values}
    return xr.Dataset({
        "depth": (dims, depth, {
            "standard_name": "sea_floor_depth_below_sea_surface",
            "long_name": "depth of the seabed (positive down, NaN on land)", "units": "m",
            "positive": "down", "provenance": eprov}),
        "ocean": (dims, ocean, {"long_name": "ocean cell (not land; ETOPO5 elevation < 0)",
                                "provenance": eprov})}, coords=coords)


def default_geostrophy_ekman(grid: xr.Dataset, levitus_path: Path, winds_path: Path,
                             physics: FieldPhysics) -> xr.Dataset:
    """Levitus geostrophy (y, x) and the 0–30 m Ekman drift of the FNOC winds (month, y, x)."""
    from .readers import regrid_to

    lev = read_ferret(levitus_path, "levitus")
    ug, vg, info = geostrophic_surface_current(lev, physics.reference_pressure,
                                               source=levitus_path)
    geo = [regrid_to(ferret_geographic(a, info["lat"], info["lon"], n, {}), grid, "bilinear")
           for a, n in ((ug, "u"), (vg, "v"))]
    geo_valid = np.isfinite(geo[0].values) & np.isfinite(geo[1].values)
    wind = read_ferret(winds_path, "winds")
    uw, vw, wlat, wlon = monthly_winds(wind, source=winds_path)
    ue, ve = ekman_layer_mean_drift(uw, vw, wlat[None, :, None],
                                    layer_depth=physics.ekman_layer_depth,
                                    coefficient=physics.ekman_coefficient,
                                    depth_coefficient=physics.ekman_depth_coefficient,
                                    angle=physics.ekman_angle)
    ek = [regrid_to(ferret_geographic(a, wlat, wlon, n, {}, lead=("month", _MONTH)), grid,
                    "bilinear") for a, n in ((ue, "u"), (ve, "v"))]
    dims, dims3 = ("y", "x"), ("month", "y", "x")
    ds = xr.Dataset(coords={"y": grid["y"].values, "x": grid["x"].values, "month": _MONTH})
    lprov = _prov(f"Levitus (1982) 1-degree annual T/S ({_FERRET} {levitus_path.name})",
                  f"TEOS-10 dynamic height (gsw {_gsw_version()}) relative to "
                  f"{info['reference_level']:.0f} dbar, each neighbour pair referenced to the "
                  "deepest level both share; faces averaged to T/S points; bilinear to the "
                  "grid; 0 where no pair")
    for name, arr in (("u_geostrophic", geo[0]), ("v_geostrophic", geo[1])):
        comp = "eastward" if name.startswith("u") else "northward"
        ds[name] = (dims, np.where(geo_valid, arr.values, 0.0), {
            "long_name": f"{comp} surface geostrophic velocity relative to "
                         f"{info['reference_level']:.0f} dbar", "units": "m s-1",
            "provenance": lprov})
    ds["geostrophic_valid"] = (dims, geo_valid, {
        "long_name": "geostrophic velocity available from the Levitus pairs",
        "provenance": lprov})
    wprov = _prov(f"FNOC monthly winds 1982-1992 ({_FERRET} {winds_path.name})",
                  f"12 calendar-month means; Ekman spiral (surface drift "
                  f"{physics.ekman_coefficient}*W/sqrt(sin|lat|) at {physics.ekman_angle} deg "
                  f"to the left of the wind, Ekman depth {physics.ekman_depth_coefficient}*W/"
                  f"sqrt(sin|lat|); Ekman 1905; Pond & Pickard 1983) averaged over the top "
                  f"{physics.ekman_layer_depth:g} m as OSCAR's surface current (Bonjean & "
                  "Lagerloef 2002); bilinear")
    for name, arr in (("u_ekman", ek[0]), ("v_ekman", ek[1])):
        comp = "eastward" if name.startswith("u") else "northward"
        ds[name] = (dims3, np.asarray(arr.values, float), {
            "long_name": f"{comp} Ekman drift, mean over the top "
                         f"{physics.ekman_layer_depth:g} m", "units": "m s-1",
            "provenance": wprov})
    return ds


def default_clouds(grid: xr.Dataset, path: Path) -> xr.Dataset:
    """Monthly ``cloud_fraction`` (month, y, x) of Esbensen & Kushnir (1981) on *grid*."""
    from .readers import regrid_to

    esku = read_ferret(path, "clouds")
    cld, clat, clon = cloud_climatology(esku, source=path)
    cloud = regrid_to(ferret_geographic(cld, clat, clon, "cloud", {}, lead=("month", _MONTH)),
                      grid, "bilinear")
    return xr.Dataset({"cloud_fraction": (("month", "y", "x"),
                                          np.clip(np.asarray(cloud.values, float), 0, 1), {
        "long_name": "cloud fraction", "units": "1", "provenance": _prov(
            f"Esbensen & Kushnir (1981) monthly cloudiness ({_FERRET} {path.name})",
            "gaps filled with the zonal mean of the row, rows south of the data with the "
            "nearest row's zonal mean; bilinear")})},
        coords={"y": grid["y"].values, "x": grid["x"].values, "month": _MONTH})


def default_coads_cover(grid: xr.Dataset, path: Path, physics: FieldPhysics) -> xr.Dataset:
    """``coads_ice_cover`` (month, y, x) where COADS has freezing SST, smoothed.

    With its weight ``coads_weight`` (month, y, x) against the parametric cover.
    """
    from .readers import regrid_to

    coads = read_ferret(path, "coads")
    cov, ilat, ilon, t_freeze = coads_ice_cover(coads, ramp=physics.ice_ramp,
                                                salinity=physics.ice_salinity, source=path)
    regridded = regrid_to(ferret_geographic(cov, ilat, ilon, "cover", {},
                                            lead=("month", _MONTH)), grid, "bilinear")
    cover, weight = _blend_weights(np.asarray(regridded.values, float),
                                   COADS_BLEND / float(grid.attrs["resolution"]))
    dims3 = ("month", "y", "x")
    cprov = _prov(
        f"COADS monthly SST climatology (Woodruff et al. 1987; {_FERRET} {path.name})",
        f"cover = clip((T_f + {physics.ice_ramp} K - SST)/{physics.ice_ramp} K, 0, 1), "
        f"T_f = {t_freeze:.2f} degC (gsw.t_freezing, SA {physics.ice_salinity}); bilinear; "
        f"normalised Gaussian smoothing (sigma {COADS_BLEND / 1e3:.0f} km) of the cells with "
        "SST")
    return xr.Dataset({
        "coads_ice_cover": (dims3, cover, {
            "long_name": "sea-ice cover from freezing COADS SST, smoothed (NaN: no SST near)",
            "units": "1", "provenance": cprov}),
        "coads_weight": (dims3, weight, {
            "long_name": "weight of the COADS ice cover against the parametric one (local "
                         "share of cells with SST, smoothed)", "units": "1",
            "provenance": cprov})},
        coords={"y": grid["y"].values, "x": grid["x"].values, "month": _MONTH})


def _blend_weights(values: FloatArray, sigma_cells: float) -> tuple[FloatArray, FloatArray]:
    """Normalised convolution of a field with gaps, per month (axis 0).

    Returns the smoothed field G(v·m)/G(m) (NaN where G(m) < 1e-3) and the weight G(m), with
    G a Gaussian of ``sigma_cells`` in the two grid axes and m the mask of valid values.
    """
    from scipy.ndimage import gaussian_filter

    valid = np.isfinite(values)
    sigma = (0.0, sigma_cells, sigma_cells)
    num = gaussian_filter(np.where(valid, values, 0.0), sigma, mode="nearest")
    den = gaussian_filter(valid.astype(float), sigma, mode="nearest")
    with np.errstate(invalid="ignore", divide="ignore"):
        smooth = np.where(den > 1e-3, num / den, np.nan)
    return smooth, np.clip(den, 0.0, 1.0)


def _gsw_version() -> str:
    import gsw

    return str(gsw.__version__)


# ---------------------------------------------------------------------------------------------
# Monthly fields of the synthetic years (lazy, dask)
# ---------------------------------------------------------------------------------------------
def monthly_time(first: int, last: int) -> pd.DatetimeIndex:
    """First day of every month from January of *first* to December of *last*."""
    return pd.date_range(f"{first}-01-01", f"{last}-12-01", freq="MS")


def coast_distance(inputs: xr.Dataset) -> np.ndarray:
    """Distance of every ocean cell from the nearest land or ice-shelf cell [m] (0 on land).

    Euclidean distance transform of the ocean mask on the grid (``scipy.ndimage``), in grid
    metres; used for the coastal polynyas of :class:`~.parametric.SeaIceClimatology`.
    """
    from .currents import coast_distance_of

    x = np.asarray(inputs["x"].values, float)
    return coast_distance_of(inputs["ocean"].values, abs(x[1] - x[0]))


def default_monthly(inputs: xr.Dataset, config: BuildConfig
                    ) -> tuple[xr.DataArray | None, xr.DataArray | None,
                               xr.DataArray | None, xr.DataArray | None]:
    """Lazy (time, y, x) chlorophyll, cloud fraction, ice thickness and ice cover.

    The months are those of the years of *config* (a :class:`.config.BuildConfig`).

    Returns
    -------
    chl_sat, cloud_fraction, ice_thickness, ice_cover : xarray.DataArray or None
        The cloud fraction when *inputs* hold ``cloud_fraction``; the others when they hold
        the COADS cover (:func:`default_coads_cover`), else None.
    """
    import dask.array as da

    physics = config.physics
    first, last = config.years
    time = monthly_time(first, last)
    ny, nx = inputs.sizes["y"], inputs.sizes["x"]
    cx = min(config.chunk_x, nx)
    chunks2 = (ny, cx)
    chunks3 = (12, ny, cx)
    t = (time.month.values - 0.5)[:, None, None]
    year = time.year.values[:, None, None].astype(float)
    midx = time.month.values - 1
    lon = da.from_array(np.asarray(inputs["lon"].values, float), chunks=chunks2)[None]
    lat = da.from_array(np.asarray(inputs["lat"].values, float), chunks=chunks2)[None]
    depth = da.from_array(np.asarray(inputs["depth"].values, float), chunks=chunks2)[None]
    ocean = da.from_array(np.asarray(inputs["ocean"].values), chunks=chunks2)[None]
    t = da.from_array(np.broadcast_to(t, (time.size, 1, 1)), chunks=(12, 1, 1))
    year = da.from_array(np.broadcast_to(year, (time.size, 1, 1)), chunks=(12, 1, 1))
    var = physics.variation
    ice = physics.sea_ice
    coords = {"time": time, "y": inputs["y"].values, "x": inputs["x"].values}
    dims = ("time", "y", "x")

    def arr(a: DaskArray, name: str, attrs: dict[str, str]) -> xr.DataArray:
        return xr.DataArray(a.rechunk(chunks3), dims=dims, coords=coords, name=name,
                            attrs=attrs)

    chl_a = cover_a = thick_a = None
    if "coads_ice_cover" in inputs:
        coast = da.from_array(coast_distance(inputs), chunks=chunks2)[None]
        cover_param = ice.cover(t, lon, lat, year, var, coast_distance=coast)
        coads = da.from_array(np.nan_to_num(np.asarray(inputs["coads_ice_cover"].values, float)),
                              chunks=(12, ny, cx))[midx]
        weight = da.from_array(np.asarray(inputs["coads_weight"].values, float),
                               chunks=(12, ny, cx))[midx]
        cover = weight * coads + (1.0 - weight) * cover_param
        cover = da.where(ocean, cover, 0.0)
        thickness = cover * ice.thickness(t, lon, lat)
        chl = physics.chlorophyll(t, depth, lon, year, var)
        chl = da.where(ocean & (cover < 0.5), chl, np.nan)
        vprov = (f"years {first}-{last} modulated by the Antarctic Circumpolar Wave (White & "
                 f"Peterson 1996): {var}")
        chl_a = arr(chl, "chl_sat", {
            "long_name": "surface chlorophyll-a", "units": "mg m-3",
            "provenance": _prov("featherstar.environment.parametric.ChlorophyllClimatology",
                                f"{physics.chlorophyll}; NaN on land and under ice (cover >= 0.5)"
                                f"; {vprov}", synthetic=True)})
        cover_a = arr(cover, "ice_cover", {
            "long_name": "sea-ice cover", "units": "1",
            "provenance": _prov("COADS freezing SST where available, else "
                                "featherstar.environment.parametric.SeaIceClimatology",
                                f"{ice}; {vprov}", synthetic=True)})
        thick_a = arr(thickness, "ice_thickness", {
            "long_name": "effective sea-ice thickness (cover x ice thickness)", "units": "m",
            "provenance": _prov("featherstar.environment.parametric.SeaIceClimatology",
                                f"{ice} (western Weddell 12-month mean "
                                f"{ice.weddell_mean_thickness} m, thesis Fig 5.20a) x ice cover; "
                                f"{vprov}", synthetic=True)})
    cloud_a = None
    if "cloud_fraction" in inputs:
        cloud = da.from_array(np.asarray(inputs["cloud_fraction"].values, float),
                              chunks=(12, ny, cx))[midx]
        cloud_a = arr(cloud, "cloud_fraction", dict(inputs["cloud_fraction"].attrs))
    return chl_a, cloud_a, thick_a, cover_a


def slope_current_overlay(inputs: xr.Dataset,
                          current: AntarcticSlopeCurrent | None = None) -> xr.Dataset:
    """The parametric Antarctic Slope / Coastal Current on the demo grid (east/north).

    Parameters
    ----------
    inputs : xarray.Dataset
        :func:`demo_inputs` (``depth`` [m], ``lon``, ``lat`` [degrees], ``grid_convergence``
        [rad], coordinates ``x``, ``y`` [m]).
    current : AntarcticSlopeCurrent, optional
        Its parameters (defaults of :class:`.slope_current.AntarcticSlopeCurrent`).

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` [m s-1] (y, x), provenance marked ``synthetic`` parametric
        (Thompson et al. 2018; Schubert et al. 2021).
    """
    current = current or AntarcticSlopeCurrent()
    ux, uy = current.grid_velocity(inputs["depth"].values, inputs["x"].values,
                                   inputs["y"].values, inputs["lon"].values,
                                   inputs["lat"].values)
    ue, vn = rotate_from_grid(ux, uy, np.asarray(inputs["grid_convergence"].values, float))
    prov = _prov("featherstar.environment.slope_current.AntarcticSlopeCurrent (Thompson et al. "
                 "2018 Rev. Geophys. 56:741; Schubert et al. 2021 The Cryosphere 15:4179)",
                 f"{current}: westward Gaussian jets along the 1000 m isobath and the coast of "
                 "the Antarctic margin, coast on the left", synthetic=True)
    coords = {"y": inputs["y"].values, "x": inputs["x"].values}
    attrs = {"units": "m s-1", "provenance": prov}
    return xr.Dataset({"u_east": xr.DataArray(ue, dims=("y", "x"), coords=coords, attrs=attrs),
                       "v_north": xr.DataArray(vn, dims=("y", "x"), coords=coords,
                                               attrs=attrs)}, attrs={"provenance": prov})


def pop_shelf_band(inputs: xr.Dataset, slope_current: AntarcticSlopeCurrent | None = None,
                   path: PathLike | None = None) -> xr.Dataset:
    """The POP 5 m velocity on the demo grid and its weight in the Antarctic shelf band.

    Parameters
    ----------
    inputs : xarray.Dataset
        :func:`demo_inputs`.
    slope_current : AntarcticSlopeCurrent, optional
        For the isobath and the band's offshore limits (2 and 4 of its σ_s).
    path : str or Path, optional
        ``pop.nc`` (default :data:`.readers.pop.POP_FILE`).

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` [m s-1] (y, x; 0 where POP has land) and ``weight`` (0–1, 0
        where POP has land), with provenance.
    """
    from .readers import read_pop_velocity, regrid_to
    from .slope_current import shelf_band_weight

    asc = slope_current or AntarcticSlopeCurrent()
    pop = regrid_to(read_pop_velocity(path), inputs, "bilinear")
    ue = np.asarray(pop["u_east"].values, float) * (0.01 if pop["u_east"].attrs.get(
        "units") == "cm s-1" else 1.0)
    vn = np.asarray(pop["v_north"].values, float) * (0.01 if pop["v_north"].attrs.get(
        "units") == "cm s-1" else 1.0)
    jets = asc.jets(inputs["depth"].values, inputs["x"].values, inputs["y"].values,
                    inputs["lon"].values, inputs["lat"].values)
    has = np.isfinite(ue) & np.isfinite(vn)
    weight = np.where(has, shelf_band_weight(jets["isobath_distance"], 2 * asc.slope_width,
                                             4 * asc.slope_width), 0.0)
    prov = pop["u_east"].attrs.get("provenance", "CCSM POP 5 m") + (
        f"; cm s-1 -> m s-1; used in the Antarctic shelf band (weight 1 to "
        f"{2 * asc.slope_width / 1e3:g} km, 0 beyond {4 * asc.slope_width / 1e3:g} km offshore "
        f"of the {asc.isobath:g} m isobath)")
    coords = {"y": inputs["y"].values, "x": inputs["x"].values}

    def da(a: FloatArray) -> xr.DataArray:
        return xr.DataArray(a, dims=("y", "x"), coords=coords,
                            attrs={"units": "m s-1", "provenance": prov})

    out = xr.Dataset({"u_east": da(np.where(has, ue, 0.0)), "v_north": da(np.where(has, vn,
                                                                                    0.0)),
                      "weight": da(weight).assign_attrs(units="1")})
    out.attrs["provenance"] = prov
    return out


def default_currents(inputs: xr.Dataset,
                     slope_current: AntarcticSlopeCurrent | None = None,
                     shelf_currents: str = "parametric",
                     pop_file: PathLike | None = None) -> xr.Dataset:
    """12 monthly OSCAR-like currents (east/north, m s-1).

    Geostrophic + Ekman (0-30 m) + the parametric slope / coastal current, or POP in the
    shelf band.
    """
    kind = str(shelf_currents).strip().lower()
    if kind not in SHELF_CURRENTS:
        raise InputError(f"unknown shelf currents {shelf_currents!r}",
                         variable="shelf_currents",
                         fix=f"use one of {', '.join(SHELF_CURRENTS)}")
    months = pd.date_range("2001-01-01", periods=12, freq="MS")
    overlay = slope_current_overlay(inputs, slope_current)
    u = inputs["u_geostrophic"] + inputs["u_ekman"] + overlay["u_east"]
    v = inputs["v_geostrophic"] + inputs["v_ekman"] + overlay["v_north"]
    prov = (inputs["u_geostrophic"].attrs["provenance"] + " + "
            + inputs["u_ekman"].attrs["provenance"] + " + " + overlay.attrs["provenance"])
    if kind == "pop":
        pop = pop_shelf_band(inputs, slope_current, pop_file)
        w, pu, pv = (xr.DataArray(pop[n].values, dims=("y", "x"))
                     for n in ("weight", "u_east", "v_north"))
        u = xr.where(w >= 1.0, pu, (1.0 - w) * u + w * pu)
        v = xr.where(w >= 1.0, pv, (1.0 - w) * v + w * pv)
        prov = f"({prov}) outside the Antarctic shelf band, blended into {pop.attrs['provenance']}"
    u, v = u.rename(month="time"), v.rename(month="time")
    ds = xr.Dataset({"u_east": u.assign_coords(time=months).transpose("time", "y", "x"),
                     "v_north": v.assign_coords(time=months).transpose("time", "y", "x")})
    for n in ds.data_vars:
        ds[n].attrs = {"units": "m s-1", "provenance": prov}
    ds.attrs["provenance"] = "OSCAR-like demo currents: " + prov
    return ds.drop_vars([c for c in ("lon", "lat", "month") if c in ds.coords])


def default_tide_transports(inputs: xr.Dataset, physics: FieldPhysics
                            ) -> tuple[xr.Dataset, xr.Dataset, str]:
    """Parametric transports (east/north, pyTMD layout) of :class:`TidalClimatology`."""
    tc = physics.tides
    depth = np.asarray(inputs["depth"].values, float)
    gamma = np.asarray(inputs["grid_convergence"].values, float)
    axis = tc.axis(depth, float(inputs.attrs["resolution"]), gamma)
    trans = tc.grid_transports(depth, np.asarray(inputs["lon"].values, float), axis)
    coords = {"y": inputs["y"].values, "x": inputs["x"].values}
    prov = _prov("featherstar.environment.parametric.TidalClimatology",
                 f"{tc}: |U| = q Q0 h/(h + h_c), axis east-west blended with the isobaths",
                 synthetic=True)
    tu, tv = {}, {}
    for name, (ux, uy) in trans.items():
        ue, vn = rotate_from_grid(ux, uy, gamma)
        tu[name] = xr.DataArray(ue, dims=("y", "x"), coords=coords, attrs={"units": "m^2/s"})
        tv[name] = xr.DataArray(vn, dims=("y", "x"), coords=coords, attrs={"units": "m^2/s"})
    attrs = {"source": "synthetic parametric tides (featherstar.environment.parametric)",
             "provenance": prov}
    return xr.Dataset(tu, attrs=attrs), xr.Dataset(tv, attrs=attrs), prov
