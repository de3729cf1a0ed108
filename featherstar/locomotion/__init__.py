"""The locomotion chain (thesis ch. 4.1-4.6): from tracked points to speed, payload, energy,
COT and the MRV, and the fit of the reference stroke.

The public face: :class:`LocomotionChain`, :class:`AnalysisOptions`, :func:`build_model`,
:func:`analyse`, :func:`frequency_sweep`, :func:`pinnule_angle_study`; the sweep-table MRV
(:func:`read_sweep_table`, :func:`mrv_from_sweep_table`) and the per-cycle analysis
(:func:`cycle_performance`).
"""

from .chain import (
    STEPS,
    SWEEP_FPS,
    AnalysisOptions,
    LocomotionChain,
    LocomotionModel,
    SweepResult,
    SwimAnalysis,
    analyse,
    build_model,
    frequency_sweep,
    pinnule_angle_study,
)
from .cycles import cycle_performance
from .sweep_table import SWEEP_COLUMNS, TableSweep, mrv_from_sweep_table, read_sweep_table

__all__ = [
    "STEPS",
    "SWEEP_COLUMNS",
    "SWEEP_FPS",
    "AnalysisOptions",
    "LocomotionChain",
    "LocomotionModel",
    "SweepResult",
    "SwimAnalysis",
    "TableSweep",
    "analyse",
    "build_model",
    "cycle_performance",
    "frequency_sweep",
    "mrv_from_sweep_table",
    "pinnule_angle_study",
    "read_sweep_table",
]
