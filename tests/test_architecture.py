"""The package's shape: imports run one way, and modules stay readable.

The layers follow the data flow of the thesis's flow chart (Fig 2.3): helpers (errors, units,
validation, I/O) → models (seawater … energetics, the environment fields) → chains that run the
models in order (tracking, locomotion, dispersal) → the report → the command line. A module may
import from its own layer or a lower one, never from a higher one, and no two packages import
each other (directly or round a loop). Imports inside functions count too.
"""

from __future__ import annotations

import ast
import functools
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "featherstar"

#: Layer of each top-level package or module of featherstar (higher imports lower).
LAYERS = {
    "helpers": ["__init__", "_typing", "errors", "units", "validation", "io"],
    "models": ["seawater", "morphology", "kinematics", "hydrodynamics", "dynamics",
               "energetics", "performance", "environment"],
    "chains": ["tracking", "locomotion", "dispersal"],
    "report": ["report"],
    "cli": ["cli"],
}
RANK = {name: rank for rank, names in enumerate(LAYERS.values()) for name in names}
#: Longest module in lines; a longer one must be split where it does not cut a model in two.
MAX_LINES = 650


@functools.cache
def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        out[".".join(parts)] = path
    return out


@functools.cache
def _imported(module: str, path: Path) -> frozenset[str]:
    """Absolute names of the featherstar modules and objects that ``module`` imports."""
    package = module.split(".")[:-1]
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            stem = ".".join(base + ([node.module] if node.module else []))
            names.update(f"{stem}.{alias.name}" for alias in node.names)
    return frozenset(name for name in names if name.split(".")[0] == "featherstar")


def _top(name: str) -> str:
    """Top-level package or module of a dotted featherstar name."""
    parts = name.split(".")
    if len(parts) < 2 or parts[1] not in RANK:
        return "__init__"  # ``from featherstar import __version__``
    return parts[1]


def _package_graph() -> dict[str, set[str]]:
    graph = {name: set() for name in RANK}
    for module, path in _modules().items():
        source = _top(module)
        graph[source].update(t for t in map(_top, _imported(module, path)) if t != source)
    return graph


def test_every_top_level_name_has_a_layer():
    found = {module.split(".")[1] for module in _modules()}
    assert found <= set(RANK), f"give these a layer in LAYERS: {sorted(found - set(RANK))}"


def _upward(graph: dict[str, set[str]]) -> list[str]:
    return sorted(
        f"{source} ({_layer(source)}) imports {target} ({_layer(target)})"
        for source, targets in graph.items()
        for target in targets
        if RANK[target] > RANK[source]
    )


def test_imports_never_go_up_a_layer():
    upward = _upward(_package_graph())
    assert not upward, "\n".join(upward)


def test_packages_import_each_other_one_way():
    try:
        tuple(TopologicalSorter(_package_graph()).static_order())
    except CycleError as err:  # pragma: no cover - the failure message is the point
        pytest.fail(f"import loop between packages: {' -> '.join(err.args[1])}")


def test_modules_import_each_other_one_way():
    modules = _modules()
    graph = {}
    for module, path in modules.items():
        targets = set()
        for name in _imported(module, path):
            # the longest prefix that is a module of ours: ``featherstar.io.atomic_write`` → io
            while name and name not in modules and f"{name}.__init__" not in modules:
                name = name.rpartition(".")[0]
            target = name if name in modules else f"{name}.__init__"
            if target in modules and target != module and not _is_parent(target, module):
                targets.add(target)
        graph[module] = targets
    try:
        tuple(TopologicalSorter(graph).static_order())
    except CycleError as err:  # pragma: no cover
        pytest.fail(f"import loop between modules: {' -> '.join(err.args[1])}")


def test_no_module_is_too_long_to_read():
    long = {m: n for m, p in _modules().items()
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"split these modules (lines): {long}"


def test_the_checks_see_real_edges_and_an_upward_import():
    """The graph checks are not vacuous: real edges are seen, and a model importing the CLI
    or the report would be reported."""
    graph = _package_graph()
    assert {"seawater"} <= graph["morphology"]
    assert {"environment", "morphology"} <= graph["dispersal"]
    assert _upward({"seawater": {"cli"}, "dispersal": {"report", "io"}}) == [
        "dispersal (chains) imports report (report)", "seawater (models) imports cli (cli)"]


def _layer(name: str) -> str:
    return next(layer for layer, names in LAYERS.items() if name in names)


def _is_parent(package: str, module: str) -> bool:
    """True when ``package`` (``a.b.__init__``) is a package that contains ``module``."""
    stem = package.removesuffix(".__init__")
    return package.endswith(".__init__") and module.startswith(stem + ".")
