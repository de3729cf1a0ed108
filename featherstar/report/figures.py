"""Locomotion figures of the thesis (Sec 5.2-5.6: Fig 5.7-5.9, 5.13, 5.16-5.17, 5.19).

Every figure has two functions:

``make_<name>_figure(...) -> matplotlib.figure.Figure``
    builds the figure from the analysis objects (nothing is written);
``plot_<name>(..., path) -> list[Path]``
    builds it and saves it as ``<path>.png`` and ``<path>.svg``.

Figures are plain :class:`matplotlib.figure.Figure` objects with an Agg canvas: no pyplot,
no global figure state, nothing to close. Files are written atomically (temporary file in
the target folder, then :func:`os.replace`); either both formats are written or neither.

Maps show the stroke cycle (time [s]) on the x-axis and the relative position along the arm
s/L (0 = base, 1 = tip) on the y-axis, as in the thesis; signed quantities use
``cmocean.cm.balance`` on a range symmetric about zero.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import cmocean
import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import QuadMesh
from matplotlib.colors import Colormap, Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .._typing import ArrayLike, BoolArray, FloatArray, PathLike
from ..io import atomic_path
from ..units import cot_cal_per_g_km

if TYPE_CHECKING:
    from ..kinematics import ArmKinematics
    from ..locomotion import SweepResult, SwimAnalysis

#: Resolution of the PNG files [dots per inch].
DPI = 150
#: File formats written by every ``plot_*`` function.
FORMATS = ("png", "svg")
#: A frame belongs to the power stroke when more than this share of the brachials has
#: unfolded pinnules (thesis Sec 5.2, Fig 5.7a, 5.9).
POWER_STROKE_SHARE = 0.4

#: Figure sizes [in] (width, height); the PNG is ``size * DPI`` pixels.
SIZES = {
    "arm_poses": (12.0, 6.0),
    "velocity_maps": (11.0, 8.0),
    "pinnule_state": (11.0, 6.0),
    "thrust": (11.0, 5.0),
    "joint_loads": (15.0, 4.8),
    "cot": (11.0, 4.8),
    "cot_mass": (7.5, 5.5),
}

#: File names (without suffix) written by :func:`locomotion_figures`.
FIGURE_NAMES = {
    "arm_poses": "fig5_7_arm_poses",
    "velocity_maps": "fig5_8_velocity_maps",
    "pinnule_state": "fig5_9_pinnule_state",
    "thrust": "fig5_13_thrust",
    "joint_loads": "fig5_16_17_joint_loads",
    "cot": "fig5_19_cot",
}

_CM_S = r"$\mathrm{cm\,s^{-1}}$"
_CM_S2 = r"$\mathrm{cm\,s^{-2}}$"
_ARM_AXIS = "Position along the arm s/L [-]"
_TIME_AXIS = "Time t [s]"


# ----------------------------------------------------------------------------- helpers


def _new_figure(name: str) -> Figure:
    fig = Figure(figsize=SIZES[name], dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _frame_times(kin: ArmKinematics) -> FloatArray:
    """Time of each frame [s] within the cycle."""
    return np.arange(kin.n_frames, dtype=np.float64) * kin.dt


def power_stroke_frames(analysis: SwimAnalysis) -> BoolArray:
    """Boolean (n_frames,): frames where more than 40 % of the brachials have unfolded pinnules."""
    pose = np.asarray(analysis.performance.forces.pose, dtype=bool)
    return pose.mean(axis=1) > POWER_STROKE_SHARE


def joint_positions(kin: ArmKinematics) -> FloatArray:
    """Relative position s/L of each segment's proximal joint (where the joint loads act)."""
    cum = np.cumsum(kin.length)
    return (cum - kin.length) / cum[-1]


def _symmetric_limit(values: ArrayLike) -> float:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    m = float(np.max(np.abs(v))) if v.size else 0.0
    return m if m > 0 else 1.0


def _map(ax: Axes, fig: Figure, t: FloatArray, s: FloatArray, values: ArrayLike, *, title: str,
         label: str, gid: str, cmap: Colormap | None = None) -> QuadMesh:
    """Time x arm-position map of *values* (n_frames, n_seg) on *ax*; returns the QuadMesh.

    The mesh holds ``values.T`` (arm position along rows) and carries the *gid*.
    """
    lim = _symmetric_limit(values)
    mesh = ax.pcolormesh(t, s, np.asarray(values, dtype=float).T, shading="nearest",
                         cmap=cmap or cmocean.cm.balance, vmin=-lim, vmax=lim,
                         rasterized=True)
    mesh.set_gid(gid)
    fig.colorbar(mesh, ax=ax, label=label)
    ax.set_xlabel(_TIME_AXIS)
    ax.set_ylabel(_ARM_AXIS)
    ax.set_title(title, loc="left")
    return mesh


def _mark_power_stroke(ax: Axes, t: FloatArray, power: BoolArray, dt: float) -> None:
    """Shade the power-stroke frames along the time axis (x)."""
    for i in np.flatnonzero(power):
        ax.axvspan(t[i] - dt / 2, t[i] + dt / 2, ymin=0.0, ymax=0.025, color="k", lw=0,
                   gid="power-stroke")
    if power.any():
        ax.set_xlabel(_TIME_AXIS + " (black bar: power stroke)")


def save_figure(fig: Figure, path: PathLike, formats: Sequence[str] = FORMATS, *,
                dpi: int = DPI) -> list[Path]:
    """Save *fig* as ``<path>.<fmt>`` for every format, atomically and all-or-nothing.

    Every format is first rendered into a temporary file next to its target; only when all
    of them succeeded are they renamed onto the targets. On any error nothing is left.

    Parameters
    ----------
    fig : Figure
    path : str or Path
        Output path stem (without suffix); the parent folder is created when missing.
    formats : sequence of str
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    list of Path
        The written files, in the order of *formats*.
    """
    stem = Path(path)
    targets = [stem.with_name(f"{stem.name}.{fmt}") for fmt in formats]
    engine = fig.get_layout_engine()
    try:
        with contextlib.ExitStack() as stack:
            temps = [stack.enter_context(atomic_path(p)) for p in targets]
            for i, (tmp, fmt) in enumerate(zip(temps, formats, strict=True)):
                fig.savefig(tmp, format=fmt, dpi=dpi)
                if i == 0 and engine is not None:
                    # the layout is done: keep it for the other formats (halves their time)
                    fig.set_layout_engine("none")
    finally:
        if engine is not None:
            fig.set_layout_engine(engine)
    return targets


# ----------------------------------------------------------------------------- Fig 5.7


def make_arm_poses_figure(analysis: SwimAnalysis) -> Figure:
    """Fig 5.7: (a) arm poses over the cycle, (b) angular velocity, (c) angular acceleration.

    Panel a draws the slicing points of every frame, coloured by time within the cycle
    (cyclic colour map); power-stroke frames (more than 40 % of the brachials with unfolded
    pinnules) are drawn thick. Panels b and c are time x arm-position maps.
    """
    kin = analysis.model.kinematics
    t = _frame_times(kin)
    s = kin.arm_position
    power = power_stroke_frames(analysis)
    fig = _new_figure("arm_poses")
    grid = fig.add_gridspec(2, 2, width_ratios=(1.0, 1.15))
    ax_a = fig.add_subplot(grid[:, 0])
    ax_b = fig.add_subplot(grid[0, 1])
    ax_c = fig.add_subplot(grid[1, 1])

    cmap = cmocean.cm.phase
    norm = Normalize(0.0, kin.period)
    pts = np.asarray(kin.slicing_points, dtype=float) * 100.0  # cm
    for i in range(kin.n_frames):
        ax_a.plot(pts[i, :, 0], pts[i, :, 1], color=cmap(norm(t[i])),
                  lw=2.6 if power[i] else 0.9, solid_capstyle="round",
                  zorder=3 if power[i] else 2, gid=f"pose-{i}")
    ax_a.plot([0.0], [0.0], "ko", ms=4, zorder=4)
    ax_a.set_aspect("equal", adjustable="datalim")
    ax_a.set_xlabel("Lateral x [cm]")
    ax_a.set_ylabel("Oral-aboral y [cm] (swimming direction +)")
    ax_a.set_title("a  Arm poses", loc="left")
    ax_a.grid(True, lw=0.3, alpha=0.5)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax_a, label=_TIME_AXIS,
                 location="bottom", shrink=0.8)
    ax_a.legend(handles=[Line2D([], [], color="0.3", lw=2.6, label="power stroke"),
                         Line2D([], [], color="0.3", lw=0.9, label="recovery stroke")],
                loc="best", fontsize="small")

    _map(ax_b, fig, t, s, kin.omega, title=r"b  Angular velocity $\omega$",
         label=r"$\omega$ [$\mathrm{rad\,s^{-1}}$]", gid="omega")
    _map(ax_c, fig, t, s, kin.alpha, title=r"c  Angular acceleration $\alpha$",
         label=r"$\alpha$ [$\mathrm{rad\,s^{-2}}$]", gid="alpha")
    for ax in (ax_b, ax_c):
        _mark_power_stroke(ax, t, power, kin.dt)
    return fig


def plot_arm_poses(analysis: SwimAnalysis, path: PathLike) -> list[Path]:
    """Write Fig 5.7 (arm poses, angular velocity and acceleration) to ``path.{png,svg}``."""
    return save_figure(make_arm_poses_figure(analysis), path)


# ----------------------------------------------------------------------------- Fig 5.8


def make_velocity_maps_figure(analysis: SwimAnalysis) -> Figure:
    """Fig 5.8: velocity and acceleration maps of the brachial centres.

    Panels a and b are the x- and y-velocity [cm s-1], panels c and d the x- and
    y-acceleration [cm s-2] of the brachial centres, as time x arm-position maps.
    """
    kin = analysis.model.kinematics
    t = _frame_times(kin)
    s = kin.arm_position
    power = power_stroke_frames(analysis)
    fig = _new_figure("velocity_maps")
    axes = fig.subplots(2, 2)
    v = np.asarray(kin.velocity) * 100.0
    a = np.asarray(kin.acceleration) * 100.0
    panels = [
        (v[..., 0], r"a  Lateral velocity $v_x$", r"$v_x$ [" + _CM_S + "]", "vx"),
        (v[..., 1], r"b  Oral-aboral velocity $v_y$", r"$v_y$ [" + _CM_S + "]", "vy"),
        (a[..., 0], r"c  Lateral acceleration $a_x$", r"$a_x$ [" + _CM_S2 + "]", "ax"),
        (a[..., 1], r"d  Oral-aboral acceleration $a_y$", r"$a_y$ [" + _CM_S2 + "]", "ay"),
    ]
    for ax, (values, title, label, gid) in zip(axes.flat, panels, strict=True):
        _map(ax, fig, t, s, values, title=title, label=label, gid=gid)
        _mark_power_stroke(ax, t, power, kin.dt)
    return fig


def plot_velocity_maps(analysis: SwimAnalysis, path: PathLike) -> list[Path]:
    """Write Fig 5.8 (linear velocity and acceleration maps) to ``path.{png,svg}``."""
    return save_figure(make_velocity_maps_figure(analysis), path)


# ----------------------------------------------------------------------------- Fig 5.9


def make_pinnule_state_figure(analysis: SwimAnalysis) -> Figure:
    """Fig 5.9: pinnule state over the cycle (a) and the power/recovery poses (b).

    Panel a follows the thesis: arm position (proximal left, distal right) on x, time on y;
    bold dots are unfolded pinnules, small grey dots folded ones; power-stroke frames are
    shaded. Panel b shows the arm in the power-stroke (thick) and recovery (thin) frames.
    """
    kin = analysis.model.kinematics
    t = _frame_times(kin)
    s = kin.arm_position
    pose = np.asarray(analysis.performance.forces.pose, dtype=bool)
    power = power_stroke_frames(analysis)
    fig = _new_figure("pinnule_state")
    ax_a, ax_b = fig.subplots(1, 2, width_ratios=(1.6, 1.0))

    T, S = np.meshgrid(t, s, indexing="ij")
    ax_a.scatter(S[~pose], T[~pose], s=2, color="0.75", lw=0, label="folded", gid="folded")
    ax_a.scatter(S[pose], T[pose], s=14, color="k", lw=0, label="unfolded", gid="unfolded")
    for frame in np.flatnonzero(power):
        ax_a.axhspan(t[frame] - kin.dt / 2, t[frame] + kin.dt / 2, color=cmocean.cm.amp(0.25),
                     alpha=0.35, lw=0, zorder=0)
    ax_a.set_xlim(0.0, 1.0)
    ax_a.set_ylim(t[-1] + kin.dt / 2, t[0] - kin.dt / 2)  # time runs downward
    ax_a.set_xlabel("Relative arm position s/L [-] (proximal → distal)")
    ax_a.set_ylabel(_TIME_AXIS)
    ax_a.set_title(f"a  Pinnule state (shaded: power stroke, > {POWER_STROKE_SHARE:.0%} "
                   "of brachials unfolded)", loc="left")
    ax_a.legend(loc="lower right", fontsize="small", markerscale=1.5)

    pts = np.asarray(kin.slicing_points, dtype=float) * 100.0
    for i in range(kin.n_frames):
        ax_b.plot(pts[i, :, 0], pts[i, :, 1],
                  color=cmocean.cm.amp(0.8) if power[i] else cmocean.cm.ice(0.45),
                  lw=2.0 if power[i] else 0.8, alpha=1.0 if power[i] else 0.7)
    ax_b.plot([0.0], [0.0], "ko", ms=4)
    ax_b.set_aspect("equal", adjustable="datalim")
    ax_b.set_xlabel("Lateral x [cm]")
    ax_b.set_ylabel("Oral-aboral y [cm]")
    ax_b.set_title("b  Power and recovery poses", loc="left")
    ax_b.legend(handles=[Line2D([], [], color=cmocean.cm.amp(0.8), lw=2.0, label="power"),
                         Line2D([], [], color=cmocean.cm.ice(0.45), lw=0.8, label="recovery")],
                fontsize="small")
    ax_b.grid(True, lw=0.3, alpha=0.5)
    return fig


def plot_pinnule_state(analysis: SwimAnalysis, path: PathLike) -> list[Path]:
    """Write Fig 5.9 (unfolded pinnules over the cycle) to ``path.{png,svg}``."""
    return save_figure(make_pinnule_state_figure(analysis), path)


# ----------------------------------------------------------------------------- Fig 5.13


def make_thrust_figure(analysis: SwimAnalysis) -> Figure:
    """Fig 5.13: thrust of every segment over the cycle and its cycle mean along the arm.

    (a) Thrust of every segment over the cycle [mN] (y-component of the brachial plus pinnule
    force at the vertical swimming speed), (b) its cycle mean along the arm; negative values
    are drag.
    """
    kin = analysis.model.kinematics
    t = _frame_times(kin)
    s = kin.arm_position
    thrust = np.asarray(analysis.performance.forces.thrust_per_segment, dtype=float) * 1e3
    mean = thrust.mean(axis=0)
    fig = _new_figure("thrust")
    ax_a, ax_b = fig.subplots(1, 2, width_ratios=(1.5, 1.0))
    _map(ax_a, fig, t, s, thrust, title="a  Thrust over the stroke cycle",
         label=r"Thrust $F_y$ [mN]", gid="thrust")
    _mark_power_stroke(ax_a, t, power_stroke_frames(analysis), kin.dt)

    ax_b.plot(s, mean, color=cmocean.cm.balance(0.9), lw=1.8, gid="cycle-mean-thrust",
              label="cycle mean")
    ax_b.fill_between(s, mean, 0.0, where=mean < 0, color=cmocean.cm.balance(0.15),
                      alpha=0.4, lw=0, label="drag (< 0)")
    ax_b.fill_between(s, mean, 0.0, where=mean >= 0, color=cmocean.cm.balance(0.85),
                      alpha=0.3, lw=0, label="thrust (> 0)")
    ax_b.axhline(0.0, color="k", lw=0.6)
    ax_b.set_xlim(0.0, 1.0)
    ax_b.set_xlabel(_ARM_AXIS)
    ax_b.set_ylabel(r"Mean thrust $\bar F_y$ [mN]")
    ax_b.set_title("b  Cycle-mean thrust along the arm", loc="left")
    ax_b.legend(fontsize="small")
    ax_b.grid(True, lw=0.3, alpha=0.5)
    return fig


def plot_thrust_distribution(analysis: SwimAnalysis, path: PathLike) -> list[Path]:
    """Write Fig 5.13 (thrust distribution over cycle and arm) to ``path.{png,svg}``."""
    return save_figure(make_thrust_figure(analysis), path)


# ----------------------------------------------------------------------------- Fig 5.16-5.17


def make_joint_loads_figure(analysis: SwimAnalysis) -> Figure:
    """Fig 5.16-5.17: joint reaction forces and joint moment over the cycle.

    Joint reaction x-force and y-force [mN] and joint moment [mN m] over the cycle; the y-axis
    is the position of each segment's proximal joint.
    """
    kin = analysis.model.kinematics
    t = _frame_times(kin)
    s = joint_positions(kin)
    loads = analysis.loads
    F = np.asarray(loads.force, dtype=float) * 1e3
    M = np.asarray(loads.moment, dtype=float) * 1e3
    power = power_stroke_frames(analysis)
    fig = _new_figure("joint_loads")
    axes = fig.subplots(1, 3)
    panels = [
        (F[..., 0], r"a  Lateral joint force $F_x$", r"$F_x$ [mN]", "Fx"),
        (F[..., 1], r"b  Oral-aboral joint force $F_y$", r"$F_y$ [mN]", "Fy"),
        (M, r"c  Joint moment $M$", r"$M$ [mN m] (counter-clockwise +)", "M"),
    ]
    for ax, (values, title, label, gid) in zip(axes, panels, strict=True):
        _map(ax, fig, t, s, values, title=title, label=label, gid=gid)
        ax.set_ylabel("Joint position along the arm s/L [-]")
        _mark_power_stroke(ax, t, power, kin.dt)
    return fig


def plot_joint_loads(analysis: SwimAnalysis, path: PathLike) -> list[Path]:
    """Write Fig 5.16-5.17 (joint forces and moments) to ``path.{png,svg}``."""
    return save_figure(make_joint_loads_figure(analysis), path)


# ----------------------------------------------------------------------------- Fig 5.19


def make_cot_figure(sweep: SweepResult) -> Figure:
    """Fig 5.19: cost of transport of a stroke-frequency sweep over the vertical speed v.

    (a) ln of the COT per time and body mass [cal g-1 h-1] with the fitted line
    ``ln(E/m) = a - ln m + b v`` (the SPEC §6 fit ``ln E = a + b v`` divided by the mass);
    (b) COT per distance [cal g-1 km-1] with the curve of the fit, the MRV (v_MRV) and the
    horizontal COT at u_MRV. Rows without a positive speed (no lift-off) are left out.
    """
    rows = sweep.table()
    mass_g = sweep.analyses[0].crinoid.mass_in_air * 1e3 if sweep.analyses else float("nan")
    v = np.array([r["v_mm_s"] for r in rows], dtype=float)
    E = np.array([r["energy_cal_h"] for r in rows], dtype=float)
    cot = np.array([r["cot_cal_g_km"] for r in rows], dtype=float)
    ok = np.isfinite(v) & (v > 0) & np.isfinite(E) & (E > 0)
    mrv = sweep.mrv

    fig = _new_figure("cot")
    ax_a, ax_b = fig.subplots(1, 2)
    dots = dict(color=cmocean.cm.thermal(0.25), ms=6, ls="none", marker="o")
    ax_a.plot(v[ok], np.log(E[ok] / mass_g), label="sweep", gid="ln-cot", **dots)
    ax_b.plot(v[ok], cot[ok], label=r"sweep (vertical, $E/v$)", gid="cot", **dots)

    if mrv is not None:
        hi = max(float(np.max(v[ok], initial=0.0)), mrv.v_mrv * 1e3) * 1.05
        lo = min(float(np.min(v[ok], initial=hi)), mrv.v_mrv * 1e3) * 0.9
        vv = np.linspace(max(lo, 1e-3), hi, 200)  # mm s-1
        ln_e = mrv.a + mrv.b * vv / 1e3
        ax_a.plot(vv, ln_e - np.log(mass_g), color="k", lw=1.2, gid="fit",
                  label=rf"fit $\ln E = a + b\,v$: $a$ = {mrv.a:.2f}, "
                        rf"$b$ = {mrv.b:.1f} s m$^{{-1}}$ (per gram: $-\ln m$)")
        ax_b.plot(vv, cot_cal_per_g_km(np.exp(ln_e), mass_g, vv / 1e3), color="k", lw=1.2,
                  gid="fit", label="fit")
        ax_b.plot([mrv.v_mrv * 1e3], [mrv.cot_vertical], marker="*", ms=14, ls="none",
                  color=cmocean.cm.amp(0.8), gid="mrv",
                  label=rf"$v_\mathrm{{MRV}}$ = {mrv.v_mrv * 1e3:.1f} mm s$^{{-1}}$, "
                        rf"{mrv.cot_vertical:.1f} cal g$^{{-1}}$ km$^{{-1}}$")
        ax_b.plot([mrv.u_mrv * 1e3], [mrv.cot_horizontal], marker="D", ms=8, ls="none",
                  color=cmocean.cm.deep(0.6), gid="u-mrv",
                  label=rf"$u_\mathrm{{MRV}}$ = {mrv.u_mrv * 1e3:.1f} mm s$^{{-1}}$, "
                        rf"{mrv.cot_horizontal:.1f} cal g$^{{-1}}$ km$^{{-1}}$")
        ax_b.axvline(mrv.v_mrv * 1e3, color=cmocean.cm.amp(0.8), lw=0.8, ls="--")
    else:
        ax_b.text(0.5, 0.9, "no MRV (fit failed)", transform=ax_b.transAxes, ha="center")

    ax_a.set_xlabel(r"Swimming speed $v$ [$\mathrm{mm\,s^{-1}}$]")
    ax_a.set_ylabel(r"$\ln$(COT [$\mathrm{cal\,g^{-1}\,h^{-1}}$])")
    ax_a.set_title("a  COT per time", loc="left")
    ax_b.set_xlabel(r"Swimming speed $v$, $u$ [$\mathrm{mm\,s^{-1}}$]")
    ax_b.set_ylabel(r"COT [$\mathrm{cal\,g^{-1}\,km^{-1}}$]")
    ax_b.set_title("b  COT per distance", loc="left")
    for ax in (ax_a, ax_b):
        ax.legend(fontsize="small")
        ax.grid(True, lw=0.3, alpha=0.5)
    return fig


def plot_cost_of_transport(sweep: SweepResult, path: PathLike) -> list[Path]:
    """Write Fig 5.19 (cost of transport over speed, MRV) to ``path.{png,svg}``."""
    return save_figure(make_cot_figure(sweep), path)


# ----------------------------------------------------------------------------- Fig 6.3


def make_cot_mass_figure(comparisons: dict, masses_g: tuple[float, float] = (0.1, 1e5)) -> Figure:
    """Fig 6.3 / Tab 6.1: cost of transport per distance against body mass, log-log.

    Lines: Videler (1993) ``COT = 1.1 m^-0.38`` J kg-1 m-1 (fish at their MRV) and Brett &
    Glass (1973) ``COT = 1.416 m^-0.25`` cal g-1 km-1 (sockeye salmon); points: our crinoid at
    its horizontal MRV for each stroke in *comparisons*, and the thesis's 21.3 cal g-1 km-1.

    Parameters
    ----------
    comparisons : dict
        Label -> :func:`featherstar.locomotion.swimmers.swimmer_comparison` result.
    masses_g : (float, float)
        Mass range of the lines [g].
    """
    from ..locomotion.swimmers import brett_glass_cot, videler_cot

    fig = _new_figure("cot_mass")
    ax = fig.subplots()
    m = np.geomspace(*masses_g, 200)
    ax.loglog(m, videler_cot(m / 1e3), color="k", lw=1.2, gid="videler",
              label=r"fish, Videler (1993): $1.1\,m^{-0.38}$ J kg$^{-1}$ m$^{-1}$")
    ax.loglog(m, brett_glass_cot(m), color="0.45", lw=1.2, ls="--", gid="brett-glass",
              label=r"sockeye salmon, Brett & Glass (1973): $1.416\,m^{-0.25}$")
    colours = [cmocean.cm.amp(0.8), cmocean.cm.deep(0.6), cmocean.cm.algae(0.7),
               cmocean.cm.thermal(0.5)]
    for k, (label, c) in enumerate(comparisons.items()):
        ax.loglog([c["mass_g"]], [c["crinoid"]["cot_cal_g_km"]], marker="o", ms=9, ls="none",
                  color=colours[k % len(colours)], gid=f"crinoid-{k}",
                  label=f"P. kerguelensis, {label} stroke: "
                        f"{c['crinoid']['cot_cal_g_km']:.1f} cal g$^{{-1}}$ km$^{{-1}}$")
    if comparisons:
        mass = next(iter(comparisons.values()))["mass_g"]
        ax.loglog([mass], [21.3], marker="*", ms=13, ls="none", color="k", gid="thesis",
                  label=r"P. kerguelensis, thesis Tab 6.1: 21.3 cal g$^{-1}$ km$^{-1}$")
        ax.loglog([mass], [float(videler_cot(mass / 1e3))], marker="s", ms=7, ls="none",
                  mfc="white", color="k", gid="fish",
                  label=f"fish of {mass:.2f} g: {float(videler_cot(mass / 1e3)):.2f}")
    ax.set_xlabel("Body mass m [g]")
    ax.set_ylabel(r"COT [$\mathrm{cal\,g^{-1}\,km^{-1}}$] (horizontal, at the MRV)")
    ax.set_title("Cost of transport against body mass (Sec 6.3, Fig 6.3)", loc="left")
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize="small")
    return fig


def plot_cot_mass(comparisons: dict, path: PathLike) -> list[Path]:
    """Write the COT-against-mass figure to ``path.{png,svg}``."""
    return save_figure(make_cot_mass_figure(comparisons), path)


# ----------------------------------------------------------------------------- all


def locomotion_figures(analysis: SwimAnalysis, sweep: SweepResult | None,
                       out_dir: PathLike) -> dict[str, list[Path]]:
    """Write all locomotion figures into *out_dir* (created when missing).

    Parameters
    ----------
    analysis : SwimAnalysis
        Analysis at the observed stroke frequency (Fig 5.7-5.9, 5.13, 5.16-5.17).
    sweep : SweepResult or None
        Stroke-frequency sweep (Fig 5.19); None skips that figure.
    out_dir : str or Path

    Returns
    -------
    dict
        File name stem (see :data:`FIGURE_NAMES`) -> written paths.
    """
    out = Path(out_dir)
    jobs: list[tuple[str, Callable[..., list[Path]], SwimAnalysis | SweepResult]] = [
        ("arm_poses", plot_arm_poses, analysis),
        ("velocity_maps", plot_velocity_maps, analysis),
        ("pinnule_state", plot_pinnule_state, analysis),
        ("thrust", plot_thrust_distribution, analysis),
        ("joint_loads", plot_joint_loads, analysis),
    ]
    if sweep is not None:
        jobs.append(("cot", plot_cost_of_transport, sweep))
    written = {}
    for key, func, data in jobs:
        name = FIGURE_NAMES[key]
        written[name] = func(data, out / name)
    return written
