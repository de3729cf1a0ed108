"""Seawater by oceanographic standards: TEOS-10 density and Sharqawy et al. (2010) viscosity.

This is the ``method="teos10"`` alternative to the thesis's NaCl-solution model (SPEC §1).
Inputs use the same units as the rest of the package, so they must be mapped to what the
Gibbs SeaWater toolbox (``gsw``) expects:

* **Salinity.** The thesis's "NaCl mass fraction" of 0.0344 is a practical salinity of 34.4
  divided by 1000, so SP = 1000 x. Absolute Salinity is taken as the Reference Salinity
  SA = SR = SP * 35.16504 / 35 g kg-1 (``gsw.SR_from_SP``): the absolute salinity anomaly,
  which needs a location, is neglected (a few hundredths of a g kg-1 at most, worth less
  than 0.003 % in density).
* **Pressure.** gsw wants *sea* pressure in dbar (absolute pressure minus 10.1325 dbar).
  The thesis's pressure is treated as a sea (gauge) pressure: 2.70 MPa at about 270 m depth
  is the hydrostatic load of the water column, so p_sea [dbar] = 100 * p [MPa] with no
  offset. (The Canadian 0.1 MPa thereby sits at 10 dbar; the effect on density is 0.004 %.)
* **Temperature** is the in-situ temperature (ITS-90) throughout.

References
----------
IOC, SCOR & IAPSO (2010). The international thermodynamic equation of seawater - 2010:
calculation and use of thermodynamic properties. Intergovernmental Oceanographic Commission,
Manuals and Guides No. 56, UNESCO.

McDougall, T. J. & Barker, P. M. (2011). Getting started with TEOS-10 and the Gibbs Seawater
(GSW) Oceanographic Toolbox. SCOR/IAPSO WG127.

Sharqawy, M. H., Lienhard V, J. H. & Zubair, S. M. (2010). Thermophysical properties of
seawater: a review of existing correlations and data. Desalination and Water Treatment
16(1-3), 354-380.
"""

from __future__ import annotations

import gsw
import numpy as np

from .._typing import ArrayLike, FloatArray

#: dbar per MPa.
DBAR_PER_MPA = 100.0


def absolute_salinity(salinity: ArrayLike) -> FloatArray:
    """Absolute Salinity used for TEOS-10 from the package's salinity mass fraction.

    Parameters
    ----------
    salinity : array_like
        Salinity as a mass fraction x [kg kg-1]; practical salinity SP = 1000 x.

    Returns
    -------
    ndarray or float
        Absolute (= Reference) Salinity SA [g kg-1], ``gsw.SR_from_SP(1000 x)``.
    """
    return gsw.SR_from_SP(1000.0 * np.asarray(salinity, dtype=float))


def sea_pressure_dbar(pressure: ArrayLike) -> FloatArray:
    """Sea pressure for gsw from a gauge pressure in MPa.

    Parameters
    ----------
    pressure : array_like
        Sea (gauge) pressure [MPa], i.e. the pressure of the water column above.

    Returns
    -------
    ndarray or float
        Sea pressure [dbar] = 100 * p.
    """
    return DBAR_PER_MPA * np.asarray(pressure, dtype=float)


def teos10_density(temperature: ArrayLike, pressure: ArrayLike,
                   salinity: ArrayLike) -> FloatArray:
    """In-situ density of seawater from TEOS-10 (``gsw.rho_t_exact``).

    Not a thesis equation: the oceanographic alternative to Eq 4.36-4.38 (SPEC §1). For the
    Antarctic condition of Tab 5.6 it is about 0.2 % denser than :func:`kuder2011_density`.

    Parameters
    ----------
    temperature : array_like
        In-situ temperature [degC].
    pressure : array_like
        Sea (gauge) pressure [MPa]; passed to gsw as 100 * p dbar (module docstring).
    salinity : array_like
        Salinity mass fraction x [kg kg-1]; SA = SR(SP = 1000 x) (module docstring).

    Returns
    -------
    ndarray or float
        Density [kg m-3].

    References
    ----------
    IOC, SCOR & IAPSO (2010), TEOS-10 manual; McDougall & Barker (2011).
    """
    return gsw.rho_t_exact(absolute_salinity(salinity), temperature,
                           sea_pressure_dbar(pressure))


def sharqawy2010_water_viscosity(temperature: ArrayLike) -> FloatArray:
    """Viscosity of pure water in the correlation of Sharqawy et al. (2010).

    mu_w = 4.2844e-5 + 1 / (0.157 (t + 64.993)^2 - 91.296), at atmospheric pressure.

    Parameters
    ----------
    temperature : array_like
        Temperature t [degC] (fitted for 0-180 degC).

    Returns
    -------
    ndarray or float
        Dynamic viscosity of pure water at atmospheric pressure [Pa s].

    References
    ----------
    Sharqawy, Lienhard & Zubair (2010), Desalination and Water Treatment 16, 354-380: their
    correlation for pure water, 0-180 degC.
    """
    t = np.asarray(temperature, dtype=float)
    return 4.2844e-5 + 1.0 / (0.157 * (t + 64.993) ** 2 - 91.296)


def sharqawy2010_viscosity(temperature: ArrayLike, salinity: ArrayLike) -> FloatArray:
    """Dynamic viscosity of seawater after Sharqawy et al. (2010).

    mu_sw = mu_w (1 + A S + B S^2), A = 1.541 + 1.998e-2 t - 9.52e-5 t^2,
    B = 7.974 - 7.561e-2 t + 4.724e-4 t^2, with mu_w from
    :func:`sharqawy2010_water_viscosity`. Not a thesis equation: the viscosity of
    ``method="teos10"`` (SPEC §1). The correlation has no pressure term (atmospheric
    pressure) and was fitted for 0-180 degC and 0-0.15 kg kg-1; below 0 degC it is
    extrapolated (by at most 2 K within this package's range).

    Parameters
    ----------
    temperature : array_like
        Temperature t [degC].
    salinity : array_like
        Salinity S [kg kg-1] (reference salinity as a mass fraction).

    Returns
    -------
    ndarray or float
        Dynamic viscosity of seawater at atmospheric pressure [Pa s].

    References
    ----------
    Sharqawy, Lienhard & Zubair (2010), Desalination and Water Treatment 16, 354-380: their
    seawater correlation (0-180 degC, 0-0.15 kg kg-1) on top of the pure-water one.
    """
    t = np.asarray(temperature, dtype=float)
    s = np.asarray(salinity, dtype=float)
    a = 1.541 + 1.998e-2 * t - 9.52e-5 * t * t
    b = 7.974 - 7.561e-2 * t + 4.724e-4 * t * t
    return sharqawy2010_water_viscosity(t) * (1.0 + a * s + b * s * s)
