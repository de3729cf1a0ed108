"""The locomotion chain honours every option it is given (issue 10 item 3), one test each."""

import ast
import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import featherstar
from featherstar.hydrodynamics import HydroOptions
from featherstar.kinematics.reference_data import load_reference_tracks
from featherstar.locomotion import (
    STEPS,
    AnalysisOptions,
    LocomotionChain,
    analyse,
    build_model,
    frequency_sweep,
)


@pytest.fixture(scope="module")
def arm():
    return load_reference_tracks().arm()


@pytest.fixture(scope="module")
def base(arm):
    return analyse(build_model(arm))


def run(arm, **changes):
    return analyse(build_model(arm, options=AnalysisOptions(**changes)))


def test_omega_segment_gives_the_literal_eq_4_81_energy(arm, base):
    seg = run(arm, omega="segment")
    assert seg.omega == "segment"
    # the literal Eq 4.81 counts every joint moment times the whole arm's rotation
    assert seg.energy_cal_h > 5 * base.energy_cal_h
    assert seg.energy_cal_h == pytest.approx(base.energy_alt_cal_h, rel=1e-12)
    assert seg.energy_alt_cal_h == pytest.approx(base.energy_cal_h, rel=1e-12)
    assert seg.performance.vertical_speed == base.performance.vertical_speed


def test_added_mass_off_uses_the_mass_in_air(arm, base):
    off = run(arm, added_mass=False)
    c = off.crinoid
    m_air = c.organism_density * c.segment_volume
    np.testing.assert_allclose(off.loads.mass, np.broadcast_to(m_air, off.loads.mass.shape))
    assert np.all(base.loads.mass >= off.loads.mass) and np.any(base.loads.mass > off.loads.mass)
    assert off.energy_cal_h != base.energy_cal_h


def test_moment_thesis_breaks_the_work_balance(arm, base):
    th = run(arm, moment="thesis")
    assert abs(base.balance["residual"]) < 0.02
    assert abs(th.balance["residual"]) > 0.1
    assert th.performance.total_thrust == base.performance.total_thrust
    assert not np.allclose(th.loads.moment, base.loads.moment)


def test_pinnule_angle_lower_gives_less_thrust(arm, base):
    assert run(arm, pinnule_angle=45.0).performance.total_thrust < base.performance.total_thrust


def test_no_pinnules_cannot_lift_off(arm, base):
    bare = run(arm, pinnules=False)
    assert bare.crinoid.pinnules_per_brachial == 0
    assert bare.performance.total_thrust < bare.performance.weight
    assert np.isnan(bare.performance.vertical_speed)


def test_smooth_passes_fewer_keeps_sharper_accelerations(arm, base):
    one = run(arm, smooth_passes=1)
    assert one.model.kinematics.smooth_passes == 1
    assert (np.abs(one.model.kinematics.acceleration).max()
            > np.abs(base.model.kinematics.acceleration).max())


def test_spline_smoothing_stiffer_shortens_the_arm_curve(arm, base):
    stiff = run(arm, spline_smoothing=1.0)
    assert stiff.crinoid.arm_length < base.crinoid.arm_length


def test_fps_slower_replay_swims_slower(arm, base):
    slow = run(arm, fps=10.0)
    assert slow.model.kinematics.frequency == pytest.approx(10.0 / 29)
    assert slow.performance.vertical_speed < base.performance.vertical_speed


def test_cirri_across_the_flow_drag_more(arm, base):
    across = run(arm, cirri_angle=90.0)
    assert across.performance.body_drag > base.performance.body_drag
    assert across.performance.vertical_speed < base.performance.vertical_speed


def test_seawater_teos10_is_more_viscous_and_pushes_harder(arm, base):
    teos = run(arm, seawater_method="teos10")
    assert teos.crinoid.kinematic_viscosity > base.crinoid.kinematic_viscosity
    assert teos.performance.total_thrust > base.performance.total_thrust


def test_hydro_pinnule_z_thesis_adds_thrust(arm, base):
    z = run(arm, hydro=HydroOptions(pinnule_z="thesis"))
    assert z.performance.total_thrust > base.performance.total_thrust


def test_hydro_pinnule_normal_combined_adds_thrust(arm, base):
    c = run(arm, hydro=HydroOptions(pinnule_normal="combined"))
    assert c.performance.total_thrust > base.performance.total_thrust


def test_hydro_unfold_ratio_higher_unfolds_less(arm, base):
    strict = run(arm, hydro=HydroOptions(unfold_ratio=1.2))
    assert strict.performance.forces.pose.sum() < base.performance.forces.pose.sum()


#: Every option above has a test; adding a field without one fails here.
TESTED = {"omega", "added_mass", "moment", "pinnule_angle", "pinnules", "smooth_passes",
          "spline_smoothing", "fps", "cirri_angle", "seawater_method", "hydro",
          "hydro.pinnule_z", "hydro.pinnule_normal", "hydro.unfold_ratio"}


def test_every_option_has_a_test():
    names = {f.name for f in dataclasses.fields(AnalysisOptions)}
    names |= {f"hydro.{f.name}" for f in dataclasses.fields(HydroOptions)}
    assert names == TESTED


def test_sweep_honours_the_model_options(arm):
    joint = frequency_sweep(build_model(arm), (10, 15))
    seg = frequency_sweep(build_model(arm, options=AnalysisOptions(omega="segment")), (10, 15))
    assert all(a.omega == "segment" for a in seg.analyses)
    assert seg.analyses[-1].energy_cal_h == pytest.approx(joint.analyses[-1].energy_alt_cal_h)


def test_keywords_override_the_model_options(arm, base):
    model = build_model(arm, options=AnalysisOptions(omega="segment"))
    assert analyse(model, omega="joint").energy_cal_h == pytest.approx(base.energy_cal_h)


def test_chain_object_runs_the_same_steps(arm, base):
    chain = LocomotionChain(options=AnalysisOptions())
    assert chain.steps == STEPS
    ours, ref = chain.run(arm).as_dict(), base.as_dict()
    assert ours.keys() == ref.keys()
    for k in ("thrust_mN", "vertical_speed_mm_s", "energy_cal_h", "fluid_work_energy_cal_h"):
        assert ours[k] == pytest.approx(ref[k], rel=1e-12)


# ------------------------------------------------------------------ layering (issue 10 item 3)

PACKAGE = Path(featherstar.__file__).parent
#: Step packages: they must not import the chain, the report or the CLI.
STEP_PACKAGES = ("seawater", "morphology", "kinematics", "hydrodynamics", "performance",
                 "dynamics", "energetics", "tracking")
#: Backwards-compatible shims that forward old names to the chain (none: the graph is one way).
SHIMS: set = set()


def _imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            yield ("." * node.level) + mod
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names)


@pytest.mark.parametrize("package", STEP_PACKAGES)
def test_step_packages_do_not_import_upwards(package):
    bad = []
    for path in sorted((PACKAGE / package).rglob("*.py")):
        if str(path.relative_to(PACKAGE)) in SHIMS:
            continue
        for mod in _imports(path):
            top = mod.lstrip(".").split(".")[0] if mod.startswith("..") else (
                mod.split(".")[1] if mod.startswith("featherstar.") else "")
            if top in ("locomotion", "report", "cli"):
                bad.append(f"{path.relative_to(PACKAGE)} imports {mod}")
    assert not bad


def test_kinematics_does_not_need_the_hydrodynamics():
    code = ("import sys, featherstar.kinematics, featherstar.kinematics.reference, "
            "featherstar.kinematics.reference_data; "
            "assert 'featherstar.hydrodynamics' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=PACKAGE.parent)
