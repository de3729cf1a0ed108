"""Swimming performance: thrust, speeds and payload of a swimming model (thesis Sec 4.3.8-4.3.9).

The orchestration (build a model from tracks, analyse, sweep) is the locomotion chain,
:mod:`featherstar.locomotion` (``analyse``, ``build_model``, ``frequency_sweep`` moved there);
this step package never imports the chain above it.
"""

from .swimming import SwimmingModel, SwimmingPerformance, swimming_performance

__all__ = ["SwimmingModel", "SwimmingPerformance", "swimming_performance"]
