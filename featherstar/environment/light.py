"""Solar position and photosynthetically available radiation at the sea surface.

Thesis Sec 4.7.1 ("Solar Radiation PAR", Eq 4.86-4.89, Tab 4.5) with the fixes of
``SPEC.md`` §8:

* solar position from the NOAA / Spencer (1971) Fourier series (declination, equation of
  time), vectorised over any broadcastable latitude x day-of-year arrays;
* clear-sky PAR (400-700 nm) after Frouin, Lingner, Gautier, Baker & Smith (1989, J. Geophys.
  Res. 94 C7, 9731-9742, Eq 6) with b = 0.379, U_o = 0.35 atm-cm, r = 0.066,
  I0 = 531.2 W m-2 and the Earth-Sun factor (d0/d)^2 from Eq 4.89;
* the instantaneous formula integrated over the daylight hour angles of each day
  (Gauss-Legendre quadrature) and averaged over the days of each month;
* cloud correction after Antoine & Morel (1996, Global Biogeochem. Cycles 10, 43-55,
  Eq A12; Eq 4.86-4.87) with the 0.95 ceiling;
* conversion of energy to quanta, 4.57e-6 mol photons J-1 (McCree 1981).

All functions are pure and work on NumPy arrays (and, where noted, xarray objects).
Angles are radians unless a name or docstring says degrees.
"""

from __future__ import annotations

import calendar
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._typing import ArrayLike, FloatArray, Numeric

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "EINSTEIN_PER_JOULE",
    "FrouinCoefficients",
    "fractional_year",
    "spencer_declination",
    "spencer_equation_of_time",
    "earth_sun_distance_ratio",
    "solar_hour_angle",
    "cos_solar_zenith",
    "solar_zenith_angle",
    "sunset_hour_angle",
    "noon_solar_elevation",
    "frouin_clear_sky_par",
    "daily_clear_sky_par",
    "monthly_clear_sky_par",
    "clear_sky_par_table",
    "antoine_morel_cloud_factor",
    "cloud_factor",
    "par_to_einstein",
]

#: Quanta per energy for PAR (400-700 nm), mol photons J-1 (McCree 1981; SPEC §8).
EINSTEIN_PER_JOULE = 4.57e-6

SECONDS_PER_DAY = 86_400.0


@dataclass(frozen=True)
class FrouinCoefficients:
    """Coefficients of the Frouin et al. (1989) clear-sky PAR model (Tab 4.5, SPEC §8).

    Attributes
    ----------
    i0 : float
        Extraterrestrial irradiance 400-700 nm at the mean Earth-Sun distance, W m-2.
    visibility : float
        Horizontal visibility V, km.
    ozone : float
        Total ozone U_o, atm-cm (0.35 atm-cm = 350 DU; the thesis's "350" is in DU).
    water_vapour : float
        Precipitable water U_v, g cm-2.
    reflectance : float
        Mean sea-surface reflectance r (fraction; the thesis prints 6.6 %).
    a, b : float
        Aerosol / Rayleigh transmittance coefficients (b = 0.379, not 0.0379).
    a_prime, b_prime : float
        Spherical-albedo coefficients of the atmosphere.
    a_v, b_v : float
        Water-vapour absorption coefficients.
    a_o, b_o : float
        Ozone absorption coefficients.
    """

    i0: float = 531.2
    visibility: float = 23.0
    ozone: float = 0.35
    water_vapour: float = 2.0
    reflectance: float = 0.066
    a: float = 0.068
    b: float = 0.379
    a_prime: float = 0.117
    b_prime: float = 0.493
    a_v: float = 0.002
    b_v: float = 0.870
    a_o: float = 0.052
    b_o: float = 0.990


# ---------------------------------------------------------------------------------------------
# Solar position (NOAA "General Solar Position Calculations", after Spencer 1971)
# ---------------------------------------------------------------------------------------------


def fractional_year(day_of_year: ArrayLike, hour: ArrayLike = 12.0,
                    days_in_year: ArrayLike = 365) -> FloatArray:
    """Fractional year γ of the NOAA / Spencer series.

    Parameters
    ----------
    day_of_year : array_like
        Day of the year, 1 = 1 January (may be fractional).
    hour : array_like, optional
        Hour of the day (UTC), h. Default noon.
    days_in_year : array_like, optional
        365, or 366 in leap years.

    Returns
    -------
    numpy.ndarray
        γ in radians.

    References
    ----------
    Spencer, J. W. (1971) Fourier series representation of the position of the sun. Search 2, 172.
    NOAA Global Monitoring Division, "General Solar Position Calculations".
    """
    doy = np.asarray(day_of_year, dtype=float)
    return 2.0 * np.pi / np.asarray(days_in_year, dtype=float) * (
        doy - 1.0 + (np.asarray(hour, dtype=float) - 12.0) / 24.0
    )


def spencer_declination(day_of_year: ArrayLike, hour: ArrayLike = 12.0,
                        days_in_year: ArrayLike = 365) -> FloatArray:
    """Solar declination δ from Spencer's (1971) Fourier series.

    Parameters
    ----------
    day_of_year : array_like
        Day of the year, 1 = 1 January.
    hour : array_like, optional
        Hour of the day (UTC), h.
    days_in_year : array_like, optional
        365 or 366.

    Returns
    -------
    numpy.ndarray
        Declination, rad (negative in the austral summer).

    References
    ----------
    Spencer, J. W. (1971) Search 2, 172; NOAA "General Solar Position Calculations".
    """
    g = fractional_year(day_of_year, hour, days_in_year)
    return (
        0.006918
        - 0.399912 * np.cos(g)
        + 0.070257 * np.sin(g)
        - 0.006758 * np.cos(2 * g)
        + 0.000907 * np.sin(2 * g)
        - 0.002697 * np.cos(3 * g)
        + 0.00148 * np.sin(3 * g)
    )


def spencer_equation_of_time(day_of_year: ArrayLike, hour: ArrayLike = 12.0,
                             days_in_year: ArrayLike = 365) -> FloatArray:
    """Equation of time from Spencer's (1971) Fourier series.

    Parameters
    ----------
    day_of_year, hour, days_in_year : array_like
        As in :func:`spencer_declination` (day of the year; optional hour UTC in h, default
        noon; optional 365 or 366): both series take the same fractional year γ
        (:func:`fractional_year`).

    Returns
    -------
    numpy.ndarray
        Equation of time, minutes (apparent minus mean solar time).

    References
    ----------
    Spencer, J. W. (1971) Search 2, 172; NOAA "General Solar Position Calculations".
    """
    g = fractional_year(day_of_year, hour, days_in_year)
    return 229.18 * (
        0.000075
        + 0.001868 * np.cos(g)
        - 0.032077 * np.sin(g)
        - 0.014615 * np.cos(2 * g)
        - 0.040849 * np.sin(2 * g)
    )


def earth_sun_distance_ratio(day_of_year: ArrayLike) -> FloatArray:
    """Earth-Sun distance relative to its mean, d/d0 (thesis Eq 4.89).

    Parameters
    ----------
    day_of_year : array_like
        Day of the year, 1 = 1 January.

    Returns
    -------
    numpy.ndarray
        d/d0, dimensionless (≈ 0.983 at perihelion in early January).

    Notes
    -----
    d/d0 = 1 − 0.01672·cos(0.9856°·(day − 4)). The irradiance scales with (d0/d)^2 (SPEC §8;
    the thesis's Eq 4.88 prints the inverse).
    """
    doy = np.asarray(day_of_year, dtype=float)
    return 1.0 - 0.01672 * np.cos(np.deg2rad(0.9856 * (doy - 4.0)))


def solar_hour_angle(utc_hour: ArrayLike, longitude: ArrayLike, day_of_year: ArrayLike,
                     days_in_year: ArrayLike = 365) -> FloatArray:
    """Solar hour angle ω (NOAA), zero at local solar noon, positive in the afternoon.

    Parameters
    ----------
    utc_hour : array_like
        Time of day, h UTC.
    longitude : array_like
        Longitude, degrees east.
    day_of_year : array_like
        Day of the year, 1 = 1 January (for the equation of time at ``utc_hour``).
    days_in_year : array_like, optional
        365 or 366.

    Returns
    -------
    numpy.ndarray
        Hour angle, rad, in [−π, π).

    References
    ----------
    NOAA Global Monitoring Division, "General Solar Position Calculations".
    """
    eot = spencer_equation_of_time(day_of_year, utc_hour, days_in_year)
    true_solar_minutes = np.asarray(utc_hour, dtype=float) * 60.0 + eot + 4.0 * np.asarray(
        longitude, dtype=float
    )
    omega = np.deg2rad(true_solar_minutes / 4.0 - 180.0)
    return (omega + np.pi) % (2.0 * np.pi) - np.pi


def cos_solar_zenith(latitude: ArrayLike, declination: ArrayLike,
                     hour_angle: ArrayLike) -> FloatArray:
    """Cosine of the solar zenith angle, cos θ = sin φ sin δ + cos φ cos δ cos ω.

    Parameters
    ----------
    latitude : array_like
        Latitude φ, degrees north.
    declination : array_like
        Solar declination δ, rad.
    hour_angle : array_like
        Hour angle ω, rad.

    Returns
    -------
    numpy.ndarray
        cos θ, dimensionless, in [−1, 1] (negative: sun below the horizon).
    """
    phi = np.deg2rad(np.asarray(latitude, dtype=float))
    return np.sin(phi) * np.sin(declination) + np.cos(phi) * np.cos(declination) * np.cos(
        hour_angle
    )


def solar_zenith_angle(latitude: ArrayLike, longitude: ArrayLike, day_of_year: ArrayLike,
                       utc_hour: ArrayLike, days_in_year: ArrayLike = 365) -> FloatArray:
    """Solar zenith angle θ at a place and time (NOAA / Spencer).

    Parameters
    ----------
    latitude : array_like
        Latitude, degrees north.
    longitude : array_like
        Longitude, degrees east.
    day_of_year : array_like
        Day of the year, 1 = 1 January.
    utc_hour : array_like
        Time of day, h UTC.
    days_in_year : array_like, optional
        365 or 366.

    Returns
    -------
    numpy.ndarray
        Zenith angle, degrees (90° − solar elevation).
    """
    dec = spencer_declination(day_of_year, utc_hour, days_in_year)
    omega = solar_hour_angle(utc_hour, longitude, day_of_year, days_in_year)
    cz = cos_solar_zenith(latitude, dec, omega)
    return np.rad2deg(np.arccos(np.clip(cz, -1.0, 1.0)))


def sunset_hour_angle(latitude: ArrayLike, declination: ArrayLike) -> FloatArray:
    """Half-length of the day as an hour angle, ω0 = arccos(−tan φ tan δ).

    Parameters
    ----------
    latitude : array_like
        Latitude, degrees north.
    declination : array_like
        Solar declination, rad.

    Returns
    -------
    numpy.ndarray
        ω0, rad, in [0, π]: 0 in polar night, π in polar day (no refraction correction).
    """
    phi = np.deg2rad(np.asarray(latitude, dtype=float))
    x = -np.tan(phi) * np.tan(declination)
    return np.arccos(np.clip(x, -1.0, 1.0))


def noon_solar_elevation(latitude: ArrayLike, day_of_year: ArrayLike,
                         days_in_year: ArrayLike = 365) -> FloatArray:
    """Solar elevation at local solar noon, α_noon = 90° − |φ − δ|.

    Parameters
    ----------
    latitude : array_like
        Latitude, degrees north.
    day_of_year : array_like
        Day of the year, 1 = 1 January (the declination is taken at 12 h UTC).
    days_in_year : array_like, optional
        365 or 366.

    Returns
    -------
    numpy.ndarray
        Elevation, degrees (negative when the sun stays below the horizon).
    """
    dec = np.rad2deg(spencer_declination(day_of_year, 12.0, days_in_year))
    return 90.0 - np.abs(np.asarray(latitude, dtype=float) - dec)


# ---------------------------------------------------------------------------------------------
# Clear-sky PAR (Frouin et al. 1989)
# ---------------------------------------------------------------------------------------------


def frouin_clear_sky_par(cos_zenith: ArrayLike, day_of_year: ArrayLike,
                         coefficients: FrouinCoefficients | None = None) -> FloatArray:
    """Instantaneous clear-sky PAR irradiance at the sea surface (Frouin et al. 1989, Eq 4.88).

    Parameters
    ----------
    cos_zenith : array_like
        Cosine of the solar zenith angle, dimensionless; values ≤ 0 (night) give 0.
    day_of_year : array_like
        Day of the year, 1 = 1 January (for the Earth-Sun factor, Eq 4.89).
    coefficients : FrouinCoefficients, optional
        Model coefficients; defaults are Tab 4.5 with the SPEC §8 fixes.

    Returns
    -------
    numpy.ndarray
        PAR irradiance 400-700 nm, W m-2 (≥ 0).

    Notes
    -----
    I = I0 (d0/d)^2 cos θ · exp[−(a + b/V)/cos θ] / [1 − r (a' + b'/V)]
    · exp[−a_v (U_v/cos θ)^b_v] · exp[−a_o (U_o/cos θ)^b_o].

    References
    ----------
    Frouin, R., Lingner, D. W., Gautier, C., Baker, K. S. & Smith, R. C. (1989) A simple
    analytical formula to compute clear sky total and photosynthetically available solar
    irradiance at the ocean surface. J. Geophys. Res. 94(C7), 9731-9742, Eq 6.
    """
    k = coefficients or FrouinCoefficients()
    cz = np.asarray(cos_zenith, dtype=float)
    day = cz > 0.0
    mu = np.where(day, cz, 1.0)  # safe denominator; masked below
    d_ratio = earth_sun_distance_ratio(day_of_year)
    with np.errstate(over="ignore"):  # a sun at the horizon: the path terms go to 0
        transmission = np.exp(-(k.a + k.b / k.visibility) / mu) / (
            1.0 - k.reflectance * (k.a_prime + k.b_prime / k.visibility)
        )
        vapour = np.exp(-k.a_v * (k.water_vapour / mu) ** k.b_v)
        ozone = np.exp(-k.a_o * (k.ozone / mu) ** k.b_o)
    irradiance = k.i0 / d_ratio**2 * mu * transmission * vapour * ozone
    return np.where(day, irradiance, 0.0)


def daily_clear_sky_par(
    latitude: ArrayLike,
    day_of_year: ArrayLike,
    days_in_year: ArrayLike = 365,
    *,
    n_nodes: int = 48,
    coefficients: FrouinCoefficients | None = None,
) -> FloatArray:
    """Daily-integrated clear-sky PAR, Frouin et al. (1989) over the daylight hour angles.

    Parameters
    ----------
    latitude : array_like
        Latitude, degrees north; broadcast against ``day_of_year``.
    day_of_year : array_like
        Day of the year, 1 = 1 January (declination taken at 12 h UTC of the day).
    days_in_year : array_like, optional
        365 or 366.
    n_nodes : int, optional
        Gauss-Legendre nodes over [−ω0, ω0]. 48 gives < 1e-6 relative error.
    coefficients : FrouinCoefficients, optional
        Coefficients of Eq 4.88.

    Returns
    -------
    numpy.ndarray
        Daily clear-sky PAR, J m-2 d-1, shape ``broadcast(latitude, day_of_year)``;
        0 in polar night.

    Notes
    -----
    E = (86 400 s / 2π) ∫_{−ω0}^{ω0} I(θ(ω)) dω with ω0 the sunset hour angle (SPEC §8:
    the thesis multiplied the 21st-of-month value by the period, which overestimates).
    """
    lat, doy = np.broadcast_arrays(
        np.asarray(latitude, dtype=float), np.asarray(day_of_year, dtype=float)
    )
    dec = spencer_declination(doy, 12.0, days_in_year)
    omega0 = sunset_hour_angle(lat, dec)
    nodes, weights = np.polynomial.legendre.leggauss(n_nodes)
    omega = omega0[..., None] * nodes  # (..., n)
    cz = cos_solar_zenith(lat[..., None], dec[..., None], omega)
    irr = frouin_clear_sky_par(cz, doy[..., None], coefficients)
    integral = omega0 * np.tensordot(irr, weights, axes=([-1], [0]))
    return SECONDS_PER_DAY / (2.0 * np.pi) * integral


def _month_days(year: int, month: int) -> tuple[FloatArray, int]:
    """Day-of-year numbers of one month and the length of its year."""
    first = sum(calendar.monthrange(year, m)[1] for m in range(1, month)) + 1
    n = calendar.monthrange(year, month)[1]
    return np.arange(first, first + n, dtype=float), 366 if calendar.isleap(year) else 365


def monthly_clear_sky_par(
    latitude: ArrayLike,
    year: int,
    month: int,
    *,
    n_nodes: int = 48,
    coefficients: FrouinCoefficients | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Mean daily clear-sky PAR of one month and the PAR-weighted noon solar elevation.

    Parameters
    ----------
    latitude : array_like
        Latitude, degrees north (any shape).
    year : int
        Calendar year (for the month's length and leap years).
    month : int
        Month, 1-12.
    n_nodes : int, optional
        Quadrature nodes per day (see :func:`daily_clear_sky_par`).
    coefficients : FrouinCoefficients, optional
        Coefficients of Eq 4.88.

    Returns
    -------
    par : numpy.ndarray
        Mean of the daily clear-sky PAR over the days of the month, J m-2 d-1.
    noon_elevation : numpy.ndarray
        Noon solar elevation averaged over the month with the daily PAR as weight, degrees
        (plain mean where the month is dark). With it, the cloud correction of the monthly
        mean equals the mean of the daily corrections wherever the 0.95 ceiling is not hit.
    """
    days, ndays = _month_days(int(year), int(month))
    lat = np.asarray(latitude, dtype=float)
    daily = daily_clear_sky_par(
        lat[..., None], days, ndays, n_nodes=n_nodes, coefficients=coefficients
    )
    alpha = noon_solar_elevation(lat[..., None], days, ndays)
    total = daily.sum(axis=-1)
    weighted = np.where(
        total > 0, (daily * alpha).sum(axis=-1) / np.where(total > 0, total, 1.0),
        alpha.mean(axis=-1),
    )
    return total / days.size, weighted


def clear_sky_par_table(
    years: ArrayLike,
    months: ArrayLike,
    *,
    latitude_step: float = 0.05,
    latitude_range: tuple[float, float] = (-90.0, 90.0),
    n_nodes: int = 48,
    coefficients: FrouinCoefficients | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Monthly clear-sky PAR and effective noon elevation on a latitude table.

    Clear-sky PAR depends on latitude and date only, so a grid's monthly fields are
    interpolated from this table (see :func:`featherstar.environment.production.clear_sky_fields`).

    Parameters
    ----------
    years, months : array_like of int
        Calendar year and month (1-12) of each time step (same length).
    latitude_step : float, optional
        Table spacing, degrees.
    latitude_range : tuple of float, optional
        (min, max) latitude of the table, degrees north.
    n_nodes : int, optional
        Quadrature nodes per day.
    coefficients : FrouinCoefficients, optional
        Coefficients of Eq 4.88.

    Returns
    -------
    latitudes : numpy.ndarray
        Table latitudes, degrees north, shape (L,).
    par : numpy.ndarray
        Mean daily clear-sky PAR, J m-2 d-1, shape (T, L).
    noon_elevation : numpy.ndarray
        PAR-weighted noon elevation, degrees, shape (T, L).

    Notes
    -----
    Each distinct (month, leap year) pair is computed once (at most 24).
    """
    lo, hi = latitude_range
    n = int(round((hi - lo) / latitude_step)) + 1
    lats = np.linspace(lo, hi, n)
    years = np.atleast_1d(np.asarray(years, dtype=int))
    months = np.atleast_1d(np.asarray(months, dtype=int))
    par = np.empty((years.size, lats.size))
    alpha = np.empty_like(par)
    cache: dict[tuple[int, bool], tuple[FloatArray, FloatArray]] = {}
    for i, (y, m) in enumerate(zip(years, months, strict=True)):
        key = (int(m), calendar.isleap(int(y)))
        if key not in cache:
            cache[key] = monthly_clear_sky_par(
                lats, int(y), int(m), n_nodes=n_nodes, coefficients=coefficients
            )
        par[i], alpha[i] = cache[key]
    return lats, par, alpha


# ---------------------------------------------------------------------------------------------
# Clouds and units
# ---------------------------------------------------------------------------------------------


def antoine_morel_cloud_factor(cloud_fraction: Numeric, noon_elevation: Numeric, *,
                               f_vis: float = 0.46,
                               ceiling: float = 0.95) -> FloatArray | xr.DataArray:
    """Cloud transmission factor of PAR (Antoine & Morel 1996, Eq A12; thesis Eq 4.86-4.87).

    Parameters
    ----------
    cloud_fraction : float, ndarray or DataArray
        Cloud fraction c, dimensionless 0-1.
    noon_elevation : float, ndarray or DataArray
        Solar elevation at noon α_noon, degrees.
    f_vis : float, optional
        Fraction of visible light in the total, F_vis (Pinker & Laszlo 1992).
    ceiling : float, optional
        Upper bound of the factor (a clear sky still loses 5 %).

    Returns
    -------
    numpy.ndarray or xarray.DataArray
        f = min(1 − 0.75·Δ/(1 − 0.25·F_vis), 0.95) with Δ = 0.632·c − 0.0019·α_noon,
        dimensionless, clipped below at 0.

    References
    ----------
    Antoine, D. & Morel, A. (1996) Oceanic primary production 1. Global Biogeochem. Cycles
    10(1), 43-55, Appendix Eq A12. Dobson, F. W. & Smith, S. D. (1988) for Δ.
    """
    delta = 0.632 * cloud_fraction - 0.0019 * noon_elevation
    factor = 1.0 - 0.75 * delta / (1.0 - 0.25 * f_vis)
    return np.clip(factor, 0.0, ceiling)


#: Short alias of :func:`antoine_morel_cloud_factor`.
cloud_factor = antoine_morel_cloud_factor


def par_to_einstein(par: Numeric, einstein_per_joule: float = EINSTEIN_PER_JOULE) -> Numeric:
    """Convert PAR from energy to quanta.

    Parameters
    ----------
    par : float, ndarray or DataArray
        PAR, J m-2 (or J m-2 d-1).
    einstein_per_joule : float, optional
        mol photons J-1 for 400-700 nm (4.57e-6, McCree 1981).

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        PAR, E m-2 (mol photons m-2), per the same time unit.
    """
    return par * einstein_per_joule
