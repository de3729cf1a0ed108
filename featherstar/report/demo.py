"""``make demo``: the main job on the embedded default data, written to a report folder."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io import write_json_atomic, write_text_atomic
from . import thesis_values as T


def _f(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return f"{x:.{digits}g}"


def locomotion_report(analysis, sweep, study, figures: dict, out: Path) -> str:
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
    rows += [(f"MRV {k}", v, s.get(k)) for k, v in T.MRV.items()]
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


def run_demo(out) -> Path:
    """Run the locomotion analysis on the shipped reference stroke and write the report.

    Returns the path of ``report.md``.
    """
    from rich.console import Console

    from ..kinematics.reference_data import load_reference_tracks, reference_tracks_path
    from ..performance import analyse, build_model, frequency_sweep, pinnule_angle_study

    console = Console(stderr=True)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with console.status("locomotion: reference stroke analysis ..."):
        arm = load_reference_tracks().arm()
        model = build_model(arm)
        analysis = analyse(model)
        sweep = frequency_sweep(model)
        study = pinnule_angle_study(arm)
    figures = {}
    try:
        from .figures import locomotion_figures
    except ImportError:  # figures module not installed in this build
        locomotion_figures = None
    if locomotion_figures is not None:
        with console.status("locomotion: figures ..."):
            figures = locomotion_figures(analysis, sweep, out / "figures")
    results = {"locomotion": {"swim": analysis.as_dict(), "mrv": sweep.as_dict(),
                              "pinnule_study": study,
                              "tracks": str(reference_tracks_path())}}
    write_json_atomic(out / "results.json", results)
    text = "\n".join(["# FeatherStar demo report", "",
                      "The main job on the embedded default data: the shipped reference stroke "
                      f"(`{reference_tracks_path().name}`) through the locomotion engine.", "",
                      locomotion_report(analysis, sweep, study, figures, out)])
    path = write_text_atomic(out / "report.md", text)
    console.print(f"wrote {path}")
    return path
