"""Acceptance 8: the `track` CLI (frames, process, average) with CliRunner."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.track import app
from featherstar.kinematics import TrackedArm, positions_from_angles, read_tracks, write_tracks
from featherstar.tracking.deeplabcut import write_image_points
from featherstar.tracking.video import write_test_video

from .conftest import config_text
from .test_cycles import LENGTHS, phi_fn

runner = CliRunner()


def test_help_lists_commands():
    res = runner.invoke(app, ["--help"])
    assert res.exit_code == 0
    for cmd in ("frames", "process", "average"):
        assert cmd in res.stdout


def test_frames(tmp_path):
    video = write_test_video(tmp_path / "v.mp4", n_frames=45, fps=30.0)
    res = runner.invoke(app, ["frames", str(video), "--fps", "15", "--out", str(tmp_path / "f"),
                              "--figure", str(tmp_path / "f.png"), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["frames"] == 23 or out["frames"] == 22
    assert out["last_time_s"] == pytest.approx((out["frames"] - 1) / 15)
    assert (tmp_path / "f.png").is_file()


def test_frames_missing_video(tmp_path):
    res = runner.invoke(app, ["frames", str(tmp_path / "no.mp4"), "--out", str(tmp_path)])
    assert res.exit_code == 2
    assert "video file not found" in res.output


def test_process_image_points_and_errors(footage, tmp_path):
    pts = write_image_points(tmp_path / "pts.csv", footage.points)
    cam = tmp_path / "cam.toml"
    cam.write_text(config_text(footage.image_orientation_deg))
    out = tmp_path / "kin.csv"
    res = runner.invoke(app, ["process", str(pts), "--camera", str(cam), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "no points dropped" in res.output and "wrote" in res.output
    arm = read_tracks(out).arms["A"]
    assert np.abs(arm.xy - footage.truth["A"]).max() < 1e-4
    # thesis method from the command line
    res = runner.invoke(app, ["process", str(pts), "--camera", str(cam), "--out", str(out),
                              "--method", "thesis", "--json"])
    assert json.loads(res.stdout)["method"] == "thesis"
    # missing camera file / bad method
    res = runner.invoke(app, ["process", str(pts), "--camera", str(tmp_path / "x.toml"),
                              "--out", str(out)])
    assert res.exit_code == 2 and "camera configuration not found" in res.output
    res = runner.invoke(app, ["process", str(pts), "--camera", str(cam), "--out", str(out),
                              "--method", "magic"])
    assert res.exit_code == 2 and "rectification.method" in res.output


def test_process_missing_labels(footage, tmp_path):
    text = (tmp_path / "x").with_suffix(".csv")
    text.write_text("frame,label,x_px,y_px\n" + "".join(
        f"{f},A_{p},{600 + p},{300 + f}\n" for f in range(10) for p in range(5)))
    cam = tmp_path / "cam.toml"
    cam.write_text(config_text(0.0))
    res = runner.invoke(app, ["process", str(text), "--camera", str(cam), "--out",
                              str(tmp_path / "o.csv")])
    assert res.exit_code == 2
    assert "missing body (calyx centre, label 'body')" in res.output
    assert "laser dot (label 'laser1')" in res.output


def _write_cycles(tmp_path):
    paths = []
    for k, n in enumerate((27, 31)):
        S = positions_from_angles(phi_fn(np.arange(n) / n), LENGTHS)
        paths.append(write_tracks(tmp_path / f"org{k}.csv", [TrackedArm("A", np.arange(n), S,
                                                                        15.0)], fps=15))
    return paths


def test_average(tmp_path):
    paths = _write_cycles(tmp_path)
    out = tmp_path / "mean.csv"
    res = runner.invoke(app, ["average", *map(str, paths), "--out", str(out), "--no-cut",
                              "--figure", str(tmp_path / "avg.png"), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["n_cycles"] == 2 and rep["frames"] == 29
    assert rep["mean_period_s"] == pytest.approx(29 / 15)
    mean = read_tracks(out).arm()
    assert mean.n_frames == 29 and mean.xy.shape[1] == LENGTHS.size + 1
    assert (tmp_path / "avg.png").stat().st_size > 10_000


def test_average_with_performance(tmp_path):
    """The locomotion engine runs on every cycle and on the average; mean ± s.d. reported."""
    paths = _write_cycles(tmp_path)
    res = runner.invoke(app, ["average", *map(str, paths), "--out", str(tmp_path / "m.csv"),
                              "--no-cut", "--performance"])
    assert res.exit_code == 0, res.output
    assert "averaged kinematics vs cycles" in res.output and "thrust_mN" in res.output
    res = runner.invoke(app, ["average", *map(str, paths), "--out", str(tmp_path / "m.csv"),
                              "--no-cut", "--performance", "--json"])
    perf = json.loads(res.stdout)["performance"]
    assert len(perf["per_cycle"]) == 2
    assert {"mean", "sd"} <= set(perf["cycles"]["thrust_mN"])
    assert perf["average"]["thrust_mN"] > 0
