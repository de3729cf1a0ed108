"""Benchmark of `track process`: 150 frames x 6 arms x 20 points must take under 1 s."""

import pytest

from featherstar.tracking.camera import Camera
from featherstar.tracking.pipeline import TrackConfig, process_points, write_result
from featherstar.tracking.synthetic import make_footage, to_deeplabcut_frame


@pytest.fixture(scope="module")
def dlc_file(tmp_path_factory):
    cam = Camera(pitch_deg=-44.0, roll_deg=1.0)
    fo = make_footage(cam, arms=("A", "B"), oblique=("C", "D", "E", "F"), n_frames=150,
                      n_points=20, noise_px=0.2)
    path = tmp_path_factory.mktemp("bench") / "clipDLC.csv"
    to_deeplabcut_frame(fo.points).to_csv(path)
    return path


def test_process_150x6x20(benchmark, dlc_file, tmp_path):
    cfg = TrackConfig(raw={"camera": {"pitch_deg": -44.0, "roll_deg": 1.0},
                           "laser": {"reference_frame": 75}, "organism": {"axis_label": "aboral"},
                           "scale": {"regression": "fit"}})
    out = tmp_path / "kin.csv"

    def run():
        res = process_points(dlc_file, cfg)
        write_result(res, out)
        return res

    res = benchmark(run)
    assert len(res.arms) == 6 and res.arms["A"].xy.shape == (150, 20, 2)
    assert benchmark.stats.stats.mean < 1.0
