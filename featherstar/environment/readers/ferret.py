"""Readers of the NOAA/PMEL Ferret climatologies of Debian's ``ferret-datasets``.

``/usr/share/ferret-vis/data`` (28 MB; ``apt-get install -y --no-install-recommends
ferret-datasets``) holds the inputs of the offline default environment:

* ETOPO5 5′ relief (NGDC 1988) — :func:`read_etopo5`;
* Levitus (1982) 1° annual T/S — ``read_ferret(path, "levitus")`` (geostrophy in
  :func:`featherstar.environment.currents.geostrophic_surface_current`);
* FNOC monthly winds 1982–1992 — :func:`monthly_winds` (12 calendar months);
* Esbensen & Kushnir (1981) monthly cloudiness — :func:`cloud_climatology` (filled by
  latitude south of its data, 70°S);
* COADS monthly SST (Woodruff et al. 1987) — :func:`coads_ice_cover` (ice cover 1 at the
  freezing point, 0 at ``ramp`` K above it).

Every reader keeps the source's lon/lat grid south of :data:`READ_NORTH`; the builder
regrids. A missing or unreadable file raises :class:`~featherstar.errors.InputError` with
the apt command.

References
----------
Esbensen, S. K. & Kushnir, Y. (1981). The heat budget of the global ocean: an atlas based on
estimates from surface marine observations. Oregon State Univ., Climatic Res. Inst. Rep. 29.
Levitus, S. (1982). Climatological Atlas of the World Ocean. NOAA Prof. Paper 13.
NGDC (1988). ETOPO5 5-minute gridded elevation data. NOAA National Geophysical Data Center.
Woodruff, S. D., Slutz, R. J., Jenne, R. L. & Steurer, P. M. (1987). A comprehensive
ocean-atmosphere data set. Bull. Amer. Meteor. Soc. 68, 1239–1250.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from ..._typing import ArrayLike, FloatArray, IntArray, PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import geographic, pad_longitudes

__all__ = [
    "ETOPO5_SPACING",
    "FERRET_DATA",
    "FERRET_FILES",
    "FERRET_INSTALL",
    "READ_NORTH",
    "cloud_climatology",
    "coads_ice_cover",
    "ferret_geographic",
    "ferret_paths",
    "monthly_winds",
    "open_ferret",
    "read_ferret",
    "read_etopo5",
]

#: Folder of Debian's ferret-datasets (NOAA/PMEL climatologies).
FERRET_DATA = Path("/usr/share/ferret-vis/data")
#: The files of ferret-datasets the default environment reads.
FERRET_FILES = {
    "etopo5": "etopo5.cdf",
    "levitus": "levitus_climatology.cdf",
    "winds": "monthly_navy_winds.cdf",
    "clouds": "esku_heat_budget.cdf",
    "coads": "coads_climatology.cdf",
}
#: Latitude dimension of each file (the reader keeps the rows south of :data:`READ_NORTH`).
FERRET_LATITUDE = {"etopo5": "ETOPO05_Y", "levitus": "YAXLEVITR", "winds": "FNOCY",
                   "clouds": "ESKUY", "coads": "COADSY"}
#: How to install them (without the flag apt pulls in 1.3 GB of recommended packages).
FERRET_INSTALL = "apt-get install -y --no-install-recommends ferret-datasets"
#: Northern limit of the source fields read (degrees; the grid corners reach about 47.6°S).
READ_NORTH = -35.0
#: Spacing of ETOPO5 along the meridians, m (5 arc-minutes).
ETOPO5_SPACING = 9_266.0


def ferret_paths(folder: PathLike | None = None, keys: Collection[str] | None = None
                 ) -> dict[str, Path]:
    """Paths of the ferret-datasets files, or one :class:`InputError` naming every missing one.

    Parameters
    ----------
    folder : str or Path, optional
        Folder holding the ``.cdf`` files; default :data:`FERRET_DATA`.
    keys : iterable of str, optional
        Keys of :data:`FERRET_FILES` needed (default: all).

    Returns
    -------
    dict
        Key of :data:`FERRET_FILES` → path.
    """
    folder = Path(folder) if folder is not None else FERRET_DATA
    paths = {k: folder / name for k, name in FERRET_FILES.items()
             if keys is None or k in keys}
    missing = [p for p in paths.values() if not p.is_file()]
    if missing:
        names = ", ".join(p.name for p in missing)
        raise InputError(
            f"missing demo input file(s) {names} of the Debian package ferret-datasets",
            source=folder,
            fix=f"install it with `{FERRET_INSTALL}` (apt, 28 MB; on systems without apt "
                "copy the NOAA/PMEL Ferret demonstration data files there)")
    return paths


def open_ferret(path: Path) -> xr.Dataset:
    """Open a ferret-datasets NetCDF file without decoding its times.

    Parameters
    ----------
    path : Path
        The ``.cdf`` file.

    Returns
    -------
    xarray.Dataset
        The file as opened by ``xarray.open_dataset(path, decode_times=False)``.

    Raises
    ------
    InputError
        When the file cannot be read (corrupt or truncated), with the reinstall command.
    """
    try:
        return xr.open_dataset(path, decode_times=False)
    except Exception as exc:  # corrupt/truncated NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot be read as NetCDF ({first})", source=path,
                         fix="reinstall ferret-datasets (`apt-get install --reinstall -y "
                             "--no-install-recommends ferret-datasets`)") from None


def _variable(ds: xr.Dataset, name: str, path: PathLike | None) -> xr.DataArray:
    if name not in ds.variables:
        raise InputError(f"variable {name!r} not in file (has {sorted(map(str, ds.data_vars))})",
                         source=path, variable=name, fix="reinstall ferret-datasets")
    return ds[name]


def ferret_geographic(values: ArrayLike, lat: ArrayLike, lon: ArrayLike, name: str,
                      attrs: Mapping[str, object], lead: tuple[str, ArrayLike] | None = None
                      ) -> xr.DataArray:
    """A (…, lat, lon) array as a GDAL-ready EPSG:4326 DataArray.

    Longitudes are wrapped so that the antimeridian is crossed without a seam (two columns
    repeated on each side). ``lead`` is the (name, values) of the leading dimension, if any.
    """
    dims = ("lat", "lon") if lead is None else (lead[0], "lat", "lon")
    lat = np.asarray(lat, float)
    coords: dict[str, ArrayLike] = {"lat": lat, "lon": np.asarray(lon, float)}
    if lead is not None:
        coords[lead[0]] = lead[1]
    da = xr.DataArray(np.asarray(values, "float32"), dims=dims, coords=coords)
    # rows whose cells reach beyond the pole (a row at exactly 90 S) make PROJ fail
    half = 0.5 * abs(float(np.median(np.diff(lat)))) if lat.size > 1 else 0.0
    da = pad_longitudes(geographic(da.isel(lat=np.flatnonzero(lat - half >= -90.0 - 1e-9))),
                        pad=2)
    da.name = name
    da.attrs = dict(attrs)
    return da


def read_ferret(path: PathLike, key: str) -> xr.Dataset:
    """One ferret-datasets file (key of :data:`FERRET_FILES`), rows south of 35°S."""
    return _south(open_ferret(Path(path)), FERRET_LATITUDE[key])


def _south(ds: xr.Dataset, ydim: str) -> xr.Dataset:
    return ds.sel({ydim: slice(-90.0, READ_NORTH)}) if ds[ydim][0] < ds[ydim][-1] else ds.sel(
        {ydim: slice(READ_NORTH, -90.0)})


def read_etopo5(path: PathLike) -> xr.DataArray:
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
    ds = read_ferret(path, "etopo5")
    rose = _variable(ds, "ROSE", path)
    prov = provenance(f"ETOPO5 5-minute relief (NGDC 1988; ferret-datasets {path.name})",
                      str(ds.attrs.get("IRI_LDEO_note", "1988")), "read as elevation")
    return ferret_geographic(rose.values, ds["ETOPO05_Y"].values, ds["ETOPO05_X"].values,
                       "elevation", {"units": "m", "long_name": "ETOPO5 elevation (positive up)",
                                     "provenance": prov})


def _month_index(time_hours: ArrayLike, origin_month: int = 0) -> IntArray:
    """Calendar month (0–11) of ferret times in hours since a reference (mid-month values)."""
    days = np.asarray(time_hours, float) / 24.0
    return np.floor((days % 365.2425) / 30.436875).astype(int) % 12


def monthly_winds(winds: xr.Dataset, source: PathLike | None = None
                  ) -> tuple[np.ndarray, np.ndarray, FloatArray, FloatArray]:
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


def cloud_climatology(esku: xr.Dataset, source: PathLike | None = None
                      ) -> tuple[FloatArray, FloatArray, FloatArray]:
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
                    source: PathLike | None = None
                    ) -> tuple[FloatArray, FloatArray, FloatArray, float]:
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
