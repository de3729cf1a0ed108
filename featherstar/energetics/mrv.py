"""Maximum range velocity from a stroke-frequency sweep (thesis Sec 4.6, 5.6, Tab 5.7; SPEC §6)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._typing import ArrayLike
from ..errors import InputError
from ..units import cot_cal_per_g_km


@dataclass(frozen=True)
class MRVResult:
    """MRV of a sweep: speeds [m s-1], energy [cal h-1], COT [cal g-1 km-1], fit coefficients."""

    v_mrv: float
    u_mrv: float
    energy_mrv: float
    cot_vertical: float
    cot_horizontal: float
    a: float
    b: float
    u_slope: float
    u_intercept: float
    discrete_min_index: int

    def as_dict(self) -> dict:
        """The MRV in reporting units (speeds [mm s-1], energy [cal h-1], COT [cal g-1 km-1]).

        Returns
        -------
        dict
            ``v_mrv_mm_s``, ``u_mrv_mm_s``, ``energy_mrv_cal_h``, the two COT, the fit
            coefficients (``fit``) and the index of the sweep row of least COT.
        """
        return {"v_mrv_mm_s": self.v_mrv * 1e3, "u_mrv_mm_s": self.u_mrv * 1e3,
                "energy_mrv_cal_h": self.energy_mrv,
                "cot_vertical_cal_g_km": self.cot_vertical,
                "cot_horizontal_cal_g_km": self.cot_horizontal,
                "fit": {"ln_E_intercept": self.a, "ln_E_slope_s_per_m": self.b,
                        "u_of_v_slope": self.u_slope, "u_of_v_intercept_mm_s":
                        self.u_intercept * 1e3},
                "discrete_min_index": self.discrete_min_index}


def maximum_range_velocity(v: ArrayLike, u: ArrayLike, energy: ArrayLike,
                           mass_g: float) -> MRVResult:
    """MRV by the exponential energy fit of SPEC §6.

    Fit ``ln E = a + b v`` by least squares; the cost per distance ``E / v`` is smallest at
    ``v_MRV = 1 / b`` where ``E_MRV = exp(a + 1)``; u at MRV from the least-squares line u(v).

    Parameters
    ----------
    v, u : array_like
        Vertical and horizontal speeds of the sweep [m s-1].
    energy : array_like
        Energy per hour [cal h-1].
    mass_g : float
        Body mass in air [g] (for COT per distance).

    Returns
    -------
    MRVResult

    Raises
    ------
    InputError
        Arrays of different shapes, fewer than two usable rows, or an energy that does not
        increase with speed.
    """
    v, u, E = (np.asarray(x, dtype=float) for x in (v, u, energy))
    if not (v.shape == u.shape == E.shape) or v.ndim != 1:
        raise InputError("v, u and E must be 1-D arrays of equal length", variable="sweep")
    ok = np.isfinite(v) & np.isfinite(u) & np.isfinite(E) & (v > 0) & (E > 0)
    if ok.sum() < 2:
        raise InputError("the MRV fit needs at least two rows with positive v and E",
                         variable="sweep", fix="check the sweep table")
    b, a = np.polyfit(v[ok], np.log(E[ok]), 1)
    if b <= 0:
        raise InputError("energy does not increase with speed; no MRV", variable="energy")
    us, ui = np.polyfit(v[ok], u[ok], 1)
    v_mrv = 1.0 / b
    e_mrv = float(np.exp(a + 1.0))
    u_mrv = us * v_mrv + ui
    cot = np.where(ok, E / np.where(ok, v, 1.0), np.inf)
    return MRVResult(v_mrv=float(v_mrv), u_mrv=float(u_mrv), energy_mrv=e_mrv,
                     cot_vertical=float(cot_cal_per_g_km(e_mrv, mass_g, v_mrv)),
                     cot_horizontal=float(cot_cal_per_g_km(e_mrv, mass_g, u_mrv)),
                     a=float(a), b=float(b), u_slope=float(us), u_intercept=float(ui),
                     discrete_min_index=int(np.argmin(cot)))
