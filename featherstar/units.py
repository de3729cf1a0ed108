"""Physical constants and unit conversions used at the edges (CLI, reports).

Inside the code everything is SI (m, s, kg, N, Pa, J).
"""

#: Standard gravity used by the thesis [m s-2] (Sec 4.4).
GRAVITY = 9.81
#: Thermochemical calorie [J] (Eq 4.83).
CALORIE = 4.1868
#: Seconds per hour.
HOUR = 3600.0
#: Seconds per day.
DAY = 86400.0


def joule_per_s_to_cal_per_h(power_w):
    """Convert a power in W (J s-1) to cal h-1."""
    return power_w * HOUR / CALORIE


def cot_cal_per_g_km(energy_cal_h, mass_g, speed_m_s):
    """Cost of transport per distance [cal g-1 km-1] (SPEC §6).

    Parameters
    ----------
    energy_cal_h : array_like
        Energy expenditure [cal h-1].
    mass_g : float
        Body mass in air [g].
    speed_m_s : array_like
        Speed [m s-1].
    """
    km_per_h = speed_m_s * HOUR / 1000.0
    return energy_cal_h / (mass_g * km_per_h)
