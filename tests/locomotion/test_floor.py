"""Every physical option costs at least the net work on the water / eta (issue 11 item 4);
the thesis's printed moment is the one switch allowed below it."""

import pytest

from featherstar.hydrodynamics import HydroOptions
from featherstar.locomotion import AnalysisOptions, analyse, build_model, load_stroke

PHYSICAL = {
    "default": AnalysisOptions(),
    "omega segment": AnalysisOptions(omega="segment"),
    "no added mass": AnalysisOptions(added_mass=False),
    "pinnule_z thesis": AnalysisOptions(hydro=HydroOptions(pinnule_z="thesis")),
    "pinnule_normal combined": AnalysisOptions(hydro=HydroOptions(pinnule_normal="combined")),
    "smooth_passes 1": AnalysisOptions(smooth_passes=1),
    "teos10": AnalysisOptions(seawater_method="teos10"),
}


@pytest.fixture(scope="module", params=["default", "speed-calibrated"])
def arm(request):
    return load_stroke(request.param)


@pytest.mark.parametrize("name", list(PHYSICAL))
def test_physical_options_stay_above_the_floor(arm, name):
    a = analyse(build_model(arm, options=PHYSICAL[name]))
    floor = a.fluid_work_energy_cal_h
    assert floor > 0
    # |sum M dw| <= sum |M dw|, up to the work-balance residual (SPEC §5, ~1 %)
    tol = 1 + 2 * abs(a.balance["residual"])
    assert a.energy_cal_h * tol >= floor
    assert a.energy_alt_cal_h * tol >= floor


def test_thesis_moment_breaks_the_work_balance(arm):
    cross = analyse(build_model(arm))
    th = analyse(build_model(arm, options=AnalysisOptions(moment="thesis")))
    assert abs(th.balance["residual"]) > 5 * abs(cross.balance["residual"])
    assert th.fluid_work_energy_cal_h == pytest.approx(cross.fluid_work_energy_cal_h)
