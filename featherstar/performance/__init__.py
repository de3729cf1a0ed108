"""Swimming performance: thrust, speeds and payload of a swimming model (thesis Sec 4.3.8-4.3.9).

The orchestration (build a model from tracks, analyse, sweep) is the locomotion chain,
:mod:`featherstar.locomotion`; its old names here (``analyse``, ``build_model``, ...) still
resolve, lazily, so that this step package never imports the chain above it.
"""

from .swimming import SwimmingModel, SwimmingPerformance, swimming_performance

_MOVED = ("SWEEP_FPS", "AnalysisOptions", "SweepResult", "SwimAnalysis", "analyse",
          "build_model", "frequency_sweep", "pinnule_angle_study")

__all__ = ["SwimmingModel", "SwimmingPerformance", "swimming_performance"]


def __getattr__(name):  # PEP 562: the moved names, without importing the chain eagerly
    if name in _MOVED:
        from ..locomotion import chain

        return getattr(chain, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
