"""The package face: ``import featherstar as fs`` is instant and gives the names a notebook
needs; each sub-package's ``__all__`` is exactly its public namespace, with one spelling per
name."""

from __future__ import annotations
import __future__

import importlib
import re
import subprocess
import sys
import types
from pathlib import Path

import pytest

import featherstar

PACKAGE = Path(featherstar.__file__).parent
#: Every sub-package with a face (the CLI is a program, not an API).
SUBPACKAGES = sorted(
    ".".join(p.parent.relative_to(PACKAGE.parent).parts)
    for p in PACKAGE.rglob("__init__.py") if p.parent != PACKAGE and p.parent.name != "cli")


def test_import_featherstar_loads_no_science_stack():
    code = ("import sys, featherstar; "
            "print(sorted(m for m in ('numpy', 'xarray', 'scipy', 'featherstar.dispersal') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_the_face_names_resolve_to_their_sub_package_objects():
    from featherstar.dispersal import simulate
    from featherstar.locomotion import LocomotionChain

    assert featherstar.LocomotionChain is LocomotionChain
    assert featherstar.simulate is simulate
    assert set(featherstar.__all__) <= set(dir(featherstar))
    assert sorted(featherstar.__all__) == featherstar.__all__
    for name in featherstar.__all__:
        assert getattr(featherstar, name) is not None
    from featherstar.dispersal import connectivity, disperse

    assert featherstar.disperse is disperse
    assert featherstar.connectivity is connectivity
    with pytest.raises(AttributeError, match="no attribute 'dispers'"):
        featherstar.dispers  # noqa: B018  (a typo is not a face name)


def _public_namespace(module: types.ModuleType) -> set[str]:
    """Public names bound in a package's namespace, without its sub-modules and
    ``from __future__`` features."""
    return {name for name, value in vars(module).items()
            if not name.startswith("_") and not isinstance(value, types.ModuleType)
            and not isinstance(value, __future__._Feature)}


@pytest.mark.parametrize("name", SUBPACKAGES)
def test_each_sub_package_exports_exactly_its_all(name):
    module = importlib.import_module(name)
    assert hasattr(module, "__all__"), f"{name} has no __all__"
    assert not [n for n in module.__all__ if n.startswith("_")]
    assert _public_namespace(module) == set(module.__all__), (
        f"{name}: bound but not in __all__ "
        f"{sorted(_public_namespace(module) - set(module.__all__))}, in __all__ but not "
        f"bound {sorted(set(module.__all__) - _public_namespace(module))}")


def _spelling(name: str) -> str:
    return re.sub(r"yz|iz(?=e|ing|ation)", lambda m: m.group(0).replace("z", "s"), name.lower())


def test_one_spelling_per_public_name():
    names = set(featherstar.__all__)
    for name in SUBPACKAGES:
        names |= set(importlib.import_module(name).__all__)
    seen: dict[str, str] = {}
    twins = []
    for name in sorted(names):
        other = seen.setdefault(_spelling(name), name)
        if other != name:
            twins.append((other, name))
    assert not twins, twins
    assert _spelling("summarize") == _spelling("summarise")  # the check can see a pair


def test_no_library_function_switches_the_matplotlib_backend():
    """A notebook keeps its inline backend: no ``matplotlib.use`` and no pyplot (whose first
    import picks a backend) anywhere in the package; figures are plain ``Figure`` objects."""
    import ast

    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [f"{node.module}.{a.name}" for a in node.names]
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                  and node.func.attr in ("use", "switch_backend")):
                names = [ast.unparse(node.func)]
            found += [f"{path.relative_to(PACKAGE)}:{node.lineno} {n}" for n in names
                      if "pyplot" in n or n.endswith(("matplotlib.use", "switch_backend"))]
    assert not found, found


#: Step packages whose public functions all document their parameters and results.
DOCUMENTED = ("seawater", "morphology", "kinematics", "hydrodynamics", "performance",
              "dynamics", "energetics")


@pytest.mark.parametrize("package", DOCUMENTED)
def test_public_functions_have_parameters_and_returns_sections(package):
    """Every public function or method with arguments has a NumPy ``Parameters`` section,
    and every one that returns a value (properties aside) a ``Returns`` section."""
    import ast

    missing = []
    for path in sorted((PACKAGE / package).rglob("*.py")):

        def visit(nodes: list, prefix: str = "", path: Path = path) -> None:
            for node in nodes:
                if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                    visit(node.body, f"{node.name}.")
                if not isinstance(node, ast.FunctionDef) or node.name.startswith("_"):
                    continue
                a = node.args
                args = [x.arg for x in a.args + a.kwonlyargs if x.arg not in ("self", "cls")]
                args += [x.arg for x in (a.vararg, a.kwarg) if x is not None]
                doc = ast.get_docstring(node) or ""
                prop = any(isinstance(d, ast.Name) and d.id.endswith("property")
                           for d in node.decorator_list)
                returns = node.returns is not None and ast.unparse(node.returns) != "None"
                where = f"{path.relative_to(PACKAGE)}::{prefix}{node.name}"
                if args and "Parameters\n" not in doc:
                    missing.append(f"{where} (Parameters)")
                if returns and not prop and "Returns\n" not in doc:
                    missing.append(f"{where} (Returns)")

        visit(ast.parse(path.read_text(encoding="utf-8")).body)
    assert not missing, missing
