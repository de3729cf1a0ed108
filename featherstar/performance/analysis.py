"""The locomotion analysis: tracked points -> model -> speed, payload, energy, COT, MRV
(thesis Sec 4.2-4.6, results 5.2-5.6).

A user's own tracks and the shipped reference stroke go down exactly the same path:
:func:`build_model` (spline, slice, kinematics, virtual crinoid of the arm's mean length),
:func:`analyse` (hydrodynamics, speeds, inverse dynamics, energy) and :func:`frequency_sweep`
(Tab 5.7 and the MRV).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..dynamics import JointLoads, inverse_dynamics
from ..energetics import MRVResult, energy_per_hour, joint_power, maximum_range_velocity
from ..energetics.power import work_balance
from ..errors import InputError
from ..hydrodynamics import HydroOptions, reynolds_statistics
from ..kinematics import TrackedArm, arm_kinematics, mean_arm_length
from ..morphology import Species, VirtualCrinoid, load_species, virtual_crinoid
from ..units import GRAVITY, cot_cal_per_g_km, joule_per_s_to_cal_per_h
from .swimming import SwimmingModel, SwimmingPerformance, swimming_performance

#: Frame rates of the stroke-frequency sweep (Tab 4.4).
SWEEP_FPS = tuple(range(6, 16))


@dataclass(frozen=True)
class AnalysisOptions:
    """Every switch of the locomotion analysis (SPEC §2-§5).

    Attributes
    ----------
    pinnule_angle : float or None
        Unfolded pinnule angle [deg]; None keeps the species value (67.1).
    pinnules : bool
        False models arms of bare brachials (Tab 5.5 "without").
    omega : {"joint", "segment"}
        Angular velocity used for joint power (SPEC §5).
    added_mass : bool
        Include added mass in the inverse dynamics.
    smooth_passes : int
        Circular moving-average passes (SPEC §3).
    spline_smoothing : float
        Relative P-spline penalty of the arm-curve fit.
    fps : float or None
        Replay frame rate [s-1]; None uses the recording's.
    cirri_angle : float or None
        Angle between the cirri and the oral-aboral axis [deg]; None keeps the species value
        (SPEC §2 ``cirri_angle``, 45).
    seawater_method : str or None
        ``"kuder2011"`` or ``"teos10"`` (SPEC §1); None keeps the species' water model.
    hydro : HydroOptions
        Hydrodynamic switches (pinnule_z, pinnule_normal, unfold_ratio).
    """

    pinnule_angle: float | None = None
    pinnules: bool = True
    omega: str = "joint"
    added_mass: bool = True
    smooth_passes: int = 2
    spline_smoothing: float = 1e-4
    fps: float | None = None
    cirri_angle: float | None = None
    seawater_method: str | None = None
    hydro: HydroOptions = field(default_factory=HydroOptions)

    def __post_init__(self):
        if self.omega not in ("joint", "segment"):
            raise InputError(f"unknown value {self.omega!r}", variable="omega",
                             fix="use joint or segment")
        if self.smooth_passes < 0:
            raise InputError("must not be negative", variable="smooth_passes")


def build_model(arm: TrackedArm, species: Species | str | None = None,
                options: AnalysisOptions | None = None) -> SwimmingModel:
    """Virtual crinoid with the tracked arm's kinematics.

    The crinoid is built for the arm's mean spline length (Eq 4.30-4.31), so the brachial
    count and sizes follow the user's animal.
    """
    opt = options or AnalysisOptions()
    sp = species if isinstance(species, Species) else load_species(species)
    if opt.seawater_method is not None:
        sp = replace(sp, water=replace(sp.water, method=opt.seawater_method))
    length = mean_arm_length(arm, smoothing=opt.spline_smoothing)
    crinoid = virtual_crinoid(sp, arm_length=length, pinnule_angle=opt.pinnule_angle,
                              pinnules=opt.pinnules, cirri_angle=opt.cirri_angle)
    kin = arm_kinematics(arm, crinoid.brachial_length, fps=opt.fps,
                         smooth_passes=opt.smooth_passes, smoothing=opt.spline_smoothing)
    return SwimmingModel(crinoid=crinoid, kinematics=kin, options=opt.hydro)


@dataclass(frozen=True)
class SwimAnalysis:
    """Result of one locomotion analysis (SI inside; :meth:`as_dict` gives reporting units)."""

    model: SwimmingModel
    performance: SwimmingPerformance
    loads: JointLoads
    power: np.ndarray  # (n_frames, n_joints) [W], with the chosen omega
    energy_cal_h: float
    energy_alt_cal_h: float  # with the other omega definition
    omega: str
    reynolds: dict
    balance: dict

    @property
    def crinoid(self) -> VirtualCrinoid:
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
        return joule_per_s_to_cal_per_h(self.crinoid.arms * rate
                                        / self.crinoid.species.muscle_efficiency)

    def as_dict(self) -> dict:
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


def analyse(model: SwimmingModel, *, omega: str = "joint", added_mass: bool = True,
            guess: tuple[float, float] | None = None) -> SwimAnalysis:
    """Full analysis of one model: speeds and payload, inverse dynamics, energy (Sec 4.3-4.5).

    The inverse dynamics uses the fluid forces at the vertical swimming speed (zero speed when
    the crinoid cannot lift off). *guess* = (v, u) [m s-1] starts the speed solvers.
    """
    perf = swimming_performance(model, guess)
    forces = perf.forces
    loads = inverse_dynamics(model.kinematics, model.crinoid, forces.total, forces.pose,
                             added_mass_on=added_mass)
    other = "segment" if omega == "joint" else "joint"
    power = joint_power(loads, model.kinematics, omega)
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
                        energy_cal_h=energy, energy_alt_cal_h=energy_alt, omega=omega,
                        reynolds=reynolds, balance=balance)


@dataclass(frozen=True)
class SweepResult:
    """Stroke-frequency sweep (Tab 5.7) and its MRV."""

    analyses: tuple[SwimAnalysis, ...]
    mrv: MRVResult | None

    def table(self) -> list[dict]:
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
        out = self.mrv.as_dict() if self.mrv is not None else {}
        out["sweep"] = self.table()
        return out


def frequency_sweep(model: SwimmingModel, fps_values=SWEEP_FPS, *, omega: str = "joint",
                    added_mass: bool = True) -> SweepResult:
    """Replay the cycle at each frame rate (Sec 4.6, Tab 4.4) and fit the MRV (SPEC §6)."""
    analyses = []
    guess = None
    for f in sorted(fps_values, reverse=True):  # warm-start each rate from the next faster one
        a = analyse(SwimmingModel(model.crinoid, model.kinematics.with_frame_rate(f),
                                  model.options), omega=omega, added_mass=added_mass, guess=guess)
        p = a.performance
        k = (f - 1) / f
        guess = (p.vertical_speed * k, p.horizontal_speed * k) if np.isfinite(
            p.vertical_speed) and np.isfinite(p.horizontal_speed) else None
        analyses.append(a)
    analyses = tuple(sorted(analyses, key=lambda a: a.model.kinematics.fps))
    v = np.array([a.performance.vertical_speed for a in analyses])
    u = np.array([a.performance.horizontal_speed for a in analyses])
    E = np.array([a.energy_cal_h for a in analyses])
    try:
        mrv = maximum_range_velocity(v, u, E, model.crinoid.mass_in_air * 1e3)
    except InputError:
        mrv = None
    return SweepResult(analyses=analyses, mrv=mrv)


#: Pinnule poses of the Tab 5.5 study: None = arms without pinnules, else angle [deg].
PINNULE_STUDY_ANGLES = (None, 20.0, 45.0, 67.0, 90.0)


def pinnule_angle_study(arm: TrackedArm, species: Species | str | None = None,
                        angles=PINNULE_STUDY_ANGLES,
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
