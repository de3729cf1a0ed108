"""Acceptance 2/4: DeepLabCut CSV/HDF5 input, likelihood report, missing body/laser failure."""

import numpy as np
import pytest

from featherstar.errors import InputError
from featherstar.tracking.deeplabcut import (
    ImagePoints,
    filter_likelihood,
    read_deeplabcut,
    read_image_points,
    read_points_file,
    split_labels,
    write_image_points,
)
from featherstar.tracking.pipeline import fill_gaps, process_points
from featherstar.tracking.synthetic import to_deeplabcut_frame

from .conftest import config_text


def _with_low(points, rng):
    lik = points.likelihood.copy()
    j = points.labels.index("A_7")
    lik[[3, 4, 20], j] = [0.1, 0.3, 0.05]
    lik[10, points.labels.index("body")] = 0.2
    return ImagePoints(points.frames, points.labels, points.xy, lik, points.source)


def test_csv_layout_round_trip(footage, tmp_path):
    path = tmp_path / "videoDLC_resnet50.csv"
    to_deeplabcut_frame(footage.points).to_csv(path)
    head = path.read_text().splitlines()[:4]
    assert head[0].startswith("scorer,") and head[1].startswith("bodyparts,")
    assert head[2].startswith("coords,x,y,likelihood")
    pts = read_deeplabcut(path)
    assert pts.labels == footage.points.labels
    np.testing.assert_allclose(pts.xy, footage.points.xy)
    assert read_points_file(path).labels == pts.labels


def test_hdf5(footage, tmp_path):
    path = tmp_path / "videoDLC.h5"
    to_deeplabcut_frame(footage.points).to_hdf(path, key="df_with_missing", mode="w")
    pts = read_points_file(path)
    np.testing.assert_allclose(pts.xy, footage.points.xy)
    other = tmp_path / "other.h5"
    to_deeplabcut_frame(footage.points).to_hdf(other, key="a", mode="w")
    to_deeplabcut_frame(footage.points).to_hdf(other, key="b", mode="a")
    with pytest.raises(InputError, match="HDF5 keys are a, b"):
        read_deeplabcut(other)


def test_multi_animal_csv(footage, tmp_path):
    import pandas as pd

    df = to_deeplabcut_frame(footage.points)
    df.columns = pd.MultiIndex.from_tuples([(s, "ind1", b, c) for s, b, c in df.columns],
                                           names=["scorer", "individuals", "bodyparts", "coords"])
    path = tmp_path / "ma.csv"
    df.to_csv(path)
    pts = read_deeplabcut(path)
    np.testing.assert_allclose(pts.xy, footage.points.xy)


def test_low_likelihood_report(footage, rng):
    pts, report = filter_likelihood(_with_low(footage.points, rng), 0.6)
    assert report.n_dropped == 4
    assert report.dropped == {"body": 1, "A_7": 3}
    assert report.frames["A_7"] == [3, 4, 20]
    text = report.summary()
    assert "dropped 4 of" in text and "A_7: 3 (frames 3, 4, 20)" in text and "body: 1" in text
    assert np.isnan(pts.xy[3, pts.labels.index("A_7")]).all()


def test_pipeline_reports_drops_and_fills_gaps(footage, tmp_path, rng):
    from featherstar.tracking.pipeline import load_config

    cfg_path = tmp_path / "cam.toml"
    cfg_path.write_text(config_text(footage.image_orientation_deg))
    res = process_points(_with_low(footage.points, rng), load_config(cfg_path))
    assert res.drops.n_dropped == 4
    assert res.filled == {"body": 1, "A_7": 3}
    err = np.abs(res.arms["A"].xy - footage.truth["A"]).max()
    assert err < 0.02 * 0.14


def test_fill_gaps_limits():
    x = np.arange(10.0)[:, None, None] * np.ones((1, 1, 2))
    x[2:4] = np.nan   # 2-frame gap: filled
    x[5:9] = np.nan   # 4-frame gap: kept
    out, mask = fill_gaps(x, 3)
    np.testing.assert_allclose(out[2:4, 0, 0], [2, 3])
    assert np.isnan(out[5:9]).all() and mask[:, 0].sum() == 2


@pytest.mark.parametrize("drop, what", [("body", "body (calyx centre, label 'body')"),
                                        ("laser2", "laser dot (label 'laser2')")])
def test_missing_body_or_laser(footage, drop, what):
    keep = [j for j, lab in enumerate(footage.points.labels) if lab != drop]
    p = footage.points
    pts = ImagePoints(p.frames, [p.labels[j] for j in keep], p.xy[:, keep],
                      p.likelihood[:, keep], "clip.csv")
    with pytest.raises(InputError) as exc:
        split_labels(pts)
    msg = str(exc.value)
    assert msg.startswith("clip.csv:") and f"missing {what}" in msg
    assert "Labels in the file" in msg


def test_body_never_tracked(footage):
    p = footage.points
    lik = p.likelihood.copy()
    lik[:, p.labels.index("body")] = 0.01
    with pytest.raises(InputError, match="body .* has no usable point"):
        process_points(ImagePoints(p.frames, p.labels, p.xy, lik, "x.csv"))


def test_laser_missing_on_reference_frame(footage, tmp_path):
    from featherstar.tracking.pipeline import load_config

    p = footage.points
    lik = p.likelihood.copy()
    lik[0, p.labels.index("laser1")] = 0.0
    cfg_path = tmp_path / "cam.toml"
    cfg_path.write_text(config_text(0.0).replace("reference_frame = 0", "reference_frame = 0\n"
                                                 "use = 'reference'"))
    cfg = load_config(cfg_path)
    # frame 0 of laser1 is dropped and cannot be interpolated (gap at the start)
    msg = "laser dot\\(s\\) laser1 missing on the reference frame 0"
    with pytest.raises(InputError, match=msg):
        process_points(ImagePoints(p.frames, p.labels, p.xy, lik, "x.csv"), cfg)


def test_image_points_csv(footage, tmp_path):
    path = write_image_points(tmp_path / "pts.csv", footage.points)
    pts = read_image_points(path)
    assert pts.labels == footage.points.labels
    np.testing.assert_allclose(pts.xy, footage.points.xy, atol=1e-5)
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,label,x\n0,body,1\n")
    with pytest.raises(InputError, match="missing column"):
        read_image_points(bad)
