"""``make demo``: the main job on the embedded default data, written to a report folder."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..io import write_json_atomic, write_text_atomic
from . import thesis_values as T

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr
    from rich.console import Console

    from .._typing import PathLike
    from ..dispersal.env_compare import EnvironmentComparison
    from ..locomotion import SweepResult, SwimAnalysis


def _f(x: float | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return f"{x:.{digits}g}"


#: Row labels of the MRV quantities (keys of ``SweepResult.as_dict`` and ``thesis_values.MRV``).
_MRV_LABELS = {
    "v_mrv_mm_s": "MRV vertical speed [mm s⁻¹]",
    "u_mrv_mm_s": "MRV horizontal speed [mm s⁻¹]",
    "energy_mrv_cal_h": "MRV energy [cal h⁻¹]",
    "cot_vertical_cal_g_km": "MRV COT, vertical [cal g⁻¹ km⁻¹]",
    "cot_horizontal_cal_g_km": "MRV COT, horizontal [cal g⁻¹ km⁻¹]",
}


def locomotion_report(analysis: SwimAnalysis, sweep: SweepResult, study: list[dict],
                      figures: dict, out: Path) -> str:
    """Markdown section: the locomotion numbers next to the thesis values, and the figures."""
    d = analysis.as_dict()
    m = analysis.crinoid.summary()
    rows = [
        ("volume [cm³] (Tab 5.1)", T.TAB_5_1["volume_cm3"], m["volume_cm3"]),
        ("mass in air [g]", T.TAB_5_1["mass_g"], m["mass_g"]),
        ("weight in water [g]", T.TAB_5_1["weight_in_water_g"], m["weight_in_water_g"]),
        ("brachials", T.TAB_5_1["n_brachials"], m["n_brachials"]),
        ("total thrust [mN] (Sec 5.3)", T.SEC_5_3["thrust_mN"], d["thrust_mN"]),
        ("arm drag [mN]", T.SEC_5_3["arm_drag_mN"], d["arm_drag_mN"]),
        ("body drag [mN]", T.SEC_5_3["body_drag_mN"], d["body_drag_mN"]),
        ("weight [mN]", T.SEC_5_3["weight_mN"], d["weight_mN"]),
        ("vertical speed [mm s⁻¹]", T.SEC_5_3["vertical_speed_mm_s"], d["vertical_speed_mm_s"]),
        ("horizontal speed [mm s⁻¹]", T.SEC_5_3["horizontal_speed_mm_s"],
         d["horizontal_speed_mm_s"]),
        ("max payload [g] (Tab 5.4)", T.SEC_5_3["payload_g"], d["payload_g"]),
        ("energy [cal h⁻¹] (omega = joint)", T.SEC_5_3["energy_cal_h"], d["energy_cal_h"]),
        ("energy [cal h⁻¹] (omega = segment)", T.SEC_5_3["energy_cal_h"],
         d["energy_other_omega_cal_h"]),
        ("COT [cal g⁻¹ km⁻¹]", T.SEC_5_3["cot_cal_g_km"], d["cot_cal_g_km"]),
        ("mean Re (Fig 5.10)", T.REYNOLDS["mean"], d["reynolds"]["mean"]),
        ("max Re", T.REYNOLDS["max"], d["reynolds"]["max"]),
    ]
    s = sweep.as_dict()
    rows += [(f"{_MRV_LABELS[k]} (Tab 5.7)", v, s.get(k)) for k, v in T.MRV.items()]
    lines = ["## Locomotion (reference stroke, 15 fps)", "",
             "| quantity | thesis | ours |", "|---|---|---|"]
    lines += [f"| {name} | {_f(t)} | {_f(o)} |" for name, t, o in rows]
    lines += ["", "### Pinnule angle (Tab 5.5)", "", "| angle | thesis thrust [mN] | ours | "
              "thesis payload [g] | ours |", "|---|---|---|---|---|"]
    for r in study:
        ang = r["pinnule_angle_deg"]
        tm, tt, _ = T.TAB_5_5[None if ang is None else int(round(ang))]
        lines.append(f"| {'without' if ang is None else f'{ang:g}°'} | {_f(tt)} | "
                     f"{_f(r['thrust_mN'])} | {_f(tm)} | {_f(r['payload_g'])} |")
    lines += ["", "### Stroke-frequency sweep (Tab 5.7)", "",
              "| fps | f [Hz] | v [mm s⁻¹] | u [mm s⁻¹] | E [cal h⁻¹] | COT [cal g⁻¹ km⁻¹] |",
              "|---|---|---|---|---|---|"]
    for r in s["sweep"]:
        lines.append(f"| {r['fps']:g} | {r['frequency_hz']:.2f} | {_f(r['v_mm_s'])} | "
                     f"{_f(r['u_mm_s'])} | {_f(r['energy_cal_h'])} | {_f(r['cot_cal_g_km'])} |")
    if figures:
        lines += ["", "### Figures", ""]
        for name, paths in figures.items():
            png = [p for p in paths if Path(p).suffix == ".png"]
            if png:
                lines.append(f"![{name}]({Path(png[0]).relative_to(out).as_posix()})")
    lines += ["", "Full comparison with every SPEC switch: `docs/reproduction.md`.", ""]
    return "\n".join(lines)




def environment_report(info: dict, maps: list, out: Path) -> str:
    """Markdown section of the default environment (Sec 5.7)."""
    rows = [("habitable share, all ocean cells", "–", info.get("habitable_share")),
            ("habitable share, ocean south of 60°S (mean map)", "6-9 % by year (Fig 5.30)",
             info.get("habitable_share_south_of_60")),
            ("mean NPP [g_C m⁻² d⁻¹]", "0.0016-0.6 (range, Fig 5.27)", info.get("mean_npp")),
            ("current speed median [m s⁻¹]", "–", info.get("current_speed_p50")),
            ("current speed 95th percentile [m s⁻¹]", "–", info.get("current_speed_p95")),
            ("tidal speed median [m s⁻¹]", "mm s⁻¹ to m s⁻¹", info.get("tidal_speed_p50"))]
    lines = ["## Environment (default: observed chlorophyll and sea ice, ferret-datasets "
             "climatologies, Sec 4.7)", "",
             "| quantity | thesis | ours |", "|---|---|---|"]
    for name, thesis, ours in rows:
        shown = f"{ours:.3g}" if isinstance(ours, float) else "–"
        if "share" in name and isinstance(ours, float):
            shown = f"{100 * ours:.1f} %"
        lines.append(f"| {name} | {thesis} | {shown} |")
    lines += ["", "What each field rests on (`featherstar env info`; `docs/decisions.md`):", ""]
    lines += [f"- {field}: {text}" for field, text in info.get("field_provenance", {}).items()]
    lines.append("")
    for path in maps:
        lines.append(f"![{Path(path).stem}]({Path(path).relative_to(out).as_posix()})")
    return "\n".join(lines) + "\n"


def dispersal_report(table: pd.DataFrame, panel: Path, habitat: Path, out: Path,
                     outcomes: str = "") -> str:
    """Markdown section of the 15 thesis scenarios (Sec 5.8, Tab 5.10) and their outcomes."""
    from ..dispersal.comparison import comparison_markdown

    return "\n".join(["## Dispersal (the 15 thesis scenarios on the default environment, "
                      "Sec 5.8)", "",
                      comparison_markdown(table).replace("# ", "### ", 1), "", outcomes,
                      f"![scenario panel]({panel.relative_to(out).as_posix()})",
                      f"![habitable and drift-reachable]({habitat.relative_to(out).as_posix()})",
                      ""])


def run_demo(out: PathLike, *, environment: bool = True, dispersal: bool = True,
             resolution: float | None = None, workers: int = 2,
             stroke: str | None = "default", whatif: bool = True) -> Path:
    """The main job on the embedded default data, written to *out*.

    Locomotion on the shipped reference stroke; the default environment built from Debian's
    ferret-datasets (``environment``); a small scenario set of the thesis on it through the
    dask.distributed ensemble (``dispersal``). Returns the path of ``report.md``.

    Parameters
    ----------
    out : str or Path
        Output folder.
    environment, dispersal : bool
        Include the environment build and the dispersal scenarios.
    resolution : float, optional
        Grid cell size of the environment [m] (default 8 322.29 m, 801 x 801).
    workers : int
        Workers of the local dask cluster for the scenarios.
    stroke : str, optional
        ``default``, ``speed-calibrated``, ``kinematic-only`` or a stroke file
        (:func:`featherstar.locomotion.load_stroke`).
    whatif : bool
        With the environment: the what-if section (best year against the leanest year, and
        the ice edge 2° further north; :func:`whatif_report`).
    """
    from rich.console import Console

    from ..kinematics.reference_data import reference_tracks_path
    from ..locomotion import (
        analyse,
        build_model,
        frequency_sweep,
        load_stroke,
        pinnule_angle_study,
        stroke_label,
    )

    console = Console(stderr=True, markup=False, highlight=False)  # paths print verbatim
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with console.status("locomotion: reference stroke analysis ..."):
        arm = load_stroke(stroke)
        model = build_model(arm)
        analysis = analyse(model)
        sweep = frequency_sweep(model)
        study = pinnule_angle_study(arm)
    from .figures import locomotion_figures

    with console.status("locomotion: figures ..."):
        figures = locomotion_figures(analysis, sweep, out / "figures")
    results = {"locomotion": {"swim": analysis.as_dict(), "mrv": sweep.as_dict(),
                              "pinnule_study": study,
                              "tracks": str(reference_tracks_path()),
                              "stroke": stroke_label(stroke)}}
    sections = [locomotion_report(analysis, sweep, study, figures, out)]
    if environment:
        env, info, maps = _demo_environment(out, resolution, console)
        results["environment"] = info
        sections.append(environment_report(info, maps, out))
        if dispersal:
            table, panel, habitat, outcomes = _demo_dispersal(env, out, workers, console)
            results["dispersal"] = table.to_dict(orient="records")
            sections.append(dispersal_report(table, panel, habitat, out, outcomes))
        if whatif:
            text, summary = _demo_whatif(env, out, console)
            results["whatif"] = summary
            sections.append(text)
    write_json_atomic(out / "results.json", results)
    text = "\n".join(["# FeatherStar demo report", "",
                      "The main job on the embedded default data: the shipped reference stroke "
                      f"(`{stroke_label(stroke)}`) through the locomotion engine, the "
                      "default Southern Ocean environment and the thesis's 15 dispersal "
                      "scenarios.", "", *sections])
    path = write_text_atomic(out / "report.md", text)
    console.print(f"wrote {path}")
    return path


def whatif_report(comparisons: dict[str, tuple[EnvironmentComparison, dict[str, Path]]],
                  out: Path) -> str:
    """Markdown section of the demo's what-ifs: each comparison's tables and figure."""
    from .environment_compare import environment_comparison_markdown

    lines = ["## What if? (issue 19: a lean year, a further-north ice edge)", "",
             "The habitat of *P. kerguelensis* on the best-year map (the thesis's choice) "
             "against the leanest year of the same environment, and against the environment "
             "rebuilt with the sea-ice edge 2° of latitude further north "
             "(`featherstar env perturb env.nc --ice-edge +2deg`: ice season, ice-algae and "
             "ocean NPP, seabed energy and habitat recomputed, the tides reused). To keep the "
             "demo short these comparisons are the habitat part only; `featherstar "
             "compare-environments A.nc B.nc --out DIR` adds the 15 thesis scenarios and the "
             "region connectivity.", ""]
    for title, (comparison, files) in comparisons.items():
        lines.append(environment_comparison_markdown(comparison, title=title, level=3))
        lines.append(f"![{title}]({files['figure'].relative_to(out).as_posix()})")
        lines.append("")
    return "\n".join(lines)


def _demo_whatif(env: xr.Dataset, out: Path, console: Console) -> tuple[str, dict]:
    from ..dispersal.env_compare import compare_environments
    from ..environment.perturbation import Perturbation
    from ..environment.whatif import perturb_environment
    from .environment_compare import write_comparison

    folder = out / "whatif"
    comparisons = {}
    with console.status("what-if: best year against the leanest year ..."):
        lean = compare_environments(env, env, labels=("best year", "leanest year"),
                                    productivity="max", productivity_b="leanest",
                                    connectivity=False)
        comparisons["Best year against the leanest year"] = (
            lean, write_comparison(lean, env, folder / "leanest_year"))
    with console.status("what-if: the ice edge 2 deg further north (rebuilding) ..."):
        north = perturb_environment(env, Perturbation(ice_edge_shift=2.0),
                                    source=out / "env.nc")
        ice = compare_environments(env, north, labels=("env.nc", "ice edge +2°"),
                                   paths=(out / "env.nc", None), connectivity=False)
        comparisons["The sea-ice edge 2° further north"] = (
            ice, write_comparison(ice, env, folder / "ice_edge_north"))
    summary = {title: c.as_dict() for title, (c, _) in comparisons.items()}
    return whatif_report(comparisons, out), summary


def _demo_environment(out: Path, resolution: float | None,
                      console: Console) -> tuple[xr.Dataset, dict, list[Path]]:
    from ..environment.builder import demo_environment
    from ..environment.config import BuildConfig
    from ..environment.contract import environment_info, write_environment
    from .environment_maps import plot_environment

    settings = BuildConfig() if resolution is None else BuildConfig(resolution=resolution)
    with console.status("environment: building the default environment ..."):
        env = demo_environment(settings)
        write_environment(env, out / "env.nc")
    with console.status("environment: maps ..."):
        maps = plot_environment(env, out / "env_maps")
    return env, environment_info(env, source=out / "env.nc"), maps


def _demo_dispersal(env: xr.Dataset, out: Path, workers: int,
                    console: Console) -> tuple[pd.DataFrame, Path, Path, str]:
    from ..dispersal import drift_reachable
    from ..dispersal.comparison import comparison_table
    from ..dispersal.ensemble import run_ensemble
    from ..dispersal.scenario_files import load_scenarios, thesis_scenarios_path
    from .dispersal_maps import plot_habitat_map, plot_scenario_panel
    from .dispersal_outcomes import outcomes_from_runs

    chosen = load_scenarios(thesis_scenarios_path())
    folder = out / "dispersal"
    ensemble = run_ensemble(env, chosen, out_dir=folder, workers=workers, progress=True)
    panel = plot_scenario_panel(ensemble, env, folder / "panel.png")
    habitat = plot_habitat_map(drift_reachable(env), env, folder / "habitat_drift.png",
                               title="Habitable (yellow) and drift-reachable cells (Fig 5.35)")
    outcomes = outcomes_from_runs({s.name: folder / "runs" / f"{s.name}.nc" for s in chosen},
                                  title="Thesis statements (Sec 5.8) on these runs")
    return comparison_table(ensemble), Path(panel), Path(habitat), outcomes
