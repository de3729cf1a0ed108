"""Issue 17, item 2: Ctrl-C always stops, exits 130, and a resume is byte-identical.

The command runs in a subprocess of its own session; the harness sends SIGINT to the whole
process group, as a terminal does (the dask workers get it too), at a chosen moment: a few
milliseconds into writing ``ensemble.nc`` (where xarray's HDF5 lock made it hang) or into
writing a run file. The time-to-stop bound is a hang detector, generous on purpose.
"""

import os
import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from featherstar.environment.synthetic import synthetic_environment

from .helpers import SCENARIOS, cli_env, snapshot

#: SIGINT to the process group DELAY seconds after writing a file named *TARGET* begins.
HARNESS = textwrap.dedent("""
    import os, signal, sys, threading, time
    import xarray as xr
    orig = xr.Dataset.to_netcdf
    def to_netcdf(self, path=None, *a, **k):
        if path is not None and os.environ["TARGET"] in str(path):
            def fire():
                sys.stderr.write(f"[SIGINT at {time.time()}]\\n")
                sys.stderr.flush()
                os.killpg(os.getpgid(0), signal.SIGINT)
            threading.Timer(float(os.environ["DELAY"]), fire).start()
        return orig(self, path, *a, **k)
    xr.Dataset.to_netcdf = to_netcdf
    if __name__ == "__main__":
        from featherstar.cli.main import app
        app(sys.argv[1:], prog_name="featherstar")
""")

#: Longest accepted time from the SIGINT to the end of the process (a hang detector: the
#: hang of issue 17 lasted until a second Ctrl-C).
HANG = 30.0


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    """(folder, ENV.nc, scenario file, reference outputs of an uninterrupted run)."""
    root = tmp_path_factory.mktemp("ctrl_c")
    env = root / "ENV.nc"
    synthetic_environment(resolution=25_000.0, half_width=512_500.0, current=(0.02, 0.01),
                          tidal_speed=0.05).to_netcdf(env)
    config = root / "set.toml"
    config.write_text(SCENARIOS, encoding="utf-8")
    ref = root / "ref"
    done = subprocess.run([sys.executable, "-m", "featherstar.cli.main", "scenarios", config,
                           "--env", env, "--out", ref, "--serial", "--no-panel",
                           "--no-progress"], env=cli_env(), capture_output=True, text=True,
                          timeout=300, cwd=root)
    assert done.returncode == 0, done.stderr
    return root, env, config, snapshot(ref)


def _interrupted(args, cwd, target, delay):
    """Run with the harness; (return code, stderr, seconds from the SIGINT to the exit)."""
    proc = subprocess.Popen([sys.executable, "-c", HARNESS, *map(str, args)], cwd=cwd,
                            env=cli_env(TARGET=target, DELAY=str(delay)),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        _, err = proc.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail("the interrupted command hung")
    ended = time.time()
    sent = re.search(r"\[SIGINT at ([0-9.]+)\]", err)
    assert sent, f"the SIGINT was never sent: {err}"
    return proc.returncode, err, ended - float(sent.group(1))


@pytest.mark.slow
@pytest.mark.parametrize("mode", [["--serial"], ["--workers", "2"]], ids=["serial", "cluster"])
@pytest.mark.parametrize("target, delay", [("ensemble.nc", 0.001), ("ensemble.nc", 0.004),
                                               ("drift-only.nc", 0.002)],
                         ids=["ensemble-1ms", "ensemble-4ms", "run-file"])
def test_ctrl_c_stops_cleanly_and_the_resume_is_byte_identical(world, tmp_path, mode, target,
                                                              delay):
    root, env, config, reference = world
    out = tmp_path / "out"
    args = ["scenarios", config, "--env", env, "--out", out, "--no-panel", "--no-progress",
            *mode]
    code, err, stop = _interrupted(args, root, target, delay)
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("[SIGINT")]
    assert code == 130, err                                  # never swallowed (exit 0)
    assert lines == ["error: interrupted"], err              # no traceback of any process
    assert stop < HANG, f"took {stop:.1f} s to stop"
    left = snapshot(out) if out.exists() else {}
    assert not [p for p in left if ".part-" in p or p.endswith(".lock")], left
    assert "ensemble.nc" not in left                         # nothing half-written replaced
    for name, digest in left.items():                        # every finished run is whole
        assert reference[name] == digest, name
    resumed = subprocess.run([sys.executable, "-m", "featherstar.cli.main", *map(str, args)],
                             cwd=root, env=cli_env(), capture_output=True, text=True,
                             timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert snapshot(out) == reference                        # byte for byte


def test_a_swallowed_ctrl_c_still_stops_the_command(tmp_path):
    """A KeyboardInterrupt raised inside a __del__ is only printed by Python: not lost here."""
    from typer.testing import CliRunner

    from featherstar.cli.main import app
    from featherstar.environment import synthetic

    class Swallower:
        def __del__(self):
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):   # the handler runs here, inside __del__: swallowed
                pass

    real = synthetic.synthetic_environment

    def world(**kw):
        Swallower()
        return real(**kw)

    out = tmp_path / "e.nc"
    mp = pytest.MonkeyPatch()
    mp.setattr(synthetic, "synthetic_environment", world)
    try:
        result = CliRunner().invoke(app, ["env", "synthetic", "--out", str(out),
                                          "--resolution", "100000", "--half-width",
                                          "300000"])
    finally:
        mp.undo()
    assert result.exit_code == 130, result.output
    assert "interrupted" in result.output and "Exception ignored" not in result.output
    assert not out.exists()                                  # nothing swapped in after it
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # restored
