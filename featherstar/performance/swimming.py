"""Swimming performance: thrust, vertical and horizontal speed, maximum payload.

Thesis Sec 4.3.8-4.3.9, Eq 4.57-4.66; SPEC §4.

Forces are cycle means (Eq 4.62) of ``arms`` identical arms (Eq 4.57), y-components only.
The pinnule pose depends on the swimming speed; pose and speed are solved together by a
fixed-point iteration whose inner step is a bracketing root finder (``scipy.optimize.brentq``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .._typing import BoolArray
from ..errors import ConvergenceError
from ..hydrodynamics import ArmForces, HydroOptions, arm_forces, body_drag, pinnule_pose
from ..hydrodynamics.arm import ArmThrust, PinnularCrossFlowSum
from ..kinematics import ArmKinematics
from ..morphology import VirtualCrinoid
from ..units import GRAVITY

#: Upper bracket of the speed search [m s-1] (two orders above crinoid swimming speeds).
SPEED_MAX = 2.0
#: Pinnule poses whose speed-independent force terms are kept (:class:`ArmThrust`), over all
#: models: a sweep solves one model after the other, each at a few poses.
POSE_CACHE = 16


def _bracket(f: Callable[[float], float], start: float,
             factor: float = 1.3) -> tuple[float, float] | None:
    """Bracket [lo, hi] with f(lo) > 0 >= f(hi), grown around *start* [m s-1].

    The step factor squares at every step (1.02, 1.04, 1.08, ...), so a close *start* gives
    a tight bracket and a far one is still reached in a few steps. Returns None when
    f(0) <= 0 (no positive root).
    """
    x = float(start)
    if f(x) > 0:
        lo = x
        hi = x * factor
        while f(hi) > 0:
            factor = min(factor * factor, 4.0)
            lo, hi = hi, hi * factor
            if hi > SPEED_MAX:
                raise ConvergenceError("no swimming speed below 2 m/s balances the forces")
        return lo, hi
    hi = x
    lo = x / factor
    while f(lo) <= 0:
        factor = min(factor * factor, 4.0)
        hi, lo = lo, lo / factor
        if lo < 1e-6 * start:
            return (0.0, hi) if f(0.0) > 0 else None
    return lo, hi


@dataclass(frozen=True, eq=False)
class SwimmingModel:
    """A crinoid with one arm's kinematics, replicated ``crinoid.arms`` times.

    An immutable value that carries no cache: the speed-independent force terms of a pose
    are kept by :func:`_arm_thrust`, keyed on the model (equal and hashed by identity, as
    its arrays cannot be compared) and the pose.
    """

    crinoid: VirtualCrinoid
    kinematics: ArmKinematics
    options: HydroOptions = HydroOptions()

    def pose(self, speed: float) -> np.ndarray:
        """Pinnule pose at a swimming speed (Sec 4.2.3).

        Parameters
        ----------
        speed : float
            Swimming speed along +y [m s-1].

        Returns
        -------
        ndarray of bool (n_frames, n_seg)
            True where the pinnules are unfolded.
        """
        return pinnule_pose(self.kinematics, speed, self.options.unfold_ratio)

    def forces(self, speed: float, pose: BoolArray | None = None) -> ArmForces:
        """Forces on one arm at a swimming speed (Eq 4.48-4.55).

        Parameters
        ----------
        speed : float
            Swimming speed along +y [m s-1].
        pose : ndarray of bool (n_frames, n_seg), optional
            Pinnule state; default the pose of *speed*.

        Returns
        -------
        ArmForces
        """
        return arm_forces(self.kinematics, self.crinoid, speed, pose, self.options)

    def arm_force(self, speed: float, pose: BoolArray | None = None) -> float:
        """Net cycle-mean y-force of all arms [N] (Eq 4.57-4.59, 4.62).

        Evaluated by the :class:`~featherstar.hydrodynamics.arm.ArmThrust` of the pose (the
        speed solvers call this many times at few poses).

        Parameters
        ----------
        speed : float
            Swimming speed along +y [m s-1].
        pose : ndarray of bool (n_frames, n_seg), optional
            Pinnule state; default the pose of *speed*.

        Returns
        -------
        float
            Force [N], positive when the arms pull upwards.
        """
        if pose is None:
            pose = self.pose(speed)
        thrust = _arm_thrust(self, np.asarray(pose, dtype=bool).tobytes())
        return self.crinoid.arms * thrust(speed)

    def body_drag(self, speed: float) -> float:
        """Passive-body drag: calyx, cirri and primibrachials (Eq 4.56-4.57, 4.60).

        Parameters
        ----------
        speed : float
            Swimming speed [m s-1].

        Returns
        -------
        float
            Drag [N], positive against the motion.
        """
        return float(body_drag(self.crinoid, speed))

    @property
    def weight(self) -> float:
        """Weight in water [N]."""
        return self.crinoid.weight_in_water

    def total_thrust(self) -> float:
        """T0: net arm force at zero swimming speed (SPEC §4; Tab 5.5).

        Returns
        -------
        float
            T0 [N].
        """
        return self.arm_force(0.0)

    def solve_speed(self, residual: Callable[[float, BoolArray], float], *,
                    guess: float | None = None, tol: float = 1e-5,
                    max_iter: int = 60) -> float:
        """Solve ``residual(v, pose) = 0`` for v with the pose solved together (SPEC §4).

        Fixed-point iteration on the pose (Sec 4.2.3, Fig 4.11): with the pose of the current
        speed fixed, the smooth force balance is solved by ``brentq`` in a bracket grown around
        the current speed; the pose of the new speed is taken, until the solved speed's own
        pose is the one it was solved with (self-consistent) or the speed changes by less than
        *tol* (relative). If the pose keeps alternating, the balance sits on a pose
        switch and the coupled, piecewise-continuous residual is bracketed and solved instead.

        Parameters
        ----------
        residual : callable (speed, pose) -> float [N]
            Positive when the arms out-pull the load at that speed.
        guess : float, optional
            Starting speed [m s-1].
        tol : float
            Relative change of the speed that ends the iteration (1e-5, Sec 4.2.3).

        Returns
        -------
        float
            Speed [m s-1]; NaN when the crinoid cannot move even at zero speed.
        """
        if residual(0.0, self.pose(0.0)) <= 0:
            return float("nan")
        v = guess if guess is not None and guess > 0 else None
        pose = self.pose(0.0 if v is None else v)
        seen = set()
        for _ in range(max_iter):
            f = lambda s, p=pose: residual(s, p)  # noqa: E731
            bracket = _bracket(f, v or 0.05, 1.02 if v else 1.3)
            if bracket is None:  # this pose cannot hold any speed: use the coupled residual
                break
            v_new = brentq(f, *bracket, xtol=1e-12, rtol=1e-10)
            new_pose = self.pose(v_new)
            if np.array_equal(new_pose, pose):  # self-consistent: the pose of its own speed
                return float(v_new)
            if v is not None and abs(v_new - v) <= tol * abs(v_new):
                return float(v_new)
            seen.add(pose.tobytes())
            v = v_new
            if new_pose.tobytes() in seen:  # the pose alternates: v sits on a pose switch
                break
            pose = new_pose
        g = lambda s: residual(s, self.pose(s))  # noqa: E731
        bracket = _bracket(g, v or 0.05, 1.02 if v else 1.3)
        if bracket is None:
            raise ConvergenceError("no swimming speed balances the forces")
        return float(brentq(g, *bracket, xtol=1e-12, rtol=1e-10))

    def vertical_speed(self, guess: float | None = None) -> float:
        """Vertical swimming speed v: F_arm(v) = W + D_body(v) (Eq 4.64, SPEC §4).

        Parameters
        ----------
        guess : float, optional
            Starting speed [m s-1] (e.g. from a neighbouring stroke frequency).

        Returns
        -------
        float
            v [m s-1]; NaN when the arms cannot lift the crinoid.
        """
        W = self.weight
        return self.solve_speed(lambda s, p: self.arm_force(s, p) - W - self.body_drag(s),
                                guess=guess)

    def horizontal_speed(self, total_thrust: float | None = None,
                         guess: float | None = None) -> float:
        """Horizontal speed u [m s-1] (Eq 4.65-4.66 with arm drag, SPEC §4).

        ``sqrt(T0^2 - W^2) = (T0 - F_arm(u)) + D_body(u)``.

        Parameters
        ----------
        total_thrust : float, optional
            T0 [N]; default :meth:`total_thrust`.
        guess : float, optional
            Starting speed [m s-1].

        Returns
        -------
        float
            u [m s-1]; NaN when T0 does not exceed the weight in water.
        """
        T0 = self.total_thrust() if total_thrust is None else total_thrust
        W = self.weight
        if T0 <= W:
            return float("nan")
        fx = np.sqrt(T0**2 - W**2)
        return self.solve_speed(lambda s, p: fx - (T0 - self.arm_force(s, p)) - self.body_drag(s),
                                guess=guess)

    def max_payload(self) -> float:
        """Maximum lift-off mass in water, T0 / g (Sec 4.3.9, Tab 5.4-5.5).

        Returns
        -------
        float
            Mass [kg].
        """
        return self.total_thrust() / GRAVITY


@functools.lru_cache(maxsize=4)
def _pinnule_sums(model: SwimmingModel) -> PinnularCrossFlowSum | None:
    """The sorted pinnular geometry of the model's crinoid, shared by its poses."""
    c = model.crinoid
    if not c.pinnules_per_brachial:
        return None
    return PinnularCrossFlowSum(c.pinnular_diameter, c.pinnular_length, c.water_density,
                                c.kinematic_viscosity)


@functools.lru_cache(maxsize=POSE_CACHE)
def _arm_thrust(model: SwimmingModel, pose: bytes) -> ArmThrust:
    """The speed-independent force terms of *model* at a pose (its bool array's bytes)."""
    shape = model.kinematics.velocity.shape[:2]
    return ArmThrust(model.kinematics, model.crinoid,
                     np.frombuffer(pose, dtype=bool).reshape(shape), model.options,
                     _pinnule_sums(model))


@dataclass(frozen=True)
class SwimmingPerformance:
    """Swimming performance of one model (SI units).

    total_thrust T0 [N], arm_drag at v [N], body_drag at v [N], weight in water [N],
    vertical_speed v and horizontal_speed u [m s-1], payload (in-water mass) [kg].
    """

    total_thrust: float
    arm_drag: float
    body_drag: float
    weight: float
    vertical_speed: float
    horizontal_speed: float
    payload: float
    forces: ArmForces  # at the vertical speed (zero speed when it cannot lift off)


def swimming_performance(model: SwimmingModel, guess: tuple[float, float] | None = None
                         ) -> SwimmingPerformance:
    """Solve the vertical speed, horizontal speed and payload of a model (Sec 4.3.9).

    Parameters
    ----------
    model : SwimmingModel
        The crinoid and its arm's kinematics.
    guess : tuple of float, optional
        (v, u) [m s-1] to start the solvers (e.g. from a neighbouring stroke frequency).

    Returns
    -------
    SwimmingPerformance
        T0, the arm and body drag and the forces at v, the weight, v, u and the payload.
    """
    T0 = model.total_thrust()
    v = model.vertical_speed(None if guess is None else guess[0])
    u = model.horizontal_speed(T0, None if guess is None else guess[1])
    at = 0.0 if not np.isfinite(v) else v
    forces = model.forces(at)
    f_arm = model.crinoid.arms * forces.cycle_mean_y
    return SwimmingPerformance(
        total_thrust=T0,
        arm_drag=T0 - f_arm,
        body_drag=model.body_drag(at),
        weight=model.weight,
        vertical_speed=v,
        horizontal_speed=u,
        payload=T0 / GRAVITY,
        forces=forces,
    )
