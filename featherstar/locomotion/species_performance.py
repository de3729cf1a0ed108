"""The feed into dispersal: a stroke's MRV as a species file's ``[performance]`` table.

Thesis Sec 4.6, Tab 5.7, 5.9; docs/decisions.md, "Species ``[performance]``".
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from .. import __version__
from .._typing import PathLike
from ..energetics import MRVResult
from ..errors import InputError
from ..morphology import SwimPerformance, write_species_with_performance


def swim_performance_from_mrv(mrv: MRVResult | None, stroke: str, *,
                              ensemble: dict | None = None,
                              date: str | None = None) -> SwimPerformance:
    """The MRV of a sweep as :class:`~featherstar.morphology.SwimPerformance`.

    Parameters
    ----------
    mrv : MRVResult or None
        From :func:`~featherstar.locomotion.frequency_sweep` (``.mrv``).
    stroke : str
        Name of the stroke (provenance).
    ensemble : dict, optional
        :func:`~featherstar.locomotion.ensemble.ensemble_mrv` output; its ranges of
        ``v_mrv_mm_s`` and ``energy_mrv_cal_h`` become ``swim_speed_range`` [m s-1] and
        ``swim_cost_range`` [cal h-1].
    date : str, optional
        ISO date (default today, UTC).
    """
    if mrv is None:
        raise InputError("the sweep has no MRV (energy does not rise with speed)",
                         variable="mrv")
    kw = {}
    if ensemble is not None:
        v, e = ensemble["v_mrv_mm_s"], ensemble["energy_mrv_cal_h"]
        kw = {"swim_speed_range": (v["min"] / 1e3, v["max"] / 1e3),
              "swim_cost_range": (e["min"], e["max"])}
    return SwimPerformance(
        swim_speed=float(mrv.v_mrv), swim_cost=float(mrv.energy_mrv), stroke=str(stroke),
        source=f"featherstar {__version__} mrv (MRV of the 6-15 fps sweep, SPEC §6)",
        date=date or _dt.datetime.now(_dt.UTC).date().isoformat(), **kw)


def write_performance(species: PathLike | None, performance: SwimPerformance,
                      out: PathLike) -> Path:
    """Write a copy of *species* with *performance* as its ``[performance]`` table.

    *species* is a preset name or a TOML file (None: the default preset); returns the path
    written (*out*).
    """
    return write_species_with_performance(species, performance, out)
