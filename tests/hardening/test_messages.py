"""Issue 17, item 7: one-line messages that name the option or file, the value and the fix."""

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.errors import InputError


def _line(args) -> str:
    result = CliRunner().invoke(app, [str(a) for a in args])
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2 and len(lines) == 1, result.output
    return lines[0]


@pytest.mark.parametrize("args, needle", [
    (["env", "synthetic", "--out", "OUT/e.nc", "--npp", "inf"], "npp: must be finite, got inf"),
    (["track", "average", "x.csv", "--out", "OUT/a.csv", "--swim-speed", "nan"],
     "--swim-speed: must be finite, got nan"),
    (["track", "frames", "v.mp4", "--out", "OUT/f", "--fps", "inf"],
     "--fps: must be finite, got inf"),
    (["mrv", "--tracks", "DIR"], "is a folder"),
    (["env", "info", "DIR"], "is a folder"),
    (["scenarios", "DIR", "--env", "DIR", "--out", "OUT/s"], "is a folder"),
], ids=["inf", "swim-speed-nan", "fps-inf", "tracks-folder", "env-folder", "config-folder"])
def test_messages_name_the_option_and_say_what_is_wrong(tmp_path, args, needle):
    (tmp_path / "DIR").mkdir()
    args = [str(tmp_path / a) if a in ("DIR", "OUT/e.nc", "OUT/a.csv", "OUT/f", "OUT/s")
            else a for a in args]
    line = _line(args)
    assert needle in line and "not found" not in line and "internal error" not in line


def test_numpy_scalars_never_show_their_repr():
    err = InputError(f"no arm {np.str_('R')!r}, got {np.float64(0.5)!r} and "
                     f"{np.int64(3)!r} {np.bool_(True)!r}", variable="arm")
    assert str(err) == "arm: no arm 'R', got 0.5 and 3 True"
