"""Issue 17, item 7: no command reaches the "internal error" catch-all on garbage input.

A hypothesis property drives every command of the ``featherstar`` app (found by walking the
click tree, so a new command is covered without editing this file) in process with
typed garbage: numbers that are not (nan, inf, -1, 1e308, "", "x"), paths that are missing,
empty, folders, not UTF-8, not the format, named like options or printf patterns. Every
answer must be a success or a clean refusal: exit 0 or 2, never 1, and never the text
"internal error". The expensive steps (fits, runs, footprints, downloads) are replaced by a
clean stand-in, so an input that passes every check stops there in microseconds. 80
derandomized examples (about 0.1 s each) keep it within `make test`'s budget.
"""

import warnings

import pytest
import typer
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.errors import FeatherStarError


class Ran(FeatherStarError):
    """Raised by the stand-ins of the expensive steps: the inputs passed every check."""


#: (module, attribute) of every step that does real work after the checks.
EXPENSIVE = [
    ("featherstar.report.demo", "run_demo"),
    ("featherstar.report.reproduction", "write_reproduction"),
    ("featherstar.cli.main", "_dispersal_block"),
    ("featherstar.locomotion", "build_model"),
    ("featherstar.locomotion", "ensemble_mrv"),
    ("featherstar.locomotion", "ensemble_swim"),
    ("featherstar.locomotion", "cycle_performance"),
    ("featherstar.locomotion.stroke_fit", "fit_reference_stroke"),
    ("featherstar.locomotion.stroke_fit", "build_stroke_ensemble"),
    ("featherstar.dispersal", "simulate"),
    ("featherstar.dispersal", "run_ensemble"),
    ("featherstar.dispersal.lagrangian", "cached_footprints"),
    ("featherstar.dispersal.lagrangian", "compare_drift"),
    ("featherstar.environment.builder", "build_environment"),
    ("featherstar.report.environment_maps", "plot_environment"),
    ("featherstar.environment.catalog", "fetch"),
    ("featherstar.tracking.video", "extract_frames"),
]

NUMBERS = ["nan", "inf", "-inf", "-1", "0", "1e308", "-1e308", "2.5", "", "x", "1,2",
           "999999999999", "0x10", "-0"]
PATHS = ["missing.nc", "dir", "empty.nc", "empty.toml", "bad.toml", "bad.json", "text.csv",
         "binary.nc", "latin1.toml", "-x", "a%d", "out/new.nc", "out/new.toml", "out/new.csv",
         "out/folder", "dir/../empty.nc", "features.json", "np.str_('R')", "x[/b].nc"]
WORDS = ["default", "AP", "-90,0", "lagrangian", "grid", "zigzag", "off", "cycle", "max",
         "real", "demo", "exact", "joint", "cross", "teos10", "0x0", "-5x10", "1280x720"]
POOL = NUMBERS + PATHS + WORDS


def _commands():
    root = typer.main.get_command(app)

    def walk(cmd, prefix):
        subs = getattr(cmd, "commands", None)
        if subs:
            for name, sub in subs.items():
                yield from walk(sub, (*prefix, name))
        else:
            yield prefix, cmd

    return list(walk(root, ()))


COMMANDS = _commands()


@st.composite
def invocation(draw):
    path, cmd = draw(st.sampled_from(COMMANDS))
    args = list(path)
    for param in cmd.params:
        if param.param_type_name == "argument":
            n = 1 if param.nargs == 1 else draw(st.integers(1, 2))
            args += [draw(st.sampled_from(POOL)) for _ in range(n)]
            continue
        if param.opts[0] == "--help" or not (param.required or draw(st.booleans())):
            continue
        if getattr(param, "is_flag", False):
            args.append(draw(st.sampled_from([*param.opts, *param.secondary_opts])))
        else:
            args += [param.opts[0], draw(st.sampled_from(POOL))]
    return args


@pytest.fixture(scope="module")
def garbage(tmp_path_factory):
    root = tmp_path_factory.mktemp("garbage")
    (root / "dir").mkdir()
    (root / "out").mkdir()
    for name, data in {"empty.nc": b"", "empty.toml": b"", "bad.toml": b"x = [\n",
                       "bad.json": b"{not json", "text.csv": b"a,b\n1,2\n",
                       "binary.nc": bytes(range(256)) * 4, "latin1.toml": b"name = '\xe9'\n",
                       "features.json": b'{"type": "FeatureCollection", "features": [1, "x"]}',
                       "-x": b"", "a%d": b"x"}.items():
        (root / name).write_bytes(data)
    return root


@settings(max_examples=80, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(args=invocation())
def test_no_garbage_reaches_the_internal_error(garbage, monkeypatch, args):
    import importlib

    def ran(*a, **k):
        raise Ran("stand-in of an expensive step")

    for module, name in EXPENSIVE:
        monkeypatch.setattr(importlib.import_module(module), name, ran)
    monkeypatch.chdir(garbage)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # as a user runs it: warnings are not errors
        result = CliRunner().invoke(app, args)
    text = result.output
    assert "internal error" not in text, (args, text)
    assert result.exit_code in (0, 2), (args, result.exit_code, text, result.exception)
