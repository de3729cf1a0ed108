"""Issue 8, items 2 and 6: no lost data, locks, and SIGKILL-then-resume.

The kills are real: the command runs in a subprocess that sends itself SIGKILL at a chosen
point (after the n-th spawning of a run, or half-way through writing a run file).
"""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError
from featherstar.io import Outputs, atomic_path, lock_path, output_lock, write_text_atomic
from featherstar.tracking import video as video_module
from featherstar.tracking.video import extract_frames, write_test_video

from .helpers import SCENARIOS, cli_env, error_lines, run_cli, snapshot

KILL_AT_DRIFT = textwrap.dedent("""
    import os, signal, sys
    import importlib
    sm = importlib.import_module("featherstar.dispersal.simulate")
    orig, calls = sm._drift, [0]
    def drift(*a, **k):
        calls[0] += 1
        if calls[0] == int(os.environ["KILL_AT"]):
            os.kill(os.getpid(), signal.SIGKILL)
        return orig(*a, **k)
    sm._drift = drift
    from featherstar.cli.main import app
    app(sys.argv[1:], prog_name="featherstar")
""")

KILL_WHILE_STORING = textwrap.dedent("""
    import os, signal, sys
    import importlib
    en = importlib.import_module("featherstar.dispersal.ensemble")
    from featherstar.io import atomic_path
    orig, calls = en._store, [0]
    def store(run, path, *a):
        calls[0] += 1
        if calls[0] == int(os.environ["KILL_AT"]):
            with atomic_path(path) as tmp:     # half a file, then the kill
                tmp.write_bytes(b"CDF partial")
                os.kill(os.getpid(), signal.SIGKILL)
        return orig(run, path, *a)
    en._store = store
    from featherstar.cli.main import app
    app(sys.argv[1:], prog_name="featherstar")
""")


@pytest.fixture(scope="module")
def env_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("env") / "ENV.nc"
    synthetic_environment(resolution=25_000.0, half_width=512_500.0, current=(0.02, 0.01),
                          tidal_speed=0.05).to_netcdf(path)
    return path


def _in_process(args):
    """The reference (uninterrupted) run, in this process: no interpreter start-up."""
    from featherstar.cli.main import app

    return CliRunner().invoke(app, [str(a) for a in args])


def _same_run(a, b):
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        np.testing.assert_array_equal(x["arrival_time"].values, y["arrival_time"].values)
        np.testing.assert_array_equal(x["mechanism"].values, y["mechanism"].values)


def _leftovers(folder):
    return sorted(p.name for p in folder.rglob(".*") if ".part-" in p.name or
                  p.name.endswith(".lock"))


@pytest.mark.slow
def test_disperse_sigkill_then_resume_is_bit_identical(env_file, tmp_path):
    args = ["disperse", "--env", env_file, "--origin", "-90,0", "--years", "12"]
    ref = _in_process([*args, "--out", tmp_path / "ref.nc"])
    assert ref.exit_code == 0, ref.output
    out, ckpt = tmp_path / "RUN.nc", tmp_path / "run.ckpt.npz"
    run = [*args, "--out", out, "--checkpoint", ckpt, "--checkpoint-every", "1"]
    killed = run_cli(run, tmp_path, code=KILL_AT_DRIFT, KILL_AT="8")
    assert killed.returncode == -signal.SIGKILL
    assert ckpt.is_file() and not out.exists()
    resumed = run_cli(run, tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    _same_run(out, tmp_path / "ref.nc")
    assert not ckpt.exists()                    # removed only once RUN.nc was in place
    assert _leftovers(tmp_path) == []           # the stale lock files are gone too


@pytest.mark.slow
@pytest.mark.parametrize("mode", [["--serial"], ["--workers", "2"]], ids=["serial", "cluster"])
def test_scenarios_sigkill_mid_write_then_resume(env_file, tmp_path, mode):
    """Killed while writing its second run file, serially or on the local dask cluster."""
    config = tmp_path / "set.toml"
    config.write_text(SCENARIOS, encoding="utf-8")
    base = ["scenarios", config, "--env", env_file, *mode, "--no-panel", "--no-progress"]
    ref = _in_process(["scenarios", config, "--env", env_file, "--serial", "--no-panel",
                       "--no-progress", "--out", tmp_path / "ref"])
    assert ref.exit_code == 0, ref.output
    out = tmp_path / "out"
    killed = run_cli([*base, "--out", out], tmp_path, code=KILL_WHILE_STORING, KILL_AT="2")
    assert killed.returncode == -signal.SIGKILL
    runs = out / "runs"
    kept = [p.name for p in runs.glob("[!.]*.nc")]
    assert len(kept) == 1                       # the first run stored was kept ...
    assert mode != ["--serial"] or kept == ["pole.nc"]  # ... in file order when serial
    assert any(".part-" in p.name for p in runs.iterdir())     # the half-written file
    resumed = run_cli([*base, "--out", out, "--json"], tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    for name in ("pole", "drift-only", "short-larvae"):
        _same_run(runs / f"{name}.nc", tmp_path / "ref" / "runs" / f"{name}.nc")
    assert _leftovers(out) == [] and _leftovers(tmp_path) == []


def test_second_run_on_the_same_output_is_refused_and_a_killed_lock_is_stale(env_file,
                                                                            tmp_path):
    out = tmp_path / "RUN.nc"
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\nfrom featherstar.io import output_lock\n"
         "with output_lock(sys.argv[1]):\n    print('locked', flush=True)\n    time.sleep(60)",
         str(out)], env=cli_env(), stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        args = ["disperse", "--env", env_file, "--origin", "-90,0", "--years", "3", "--out", out]
        res = _in_process(args)                 # the lock is held by another process
        assert res.exit_code == 2 and not out.exists()
        lines = error_lines(res.stderr)
        assert len(lines) == 1 and f"pid {holder.pid}" in lines[0] and "RUN.nc" in lines[0]
        assert "Traceback" not in res.stderr
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
        holder.stdout.close()
    assert lock_path(out).exists()              # left behind by the killed holder ...
    res = _in_process(args)                     # ... but not locked any more
    assert res.exit_code == 0, res.output
    assert out.is_file() and not lock_path(out).exists()


def test_two_concurrent_scenario_runs_on_one_folder(env_file, tmp_path):
    config = tmp_path / "set.toml"
    config.write_text(SCENARIOS, encoding="utf-8")
    out = tmp_path / "out"
    with output_lock(out):                      # as if another run were busy there
        res = run_cli(["scenarios", config, "--env", env_file, "--out", out, "--serial"],
                      tmp_path)
    assert res.returncode == 2 and "another featherstar run" in res.stderr
    assert not (out / "ensemble.nc").exists()


def test_a_failing_map_replaces_nothing_and_keeps_the_checkpoint(env_file, tmp_path,
                                                                 monkeypatch):
    import featherstar.report.dispersal_maps as dispersal_maps
    from featherstar.cli.main import app

    out, ckpt = tmp_path / "RUN.nc", tmp_path / "c.npz"
    out.write_bytes(b"the previous result")

    def broken_map(*args, **kwargs):
        with atomic_path(args[2]) as tmp:
            tmp.write_bytes(b"half a png")
            raise RuntimeError("matplotlib fell over")

    monkeypatch.setattr(dispersal_maps, "plot_arrival_map", broken_map)
    res = CliRunner().invoke(app, ["disperse", "--env", str(env_file), "--origin", "-90,0",
                                   "--years", "5", "--out", str(out), "--map",
                                   str(tmp_path / "map.png"), "--checkpoint", str(ckpt),
                                   "--checkpoint-every", "1"])
    assert res.exit_code != 0 and "matplotlib fell over" in res.stderr
    assert out.read_bytes() == b"the previous result"
    assert not (tmp_path / "map.png").exists() and ckpt.is_file()
    assert not list(tmp_path.glob(".*part-*"))


def test_a_failing_env_plot_replaces_no_map(env_file, tmp_path, monkeypatch):
    """``env plot`` writes all its maps or none: a failure after some maps keeps the old set."""
    import featherstar.report.environment_maps as environment_maps

    maps = tmp_path / "maps"
    assert _in_process(["env", "plot", env_file, "--out", maps]).exit_code == 0
    before = {p.name: p.stat().st_ino for p in maps.iterdir()}
    assert len(before) > 3

    def broken(*args, **kwargs):
        raise RuntimeError("matplotlib fell over")

    monkeypatch.setattr(environment_maps, "_tide_maps", broken)  # after the first maps
    res = _in_process(["env", "plot", env_file, "--out", maps])
    assert res.exit_code != 0 and "matplotlib fell over" in res.stderr
    assert {p.name: p.stat().st_ino for p in maps.iterdir()} == before  # none replaced


def test_outputs_block_swaps_in_only_on_success(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old a")
    outs = Outputs()
    outs.file(a, "--a")
    outs.file(b, "--b")
    with pytest.raises(RuntimeError), outs:
        write_text_atomic(a, "new a")
        assert a.read_text() == "old a"         # deferred
        raise RuntimeError
    assert a.read_text() == "old a" and not b.exists()
    with Outputs() as outs:
        outs.file(a, "--a")
        outs.file(b, "--b")
        write_text_atomic(a, "new a")
        write_text_atomic(b, "new b")
    assert a.read_text() == "new a" and b.read_text() == "new b"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]


def test_outputs_refuse_inputs_folders_and_bad_parents(tmp_path):
    env = tmp_path / "e.nc"
    env.write_bytes(b"x")
    with pytest.raises(InputError, match="is also the input --env"):
        Outputs({"--env": env}).file(tmp_path / "." / "e.nc", "--out")
    with pytest.raises(InputError, match="is a folder"):
        Outputs().file(tmp_path, "--out")
    with pytest.raises(InputError, match="is a file, not a folder"):
        Outputs().file(env / "RUN.nc", "--out")
    with pytest.raises(InputError, match="must end in .nc"):
        Outputs().file(tmp_path / "map.png", "--out", suffixes=(".nc",))
    with pytest.raises(InputError, match="also given as --out"):
        o = Outputs()
        o.file(tmp_path / "x.nc", "--out")
        o.file(tmp_path / "x.nc", "--map")


def test_only_our_own_temporaries_are_cleaned(tmp_path):
    target = tmp_path / "x.nc"
    ours = tmp_path / ".x.nc.part-abcd_123.nc"
    users = [tmp_path / ".x.nc.backup01.nc", tmp_path / ".x.nc.part-notours.nc.bak",
             tmp_path / "x.nc.part-abcd_123.nc"]
    for p in (ours, *users):
        p.write_bytes(b"data")
    with atomic_path(target) as tmp:
        tmp.write_bytes(b"new")
    assert not ours.exists() and all(p.exists() for p in users)
    assert target.read_bytes() == b"new"


def test_failed_frame_rerun_keeps_the_old_frames(tmp_path, monkeypatch):
    video = write_test_video(tmp_path / "v.mp4", n_frames=30, fps=30.0)
    out = tmp_path / "frames"
    first = extract_frames(video, out, fps=15, progress=False)
    before = snapshot(out)
    (out / "notes.txt").write_text("mine")

    def failing(video, folder, pattern, *args):
        (folder / (pattern % 0)).write_bytes(b"half")
        raise InputError("ffmpeg failed: disk on fire", source=video)

    monkeypatch.setattr(video_module, "_run_ffmpeg", failing)
    with pytest.raises(InputError, match="disk on fire"):
        extract_frames(video, out, fps=30, progress=False)
    assert snapshot(out) == before | {"notes.txt": snapshot(out)["notes.txt"]}
    listed = [line.rsplit(",", 1)[1] for line in first.index.read_text().splitlines()[1:]]
    assert all((out / name).is_file() for name in listed)
    monkeypatch.undo()
    again = extract_frames(video, out, fps=5, progress=False)    # fewer frames this time
    assert sorted(p.name for p in out.glob("frame_*.png")) == [p.name for p in again.paths]
    assert (out / "notes.txt").read_text() == "mine"             # not ours: kept


def test_lock_holder_pid_is_reported(tmp_path):
    target = tmp_path / "t.nc"
    code = ("import sys, time\nfrom featherstar.io import output_lock\n"
            "with output_lock(sys.argv[1]):\n    print('locked', flush=True)\n    time.sleep(30)")
    p = subprocess.Popen([sys.executable, "-c", code, str(target)], env=cli_env(),
                         stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "locked"
        t0 = time.monotonic()
        with pytest.raises(InputError, match=f"pid {p.pid}"), output_lock(target):
            pass
        assert time.monotonic() - t0 < 5        # refused at once, no waiting
    finally:
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        p.stdout.close()
    with output_lock(target):                   # stale: the holder is dead
        pass


def test_a_full_disk_is_one_clear_error_and_replaces_nothing(tmp_path):
    """A real full file system: a 300 kB tmpfs (skipped where mounting is not allowed)."""
    full = tmp_path / "full"
    full.mkdir()
    mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", str(full)],
                           capture_output=True, text=True)
    if mount.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({mount.stderr.strip()})")
    try:
        (full / "x.nc").write_bytes(b"the previous file")
        res = run_cli(["env", "synthetic", "--out", full / "x.nc", "--resolution", "10000"],
                      tmp_path)
        lines = error_lines(res.stderr)
        assert res.returncode == 2 and len(lines) == 1, res.stderr
        assert "disk filled up" in lines[0] and "x.nc" in lines[0]
        assert "Traceback" not in res.stderr
        assert sorted(p.name for p in full.iterdir()) == ["x.nc"]
        assert (full / "x.nc").read_bytes() == b"the previous file"
    finally:
        subprocess.run(["umount", str(full)], check=False)


def test_a_failing_performance_step_leaves_the_average_untouched(tmp_path, monkeypatch):
    import featherstar.locomotion as locomotion
    from featherstar.cli import track
    from featherstar.kinematics.points import write_tracks
    from featherstar.kinematics.reference_data import load_reference_tracks

    tracks = tmp_path / "tracks.csv"
    write_tracks(tracks, list(load_reference_tracks().arms.values()), fps=15.0)
    out = tmp_path / "avg.csv"
    out.write_text("the previous average")

    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(locomotion, "cycle_performance", broken)
    res = CliRunner().invoke(track.app, ["average", str(tracks), "--out", str(out),
                                         "--performance", "--no-cut"])
    assert res.exit_code != 0 and "solver exploded" in res.stderr
    assert out.read_text() == "the previous average"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["avg.csv", "tracks.csv"]


def test_markup_in_names_is_printed_verbatim(env_file, tmp_path):
    """Rich markup in a path or a hint neither crashes the printer nor vanishes."""
    out = tmp_path / "x[/b]" / "RUN[red].nc"
    res = _in_process(["disperse", "--env", env_file, "--origin", "-90,0", "--years", "2",
                       "--out", out])
    assert res.exit_code == 0, res.output
    assert "RUN[red].nc" in res.stdout and out.is_file()
    missing = _in_process(["swim", "--tracks", tmp_path / "x[/b].csv"])
    assert missing.exit_code == 2 and "x[/b].csv: stroke file not found" in missing.stderr
    helped = _in_process(["swim", "--help"])
    assert "[deg]" in helped.stdout


def test_a_long_path_is_printed_on_one_line(env_file, tmp_path):
    """Paths wider than a console are not broken across lines (they stay copyable)."""
    out = tmp_path / ("a_rather_long_folder_name_" * 5) / "run.nc"
    res = _in_process(["disperse", "--env", env_file, "--origin", "-90,0", "--years", "2",
                       "--out", out])
    assert res.exit_code == 0, res.output
    assert any(str(out) in line for line in res.stdout.splitlines()), res.stdout


def test_truncated_and_foreign_checkpoints_are_still_ignored_with_a_warning(env_file, tmp_path):
    from featherstar.cli.main import app

    runner = CliRunner()
    base = ["disperse", "--env", str(env_file), "--years", "4", "--checkpoint-every", "1"]
    other = tmp_path / "other.npz"
    killed = run_cli([*base, "--origin", "-88,45", "--out", tmp_path / "o.nc",
                      "--checkpoint", other], tmp_path, code=KILL_AT_DRIFT, KILL_AT="3")
    assert killed.returncode == -signal.SIGKILL and other.is_file()
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(other.read_bytes()[: other.stat().st_size // 2])
    for ckpt, warning in ((truncated, "ignoring unreadable checkpoint"),
                          (other, "written for other inputs")):
        out = tmp_path / f"{ckpt.stem}.nc"
        res = runner.invoke(app, [*base, "--origin", "-90,0", "--out", str(out),
                                  "--checkpoint", str(ckpt)])
        assert res.exit_code == 0, res.output
        assert warning in res.stderr and res.stderr.count("warning:") == 1
        assert out.is_file() and not ckpt.exists()


def test_an_unwritable_out_is_found_before_any_work(tmp_path):
    """A read-only file system (root's os.access would say yes): refused at the check."""
    ro = tmp_path / "ro"
    ro.mkdir()
    mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k,ro", "tmpfs", str(ro)],
                           capture_output=True, text=True)
    if mount.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({mount.stderr.strip()})")
    try:
        with pytest.raises(InputError, match="cannot write in .*Read-only"):
            Outputs().file(ro / "sub" / "RUN.nc", "--out")
    finally:
        subprocess.run(["umount", str(ro)], check=False)
