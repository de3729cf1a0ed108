"""Tracked-points files: round trip and every bad-input path."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.kinematics import TrackedArm, read_tracks, write_tracks


def _arm(n_frames=10, n_points=6, name="A"):
    t = np.arange(n_frames)[:, None]
    s = np.linspace(0, 0.1, n_points)[None, :]
    xy = np.stack([s * np.cos(0.1 * t), s * np.sin(0.1 * t)], axis=-1)
    return TrackedArm(arm=name, frames=np.arange(n_frames), xy=xy, fps=15.0)


def test_round_trip(tmp_path):
    a, b = _arm(name="A"), _arm(12, 5, name="B")
    path = write_tracks(tmp_path / "t.csv", [a, b], fps=15)
    pts = read_tracks(path)
    assert list(pts.arms) == ["A", "B"]
    np.testing.assert_allclose(pts.arm("A").xy, a.xy, atol=1e-9)
    np.testing.assert_allclose(pts.arm("B").xy, b.xy, atol=1e-9)
    assert pts.arm("A").fps == 15.0
    assert pts.arm("A").period == pytest.approx(10 / 15)


def test_sidecar_toml_and_override(tmp_path):
    path = write_tracks(tmp_path / "t.csv", [_arm()], fps=15)
    text = "\n".join(ln for ln in path.read_text().splitlines() if not ln.startswith("# fps"))
    path.write_text(text + "\n")
    with pytest.raises(InputError, match="frame rate"):
        read_tracks(path)
    (tmp_path / "t.toml").write_text("fps = 12.5\narm = 'A'\n")
    assert read_tracks(path).arm().fps == 12.5
    assert read_tracks(path, fps=30).arm().fps == 30


def test_variable_point_counts_are_padded(tmp_path):
    path = write_tracks(tmp_path / "t.csv", [_arm(10, 6)], fps=15)
    lines = path.read_text().splitlines()
    lines = [ln for ln in lines if not ln.startswith("3,A,5,")]  # drop the last point of frame 3
    path.write_text("\n".join(lines) + "\n")
    arm = read_tracks(path).arm()
    assert arm.xy.shape == (10, 6, 2)
    assert np.isnan(arm.xy[3, 5]).all() and np.isfinite(arm.xy[4, 5]).all()


def _write(tmp_path, body, header="# fps: 15\n"):
    p = tmp_path / "bad.csv"
    p.write_text(header + body)
    return p


def _rows(frames, n_points=5):
    return "".join(f"{f},A,{k},{0.01 * k},{0.001 * f}\n" for f in frames for k in range(n_points))


@pytest.mark.parametrize("body, match", [
    ("frame,arm,point,x_m\n0,A,0,0.1\n", "missing column"),
    ("frame,arm,point,x_m,y_m\n" + _rows(range(10)).replace("3,A,2,0.02,0.003", "3,A,2,nan,0.003"),
     "NaN"),
    ("frame,arm,point,x_m,y_m\n" + _rows([0, 1, 2, 4, 3, 5, 6, 7, 8, 9]), "monotonic"),
    ("frame,arm,point,x_m,y_m\n" + _rows(range(5)), "too short"),
    ("frame,arm,point,x_m,y_m\n" + _rows(range(10), 3), "at least 4"),
    ("frame,arm,point,x_m,y_m\n0,A,zero,0.1,0.2\n", "unreadable"),
])
def test_bad_files(tmp_path, body, match):
    p = _write(tmp_path, body)
    with pytest.raises(InputError, match=match) as exc:
        read_tracks(p)
    assert "bad.csv" in str(exc.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_tracks(tmp_path / "nope.csv")


def test_unknown_arm(tmp_path):
    path = write_tracks(tmp_path / "t.csv", [_arm()], fps=15)
    with pytest.raises(InputError, match="no arm"):
        read_tracks(path, arm="Z")
