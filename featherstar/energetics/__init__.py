"""Energetics: joint power, energy per hour, cost of transport, MRV, costs of living.

Thesis Sec 4.5-4.6, 4.8; SPEC §5-§7.
"""

from __future__ import annotations

from .living import oxygen_consumption_to_cal_per_day
from .mrv import MRVResult, maximum_range_velocity
from .power import energy_per_hour, joint_power, work_balance

__all__ = [
    "MRVResult",
    "energy_per_hour",
    "joint_power",
    "maximum_range_velocity",
    "oxygen_consumption_to_cal_per_day",
    "work_balance",
]
