"""Issue 17, item 6: every reader validates values; ffmpeg takes any output folder name."""

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError
from featherstar.tracking.deeplabcut import read_points_file
from featherstar.tracking.pipeline import load_config
from featherstar.tracking.video import ffmpeg_summary, write_test_video


def _error(args) -> str:
    result = CliRunner().invoke(app, [str(a) for a in args])
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2, result.output
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert "internal error" not in lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def world():
    return synthetic_environment(resolution=100_000.0, half_width=500_000.0)


@pytest.mark.parametrize("command", ["info", "plot"])
@pytest.mark.parametrize("variable, value", [("depth", np.nan), ("current_x", np.inf)])
def test_env_info_and_plot_check_values_like_disperse(world, tmp_path, command, variable,
                                                     value):
    bad = world.copy()
    bad[variable] = bad[variable].copy(data=np.full(bad[variable].shape, value))
    path = tmp_path / "bad.nc"
    bad.to_netcdf(path)
    line = _error(["env", command, path])
    assert f"{variable}:" in line and "NaN or infinite" in line
    assert not (tmp_path / "bad_maps").exists()


def test_env_synthetic_refuses_a_resolution_over_the_half_width(tmp_path):
    line = _error(["env", "synthetic", "--out", tmp_path / "e.nc", "--resolution", "600000",
                   "--half-width", "500000"])
    assert "resolution" in line and "half-width" in line
    assert not (tmp_path / "e.nc").exists()


@pytest.mark.parametrize("size", ["0x0", "-5x10", "10x0", "99999x10"])
def test_track_frames_refuses_a_null_or_negative_size(tmp_path, size):
    video = write_test_video(tmp_path / "v.mp4", n_frames=4)
    assert "--size" in _error(["track", "frames", video, "--out", tmp_path / "f",
                               "--size", size, "--no-progress"])


@pytest.mark.parametrize("name", ["-x", "a%d", "b%05d%%"])
def test_track_frames_writes_into_folders_named_like_options_or_patterns(tmp_path, name,
                                                                        monkeypatch):
    video = write_test_video(tmp_path / "v.mp4", n_frames=6)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["track", "frames", str(video), "--out", f"./{name}",
                                      "--no-progress"])
    assert result.exit_code == 0, result.output
    frames = sorted(p.name for p in (tmp_path / name).glob("frame_*.png"))
    assert frames and frames[0] == "frame_00000.png"


def test_camera_files_empty_or_with_a_bad_pattern_are_refused(tmp_path):
    empty = tmp_path / "empty.toml"
    empty.write_text("", encoding="utf-8")
    with pytest.raises(InputError, match="camera configuration is empty"):
        load_config(empty)
    regex = tmp_path / "regex.toml"
    regex.write_text("[labels]\narm_pattern = '^(?P<arm>[A-Z]'\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"labels\.arm_pattern: not a regular expression"):
        load_config(regex)
    groups = tmp_path / "groups.toml"
    groups.write_text("[labels]\narm_pattern = '^arm[A-Z]\\d+$'\n", encoding="utf-8")
    with pytest.raises(InputError, match="named groups"):
        load_config(groups)
    folder = tmp_path / "dir.toml"
    folder.mkdir()
    with pytest.raises(InputError, match="is a folder"):
        load_config(folder)


def test_an_individual_of_a_file_without_individuals_is_refused(tmp_path):
    points = tmp_path / "p.csv"
    points.write_text("frame,label,x,y,likelihood\n0,body,1,2,1\n", encoding="utf-8")
    with pytest.raises(InputError, match="--individual: an image-points CSV has no "
                                         "individuals"):
        read_points_file(points, individual="fish")


def test_ffmpeg_output_is_summarised_in_one_line():
    err = ("[mp4 @ 0x55] moov atom not found\n"
           "/very/long/path/v.mp4: Invalid data found when processing input\n")
    assert ffmpeg_summary(err) == "/very/long/path/v.mp4: Invalid data found when processing input"
    assert ffmpeg_summary("") == "no message"
    long = ffmpeg_summary("x" * 500)
    assert len(long) == 160 and long.endswith("...")
