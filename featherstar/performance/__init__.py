"""Swimming performance and the locomotion analysis (thesis Sec 4.3.8-4.3.9, 4.6)."""

from .analysis import (
    SWEEP_FPS,
    AnalysisOptions,
    SweepResult,
    SwimAnalysis,
    analyse,
    build_model,
    frequency_sweep,
    pinnule_angle_study,
)
from .swimming import SwimmingModel, SwimmingPerformance, swimming_performance

__all__ = [
    "SWEEP_FPS",
    "AnalysisOptions",
    "SweepResult",
    "SwimAnalysis",
    "SwimmingModel",
    "SwimmingPerformance",
    "analyse",
    "build_model",
    "frequency_sweep",
    "pinnule_angle_study",
    "swimming_performance",
]
