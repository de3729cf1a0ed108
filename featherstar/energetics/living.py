"""Costs of living (thesis Sec 4.8, Tab 5.8; SPEC §7).

The regressions behind Fig 5.29 are not published; species presets carry the costs
(P. kerguelensis: metabolic 2.7 cal d-1, reproductive 0.8 cal d-1). This conversion lets a
user with their own respiration regression derive them.
"""

from __future__ import annotations

import numpy as np

from .._typing import ArrayLike, FloatArray

#: Oxycalorific equivalent [cal mg-1 O2] (SPEC §7).
CAL_PER_MG_O2 = 3.3


def oxygen_consumption_to_cal_per_day(rate_mg_o2_per_g_h: ArrayLike,
                                      mass_g: ArrayLike) -> FloatArray:
    """Metabolic cost [cal d-1] from a mass-specific oxygen consumption.

    Parameters
    ----------
    rate_mg_o2_per_g_h : array_like
        Oxygen consumption [mg O2 g-1 h-1].
    mass_g : array_like
        Body mass [g].

    Returns
    -------
    ndarray
        Cost [cal d-1] (3.3 cal per mg O2).
    """
    return np.asarray(rate_mg_o2_per_g_h) * np.asarray(mass_g) * CAL_PER_MG_O2 * 24.0
