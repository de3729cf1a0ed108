"""docs/tutorial.md runs: its Python blocks are executed in order, in a fresh folder.

The tutorial is the notebook user's path (analyse a stroke, build an environment, run and
compare scenarios) with public names only; a block that stops working fails here.
"""

import re
import warnings
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "tutorial.md"
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def _blocks():
    return BLOCK.findall(DOC.read_text(encoding="utf-8"))


def test_the_tutorial_uses_the_package_face_only():
    """``import featherstar as fs`` and the face names: no other featherstar import, and every
    ``fs.name`` is in ``featherstar.__all__``."""
    import featherstar

    code = "\n".join(_blocks())
    imports = re.findall(r"^\s*(?:from|import) (featherstar[\w.]*)(.*)$", code, re.M)
    assert imports == [("featherstar", " as fs")], imports
    used = set(re.findall(r"\bfs\.(\w+)", code))
    assert used and used <= set(featherstar.__all__), sorted(used - set(featherstar.__all__))


def test_the_tutorial_has_the_three_jobs():
    text = DOC.read_text(encoding="utf-8")
    assert len(_blocks()) >= 3
    for heading in ("Analyse a stroke", "Build an environment", "Run and compare scenarios"):
        assert f"## {heading}" in text


@pytest.mark.slow
def test_the_tutorial_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    # a notebook user sees the library's UserWarnings (on 100 km cells the AS origin has no
    # food within 50 km and is seeded, with a warning); they are not errors here
    warnings.simplefilter("default", UserWarning)
    for k, code in enumerate(_blocks()):
        for line in code.splitlines():   # public names only
            m = re.match(r"\s*from (featherstar[\w.]*) import", line)
            if m:
                assert not any(part.startswith("_") for part in m.group(1).split(".")), line
        exec(compile(code, f"{DOC.name}[block {k}]", "exec"), namespace)  # noqa: S102
    assert "ok" in namespace and namespace["ok"], "the last block sets ok = True"
