"""Run many ``featherstar`` command lines in one process (the bad-input corpus's subprocess).

Usage: ``python corpus_runner.py CASES.json RESULTS.json``. Each case is ``{"id", "args"}``;
it runs in the current folder through the real ``featherstar`` app (typer, standalone mode:
exactly what the console script does), and the result records the exit code, stderr, whether
an exception escaped (a traceback the user would see) and which files of the folder were
created, changed or removed.
"""

import contextlib
import hashlib
import io
import json
import sys
import traceback
from pathlib import Path


def snapshot(folder: Path) -> dict:
    out = {}
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            out[str(p.relative_to(folder))] = hashlib.sha256(p.read_bytes()).hexdigest()
        elif p.is_dir():
            out[str(p.relative_to(folder)) + "/"] = "dir"
    return out


def run(args: list[str]) -> dict:
    from featherstar.cli.main import app

    err, out = io.StringIO(), io.StringIO()
    escaped = None
    code = 0
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            app(args, prog_name="featherstar", standalone_mode=True)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:  # noqa: BLE001  (what would be a traceback)
            escaped = traceback.format_exc()
            code = 1
    return {"code": code, "stderr": err.getvalue(), "stdout": out.getvalue()[-2000:],
            "escaped": escaped}


def main() -> None:
    cases = json.loads(Path(sys.argv[1]).read_text())
    here = Path.cwd()
    results = []
    for case in cases:
        before = snapshot(here)
        result = run(case["args"])
        after = snapshot(here)
        result["changed"] = sorted(k for k in set(before) | set(after)
                                   if before.get(k) != after.get(k))
        result["id"] = case["id"]
        results.append(result)
    Path(sys.argv[2]).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
