"""Seawater as an NaCl solution: the thesis's own method (Sec 4.3.1, Tab B.1-B.4).

Density from the P-V-T-x relation of Rowe & Chou (1970) as given by Kuder (2011), viscosity
from Laliberte's NaCl model and the IAPWS-85 pure-water formula mixed in log space
(Kuder 2011). ``../shared/SPEC.md`` §1 fixes three misprints of the thesis; each function
says which one it applies.

Every function takes the temperature in degrees Celsius, the pressure in MPa and the NaCl
mass fraction in kg/kg, broadcasts array_like inputs with NumPy and performs no input
checks (:func:`featherstar.seawater.seawater_properties` validates at the boundary).

References
----------
Kuder, J. (2011). Technical report on methods for determining fluid properties (density,
viscosity) of saline water. Leibniz Institute for Applied Geophysics (LIAG), Hannover.
https://www.liag-hannover.de/fileadmin/produkte/20110503152409.pdf

Rowe, A. M. & Chou, J. C. S. (1970). Pressure-volume-temperature-concentration relation of
aqueous NaCl solutions. Journal of Chemical and Engineering Data 15(1), 61-66.

Laliberte, M. (2007). Model for calculating the viscosity of aqueous solutions. Journal of
Chemical and Engineering Data 52(2), 321-335.

IAPWS (2008). Release on the IAPWS Formulation 1985 for the Viscosity of Ordinary Water
Substance (revised); Sengers, J. V. & Kamgar-Parsi, B. (1984), Journal of Physical and
Chemical Reference Data 13(1), 185-205.
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError

#: Offset between degrees Celsius and kelvin [K].
KELVIN = 273.15
#: Standard gravity used to convert MPa to kp cm-2 (Eq 4.37) [m s-2].
STANDARD_GRAVITY = 9.80665

# IAPWS-85 reduction constants (Eq 4.41-4.42).
IAPWS_T_STAR = 647.226  # K
IAPWS_RHO_STAR = 317.763  # kg m-3
IAPWS_MU_STAR = 55.071e-6  # Pa s

#: Tab B.3: exponents I (of rho/rho* - 1), J (of T*/T - 1) and coefficients n.
_IAPWS_I = np.array([0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 3, 3, 3, 3, 4, 4, 5, 6])
_IAPWS_J = np.array([0, 1, 4, 5, 0, 1, 2, 3, 0, 1, 2, 0, 1, 2, 3, 0, 3, 1, 3])
_IAPWS_N = np.array([
    0.5132047, 0.3205656, -0.7782567, 0.1885447, 0.2151778, 0.7317883, 1.241044,
    1.476783, -0.2818107, -1.070786, -1.263184, 0.1778064, 0.460504, 0.2340379,
    -0.4924179, -0.0417661, 0.1600435, -0.01578386, -0.003629481,
])
#: Tab B.4: coefficients n0_i of the dilute-gas term, i = 0..3.
_IAPWS_N0 = np.array([1.0, 0.978197, 0.579829, -0.202354])

#: Tab B.2: Laliberte's NaCl coefficients v1..v6.
_LALIBERTE_NACL = (16.222, 1.3229, 1.4849, 0.0074691, 30.78, 2.0583)


def _rowe_chou_terms(temperature_k: FloatArray) -> tuple[FloatArray, ...]:
    """Tab B.1 expressions A-H of the absolute temperature [K] (C with SPEC's fixed exponent)."""
    t = temperature_k
    t2 = t * t
    a = 5.916365 - 0.01035794 * t + 0.9270048e-5 * t2 - 1127.522 / t + 100674.1 / t2
    b = (0.5204914e-2 - 0.10482101e-4 * t + 0.8328532e-8 * t2 - 1.1702939 / t
         + 102.2783 / t2)
    c = 0.118547e-7 - 0.6599143e-10 * t
    d = -2.5166 + 0.0111766 * t - 0.170552e-4 * t2
    e = 2.84851 - 0.0154305 * t + 0.223982e-4 * t2
    f = -0.0014814 + 0.82969e-5 * t - 0.12469e-7 * t2
    g = 0.0027141 - 0.15391e-4 * t + 0.22655e-7 * t2
    h = 0.62158e-6 - 0.40075e-8 * t + 0.65972e-11 * t2
    return a, b, c, d, e, f, g, h


def mpa_to_kp_per_cm2(pressure: ArrayLike) -> FloatArray:
    """Convert a pressure from MPa to kp cm-2 (Eq 4.37).

    Parameters
    ----------
    pressure : array_like
        Pressure [MPa], used exactly as given (SPEC §1: no atmospheric offset).

    Returns
    -------
    ndarray or float
        Pressure [kp cm-2] = p * 100 / 9.80665.
    """
    return np.asarray(pressure, dtype=float) * 100.0 / STANDARD_GRAVITY


def kuder2011_specific_volume(temperature: ArrayLike, pressure: ArrayLike,
                              salinity: ArrayLike) -> FloatArray:
    """Specific volume of an NaCl solution (thesis Eq 4.36-4.37, Tab B.1).

    V = A - pB - p^2 C + xD + x^2 E - xpF - x^2 pG - x p^2 H / 2 (Rowe & Chou 1970, as
    given by Kuder 2011, Eq 8 p. 5). Following SPEC §1 the thesis's printed ``- x D`` is
    ``+ x D`` and C is ``0.118547e-7 - 0.6599143e-10 T`` (the exponent of Tab B.1 is garbled).

    Parameters
    ----------
    temperature : array_like
        In-situ temperature [degC]; converted to kelvin (T + 273.15) for Tab B.1.
    pressure : array_like
        Pressure [MPa], converted to kp cm-2 by Eq 4.37 without atmospheric offset.
    salinity : array_like
        NaCl mass fraction x [kg kg-1] (e.g. 0.0344).

    Returns
    -------
    ndarray or float
        Specific volume [cm3 g-1].

    References
    ----------
    Rowe & Chou (1970), J. Chem. Eng. Data 15, 61-66; Kuder (2011), LIAG report, Eq 8.
    """
    t_k = np.asarray(temperature, dtype=float) + KELVIN
    p = mpa_to_kp_per_cm2(pressure)
    x = np.asarray(salinity, dtype=float)
    a, b, c, d, e, f, g, h = _rowe_chou_terms(t_k)
    return (a - p * b - p * p * c + x * d + x * x * e - x * p * f - x * x * p * g
            - 0.5 * x * p * p * h)


def kuder2011_density(temperature: ArrayLike, pressure: ArrayLike,
                      salinity: ArrayLike) -> FloatArray:
    """Density of an NaCl solution (thesis Eq 4.38 applied to Eq 4.36).

    Parameters
    ----------
    temperature : array_like
        In-situ temperature [degC].
    pressure : array_like
        Pressure [MPa] (as given, no atmospheric offset; SPEC §1).
    salinity : array_like
        NaCl mass fraction [kg kg-1].

    Returns
    -------
    ndarray or float
        Density [kg m-3] = 1000 / V with V [cm3 g-1] from
        :func:`kuder2011_specific_volume`.

    References
    ----------
    Rowe & Chou (1970); Kuder (2011), LIAG report, Eq 8.
    """
    return 1000.0 / kuder2011_specific_volume(temperature, pressure, salinity)


def laliberte_nacl_viscosity(temperature: ArrayLike, salinity: ArrayLike) -> FloatArray:
    """Viscosity of the NaCl solute in Laliberte's mixture model (thesis Eq 4.40, Tab B.2).

    mu_NaCl = exp((v1 w^v2 + v3) / (v4 t + 1)) / (v5 w^v6 + 1) with w = 1 - w_H2O the
    solute mass fraction (Eq 4.39). Eq 4.40 yields mPa s; this function returns Pa s.

    Parameters
    ----------
    temperature : array_like
        Temperature [degC].
    salinity : array_like
        NaCl mass fraction w_NaCl = 1 - w_H2O [kg kg-1].

    Returns
    -------
    ndarray or float
        Solute viscosity [Pa s].

    References
    ----------
    Laliberte (2007), J. Chem. Eng. Data 52, 321-335; Kuder (2011), LIAG report, Eq 16.
    """
    v1, v2, v3, v4, v5, v6 = _LALIBERTE_NACL
    t = np.asarray(temperature, dtype=float)
    w = np.asarray(salinity, dtype=float)
    mu_mpa_s = np.exp((v1 * w**v2 + v3) / (v4 * t + 1.0)) / (v5 * w**v6 + 1.0)
    return mu_mpa_s * 1e-3


def iapws85_water_viscosity(temperature: ArrayLike, density: ArrayLike) -> FloatArray:
    """Viscosity of pure water, IAPWS 1985 formulation (thesis Eq 4.41-4.42, Tab B.3-B.4).

    mu = mu* sqrt(T/T*) / sum_i n0_i (T*/T)^i * exp(rho/rho* * Gamma), with
    Gamma = sum_i n_i (rho/rho* - 1)^I_i (T*/T - 1)^J_i, T* = 647.226 K,
    rho* = 317.763 kg m-3, mu* = 55.071e-6 Pa s. The critical enhancement is taken as 1.
    (The thesis cites IAPWS-IF97; the formula and constants are those of IAPWS-85.)

    Parameters
    ----------
    temperature : array_like
        Temperature [degC]; converted to kelvin (T + 273.15).
    density : array_like
        Density fed into the formula [kg m-3] (pure water for the standard formula;
        :func:`kuder2011_viscosity` feeds the seawater density, SPEC §1).

    Returns
    -------
    ndarray or float
        Dynamic viscosity of water at this temperature and density [Pa s], without the
        critical enhancement.

    References
    ----------
    IAPWS (2008), Revised release on the IAPS formulation 1985 for the viscosity of ordinary
    water substance; Kuder (2011), LIAG report, Eq 13.
    """
    tau = IAPWS_T_STAR / (np.asarray(temperature, dtype=float) + KELVIN)
    delta = np.asarray(density, dtype=float) / IAPWS_RHO_STAR
    # Powers computed once; the sums run over the 19 (and 4) coefficients, not elements.
    d_pow = [(delta - 1.0) ** k for k in range(_IAPWS_I.max() + 1)]
    t_pow = [(tau - 1.0) ** k for k in range(_IAPWS_J.max() + 1)]
    gamma = sum(n * d_pow[i] * t_pow[j] for n, i, j in zip(_IAPWS_N, _IAPWS_I, _IAPWS_J,
                                                              strict=True))
    dilute = sum(n0 * tau**k for k, n0 in enumerate(_IAPWS_N0))
    return IAPWS_MU_STAR / (np.sqrt(tau) * dilute) * np.exp(delta * gamma)


def kuder2011_viscosity(temperature: ArrayLike, pressure: ArrayLike, salinity: ArrayLike, *,
                        water_density: str = "seawater") -> FloatArray:
    """Dynamic viscosity of seawater as an NaCl solution (thesis Eq 4.43).

    ln mu = w_H2O ln mu_H2O + w_NaCl ln mu_NaCl, with mu_H2O from
    :func:`iapws85_water_viscosity` and mu_NaCl from :func:`laliberte_nacl_viscosity`.

    The density fed into the pure-water formula is, by default, the **seawater** density of
    :func:`kuder2011_density` (``water_density="seawater"``): that is what the thesis
    evidently did, and only this reproduces Tab 5.6 to every printed digit (SPEC §1). The
    physically cleaner reading, the pure-water density (x = 0) at the same temperature and
    pressure, is ``water_density="pure"``; it gives a viscosity about 6 % higher at -1.84 degC.

    Parameters
    ----------
    temperature : array_like
        In-situ temperature [degC].
    pressure : array_like
        Pressure [MPa] (enters only through the density).
    salinity : array_like
        NaCl mass fraction [kg kg-1].
    water_density : {"seawater", "pure"}, optional
        Which density goes into the IAPWS-85 formula (see above).

    Returns
    -------
    ndarray or float
        Dynamic viscosity of the NaCl solution [Pa s], the mass-fraction weighted
        log-mean of the water and solute viscosities.

    References
    ----------
    Kuder (2011), LIAG report, Eq 16 (the log mixing rule); Laliberte (2007) for the solute
    term; IAPWS-85 for the water term.
    """
    if water_density == "seawater":
        rho = kuder2011_density(temperature, pressure, salinity)
    elif water_density == "pure":
        rho = kuder2011_density(temperature, pressure, 0.0)
    else:
        raise InputError(f"unknown value {water_density!r}", variable="water_density",
                         fix="use 'seawater' or 'pure'")
    w_nacl = np.asarray(salinity, dtype=float)
    log_mu = ((1.0 - w_nacl) * np.log(iapws85_water_viscosity(temperature, rho))
              + w_nacl * np.log(laliberte_nacl_viscosity(temperature, w_nacl)))
    return np.exp(log_mu)
