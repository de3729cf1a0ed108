"""The command line only parses, calls one library entry and prints (issue 18 item 3).

Two rules, read from the source with :mod:`ast` (nothing is imported or run):

* **short commands**: no function of ``featherstar/cli/*.py`` has a body (the statements after
  its docstring; typer's option signature does not count) longer than :data:`MAX_BODY`
  lines; a command that grows past it is orchestrating, and the chain belongs in a library
  entry (e.g. :func:`featherstar.dispersal.disperse`);
* **science through the faces**: the CLI imports from featherstar only the helpers
  (:data:`HELPERS`) and packages (their ``__init__`` face: ``featherstar.dispersal``,
  ``featherstar.environment``, ...), never a module inside a package, except the imports
  listed in :data:`KNOWN` (what the CLI still reaches past a face). That list may only
  shrink: a new deep import fails, and so does an entry no longer used.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "featherstar"
CLI = sorted((PACKAGE / "cli").glob("*.py"))
#: Longest function body of the CLI, in lines.
MAX_BODY = 60
#: Modules below every chain that the CLI may import from directly.
HELPERS = {"featherstar", "featherstar._typing", "featherstar.errors", "featherstar.io",
           "featherstar.units", "featherstar.validation"}
#: The deep imports the CLI still has, per CLI module: ``module.name`` of each. Remove an
#: entry when its name moves to a face or behind an entry; never add one (export the name
#: from its package's ``__init__``, or write a library entry, instead).
KNOWN = {
    "__init__": set(),
    "common": set(),
    "compare": {
        "featherstar.dispersal.env_compare.compare_environments",
        "featherstar.dispersal.lagrangian.connectivity.check_footprint_parameters",
        "featherstar.dispersal.scenario.Scenario",
        "featherstar.dispersal.scenario_files.load_scenarios",
        "featherstar.dispersal.scenario_files.thesis_scenarios_path",
        "featherstar.report.environment_compare.write_comparison",
    },
    "env": {
        "featherstar.dispersal.habitat_check.check_occurrences",
        "featherstar.dispersal.habitat_check.summary_lines",
        "featherstar.dispersal.scenario.Scenario",
        "featherstar.environment.builder.build_environment",
        "featherstar.environment.config.BuildConfig",
        "featherstar.environment.contract.environment_info",
        "featherstar.environment.contract.open_environment",
        "featherstar.environment.contract.require_variables",
        "featherstar.environment.contract.validate_values",
        "featherstar.environment.contract.write_environment",
        "featherstar.environment.defaults.SHELF_CURRENTS",
        "featherstar.environment.occurrences.read_occurrences",
        "featherstar.environment.perturbation.Perturbation",
        "featherstar.environment.sources.PARAMETRIC_FIELDS",
        "featherstar.environment.sources.source_choices",
        "featherstar.environment.synthetic.synthetic_environment",
        "featherstar.environment.whatif.perturb_environment",
        "featherstar.report.environment_maps.plot_environment",
        "featherstar.report.occurrence_map.plot_occurrence_map",
    },
    "data": set(),
    "dispersal": {
        "featherstar.dispersal.ensemble.ensemble_estimate",
        "featherstar.dispersal.years.YEARS_FILES",
        "featherstar.report.dispersal_maps.plot_arrival_map",
        "featherstar.report.dispersal_maps.plot_scenario_panel",
    },
    "locomotion": {
        "featherstar.kinematics.reference_data.data_dir",
        "featherstar.kinematics.reference_data.load_reference_parameters",
        "featherstar.kinematics.reference_data.write_reference",
        "featherstar.locomotion.stroke_fit.build_stroke_ensemble",
        "featherstar.locomotion.stroke_fit.descriptor_misfit",
        "featherstar.locomotion.stroke_fit.fit_reference_stroke",
        "featherstar.locomotion.strokes.ENSEMBLE_NAME",
        "featherstar.locomotion.strokes.STROKES",
        "featherstar.locomotion.strokes.load_stroke_parameters",
        "featherstar.locomotion.strokes.stroke_parameters_path",
        "featherstar.locomotion.swimmers.swimmer_comparison",
        "featherstar.report.figures.plot_cot_mass",
    },
    "main": {
        "featherstar.report.demo.run_demo",
        "featherstar.report.dispersal_outcomes.dispersal_section",
        "featherstar.report.dispersal_outcomes.existing_block",
        "featherstar.report.reproduction.write_reproduction",
    },
    "track": {
        "featherstar.kinematics.points.read_tracks",
        "featherstar.kinematics.points.write_tracks",
        "featherstar.tracking.cycles.CycleAverage",
        "featherstar.tracking.cycles.average_cycles",
        "featherstar.tracking.cycles.cycles_from_arm",
        "featherstar.tracking.deeplabcut.read_points_file",
        "featherstar.tracking.figures.plot_cycle_average",
        "featherstar.tracking.figures.plot_frames",
        "featherstar.tracking.pipeline.load_config",
        "featherstar.tracking.pipeline.process_figure",
        "featherstar.tracking.pipeline.process_points",
        "featherstar.tracking.pipeline.write_result",
        "featherstar.tracking.video.extract_frames",
        "featherstar.tracking.video.probe_video",
    },
}


def _body_lines(node: ast.FunctionDef) -> int:
    body = node.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]  # the docstring
    return 0 if not body else body[-1].end_lineno - body[0].lineno + 1


def _functions(path: Path) -> list[ast.FunctionDef]:
    return [n for n in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
            if isinstance(n, ast.FunctionDef)]


def _is_package(module: str) -> bool:
    return (PACKAGE.parent.joinpath(*module.split(".")) / "__init__.py").is_file()


def _deep_imports(path: Path) -> set[str]:
    """``module.name`` of every import of *path* from inside a featherstar package."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            pairs = [(a.name, "") for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = ["featherstar", "cli"][: 2 - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            pairs = [(module, a.name) for a in node.names]
        else:
            continue
        for module, name in pairs:
            if module.split(".")[0] != "featherstar" or module in HELPERS:
                continue
            if module.startswith("featherstar.cli") or _is_package(module):
                continue
            out.add(f"{module}.{name}" if name else module)
    return out


@pytest.mark.parametrize("path", CLI, ids=lambda p: p.stem)
def test_no_cli_function_is_longer_than_a_screen(path):
    long = {f.name: n for f in _functions(path) if (n := _body_lines(f)) > MAX_BODY}
    assert not long, (f"{path.name}: {long} (lines of body): move the chain into a library "
                      f"entry, keep the command to parse -> call -> print")


@pytest.mark.parametrize("path", CLI, ids=lambda p: p.stem)
def test_the_cli_reaches_science_only_through_the_faces(path):
    found = _deep_imports(path)
    known = KNOWN.get(path.stem)
    if known is None:
        pytest.skip(f"cli/{path.stem}.py is not held to the face rule yet")
    assert found <= known, (f"cli/{path.name} imports past a package face: "
                            f"{sorted(found - known)}; export the names from the package's "
                            f"__init__ (or give the chain a library entry)")
    assert known <= found, f"stale KNOWN entries for cli/{path.name}: {sorted(known - found)}"


def test_the_rules_catch_a_regression(tmp_path):
    fat = tmp_path / "fat.py"
    fat.write_text("def cmd():\n    '''doc'''\n" + "    x = 1\n" * (MAX_BODY + 1)
                   + "    from ..dispersal.graph import edge_geometry\n"
                   + "    from ..dispersal import simulate\n", encoding="utf-8")
    (fn,) = _functions(fat)
    assert _body_lines(fn) == MAX_BODY + 3
    assert _deep_imports(fat) == {"featherstar.dispersal.graph.edge_geometry"}


def test_the_dispersal_commands_call_their_entries():
    calls = {f.name: {n.func.id for n in ast.walk(f) if isinstance(n, ast.Call)
                      and isinstance(n.func, ast.Name)}
             for f in _functions(PACKAGE / "cli" / "dispersal.py")}
    assert "run_disperse" in calls["disperse"]
    assert "connectivity" in calls["connectivity_cmd"]
    assert "run_ensemble" in calls["scenarios"]
    for command in ("disperse", "connectivity_cmd"):  # the chain is the entry's, not theirs
        assert not calls[command] & {"simulate", "cached_footprints", "load_environment",
                                     "write_run", "connectivity_dataset"}, command

