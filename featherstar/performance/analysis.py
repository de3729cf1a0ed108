"""Backwards-compatible names: the locomotion analysis moved to the chain module
:mod:`featherstar.locomotion.chain`, which sits above the step packages (issue 10).
New code imports from :mod:`featherstar.locomotion`.
"""

from ..locomotion.chain import (  # noqa: F401
    PINNULE_STUDY_ANGLES,
    SWEEP_FPS,
    AnalysisOptions,
    SweepResult,
    SwimAnalysis,
    analyse,
    build_model,
    frequency_sweep,
    pinnule_angle_study,
)
