"""Issue 17, item 4: the footprint cache can live anywhere and never blocks a run."""

import os
import stat
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.dispersal import Scenario
from featherstar.dispersal.lagrangian import cached_footprints, footprint_cache_path
from featherstar.dispersal.lagrangian.cache import CACHE_ENV, _evict, footprint_cache_dir
from featherstar.environment.synthetic import synthetic_environment

SPECIES = Scenario()
KW = dict(pelagic_days=10.0, feeding_area=SPECIES.feeding_area,
          cost_of_living=SPECIES.cost_of_living)


@pytest.fixture(scope="module")
def env():
    return synthetic_environment(resolution=50_000.0, half_width=500_000.0,
                                 current=(0.03, 0.01), tidal_speed=0.05)


def test_the_cache_folder_is_chosen_by_option_then_variable_then_user_cache(tmp_path,
                                                                          monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "var"))
    assert footprint_cache_dir(tmp_path / "opt") == tmp_path / "opt" / "footprints"
    assert footprint_cache_dir() == tmp_path / "var" / "footprints"
    monkeypatch.delenv(CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert footprint_cache_dir() == tmp_path / "xdg" / "featherstar" / "footprints"


def test_a_read_only_environment_folder_works_and_is_left_alone(env, tmp_path, monkeypatch):
    shared = tmp_path / "shared"
    shared.mkdir()
    env_file = shared / "ENV.nc"
    env.to_netcdf(env_file)
    shared.chmod(stat.S_IRUSR | stat.S_IXUSR)
    cache = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(cache))
    try:
        result = CliRunner().invoke(app, ["disperse", "--env", str(env_file), "--out",
                                          str(tmp_path / "RUN.nc"), "--origin", "-90,0",
                                          "--years", "2", "--pelagic-days", "10"])
    finally:
        shared.chmod(stat.S_IRWXU)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in shared.iterdir()) == ["ENV.nc"]   # nothing beside it
    assert len(list((cache / "footprints").glob("*.npz"))) == 1


def test_an_unwritable_cache_keeps_the_footprints_in_memory_with_one_warning(env, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    with pytest.warns(UserWarning, match="cannot write the footprint cache") as caught:
        fp = cached_footprints(env, cache_dir=blocker / "cache", **KW)
    assert len([w for w in caught if "footprint cache" in str(w.message)]) == 1
    assert fp.nnz > 0 and blocker.read_text() == "x"


@pytest.mark.parametrize("damage", ["targets", "days", "share", "sources"])
def test_tampered_content_is_rejected_and_rebuilt(env, tmp_path, damage):
    cache = tmp_path / "cache"
    good = cached_footprints(env, cache_dir=cache, **KW)
    path = footprint_cache_path(good.params, cache)
    arrays = dict(np.load(path))
    value = {"targets": 10 ** 9, "days": np.nan, "share": 7.0, "sources": -3}[damage]
    arrays[damage] = arrays[damage].astype(float if damage != "targets" else np.int64)
    arrays[damage][0] = value
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)
    with pytest.warns(UserWarning, match="ignoring unreadable footprint cache .*rebuilding"):
        again = cached_footprints(env, cache_dir=cache, **KW)
    for name in ("targets", "days", "share", "sources", "indptr"):
        np.testing.assert_array_equal(getattr(again, name), getattr(good, name))
    with warnings.catch_warnings():
        warnings.simplefilter("error")              # the rebuilt file is trusted again
        cached_footprints(env, cache_dir=cache, **KW)


def test_the_cache_is_bounded_least_recently_used_first(tmp_path):
    folder = tmp_path / "footprints"
    folder.mkdir()
    files = []
    for i in range(5):
        p = folder / f"f{i}.npz"
        p.write_bytes(b"x" * 100)
        os.utime(p, (1000 + i, 1000 + i))
        files.append(p)
    os.utime(files[0], (2000, 2000))                # used recently: kept
    removed = _evict(folder, keep=files[4], max_bytes=250)
    assert sorted(p.name for p in removed) == ["f1.npz", "f2.npz", "f3.npz"]
    assert sorted(p.name for p in folder.iterdir()) == ["f0.npz", "f4.npz"]
