"""Acceptance 1: frames from a synthetic video, count and timestamps."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.tracking.video import extract_frames, probe_video, write_test_video


@pytest.fixture(scope="module")
def video(tmp_path_factory):
    return write_test_video(tmp_path_factory.mktemp("v") / "clip.mp4", n_frames=60, fps=30.0)


def test_probe(video):
    info = probe_video(video)
    assert info.fps == pytest.approx(30.0)
    assert info.n_frames == 60
    assert info.duration == pytest.approx(2.0, abs=0.05)
    assert info.size == (64, 48)


def test_extract_count_and_times(video, tmp_path):
    seq = extract_frames(video, tmp_path / "f", fps=15, progress=False)
    assert seq.n_frames == 30
    np.testing.assert_allclose(seq.times, np.arange(30) / 15)
    rows = (tmp_path / "f" / "frames.csv").read_text().splitlines()
    assert rows[0] == "frame,time_s,file" and len(rows) == 31
    assert rows[2].startswith("1,0.066667,frame_00001.png")


def test_extract_resizes_and_shows_progress(video, tmp_path):
    import matplotlib.image as mpimg

    seq = extract_frames(video, tmp_path / "g", fps=10, size=(32, 24), progress=True)
    assert seq.n_frames == 20
    assert mpimg.imread(seq.paths[0]).shape[:2] == (24, 32)   # rows, columns


def test_missing_video(tmp_path):
    with pytest.raises(InputError, match="not found"):
        extract_frames(tmp_path / "none.mp4", tmp_path)
    with pytest.raises(InputError, match="positive"):
        path = write_test_video(tmp_path / "x.mp4", n_frames=4)
        extract_frames(path, tmp_path / "o", fps=0)
