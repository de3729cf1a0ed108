"""The locomotion chain (thesis ch. 4.1-4.6) and the fit of the reference stroke.

The chain goes from tracked points to speed, payload, energy, COT and the MRV.

The public face: :class:`LocomotionChain`, :class:`AnalysisOptions`, :func:`build_model`,
:func:`analyse`, :func:`frequency_sweep`, :func:`pinnule_angle_study`; the sweep-table MRV
(:func:`read_sweep_table`, :func:`mrv_from_sweep_table`), the per-cycle analysis
(:func:`cycle_performance`), the shipped strokes (:func:`load_stroke`), the stroke ensemble
(:func:`ensemble_swim`, :func:`ensemble_mrv`) and the species feed
(:func:`swim_performance_from_mrv`, :func:`write_performance`).
"""

from __future__ import annotations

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
from .ensemble import ensemble_mrv, ensemble_swim
from .species_performance import swim_performance_from_mrv, write_performance
from .strokes import (
    STROKES,
    StrokeEnsemble,
    load_stroke,
    load_stroke_ensemble,
    stroke_label,
)
from .sweep_table import SWEEP_COLUMNS, TableSweep, mrv_from_sweep_table, read_sweep_table

__all__ = [
    "STEPS",
    "STROKES",
    "SWEEP_COLUMNS",
    "SWEEP_FPS",
    "AnalysisOptions",
    "LocomotionChain",
    "LocomotionModel",
    "SweepResult",
    "SwimAnalysis",
    "StrokeEnsemble",
    "TableSweep",
    "analyse",
    "build_model",
    "cycle_performance",
    "ensemble_mrv",
    "ensemble_swim",
    "frequency_sweep",
    "load_stroke",
    "load_stroke_ensemble",
    "mrv_from_sweep_table",
    "pinnule_angle_study",
    "read_sweep_table",
    "stroke_label",
    "swim_performance_from_mrv",
    "write_performance",
]
