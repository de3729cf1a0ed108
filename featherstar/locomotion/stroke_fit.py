"""Fit of the reference stroke to the published descriptors and targets (SPEC §3).

Thesis Sec 5.2-5.3, Fig 5.7-5.9, Tab 5.3, 5.5; the choices are in docs/decisions.md ("Robust
stroke fit", "Speed calibration target").

The parametric stroke and its kinematic descriptors are in
:mod:`featherstar.kinematics.reference`; the fit lives here, next to the locomotion chain,
because its thrust and speed targets need the hydrodynamics.

Targets (each a residual scaled by its tolerance):

* the eight kinematic descriptors of Sec 5.2 (:data:`~featherstar.kinematics.reference.DESCRIPTORS`)
  and "peak angular velocity near the tip";
* ``calibrate_thrust``: the net thrust at zero speed, T0 = 13.72 mN (Tab 5.5);
* ``calibrate_speed``: the vertical speed at 15 fps, 36.3 mm s-1 (Tab 5.3, 5.7), as the force
  balance ``F_arm(v*) - W - D_body(v*) = 0`` at v* = 36.3 mm s-1 (Eq 4.64), which needs no
  root finding.

The on/off pinnule pose makes the residuals jump, and a gradient fit stalls after a few dozen
evaluations. The fit therefore runs in two phases: with the tanh-smoothed pose of
:func:`~featherstar.hydrodynamics.arm.soft_pinnule_pose` (and smooth counting descriptors),
then a short refine with the real pose; the better of the two by the real-pose cost is kept.
Several starts (the given one and seeded perturbations of it) are fitted; their results are
grouped into basins by the distance of the fitted parameters.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from .._typing import ArrayLike, FloatArray, PathLike
from ..errors import InputError
from ..hydrodynamics import arm_forces, body_drag
from ..hydrodynamics.arm import soft_pinnule_pose
from ..kinematics import ArmKinematics, arm_kinematics
from ..kinematics.reference import (
    DESCRIPTOR_SCALES,
    DESCRIPTORS,
    LOWER,
    REFERENCE_SPEED,
    THRUST_SCALE,
    THRUST_TARGET,
    UPPER,
    StrokeParameters,
    descriptor_residuals,
    stroke_arm,
    stroke_descriptors,
)
from ..morphology import VirtualCrinoid
from ._pool import map_jobs

#: Published vertical speed at 15 fps (Tab 5.3, 5.7) [m s-1], the ``calibrate_speed`` target.
SPEED_TARGET = REFERENCE_SPEED
#: Scale of the force-balance residual at the target speed [N] (about 0.4 % of the speed: the
#: balance changes by about 0.33 mN per mm s-1 near 36 mm s-1).
SPEED_FORCE_SCALE = 0.05e-3
#: Scale of the T0 residual when the speed is calibrated too [N] (0.4 % of T0): both targets
#: are to hold within 3 % while the descriptors give way.
CALIBRATED_THRUST_SCALE = 0.05e-3
#: Width of the tanh-smoothed pinnule pose during the first fit phase [m s-1].
POSE_WIDTH = 0.004
#: Scale of the "peak angular velocity near the tip" penalty (s/L below 0.75).
TIP_SCALE = 0.1
#: Two fitted strokes are in the same basin when no parameter differs by more than this share
#: of its bound range.
BASIN_DISTANCE = 0.05


def stroke_kinematics(params: StrokeParameters, brachial_lengths: ArrayLike) -> ArmKinematics:
    """Kinematics of the parametric stroke through the full pipeline (SPEC §3).

    Spline, slicing, smoothing, derivatives; *brachial_lengths* [m].
    """
    return arm_kinematics(stroke_arm(params), brachial_lengths)


def zero_speed_thrust(kin: ArmKinematics, crinoid: VirtualCrinoid) -> float:
    """Net arm force of all arms at zero swimming speed, T0 [N] (SPEC §4, Tab 5.5)."""
    return crinoid.arms * arm_forces(kin, crinoid, 0.0).cycle_mean_y


def smoothed_arm_force(kin: ArmKinematics, crinoid: VirtualCrinoid, speed: float,
                       width: float = POSE_WIDTH) -> float:
    """Cycle-mean y-force of all arms [N] with the tanh-smoothed pinnule pose (fit only).

    Each segment-frame's force is the blend ``w F_unfolded + (1 - w) F_folded`` with
    ``w = soft_pinnule_pose(...)``; as *width* -> 0 it tends to the real force.
    """
    w = soft_pinnule_pose(kin, speed, width=width)
    shape = w.shape
    unfolded = arm_forces(kin, crinoid, speed, np.ones(shape, dtype=bool)).total[..., 1]
    folded = arm_forces(kin, crinoid, speed, np.zeros(shape, dtype=bool)).total[..., 1]
    return crinoid.arms * float((w * unfolded + (1.0 - w) * folded).sum(axis=1).mean())


def speed_balance(kin: ArmKinematics, crinoid: VirtualCrinoid, speed: float = SPEED_TARGET, *,
                  soft: bool = False) -> float:
    """Vertical force balance ``F_arm(v) - W - D_body(v)`` [N] at swimming speed v (Eq 4.64).

    Zero when the stroke swims at exactly v, positive when it would swim faster.
    """
    f = (smoothed_arm_force(kin, crinoid, speed) if soft
         else crinoid.arms * arm_forces(kin, crinoid, speed).cycle_mean_y)
    return f - crinoid.weight_in_water - float(body_drag(crinoid, speed))


def fit_residuals(params: StrokeParameters, crinoid: VirtualCrinoid, *,
                  calibrate_thrust: bool = True, calibrate_speed: bool = False,
                  soft: bool = False) -> np.ndarray:
    """Scaled residual vector of the stroke fit: descriptors, tip condition, T0, v(15 fps).

    Parameters
    ----------
    params : StrokeParameters
    crinoid : VirtualCrinoid
        The mean crinoid (brachial lengths, water, weight).
    calibrate_thrust, calibrate_speed : bool
        Include the T0 and v(15 fps) targets (their entries are 0 otherwise).
    soft : bool
        Smoothed pose and counting descriptors (first fit phase).
    """
    kin = stroke_kinematics(params, crinoid.brachial_length)
    d = stroke_descriptors(kin, soft=soft)
    r = [(d[n] - DESCRIPTORS[n]) / DESCRIPTOR_SCALES[n] for n in DESCRIPTORS]
    r.append(min(d["angular_velocity_peak_position"] - 0.75, 0.0) / TIP_SCALE)
    if calibrate_thrust:
        t0 = (smoothed_arm_force(kin, crinoid, 0.0) if soft else zero_speed_thrust(kin, crinoid))
        scale = CALIBRATED_THRUST_SCALE if calibrate_speed else THRUST_SCALE
        r.append((t0 - THRUST_TARGET) / scale)
    else:
        r.append(0.0)
    r.append(speed_balance(kin, crinoid, soft=soft) / SPEED_FORCE_SCALE if calibrate_speed
             else 0.0)
    return np.array(r)


def descriptor_misfit(params_or_kin: StrokeParameters | ArmKinematics,
                      crinoid: VirtualCrinoid | None = None) -> float:
    """RMS of the scaled descriptor residuals with the real (hard) descriptors and tip condition.

    The yardstick for "honours the published kinematics" (dimensionless; 1 means every
    descriptor off by its scale in :data:`DESCRIPTOR_SCALES`). *crinoid* (its brachial
    lengths) is needed when *params_or_kin* are stroke parameters.
    """
    if isinstance(params_or_kin, StrokeParameters):
        if crinoid is None:
            raise InputError("stroke parameters need the crinoid (its brachial lengths)",
                             variable="crinoid")
        kin = stroke_kinematics(params_or_kin, crinoid.brachial_length)
    else:
        kin = params_or_kin
    d = stroke_descriptors(kin)
    r = [(d[n] - DESCRIPTORS[n]) / DESCRIPTOR_SCALES[n] for n in DESCRIPTORS]
    r.append(min(d["angular_velocity_peak_position"] - 0.75, 0.0) / TIP_SCALE)
    return float(np.sqrt(np.mean(np.square(r))))


@dataclass(frozen=True)
class StartResult:
    """One start of the multi-start fit."""

    index: int
    initial: StrokeParameters
    params: StrokeParameters
    cost: float  # 1/2 sum of squared scaled residuals, real pose
    misfit: float  # descriptor misfit (RMS of the scaled descriptor residuals)
    total_thrust: float  # T0 [N]
    speed_balance: float  # F_arm - W - D_body at 36.3 mm s-1 [N]
    vertical_speed: float  # solved v at 15 fps [m s-1]
    nfev: int
    basin: int = -1

    def as_dict(self) -> dict:
        """The start in reporting units (T0 and balance [mN], v [mm s-1]) with its parameters."""
        return {"start": self.index, "basin": self.basin, "cost": self.cost,
                "descriptor_misfit": self.misfit, "thrust_mN": self.total_thrust * 1e3,
                "v_15fps_mm_s": self.vertical_speed * 1e3,
                "speed_balance_mN": self.speed_balance * 1e3, "nfev": self.nfev,
                "parameters": self.params.as_dict()}


@dataclass(frozen=True)
class StrokeFit:
    """Result of :func:`fit_reference_stroke`: the best stroke and every start."""

    params: StrokeParameters
    residuals: dict
    starts: tuple[StartResult, ...]
    calibrate_thrust: bool
    calibrate_speed: bool

    @property
    def best(self) -> StartResult:
        """The start of least cost."""
        return min(self.starts, key=lambda s: s.cost)

    @property
    def misfit(self) -> float:
        """Descriptor misfit of the best start (dimensionless)."""
        return self.best.misfit

    def as_dict(self) -> dict:
        """The fit: targets used, best parameters, misfit, residual table and every start."""
        return {"calibrate_thrust": self.calibrate_thrust,
                "calibrate_speed": self.calibrate_speed,
                "parameters": self.params.as_dict(), "descriptor_misfit": self.misfit,
                "descriptors": self.residuals,
                "starts": [s.as_dict() for s in self.starts]}


def assign_basins(starts: Sequence[StartResult], distance: float = BASIN_DISTANCE) -> list[int]:
    """Basin label of each fitted start (single linkage); basin 0 holds the lowest cost.

    Starts whose fitted parameters differ by at most *distance* of the bound range in every
    parameter share a basin.
    """
    span = UPPER.as_array() - LOWER.as_array()
    x = np.array([(s.params.as_array() - LOWER.as_array()) / span for s in starts])
    n = len(starts)
    label = list(range(n))

    def root(i: int) -> int:
        while label[i] != i:
            i = label[i]
        return i

    for i in range(n):
        for j in range(i + 1, n):
            if np.max(np.abs(x[i] - x[j])) <= distance:
                label[root(j)] = root(i)
    roots = [root(i) for i in range(n)]
    best: dict[int, float] = {}
    for i, r in enumerate(roots):
        best[r] = min(best.get(r, np.inf), starts[i].cost)
    order = {r: k for k, r in enumerate(sorted(best, key=best.__getitem__))}
    return [order[r] for r in roots]


def start_points(initial: StrokeParameters | Sequence[StrokeParameters], n: int, seed: int = 0,
                 spread: float = 0.15) -> list[StrokeParameters]:
    """The given start(s) and seeded perturbations of them, n in all.

    Parameters
    ----------
    initial : StrokeParameters or sequence of StrokeParameters
        Centres; they come first, then perturbations (normal, *spread* of each bound range,
        clipped into the bounds) around each centre in turn.
    n : int
    seed : int
        Seed (reproducible).
    """
    centres = [initial] if isinstance(initial, StrokeParameters) else list(initial)
    lo, hi = LOWER.as_array(), UPPER.as_array()
    margin = 1e-6 * (hi - lo)
    xs = [np.clip(c.as_array(), lo + margin, hi - margin) for c in centres]
    rng = np.random.default_rng(seed)
    out = [StrokeParameters.from_array(x) for x in xs[:n]]
    k = 0
    while len(out) < n:
        x = xs[k % len(xs)] + rng.normal(0.0, spread, lo.size) * (hi - lo)
        out.append(StrokeParameters.from_array(np.clip(x, lo + margin, hi - margin)))
        k += 1
    return out


def _fit_one(x0: FloatArray, crinoid: VirtualCrinoid, flags: Mapping[str, bool], max_nfev: int,
             refine_nfev: int) -> tuple[FloatArray, float, int]:
    lo, hi = LOWER.as_array(), UPPER.as_array()
    n_res = len(DESCRIPTORS) + 3

    def resid(x: FloatArray, soft: bool) -> FloatArray:
        try:
            return fit_residuals(StrokeParameters.from_array(x), crinoid, soft=soft, **flags)
        except InputError:
            return np.full(n_res, 1e3)

    nfev = 0
    x = np.clip(x0, lo, hi)
    candidates = [x]
    if max_nfev > 0:
        sol = least_squares(resid, x, bounds=(lo, hi), x_scale="jac", diff_step=1e-3,
                            max_nfev=max_nfev, args=(True,))
        nfev += sol.nfev
        candidates.append(sol.x)
        x = sol.x
    if refine_nfev > 0:
        sol = least_squares(resid, x, bounds=(lo, hi), x_scale="jac", diff_step=1e-3,
                            max_nfev=refine_nfev, args=(False,))
        nfev += sol.nfev
        candidates.append(sol.x)
    costs = [0.5 * float(np.sum(resid(c, False) ** 2)) for c in candidates]
    k = int(np.argmin(costs))
    return candidates[k], costs[k], nfev


def _run_start(job: tuple[int, StrokeParameters, VirtualCrinoid, Mapping[str, bool], int, int]
               ) -> StartResult:
    i, p0, crinoid, flags, max_nfev, refine_nfev = job
    x, cost, nfev = _fit_one(p0.as_array(), crinoid, flags, max_nfev, refine_nfev)
    params = StrokeParameters.from_array(x)
    kin = stroke_kinematics(params, crinoid.brachial_length)
    return StartResult(index=i, initial=p0, params=params, cost=cost,
                       misfit=descriptor_misfit(kin),
                       total_thrust=zero_speed_thrust(kin, crinoid),
                       speed_balance=speed_balance(kin, crinoid),
                       vertical_speed=_solved_speed(kin, crinoid), nfev=nfev)


def fit_reference_stroke(crinoid: VirtualCrinoid,
                         initial: StrokeParameters | Sequence[StrokeParameters] | None = None, *,
                         calibrate_thrust: bool = True, calibrate_speed: bool = False,
                         starts: int = 4, seed: int = 0, spread: float = 0.15,
                         max_nfev: int = 200, refine_nfev: int = 40,
                         workers: int = 1) -> StrokeFit:
    """Fit the stroke parameters to the descriptors and targets by multi-start least squares.

    The descriptors are measured through the full kinematics pipeline (spline fit, slicing
    into the crinoid's brachials, smoothing, derivatives) on the points the model generates.

    Parameters
    ----------
    crinoid : VirtualCrinoid
        The mean crinoid (its brachial lengths, water and weight).
    initial : StrokeParameters or sequence of them, optional
        First start(s) (default :class:`StrokeParameters`); the others perturb them.
    calibrate_thrust : bool
        Fit the published T0 = 13.72 mN (Tab 5.5). The descriptors alone leave T0 free
        within about +-30 %.
    calibrate_speed : bool
        Also fit v(15 fps) = 36.3 mm s-1 by the force balance there (Tab 5.3). With the
        thrust target this cannot be met together with every descriptor (docs/decisions.md,
        "Speed calibration target").
    starts : int
        Number of starts (>= 1).
    seed : int
        Seed of the perturbed starts (reproducible).
    max_nfev, refine_nfev : int
        Evaluations of the smoothed-pose phase and of the real-pose refine, per start
        (``least_squares`` ``max_nfev``; the finite-difference Jacobian comes on top).
    workers : int
        Processes for the starts (the result does not depend on it).

    Returns
    -------
    StrokeFit
    """
    if starts < 1:
        raise InputError("need at least one start", variable="starts")
    flags = {"calibrate_thrust": calibrate_thrust, "calibrate_speed": calibrate_speed}
    points = start_points(initial or StrokeParameters(), starts, seed, spread)
    jobs = [(i, p0, crinoid, flags, max_nfev, refine_nfev) for i, p0 in enumerate(points)]
    results = map_jobs(_run_start, jobs, workers)
    labels = assign_basins(results)
    fitted = tuple(StartResult(**{**r.__dict__, "basin": b}) for r, b in zip(results, labels,
                                                                             strict=True))
    best = min(fitted, key=lambda s: s.cost)
    kin = stroke_kinematics(best.params, crinoid.brachial_length)
    return StrokeFit(params=best.params, residuals=target_residuals(kin, crinoid, **flags),
                     starts=fitted, calibrate_thrust=calibrate_thrust,
                     calibrate_speed=calibrate_speed)


def _solved_speed(kin: ArmKinematics, crinoid: VirtualCrinoid) -> float:
    from ..performance.swimming import SwimmingModel

    return SwimmingModel(crinoid, kin).vertical_speed()


#: Ensemble acceptance: descriptor misfit at most this factor times the best member's ...
ENSEMBLE_MISFIT_FACTOR = 1.25
#: ... and T0 and v(15 fps) within this relative tolerance of 13.72 mN and 36.3 mm s-1.
ENSEMBLE_TARGET_TOLERANCE = 0.03


def ensemble_criterion(misfit_factor: float = ENSEMBLE_MISFIT_FACTOR,
                       tolerance: float = ENSEMBLE_TARGET_TOLERANCE) -> str:
    """The stated acceptance criterion of a stroke ensemble, in words."""
    return (f"speed-calibrated fits with descriptor misfit <= {misfit_factor:g} x the best "
            f"fit's, T0 within {tolerance:.0%} of 13.72 mN and v(15 fps) within "
            f"{tolerance:.0%} of 36.3 mm/s")


def select_ensemble(starts: Sequence[StartResult], *,
                    misfit_factor: float = ENSEMBLE_MISFIT_FACTOR,
                    tolerance: float = ENSEMBLE_TARGET_TOLERANCE,
                    distinct: float = 0.01) -> list[StartResult]:
    """The equally good fits among *starts* (see :func:`ensemble_criterion`), best first.

    Near-duplicates (every parameter within *distinct* of its bound range) are dropped.
    """
    ok = [s for s in starts
          if abs(s.total_thrust / THRUST_TARGET - 1) <= tolerance
          and np.isfinite(s.vertical_speed)
          and abs(s.vertical_speed / SPEED_TARGET - 1) <= tolerance]
    if not ok:
        return []
    best = min(s.misfit for s in ok)
    ok = sorted((s for s in ok if s.misfit <= misfit_factor * best), key=lambda s: s.misfit)
    span = UPPER.as_array() - LOWER.as_array()
    kept: list[StartResult] = []
    for s in ok:
        x = s.params.as_array() / span
        if all(np.max(np.abs(x - k.params.as_array() / span)) > distinct for k in kept):
            kept.append(s)
    return kept


def target_residuals(kin: ArmKinematics, crinoid: VirtualCrinoid, *, calibrate_thrust: bool = True,
                     calibrate_speed: bool = False) -> dict:
    """The residual table: every descriptor, T0 and v(15 fps) next to its target.

    ``vertical_speed_15fps`` is the solved speed of the stroke on the crinoid (Eq 4.64).
    """
    out = descriptor_residuals(kin)
    t0 = zero_speed_thrust(kin, crinoid)
    out["total_thrust"] = {"target": THRUST_TARGET if calibrate_thrust else None,
                           "model": t0, "residual": t0 - THRUST_TARGET}
    v = _solved_speed(kin, crinoid)
    out["vertical_speed_15fps"] = {"target": SPEED_TARGET if calibrate_speed else None,
                                   "model": v, "residual": v - SPEED_TARGET}
    return out


def build_stroke_ensemble(crinoid: VirtualCrinoid,
                          initial: StrokeParameters | Sequence[StrokeParameters] | None = None,
                          *, starts: int = 40, seed: int = 1,
                          spread: float = 0.15, max_nfev: int = 120, refine_nfev: int = 20,
                          out: PathLike | None = None,
                          misfit_factor: float = ENSEMBLE_MISFIT_FACTOR,
                          tolerance: float = ENSEMBLE_TARGET_TOLERANCE, workers: int = 1,
                          fit: StrokeFit | None = None) -> dict:
    """Fit *starts* speed-calibrated strokes (or take those of *fit*) and keep the equally good.

    The equally good ones are chosen by :func:`select_ensemble`; they are written as an
    ensemble TOML when *out* is given.

    Returns a summary: ``members``, ``criterion``, ``file`` and the per-member table.
    """
    from .strokes import write_stroke_ensemble

    if fit is None:
        fit = fit_reference_stroke(crinoid, initial, calibrate_speed=True, starts=starts,
                                   seed=seed, spread=spread, max_nfev=max_nfev,
                                   refine_nfev=refine_nfev, workers=workers)
    chosen = select_ensemble(fit.starts, misfit_factor=misfit_factor, tolerance=tolerance)
    criterion = ensemble_criterion(misfit_factor, tolerance)
    info = [{"start": s.index, "basin": s.basin, "descriptor_misfit": s.misfit,
             "thrust_mN": s.total_thrust * 1e3, "v_15fps_mm_s": s.vertical_speed * 1e3}
            for s in chosen]
    res = {"members": len(chosen), "criterion": criterion, "table": info,
           "starts": [s.as_dict() for s in fit.starts], "file": None}
    if out is not None and chosen:
        res["file"] = str(write_stroke_ensemble(out, [s.params for s in chosen], info,
                                                criterion))
    return res
