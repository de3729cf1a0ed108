"""Issue 8: the bad-input corpus, every command against hostile and clumsy inputs.

All cases run in one subprocess (``corpus_runner.py``, the real typer app in standalone mode,
as the console script runs it) inside a temporary folder. For every case the test asserts:

* a non-zero exit code;
* no traceback (no exception escaped, no ``Traceback`` on stderr, no "internal error");
* exactly one stderr line starting with ``error:``, naming the thing at fault (each case
  lists the words it must contain) and saying what to do (a parenthesised fix);
* no file created, changed or removed in the folder (the inputs are intact).
"""

import json
import os
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from featherstar.environment.synthetic import synthetic_environment
from featherstar.kinematics.reference_data import load_reference_tracks

from .helpers import ROOT, cli_env

RUNNER = Path(__file__).with_name("corpus_runner.py")


def _env_variants(folder: Path):
    env = synthetic_environment(resolution=25_000.0, half_width=250_000.0,
                                current=(0.02, 0.0), tidal_speed=0.05)
    env.to_netcdf(folder / "env.nc")

    def bad(name, var, value):
        ds = env.copy(deep=True)
        data = np.array(ds[var].values, dtype=float)
        data[4, 5] = value
        ds[var] = ds[var].copy(data=data)
        ds.to_netcdf(folder / name)

    bad("nan_current.nc", "current_x", np.nan)
    bad("fast_current.nc", "current_y", 1e6)
    bad("nan_tide.nc", "tidal_speed", np.nan)
    bad("nan_lat.nc", "lat", np.nan)
    bad("inf_energy.nc", "seabed_energy_max", np.inf)
    bad("deep.nc", "depth", 1e9)


SPECIES = (ROOT / "featherstar/morphology/presets/promachocrinus_kerguelensis.toml").read_text()
CAMERA = (ROOT / "featherstar/data/camera_example.toml").read_text()
SCENARIO = textwrap.dedent("""
    [defaults]
    years = 3
    [[scenario]]
    name = "a"
    origins = [[-90.0, 0.0]]
""")


def _files(folder: Path):
    _env_variants(folder)
    w = lambda name, text: (folder / name).write_text(text, encoding="utf-8")  # noqa: E731
    (folder / "latin1.toml").write_bytes("name = 'caf\xe9'\n".encode("latin-1"))
    (folder / "latin1.csv").write_bytes("# fps: 15\nframe,arm,point,x_m,y_m\n0,A,0,0.1,\xe9\n"
                                        .encode("latin-1"))
    w("species_typo.toml", SPECIES.replace("arm_length = ", "arm_lenght = "))
    w("species_type.toml", SPECIES.replace("arms = 12", 'arms = "twelve"'))
    w("species_half.toml", SPECIES.replace("arms = 12", "arms = 12.5"))
    w("species_density.toml", SPECIES.replace("density_excess = 56.0", "density_excess = -5.0"))
    w("species_nan.toml", SPECIES.replace("density_excess = 56.0", "density_excess = nan"))
    w("camera_typo.toml", CAMERA.replace("pitch_deg = ", "pitch_dge = "))
    w("camera_type.toml", CAMERA.replace("fps = 15", 'fps = "fast"'))
    w("camera_fps0.toml", CAMERA.replace("fps = 15", "fps = 0"))
    w("camera_fpsnan.toml", CAMERA.replace("fps = 15", "fps = nan"))
    w("camera_half.toml", CAMERA.replace("max_gap = 3", "max_gap = 2.5"))
    w("scen_type.toml", SCENARIO.replace("years = 3", 'years = "three"'))
    w("scen_table.toml", "scenario = 3\n")
    w("scen_entry.toml", "scenario = [1, 2]\n")
    w("scen_sweep.toml", "sweep = [1]\n")
    w("scen_name.toml", SCENARIO.replace('name = "a"', "name = 3"))
    w("scen_pelagic.toml", SCENARIO + "pelagic_days = 400\n")
    w("scen_swim.toml", SCENARIO + "swim_speed = 1e9\n")
    w("scen_typo.toml", SCENARIO + "pelagic_dyas = 10\n")
    w("scen_years.toml", SCENARIO.replace("years = 3", "years = 1_000_000_000_000"))
    w("scenarios.toml", SCENARIO)
    w("header_tracks.csv", "# fps: 15\nframe,arm,point,x_m,y_m\n")
    w("header_points.csv", "frame,label,x_px,y_px\n")
    w("header_dlc.csv", "scorer,a,a\nbodyparts,body,body\ncoords,x,y\n")
    w("header_sweep.csv", "frequency_hz,v_mm_s,u_mm_s,energy_cal_h\n")
    w("dup_sweep.csv", "frequency_hz,v_mm_s,u_mm_s,energy_cal_h\n"
                       "0.5,20,10,10\n0.5,25,12,12\n0.7,30,15,20\n")
    w("sweep.csv", "frequency_hz,v_mm_s,u_mm_s,energy_cal_h\n0.5,20,10,10\n0.7,30,15,20\n"
                   "0.9,38,20,35\n")
    w("negfps_tracks.csv", "# fps: -15\nframe,arm,point,x_m,y_m\n0,A,0,0.1,0.1\n")
    from featherstar.kinematics.points import write_tracks

    ref = load_reference_tracks()
    write_tracks(folder / "tracks.csv", list(ref.arms.values()), fps=15.0)
    w("points.csv", "frame,label,x_px,y_px\n0,body,1,1\n")
    w("camera.toml", CAMERA)
    (folder / "afile").write_text("I am a file", encoding="utf-8")
    (folder / "foreign.npz").write_bytes(b"PK\x03\x04" + b"\0" * 26 + b"mydata.npy" + b"\0" * 40)
    (folder / "corrupt.h5").write_bytes(b"\x89HDF\r\n\x1a\n" + os.urandom(200))
    # a DeepLabCut-looking .h5 whose object column unpickles to a shell command
    import pandas as pd

    class Payload:
        def __reduce__(self):
            return (os.system, (f"touch {folder / 'PWNED'}",))

    df = pd.DataFrame({("s", "body", "x"): [1.0], ("s", "body", "y"): [2.0],
                       ("s", "evil", "x"): [Payload()]})
    df.columns = pd.MultiIndex.from_tuples(df.columns, names=["scorer", "bodyparts", "coords"])
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        df.to_hdf(folder / "evil.h5", key="df_with_missing")
    assert b"system" in (folder / "evil.h5").read_bytes()  # the payload is inside


# (id, command line, words the error line must contain)
CASES = [
    # --- 1. code execution ------------------------------------------------------------------
    ("evil-h5", "track process evil.h5 --camera camera.toml --out o.csv", ["evil.h5", "pickle"]),
    ("corrupt-h5", "track process corrupt.h5 --camera camera.toml --out o.csv",
     ["corrupt.h5", "HDF5"]),
    # --- 2. data loss -----------------------------------------------------------------------
    ("out-is-env", "disperse --env env.nc --origin -90,0 --years 3 --out env.nc",
     ["env.nc", "--env"]),
    ("ckpt-is-env", "disperse --env env.nc --origin -90,0 --years 3 --out r.nc "
     "--checkpoint env.nc", ["--checkpoint"]),
    ("ckpt-foreign", "disperse --env env.nc --origin -90,0 --years 3 --out r.nc "
     "--checkpoint foreign.npz", ["foreign.npz", "not a featherstar checkpoint"]),
    ("out-in-file", "disperse --env env.nc --origin -90,0 --years 3 --out afile/r.nc",
     ["afile", "not a folder"]),
    ("out-is-folder", "disperse --env env.nc --origin -90,0 --years 3 --out .", ["is a folder"]),
    ("map-nc", "disperse --env env.nc --origin -90,0 --years 3 --out r.nc --map m.nc",
     ["--map", ".png"]),
    ("map-is-out", "disperse --env env.nc --origin -90,0 --years 3 --out r.nc --map r.nc",
     ["--map"]),
    ("process-same", "track process points.csv --camera camera.toml --out points.csv",
     ["points.csv", "POINTS"]),
    ("process-camera", "track process points.csv --camera camera.toml --out camera.toml",
     ["--out"]),
    ("average-same", "track average tracks.csv --out tracks.csv", ["tracks.csv", "CYCLES"]),
    ("scen-out-file", "scenarios scenarios.toml --env env.nc --out afile --serial",
     ["afile", "not a folder"]),
    ("plot-out-file", "env plot env.nc --out afile", ["afile", "not a folder"]),
    ("synthetic-out-env", "env synthetic --out afile/x.nc", ["afile"]),
    ("repro-out", "reproduction --out afile/r.md", ["afile"]),
    ("demo-out", "demo --out afile", ["afile", "not a folder"]),
    ("frames-out", "track frames afile --out afile", ["afile"]),
    # --- 3. silent garbage from a bad environment ----------------------------------------
    ("nan-current", "disperse --env nan_current.nc --origin -90,0 --years 3 --out r.nc",
     ["nan_current.nc", "current_x", "1 of", "y=4, x=5"]),
    ("fast-current", "disperse --env fast_current.nc --origin -90,0 --years 3 --out r.nc",
     ["current_y", "outside"]),
    ("nan-tide", "disperse --env nan_tide.nc --origin -90,0 --years 3 --out r.nc",
     ["tidal_speed"]),
    ("nan-lat", "disperse --env nan_lat.nc --origin -90,0 --years 3 --out r.nc", ["lat"]),
    ("inf-energy", "disperse --env inf_energy.nc --origin -90,0 --years 3 --out r.nc",
     ["seabed_energy_max"]),
    ("deep", "disperse --env deep.nc --origin -90,0 --years 3 --out r.nc", ["depth"]),
    ("drift-nan", "compare-drift --env nan_current.nc --engine rk4 --origin -90,0",
     ["current_x"]),
    ("scen-nan", "scenarios scenarios.toml --env nan_current.nc --out sc --serial",
     ["current_x"]),
    # --- 4. tracebacks ----------------------------------------------------------------------
    ("latin1-species", "morphology --species latin1.toml", ["latin1.toml", "UTF-8"]),
    ("latin1-tracks", "swim --tracks latin1.csv", ["latin1.csv", "UTF-8"]),
    ("latin1-camera", "track process points.csv --camera latin1.toml --out o.csv",
     ["latin1.toml", "UTF-8"]),
    ("latin1-scen", "scenarios latin1.toml --env env.nc --out sc --serial",
     ["latin1.toml", "UTF-8"]),
    ("latin1-points", "track process latin1.csv --camera camera.toml --out o.csv",
     ["latin1.csv", "UTF-8"]),
    ("latin1-sweep", "mrv --table latin1.csv", ["latin1.csv", "UTF-8"]),
    ("species-type", "morphology --species species_type.toml", ["body.arms", "integer"]),
    ("camera-type", "track process points.csv --camera camera_type.toml --out o.csv",
     ["fps", "number"]),
    ("scen-type", "scenarios scen_type.toml --env env.nc --out sc --serial", ["years"]),
    ("scen-table", "scenarios scen_table.toml --env env.nc --out sc --serial", ["scenario"]),
    ("scen-entry", "scenarios scen_entry.toml --env env.nc --out sc --serial",
     ["scenario[0]", "table"]),
    ("scen-sweep", "scenarios scen_sweep.toml --env env.nc --out sc --serial", ["sweep"]),
    ("scen-name", "scenarios scen_name.toml --env env.nc --out sc --serial",
     ["scenario[0].name"]),
    ("frames-not-video", "track frames env.nc --out frames", ["env.nc", "ffmpeg"]),
    ("header-tracks", "swim --tracks header_tracks.csv", ["header_tracks.csv", "no data"]),
    ("header-points", "track process header_points.csv --camera camera.toml --out o.csv",
     ["header_points.csv", "no data"]),
    ("header-dlc", "track process header_dlc.csv --camera camera.toml --out o.csv",
     ["header_dlc.csv", "no frames"]),
    ("header-sweep", "mrv --table header_sweep.csv", ["header_sweep.csv", "two rows"]),
    ("swim-fps0", "swim --fps 0", ["--fps", "(0, 10000]"]),
    ("swim-fpsnan", "swim --fps nan", ["--fps", "finite"]),
    ("swim-pinnule-nan", "swim --pinnule-angle nan", ["--pinnule-angle"]),
    ("mrv-mass0", "mrv --table sweep.csv --mass 0", ["--mass"]),
    ("mrv-massnan", "mrv --table sweep.csv --mass nan", ["--mass"]),
    ("camera-fps0", "track process points.csv --camera camera_fps0.toml --out o.csv",
     ["camera_fps0.toml", "fps"]),
    ("camera-fpsnan", "track process points.csv --camera camera_fpsnan.toml --out o.csv",
     ["fps", "finite"]),
    ("process-fps-neg", "track process points.csv --camera camera.toml --out o.csv --fps -5",
     ["--fps: must be"]),
    ("plot-dpi0", "env plot env.nc --dpi 0 --out maps", ["dpi"]),
    ("drift-ppc", "compare-drift --env env.nc --engine rk4 --origin -90,0 "
     "--particles-per-cell -1", ["particles_per_cell"]),
    ("drift-dt0", "compare-drift --env env.nc --engine rk4 --origin -90,0 --dt 0", ["dt"]),
    ("scheduler", "scenarios scenarios.toml --env env.nc --out sc --scheduler tcp://127.0.0.1:9",
     ["--scheduler", "cannot reach"]),
    ("scheduler-bad", "scenarios scenarios.toml --env env.nc --out sc --scheduler nowhere",
     ["--scheduler"]),
    ("demo-workers", "demo --workers 0 --out d", ["--workers"]),
    ("markup-path", "swim --tracks x[/b].csv", ["x[/b].csv"]),
    ("markup-hint", "disperse --env env.nc --origin [x] --years 3 --out r.nc", ["[x]"]),
    # --- 5. accepted nonsense ---------------------------------------------------------------
    ("sw-kuder-p", "seawater --pressure 1e6", ["pressure", "kuder2011"]),
    ("sw-kuder-50", "seawater --pressure 50", ["pressure", "use method 'teos10'"]),
    ("sw-teos-p", "seawater --method teos10 --pressure 1000", ["pressure", "teos10"]),
    ("sw-nan-t", "seawater --temperature nan", ["temperature"]),
    ("density-nan", "morphology --density-excess nan", ["density_excess"]),
    ("density-neg", "morphology --density-excess -5", ["density_excess"]),
    ("arm-neg", "morphology --arm-length -1", ["arm_length"]),
    ("species-typo", "morphology --species species_typo.toml", ["arm_lenght", "arm_length"]),
    ("species-half", "morphology --species species_half.toml", ["body.arms", "12.5"]),
    ("species-density", "morphology --species species_density.toml", ["density_excess"]),
    ("species-nan", "morphology --species species_nan.toml", ["density_excess"]),
    ("camera-typo", "track process points.csv --camera camera_typo.toml --out o.csv",
     ["pitch_dge", "pitch_deg"]),
    ("camera-half", "track process points.csv --camera camera_half.toml --out o.csv",
     ["max_gap", "2.5"]),
    ("sweep-dup", "mrv --table dup_sweep.csv", ["dup_sweep.csv", "frequency"]),
    ("negfps-file", "swim --tracks negfps_tracks.csv", ["fps"]),
    ("average-negfps", "track average tracks.csv --out avg.csv --fps -2", ["fps"]),
    ("pelagic-cli", "disperse --env env.nc --origin -90,0 --years 3 --out r.nc "
     "--pelagic-days 400", ["pelagic_days", "365.25"]),
    ("pelagic-toml", "scenarios scen_pelagic.toml --env env.nc --out sc --serial",
     ["pelagic_days"]),
    ("swim-toml", "scenarios scen_swim.toml --env env.nc --out sc --serial", ["swim_speed"]),
    ("scen-typo", "scenarios scen_typo.toml --env env.nc --out sc --serial", ["pelagic_dyas"]),
    ("years-cli", "disperse --env env.nc --origin -90,0 --years 1000000000000 --out r.nc",
     ["years", "GiB"]),
    ("years-toml", "scenarios scen_years.toml --env env.nc --out sc --serial",
     ["years", "GiB"]),
    ("synth-res", "env synthetic --out s.nc --resolution 1", ["resolution", "GiB"]),
    ("synth-current", "env synthetic --out s.nc --current 1e9,0", ["current"]),
    ("synth-depth", "env synthetic --out s.nc --depth 1e9", ["depth"]),
    ("synth-tide", "env synthetic --out s.nc --tidal-speed nan", ["tidal_speed"]),
    ("build-res", "env build --out b.nc --resolution 1", ["--resolution", "GiB"]),
    ("plot-dpi-big", "env plot env.nc --dpi 100000 --out maps", ["dpi"]),
]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("corpus")
    _files(folder)
    cases = [{"id": cid, "args": line.split()} for cid, line, _ in CASES]
    (folder.parent / "cases.json").write_text(json.dumps(cases))
    import subprocess

    proc = subprocess.run([sys.executable, str(RUNNER), str(folder.parent / "cases.json"),
                           str(folder.parent / "results.json")], cwd=folder, env=cli_env(),
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = {r["id"]: r for r in json.loads((folder.parent / "results.json").read_text())}
    out["_folder"] = folder
    return out


@pytest.mark.parametrize("cid,line,words", CASES, ids=[c[0] for c in CASES])
def test_bad_input(results, cid, line, words):
    r = results[cid]
    where = f"{line!r} -> exit {r['code']}, stderr: {r['stderr'][-600:]!r}"
    assert r["escaped"] is None, f"{where}\n{r['escaped']}"
    assert r["code"] != 0, where
    assert "Traceback" not in r["stderr"] and "internal error" not in r["stderr"], where
    errors = [ln for ln in r["stderr"].splitlines() if ln.lower().startswith("error")]
    assert len(errors) == 1, where
    line_ = errors[0]
    for word in words:
        assert word in line_, f"{word!r} missing: {where}"
    assert line_.rstrip().endswith(")") and "(" in line_, f"no fix in: {where}"
    assert r["changed"] == [], f"files touched {r['changed']}: {where}"


def test_the_pickled_payload_never_ran(results):
    assert not (results["_folder"] / "PWNED").exists()
