"""The shipped strokes and the stroke ensemble (issue 11 items 2-3)."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.kinematics import write_tracks
from featherstar.locomotion import (
    analyse,
    build_model,
    load_stroke,
    load_stroke_ensemble,
    stroke_label,
)
from featherstar.locomotion.ensemble import summarise_members
from featherstar.locomotion.strokes import stroke_parameters_path


def test_default_stroke_is_the_shipped_tracks_file():
    from featherstar.kinematics.reference_data import load_reference_tracks

    np.testing.assert_array_equal(load_stroke("default").xy, load_reference_tracks().arm().xy)
    np.testing.assert_array_equal(load_stroke(None).xy, load_stroke("default").xy)


def test_speed_calibrated_stroke_meets_t0_and_v15():
    a = analyse(build_model(load_stroke("speed-calibrated")))
    assert a.performance.total_thrust * 1e3 == pytest.approx(13.72, rel=0.03)
    assert a.performance.vertical_speed * 1e3 == pytest.approx(36.3, rel=0.03)


def test_stroke_from_files(tmp_path):
    arm = load_stroke(stroke_parameters_path("speed-calibrated"))
    np.testing.assert_allclose(arm.xy, load_stroke("speed-calibrated").xy)
    path = write_tracks(tmp_path / "mine.csv", [arm], fps=15.0)
    np.testing.assert_allclose(load_stroke(path).xy, arm.xy, atol=1e-9)
    assert stroke_label(path) == "mine.csv" and stroke_label("speed-calibrated") == \
        "speed-calibrated"
    with pytest.raises(InputError, match="not found"):
        load_stroke(tmp_path / "missing.csv")


def test_ensemble_members_meet_the_stated_criterion():
    ens = load_stroke_ensemble()
    assert len(ens) >= 2 and "descriptor misfit" in ens.criterion
    misfits = [i["descriptor_misfit"] for i in ens.info]
    assert max(misfits) <= 1.25 * min(misfits) + 1e-9
    for row in ens.info:
        assert row["thrust_mN"] == pytest.approx(13.72, rel=0.03)
        assert row["v_15fps_mm_s"] == pytest.approx(36.3, rel=0.03)
    # the chain agrees with the stored fit summary on the first member
    a = analyse(build_model(ens.arms()[0]))
    assert a.performance.vertical_speed * 1e3 == pytest.approx(ens.info[0]["v_15fps_mm_s"],
                                                               rel=0.02)


def test_bad_ensemble_file(tmp_path):
    p = tmp_path / "e.toml"
    p.write_text('criterion = "x"\n[[member]]\n[member.parameters]\ntheta_m = "a"\n')
    with pytest.raises(InputError, match=r"member\[0\]\.parameters\.theta_m: must be a number"):
        load_stroke_ensemble(p)


def test_summarise_gives_median_and_range_ignoring_nan():
    rows = [{"a": 1.0, "b": {"c": np.nan}, "s": "x"}, {"a": 3.0, "b": {"c": 2.0}, "s": "y"},
            {"a": 2.0, "b": {"c": 4.0}, "s": "z"}]
    out = summarise_members(rows)
    assert out["a"] == {"median": 2.0, "min": 1.0, "max": 3.0, "n": 3}
    assert out["b"]["c"] == {"median": 3.0, "min": 2.0, "max": 4.0, "n": 2}
    assert "s" not in out


def test_ensemble_mrv_does_not_depend_on_the_worker_count():
    """Members swept in two forked processes give the serial result, member for member."""
    from featherstar.locomotion import StrokeEnsemble, ensemble_mrv, load_stroke_ensemble

    ens = load_stroke_ensemble()
    pair = StrokeEnsemble(members=ens.members[:2], info=ens.info[:2], criterion=ens.criterion)
    serial = ensemble_mrv(pair, fps_values=(10.0, 15.0), workers=1)
    forked = ensemble_mrv(pair, fps_values=(10.0, 15.0), workers=2)
    assert serial["members"] == forked["members"] == 2
    assert forked == serial
