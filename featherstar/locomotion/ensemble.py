"""Uncertainty where the published data do not decide: the chain over a stroke ensemble.

The locomotion chain runs over every member of the stroke ensemble (docs/decisions.md,
"Stroke ensemble").

Every member of a :class:`~featherstar.locomotion.strokes.StrokeEnsemble` meets the
descriptors, T0 and v(15 fps) equally well; what the members disagree on (energy, joint
moments, Reynolds numbers below 1) the data do not pin down. The summaries give the median
and the range (min, max) of every scalar output.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..kinematics import TrackedArm
from ..morphology import Species
from ._pool import map_jobs
from .chain import SWEEP_FPS, AnalysisOptions, analyse, build_model, frequency_sweep
from .strokes import StrokeEnsemble, load_stroke_ensemble


def _flatten(d: dict, prefix: str = "") -> dict:
    out: dict = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out |= _flatten(v, f"{prefix}{k}.")
        elif isinstance(v, bool | str) or v is None:
            continue
        elif isinstance(v, int | float | np.floating | np.integer):
            out[f"{prefix}{k}"] = float(v)
    return out


def _nest(flat: dict) -> dict:
    out: dict = {}
    for key, v in flat.items():
        parts = key.split(".")
        node = out
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = v
    return out


def summarise_members(rows: list[dict]) -> dict:
    """Median, min and max over the ensemble of every scalar output (NaN ignored).

    Returns the nested layout of the rows with ``{"median", "min", "max", "n"}`` in place of
    each number (n: members with a finite value).
    """
    flat = [_flatten(r) for r in rows]
    keys = [k for k in flat[0] if all(k in f for f in flat)]
    out: dict[str, dict[str, float | int | None]] = {}
    for k in keys:
        x = np.array([f[k] for f in flat])
        ok = np.isfinite(x)
        if not ok.any():
            out[k] = {"median": None, "min": None, "max": None, "n": 0}
            continue
        out[k] = {"median": float(np.median(x[ok])), "min": float(x[ok].min()),
                  "max": float(x[ok].max()), "n": int(ok.sum())}
    return _nest(out)


def ensemble_analyses(ensemble: StrokeEnsemble | None = None,
                      species: Species | str | None = None,
                      options: AnalysisOptions | None = None) -> list:
    """:func:`~featherstar.locomotion.analyse` of every member (default: shipped ensemble)."""
    ens = ensemble or load_stroke_ensemble()
    return [analyse(build_model(a, species, options)) for a in ens.arms()]


def ensemble_swim(ensemble: StrokeEnsemble | None = None,
                  species: Species | str | None = None,
                  options: AnalysisOptions | None = None) -> dict:
    """Median and range of every ``featherstar swim`` output over the ensemble.

    Plus the peak base-joint moment [mN m] (Sec 5.4).
    """
    rows = []
    for a in ensemble_analyses(ensemble, species, options):
        rows.append(a.as_dict() | {"peak_base_moment_mNm": a.peak_base_moment * 1e3})
    return summarise_members(rows) | {"members": len(rows)}


def ensemble_sweeps(ensemble: StrokeEnsemble | None = None,
                    species: Species | str | None = None,
                    options: AnalysisOptions | None = None,
                    fps_values: Sequence[float] = SWEEP_FPS) -> list:
    """:func:`~featherstar.locomotion.frequency_sweep` of every member."""
    ens = ensemble or load_stroke_ensemble()
    return [frequency_sweep(build_model(a, species, options), fps_values) for a in ens.arms()]


def _member_mrv(job: tuple[TrackedArm, Species | str | None, AnalysisOptions | None,
                           tuple[float, ...]]) -> dict:
    arm, species, options, fps_values = job
    d = frequency_sweep(build_model(arm, species, options), fps_values).as_dict()
    table = d.pop("sweep")
    d["sweep"] = {f"{r['fps']:g}": r for r in table}
    return d


def ensemble_mrv(ensemble: StrokeEnsemble | None = None,
                 species: Species | str | None = None,
                 options: AnalysisOptions | None = None,
                 fps_values: Sequence[float] = SWEEP_FPS, *, workers: int = 1) -> dict:
    """Median and range of every ``featherstar mrv`` output over the ensemble.

    The MRV and each sweep row, row by row.

    Parameters
    ----------
    ensemble : StrokeEnsemble, optional
        Default: the shipped ensemble.
    species, options :
        As for :func:`~featherstar.locomotion.build_model`.
    fps_values : sequence of float
        Frame rates of the sweep [s-1].
    workers : int
        Processes for the members (the result does not depend on it).
    """
    ens = ensemble or load_stroke_ensemble()
    jobs = [(a, species, options, tuple(fps_values)) for a in ens.arms()]
    rows = map_jobs(_member_mrv, jobs, workers)
    out = summarise_members(rows)
    out["sweep"] = [out["sweep"][k] for k in sorted(out.get("sweep", {}), key=float)]
    return out | {"members": len(rows)}
