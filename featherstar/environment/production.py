"""Net primary production from light, ocean and ice chlorophyll (thesis Sec 4.7.1).

P = PAR(0+) · Chl_tot · Ψ_l (Morel 1991; thesis Eq 4.85), with

* PAR from :mod:`featherstar.environment.light` (clear sky, clouds, quanta);
* ocean Chl_tot from satellite surface chlorophyll (Antoine & Morel 1996, Eq A10b; Eq 4.90);
* ice chlorophyll from monthly ice-core means (Saenz & Arrigo 2014 or Meiners et al. 2012;
  Tab 4.6) reduced by the light left under the ice (Little et al. 1972 fit; Eq 4.91);
* light utilisation Ψ_l = (12/4.6)·ā*·φ̄_u (Eq 4.92) with φ̄_u = 0.010 mol C E-1 (SPEC §8).

Every function works on NumPy arrays and on xarray DataArrays (lazy dask arrays stay lazy);
:func:`monthly_npp` builds the whole monthly chain on (time, y, x) fields.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, overload

import numpy as np
import xarray as xr

from .._typing import ArrayLike, BoolArray, FloatArray, Numeric
from .light import (
    EINSTEIN_PER_JOULE,
    FrouinCoefficients,
    antoine_morel_cloud_factor,
    clear_sky_par_table,
)

__all__ = [
    "CHL_SAT_VALID_RANGE",
    "ICE_CHLOROPHYLL",
    "antoine_morel_chl_tot",
    "chl_sat_out_of_range",
    "ice_chlorophyll_climatology",
    "little_relative_light",
    "ice_chlorophyll",
    "light_utilisation_index",
    "morel_npp",
    "clear_sky_fields",
    "monthly_npp",
]

#: Validity range of Eq 4.90 for the satellite (surface) chlorophyll, mg m-3 (SPEC §8).
CHL_SAT_VALID_RANGE = (0.02, 20.0)

#: Monthly sea-ice chlorophyll, mg m-2, Jan..Dec (thesis Tab 4.6).
ICE_CHLOROPHYLL = {
    "saenz_arrigo": (8.1, 8.6, 8.8, 5.7, 3.1, 1.6, 0.5, 0.6, 2.1, 5.7, 10.9, 9.2),
    "meiners": (15.9, 27.2, 11.1, 12.3, 1.8, 4.2, 1.9, 3.3, 7.6, 7.4, 5.4, 4.8),
}

_NPP_STANDARD_NAME = "net_primary_productivity_of_biomass_expressed_as_carbon"


def _provenance(what: str, inputs: Sequence[str] = ()) -> str:
    from .. import __version__
    from .grid import provenance

    text = what + ("; inputs: " + ", ".join(inputs) if inputs else "")
    return provenance(f"featherstar.environment.production (featherstar {__version__})",
                      processing=text)


def antoine_morel_chl_tot(chl_sat: ArrayLike | xr.DataArray, *,
                          valid_range: tuple[float, float] = CHL_SAT_VALID_RANGE,
                          clip: bool = True) -> FloatArray | xr.DataArray:
    """Column-integrated chlorophyll from surface chlorophyll (Antoine & Morel 1996; Eq 4.90).

    Parameters
    ----------
    chl_sat : array_like or xarray.DataArray
        Satellite (surface) chlorophyll-a, mg m-3. NaN (no data) stays NaN.
    valid_range : tuple of float, optional
        Range of ``chl_sat`` in which the fit holds, mg m-3 (0.02-20).
    clip : bool, optional
        Clip ``chl_sat`` into ``valid_range`` before applying the fit (default); flag the
        clipped cells with :func:`chl_sat_out_of_range`.

    Returns
    -------
    numpy.ndarray or xarray.DataArray
        Chl_tot, mg m-2, integrated down to the 0.1 % light depth.

    Notes
    -----
    log10 Chl_tot = 1.808 + 0.499 x + 3.927e-2 x² − 8.574e-3 x³ − 4.826e-3 x⁴, x = log10 Chl_sat.
    The thesis states the range for Chl_tot; it applies to Chl_sat (SPEC §8).

    References
    ----------
    Antoine, D. & Morel, A. (1996) Global Biogeochem. Cycles 10(1), 43-55, Eq A10b.
    """
    c = chl_sat
    if clip:
        c = np.minimum(np.maximum(c, valid_range[0]), valid_range[1])
    x = np.log10(c)
    y = 1.808 + x * (0.499 + x * (3.927e-2 + x * (-8.574e-3 + x * -4.826e-3)))
    return 10.0**y


def chl_sat_out_of_range(chl_sat: Numeric, *,
                         valid_range: tuple[float, float] = CHL_SAT_VALID_RANGE
                         ) -> BoolArray | xr.DataArray | bool:
    """Flag surface chlorophyll outside the validity range of Eq 4.90.

    Parameters
    ----------
    chl_sat : float, ndarray or DataArray
        Surface chlorophyll, mg m-3.
    valid_range : tuple of float, optional
        Valid range, mg m-3.

    Returns
    -------
    bool, numpy.ndarray or xarray.DataArray of bool
        True where ``chl_sat`` is finite and outside the range (NaN is not flagged).
    """
    return (chl_sat < valid_range[0]) | (chl_sat > valid_range[1])


def ice_chlorophyll_climatology(month: ArrayLike | xr.DataArray,
                                source: str = "saenz_arrigo") -> FloatArray | xr.DataArray:
    """Monthly sea-ice chlorophyll of Tab 4.6.

    Parameters
    ----------
    month : int, array_like or xarray.DataArray
        Month, 1-12.
    source : {"saenz_arrigo", "meiners"}, optional
        Row of Tab 4.6: Saenz & Arrigo (2014, Fig 12; default) or Meiners et al. (2012, Fig 2).

    Returns
    -------
    numpy.ndarray or xarray.DataArray
        Ice chlorophyll, mg m-2, shaped like ``month``.

    References
    ----------
    Saenz, B. T. & Arrigo, K. R. (2014) J. Geophys. Res. Oceans 119, 3645-3678.
    Meiners, K. M. et al. (2012) Geophys. Res. Lett. 39, L21602.
    """
    try:
        table = np.asarray(ICE_CHLOROPHYLL[source])
    except KeyError:
        from ..errors import InputError

        raise InputError(
            f"unknown ice-chlorophyll source {source!r}",
            variable="source",
            fix=f"use one of {sorted(ICE_CHLOROPHYLL)}",
        ) from None
    if isinstance(month, xr.DataArray):
        return xr.DataArray(table[np.asarray(month.values, dtype=int) - 1], coords=month.coords,
                            dims=month.dims)
    return table[np.asarray(month, dtype=int) - 1]


def little_relative_light(ice_thickness: Numeric) -> Numeric:
    """Relative light left under sea ice, I_rel = 0.04/(h + 0.04) (Eq 4.91).

    Parameters
    ----------
    ice_thickness : float, ndarray or DataArray
        Effective ice thickness h_eff, m (≥ 0).

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        I_rel, dimensionless in (0, 1].

    References
    ----------
    Fit to the photometric measurements of Little, Hunkins & Cline (1972), thesis Eq 4.91.
    """
    return 0.04 / (ice_thickness + 0.04)


def ice_chlorophyll(ice_thickness: Numeric, month: ArrayLike | xr.DataArray,
                    *, source: str = "saenz_arrigo",
                    min_thickness: float = 0.05) -> FloatArray | xr.DataArray:
    """Photosynthetically effective ice-algae chlorophyll, Tab 4.6 × I_rel(h) (Eq 4.91).

    Parameters
    ----------
    ice_thickness : float, ndarray or DataArray
        Sea-ice thickness, m. NaN is treated as no ice.
    month : int, array_like or xarray.DataArray
        Month, 1-12 (broadcast against ``ice_thickness``; a DataArray aligns by dims).
    source : {"saenz_arrigo", "meiners"}, optional
        Row of Tab 4.6.
    min_thickness : float, optional
        Ice thinner than this holds no ice algae, m (0.05 m, Tab 6.2).

    Returns
    -------
    numpy.ndarray or xarray.DataArray
        Effective ice chlorophyll, mg m-2 (0 where there is no ice).
    """
    table = ice_chlorophyll_climatology(month, source)
    h = ice_thickness
    has_ice = h >= min_thickness  # False for NaN
    value = table * little_relative_light(h)
    if isinstance(value, xr.DataArray):
        return value.where(has_ice, 0.0)
    return np.where(has_ice, value, 0.0)


def light_utilisation_index(a_star: float = 16.0, phi_u: float = 0.010) -> float:
    """Light utilisation index Ψ_l = (12/4.6)·ā*·φ̄_u (Antoine & Morel 1996; Eq 4.92).

    Parameters
    ----------
    a_star : float, optional
        Mean chlorophyll-specific absorption ā*, m2 g_Chl-1 (16, Bannister 1974).
    phi_u : float, optional
        Mean quantum yield of growth φ̄_u, mol C E-1 (0.010; missing from the thesis, SPEC §8).

    Returns
    -------
    float
        Ψ_l, g_C g_Chl-1 (E m-2)-1 (0.4174 with the defaults).
    """
    return 12.0 / 4.6 * a_star * phi_u


@overload
def morel_npp(par: xr.DataArray, chl_tot: Numeric, psi: float | None = None
              ) -> xr.DataArray: ...
@overload
def morel_npp(par: Numeric, chl_tot: Numeric, psi: float | None = None) -> Numeric: ...
def morel_npp(par: Numeric, chl_tot: Numeric, psi: float | None = None) -> Numeric:
    """Net primary production P = PAR · Chl_tot · Ψ_l (Morel 1991; Eq 4.85).

    Parameters
    ----------
    par : float, ndarray or DataArray
        Daily PAR at the surface (under the ice for ice algae, via I_rel in Chl), E m-2 d-1.
    chl_tot : float, ndarray or DataArray
        Column chlorophyll, mg m-2 (converted to g m-2 here).
    psi : float, optional
        Light utilisation index, g_C g_Chl-1 (E m-2)-1; default :func:`light_utilisation_index`.

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        NPP, g_C m-2 d-1.

    References
    ----------
    Morel, A. (1991) Prog. Oceanogr. 26, 263-306. Antoine & Morel (1996).
    """
    if psi is None:
        psi = light_utilisation_index()
    return par * (chl_tot * 1e-3) * psi


def _interp_rows(table: np.ndarray, lat: np.ndarray, *, table_lat: FloatArray,
                 ndim: int) -> FloatArray:
    """Interpolate each time row of ``table`` (T, [1, ...,] L) at the cells ``lat``."""
    tab = np.asarray(table).reshape(table.shape[0], table.shape[-1])
    lat = np.asarray(lat)
    cells = lat.reshape(lat.shape[lat.ndim - ndim:])
    out = np.empty((tab.shape[0], *cells.shape))
    for i in range(tab.shape[0]):  # loop over months only, never over cells
        out[i] = np.interp(cells, table_lat, tab[i])
    return out


def clear_sky_fields(latitude: xr.DataArray, time: xr.DataArray, *, latitude_step: float = 0.05,
                     n_nodes: int = 48, coefficients: FrouinCoefficients | None = None,
                     time_chunks: int | tuple[int, ...] | None = None
                     ) -> tuple[xr.DataArray, xr.DataArray]:
    """Monthly-mean clear-sky PAR and effective noon elevation on a grid.

    Parameters
    ----------
    latitude : xarray.DataArray
        Cell-centre latitude, degrees north, e.g. dims (y, x); may be dask-backed.
    time : xarray.DataArray
        Monthly time coordinate (datetime64 or cftime; year and month are used).
    latitude_step : float, optional
        Spacing of the latitude table the fields are interpolated from, degrees.
    n_nodes : int, optional
        Quadrature nodes per day.
    coefficients : FrouinCoefficients, optional
        Coefficients of Eq 4.88.
    time_chunks : int or tuple of int, optional
        Dask chunks along time of the result when ``latitude`` is dask-backed (default 1).

    Returns
    -------
    par_clear : xarray.DataArray
        Mean daily clear-sky PAR of each month, J m-2 d-1, dims (time, *latitude.dims).
    noon_elevation : xarray.DataArray
        PAR-weighted monthly noon solar elevation, degrees, same dims.

    Notes
    -----
    Clear-sky PAR depends on latitude and date only: it is computed on a latitude table
    (every distinct month once) and interpolated linearly to the cells. With a dask-backed
    latitude the result is lazy, chunked like ``latitude`` and one month per chunk in time.
    """
    lat_min = float(np.floor(float(latitude.min()) / latitude_step) * latitude_step)
    lat_max = float(np.ceil(float(latitude.max()) / latitude_step) * latitude_step)
    lat_max = max(lat_max, lat_min + latitude_step)
    table_lat, par, alpha = clear_sky_par_table(
        time.dt.year.values, time.dt.month.values, latitude_step=latitude_step,
        latitude_range=(lat_min, lat_max), n_nodes=n_nodes, coefficients=coefficients,
    )
    dims = (time.dims[0], "table_latitude")
    par_t = xr.DataArray(par, dims=dims, coords={time.dims[0]: time.values})
    alpha_t = xr.DataArray(alpha, dims=dims, coords={time.dims[0]: time.values})
    dask: Literal["forbidden", "parallelized"] = "forbidden"
    if latitude.chunks is not None:
        tc = {time.dims[0]: time_chunks or 1}
        par_t = par_t.chunk(tc)
        alpha_t = alpha_t.chunk(tc)
        dask = "parallelized"
    out = [
        xr.apply_ufunc(
            _interp_rows, tab, latitude, input_core_dims=[["table_latitude"], []],
            kwargs={"table_lat": table_lat, "ndim": latitude.ndim}, dask=dask,
            output_dtypes=[float],
        ).transpose(time.dims[0], *latitude.dims)
        for tab in (par_t, alpha_t)
    ]
    drop = [c for c in ("lat", "lon") if c in out[0].coords and c not in out[0].dims]
    par_clear = out[0].drop_vars(drop)
    par_clear.attrs = {
        "long_name": "clear-sky photosynthetically available radiation, monthly mean of daily sums",
        "units": "J m-2 d-1",
        "provenance": _provenance(
            "Frouin et al. (1989) Eq 4.88 with SPEC 8 fixes, integrated over daylight hour angles "
            "(Gauss-Legendre), averaged over the days of each month; NOAA/Spencer solar position"
        ),
    }
    noon = out[1].drop_vars(drop)
    noon.attrs = {
        "long_name": "PAR-weighted monthly mean solar elevation at noon",
        "units": "degree",
        "provenance": _provenance("NOAA/Spencer declination, weighted by daily clear-sky PAR"),
    }
    return par_clear, noon


def _attrs(long_name: str, units: str, what: str, inputs: Sequence[str] = (),
           standard_name: str | None = None) -> dict[str, str]:
    attrs = {"long_name": long_name, "units": units, "provenance": _provenance(what, inputs)}
    if standard_name:
        attrs["standard_name"] = standard_name
    return attrs


def monthly_npp(
    chl_sat: xr.DataArray,
    cloud_fraction: xr.DataArray,
    ice_thickness: xr.DataArray,
    latitude: xr.DataArray,
    *,
    ice_source: str = "saenz_arrigo",
    min_ice_thickness: float = 0.05,
    a_star: float = 16.0,
    phi_u: float = 0.010,
    f_vis: float = 0.46,
    einstein_per_joule: float = EINSTEIN_PER_JOULE,
    chl_valid_range: tuple[float, float] = CHL_SAT_VALID_RANGE,
    latitude_step: float = 0.05,
    coefficients: FrouinCoefficients | None = None,
) -> xr.Dataset:
    """Monthly NPP of ocean and sea ice on a grid (thesis Sec 4.7.1, SPEC §8).

    Parameters
    ----------
    chl_sat : xarray.DataArray
        Satellite surface chlorophyll, mg m-3, dims (time, y, x); NaN where not observed.
    cloud_fraction : xarray.DataArray
        Monthly cloud fraction, 0-1, dims (time, y, x).
    ice_thickness : xarray.DataArray
        Monthly sea-ice thickness, m, dims (time, y, x); 0 or NaN without ice.
    latitude : xarray.DataArray
        Cell-centre latitude, degrees north, dims (y, x).
    ice_source : {"saenz_arrigo", "meiners"}, optional
        Row of Tab 4.6 for ice chlorophyll.
    min_ice_thickness : float, optional
        Minimum ice thickness holding ice algae, m.
    a_star : float, optional
        ā*, m2 g_Chl-1.
    phi_u : float, optional
        φ̄_u, mol C E-1.
    f_vis : float, optional
        F_vis of the cloud correction.
    einstein_per_joule : float, optional
        mol photons J-1.
    chl_valid_range : tuple of float, optional
        Validity range of Eq 4.90 for ``chl_sat``, mg m-3 (clipped and flagged).
    latitude_step : float, optional
        Latitude-table spacing for clear-sky PAR, degrees.
    coefficients : FrouinCoefficients, optional
        Coefficients of Eq 4.88.

    Returns
    -------
    xarray.Dataset
        ``par_clear``, ``cloud_factor``, ``par`` (J m-2 d-1), ``chl_tot`` (mg m-2), ``chl_flag``
        (bool, Chl_sat clipped), ``chl_ice`` (mg m-2), ``npp_ocean``, ``npp_ice`` and ``npp``
        (g_C m-2 d-1; ocean has priority where both exist). Lazy when the inputs are dask-backed.
    """
    time = chl_sat["time"]
    time_chunks = None
    if chl_sat.chunks is not None:
        chunks = dict(zip(chl_sat.dims, chl_sat.chunks, strict=True))
        time_chunks = chunks["time"]
        if latitude.chunks is None:
            latitude = latitude.chunk({d: chunks[d] for d in latitude.dims if d in chunks})
    par_clear, alpha = clear_sky_fields(latitude, time, latitude_step=latitude_step,
                                        coefficients=coefficients, time_chunks=time_chunks)
    factor = antoine_morel_cloud_factor(cloud_fraction, alpha, f_vis=f_vis)
    par = par_clear * factor
    par_e = par * einstein_per_joule
    psi = light_utilisation_index(a_star, phi_u)
    chl_tot = antoine_morel_chl_tot(chl_sat, valid_range=chl_valid_range)
    flag = chl_sat_out_of_range(chl_sat, valid_range=chl_valid_range)
    chl_ice = ice_chlorophyll(ice_thickness, time.dt.month, source=ice_source,
                              min_thickness=min_ice_thickness)
    npp_ocean = morel_npp(par_e, chl_tot, psi)
    npp_ice = morel_npp(par_e, chl_ice, psi)
    npp = npp_ocean.where(npp_ocean.notnull(), npp_ice)
    ds = xr.Dataset(
        {
            "par_clear": par_clear,
            "cloud_factor": factor,
            "par": par,
            "chl_tot": chl_tot,
            "chl_flag": flag,
            "chl_ice": chl_ice,
            "npp_ocean": npp_ocean,
            "npp_ice": npp_ice,
            "npp": npp,
        }
    )
    src = [f"{v.name or k}: {v.attrs.get('provenance', 'unspecified')}"
           for k, v in (("chl_sat", chl_sat), ("cloud_fraction", cloud_fraction),
                        ("ice_thickness", ice_thickness))]
    ds["cloud_factor"].attrs = _attrs(
        "cloud transmission factor of PAR", "1",
        f"Antoine & Morel (1996) Eq A12 / thesis Eq 4.86-4.87, F_vis={f_vis}, ceiling 0.95",
        src[1:2])
    ds["par"].attrs = _attrs(
        "photosynthetically available radiation at the sea surface, monthly mean daily sum",
        "J m-2 d-1", "clear-sky PAR x cloud factor (Eq 4.86)", src[1:2])
    ds["chl_tot"].attrs = _attrs(
        "column-integrated chlorophyll-a (ocean)", "mg m-2",
        f"Antoine & Morel (1996) Eq A10b / thesis Eq 4.90, Chl_sat clipped to {chl_valid_range}",
        src[:1])
    ds["chl_flag"].attrs = {
        "long_name": f"Chl_sat outside {chl_valid_range} mg m-3 (clipped)",
        "provenance": _provenance("flag of Eq 4.90 validity range", src[:1]),
    }
    ds["chl_ice"].attrs = _attrs(
        "effective sea-ice algae chlorophyll", "mg m-2",
        f"Tab 4.6 ({ice_source}) x I_rel(h) (Eq 4.91), h >= {min_ice_thickness} m", src[2:])
    ds["par_clear"].attrs = par_clear.attrs
    for name, label in (("npp_ocean", "ocean"), ("npp_ice", "sea-ice algae"),
                        ("npp", "combined (ocean priority)")):
        ds[name].attrs = _attrs(
            f"net primary production, {label}", "g m-2 d-1",
            f"Morel (1991) Eq 4.85, Psi_l=(12/4.6)*{a_star}*{phi_u}, {einstein_per_joule} mol J-1",
            src, standard_name=_NPP_STANDARD_NAME)
    return ds
