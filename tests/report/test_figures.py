"""Locomotion figures (thesis Fig 5.7-5.9, 5.13, 5.16-5.17, 5.19)."""

import matplotlib.image as mpimg
import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.figure import Figure

from featherstar.kinematics.reference import StrokeParameters, stroke_arm
from featherstar.kinematics.reference_data import load_reference_tracks, reference_tracks_path
from featherstar.locomotion import analyse, build_model, frequency_sweep
from featherstar.report import figures as F
from featherstar.report import locomotion_figures


@pytest.fixture(scope="module")
def model():
    if reference_tracks_path().is_file():
        arm = load_reference_tracks().arm()
    else:  # the fitted reference stroke is not committed yet
        arm = stroke_arm(StrokeParameters())
    return build_model(arm)


@pytest.fixture(scope="module")
def analysis(model):
    return analyse(model)


@pytest.fixture(scope="module")
def sweep(model):
    return frequency_sweep(model, fps_values=(8, 11, 15))


@pytest.fixture(scope="module")
def written(analysis, sweep, tmp_path_factory):
    out = tmp_path_factory.mktemp("figures") / "new" / "folder"  # created on demand
    return out, locomotion_figures(analysis, sweep, out)


def _mesh(fig: Figure, gid: str) -> QuadMesh:
    meshes = [c for ax in fig.axes for c in ax.collections
              if isinstance(c, QuadMesh) and c.get_gid() == gid]
    assert len(meshes) == 1, gid
    return meshes[0]


def _line(fig: Figure, gid: str):
    lines = [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == gid]
    assert lines, gid
    return lines


# ------------------------------------------------------------------------- files


def test_all_figures_are_written_as_png_and_svg(written):
    out, paths = written
    assert list(paths) == list(F.FIGURE_NAMES.values())
    for name, files in paths.items():
        assert [p.name for p in files] == [f"{name}.png", f"{name}.svg"]
        for p in files:
            assert p.parent == out
            assert p.is_file() and p.stat().st_size > 1000
        svg = files[1].read_text(encoding="utf-8")
        assert svg.lstrip().startswith("<?xml") and "</svg>" in svg
    # no temporary files are left next to the figures
    assert sorted(p.name for p in out.iterdir()) == sorted(
        p.name for files in paths.values() for p in files)


@pytest.mark.parametrize("key", list(F.FIGURE_NAMES))
def test_png_decodes_with_the_figure_size(written, key):
    _, paths = written
    png = paths[F.FIGURE_NAMES[key]][0]
    img = mpimg.imread(png)
    w, h = F.SIZES[key]
    assert img.shape[:2] == (round(h * F.DPI), round(w * F.DPI))
    assert img.shape[2] in (3, 4)
    assert np.ptp(img[..., :3]) > 0.5  # not a blank image


def test_locomotion_figures_without_sweep_skips_cot(analysis, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(F, "save_figure", lambda fig, path, *a, **k: calls.append(path) or [])
    paths = locomotion_figures(analysis, None, tmp_path)
    assert F.FIGURE_NAMES["cot"] not in paths
    assert len(calls) == len(F.FIGURE_NAMES) - 1


# ------------------------------------------------------------------------- data


def test_thrust_figure_shows_the_analysis_thrust(analysis):
    fig = F.make_thrust_figure(analysis)
    thrust = analysis.performance.forces.thrust_per_segment * 1e3  # mN
    kin = analysis.model.kinematics
    mesh = _mesh(fig, "thrust")
    np.testing.assert_allclose(np.asarray(mesh.get_array()).reshape(kin.n_segments, -1),
                               thrust.T)
    (line,) = _line(fig, "cycle-mean-thrust")
    np.testing.assert_allclose(line.get_xdata(), kin.arm_position)
    np.testing.assert_allclose(line.get_ydata(), thrust.mean(axis=0))
    # the brachial + pinnule y-force, positive = thrust
    forces = analysis.performance.forces
    np.testing.assert_allclose(line.get_ydata(),
                               (forces.brachial + forces.pinnule)[..., 1].mean(axis=0) * 1e3)
    # symmetric colour range about zero (negative = drag)
    lo, hi = mesh.get_clim()
    assert lo == pytest.approx(-hi) and hi == pytest.approx(np.abs(thrust).max())


def test_kinematic_maps_show_the_kinematics(analysis):
    kin = analysis.model.kinematics
    fig = F.make_velocity_maps_figure(analysis)
    expected = {"vx": kin.velocity[..., 0] * 100, "vy": kin.velocity[..., 1] * 100,
                "ax": kin.acceleration[..., 0] * 100, "ay": kin.acceleration[..., 1] * 100}
    for gid, values in expected.items():
        data = np.asarray(_mesh(fig, gid).get_array()).reshape(kin.n_segments, -1)
        np.testing.assert_allclose(data, values.T, err_msg=gid)
    fig = F.make_arm_poses_figure(analysis)
    for gid, values in {"omega": kin.omega, "alpha": kin.alpha}.items():
        data = np.asarray(_mesh(fig, gid).get_array()).reshape(kin.n_segments, -1)
        np.testing.assert_allclose(data, values.T, err_msg=gid)
    for ax in fig.axes:
        if ax.get_label() != "<colorbar>":
            assert "[" in ax.get_xlabel() and "[" in ax.get_ylabel()  # units on the axes


def test_arm_poses_thick_lines_are_power_stroke_frames(analysis):
    kin = analysis.model.kinematics
    power = analysis.performance.forces.pose.mean(axis=1) > 0.4
    assert power.any() and not power.all()
    fig = F.make_arm_poses_figure(analysis)
    poses = {ln.get_gid(): ln for ax in fig.axes for ln in ax.lines
             if (ln.get_gid() or "").startswith("pose-")}
    assert len(poses) == kin.n_frames
    for i in range(kin.n_frames):
        ln = poses[f"pose-{i}"]
        np.testing.assert_allclose(ln.get_xdata(), kin.slicing_points[i, :, 0] * 100)
        np.testing.assert_allclose(ln.get_ydata(), kin.slicing_points[i, :, 1] * 100)
    thick = np.array([poses[f"pose-{i}"].get_linewidth() for i in range(kin.n_frames)])
    np.testing.assert_array_equal(thick > thick.min(), power)


def test_pinnule_state_dots_match_pose(analysis):
    kin = analysis.model.kinematics
    pose = analysis.performance.forces.pose
    fig = F.make_pinnule_state_figure(analysis)
    (ax,) = [a for a in fig.axes if a.collections]
    dots = {c.get_gid(): c.get_offsets() for c in ax.collections}
    t = np.arange(kin.n_frames) * kin.dt
    ii, jj = np.nonzero(pose)
    got = sorted(map(tuple, np.round(dots["unfolded"], 9)))
    want = sorted(zip(np.round(kin.arm_position[jj], 9), np.round(t[ii], 9), strict=True))
    assert got == want
    assert len(dots["folded"]) == (~pose).sum()


def test_joint_load_maps_in_mN(analysis):
    kin = analysis.model.kinematics
    fig = F.make_joint_loads_figure(analysis)
    loads = analysis.loads
    for gid, values in {"Fx": loads.force[..., 0], "Fy": loads.force[..., 1],
                        "M": loads.moment}.items():
        data = np.asarray(_mesh(fig, gid).get_array()).reshape(kin.n_segments, -1)
        np.testing.assert_allclose(data, values.T * 1e3, err_msg=gid)
    s = F.joint_positions(kin)
    assert s[0] == 0.0 and np.all(np.diff(s) > 0) and s[-1] < 1.0


def test_cot_figure_shows_sweep_fit_and_mrv(sweep):
    mrv = sweep.mrv
    assert mrv is not None
    mass = sweep.analyses[0].crinoid.mass_in_air * 1e3
    rows = sweep.table()
    v = np.array([r["v_mm_s"] for r in rows])
    fig = F.make_cot_figure(sweep)
    (pts,) = _line(fig, "ln-cot")
    np.testing.assert_allclose(pts.get_xdata(), v)
    np.testing.assert_allclose(pts.get_ydata(),
                               np.log([r["energy_cal_h"] / mass for r in rows]))
    fit_a, fit_b = _line(fig, "fit")
    x = np.asarray(fit_a.get_xdata())
    np.testing.assert_allclose(fit_a.get_ydata(), mrv.a + mrv.b * x / 1e3 - np.log(mass))
    # the COT-per-distance curve of the fit has its minimum at the MRV
    xb, yb = np.asarray(fit_b.get_xdata()), np.asarray(fit_b.get_ydata())
    assert xb[np.argmin(yb)] == pytest.approx(mrv.v_mrv * 1e3, abs=np.diff(xb).max())
    (cot,) = _line(fig, "cot")
    np.testing.assert_allclose(cot.get_ydata(), [r["cot_cal_g_km"] for r in rows])
    (star,) = _line(fig, "mrv")
    assert star.get_xdata()[0] == pytest.approx(mrv.v_mrv * 1e3)
    assert star.get_ydata()[0] == pytest.approx(mrv.cot_vertical)
    (diamond,) = _line(fig, "u-mrv")
    assert diamond.get_xdata()[0] == pytest.approx(mrv.u_mrv * 1e3)
    assert diamond.get_ydata()[0] == pytest.approx(mrv.cot_horizontal)


def test_cot_figure_without_mrv(sweep):
    from dataclasses import replace

    fig = F.make_cot_figure(replace(sweep, mrv=None))
    assert not [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() in ("fit", "mrv")]


# ------------------------------------------------------------------------- atomic saving


def _small_figure() -> Figure:
    fig = Figure(figsize=(2, 1.5), dpi=50)
    fig.add_subplot().plot([0, 1], [1, 0])
    return fig


def test_save_figure_writes_both_formats(tmp_path):
    paths = F.save_figure(_small_figure(), tmp_path / "sub" / "fig5.x", dpi=50)
    assert [p.name for p in paths] == ["fig5.x.png", "fig5.x.svg"]  # the stem keeps its dots
    assert mpimg.imread(paths[0]).shape[:2] == (75, 100)
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["fig5.x.png", "fig5.x.svg"]


def test_unwritable_parent_raises_and_writes_nothing(tmp_path, analysis):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("x")
    with pytest.raises(NotADirectoryError):   # a part of the path is a file
        F.plot_thrust_distribution(analysis, blocker / "out" / "fig")
    assert [p.name for p in tmp_path.iterdir()] == ["not_a_folder"]
    assert blocker.read_text() == "x"


def test_failing_format_leaves_no_file_and_keeps_old_ones(tmp_path, monkeypatch):
    stem = tmp_path / "fig"
    old = F.save_figure(_small_figure(), stem, dpi=50)
    before = {p: p.read_bytes() for p in old}
    real = Figure.savefig

    def savefig(self, fname, *args, **kwargs):
        if kwargs.get("format") == "svg":
            real(self, fname, *args, **kwargs)  # partial output, then failure
            raise RuntimeError("disk full")
        return real(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    with pytest.raises(RuntimeError, match="disk full"):
        F.save_figure(_small_figure(), stem, dpi=50)
    # the old files are untouched (the new PNG was not renamed either) and no temp file is left
    assert sorted(tmp_path.iterdir()) == sorted(before)
    for p, data in before.items():
        assert p.read_bytes() == data
    with pytest.raises(RuntimeError):
        F.save_figure(_small_figure(), tmp_path / "new", dpi=50)
    assert not list(tmp_path.glob("new*")) and not list(tmp_path.glob(".new*"))


def test_save_figure_restores_layout_engine(tmp_path):
    fig = Figure(figsize=(2, 1.5), dpi=50, layout="constrained")
    fig.add_subplot().plot([0, 1])
    engine = fig.get_layout_engine()
    F.save_figure(fig, tmp_path / "f", dpi=50)
    assert fig.get_layout_engine() is engine


def test_figures_do_not_touch_pyplot_state(analysis, sweep):
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    figs = [F.make_pinnule_state_figure(analysis), F.make_cot_figure(sweep)]
    assert all(isinstance(f, Figure) for f in figs)
    assert plt.get_fignums() == before
