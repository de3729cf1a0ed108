"""Blade-element forces on the brachials and pinnules of one arm, and the automatic pinnule pose.

The forces follow thesis Sec 4.3.5-4.3.6, Eq 4.49-4.55 and SPEC §4; the pose Sec 4.2.3.

Arrays are shaped (n_frames, n_seg) or (n_frames, n_seg, 2); pinnulars add an axis
(n_frames, n_seg, n_pinnulars). Nothing loops over frames, segments or pinnulars.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypedDict, get_args

import numpy as np

from .._typing import ArrayLike, BoolArray, FloatArray, PinnuleNormal, PinnuleZ
from ..errors import InputError
from ..kinematics import ArmKinematics
from ..morphology import VirtualCrinoid
from .drag import (
    RE_LAMINAR_MAX,
    cylinder_axial_force,
    cylinder_cross_flow_force,
    kummel_cd_re_terms,
    lamb_cd_re,
    lamb_cd_re_of_log,
)

PINNULE_Z = get_args(PinnuleZ)
PINNULE_NORMAL = get_args(PinnuleNormal)


@dataclass(frozen=True)
class HydroOptions:
    """Switches of the hydrodynamic model (SPEC §4).

    Attributes
    ----------
    pinnule_z : {"drop", "thesis"}
        ``"drop"`` discards the out-of-plane force components of opposing pinnules (they
        cancel); ``"thesis"`` applies Eq 4.55 as printed, rotating them into the arm plane.
    pinnule_normal : {"separate", "combined"}
        ``"separate"`` (thesis, Eq 4.53) takes the cross-flow drag of a pinnular from the
        pinnule-normal part of the brachial's axial flow and from the brachial's radial flow
        separately; ``"combined"`` uses the magnitude of the full normal velocity.
    unfold_ratio : float
        Pinnules unfold when the backward speed relative to the fluid exceeds this fraction
        of the lateral speed (Sec 4.2.3: 0.6).
    """

    pinnule_z: PinnuleZ = "drop"
    pinnule_normal: PinnuleNormal = "separate"
    unfold_ratio: float = 0.6

    def __post_init__(self) -> None:
        if self.pinnule_z not in PINNULE_Z:
            raise InputError(f"unknown value {self.pinnule_z!r}", variable="pinnule_z",
                             fix=f"use one of {', '.join(PINNULE_Z)}")
        if self.pinnule_normal not in PINNULE_NORMAL:
            raise InputError(f"unknown value {self.pinnule_normal!r}", variable="pinnule_normal",
                             fix=f"use one of {', '.join(PINNULE_NORMAL)}")
        if not 0 <= self.unfold_ratio < 10:
            raise InputError("must be in 0...10", variable="unfold_ratio")


def relative_velocity(kin: ArmKinematics, swim_speed: float) -> np.ndarray:
    """Segment velocity relative to still water (SPEC §4).

    The body-frame velocity plus the swimming velocity (0, v).

    Parameters
    ----------
    kin : ArmKinematics
        Segment kinematics in the body frame.
    swim_speed : float
        Swimming speed along +y [m s-1].

    Returns
    -------
    ndarray (n_frames, n_seg, 2)
        Velocity [m s-1].
    """
    w = kin.velocity.copy()
    w[..., 1] += swim_speed
    return w


def pinnule_pose(kin: ArmKinematics, swim_speed: float, unfold_ratio: float = 0.6) -> np.ndarray:
    """Pinnule state of each segment and frame (Sec 4.2.3, SPEC §4).

    Unfolded (True) where the backward speed relative to the fluid is positive and exceeds
    ``unfold_ratio`` times the lateral speed; folded (fused cylinder) otherwise.

    Parameters
    ----------
    kin : ArmKinematics
    swim_speed : float
        Swimming speed along +y [m s-1].
    unfold_ratio : float
        0.6 in the thesis.

    Returns
    -------
    ndarray of bool (n_frames, n_seg)
        True where the pinnules are unfolded.
    """
    w = relative_velocity(kin, swim_speed)
    backward = -w[..., 1]
    return (backward > 0) & (backward > unfold_ratio * np.abs(w[..., 0]))


@dataclass(frozen=True)
class ArmForces:
    """Fluid forces on one arm over the cycle.

    Attributes
    ----------
    brachial, pinnule : ndarray (n_frames, n_seg, 2)
        Force [N] on the brachial (or fused cylinder) and on its pinnules (in-plane).
    pose : ndarray of bool (n_frames, n_seg)
        True where the pinnules are unfolded.
    reynolds : ndarray
        Cross-flow Reynolds numbers of every brachial, fused cylinder and pinnular element
        in every frame (flat).
    """

    brachial: np.ndarray
    pinnule: np.ndarray
    pose: np.ndarray
    reynolds: np.ndarray

    @property
    def total(self) -> np.ndarray:
        """Force on each segment (brachial + pinnules) [N], (n_frames, n_seg, 2)."""
        return self.brachial + self.pinnule

    @property
    def thrust_per_segment(self) -> np.ndarray:
        """y-component of the segment forces [N] (positive = thrust), (n_frames, n_seg)."""
        return self.total[..., 1]

    @property
    def cycle_mean_y(self) -> float:
        """Cycle mean of the arm's y-force [N] (Eq 4.58-4.59, 4.62)."""
        return float(self.total[..., 1].sum(axis=1).mean())


def arm_forces(kin: ArmKinematics, crinoid: VirtualCrinoid, swim_speed: float,
               pose: np.ndarray | None = None,
               options: HydroOptions | None = None) -> ArmForces:
    """Drag of every brachial and pinnular of one arm in every frame (Eq 4.48-4.55).

    Parameters
    ----------
    kin : ArmKinematics
        Segment kinematics (segments must match the crinoid's brachials).
    crinoid : VirtualCrinoid
        Geometry and water properties.
    swim_speed : float
        Swimming speed along +y [m s-1].
    pose : ndarray of bool (n_frames, n_seg), optional
        Pinnule state; default from :func:`pinnule_pose` at *swim_speed*.
    options : HydroOptions, optional
        Model switches.

    Returns
    -------
    ArmForces
    """
    opt = options or HydroOptions()
    if kin.n_segments != crinoid.n_brachials:
        raise InputError(f"kinematics has {kin.n_segments} segments but the crinoid "
                         f"{crinoid.n_brachials} brachials", variable="segments")
    rho, nu = crinoid.water_density, crinoid.kinematic_viscosity
    if pose is None:
        pose = pinnule_pose(kin, swim_speed, opt.unfold_ratio)
    if crinoid.pinnules_per_brachial == 0:
        pose = np.zeros_like(pose)
    w = relative_velocity(kin, swim_speed)
    e_a = kin.axis
    e_r = np.stack([-e_a[..., 1], e_a[..., 0]], axis=-1)
    u_a = np.einsum("fsc,fsc->fs", w, e_a)  # Eq 4.50
    u_r = np.einsum("fsc,fsc->fs", w, e_r)
    length = crinoid.brachial_length
    dia = np.where(pose, crinoid.brachial_diameter, crinoid.fused_diameter)
    f_a = cylinder_axial_force(u_a, dia, length, rho, nu)
    f_r = cylinder_cross_flow_force(u_r, dia, length, rho, nu)
    brachial = f_a[..., None] * e_a + f_r[..., None] * e_r  # Eq 4.51-4.52
    re = [np.abs(u_r) * dia / nu]

    # pinnules: every pinnular moves with its brachial's centre (Eq 4.53-4.55); evaluated on
    # the unfolded segment-frames only
    psi = crinoid.pinnule_angle
    n_pin = crinoid.pinnules_per_brachial
    fa_sum = np.zeros_like(u_a)
    fr_sum = np.zeros_like(u_a)
    if n_pin and pose.any():
        idx_f, idx_s = np.nonzero(pose)
        lp = crinoid.pinnular_length[None, :]
        dp = crinoid.pinnular_diameter[idx_s]
        ua = u_a[idx_f, idx_s][:, None]
        ur = u_r[idx_f, idx_s][:, None]
        u_pa = ua * np.cos(psi)
        u_pr = ua * np.sin(psi)
        f_pa = cylinder_axial_force(u_pa, dp, lp, rho, nu)
        if opt.pinnule_normal == "separate":
            f_pr = cylinder_cross_flow_force(u_pr, dp, lp, rho, nu)
            f_prr = cylinder_cross_flow_force(ur, dp, lp, rho, nu)
            q = np.hypot(u_pr, ur)
        else:
            q = np.hypot(u_pr, ur)
            f_q = cylinder_cross_flow_force(q, dp, lp, rho, nu)  # signed against +q
            safe = np.where(q > 0, q, 1.0)
            f_pr = f_q * u_pr / safe
            f_prr = f_q * ur / safe
        # back-rotation by -psi (Eq 4.54): along the brachial axis, and out of plane (z)
        along = f_pa * np.cos(psi) + f_pr * np.sin(psi)
        radial = f_prr
        if opt.pinnule_z == "thesis":
            radial = radial + (-f_pa * np.sin(psi) + f_pr * np.cos(psi))  # Eq 4.55 as printed
        fa_sum[idx_f, idx_s] = n_pin * along.sum(axis=-1)
        fr_sum[idx_f, idx_s] = n_pin * radial.sum(axis=-1)
        re.append(q * dp / nu)
    pinnule = fa_sum[..., None] * e_a + fr_sum[..., None] * e_r
    reynolds = np.concatenate([r.ravel() for r in re])
    return ArmForces(brachial=brachial, pinnule=pinnule, pose=pose, reynolds=reynolds)


class ReynoldsStatistics(TypedDict):
    """Summary of cross-flow Reynolds numbers (:func:`reynolds_statistics`), a plain dict."""

    mean: float
    max: float
    share_below_1: float
    share_below_20: float
    #: Share where the laminar formulas stop applying (Re > 2000).
    share_above_2000: float
    #: Number of element-frames.
    n: int


def reynolds_statistics(reynolds: ArrayLike) -> ReynoldsStatistics:
    """Summary of cross-flow Reynolds numbers (Sec 5.3, Fig 5.10).

    Parameters
    ----------
    reynolds : array_like
        Cross-flow Reynolds numbers of every element and frame (:attr:`ArmForces.reynolds`).

    Returns
    -------
    ReynoldsStatistics
        Mean, max, share below 1, share below 20 and share above 2000 (where the laminar
        formulas stop applying), over all elements and frames, and their number.
    """
    re = np.asarray(reynolds, dtype=float)
    return ReynoldsStatistics(
        mean=float(re.mean()),
        max=float(re.max()),
        share_below_1=float((re < 1.0).mean()),
        share_below_20=float((re < 20.0).mean()),
        share_above_2000=float((re > RE_LAMINAR_MAX).mean()),
        n=int(re.size),
    )


def soft_pinnule_pose(kin: ArmKinematics, swim_speed: float, unfold_ratio: float = 0.6,
                      width: float = 0.004) -> np.ndarray:
    """Smoothed pinnule pose in [0, 1] for fitting (tanh step of width *width* [m s-1]).

    The on/off pose of :func:`pinnule_pose` makes the forces jump with the kinematics; the
    smooth pose ``1/2 (1 + tanh(m / width))`` of the unfold margin
    ``m = min(b, b - unfold_ratio |w_x|)`` (b the backward speed relative to the fluid) lets a
    least-squares fit see gradients. :func:`arm_forces` blends the unfolded and folded forces
    with it. Not used by the analysis itself.

    Parameters
    ----------
    kin : ArmKinematics
        Segment kinematics.
    swim_speed : float
        Swimming speed along +y [m s-1].
    unfold_ratio : float
        0.6 in the thesis.
    width : float
        Width of the tanh step [m s-1].

    Returns
    -------
    ndarray (n_frames, n_seg)
        Unfolded share in [0, 1].
    """
    w = relative_velocity(kin, swim_speed)
    backward = -w[..., 1]
    margin = np.minimum(backward, backward - unfold_ratio * np.abs(w[..., 0]))
    return 0.5 * (1.0 + np.tanh(margin / width))


class PinnularCrossFlowSum:
    """Sum over the pinnulars of a segment of their cross-flow drag (Eq 4.45-4.46, 4.48).

    For one normal velocity per segment-frame: all pinnulars of a segment move with the
    brachial's centre, so only their diameters and lengths differ.

    With each segment's pinnulars sorted by diameter, those at Re >= 1 (Kuemmel) are a prefix
    and their sum is closed-form: each term of Kuemmel's ``c_d Re``
    (:func:`~featherstar.hydrodynamics.drag.kummel_cd_re_terms`) is a power of Re, so the sum
    is the terms at ``|u|/nu`` times prefix sums of ``l`` times the terms at d (divided by the
    terms at 1). Only the Lamb ones (Re < 1) are evaluated one by one. Equals
    ``cylinder_cross_flow_force(u[:, None], d[seg], l, rho, nu).sum(axis=1)`` to rounding.

    Parameters
    ----------
    diameter : ndarray (n_seg, n_p)
        Pinnular diameters [m].
    length : ndarray (n_p,)
        Pinnular lengths [m].
    rho, nu : float
        Water density [kg m-3] and kinematic viscosity [m2 s-1].
    """

    #: Sorted diameters and lengths (n_seg, n_p), and the prefix sums (n_seg, n_p + 1).
    d: np.ndarray
    length: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    #: Thickest diameter per row and the common shape (None when not separable).
    scale: np.ndarray | None
    shape: np.ndarray | None

    def __init__(self, diameter: ArrayLike | None, length: ArrayLike | None, rho: float,
                 nu: float, *, _rows: tuple[Any, ...] | None = None) -> None:
        if _rows is not None:  # a gathered copy for given segment-frames (see :meth:`rows`)
            self.d, self.length, self.p1, self.p2, self.scale, self.shape = _rows
        else:
            d = np.asarray(diameter, dtype=float)
            lengths = np.broadcast_to(np.asarray(length, dtype=float), d.shape)
            order = np.argsort(-d, axis=1, kind="stable")
            self.d = np.take_along_axis(d, order, axis=1)
            self.length = np.take_along_axis(lengths, order, axis=1)
            zero = np.zeros((d.shape[0], 1))
            # a power term t(Re) = c Re^p has t(x d) = t(x) t(d) / t(1)
            self.p1, self.p2 = (
                np.concatenate([zero, np.cumsum(self.length * term / unit, axis=1)], axis=1)
                for term, unit in zip(kummel_cd_re_terms(self.d), kummel_cd_re_terms(1.0),
                                      strict=True))
            # the pinnular diameters are a brachial's diameter times one shape (Eq 5.2): then
            # the Kuemmel count is a search in that shape
            self.scale, self.shape = self.d[:, 0], self.d[0] / self.d[0, 0]
            separable = (np.all(self.d[:, 0] > 0) and np.all(np.diff(self.shape) < 0)
                         and np.allclose(self.d, self.scale[:, None] * self.shape, rtol=1e-12,
                                         atol=0.0))
            if not separable:
                self.scale = self.shape = None
        self.log_shape = None if self.shape is None else np.log(self.shape)
        self.rho, self.nu = rho, nu
        self.index = np.arange(self.d.shape[0])
        self.columns = np.arange(self.d.shape[1])

    def rows(self, segments: ArrayLike) -> PinnularCrossFlowSum:
        """The sums for one segment-frame per entry of *segments*.

        Parameters
        ----------
        segments : array_like of int
            Segment index of each row.

        Returns
        -------
        PinnularCrossFlowSum
            Rows gathered from this one (sharing its diameter shape).
        """
        s = np.asarray(segments)
        scale = None if self.scale is None else self.scale[s]
        return PinnularCrossFlowSum(None, None, self.rho, self.nu,
                                    _rows=(self.d[s], self.length[s], self.p1[s], self.p2[s],
                                           scale, self.shape))

    def __call__(self, u: FloatArray) -> np.ndarray:
        """Summed signed force [N] for the normal velocities *u* [m s-1], one per row."""
        a = np.abs(u)
        x = a / self.nu
        n_p = self.d.shape[1]
        shape, scale, log_shape = self.shape, self.scale, self.log_shape
        if shape is not None and scale is not None and log_shape is not None:
            xs = x * scale  # Re of each row's thickest pinnular
            with np.errstate(divide="ignore"):
                k = np.searchsorted(-shape, -1.0 / xs, side="right")
            rows = np.flatnonzero(k < n_p)
            if rows.size:
                low = self.columns >= k[rows, None]
                with np.errstate(divide="ignore", invalid="ignore"):
                    # ln Re = ln xs + ln(shape); Re = 0 gives -inf and c_d Re = 0
                    lamb = lamb_cd_re_of_log(np.log(xs[rows])[:, None] + log_shape)
        else:
            re = x[:, None] * self.d
            kummel = re >= 1.0
            k = kummel.sum(axis=1)
            rows = np.flatnonzero(k < n_p)
            if rows.size:
                low = ~kummel[rows]
                lamb = lamb_cd_re(np.where(low, re[rows], 1.0))
        linear, cube_root = kummel_cd_re_terms(x)
        cd_re = linear * self.p1[self.index, k] + cube_root * self.p2[self.index, k]
        if rows.size:  # rows with Lamb pinnulars (Re < 1)
            cd_re[rows] += np.where(low, self.length[rows] * lamb, 0.0).sum(axis=1)
        return -0.5 * self.rho * self.nu * cd_re * u


class ArmThrust:
    """Cycle-mean y-force of one arm as a fast function of the swimming speed at a fixed pose.

    Everything that does not depend on the swimming speed (segment axes, the body-frame flow
    components, diameters, the unfolded segment-frames and the pinnule geometry) is computed
    once; a call evaluates only the drag laws. Because the relative velocity is
    ``w = u + (0, v)``, its axial and radial parts are linear in v (Eq 4.50). The pinnulars'
    axial (flat-plate) force is separable in the pinnulars and summed in closed form.
    Equals ``arm_forces(kin, crinoid, v, pose, options).cycle_mean_y`` to rounding.

    Parameters
    ----------
    kin : ArmKinematics
    crinoid : VirtualCrinoid
    pose : ndarray of bool (n_frames, n_seg)
        Pinnule state.
    options : HydroOptions, optional
    pinnule_sums : PinnularCrossFlowSum, optional
        The crinoid's sorted pinnular geometry, to share between poses.
    """

    def __init__(self, kin: ArmKinematics, crinoid: VirtualCrinoid, pose: BoolArray,
                 options: HydroOptions | None = None,
                 pinnule_sums: PinnularCrossFlowSum | None = None) -> None:
        opt = options or HydroOptions()
        pose = np.asarray(pose, dtype=bool)
        if crinoid.pinnules_per_brachial == 0:
            pose = np.zeros_like(pose)
        self.rho, self.nu = crinoid.water_density, crinoid.kinematic_viscosity
        e_a = kin.axis
        e_r = np.stack([-e_a[..., 1], e_a[..., 0]], axis=-1)
        self.ua0 = np.einsum("fsc,fsc->fs", kin.velocity, e_a)
        self.ur0 = np.einsum("fsc,fsc->fs", kin.velocity, e_r)
        self.eay, self.ery = e_a[..., 1], e_r[..., 1]
        self.length = np.broadcast_to(crinoid.brachial_length, pose.shape)
        self.dia = np.where(pose, crinoid.brachial_diameter, crinoid.fused_diameter)
        self.n_frames = pose.shape[0]
        self._memo: dict[float, float] = {}
        self.n_pin = crinoid.pinnules_per_brachial
        self.pinnules = bool(self.n_pin and pose.any())
        self.thesis_z = opt.pinnule_z == "thesis"
        self.combined = opt.pinnule_normal == "combined"
        if self.pinnules:
            f, s = np.nonzero(pose)
            psi = crinoid.pinnule_angle
            self.cos, self.sin = np.cos(psi), np.sin(psi)
            self.pua0, self.pur0 = self.ua0[f, s], self.ur0[f, s]
            self.peay, self.pery = self.eay[f, s], self.ery[f, s]
            if pinnule_sums is None:
                pinnule_sums = PinnularCrossFlowSum(crinoid.pinnular_diameter,
                                                    crinoid.pinnular_length, self.rho, self.nu)
            # the flat-plate force is linear in d sqrt(l) (Eq 4.47): one cylinder of
            # "diameter" sum(d sqrt(l)) and unit length carries the pinnulars' sum
            axial = (crinoid.pinnular_diameter * np.sqrt(crinoid.pinnular_length)).sum(axis=1)
            self.axial_geometry = axial[s]
            self.cross_flow = pinnule_sums.rows(s)

    def __call__(self, speed: float) -> float:
        """Cycle mean of the arm's y-force [N] at swimming speed [m s-1] (Eq 4.58-4.62).

        Values are remembered: root finders evaluate their bracket ends again.
        """
        speed = float(speed)
        value = self._memo.get(speed)
        if value is None:
            if len(self._memo) > 256:
                self._memo.clear()
            value = self._memo[speed] = self._evaluate(speed)
        return value

    def _evaluate(self, speed: float) -> float:
        rho, nu = self.rho, self.nu
        ua = self.ua0 + speed * self.eay
        ur = self.ur0 + speed * self.ery
        fa = cylinder_axial_force(ua, self.dia, self.length, rho, nu)
        fr = cylinder_cross_flow_force(ur, self.dia, self.length, rho, nu)
        total = float((fa * self.eay + fr * self.ery).sum())
        if self.pinnules:
            pua = self.pua0 + speed * self.peay
            pur = self.pur0 + speed * self.pery
            u_pa = pua * self.cos
            u_pr = pua * self.sin
            urr = pur
            f_pa = cylinder_axial_force(u_pa, self.axial_geometry, 1.0, rho, nu)
            if self.combined:
                q = np.hypot(u_pr, urr)
                f_q = self.cross_flow(q)  # signed against +q
                safe = np.where(q > 0, q, 1.0)
                f_pr = f_q * u_pr / safe
                f_prr = f_q * urr / safe
            else:
                f_pr = self.cross_flow(u_pr)
                f_prr = self.cross_flow(urr)
            along = f_pa * self.cos + f_pr * self.sin
            radial = f_prr
            if self.thesis_z:
                radial = radial + (-f_pa * self.sin + f_pr * self.cos)
            total += self.n_pin * float((along * self.peay + radial * self.pery).sum())
        return total / self.n_frames
