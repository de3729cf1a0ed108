"""``featherstar compare-environments``: habitat, runs and connectivity of B against A."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, cast

import typer

from .common import cli_errors, console, relay_warnings

if TYPE_CHECKING:
    from .._typing import Productivity


@cli_errors
def compare_environments_cmd(
    a: Annotated[Path, typer.Argument(help="Environment A (ENV.nc), the reference.")],
    b: Annotated[Path, typer.Argument(help="Environment B (ENV.nc), e.g. a what-if of A.")],
    out: Annotated[Path, typer.Option(
        "--out", help="Output folder: comparison.png, comparison.md, comparison.json.")],
    productivity: Annotated[str, typer.Option(
        "--productivity", help="Seabed-energy map of the habitat and the runs: max (best "
        "year, the thesis's), mean, min, cycle, leanest or richest.")] = "max",
    productivity_b: Annotated[str | None, typer.Option(
        "--productivity-b", help="Another map for B (e.g. A = B, max against leanest).")
    ] = None,
    scenarios: Annotated[bool, typer.Option(
        "--scenarios/--no-scenarios", help="Run the 15 thesis scenarios on both (colonised "
        "share and ring closure per origin); --no-scenarios for speed.")] = True,
    scenario_file: Annotated[Path | None, typer.Option(
        "--scenario-file", help="Another scenario TOML (default the thesis file).")] = None,
    connectivity: Annotated[bool, typer.Option(
        "--connectivity/--no-connectivity", help="Compare the region connectivity matrices "
        "(particle-tracking footprints of every habitable cell, cached next to the files)."
    )] = True,
    pelagic_days: Annotated[float, typer.Option(
        "--pelagic-days", help="Larval drift of the connectivity footprints, d.")] = 75.0,
    dpi: Annotated[int, typer.Option("--dpi", min=10, max=1200,
                                     help="Image resolution.")] = 130,
) -> None:
    """Compare two environments: habitat, cells gained and lost, runs and connectivity.

    Side by side: the habitable share and area by sector, the thesis scenarios' colonised
    share and ring closure, the change of the region connectivity (one figure, a Markdown and
    a JSON table).
    """
    from ..dispersal.env_compare import compare_environments
    from ..dispersal.lagrangian.connectivity import check_footprint_parameters
    from ..dispersal.scenario import Scenario
    from ..dispersal.scenario_files import load_scenarios, thesis_scenarios_path
    from ..environment import load_environment
    from ..io import Outputs
    from ..report.environment_compare import write_comparison

    # the modes as given, checked by Scenario (InputError) before any file is read
    mode, mode_b = cast("Productivity", productivity), cast("Productivity | None", productivity_b)
    Scenario(productivity=mode)
    if mode_b is not None:
        Scenario(productivity=mode_b)
    if connectivity:
        check_footprint_parameters(pelagic_days, 4, 3600.0)
    outs = Outputs({"A": a, "B": b, "--scenario-file": scenario_file})
    outs.folder(out, "--out", defer=True)  # the figure and both tables, or none
    env_a, env_b = load_environment(a), load_environment(b)
    chosen = load_scenarios(scenario_file or thesis_scenarios_path()) if scenarios else None
    with outs, relay_warnings():
        result = compare_environments(env_a, env_b, labels=_labels(a, b), paths=(a, b),
                                      productivity=mode, productivity_b=mode_b,
                                      scenarios=chosen, connectivity=connectivity,
                                      pelagic_days=pelagic_days)
        written = write_comparison(result, env_a, out, dpi=dpi)
    total = next(r for r in result.sectors if r["sector"] == "all")
    console.print(
        f"wrote {', '.join(str(p) for p in written.values())}; habitable share "
        f"{100 * (total['share_a'] or 0):.1f} % -> {100 * (total['share_b'] or 0):.1f} %, "
        f"{total['gained']} cells gained, {total['lost']} lost", highlight=False)


def _labels(a: Path, b: Path) -> tuple[str, str]:
    """The file names, or the paths when the names are equal, or A / B when both are."""
    if a.name != b.name:
        return a.name, b.name
    if str(a) != str(b):
        return str(a), str(b)
    return f"A ({a.name})", f"B ({b.name})"


def register(app: typer.Typer) -> None:
    """Add the ``compare-environments`` command."""
    app.command("compare-environments")(compare_environments_cmd)
