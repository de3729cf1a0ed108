"""Against other swimmers (thesis Sec 6.3, Tab 6.1, Fig 6.3).

Our MRV next to a fish of the same mass from published allometries.

Allometries as the thesis uses them:

* Videler (1993): most efficient speed ``u_MRV = 0.47 m^0.17`` [m s-1] and cost of transport
  ``COT = 1.1 m^-0.38`` [J kg-1 m-1], m in kg (the thesis's 1.9 cal g-1 km-1 at 5.57 g is this
  COT in cal g-1 km-1);
* Brett & Glass (1973), sockeye salmon: ``COT = 1.416 m^-0.25`` [cal g-1 km-1], m in g
  (0.9 at 5.57 g);
* fish drag by Nesteruk et al. (2014) and Bilo & Nachtigall (1980), Eq 6.1-6.3:
  ``Re_v = u V^(1/3) / nu``, ``cd_v = 4.70 / sqrt(Re_v)``, ``D = c m u^2`` with
  ``c = cd_v V^(2/3) rho / (2 m)``, times 3 for an undulating body (Webb 1975); V from the mass
  at 1 g cm-3 as in the thesis.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..energetics import MRVResult
from ..errors import InputError
from ..performance.swimming import SwimmingModel
from ..units import CALORIE
from .chain import SweepResult

#: 1 J kg-1 m-1 in cal g-1 km-1.
J_PER_KG_M_IN_CAL_PER_G_KM = 1.0 / CALORIE
#: Drag of an undulating body over a rigid one (Webb 1975; thesis Sec 6.3).
UNDULATION_FACTOR = 3.0
#: Volume per mass of the comparison fish [m3 kg-1] (1 g cm-3, as the thesis assumes).
FISH_VOLUME_PER_MASS = 1e-3


def videler_mrv_speed(mass_kg: ArrayLike) -> FloatArray:
    """Most efficient (maximum range) swimming speed of a fish, ``0.47 m^0.17`` [m s-1].

    Videler (1993); thesis Sec 6.3. *mass_kg* [kg].
    """
    return 0.47 * np.asarray(mass_kg, dtype=float) ** 0.17


def videler_cot(mass_kg: ArrayLike) -> FloatArray:
    """Cost of transport of a fish at its MRV [cal g-1 km-1] (Videler 1993).

    Videler's ``1.1 m^-0.38`` is in J kg-1 m-1; returned in cal g-1 km-1 [= 1/4.1868 of the
    J kg-1 m-1 value]. *mass_kg* [kg].
    """
    return 1.1 * np.asarray(mass_kg, dtype=float) ** -0.38 * J_PER_KG_M_IN_CAL_PER_G_KM


def brett_glass_cot(mass_g: ArrayLike) -> FloatArray:
    """Cost of transport of sockeye salmon, ``1.416 m^-0.25`` [cal g-1 km-1].

    *mass_g* [g] (Brett & Glass 1973; thesis Sec 6.3).
    """
    return 1.416 * np.asarray(mass_g, dtype=float) ** -0.25


def fish_drag(mass_kg: float, speed: float, kinematic_viscosity: float, density: float,
              undulation: float = UNDULATION_FACTOR) -> float:
    """Drag of a swimming fish [N] (Eq 6.1-6.3; Nesteruk et al. 2014, Bilo & Nachtigall 1980).

    Parameters
    ----------
    mass_kg : float
        Body mass [kg]; the volume is ``mass * 1e-3`` m3 kg-1 (1 g cm-3).
    speed : float
        Swimming speed [m s-1].
    kinematic_viscosity : float
        [m2 s-1].
    density : float
        Water density [kg m-3].
    undulation : float
        Factor of an undulating over a rigid body (3, Webb 1975).
    """
    volume = mass_kg * FISH_VOLUME_PER_MASS
    re_v = speed * volume ** (1.0 / 3.0) / kinematic_viscosity
    cd_v = 4.70 / np.sqrt(re_v)
    c = cd_v * volume ** (2.0 / 3.0) * density / (2.0 * mass_kg)
    return float(undulation * c * mass_kg * speed**2)


def _mrv_of(sweep: SweepResult) -> MRVResult:
    if sweep.mrv is None:
        raise InputError("the sweep has no MRV (its energy does not rise with speed)",
                         variable="sweep", fix="sweep over stroke frequencies that swim")
    return sweep.mrv


def mrv_frame_rate(sweep: SweepResult) -> float:
    """Frame rate [s-1] at which the sweep's vertical speed equals v_MRV.

    By linear interpolation of v over fps.
    """
    rows = sweep.table()
    fps = np.array([r["fps"] for r in rows])
    v = np.array([r["v_mm_s"] for r in rows]) / 1e3
    ok = np.isfinite(v)
    return float(np.interp(_mrv_of(sweep).v_mrv, v[ok], fps[ok]))


def swimmer_comparison(model: SwimmingModel, sweep: SweepResult) -> dict:
    """Our MRV next to a fish of the same mass (Tab 6.1).

    Parameters
    ----------
    model : SwimmingModel
        The model of the sweep (its crinoid and kinematics).
    sweep : SweepResult
        :func:`~featherstar.locomotion.frequency_sweep` of *model*, with an MRV.

    Returns
    -------
    dict
        ``crinoid`` and ``fish`` rows (u_MRV [mm s-1], COT per distance [cal g-1 km-1] and per
        time [cal g-1 h-1], effective COT, drag at u_MRV and at the fish's speed [mN]) and the
        ``mass_g``, ``thrust_share_after_gravity`` and ``brett_glass_cot_cal_g_km``.
        Horizontal swimming as in the thesis (u_MRV, horizontal COT).
    """
    c = model.crinoid
    mass_kg = c.mass_in_air
    mrv = _mrv_of(sweep)
    f = mrv_frame_rate(sweep)
    at = replace(model, kinematics=model.kinematics.with_frame_rate(f))
    thrust = at.total_thrust()
    W = at.weight
    share = float(np.sqrt(max(1.0 - (W / thrust) ** 2, 0.0))) if thrust > 0 else float("nan")
    u = mrv.u_mrv
    cot_time = mrv.cot_horizontal * u * 3.6  # cal g-1 km-1 * km h-1
    u_fish = float(videler_mrv_speed(mass_kg))
    drag_fish_speed = thrust - at.arm_force(u_fish) + at.body_drag(u_fish)
    cot_fish = float(videler_cot(mass_kg))
    fish_d = fish_drag(mass_kg, u_fish, c.kinematic_viscosity, c.water_density)
    return {
        "mass_g": mass_kg * 1e3,
        "mrv_fps": f,
        "thrust_share_after_gravity": share,
        "crinoid": {"u_mrv_mm_s": u * 1e3, "cot_cal_g_km": mrv.cot_horizontal,
                    "cot_cal_g_h": cot_time, "cot_effective_cal_g_h": cot_time * share,
                    "drag_mN": thrust * share * 1e3,
                    "drag_at_fish_speed_mN": drag_fish_speed * 1e3},
        "fish": {"u_mrv_mm_s": u_fish * 1e3, "cot_cal_g_km": cot_fish,
                 "cot_cal_g_h": cot_fish * u_fish * 3.6, "cot_effective_cal_g_h": None,
                 "drag_mN": fish_d * 1e3, "drag_at_fish_speed_mN": fish_d * 1e3},
        "brett_glass_cot_cal_g_km": float(brett_glass_cot(mass_kg * 1e3)),
    }
