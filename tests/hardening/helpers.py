"""Run the ``featherstar`` command in a subprocess and look at what it left on disk."""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import featherstar

#: Root of the source tree under test (the worktree, not an installed copy).
ROOT = Path(featherstar.__file__).resolve().parents[1]
#: A three-run scenario file (swim, drift only, short larvae) for the scenarios command.
SCENARIOS = """
[defaults]
years = 12
[[scenario]]
name = "pole"
origins = [[-90.0, 0.0]]
[[scenario]]
name = "drift-only"
origins = [[-88.0, 45.0]]
swim = false
[[scenario]]
name = "short-larvae"
origins = [[-88.0, -90.0]]
pelagic_days = 10
"""


def cli_env(**extra) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.pop("FEATHERSTAR_DEBUG", None)
    env.update({"COLUMNS": "200", "NO_COLOR": "1"}, **extra)
    return env


def run_cli(args, cwd, *, timeout=180, code=None, **env):
    """``featherstar ARGS`` (or ``python -c CODE ARGS``) in *cwd*; a CompletedProcess."""
    prefix = ["-c", code] if code is not None else ["-m", "featherstar.cli.main"]
    return subprocess.run([sys.executable, *prefix, *map(str, args)], cwd=cwd,
                          env=cli_env(**env), capture_output=True, text=True, timeout=timeout)


def snapshot(folder) -> dict:
    """{relative path: sha256} of every file under *folder* (hidden files too)."""
    folder = Path(folder)
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            out[str(p.relative_to(folder))] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def error_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.strip()]
