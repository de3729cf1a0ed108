"""The locomotion command-line contract."""

import json

import pytest
from typer.testing import CliRunner

from featherstar.cli.main import app

runner = CliRunner()


def run_json(*args):
    res = runner.invoke(app, [*args, "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_seawater_contract():
    out = run_json("seawater", "--temperature", "-1.84", "--pressure", "2.70",
                   "--salinity", "0.0344")
    assert set(out) == {"density", "dynamic_viscosity", "kinematic_viscosity"}
    assert round(out["density"], 2) == 1026.66
    assert f"{out['dynamic_viscosity']:.3e}" == "1.860e-03"
    assert f"{out['kinematic_viscosity']:.3e}" == "1.812e-06"


def test_morphology_contract():
    out = run_json("morphology", "--arm-length", "0.14")
    for key in ("volume_cm3", "mass_g", "weight_in_water_g", "n_brachials"):
        assert key in out
    assert out["n_brachials"] == 79


def test_swim_contract():
    out = run_json("swim")
    for key in ("thrust_mN", "arm_drag_mN", "body_drag_mN", "weight_mN", "vertical_speed_mm_s",
                "horizontal_speed_mm_s", "payload_g", "energy_cal_h", "cot_cal_g_km"):
        assert isinstance(out[key], float), key
    assert set(out["reynolds"]) >= {"mean", "max", "share_below_1", "share_below_20"}


def test_swim_without_pinnules_cannot_lift_off():
    out = run_json("swim", "--no-pinnules")
    assert out["vertical_speed_mm_s"] is None
    assert out["thrust_mN"] < 2.83


def test_mrv_table(tmp_path):
    v = [3.7, 7.6, 11.5, 15.2, 18.9, 22.5, 26.0, 29.4, 32.9, 36.3]
    u = [12.3, 18.5, 23.2, 27.3, 31.3, 34.8, 38.1, 41.4, 44.6, 47.8]
    E = [5.2, 6.9, 8.9, 11.2, 13.9, 17.0, 20.5, 24.4, 28.7, 33.6]
    f = [0.21, 0.24, 0.28, 0.31, 0.34, 0.38, 0.42, 0.45, 0.48, 0.52]
    path = tmp_path / "tab57.csv"
    path.write_text("frequency_hz,v_mm_s,u_mm_s,energy_cal_h\n" + "".join(
        f"{a},{b},{c},{d}\n" for a, b, c, d in zip(f, v, u, E, strict=True)))
    out = run_json("mrv", "--table", str(path), "--mass", "5.57")
    assert out["v_mrv_mm_s"] == pytest.approx(17.59, rel=0.005)
    assert out["u_mrv_mm_s"] == pytest.approx(28.96, rel=0.005)
    assert out["energy_mrv_cal_h"] == pytest.approx(12.35, rel=0.005)
    assert out["cot_vertical_cal_g_km"] == pytest.approx(35.0, rel=0.005)
    assert out["cot_horizontal_cal_g_km"] == pytest.approx(21.3, rel=0.005)
    assert len(out["sweep"]) == 10
    assert set(out["sweep"][0]) >= {"frequency_hz", "v_mm_s", "u_mm_s", "energy_cal_h",
                                    "cot_cal_g_km"}


def _bad(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def _rows(frames, n=5):
    return "".join(f"{f},A,{k},{0.01 * k},{0.001 * f}\n" for f in frames for k in range(n))


@pytest.mark.parametrize("text, needle", [
    (None, "not found"),
    ("# fps: 15\nframe,arm,x_m,y_m\n0,A,0,0\n", "missing column"),
    ("# fps: 15\nframe,arm,point,x_m,y_m\n" + _rows(range(10)).replace("0.02,0.003", "nan,0.003"),
     "NaN"),
    ("# fps: 15\nframe,arm,point,x_m,y_m\n" + _rows([0, 2, 1, 3, 4, 5, 6, 7, 8]), "monotonic"),
    ("# fps: 15\nframe,arm,point,x_m,y_m\n" + _rows(range(6)), "too short"),
])
def test_bad_tracks_exit_with_one_line(tmp_path, text, needle):
    path = tmp_path / "missing.csv" if text is None else _bad(tmp_path, "t.csv", text)
    res = runner.invoke(app, ["swim", "--tracks", str(path), "--json"])
    assert res.exit_code != 0
    err = res.stderr.strip()
    assert needle in err
    assert len(err.splitlines()) == 1
    assert "Traceback" not in res.output + err


def test_bad_table_and_seawater(tmp_path):
    res = runner.invoke(app, ["mrv", "--table", str(_bad(tmp_path, "x.csv", "a,b\n1,2\n"))])
    assert res.exit_code != 0 and "missing column" in res.stderr
    res = runner.invoke(app, ["seawater", "--temperature", "55"])
    assert res.exit_code != 0 and "temperature" in res.stderr


def test_swim_switches_reach_the_model():
    base = run_json("swim")
    cirri = run_json("swim", "--cirri-angle", "80")
    teos = run_json("swim", "--seawater-method", "teos10")
    assert cirri["body_drag_mN"] != pytest.approx(base["body_drag_mN"], rel=1e-3)
    assert teos["thrust_mN"] > base["thrust_mN"]  # denser, more viscous water
    res = runner.invoke(app, ["swim", "--seawater-method", "nope"])
    assert res.exit_code != 0 and "method" in res.stderr


def test_swim_and_mrv_with_the_speed_calibrated_stroke_print_the_same_keys():
    base = run_json("swim")
    cal = run_json("swim", "--stroke", "speed-calibrated")
    assert set(cal) == set(base)
    assert cal["vertical_speed_mm_s"] > base["vertical_speed_mm_s"]
    assert cal["thrust_mN"] == pytest.approx(13.72, rel=0.03)
    assert cal["vertical_speed_mm_s"] == pytest.approx(36.3, rel=0.03)


@pytest.mark.slow
def test_mrv_with_the_speed_calibrated_stroke_prints_the_same_keys():
    base, cal = run_json("mrv"), run_json("mrv", "--stroke", "speed-calibrated")
    assert set(cal) == set(base)
    assert set(cal["sweep"][0]) == set(base["sweep"][0])


def test_stroke_file_and_unknown_stroke(tmp_path):
    from featherstar.locomotion.strokes import stroke_parameters_path

    toml = run_json("swim", "--stroke", str(stroke_parameters_path("speed-calibrated")))
    assert toml["vertical_speed_mm_s"] == pytest.approx(
        run_json("swim", "--stroke", "speed-calibrated")["vertical_speed_mm_s"], rel=1e-9)
    res = runner.invoke(app, ["swim", "--stroke", "fast", "--json"])
    assert res.exit_code == 2 and "not found" in res.output


def test_swim_moment_thesis_changes_energy_not_speed():
    a, b = run_json("swim"), run_json("swim", "--moment", "thesis")
    assert a["vertical_speed_mm_s"] == b["vertical_speed_mm_s"]
    assert a["energy_cal_h"] != b["energy_cal_h"]
    assert abs(b["work_balance_residual"]) > 0.1


def test_swim_stroke_ensemble_reports_median_and_range():
    out = run_json("swim", "--stroke-ensemble")
    assert out["members"] >= 2
    t = out["thrust_mN"]
    assert t["min"] <= t["median"] <= t["max"]
    assert t["min"] == pytest.approx(13.72, rel=0.035) and t["max"] == pytest.approx(13.72,
                                                                                      rel=0.035)
    e = out["energy_cal_h"]
    assert e["max"] > e["min"]  # the data do not pin the energy down
    assert set(out["reynolds"]) >= {"mean", "share_below_1"}


@pytest.mark.slow
def test_mrv_writes_the_performance_table_into_a_species_file(tmp_path):
    from featherstar.morphology import load_species

    out_file = tmp_path / "pk.toml"
    out = run_json("mrv", "--stroke", "speed-calibrated", "--write-performance", str(out_file),
                   "--stroke-ensemble")
    sp = load_species(out_file)
    assert sp.swim_speed == pytest.approx(out["v_mrv_mm_s"] / 1e3, rel=1e-12)
    assert sp.swim_cost == pytest.approx(out["energy_mrv_cal_h"], rel=1e-12)
    assert sp.performance.stroke == "speed-calibrated"
    lo, hi = sp.performance.swim_speed_range
    assert lo <= hi and lo > 0
    assert out["performance"]["file"] == str(out_file)


def test_swimmers_reproduces_the_fish_of_tab_6_1(tmp_path):
    out = run_json("swimmers", "--figure", str(tmp_path / "cot"))
    fish = out["fish"]
    assert fish["u_mrv_mm_s"] == pytest.approx(195, rel=0.01)  # thesis 194.5 at 5.57 g
    assert fish["cot_cal_g_km"] == pytest.approx(1.9, rel=0.02)
    assert out["brett_glass_cot_cal_g_km"] == pytest.approx(0.92, rel=0.02)
    assert 0 < out["thrust_share_after_gravity"] < 1
    assert (tmp_path / "cot.png").stat().st_size > 10_000
