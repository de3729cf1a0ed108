"""Fit of the reference stroke to the published descriptors and targets (SPEC §3; thesis
Sec 5.2-5.3, Fig 5.7-5.9, Tab 5.5).

The parametric stroke and its kinematic descriptors are in
:mod:`featherstar.kinematics.reference`; the fit lives here, next to the locomotion chain,
because its thrust target needs the hydrodynamics.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from ..errors import InputError
from ..hydrodynamics import arm_forces
from ..kinematics import arm_kinematics
from ..kinematics.reference import (
    DESCRIPTOR_SCALES,
    DESCRIPTORS,
    LOWER,
    THRUST_SCALE,
    THRUST_TARGET,
    UPPER,
    StrokeParameters,
    descriptor_residuals,
    stroke_arm,
    stroke_descriptors,
)


def stroke_kinematics(params: StrokeParameters, brachial_lengths):
    """Kinematics of the parametric stroke through the full pipeline (spline, slicing,
    smoothing, derivatives; SPEC §3)."""
    return arm_kinematics(stroke_arm(params), brachial_lengths)


def zero_speed_thrust(kin, crinoid) -> float:
    """Net arm force of all arms at zero swimming speed, T0 [N] (SPEC §4, Tab 5.5)."""
    return crinoid.arms * arm_forces(kin, crinoid, 0.0).cycle_mean_y


def fit_reference_stroke(brachial_lengths, initial: StrokeParameters | None = None, *,
                         calibrate_thrust: bool = True, crinoid=None, max_nfev: int = 400):
    """Fit the stroke parameters to :data:`DESCRIPTORS` by least squares (SPEC §3).

    The descriptors are measured through the full kinematics pipeline (spline fit, slicing
    into the given brachials, smoothing, derivatives) on the points the model generates.

    Parameters
    ----------
    brachial_lengths : array_like
        Brachial lengths of the mean arm [m].
    initial : StrokeParameters, optional
        Starting point.
    calibrate_thrust : bool
        Also fit the published net thrust at zero speed (:data:`THRUST_TARGET`, Tab 5.5).
        The kinematic descriptors alone leave the stroke's thrust free within about +-30 %.
    crinoid : VirtualCrinoid, optional
        Needed when ``calibrate_thrust`` is set.
    max_nfev : int
        Maximum number of model evaluations.

    Returns
    -------
    params : StrokeParameters
    residuals : dict
        Hard (un-smoothed) descriptors next to their targets.
    """
    x0 = (initial or StrokeParameters()).as_array()
    lo, hi = LOWER.as_array(), UPPER.as_array()
    names = list(DESCRIPTORS)
    if calibrate_thrust and crinoid is None:
        raise InputError("calibrate_thrust needs the crinoid", variable="crinoid")

    def resid(x):
        try:
            kin = stroke_kinematics(StrokeParameters.from_array(x), brachial_lengths)
        except InputError:
            return np.full(len(names) + 2, 1e3)
        d = stroke_descriptors(kin, soft=True)
        r = [(d[n] - DESCRIPTORS[n]) / DESCRIPTOR_SCALES[n] for n in names]
        r.append(min(d["angular_velocity_peak_position"] - 0.75, 0.0) / 0.1)  # "near the tip"
        if calibrate_thrust:
            r.append((zero_speed_thrust(kin, crinoid) - THRUST_TARGET) / THRUST_SCALE)
        else:
            r.append(0.0)
        return np.array(r)

    sol = least_squares(resid, np.clip(x0, lo, hi), bounds=(lo, hi), x_scale="jac",
                        diff_step=1e-3, max_nfev=max_nfev)
    params = StrokeParameters.from_array(sol.x)
    kin = stroke_kinematics(params, brachial_lengths)
    out = descriptor_residuals(kin)
    if crinoid is not None:
        t0 = zero_speed_thrust(kin, crinoid)
        out["total_thrust"] = {"target": THRUST_TARGET if calibrate_thrust else None,
                               "model": t0, "residual": t0 - THRUST_TARGET}
    return params, out
