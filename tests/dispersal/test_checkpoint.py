"""Checkpoint and resume of a single long run (issue 4 item 6): an interrupted run resumed from
its checkpoint gives the identical result; corrupt or foreign checkpoints are ignored with a
warning."""

import importlib
import warnings

import numpy as np
import pytest
import xarray as xr

from featherstar.dispersal import Scenario, simulate
from featherstar.dispersal.checkpoint import (
    environment_fingerprint,
    load_checkpoint,
    run_key,
    save_checkpoint,
)
from featherstar.errors import InputError

from .conftest import world

#: the module (the package re-exports the function under the same name)
simulate_module = importlib.import_module("featherstar.dispersal.simulate")
SCENARIO = Scenario(origins=[(-88.0, 45.0)], name="long", years=12, pelagic_days=30)


@pytest.fixture(scope="module")
def env():
    return world(current=(0.02, 0.01), tidal_speed=0.05)


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kw)


@pytest.fixture(scope="module")
def reference(env):
    return _quiet(simulate, env, SCENARIO)


def _same(a: xr.Dataset, b: xr.Dataset):
    for name in ("arrival_time", "mechanism", "habitable"):
        np.testing.assert_array_equal(a[name].values, b[name].values)
    for key in ("scenario", "origins", "converged", "stopped_year"):
        assert a.attrs[key] == b.attrs[key]


class _Interrupt(RuntimeError):
    pass


def _counting_drift(monkeypatch, fail_at=None):
    calls = []
    real = simulate_module._drift

    def drift(*args, **kw):
        calls.append(1)
        if fail_at is not None and len(calls) == fail_at:
            raise _Interrupt("killed")
        return real(*args, **kw)

    monkeypatch.setattr(simulate_module, "_drift", drift)
    return calls


def test_reference_runs_all_years(reference):
    assert reference.attrs["converged"] == 0 and reference.attrs["stopped_year"] == 12.0


def test_interrupted_run_resumes_with_identical_result(env, reference, tmp_path, monkeypatch):
    ckpt = tmp_path / "run.ckpt.npz"
    _counting_drift(monkeypatch, fail_at=8)
    with pytest.raises(_Interrupt):
        _quiet(simulate, env, SCENARIO, checkpoint=ckpt, checkpoint_every_years=1)
    assert ckpt.is_file()                       # the state after the 7th spawning
    calls = _counting_drift(monkeypatch)
    resumed = _quiet(simulate, env, SCENARIO, checkpoint=ckpt, checkpoint_every_years=1)
    assert len(calls) == 12 - 7                 # only the remaining spawnings were run
    _same(resumed, reference)
    assert not ckpt.exists()                    # removed once the run completed


def test_checkpointing_does_not_change_the_result(env, reference, tmp_path):
    run = _quiet(simulate, env, SCENARIO, checkpoint=tmp_path / "c.npz",
                 checkpoint_every_years=0.5)
    _same(run, reference)


@pytest.mark.parametrize("content", [b"", b"not a zip file", b"PK\x03\x04garbage"])
def test_corrupt_checkpoint_is_ignored_with_a_warning(env, reference, tmp_path, content):
    ckpt = tmp_path / "bad.npz"
    ckpt.write_bytes(content)
    with pytest.warns(UserWarning, match="ignoring unreadable checkpoint"):
        run = simulate(env, SCENARIO.replace(origins=[(-90.0, 0.0)]), checkpoint=ckpt)
    assert np.isfinite(run.arrival_time.values).any()


def test_checkpoint_of_other_inputs_is_ignored_with_a_warning(env, reference, tmp_path,
                                                                monkeypatch):
    ckpt = tmp_path / "other.npz"
    _counting_drift(monkeypatch, fail_at=5)
    other = SCENARIO.replace(pelagic_days=10)
    with pytest.raises(_Interrupt):
        _quiet(simulate, env, other, checkpoint=ckpt, checkpoint_every_years=1)
    calls = _counting_drift(monkeypatch)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = simulate(env, SCENARIO, checkpoint=ckpt)
    assert any("written for other inputs" in str(w.message) for w in caught)
    assert len(calls) == 12                     # started from year 0
    _same(run, reference)


def test_load_checkpoint_checks_key_and_size(tmp_path):
    n = 5
    state = {f: np.zeros(n) for f in ("tent", "kind", "final", "mature", "a_swim", "a_drift",
                                      "reach", "used")}
    path = save_checkpoint(tmp_path / "c.npz", "key", state, event=3, t0=1.0, quiet_since=0.5)
    got = load_checkpoint(path, "key", n)
    assert got["event"] == 3 and got["t0"] == 1.0 and got["quiet_since"] == 0.5
    assert load_checkpoint(tmp_path / "missing.npz", "key", n) is None
    with pytest.warns(UserWarning, match="other inputs"):
        assert load_checkpoint(path, "key", n + 1) is None
    with pytest.warns(UserWarning, match="other inputs"):
        assert load_checkpoint(path, "other", n) is None


def test_fingerprint_and_key_follow_the_inputs(env):
    fp = environment_fingerprint(env)
    assert fp == environment_fingerprint(env.copy(deep=True))
    changed = env.copy(deep=True)
    changed["current_x"].values[0, 0] += 1e-9
    assert environment_fingerprint(changed) != fp
    assert run_key(SCENARIO, fp) == run_key(Scenario.from_dict(SCENARIO.to_dict()), fp)
    assert run_key(SCENARIO, fp) != run_key(SCENARIO.replace(years=13), fp)


def test_bad_checkpoint_interval(env, tmp_path):
    with pytest.raises(InputError, match="checkpoint_every_years"):
        _quiet(simulate, env, SCENARIO, checkpoint=tmp_path / "c.npz",
               checkpoint_every_years=0)
