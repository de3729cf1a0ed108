"""The locomotion chain from tracked points to the MRV (thesis Sec 4.1-4.6, results 5.2-5.6).

Tracked points -> crinoid -> kinematics -> forces and speeds -> loads -> energy -> COT, and the
stroke-frequency sweep -> MRV.

This module is the one place that knows the order of the steps; the step packages below it
(:mod:`~featherstar.seawater`, :mod:`~featherstar.morphology`, :mod:`~featherstar.kinematics`,
:mod:`~featherstar.hydrodynamics`, :mod:`~featherstar.performance`,
:mod:`~featherstar.dynamics`, :mod:`~featherstar.energetics`) never import it. The steps:

1. **water** -- the species' ambient water, optionally with another seawater model
   (``seawater_method``; Sec 4.3.1, SPEC §1);
2. **crinoid** -- the virtual crinoid of the arm's mean spline length (Eq 4.30-4.31;
   ``pinnule_angle``, ``pinnules``, ``cirri_angle``; Sec 4.1, SPEC §2);
3. **kinematics** -- spline, slicing, smoothing, derivatives (``spline_smoothing``,
   ``smooth_passes``, ``fps``; Sec 4.2, SPEC §3);
4. **performance** -- blade-element forces, pinnule pose, T0, v, u, payload (``hydro``;
   Sec 4.3, SPEC §4);
5. **loads** -- inverse dynamics at the vertical speed (``added_mass``, ``moment``; Sec 4.4,
   SPEC §5);
6. **energy** -- joint power, energy per hour, COT and the work floor (``omega``; Sec 4.5-4.6,
   SPEC §5-§6);
7. **sweep** -- the cycle replayed at 6-15 fps and the MRV fit (Sec 4.6, Tab 4.4, 5.7;
   SPEC §6).

A user's tracks and the shipped reference strokes go down exactly the same path. Every field
of :class:`AnalysisOptions` is read by exactly one step; :func:`build_model` stores the options
on the model so that :func:`analyse` and :func:`frequency_sweep` honour them.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import get_args

import numpy as np

from .._typing import Moment, Omega, SeawaterMethod
from ..dynamics import MOMENT_MODELS, JointLoads, inverse_dynamics
from ..energetics import MRVResult, energy_per_hour, joint_power, maximum_range_velocity
from ..energetics.power import work_balance
from ..errors import InputError
from ..hydrodynamics import HydroOptions, ReynoldsStatistics, reynolds_statistics
from ..kinematics import TrackedArm, arm_kinematics, mean_arm_length
from ..morphology import Species, VirtualCrinoid, load_species, virtual_crinoid
from ..performance.swimming import SwimmingModel, SwimmingPerformance, swimming_performance
from ..units import GRAVITY, cot_cal_per_g_km, joule_per_s_to_cal_per_h

#: Frame rates of the stroke-frequency sweep (Tab 4.4).
SWEEP_FPS = tuple(range(6, 16))
OMEGA_MODELS = get_args(Omega)

#: The steps of the chain in the order they run (see the module docstring).
STEPS = ("water", "crinoid", "kinematics", "performance", "loads", "energy", "sweep")


@dataclass(frozen=True)
class AnalysisOptions:
    """Every switch of the locomotion chain (SPEC §1-§6); each is read by one step.

    Attributes
    ----------
    pinnule_angle : float or None
        Unfolded pinnule angle [deg] (step *crinoid*); None keeps the species value (67.1).
    pinnules : bool
        False models arms of bare brachials (Tab 5.5 "without"; step *crinoid*).
    omega : {"joint", "segment"}
        Angular velocity used for joint power (SPEC §5; step *energy*): ``"joint"``
        omega_i - omega_(i-1) (Winter 2009), ``"segment"`` the literal Eq 4.81.
    added_mass : bool
        Include added mass in the inverse dynamics (Eq 4.75-4.76; step *loads*).
    moment : {"cross", "thesis"}
        Moment of the joint reactions in Eq 4.71 (step *loads*): ``"cross"`` the true 2-D
        cross product r x R (SPEC §5, default); ``"thesis"`` Eq 4.71 as printed,
        ``R_x y + R_y x`` -- a reproduction device only: it is not a moment (it changes when
        the axes are rotated) and breaks the work balance.
    smooth_passes : int
        Circular moving-average passes (Eq 4.29, SPEC §3; step *kinematics*).
    spline_smoothing : float
        Relative P-spline penalty of the arm-curve fit (step *kinematics*).
    fps : float or None
        Replay frame rate [s-1] (step *kinematics*); None uses the recording's. The sweep
        replays at its own rates.
    cirri_angle : float or None
        Angle between the cirri and the oral-aboral axis [deg] (SPEC §2, 45; step *crinoid*);
        None keeps the species value.
    seawater_method : str or None
        ``"kuder2011"`` or ``"teos10"`` (SPEC §1; step *water*); None keeps the species' model.
    hydro : HydroOptions
        Hydrodynamic switches (pinnule_z, pinnule_normal, unfold_ratio; step *performance*).
    """

    pinnule_angle: float | None = None
    pinnules: bool = True
    omega: Omega = "joint"
    added_mass: bool = True
    moment: Moment = "cross"
    smooth_passes: int = 2
    spline_smoothing: float = 1e-4
    fps: float | None = None
    cirri_angle: float | None = None
    seawater_method: SeawaterMethod | None = None
    hydro: HydroOptions = field(default_factory=HydroOptions)

    def __post_init__(self) -> None:
        if self.omega not in OMEGA_MODELS:
            raise InputError(f"unknown value {self.omega!r}", variable="omega",
                             fix="use joint or segment")
        if self.moment not in MOMENT_MODELS:
            raise InputError(f"unknown value {self.moment!r}", variable="moment",
                             fix=f"use one of {', '.join(MOMENT_MODELS)}")
        if self.smooth_passes < 0:
            raise InputError("must not be negative", variable="smooth_passes")
        if not (np.isfinite(self.spline_smoothing) and self.spline_smoothing >= 0):
            raise InputError("must be a non-negative number", variable="spline_smoothing")


@dataclass(frozen=True, eq=False)
class LocomotionModel(SwimmingModel):
    """A :class:`~featherstar.performance.SwimmingModel` that remembers the chain's options.

    The later steps (loads, energy, sweep) honour them.
    """

    analysis_options: AnalysisOptions = field(default_factory=AnalysisOptions)


def chain_water(species: Species, options: AnalysisOptions) -> Species:
    """Step *water*: the species with the chosen seawater model (SPEC §1)."""
    if options.seawater_method is None:
        return species
    return replace(species, water=replace(species.water, method=options.seawater_method))


def build_model(arm: TrackedArm, species: Species | str | None = None,
                options: AnalysisOptions | None = None) -> LocomotionModel:
    """Steps *water*, *crinoid* and *kinematics*: the virtual crinoid with the arm's motion.

    The crinoid is built for the arm's mean spline length (Eq 4.30-4.31), so the brachial
    count and sizes follow the user's animal.

    Parameters
    ----------
    arm : TrackedArm
        Tracked points of one cycle [m].
    species : Species or str, optional
        Species preset name or TOML file (default P. kerguelensis).
    options : AnalysisOptions, optional
        Chain switches; stored on the model for :func:`analyse` and :func:`frequency_sweep`.
    """
    opt = options or AnalysisOptions()
    sp = species if isinstance(species, Species) else load_species(species)
    sp = chain_water(sp, opt)
    length = mean_arm_length(arm, smoothing=opt.spline_smoothing)
    crinoid = virtual_crinoid(sp, arm_length=length, pinnule_angle=opt.pinnule_angle,
                              pinnules=opt.pinnules, cirri_angle=opt.cirri_angle)
    kin = arm_kinematics(arm, crinoid.brachial_length, fps=opt.fps,
                         smooth_passes=opt.smooth_passes, smoothing=opt.spline_smoothing)
    return LocomotionModel(crinoid=crinoid, kinematics=kin, options=opt.hydro,
                           analysis_options=opt)


@dataclass(frozen=True)
class SwimAnalysis:
    """Result of one run of the chain (SI inside; :meth:`as_dict` gives reporting units)."""

    model: SwimmingModel
    performance: SwimmingPerformance
    loads: JointLoads
    power: np.ndarray  # (n_frames, n_joints) [W], with the chosen omega
    energy_cal_h: float
    energy_alt_cal_h: float  # with the other omega definition
    omega: Omega
    reynolds: ReynoldsStatistics
    balance: dict
    options: AnalysisOptions = field(default_factory=AnalysisOptions)

    @property
    def crinoid(self) -> VirtualCrinoid:
        """The virtual crinoid of the model."""
        return self.model.crinoid

    @property
    def cot_cal_g_km(self) -> float:
        """COT per distance at the vertical speed [cal g-1 km-1] (SPEC §6)."""
        v = self.performance.vertical_speed
        if not np.isfinite(v) or v <= 0:
            return float("nan")
        return float(cot_cal_per_g_km(self.energy_cal_h, self.crinoid.mass_in_air * 1e3, v))

    @property
    def fluid_work_energy_cal_h(self) -> float:
        """Metabolic equivalent of the net work done on the water and against gravity [cal h-1].

        ``arms * (-W_ext / T) / eta`` with W_ext the cycle work of the fluid and gravity forces on
        one arm (SPEC §5 balance): the least any joint-power definition can cost, since joint
        power counts positive and negative work alike.
        """
        kin = self.model.kinematics
        rate = -self.balance["external_work_J"] / kin.period
        return float(joule_per_s_to_cal_per_h(self.crinoid.arms * rate
                                              / self.crinoid.species.muscle_efficiency))

    @property
    def peak_base_moment(self) -> float:
        """Largest |moment| at the arm's base joint over the cycle [N m] (Sec 5.4)."""
        return float(np.abs(self.loads.moment[:, 0]).max())

    def as_dict(self) -> dict:
        """The results in reporting units (mN, mm s-1, g, cal h-1, cal g-1 km-1, Hz).

        Forces, speeds, payload, energy with both omega definitions, COT, the Reynolds
        statistics, the replay's frames and frequency, the mass, the work-balance residual
        and the fluid-work energy floor.
        """
        p = self.performance
        kin = self.model.kinematics
        return {
            "thrust_mN": p.total_thrust * 1e3,
            "arm_drag_mN": p.arm_drag * 1e3,
            "body_drag_mN": p.body_drag * 1e3,
            "weight_mN": p.weight * 1e3,
            "vertical_speed_mm_s": p.vertical_speed * 1e3,
            "horizontal_speed_mm_s": p.horizontal_speed * 1e3,
            "payload_g": p.payload * 1e3,
            "energy_cal_h": self.energy_cal_h,
            "cot_cal_g_km": self.cot_cal_g_km,
            "omega": self.omega,
            "energy_other_omega_cal_h": self.energy_alt_cal_h,
            "reynolds": {k: v for k, v in self.reynolds.items() if k != "n"},
            "frequency_hz": kin.frequency,
            "fps": kin.fps,
            "frames": kin.n_frames,
            "n_brachials": kin.n_segments,
            "mass_g": self.crinoid.mass_in_air * 1e3,
            "work_balance_residual": self.balance["residual"],
            "fluid_work_energy_cal_h": self.fluid_work_energy_cal_h,
        }


def model_options(model: SwimmingModel, **overrides: object) -> AnalysisOptions:
    """The chain options of *model*, with the *overrides* that are not None applied.

    A plain SwimmingModel (no stored options) gives the defaults with its hydrodynamic options.
    """
    base = getattr(model, "analysis_options", None) or AnalysisOptions(hydro=model.options)
    changes = {k: v for k, v in overrides.items() if v is not None}
    return replace(base, **changes) if changes else base


def analyse(model: SwimmingModel, *, omega: Omega | None = None, added_mass: bool | None = None,
            moment: Moment | None = None, guess: tuple[float, float] | None = None) -> SwimAnalysis:
    """Steps *performance*, *loads* and *energy* of one model (Sec 4.3-4.5).

    The options stored on the model by :func:`build_model` are honoured; *omega*,
    *added_mass* and *moment*, when given, override them. The inverse dynamics uses the fluid
    forces at the vertical swimming speed (zero speed when the crinoid cannot lift off).

    Parameters
    ----------
    model : SwimmingModel
        Usually from :func:`build_model`.
    omega : {"joint", "segment"}, optional
    added_mass : bool, optional
    moment : {"cross", "thesis"}, optional
    guess : (float, float), optional
        (v, u) [m s-1] to start the speed solvers.
    """
    opt = model_options(model, omega=omega, added_mass=added_mass, moment=moment)
    perf = swimming_performance(model, guess)
    forces = perf.forces
    loads = inverse_dynamics(model.kinematics, model.crinoid, forces.total, forces.pose,
                             added_mass_on=opt.added_mass, moment=opt.moment)
    other: Omega = "segment" if opt.omega == "joint" else "joint"
    power = joint_power(loads, model.kinematics, opt.omega)
    eta = model.crinoid.species.muscle_efficiency
    energy = energy_per_hour(power, model.crinoid.arms, eta)
    energy_alt = energy_per_hour(joint_power(loads, model.kinematics, other), model.crinoid.arms,
                                 eta)
    gravity = np.zeros_like(forces.total)
    gravity[..., 1] = -model.crinoid.density_excess * model.crinoid.segment_volume * GRAVITY
    balance = work_balance(loads, model.kinematics, forces.total, gravity)
    reynolds = reynolds_statistics(forces.reynolds)
    if reynolds["share_above_2000"] > 0:
        warnings.warn(f"{reynolds['share_above_2000']:.2%} of the segment-frames exceed Re 2000, "
                      "outside the laminar drag laws (Sec 4.3.3)", RuntimeWarning, stacklevel=2)
    return SwimAnalysis(model=model, performance=perf, loads=loads, power=power,
                        energy_cal_h=energy, energy_alt_cal_h=energy_alt, omega=opt.omega,
                        reynolds=reynolds, balance=balance, options=opt)


@dataclass(frozen=True)
class SweepResult:
    """Stroke-frequency sweep (Tab 5.7) and its MRV."""

    analyses: tuple[SwimAnalysis, ...]
    mrv: MRVResult | None

    def table(self) -> list[dict]:
        """The sweep as rows, one per analysis (frame rate).

        Columns: fps, frequency [Hz], v and u [mm s-1], E [cal h-1], COT [cal g-1 km-1],
        T0 [mN] and payload [g].
        """
        rows = []
        for a in self.analyses:
            kin = a.model.kinematics
            rows.append({"fps": kin.fps, "frequency_hz": kin.frequency,
                         "v_mm_s": a.performance.vertical_speed * 1e3,
                         "u_mm_s": a.performance.horizontal_speed * 1e3,
                         "energy_cal_h": a.energy_cal_h, "cot_cal_g_km": a.cot_cal_g_km,
                         "thrust_mN": a.performance.total_thrust * 1e3,
                         "payload_g": a.performance.payload * 1e3})
        return rows

    def as_dict(self) -> dict:
        """The MRV (:meth:`MRVResult.as_dict`, empty without an MRV) with the table as ``sweep``."""
        out = self.mrv.as_dict() if self.mrv is not None else {}
        out["sweep"] = self.table()
        return out


def frequency_sweep(model: SwimmingModel, fps_values: Sequence[float] = SWEEP_FPS, *,
                    omega: Omega | None = None, added_mass: bool | None = None,
                    moment: Moment | None = None) -> SweepResult:
    """Step *sweep*: replay the cycle at each frame rate and fit the MRV (Sec 4.6, Tab 4.4).

    The MRV fit is that of SPEC §6. The model's chain options are honoured (keywords override
    them).
    """
    opt = model_options(model, omega=omega, added_mass=added_mass, moment=moment)
    analyses = []
    guess = None
    for f in sorted(fps_values, reverse=True):  # warm-start each rate from the next faster one
        a = analyse(replace(model, kinematics=model.kinematics.with_frame_rate(f)),
                    omega=opt.omega, added_mass=opt.added_mass, moment=opt.moment, guess=guess)
        p = a.performance
        k = (f - 1) / f
        guess = (p.vertical_speed * k, p.horizontal_speed * k) if np.isfinite(
            p.vertical_speed) and np.isfinite(p.horizontal_speed) else None
        analyses.append(a)
    ordered = tuple(sorted(analyses, key=lambda a: a.model.kinematics.fps))
    v = np.array([a.performance.vertical_speed for a in ordered])
    u = np.array([a.performance.horizontal_speed for a in ordered])
    E = np.array([a.energy_cal_h for a in ordered])
    try:
        mrv = maximum_range_velocity(v, u, E, model.crinoid.mass_in_air * 1e3)
    except InputError:
        mrv = None
    return SweepResult(analyses=ordered, mrv=mrv)


#: Pinnule poses of the Tab 5.5 study: None = arms without pinnules, else angle [deg].
PINNULE_STUDY_ANGLES = (None, 20.0, 45.0, 67.0, 90.0)


def pinnule_angle_study(arm: TrackedArm, species: Species | str | None = None,
                        angles: Sequence[float | None] = PINNULE_STUDY_ANGLES,
                        options: AnalysisOptions | None = None) -> list[dict]:
    """Thrust, payload and vertical speed for several pinnule angles (Tab 5.5).

    Parameters
    ----------
    arm : TrackedArm
        Tracked stroke.
    species : Species or str, optional
    angles : sequence of float or None
        Pinnule angles [deg]; None models arms without pinnules.
    options : AnalysisOptions, optional
        Other switches (the pinnule fields are overridden).
    """
    base = options or AnalysisOptions()
    rows = []
    for angle in angles:
        opt = replace(base, pinnules=angle is not None, pinnule_angle=angle)
        perf = swimming_performance(build_model(arm, species, opt))
        rows.append({"pinnule_angle_deg": angle, "thrust_mN": perf.total_thrust * 1e3,
                     "payload_g": perf.payload * 1e3,
                     "vertical_speed_mm_s": perf.vertical_speed * 1e3})
    return rows


@dataclass(frozen=True)
class LocomotionChain:
    """The locomotion chain as one object (pvlib's ``ModelChain`` pattern).

    A species and the options of every step; :meth:`run` analyses one stroke, :meth:`sweep`
    adds the MRV.

    Examples
    --------
    >>> from featherstar.locomotion import LocomotionChain, AnalysisOptions, load_stroke
    >>> chain = LocomotionChain(options=AnalysisOptions(omega="segment"))
    >>> chain.run(load_stroke("default")).energy_cal_h  # doctest: +SKIP
    """

    species: Species | str | None = None
    options: AnalysisOptions = field(default_factory=AnalysisOptions)

    steps = STEPS

    def model(self, arm: TrackedArm) -> LocomotionModel:
        """Steps *water*, *crinoid*, *kinematics*."""
        return build_model(arm, self.species, self.options)

    def run(self, arm: TrackedArm) -> SwimAnalysis:
        """Steps *water* to *energy* for one stroke."""
        return analyse(self.model(arm))

    def sweep(self, arm: TrackedArm, fps_values: Sequence[float] = SWEEP_FPS) -> SweepResult:
        """All steps: the frequency sweep and its MRV."""
        return frequency_sweep(self.model(arm), fps_values)
