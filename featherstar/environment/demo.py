"""The default environment (``featherstar env build --source demo``) and the real-data build.

Issue 3 §10: an ENV.nc that works on a fresh machine with no downloads beyond the package
registries, built by the project's own code (thesis Sec 4.7 chain, results Sec 5.7) from real
climatologies in Debian's ``ferret-datasets`` (NOAA/PMEL Ferret demonstration data under
``/usr/share/ferret-vis/data``, 28 MB; ``apt-get install -y --no-install-recommends
ferret-datasets``):

* **bathymetry and land** from ETOPO5 (5′, NGDC 1988), area-averaged onto the grid; land is
  where the elevation is ≥ 0 (ice shelves are land, as their surface is above sea level);
* **surface currents, "OSCAR-like"** (:func:`geostrophic_surface_current`,
  :func:`ekman_layer_mean_drift`): geostrophic velocity from the Levitus (1982) 1° annual T/S
  climatology — TEOS-10 dynamic-height anomaly with gsw (IOC et al. 2010, Eq 3.27.1;
  McDougall & Barker 2011), relative to 1000 dbar; where columns are shallower each pair of
  neighbouring columns is referenced to the deepest level both share (referencing each column
  to its own bottom makes false ≈ 1 m s-1 jets over slopes) — plus the Ekman drift of the
  FNOC monthly winds (1982–1992, averaged to 12 calendar months) averaged over the top 30 m as
  OSCAR defines its surface current (surface speed 0.0127·W/√sin|φ| at 45° to the left of the
  wind in the south, Ekman depth 4.3·W/√sin|φ|; Ekman 1905; Pond & Pickard 1983; Bonjean &
  Lagerloef 2002), the same under sea ice — plus the parametric Antarctic Slope and Coastal
  Current of :mod:`.slope_current`, which the 1° geostrophy cannot resolve; 12 monthly fields
  averaged and rotated to grid axes by
  :func:`featherstar.environment.currents.mean_grid_currents`, then no flow into the coast
  (:func:`featherstar.environment.currents.with_coastal_boundary`);
* **cloud fraction** from the Esbensen & Kushnir (1981) monthly climatology, filled south of
  its data (70°S) by latitude (:func:`cloud_climatology`);
* **sea-ice cover** from the COADS monthly SST climatology (Woodruff et al. 1987) where it has
  data: cover 1 at the freezing point of surface sea water (gsw.t_freezing, S_A = 34.3 g kg-1),
  falling linearly to 0 at ``ice_ramp`` K above it (:func:`coads_ice_cover`); elsewhere, and
  the thickness everywhere, from the parametric :class:`.parametric.SeaIceClimatology`;
* **chlorophyll** and **tidal constants** from :mod:`.parametric` (marked ``synthetic``).

The chain is then the thesis's: clear-sky PAR, clouds, ocean and ice chlorophyll and NPP
(:func:`featherstar.environment.production.monthly_npp`, Eq 4.85–4.92), Suess flux and seabed
energy (Eq 4.93), annual means, habitability and the max / mean / min year maps
(:func:`featherstar.environment.food.productivity_statistics`, Figs 5.28–5.31), mean currents
(Fig 5.32) and tides (:func:`featherstar.environment.tides.tidal_fields`, Eq 4.96–4.97,
Figs 5.33–5.34), assembled into the ENV.nc contract
(:data:`featherstar.environment.synthetic.ENV_REQUIRED_VARIABLES`).

Years
-----
The ferret climatologies have one year (the winds 11, averaged to one). The demo builds a
span of *synthetic years* (default 2003–2018, as the thesis): every year repeats the
climatological months, modulated by the Antarctic Circumpolar Wave of
:class:`.parametric.InterannualVariation` (±15 % chlorophyll, ±1° ice edge, wavenumber 2,
4-year period, White & Peterson 1996). The per-year habitable shares, the years-habitable
count and the max / mean / min year maps therefore vary in a documented, deterministic way;
``InterannualVariation(chlorophyll_amplitude=0, ice_edge_amplitude=0)`` gives climatological
months repeated.

:func:`real_environment` builds the same contract from the thesis's real datasets in a data
directory with the readers of :mod:`.readers` (IBCSO, NEO, GIOMAS, OSCAR, NSIDC ice motion,
CATS2008); every missing file is named with how to get it.

References
----------
Ekman, V. W. (1905). On the influence of the earth's rotation on ocean-currents. Ark. Mat.
Astron. Fys. 2(11), 1–52.
Esbensen, S. K. & Kushnir, Y. (1981). The heat budget of the global ocean: an atlas based on
estimates from surface marine observations. Oregon State Univ., Climatic Res. Inst. Rep. 29.
IOC, SCOR & IAPSO (2010). The international thermodynamic equation of seawater – 2010 (TEOS-10).
Levitus, S. (1982). Climatological Atlas of the World Ocean. NOAA Prof. Paper 13.
McDougall, T. J. & Barker, P. M. (2011). Getting started with TEOS-10 and the Gibbs Seawater
(GSW) Oceanographic Toolbox. SCOR/IAPSO WG127.
NGDC (1988). ETOPO5 5-minute gridded elevation data. NOAA National Geophysical Data Center.
Pond, S. & Pickard, G. L. (1983). Introductory Dynamical Oceanography, 2nd ed. Pergamon.
Woodruff, S. D., Slutz, R. J., Jenne, R. L. & Steurer, P. M. (1987). A comprehensive
ocean-atmosphere data set. Bull. Amer. Meteor. Soc. 68, 1239–1250.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from ..errors import InputError
from .catalog import how_to_get
from .grid import (
    DEFAULT_HALF_WIDTH,
    DEFAULT_RESOLUTION,
    polar_stereographic_grid,
    provenance,
    rotate_from_grid,
)
from .parametric import (
    SYNTHETIC_TAG,
    ChlorophyllClimatology,
    InterannualVariation,
    SeaIceClimatology,
    TidalClimatology,
)
from .slope_current import AntarcticSlopeCurrent

__all__ = [
    "DemoSettings",
    "FERRET_DATA",
    "FERRET_FILES",
    "FERRET_INSTALL",
    "assemble_environment",
    "cloud_climatology",
    "coads_ice_cover",
    "demo_environment",
    "demo_inputs",
    "ekman_depth",
    "ekman_layer_mean_drift",
    "ekman_surface_drift",
    "ferret_paths",
    "geostrophic_surface_current",
    "parse_years",
    "read_etopo5",
    "real_environment",
    "real_input_files",
    "slope_current_overlay",
]

#: Folder of Debian's ferret-datasets (NOAA/PMEL climatologies).
FERRET_DATA = Path("/usr/share/ferret-vis/data")
#: The files of ferret-datasets the demo reads.
FERRET_FILES = {
    "etopo5": "etopo5.cdf",
    "levitus": "levitus_climatology.cdf",
    "winds": "monthly_navy_winds.cdf",
    "clouds": "esku_heat_budget.cdf",
    "coads": "coads_climatology.cdf",
}
#: How to install them (without the flag apt pulls in 1.3 GB of recommended packages).
FERRET_INSTALL = "apt-get install -y --no-install-recommends ferret-datasets"
#: Northern limit of the source fields read (degrees; the grid corners reach about 47.6°S).
READ_NORTH = -35.0
#: Spacing of ETOPO5 along the meridians, m (5 arc-minutes).
ETOPO5_SPACING = 9_266.0
#: Width (Gaussian sigma) of the blending of the COADS ice cover into the parametric one, m.
COADS_BLEND = 150_000.0
#: Earth's rotation rate, rad s-1, and mean radius, m.
OMEGA = 7.292115e-5
EARTH_RADIUS = 6_371_000.0
#: Variables of ENV.nc written as float32 (the contract variables stay float64).
_FLOAT32 = ("seabed_energy_annual",)


# ---------------------------------------------------------------------------------------------
# Settings
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DemoSettings:
    """Parameters of the demo build (all have the documented defaults of issue 3 §10).

    Attributes
    ----------
    resolution, half_width : float
        Grid cell size and centre-to-edge distance, m (801 × 801 cells of 8 322.29 m).
    years : (int, int)
        First and last synthetic year.
    reference_pressure : float
        Level of no motion of the geostrophic currents, dbar (1000).
    ekman_coefficient : float
        Surface Ekman drift per wind speed at 90° latitude, 0.0127 (speed 0.0127·W/√sin|φ|).
    ekman_angle : float
        Deflection of the surface drift from the wind, degrees (45; to the left in the south).
    ekman_depth_coefficient : float
        Ekman depth per wind speed at the pole, m per m s-1 (4.3: D_E = 4.3·W/√sin|φ|).
    ekman_layer_depth : float
        Depth over which the Ekman spiral is averaged, m (30: OSCAR's surface current is the
        0–30 m mean, Bonjean & Lagerloef 2002); see :func:`ekman_layer_mean_drift`.
    ice_ramp : float
        K above the freezing point over which the COADS ice cover falls from 1 to 0.
    ice_salinity : float
        Absolute salinity for the freezing point of surface water, g kg-1.
    chlorophyll, sea_ice, tides : parametric climatologies (:mod:`.parametric`)
    slope_current : AntarcticSlopeCurrent
        Parametric Antarctic Slope and Coastal Current added to the background currents
        (:mod:`.slope_current`; core speeds 0 switch it off).
    shelf_currents : {"parametric", "pop"}
        Source of the currents in the Antarctic shelf-and-slope band: the background plus the
        parametric overlay (default), or the CCSM POP 1° time-mean 5 m velocity of Debian's
        libncarg-data (:func:`.readers.read_pop_velocity`), blended in with
        :func:`.slope_current.shelf_band_weight` (1 on the shelf and to 60 km offshore of
        the 1000 m isobath, 0 beyond 120 km; the parametric composition where POP has land).
    pop_file : str or Path, optional
        The POP file (default :data:`.readers.pop.POP_FILE`).
    variation : InterannualVariation
        Year-to-year modulation (Antarctic Circumpolar Wave).
    tide_start : str
        First time of the tidal prediction (UTC).
    tide_days, tide_step_hours : float
        Length and step of the prediction window (28 days hourly, thesis Sec 4.7.3).
    tide_min_depth : float
        Least depth the tidal transports are divided by, m (10; SPEC §8,
        :func:`.tides.bounded_depth`).
    suess_cap : bool
        Cap the Suess ratio at 1 (SPEC §8).
    arm_length, cost_of_living : float
        Habitability of P. kerguelensis: 0.142 m, 3.5 cal d-1 (55.25 cal m-2 d-1).
    chunk_x : int
        Columns per dask chunk of the monthly NPP chain.
    coastal_boundary, coastal_width : bool, float
        Remove the onshore component of the surface current next to the coast (no flow into
        land): fully in the first 1.5 cells, then with an e-folding width in m
        (:func:`.currents.coastal_no_normal_flow`; the real build uses the same function).
    workers : int, optional
        Threads (default: CPU count).
    """

    resolution: float = DEFAULT_RESOLUTION
    half_width: float = DEFAULT_HALF_WIDTH
    years: tuple = (2003, 2018)
    reference_pressure: float = 1000.0
    ekman_coefficient: float = 0.0127
    ekman_angle: float = 45.0
    ekman_depth_coefficient: float = 4.3
    ekman_layer_depth: float = 30.0
    ice_ramp: float = 0.5
    ice_salinity: float = 34.3
    chlorophyll: ChlorophyllClimatology = field(default_factory=ChlorophyllClimatology)
    sea_ice: SeaIceClimatology = field(default_factory=SeaIceClimatology)
    tides: TidalClimatology = field(default_factory=TidalClimatology)
    slope_current: AntarcticSlopeCurrent = field(default_factory=AntarcticSlopeCurrent)
    shelf_currents: str = "parametric"
    pop_file: str | Path | None = None
    variation: InterannualVariation = field(default_factory=InterannualVariation)
    tide_start: str = "2018-01-01T00:00:00"
    tide_days: float = 28.0
    tide_step_hours: float = 1.0
    tide_min_depth: float = 10.0
    suess_cap: bool = True
    arm_length: float = 0.142
    cost_of_living: float = 3.5
    chunk_x: int = 401
    workers: int | None = None
    coastal_boundary: bool = True
    coastal_width: float = 25e3


def parse_years(text) -> tuple[int, int]:
    """``"2003-2018"`` (or ``"2010"``, or a pair) → (first, last) year.

    Raises
    ------
    InputError
        For anything that is not one or two years with first ≤ last.
    """
    if isinstance(text, tuple | list):
        parts = [str(p) for p in text]
    else:
        parts = [p for p in str(text).replace(":", "-").split("-") if p.strip()]
    try:
        if len(parts) not in (1, 2):
            raise ValueError
        first, last = int(parts[0]), int(parts[-1])
    except ValueError:
        raise InputError(f"expected YEAR or FIRST-LAST, got {text!r}", source="--years",
                         fix="pass e.g. --years 2003-2018") from None
    if last < first or first < 1:
        raise InputError(f"years {first}-{last} are not in order", source="--years",
                         fix="pass e.g. --years 2003-2018")
    return first, last


# ---------------------------------------------------------------------------------------------
# The ferret files
# ---------------------------------------------------------------------------------------------
def ferret_paths(folder=None) -> dict[str, Path]:
    """Paths of the ferret-datasets files, or one :class:`InputError` naming every missing one.

    Parameters
    ----------
    folder : str or Path, optional
        Folder holding the ``.cdf`` files; default :data:`FERRET_DATA`.

    Returns
    -------
    dict
        Key of :data:`FERRET_FILES` → path.
    """
    folder = Path(folder) if folder is not None else FERRET_DATA
    paths = {k: folder / name for k, name in FERRET_FILES.items()}
    missing = [p for p in paths.values() if not p.is_file()]
    if missing:
        names = ", ".join(p.name for p in missing)
        raise InputError(
            f"missing demo input file(s) {names} of the Debian package ferret-datasets",
            source=folder,
            fix=f"install it with `{FERRET_INSTALL}` (apt, 28 MB; on systems without apt "
                "copy the NOAA/PMEL Ferret demonstration data files there)")
    return paths


def _open_ferret(path: Path) -> xr.Dataset:
    try:
        return xr.open_dataset(path, decode_times=False)
    except Exception as exc:  # corrupt/truncated NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot be read as NetCDF ({first})", source=path,
                         fix="reinstall ferret-datasets (`apt-get install --reinstall -y "
                             "--no-install-recommends ferret-datasets`)") from None


def _variable(ds: xr.Dataset, name: str, path) -> xr.DataArray:
    if name not in ds.variables:
        raise InputError(f"variable {name!r} not in file (has {sorted(ds.data_vars)})",
                         source=path, variable=name, fix="reinstall ferret-datasets")
    return ds[name]


def _geographic(values, lat, lon, name, attrs, lead=None) -> xr.DataArray:
    """A (…, lat, lon) array as a GDAL-ready EPSG:4326 DataArray, longitudes wrapped so that
    the antimeridian is crossed without a seam (two columns repeated on each side)."""
    from .readers._common import geographic

    dims = ("lat", "lon") if lead is None else (lead[0], "lat", "lon")
    lat = np.asarray(lat, float)
    coords = {"lat": lat, "lon": np.asarray(lon, float)}
    if lead is not None:
        coords[lead[0]] = lead[1]
    da = xr.DataArray(np.asarray(values, "float32"), dims=dims, coords=coords)
    # rows whose cells reach beyond the pole (a row at exactly 90 S) make PROJ fail
    half = 0.5 * abs(float(np.median(np.diff(lat)))) if lat.size > 1 else 0.0
    da = _pad_longitudes(geographic(da.isel(lat=np.flatnonzero(lat - half >= -90.0 - 1e-9))))
    da.name = name
    da.attrs = dict(attrs)
    return da


def _pad_longitudes(da, pad: int = 2):
    """Repeat ``pad`` columns of a global [−180, 180) lon/lat field beyond each side, so that
    GDAL's warping has source pixels on both sides of the antimeridian (else the grid column
    on 180° gets NaN or edge values)."""
    attrs, name = dict(da.attrs), da.name
    lon_sorted = da["lon"].values
    left = da.isel(lon=slice(-pad, None)).assign_coords(lon=lon_sorted[-pad:] - 360.0)
    right = da.isel(lon=slice(0, pad)).assign_coords(lon=lon_sorted[:pad] + 360.0)
    out = xr.concat([left, da, right], dim="lon", combine_attrs="override")
    out["lon"].attrs = {"standard_name": "longitude", "units": "degrees_east", "axis": "X"}
    out = out.rio.set_spatial_dims(x_dim="lon", y_dim="lat").rio.write_crs("EPSG:4326")
    out.attrs = attrs
    if name is not None:
        out.name = name
    return out


def _south(ds: xr.Dataset, ydim: str) -> xr.Dataset:
    return ds.sel({ydim: slice(-90.0, READ_NORTH)}) if ds[ydim][0] < ds[ydim][-1] else ds.sel(
        {ydim: slice(READ_NORTH, -90.0)})


def read_etopo5(path) -> xr.DataArray:
    """ETOPO5 elevation (m, positive up) south of 35°S as an EPSG:4326 DataArray.

    Parameters
    ----------
    path : str or Path
        ``etopo5.cdf`` of ferret-datasets (variable ``ROSE``, 5′ lon/lat, 0–360°E).

    Returns
    -------
    xarray.DataArray
        ``elevation`` (lat, lon), with provenance.
    """
    path = Path(path)
    ds = _south(_open_ferret(path), "ETOPO05_Y")
    rose = _variable(ds, "ROSE", path)
    prov = provenance(f"ETOPO5 5-minute relief (NGDC 1988; ferret-datasets {path.name})",
                      str(ds.attrs.get("IRI_LDEO_note", "1988")), "read as elevation")
    return _geographic(rose.values, ds["ETOPO05_Y"].values, ds["ETOPO05_X"].values,
                       "elevation", {"units": "m", "long_name": "ETOPO5 elevation (positive up)",
                                     "provenance": prov})


def geostrophic_surface_current(levitus: xr.Dataset, reference_pressure: float = 1000.0,
                                source=None) -> tuple[np.ndarray, np.ndarray, dict]:
    """Surface geostrophic velocity from a T/S climatology (TEOS-10 dynamic height, gsw).

    Parameters
    ----------
    levitus : xarray.Dataset
        ``TEMP`` (in-situ °C) and ``SALT`` (practical salinity) with dims (depth, lat, lon)
        on a regular lon/lat grid (the Levitus 1° annual climatology of ferret-datasets,
        dims ``ZAXLEVITR``, ``YAXLEVITR``, ``XAXLEVITR``; longitudes cover 360° once).
    reference_pressure : float
        Level of no motion, dbar (1000).
    source : str, optional
        File name for errors and provenance.

    Returns
    -------
    u_east, v_north : numpy.ndarray (lat, lon)
        Geostrophic velocity at the surface relative to the reference level, m s-1, at the
        T/S points; NaN where no pair of neighbours shares a level below the surface.
    info : dict
        ``lat``, ``lon`` (degrees) and ``levels`` (number of valid levels per column).

    Notes
    -----
    Absolute Salinity and Conservative Temperature from gsw (``SA_from_SP``, ``CT_from_t``);
    the dynamic-height anomaly Ψ(p) relative to the surface is ``gsw.geo_strf_dyn_height``
    (integral of the specific-volume anomaly, IOC et al. 2010, Eq 3.27.1), so the surface
    height relative to level k of a column is D_k = −Ψ(p_k). For each pair of neighbouring
    columns A, B the reference is the deepest level both share, k* = min(n_A, n_B, k_ref) − 1
    (k_ref the index of ``reference_pressure``); the velocity normal to the pair is
    ``(D_k*(B) − D_k*(A))/(f·Δs)`` (v from east–west pairs, −… for u from south–north pairs)
    with f = 2Ω sin φ at the pair's centre and Δs the spherical distance. Velocities on the
    cell faces are averaged to the T/S points (ignoring missing faces). Referencing each
    column to its own bottom instead would make false ≈ 1 m s-1 jets over the slopes.
    """
    import gsw

    for name in ("TEMP", "SALT"):
        _variable(levitus, name, source)
    temp, salt = levitus["TEMP"], levitus["SALT"]
    zdim, ydim, xdim = temp.dims
    z = np.asarray(levitus[zdim].values, float)
    lat = np.asarray(levitus[ydim].values, float)
    lon = np.asarray(levitus[xdim].values, float)
    kref = int(np.searchsorted(z, reference_pressure * 0.99))  # depth ≈ pressure in dbar
    kref = min(kref, z.size - 1)
    t = np.asarray(temp.values[: kref + 1], float)
    s = np.asarray(salt.values[: kref + 1], float)
    lat3 = np.broadcast_to(lat[None, :, None], t.shape)
    lon3 = np.broadcast_to(lon[None, None, :], t.shape)
    p = gsw.p_from_z(-np.broadcast_to(z[: kref + 1, None, None], t.shape), lat3)
    sa = gsw.SA_from_SP(s, p, lon3, lat3)
    ct = gsw.CT_from_t(sa, t, p)
    good = np.isfinite(sa) & np.isfinite(ct)
    contiguous = np.cumprod(good, axis=0).astype(bool)  # valid from the surface down
    levels = contiguous.sum(axis=0)
    sa, ct = np.where(contiguous, sa, np.nan), np.where(contiguous, ct, np.nan)
    psi = gsw.geo_strf_dyn_height(sa, ct, p, p_ref=0.0, axis=0)  # m2 s-2, 0 at the surface
    height = -psi  # surface relative to each level

    def pair(d_a, d_b, n_a, n_b):
        k = np.minimum(n_a, n_b) - 1
        ok = k >= 1
        kk = np.clip(k, 0, None)[None]
        diff = np.take_along_axis(d_b, kk, 0)[0] - np.take_along_axis(d_a, kk, 0)[0]
        return np.where(ok, diff, np.nan)

    rad = np.deg2rad
    dlon = rad(np.median(np.diff(lon)))
    # east-west pairs (i, i+1), periodic in longitude: v on the faces i + 1/2
    f_c = 2.0 * OMEGA * np.sin(rad(lat))[:, None]
    dx = EARTH_RADIUS * np.cos(rad(lat))[:, None] * dlon
    v_face = pair(height, np.roll(height, -1, axis=2), levels, np.roll(levels, -1, axis=1))
    v_face = v_face / (f_c * dx)
    # south-north pairs (j, j+1): u on the faces j + 1/2
    lat_f = 0.5 * (lat[1:] + lat[:-1])
    f_f = 2.0 * OMEGA * np.sin(rad(lat_f))[:, None]
    dy = EARTH_RADIUS * rad(np.diff(lat))[:, None]
    u_face = -pair(height[:, :-1], height[:, 1:], levels[:-1], levels[1:]) / (f_f * dy)
    with np.errstate(invalid="ignore"):
        v_stack = np.stack([v_face, np.roll(v_face, 1, axis=1)])
        v = np.nansum(v_stack, 0) / np.isfinite(v_stack).sum(0)
        u_pad = np.full((lat.size + 1, lon.size), np.nan)
        u_pad[1:-1] = u_face
        u_stack = np.stack([u_pad[:-1], u_pad[1:]])
        u = np.nansum(u_stack, 0) / np.isfinite(u_stack).sum(0)
    ocean = levels > 0
    return (np.where(ocean, u, np.nan), np.where(ocean, v, np.nan),
            {"lat": lat, "lon": lon, "levels": levels, "reference_level": float(z[kref])})


def ekman_surface_drift(u_wind, v_wind, lat, *, coefficient: float = 0.0127,
                        angle: float = 45.0):
    """Surface Ekman drift of a wind, 0.0127·W/√sin|φ| at 45° to the left in the south.

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m, m s-1.
    lat : array_like
        Latitude, degrees (broadcast against the winds; |φ| ≥ 1° is used to stay finite).
    coefficient : float
        Drift speed per wind speed at the pole, dimensionless (0.0127; Pond & Pickard 1983,
        Eq 9.16, after Ekman 1905).
    angle : float
        Deflection, degrees: to the left (counter-clockwise) south of the equator, to the
        right in the north.

    Returns
    -------
    (u_east, v_north) : numpy.ndarray
        Surface drift, m s-1. Linear in the wind vector, so the drift of a mean wind is the
        mean drift.
    """
    lat = np.asarray(lat, float)
    phi = np.deg2rad(np.maximum(np.abs(lat), 1.0))
    k = coefficient / np.sqrt(np.sin(phi))
    a = np.deg2rad(angle) * np.where(lat < 0, 1.0, -1.0)
    c, s = np.cos(a), np.sin(a)
    u, v = np.asarray(u_wind, float), np.asarray(v_wind, float)
    return k * (u * c - v * s), k * (u * s + v * c)


def ekman_depth(u_wind, v_wind, lat, *, depth_coefficient: float = 4.3):
    """Ekman depth D_E = 4.3·W/√sin|φ| of a wind (Pond & Pickard 1983, Eq 9.17).

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m [m s-1].
    lat : array_like
        Latitude [degrees] (|φ| ≥ 1° is used to stay finite).
    depth_coefficient : float
        D_E per wind speed at the pole [s] (4.3 m per m s-1; Pond & Pickard 1983).

    Returns
    -------
    numpy.ndarray
        Depth at which the Ekman spiral has turned by 180° and decayed to e^-π [m].
    """
    phi = np.deg2rad(np.maximum(np.abs(np.asarray(lat, float)), 1.0))
    return depth_coefficient * np.hypot(u_wind, v_wind) / np.sqrt(np.sin(phi))


def ekman_layer_mean_drift(u_wind, v_wind, lat, *, layer_depth: float = 30.0,
                           coefficient: float = 0.0127, depth_coefficient: float = 4.3,
                           angle: float = 45.0):
    """Mean of the Ekman spiral over the top ``layer_depth`` metres (OSCAR's 0–30 m current).

    OSCAR's surface current is the average of the velocity over the top 30 m, not the velocity
    at the surface (Bonjean & Lagerloef 2002; SPEC §8). Ekman's (1905) spiral under a steady
    wind, with z ≥ 0 down and a = π/D_E, is ``w(z) = w_0 exp(−(1 ∓ i) a z)`` (complex
    east + i·north; − in the south, where the drift turns to the left, counter-clockwise, with
    depth), with the surface drift w_0 of :func:`ekman_surface_drift` (speed
    V_0 = 0.0127·W/√sin|φ| at 45° to the left of the wind in the south) and the Ekman depth
    D_E = 4.3·W/√sin|φ| m (:func:`ekman_depth`; Pond & Pickard 1983, Eq 9.16–9.17). Its mean
    over 0 ≤ z ≤ H is::

        w̄ = w_0 · (1 − exp(−kH)) / (kH),   k = (1 ∓ i)·π/D_E

    For H ≪ D_E it tends to w_0 (the surface drift); for H ≫ D_E to w_0/(kH), the Ekman
    transport divided by H, directed 90° to the left of the wind in the south.

    Parameters
    ----------
    u_wind, v_wind : array_like
        Eastward and northward wind at 10 m [m s-1] (the demo: FNOC monthly means).
    lat : array_like
        Latitude [degrees] (broadcast against the winds; |φ| ≥ 1° is used to stay finite).
    layer_depth : float
        H, depth of the layer averaged [m] (30, OSCAR's 0–30 m; > 0).
    coefficient : float
        Surface drift per wind speed at the pole, V_0 √sin|φ| / W (0.0127; Pond & Pickard
        1983, Eq 9.16).
    depth_coefficient : float
        Ekman depth per wind speed at the pole [m per m s-1] (4.3; Pond & Pickard 1983).
    angle : float
        Deflection of the surface drift from the wind [degrees] (45, Ekman's value; to the
        left south of the equator).

    Returns
    -------
    (u_east, v_north) : numpy.ndarray
        Layer-mean Ekman drift [m s-1]; 0 where the wind is 0. Not linear in the wind (D_E
        grows with W): applied to a mean wind it is the drift of that mean wind.

    References
    ----------
    Ekman, V. W. (1905). Ark. Mat. Astron. Fys. 2(11), 1–52. Pond, S. & Pickard, G. L. (1983).
    Introductory Dynamical Oceanography, 2nd ed., Pergamon, Sec 9.4. Bonjean, F. & Lagerloef,
    G. S. E. (2002). J. Phys. Oceanogr. 32, 2938–2954 (OSCAR: currents averaged over 0–30 m).
    """
    if not layer_depth > 0:
        raise InputError(f"layer_depth must be positive, got {layer_depth}",
                         variable="layer_depth", fix="pass the layer depth in m, e.g. 30")
    lat = np.asarray(lat, float)
    u, v = np.asarray(u_wind, float), np.asarray(v_wind, float)
    ue0, vn0 = ekman_surface_drift(u, v, lat, coefficient=coefficient, angle=angle)
    d_e = ekman_depth(u, v, lat, depth_coefficient=depth_coefficient)
    turn = np.where(lat < 0, -1.0, 1.0)  # k = (1 - i) a in the south, (1 + i) a in the north
    calm = ~(d_e > 0)
    a = np.pi / np.where(calm, 1.0, d_e)
    kh = (1.0 + 1j * turn) * a * layer_depth
    factor = np.where(calm, 0.0, -np.expm1(-kh) / kh)
    w = (ue0 + 1j * vn0) * factor
    return np.real(w), np.imag(w)


def _month_index(time_hours, origin_month: int = 0) -> np.ndarray:
    """Calendar month (0–11) of ferret times in hours since a reference (mid-month values)."""
    days = np.asarray(time_hours, float) / 24.0
    return np.floor((days % 365.2425) / 30.436875).astype(int) % 12


def monthly_winds(winds: xr.Dataset, source=None):
    """FNOC monthly winds (1982–1992) averaged to 12 calendar months.

    Returns
    -------
    u, v : numpy.ndarray (12, lat, lon)
        Eastward and northward wind, m s-1.
    lat, lon : numpy.ndarray
        Degrees.
    """
    u, v = _variable(winds, "UWND", source), _variable(winds, "VWND", source)
    tdim, ydim, xdim = u.dims
    hours = np.asarray(winds[tdim].values, float)
    units = str(winds[tdim].attrs.get("units", ""))
    start = pd.Timestamp(units.split("since", 1)[1].strip()) if "since" in units else None
    if start is not None:
        months = (start + pd.to_timedelta(hours, unit="h")).month.values - 1
    else:
        months = _month_index(hours)
    uu = np.stack([np.nanmean(u.values[months == m], axis=0) for m in range(12)])
    vv = np.stack([np.nanmean(v.values[months == m], axis=0) for m in range(12)])
    return uu, vv, np.asarray(winds[ydim].values, float), np.asarray(winds[xdim].values, float)


def cloud_climatology(esku: xr.Dataset, source=None):
    """Monthly cloud fraction of Esbensen & Kushnir (1981), filled by latitude.

    Cells without data in a latitude row take the row's zonal mean; rows without any data
    (south of 70°S) take the zonal mean of the nearest row with data.

    Returns
    -------
    cloud : numpy.ndarray (12, lat, lon)
        Cloud fraction, 0–1.
    lat, lon : numpy.ndarray
        Degrees.
    """
    cld = _variable(esku, "CLD", source)
    _, ydim, xdim = cld.dims
    values = np.asarray(cld.values, float)
    if values.shape[0] != 12:
        raise InputError(f"expected 12 monthly fields, found {values.shape[0]}", source=source,
                         variable="CLD", fix="reinstall ferret-datasets")
    lat = np.asarray(esku[ydim].values, float)
    with np.errstate(invalid="ignore"):
        counts = np.isfinite(values).sum(axis=2)
        row = np.nansum(values, axis=2) / np.where(counts > 0, counts, 1)
    has = counts > 0  # (12, lat)
    if not has.any():
        raise InputError("no cloud data at all", source=source, variable="CLD")
    # nearest row with data, per month (vectorised over months and rows)
    dist = np.abs(lat[None, :, None] - lat[None, None, :])  # (1, lat_to, lat_from)
    dist = np.where(has[:, None, :], dist, np.inf)
    nearest = np.argmin(dist, axis=2)  # (12, lat)
    row_filled = np.take_along_axis(row, nearest, axis=1)
    filled = np.where(np.isfinite(values), values, row_filled[:, :, None])
    return np.clip(filled, 0.0, 1.0), lat, np.asarray(esku[xdim].values, float)


def coads_ice_cover(coads: xr.Dataset, *, ramp: float = 0.5, salinity: float = 34.3,
                    source=None):
    """Monthly sea-ice cover where COADS has SST: 1 at the freezing point, 0 at +``ramp`` K.

    Parameters
    ----------
    coads : xarray.Dataset
        COADS monthly climatology (``SST``, °C, 12 months).
    ramp : float
        K above the freezing point over which the cover falls linearly from 1 to 0.
    salinity : float
        Absolute salinity of surface water, g kg-1 (freezing point ``gsw.t_freezing`` at
        p = 0: −1.88 °C at 34.3 g kg-1).

    Returns
    -------
    cover : numpy.ndarray (12, lat, lon)
        Ice cover 0–1, NaN where COADS has no SST.
    lat, lon : numpy.ndarray
        Degrees.
    t_freeze : float
        The freezing point used, °C.
    """
    import gsw

    sst = _variable(coads, "SST", source)
    _, ydim, xdim = sst.dims
    values = np.asarray(sst.values, float)
    t_freeze = float(gsw.t_freezing(salinity, 0.0, 1.0))
    cover = np.clip((t_freeze + ramp - values) / ramp, 0.0, 1.0)
    cover = np.where(np.isfinite(values), cover, np.nan)
    return cover, np.asarray(coads[ydim].values, float), np.asarray(coads[xdim].values,
                                                                    float), t_freeze


# ---------------------------------------------------------------------------------------------
# Inputs on the grid
# ---------------------------------------------------------------------------------------------
def _prov(source, processing, synthetic=False):
    what = f"{SYNTHETIC_TAG} parametric climatology: " if synthetic else ""
    return provenance(source, f"featherstar {__version__}", what + processing)


def demo_inputs(settings: DemoSettings | None = None, folder=None) -> xr.Dataset:
    """The ferret climatologies on the model grid (no monthly × yearly expansion yet).

    Parameters
    ----------
    settings : DemoSettings, optional
        Grid and physical parameters.
    folder : str or Path, optional
        Folder of the ferret-datasets files (default :data:`FERRET_DATA`).

    Returns
    -------
    xarray.Dataset
        The grid (:func:`.grid.polar_stereographic_grid`) plus ``depth`` (m, NaN on land),
        ``ocean`` (bool), ``cloud_fraction`` (month, y, x), ``coads_ice_cover`` (month, y, x,
        smoothed, NaN without data near) and its blending weight ``coads_weight``,
        ``u_geostrophic``, ``v_geostrophic`` (y, x; east/north m s-1, 0 where the Levitus
        pairs give none), ``u_ekman``, ``v_ekman`` (month, y, x) and
        ``geostrophic_valid`` (bool).

    Raises
    ------
    InputError
        When a ferret file is missing (with the apt command) or unreadable.
    """
    from .readers import regrid_to

    settings = settings or DemoSettings()
    grid = polar_stereographic_grid(settings.resolution, settings.half_width)
    paths = ferret_paths(folder)
    month = np.arange(1, 13)

    # bathymetry and land (ETOPO5): block mean to about the cell size, then bilinear (GDAL's
    # "average" kernel mixes the whole parallel into cells centred on the antimeridian)
    etopo = read_etopo5(paths["etopo5"])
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

    # geostrophic currents (Levitus) and Ekman drift (FNOC winds)
    lev = _south(_open_ferret(paths["levitus"]), "YAXLEVITR")
    ug, vg, info = geostrophic_surface_current(lev, settings.reference_pressure,
                                               source=paths["levitus"])
    geo = [regrid_to(_geographic(a, info["lat"], info["lon"], n, {}), grid, "bilinear")
           for a, n in ((ug, "u"), (vg, "v"))]
    geo_valid = np.isfinite(geo[0].values) & np.isfinite(geo[1].values)
    wind = _south(_open_ferret(paths["winds"]), "FNOCY")
    uw, vw, wlat, wlon = monthly_winds(wind, source=paths["winds"])
    ue, ve = ekman_layer_mean_drift(uw, vw, wlat[None, :, None],
                                    layer_depth=settings.ekman_layer_depth,
                                    coefficient=settings.ekman_coefficient,
                                    depth_coefficient=settings.ekman_depth_coefficient,
                                    angle=settings.ekman_angle)
    ek = [regrid_to(_geographic(a, wlat, wlon, n, {}, lead=("month", month)), grid,
                    "bilinear") for a, n in ((ue, "u"), (ve, "v"))]

    # clouds (Esbensen-Kushnir) and ice cover where COADS has SST
    esku = _south(_open_ferret(paths["clouds"]), "ESKUY")
    cld, clat, clon = cloud_climatology(esku, source=paths["clouds"])
    cloud = regrid_to(_geographic(cld, clat, clon, "cloud", {}, lead=("month", month)), grid,
                      "bilinear")
    coads = _south(_open_ferret(paths["coads"]), "COADSY")
    cov, ilat, ilon, t_freeze = coads_ice_cover(coads, ramp=settings.ice_ramp,
                                                salinity=settings.ice_salinity,
                                                source=paths["coads"])
    cover = regrid_to(_geographic(cov, ilat, ilon, "cover", {}, lead=("month", month)), grid,
                      "bilinear")
    cover, weight = _blend_weights(np.asarray(cover.values, float),
                                   COADS_BLEND / float(grid.attrs["resolution"]))

    dims, dims3 = ("y", "x"), ("month", "y", "x")
    ferret = "ferret-datasets"
    ds = grid.copy()
    ds = ds.assign_coords(month=("month", month, {"long_name": "calendar month"}))
    ds["depth"] = (dims, depth, {
        "standard_name": "sea_floor_depth_below_sea_surface",
        "long_name": "depth of the seabed (positive down, NaN on land)", "units": "m",
        "positive": "down", "provenance": eprov})
    ds["ocean"] = (dims, ocean, {"long_name": "ocean cell (not land; ETOPO5 elevation < 0)",
                                 "provenance": eprov})
    lprov = _prov(f"Levitus (1982) 1-degree annual T/S ({ferret} {paths['levitus'].name})",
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
    wprov = _prov(f"FNOC monthly winds 1982-1992 ({ferret} {paths['winds'].name})",
                  f"12 calendar-month means; Ekman spiral (surface drift "
                  f"{settings.ekman_coefficient}*W/sqrt(sin|lat|) at {settings.ekman_angle} deg "
                  f"to the left of the wind, Ekman depth {settings.ekman_depth_coefficient}*W/"
                  f"sqrt(sin|lat|); Ekman 1905; Pond & Pickard 1983) averaged over the top "
                  f"{settings.ekman_layer_depth:g} m as OSCAR's surface current (Bonjean & "
                  "Lagerloef 2002); bilinear")
    for name, arr in (("u_ekman", ek[0]), ("v_ekman", ek[1])):
        comp = "eastward" if name.startswith("u") else "northward"
        ds[name] = (dims3, np.asarray(arr.values, float), {
            "long_name": f"{comp} Ekman drift, mean over the top "
                         f"{settings.ekman_layer_depth:g} m", "units": "m s-1",
            "provenance": wprov})
    ds["cloud_fraction"] = (dims3, np.clip(np.asarray(cloud.values, float), 0, 1), {
        "long_name": "cloud fraction", "units": "1", "provenance": _prov(
            f"Esbensen & Kushnir (1981) monthly cloudiness ({ferret} {paths['clouds'].name})",
            "gaps filled with the zonal mean of the row, rows south of the data with the "
            "nearest row's zonal mean; bilinear")})
    cprov = _prov(
        f"COADS monthly SST climatology (Woodruff et al. 1987; {ferret} {paths['coads'].name})",
        f"cover = clip((T_f + {settings.ice_ramp} K - SST)/{settings.ice_ramp} K, 0, 1), "
        f"T_f = {t_freeze:.2f} degC (gsw.t_freezing, SA {settings.ice_salinity}); bilinear; "
        f"normalised Gaussian smoothing (sigma {COADS_BLEND / 1e3:.0f} km) of the cells with "
        "SST")
    ds["coads_ice_cover"] = (dims3, cover, {
        "long_name": "sea-ice cover from freezing COADS SST, smoothed (NaN: no SST near)",
        "units": "1", "provenance": cprov})
    ds["coads_weight"] = (dims3, weight, {
        "long_name": "weight of the COADS ice cover against the parametric one (local "
                     "share of cells with SST, smoothed)", "units": "1", "provenance": cprov})
    return ds


def _blend_weights(values: np.ndarray, sigma_cells: float):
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
def _monthly_time(first: int, last: int) -> pd.DatetimeIndex:
    return pd.date_range(f"{first}-01-01", f"{last}-12-01", freq="MS")


def coast_distance(inputs: xr.Dataset) -> np.ndarray:
    """Distance of every ocean cell from the nearest land or ice-shelf cell [m] (0 on land).

    Euclidean distance transform of the ocean mask on the grid (``scipy.ndimage``), in grid
    metres; used for the coastal polynyas of :class:`~.parametric.SeaIceClimatology`.
    """
    from .currents import coast_distance_of

    x = np.asarray(inputs["x"].values, float)
    return coast_distance_of(inputs["ocean"].values, abs(x[1] - x[0]))


def _demo_monthly(inputs: xr.Dataset, settings: DemoSettings):
    """Lazy (time, y, x) chlorophyll, cloud fraction and ice thickness of the synthetic years."""
    import dask.array as da

    first, last = settings.years
    time = _monthly_time(first, last)
    ny, nx = inputs.sizes["y"], inputs.sizes["x"]
    cx = min(settings.chunk_x, nx)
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
    var = settings.variation
    ice = settings.sea_ice
    coast = da.from_array(coast_distance(inputs), chunks=chunks2)[None]
    cover_param = ice.cover(t, lon, lat, year, var, coast_distance=coast)
    coads = da.from_array(np.nan_to_num(np.asarray(inputs["coads_ice_cover"].values, float)),
                          chunks=(12, ny, cx))[midx]
    weight = da.from_array(np.asarray(inputs["coads_weight"].values, float),
                           chunks=(12, ny, cx))[midx]
    cover = weight * coads + (1.0 - weight) * cover_param
    cover = da.where(ocean, cover, 0.0)
    thickness = cover * ice.thickness(t, lon, lat)
    chl = settings.chlorophyll(t, depth, lon, year, var)
    chl = da.where(ocean & (cover < 0.5), chl, np.nan)
    cloud = da.from_array(np.asarray(inputs["cloud_fraction"].values, float),
                          chunks=(12, ny, cx))[midx]
    coords = {"time": time, "y": inputs["y"].values, "x": inputs["x"].values}
    dims = ("time", "y", "x")

    def arr(a, name, attrs):
        return xr.DataArray(a.rechunk(chunks3), dims=dims, coords=coords, name=name,
                            attrs=attrs)

    vprov = (f"years {first}-{last} modulated by the Antarctic Circumpolar Wave (White & "
             f"Peterson 1996): {var}")
    chl_a = arr(chl, "chl_sat", {
        "long_name": "surface chlorophyll-a", "units": "mg m-3",
        "provenance": _prov("featherstar.environment.parametric.ChlorophyllClimatology",
                            f"{settings.chlorophyll}; NaN on land and under ice (cover >= 0.5)"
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


SHELF_CURRENTS = ("parametric", "pop")


def pop_shelf_band(inputs: xr.Dataset, slope_current: AntarcticSlopeCurrent | None = None,
                   path=None) -> xr.Dataset:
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

    def da(a):
        return xr.DataArray(a, dims=("y", "x"), coords=coords,
                            attrs={"units": "m s-1", "provenance": prov})

    out = xr.Dataset({"u_east": da(np.where(has, ue, 0.0)), "v_north": da(np.where(has, vn,
                                                                                    0.0)),
                      "weight": da(weight).assign_attrs(units="1")})
    out.attrs["provenance"] = prov
    return out


def _demo_currents(inputs: xr.Dataset,
                   slope_current: AntarcticSlopeCurrent | None = None,
                   shelf_currents: str = "parametric", pop_file=None) -> xr.Dataset:
    """12 monthly OSCAR-like currents: geostrophic + Ekman (0-30 m) + the parametric slope /
    coastal current, or POP in the shelf band (east/north, m s-1)."""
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


def _demo_tides(inputs: xr.Dataset, settings: DemoSettings):
    """Parametric transports (east/north, pyTMD layout) of :class:`TidalClimatology`."""
    tc = settings.tides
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


# ---------------------------------------------------------------------------------------------
# The chain and the ENV.nc contract
# ---------------------------------------------------------------------------------------------
def _compute(objs, workers):
    import dask

    with dask.config.set(scheduler="threads", num_workers=workers or os.cpu_count() or 1):
        return dask.compute(*objs)


def assemble_environment(grid: xr.Dataset, depth: xr.DataArray, chl_sat: xr.DataArray,
                         cloud_fraction: xr.DataArray, ice_thickness: xr.DataArray,
                         currents: xr.Dataset, tides: xr.Dataset, *,
                         ice_drift: xr.Dataset | None = None, ice_cover=None,
                         arm_length: float = 0.142, cost_of_living: float = 3.5,
                         suess_cap: bool = True, min_months: int = 12, workers=None,
                         coastal_boundary: bool = True, coastal_width: float = 25e3,
                         attrs: dict | None = None) -> xr.Dataset:
    """Run light → NPP → seabed energy → statistics → currents and assemble ENV.nc.

    Parameters
    ----------
    grid : xarray.Dataset
        Model grid (:func:`.grid.polar_stereographic_grid`).
    depth : xarray.DataArray (y, x)
        Depth, m positive down, NaN on land.
    chl_sat, cloud_fraction, ice_thickness : xarray.DataArray (time, y, x)
        Monthly surface chlorophyll (mg m-3, NaN where not seen), cloud fraction (0–1) and
        effective ice thickness (m) — NumPy- or dask-backed.
    currents : xarray.Dataset
        Monthly east/north surface currents ``u_east``, ``v_north`` (time, y, x), m s-1.
    tides : xarray.Dataset
        Output of :func:`.tides.tidal_fields` (``tidal_speed``, ``tidal_axis`` …).
    ice_drift : xarray.Dataset, optional
        Monthly sea-ice drift to fill the current gaps.
    ice_cover : xarray.DataArray (time, y, x), optional
        Ice cover 0–1 (for the ``ice_cover_mean`` map only).
    arm_length, cost_of_living : float
        Habitability (m, cal d-1).
    suess_cap : bool
        Cap the Suess ratio at 1.
    min_months : int
        Minimum valid months for the mean current of a cell.
    workers : int, optional
        Threads for dask.
    coastal_boundary : bool
        Remove the onshore component of the mean current next to the coast
        (:func:`.currents.with_coastal_boundary`: fully within 1.5 cells, then decaying with
        ``coastal_width``) — the one place both builds get their coastal treatment.
    coastal_width : float
        e-folding distance of that condition beyond the first 1.5 cells [m].
    attrs : dict, optional
        Global attributes.

    Returns
    -------
    xarray.Dataset
        The ENV.nc contract (:data:`.synthetic.ENV_REQUIRED_VARIABLES`) plus the maps of
        Figs 5.20–5.34: ``ice_thickness_mean``/``_std``, ``ice_cover_mean``, ``chl_tot_mean``,
        ``chl_ice_mean``, ``cloud_fraction_mean``, ``par_mean``, ``npp_ocean``, ``npp_ice``,
        ``npp_std``, ``seabed_energy_std``, ``seabed_energy_annual`` (year, y, x),
        ``habitable_share`` and ``habitable_share_south_of_60`` (year), ``years_habitable``,
        ``current_speed``, ``current_bearing``, ``tidal_*``.
    """
    from .currents import coast_distance_of, mean_grid_currents, with_coastal_boundary
    from .food import annual_mean, productivity_statistics, seabed_energy
    from .production import monthly_npp

    ocean = depth.notnull() & (depth > 0)
    ocean_np = np.asarray(ocean.values)
    lat = grid["lat"].drop_vars([c for c in ("lon", "lat") if c in grid["lat"].coords])
    if chl_sat.chunks is not None:
        lat = lat.chunk(dict(zip(("y", "x"), chl_sat.chunks[1:], strict=True)))
    prod = monthly_npp(chl_sat, cloud_fraction, ice_thickness, lat)
    depth_l = depth
    if chl_sat.chunks is not None:
        depth_l = depth.chunk(dict(zip(("y", "x"), chl_sat.chunks[1:], strict=True)))
    npp_m = prod["npp"].where(ocean)
    energy_m = seabed_energy(npp_m, depth_l, suess_cap=suess_cap)
    lazy = {
        "annual": annual_mean(energy_m),
        "npp": npp_m.mean("time"),
        "npp_std": npp_m.std("time"),
        "energy_std": energy_m.std("time"),
        "npp_ocean": prod["npp_ocean"].where(ocean).mean("time"),
        "npp_ice": prod["npp_ice"].where(ocean).mean("time"),
        "chl_tot": prod["chl_tot"].where(ocean).mean("time"),
        "chl_ice": prod["chl_ice"].where(ocean).mean("time"),
        "par": prod["par"].where(ocean).mean("time"),
        "cloud": cloud_fraction.mean("time"),
        "ice": ice_thickness.where(ocean).mean("time"),
        "ice_std": ice_thickness.where(ocean).std("time"),
    }
    if ice_cover is not None:
        lazy["cover"] = ice_cover.where(ocean).mean("time")
    keys = list(lazy)
    done = dict(zip(keys, _compute([lazy[k] for k in keys], workers), strict=True))
    annual = done["annual"].astype("float64")
    stats = productivity_statistics(annual, ocean, grid["lat"], arm_length=arm_length,
                                    cost_of_living=cost_of_living)

    cur = mean_grid_currents(currents, ice_drift, convergence=grid, min_months=min_months)
    if coastal_boundary:
        res = abs(float(grid["x"][1] - grid["x"][0]))
        cur = with_coastal_boundary(cur, coast_distance_of(ocean_np, res), convergence=grid,
                                    width=coastal_width)

    dims = ("y", "x")
    coords = {"y": grid["y"], "x": grid["x"]}
    env = grid[["cell_area", "grid_convergence", "south_of_60"]].copy()
    env["depth"] = depth.assign_coords(coords)
    env["depth"].attrs.update({"units": "m", "positive": "down"})
    env["ocean"] = xr.DataArray(ocean_np, dims=dims, coords=coords, attrs={
        "long_name": "ocean cell (not land)",
        "provenance": depth.attrs.get("provenance", "") + "; ocean = depth > 0"})

    def put(name, da_, **at):
        da_ = da_.drop_vars([c for c in da_.coords if c not in da_.dims], errors="ignore")
        env[name] = da_.assign_coords({k: v for k, v in coords.items() if k in da_.dims})
        env[name].attrs = at

    npp_prov = prod["npp"].attrs["provenance"]
    put("npp", done["npp"], long_name="net primary production (combined ocean and sea ice), "
        "mean of all months", units="g m-2 d-1",
        standard_name="net_primary_productivity_of_biomass_expressed_as_carbon",
        provenance=npp_prov + "; mean of all months")
    put("npp_std", done["npp_std"], long_name="standard deviation of the monthly NPP",
        units="g m-2 d-1", provenance=npp_prov + "; std of all months")
    put("npp_ocean", done["npp_ocean"], long_name="ocean NPP, mean of the months observed",
        units="g m-2 d-1", provenance=prod["npp_ocean"].attrs["provenance"])
    put("npp_ice", done["npp_ice"], long_name="sea-ice algae NPP, mean of all months",
        units="g m-2 d-1", provenance=prod["npp_ice"].attrs["provenance"])
    put("chl_tot_mean", done["chl_tot"], long_name="column chlorophyll (ocean), mean",
        units="mg m-2", provenance=prod["chl_tot"].attrs["provenance"])
    put("chl_ice_mean", done["chl_ice"], long_name="effective ice-algae chlorophyll, mean",
        units="mg m-2", provenance=prod["chl_ice"].attrs["provenance"])
    put("par_mean", done["par"], long_name="PAR at the sea surface, mean of the monthly "
        "daily sums", units="J m-2 d-1", provenance=prod["par"].attrs["provenance"])
    put("cloud_fraction_mean", done["cloud"], long_name="cloud fraction, mean", units="1",
        provenance=cloud_fraction.attrs.get("provenance", "") + "; mean")
    put("ice_thickness_mean", done["ice"], long_name="effective sea-ice thickness, mean",
        units="m", provenance=ice_thickness.attrs.get("provenance", "") + "; mean")
    put("ice_thickness_std", done["ice_std"], long_name="effective sea-ice thickness, "
        "standard deviation of the months", units="m",
        provenance=ice_thickness.attrs.get("provenance", "") + "; std")
    if "cover" in done:
        put("ice_cover_mean", done["cover"], long_name="sea-ice cover, mean", units="1",
            provenance=ice_cover.attrs.get("provenance", "") + "; mean")
    eprov = stats["seabed_energy_mean"].attrs["provenance"]
    energy_mean = seabed_energy(env["npp"], env["depth"], suess_cap=suess_cap)
    put("seabed_energy", energy_mean, long_name="energy of organic matter reaching the seabed "
        "(mean over the years)", units="cal m-2 d-1",
        provenance=energy_mean.attrs["provenance"] + " of the mean NPP (= mean of the annual "
        "means); " + npp_prov)
    put("seabed_energy_std", done["energy_std"], long_name="standard deviation of the monthly "
        "seabed energy", units="cal m-2 d-1", provenance=eprov)
    for stat in ("max", "mean", "min"):
        put(f"seabed_energy_{stat}", stats[f"seabed_energy_{stat}"],
            long_name=f"{stat} over years of the annual mean seabed energy",
            units="cal m-2 d-1", provenance=eprov + "; " + npp_prov)
    env["seabed_energy_annual"] = stats["seabed_energy_annual"].astype("float32").drop_vars(
        [c for c in ("lon", "lat") if c in stats["seabed_energy_annual"].coords])
    env["seabed_energy_annual"].attrs = {
        "long_name": "annual mean seabed energy", "units": "cal m-2 d-1",
        "provenance": eprov + "; " + npp_prov}
    for name in ("habitable_share", "habitable_share_south_of_60"):
        env[name] = stats[name].astype(float)
        env[name].attrs = dict(stats[name].attrs)
    put("years_habitable", stats["years_habitable"],
        **stats["years_habitable"].attrs)
    env["year"].attrs = {"long_name": "calendar year", "units": "1"}

    for name in ("current_x", "current_y", "current_speed", "current_bearing"):
        put(name, cur[name].where(ocean), **cur[name].attrs)
    for name in ("tidal_speed", "tidal_axis", "tidal_flood", "tidal_ebb", "tidal_speed_std",
                 "tidal_axis_bearing", "tidal_excursion"):
        if name in tides:
            put(name, tides[name].where(ocean), **tides[name].attrs)
    for name in env.data_vars:
        if env[name].dims[-2:] == dims:
            env[name].attrs["grid_mapping"] = "spatial_ref"
        env[name].encoding.pop("grid_mapping", None)
    env = env.assign_coords(lon=grid["lon"], lat=grid["lat"])
    env.attrs = {
        "title": "FeatherStar environment (ENV.nc)", "Conventions": "CF-1.8",
        "resolution": grid.attrs["resolution"], "half_width": grid.attrs["half_width"],
        "habitability_threshold": stats.attrs["habitability_threshold"],
        "references": "thesis Sec 4.7, 5.7; SPEC section 8; issue 3",
        "featherstar_version": __version__,
        **{k: stats.attrs[k] for k in ("most_productive_year", "least_productive_year")
           if k in stats.attrs},
        **(attrs or {}),
    }
    for key in ("tide_constituents", "tide_window", "tide_n_times"):
        if key in tides.attrs:
            env.attrs[key] = tides.attrs[key]
    return env


def demo_environment(settings: DemoSettings | None = None, folder=None) -> xr.Dataset:
    """The default environment from ferret-datasets (issue 3 §10; see the module docstring).

    Parameters
    ----------
    settings : DemoSettings, optional
        Resolution, years and the parameters of the climatologies.
    folder : str or Path, optional
        Folder of the ferret-datasets files; default :data:`FERRET_DATA`.

    Returns
    -------
    xarray.Dataset
        ENV.nc (:func:`assemble_environment`), ``source = "demo"``; the parametric fields
        (chlorophyll, ice, tides) carry ``synthetic`` in their provenance.

    Raises
    ------
    InputError
        When a ferret file is missing (naming it and the apt command) or unreadable.
    """
    from .tides import prediction_times, tidal_fields

    settings = settings or DemoSettings()
    first, last = parse_years(settings.years)
    settings = _replace(settings, years=(first, last))
    inputs = demo_inputs(settings, folder)
    chl, cloud, thickness, cover = _demo_monthly(inputs, settings)
    currents = _demo_currents(inputs, settings.slope_current, settings.shelf_currents,
                              settings.pop_file)
    tu, tv, _ = _demo_tides(inputs, settings)
    times = prediction_times(settings.tide_start, settings.tide_days, settings.tide_step_hours)
    tides = tidal_fields(tu, tv, inputs["depth"], times=times, convergence=inputs,
                         workers=settings.workers, min_depth=settings.tide_min_depth)
    grid = inputs[["cell_area", "grid_convergence", "south_of_60"]]
    grid.attrs = dict(inputs.attrs)
    env = assemble_environment(
        grid, inputs["depth"], chl, cloud, thickness, currents, tides, ice_cover=cover,
        arm_length=settings.arm_length, cost_of_living=settings.cost_of_living,
        suess_cap=settings.suess_cap, workers=settings.workers,
        coastal_boundary=settings.coastal_boundary, coastal_width=settings.coastal_width,
        attrs={"source": "demo", "synthetic": 0,
               "demo_inputs": "ferret-datasets (ETOPO5, Levitus, FNOC winds, Esbensen-Kushnir, "
                              "COADS) + featherstar.environment.parametric (synthetic "
                              "chlorophyll, sea ice, tides)",
               "years": f"{first}-{last}",
               "years_note": "synthetic years: climatological months modulated by the "
                             "Antarctic Circumpolar Wave (featherstar.environment.parametric)"})
    env["geostrophic_valid"] = inputs["geostrophic_valid"] & env["ocean"]
    env["geostrophic_valid"].attrs = dict(inputs["geostrophic_valid"].attrs,
                                          grid_mapping="spatial_ref")
    return env


def _replace(settings, **changes):
    import dataclasses

    return dataclasses.replace(settings, **changes)


# ---------------------------------------------------------------------------------------------
# Real data (thesis datasets in a data directory)
# ---------------------------------------------------------------------------------------------
def _dataset_dir(data_dir, name) -> Path:
    from .catalog import get_source

    source = get_source(name)
    return Path(data_dir) / (source.folder or source.name)


def _first_existing(folder: Path, names) -> Path | None:
    for n in names:
        for candidate in (folder / n, folder / f"{n}.gz"):
            if candidate.exists():
                return candidate
    return None


def real_input_files(data_dir, years=(2003, 2018)) -> dict:
    """The files of a real build, or one :class:`InputError` naming every missing file.

    Layout (``DATA_DIR/<dataset>/…``, as ``featherstar data fetch`` writes it):

    * ``ibcso_v2/IBCSO_v2_bed.tif`` (or ``ibcso_v1/ibcso_v1_bed.grd``/``.tif``, or
      ``gebco_2024/GEBCO_2024.nc``);
    * ``neo_chlorophyll/MY1DMM_CHLORA_YYYY-MM.FLOAT.TIFF`` and
      ``neo_cloud_fraction/MODAL2_M_CLD_FR_YYYY-MM.FLOAT.TIFF`` for every month;
    * ``giomas/heff.HYYYY`` (or ``.gz``) for every year and ``giomas/grid.dat``;
    * ``oscar_v1/oscar_vel{YYYY}.nc`` for every year;
    * ``nsidc_icemotion/icemotion_daily_sh_25km_YYYY0101_YYYY1231_v4.1.nc`` for every year;
    * ``cats2008/CATS2008_v2023/CATS2008_v2023.nc`` or ``cats2008/CATS2008/…`` (OTIS);
    * optional: ``bedmachine_antarctica/BedMachineAntarctica-v3.nc`` (ice shelves).

    Returns
    -------
    dict
        ``bathymetry`` (Path, reader name), ``chlorophyll``, ``cloud`` (lists of Paths),
        ``giomas`` (list), ``giomas_grid``, ``oscar`` (list), ``icemotion`` (list),
        ``cats2008`` (folder), ``bedmachine`` (Path or None).

    Raises
    ------
    InputError
        Listing every missing file, grouped by dataset, with how to get each dataset.
    """
    from .readers import find_cats2008

    data_dir = Path(data_dir)
    first, last = parse_years(years)
    yrs = range(first, last + 1)
    missing: dict[str, list[str]] = {}
    out: dict = {}

    def need(name, filenames):
        folder = _dataset_dir(data_dir, name)
        found = []
        for fn in filenames:
            p = _first_existing(folder, [fn])
            if p is None:
                missing.setdefault(name, []).append(str(folder / fn))
            found.append(p)
        return found

    bathy = None
    for name, fns, reader in (("ibcso_v2", ("IBCSO_v2_bed.tif",), "ibcso"),
                              ("ibcso_v1", ("ibcso_v1_bed.grd", "ibcso_v1_bed.tif"), "ibcso"),
                              ("gebco_2024", ("GEBCO_2024.nc",), "gebco")):
        p = _first_existing(_dataset_dir(data_dir, name), fns)
        if p is not None:
            bathy = (p, reader)
            break
    if bathy is None:
        missing["ibcso_v2"] = [str(_dataset_dir(data_dir, "ibcso_v2") / "IBCSO_v2_bed.tif")]
    out["bathymetry"] = bathy
    out["chlorophyll"] = need("neo_chlorophyll", [f"MY1DMM_CHLORA_{y}-{m:02d}.FLOAT.TIFF"
                                                  for y in yrs for m in range(1, 13)])
    out["cloud"] = need("neo_cloud_fraction", [f"MODAL2_M_CLD_FR_{y}-{m:02d}.FLOAT.TIFF"
                                               for y in yrs for m in range(1, 13)])
    out["giomas"] = need("giomas", [f"heff.H{y}" for y in yrs])
    out["giomas_grid"] = need("giomas", ["grid.dat"])[0]
    out["oscar"] = need("oscar_v1", [f"oscar_vel{y}.nc" for y in yrs])
    out["icemotion"] = need("nsidc_icemotion",
                            [f"icemotion_daily_sh_25km_{y}0101_{y}1231_v4.1.nc" for y in yrs])
    cats = _dataset_dir(data_dir, "cats2008")
    try:
        find_cats2008(cats)
        out["cats2008"] = cats
    except InputError:
        missing["cats2008"] = [str(cats / "CATS2008_v2023/CATS2008_v2023.nc") + " (or "
                               + str(cats / "CATS2008/grid_CATS2008") + " + uv.CATS2008.out)"]
    out["bedmachine"] = _first_existing(_dataset_dir(data_dir, "bedmachine_antarctica"),
                                        ["BedMachineAntarctica-v3.nc",
                                         "BedMachineAntarctica_2020-07-15_v02.nc"])
    if missing:
        lines = []
        for name, files in missing.items():
            shown = files if len(files) <= 4 else [*files[:2], "…", files[-1]]
            lines.append(f"{name}: {len(files)} file(s) missing: {', '.join(shown)} — "
                         f"{how_to_get(name)}")
        n = sum(len(f) for f in missing.values())
        raise InputError(f"{n} input file(s) of the real build are missing:\n  "
                         + "\n  ".join(lines), source=data_dir,
                         fix="fetch or download them (see `featherstar data list`), or build "
                             "the default environment with --source demo")
    return out


def _monthly_means(ds: xr.Dataset) -> xr.Dataset:
    return ds.resample(time="MS").mean()


def real_environment(data_dir, years=(2003, 2018), resolution: float = DEFAULT_RESOLUTION,
                     half_width: float = DEFAULT_HALF_WIDTH, *, arm_length: float = 0.142,
                     cost_of_living: float = 3.5, suess_cap: bool = True,
                     workers=None) -> xr.Dataset:
    """ENV.nc from the thesis's real datasets (Sec 4.7) with the readers of :mod:`.readers`.

    Bathymetry (IBCSO, cubic), NEO chlorophyll and cloud fraction (bilinear), GIOMAS ice
    thickness (curvilinear interpolation), OSCAR currents with NSIDC ice drift in the gaps
    (monthly means), CATS2008 tides through pyTMD (transport ÷ max(depth, 10 m)), BedMachine
    ice shelves (optional; their cells are not ocean). The mean current gets the same coastal
    boundary as the default build (no onshore flow within 1.5 cells of the coast,
    :func:`.currents.with_coastal_boundary` in :func:`assemble_environment`); OSCAR is
    already the 0–30 m mean and, with the ice drift in its gaps, an observed field, so no
    Ekman or parametric slope-current overlay is added. See :func:`real_input_files` for the layout.

    Raises
    ------
    InputError
        Naming every missing file and how to get it (before any work is done).
    """
    from .readers import (
        cats2008_model,
        depth_from_elevation,
        ice_shelf_mask,
        read_bedmachine,
        read_gebco,
        read_giomas,
        read_ibcso,
        read_neo_series,
        read_nsidc_icemotion,
        read_oscar,
        regrid_to,
    )
    from .tides import tidal_fields_from_model

    first, last = parse_years(years)
    files = real_input_files(data_dir, (first, last))
    grid = polar_stereographic_grid(resolution, half_width)
    path, reader = files["bathymetry"]
    elev = (read_ibcso if reader == "ibcso" else read_gebco)(path)
    depth = depth_from_elevation(regrid_to(elev, grid, "cubic"))
    if files["bedmachine"] is not None:
        bm = regrid_to(read_bedmachine(files["bedmachine"], ("thickness", "surface")), grid,
                       "bilinear")
        shelf = ice_shelf_mask(bm)
        depth = depth.where(~shelf.values)
        depth.attrs["provenance"] += "; ice shelves (BedMachine) are not ocean"
    depth = depth.drop_vars([c for c in depth.coords if c not in ("y", "x")])

    def monthly(paths, product):
        parts = [regrid_to(_pad_longitudes(read_neo_series(paths[i:i + 12], product)), grid,
                           "bilinear") for i in range(0, len(paths), 12)]
        out = xr.concat(parts, "time")
        return out.drop_vars([c for c in out.coords if c not in ("time", "y", "x")])

    chl = monthly(files["chlorophyll"], "chlorophyll")
    cloud = monthly(files["cloud"], "cloud_fraction")
    heff = xr.concat([regrid_to(read_giomas(p, files["giomas_grid"]), grid, "bilinear")
                      for p in files["giomas"]], "time")
    heff = heff.drop_vars([c for c in heff.coords if c not in ("time", "y", "x")])
    heff = heff.fillna(0.0)
    time = _monthly_time(first, last)
    for da_ in (chl, cloud, heff):
        if da_.sizes["time"] != time.size:
            raise InputError(f"{da_.name}: {da_.sizes['time']} months, expected {time.size}",
                             source=data_dir, variable=str(da_.name))
    chl, cloud, heff = (d.assign_coords(time=time) for d in (chl, cloud, heff))
    oscar = xr.concat([_monthly_means(read_oscar(p)) for p in files["oscar"]], "time")
    oscar = regrid_to(xr.Dataset({k: _pad_longitudes(v) for k, v in oscar.data_vars.items()},
                                 attrs=oscar.attrs), grid, "bilinear")
    ice = xr.concat([_monthly_means(read_nsidc_icemotion(p)) for p in files["icemotion"]],
                    "time")
    ice = regrid_to(ice.drop_vars([c for c in ("lon", "lat") if c in ice.coords]), grid,
                    "bilinear")
    oscar, ice = (d.drop_vars([c for c in ("lon", "lat") if c in d.coords]) for d in (oscar,
                                                                                     ice))
    grid_d = grid.assign(depth=depth)
    tides = tidal_fields_from_model(cats2008_model(files["cats2008"]), grid_d, workers=workers)
    return assemble_environment(
        grid, depth, chl, cloud, heff, oscar, tides, ice_drift=ice, arm_length=arm_length,
        cost_of_living=cost_of_living, suess_cap=suess_cap, workers=workers,
        attrs={"source": "real", "synthetic": 0, "years": f"{first}-{last}",
               "data_dir": str(data_dir)})
