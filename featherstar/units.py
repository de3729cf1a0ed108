"""Physical constants and unit conversions used at the edges (CLI, reports).

Inside the code everything is SI (m, s, kg, N, Pa, J).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the constants are imported without NumPy
    from ._typing import FloatArray

#: Standard gravity used by the thesis [m s-2] (Sec 4.4).
GRAVITY = 9.81
#: Thermochemical calorie [J] (Eq 4.83).
CALORIE = 4.1868
#: Seconds per hour.
HOUR = 3600.0
#: Seconds per day.
DAY = 86400.0


def joule_per_s_to_cal_per_h(power_w: FloatArray | float) -> FloatArray | float:
    """Convert a power in W (J s-1) to cal h-1."""
    return power_w * HOUR / CALORIE


def cot_cal_per_g_km(energy_cal_h: FloatArray | float, mass_g: float,
                     speed_m_s: FloatArray | float) -> FloatArray | float:
    """Cost of transport per distance [cal g-1 km-1] (SPEC §6).

    Parameters
    ----------
    energy_cal_h : float or ndarray
        Energy expenditure [cal h-1].
    mass_g : float
        Body mass in air [g].
    speed_m_s : float or ndarray
        Speed [m s-1].

    Returns
    -------
    float or ndarray
        Cost of transport [cal g-1 km-1], of the broadcast shape.
    """
    km_per_h = speed_m_s * HOUR / 1000.0
    return energy_cal_h / (mass_g * km_per_h)
