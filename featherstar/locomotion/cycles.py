"""Locomotion analysis of every tracked cycle and of their average (thesis Sec 4.2.2).

As Fig 5.11: the averaged model, filled, against the single cycles, open.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..kinematics import TrackedArm, fit_arm_splines
from ..morphology import Species
from .chain import AnalysisOptions, SwimAnalysis, analyse, build_model

if TYPE_CHECKING:
    from ..tracking.cycles import Cycle, CycleAverage


def _scalar_outputs(analysis: SwimAnalysis) -> dict:
    d = analysis.as_dict()
    return {k: float(v) for k, v in d.items() if isinstance(v, int | float)}


def cycle_performance(average: CycleAverage, cycles: Sequence[Cycle],
                      species: Species | str | None = None,
                      options: AnalysisOptions | None = None) -> dict:
    """Run the locomotion chain on the averaged model and on each cycle (Fig 5.11).

    Each cycle is first scaled to the average's arm length (Eq 4.30), as the averaging does,
    so the cycles differ from the average only in their motion.

    Parameters
    ----------
    average : featherstar.tracking.cycles.CycleAverage
        The averaged model (``to_tracked_arm()``, ``arm_length`` [m]).
    cycles : sequence of featherstar.tracking.cycles.Cycle
        The cycles that went into it (``xy`` [m], ``fps``, ``arm``, ``n_frames``).
    species : Species or str, optional
    options : AnalysisOptions, optional

    Returns
    -------
    dict
        ``average`` (scalar outputs of the averaged model), ``cycles`` (mean and s.d. of each
        output over the cycles) and ``per_cycle`` (the outputs of every cycle).
    """
    def run(arm: TrackedArm) -> dict:
        return _scalar_outputs(analyse(build_model(arm, species, options)))

    mean = run(average.to_tracked_arm())
    per = []
    for c in cycles:
        k = average.arm_length / float(np.mean(fit_arm_splines(c.xy).length))
        per.append(run(TrackedArm(arm=c.arm, frames=np.arange(c.n_frames), xy=c.xy * k,
                                  fps=c.fps)))
    keys = [k for k in mean if all(k in p for p in per)]
    stats = {k: {"mean": float(np.nanmean([p[k] for p in per])),
                 "sd": float(np.nanstd([p[k] for p in per], ddof=1)) if len(per) > 1 else 0.0}
             for k in keys}
    return {"average": mean, "cycles": stats, "per_cycle": per}
