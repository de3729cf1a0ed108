"""``docs/reproduction.md``: every published locomotion number next to ours, computed here.

Run ``featherstar reproduction --out docs/reproduction.md`` to regenerate; every number in the
file comes from this module running the model.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import FeatherStarError
from . import thesis_values as T

if TYPE_CHECKING:
    from .._typing import PathLike
    from ..kinematics import TrackedArm
    from ..locomotion import StrokeEnsemble, SweepResult, SwimAnalysis


def _f(x: float | np.integer | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    if isinstance(x, int | np.integer):
        return str(int(x))
    return f"{x:.{digits}g}"


def _dev(ours: float | None, thesis: float | None) -> str:
    if thesis in (None, 0) or ours is None or not np.isfinite(ours):
        return "–"
    dev = 100.0 * (ours - thesis) / abs(thesis)
    return f"{dev:+.1f} %" if abs(dev) < 10 else f"{dev:+.0f} %"


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def kinematic_only_stroke() -> TrackedArm | None:
    """The reference stroke refitted without the thrust target, if its parameters ship."""
    from ..kinematics.reference import stroke_arm
    from ..kinematics.reference_data import data_dir, load_reference_parameters

    path = data_dir() / "reference_stroke_kinematic_only.toml"
    if not path.is_file():
        return None
    return stroke_arm(load_reference_parameters(path)[0])


def _loads(a: SwimAnalysis) -> dict:
    """Peak joint loads of Sec 5.4 from an analysis (power / recovery stroke split)."""
    power = a.performance.forces.pose.mean(axis=1) > 0.4  # power-stroke frames (Sec 5.2)
    base_moment = np.abs(a.loads.moment[:, 0]) * 1e3
    return {"max_lateral_force_mN": float(a.loads.force[..., 0].max() * 1e3),
            "max_backward_force_mN": float(a.loads.force[..., 1].min() * 1e3),
            "max_moment_mNm": float(base_moment[power].max()) if power.any() else None,
            "recovery_moment_mNm": float(base_moment[~power].max())
            if (~power).any() else None}


def _payload_at_mrv(sweep: SweepResult) -> float | None:
    rows = sweep.table()
    v = np.array([r["v_mm_s"] for r in rows])
    pay = np.array([r["payload_g"] for r in rows])
    ok = np.isfinite(v)
    return float(np.interp(sweep.mrv.v_mrv * 1e3, v[ok], pay[ok])) if sweep.mrv else None


def stroke_results(arm: TrackedArm, *, study: bool = True, swimmers: bool = True) -> dict:
    """Everything the report shows for one stroke (default options)."""
    from ..locomotion import analyse, build_model, frequency_sweep, pinnule_angle_study
    from ..locomotion.stroke_fit import descriptor_misfit
    from ..locomotion.swimmers import swimmer_comparison

    model = build_model(arm)
    a = analyse(model)
    sweep = frequency_sweep(model)
    out: dict[str, Any] = {  # JSON-like: the parts' dicts, numbers and None
        "swim": a.as_dict() | {"peak_base_moment_mNm": a.peak_base_moment * 1e3},
        "loads": _loads(a), "sweep": sweep.as_dict(), "payload_mrv_g": _payload_at_mrv(sweep),
        "descriptor_misfit": descriptor_misfit(model.kinematics)}
    if study:
        out["pinnule_study"] = pinnule_angle_study(arm)
    if swimmers and sweep.mrv is not None:
        out["swimmers"] = swimmer_comparison(model, sweep)
    th = analyse(model, moment="thesis")
    out["thesis_moment"] = th.as_dict() | {"peak_base_moment_mNm": th.peak_base_moment * 1e3}
    out["thesis_moment_loads"] = _loads(th)
    return out


def _angle_key(angle: float | None) -> str:
    return "without" if angle is None else f"{angle:g}"


def _ensemble_results(ensemble: StrokeEnsemble) -> dict:
    from ..locomotion.ensemble import summarise_members

    rows = []
    for arm in ensemble.arms():
        r = stroke_results(arm, swimmers=False)
        r["sweep"]["sweep"] = {f"{x['fps']:g}": x for x in r["sweep"]["sweep"]}
        r["pinnule_study"] = {_angle_key(x["pinnule_angle_deg"]): x for x in r["pinnule_study"]}
        rows.append(r)
    out = summarise_members(rows)
    out["members"] = len(rows)
    out["criterion"] = ensemble.criterion
    return out


def compute(arm: TrackedArm | None = None) -> dict:
    """Run every analysis the reproduction report needs; returns plain numbers."""
    from ..hydrodynamics import HydroOptions
    from ..kinematics.reference_data import load_reference_tracks
    from ..locomotion import AnalysisOptions, analyse, build_model, frequency_sweep
    from ..locomotion.strokes import load_stroke, load_stroke_ensemble
    from ..morphology import load_species, virtual_crinoid
    from ..seawater import seawater_properties
    from ..seawater.kuder2011 import kuder2011_viscosity

    arm = arm if arm is not None else load_reference_tracks().arm()
    res: dict = {"seawater": {}}
    for (t, p, x), _ in T.TAB_5_6.items():
        k = seawater_properties(t, p, x).as_dict()
        g = seawater_properties(t, p, x, method="teos10").as_dict()
        pure = float(kuder2011_viscosity(t, p, x, water_density="pure"))
        res["seawater"][(t, p, x)] = {"kuder2011": k, "teos10": g, "pure_mu": pure}
    res["morphology"] = virtual_crinoid().summary()
    res["strokes"] = {"default": stroke_results(arm)}
    try:
        res["strokes"]["speed-calibrated"] = stroke_results(load_stroke("speed-calibrated"))
    except FeatherStarError:  # not shipped in this installation
        pass
    try:
        res["ensemble"] = _ensemble_results(load_stroke_ensemble())
    except FeatherStarError:
        res["ensemble"] = None
    base = AnalysisOptions()
    model = build_model(arm, options=base)
    res["default"] = res["strokes"]["default"]["swim"]
    res["no_added_mass"] = analyse(model, added_mass=False).as_dict()
    alternatives = {
        "pinnule_z = thesis": replace(base, hydro=HydroOptions(pinnule_z="thesis")),
        "pinnule_normal = combined": replace(base, hydro=HydroOptions(pinnule_normal="combined")),
        "smooth_passes = 1": replace(base, smooth_passes=1),
    }
    res["alternatives"] = {}
    for name, opt in alternatives.items():
        res["alternatives"][name] = analyse(build_model(arm, options=opt)).as_dict()
    sp = load_species()
    teos = replace(sp, water=replace(sp.water, method="teos10"))
    res["alternatives"]["seawater = teos10"] = analyse(build_model(arm, teos, base)).as_dict()
    kin_only = kinematic_only_stroke()
    if kin_only is not None:
        res["alternatives"]["stroke fitted to the kinematic descriptors only"] = analyse(
            build_model(kin_only, options=base)).as_dict()
    res["sweep"] = res["strokes"]["default"]["sweep"]
    res["sweep_segment"] = frequency_sweep(model, omega="segment").as_dict()
    res["sweep_thesis_moment"] = frequency_sweep(model, moment="thesis").as_dict()
    return res


def _rng(d: object, digits: int = 3) -> str:
    """Ensemble range "min–max" of a summary entry (or "–")."""
    if not isinstance(d, dict) or d.get("min") is None:
        return "–"
    return f"{_f(d['min'], digits)}–{_f(d['max'], digits)}"


def _pct_rng(d: object) -> str:
    if not isinstance(d, dict) or d.get("min") is None:
        return "–"
    return f"{d['min']:+.2%} … {d['max']:+.2%}"


def _get(d: object, *keys: str) -> object:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def _acceptance_rows(cal: dict) -> list:
    """Acceptance of the speed-calibrated stroke, computed against the thesis."""
    rows = []
    s, sw = cal["swim"], cal["sweep"]

    def row(name: str, ours: float | None, thesis: float, lo: float, hi: float) -> None:
        dev = 100.0 * (ours - thesis) / thesis if ours is not None and np.isfinite(ours) else None
        ok = dev is not None and lo <= dev <= hi
        rows.append([name, _f(thesis), _f(ours), "–" if dev is None else f"{dev:+.1f} %",
                     f"{lo:+g} … {hi:+g} %", "yes" if ok else "**no**"])

    row("T0 [mN]", s["thrust_mN"], T.SEC_5_3["thrust_mN"], -3, 3)
    row("v at 15 fps [mm s⁻¹]", s["vertical_speed_mm_s"], T.SEC_5_3["vertical_speed_mm_s"], -3, 3)
    for i, r in enumerate(sw["sweep"]):
        fps = int(round(r["fps"]))
        if fps == 15:
            continue
        band = 12 if fps == 6 else 6
        row(f"v at {fps} fps [mm s⁻¹]", r["v_mm_s"], T.TAB_5_7["v_mm_s"][i], -band, band)
    row("MRV v [mm s⁻¹]", sw.get("v_mrv_mm_s"), T.MRV["v_mrv_mm_s"], -8, 8)
    for i, r in enumerate(sw["sweep"]):
        row(f"u at {r['fps']:g} fps [mm s⁻¹]", r["u_mm_s"], T.TAB_5_7["u_mm_s"][i], -15, 0)
    row("MRV u [mm s⁻¹]", sw.get("u_mrv_mm_s"), T.MRV["u_mrv_mm_s"], -15, 0)
    return rows


def reproduction_markdown(res: dict | None = None, figure_dir: str | None = None) -> str:
    """Render ``docs/reproduction.md`` from :func:`compute` results.

    *figure_dir* is the folder of the figures, relative to the Markdown file, that
    :func:`write_reproduction` writes (linked when given). The sections follow one another
    in the order of the helpers below.
    """
    res = res or compute()
    strokes = res["strokes"]
    ens = res.get("ensemble")
    cal = strokes.get("speed-calibrated")
    lines = _intro_lines(strokes, cal, ens)
    lines += _identification_lines(res["default"], strokes, ens)
    if cal:
        lines += _acceptance_lines(cal)
    lines += _seawater_lines(res)
    lines += _morphology_lines(res)
    lines += _force_split_lines(strokes, ens)
    lines += _reynolds_lines(strokes, ens)
    lines += _alternatives_lines(res)
    lines += _payload_lines(res, ens)
    lines += _pinnule_angle_lines(strokes, ens)
    lines += _sweep_lines(res, ens)
    lines += _joint_load_lines(strokes, ens)
    lines += _swimmer_lines(strokes, figure_dir)
    lines += ["", "## Where we differ by more than 10 %, and why", "", *WHY, ""]
    return "\n".join(lines)


def _intro_lines(strokes: dict, cal: dict | None, ens: dict | None) -> list[str]:
    """Title, provenance and the kinds of stroke shown."""
    lines = [
        "# Reproduction of the thesis's locomotion numbers",
        "",
        "Generated by `featherstar reproduction --out docs/reproduction.md` (module",
        "`featherstar.report.reproduction`): every number below that is not the thesis's comes",
        "from running the model with the defaults of `../shared/SPEC.md`. Thesis values are as",
        "printed. *Δ* is ours relative to the thesis.",
        "",
        "Three kinds of stroke are shown (`featherstar swim --stroke default|speed-calibrated`,",
        "`--stroke-ensemble`):",
        "",
        "- **default** — fitted to the published kinematic descriptors and T₀ = 13.72 mN: the",
        "  stroke that honours the published kinematics (descriptor misfit "
        f"{_f(strokes['default']['descriptor_misfit'])}).",
    ]
    if cal:
        lines += ["- **speed-calibrated** — fitted to the descriptors, T₀ and v(15 fps) = 36.3 "
                  "mm s⁻¹; it gives up descriptor fit for the speed (descriptor misfit "
                  f"{_f(cal['descriptor_misfit'])}; 1 = every descriptor off by its fit scale)."]
    if ens:
        lines += [f"- **ensemble** — {ens['members']} strokes the published data do not tell "
                  f"apart: {ens['criterion']}. Shown as the range min–max."]
    return lines


def _identification_lines(d: dict, strokes: dict, ens: dict | None) -> list[str]:
    """What the published data pin down and what they leave open (ensemble ranges)."""
    lines = [
        "",
        "## What the published data pin down",
        "",
        "- **Pinned down:** the zero-speed thrust T₀ and the payload T₀/g (fitted; Tab 5.4–5.5),",
        "  the body's mass and weight (Tab 5.1), the seawater (Tab 5.6), and — once v(15 fps) is",
        "  calibrated — the vertical speeds at the other stroke frequencies and the MRV speed",
        "  (held out of the fit; see the acceptance table).",
        "- **Not pinned down:** the swimming energy E and everything built on it (COT, E at the",
        "  MRV), the joint moments, and the share of Reynolds numbers below 1. No number is",
        "  claimed for them beyond the ensemble range and the floor (net work on the water ÷ η),",
        "  which every physical option stays above. The horizontal speed u stays low by about a",
        "  tenth with every stroke.",
    ]
    if ens:
        e, es = _get(ens, "swim", "energy_cal_h"), _get(ens, "swim", "energy_other_omega_cal_h")
        mo = _get(ens, "loads", "max_moment_mNm")
        m0 = strokes["default"]["loads"]["max_moment_mNm"]
        lines += [f"  E(15 fps) is {_f(d['energy_cal_h'])} cal h⁻¹ for the default stroke and "
                  f"{_rng(e)} over the ensemble (ω = segment: {_f(d['energy_other_omega_cal_h'])}"
                  f" and {_rng(es)}); the peak base moment {_f(m0)} and {_rng(mo)} mN m. "
                  "The ensemble's spread is conditional on its criterion "
                  "and on the 8-parameter stroke family: it is a lower bound of what the data "
                  "leave open."]
    return [*lines, ""]


def _acceptance_lines(cal: dict) -> list[str]:
    """The acceptance table of the speed-calibrated stroke."""
    return ["## Acceptance of the speed-calibrated stroke", "",
            "T₀ and v(15 fps) are fitted; every other row is held out of the fit.", "",
            _table(["quantity", "thesis", "speed-calibrated", "Δ", "band", "within"],
                   _acceptance_rows(cal)), ""]


def _seawater_lines(res: dict) -> list[str]:
    """Tab 5.6: density and viscosity with kuder2011, TEOS-10 and the pure-water reading."""
    rows = []
    for key, (rho, mu, nu) in T.TAB_5_6.items():
        s = res["seawater"][key]
        k, g = s["kuder2011"], s["teos10"]
        cond = f"{key[0]} °C, {key[1]} MPa, x = {key[2]}"
        rows.append([cond, "ρ [kg m⁻³]", f"{rho:.2f}", f"{k['density']:.2f}",
                     f"{g['density']:.2f} ({_dev(g['density'], rho)})", "–"])
        rows.append([cond, "μ [Pa s]", f"{mu:.3e}", f"{k['dynamic_viscosity']:.3e}",
                     f"{g['dynamic_viscosity']:.3e} ({_dev(g['dynamic_viscosity'], mu)})",
                     f"{s['pure_mu']:.3e} ({_dev(s['pure_mu'], mu)})"])
        rows.append([cond, "ν [m² s⁻¹]", f"{nu:.3e}", f"{k['kinematic_viscosity']:.3e}",
                     f"{g['kinematic_viscosity']:.3e} ({_dev(g['kinematic_viscosity'], nu)})",
                     "–"])
    return ["## Tab 5.6 — seawater", "",
            _table(["condition", "quantity", "thesis", "ours (kuder2011)", "alternative: teos10",
                    "alternative: pure-water ρ in Eq 4.42"], rows),
            "", "`kuder2011` reproduces every printed digit only with the seawater density fed "
            "into the pure-water viscosity (SPEC §1). TEOS-10 with Sharqawy (2010) is denser "
            "and more viscous; its effect on the swimming numbers is in the alternatives "
            "table below. The water does not depend on the stroke."]


def _morphology_lines(res: dict) -> list[str]:
    """Tab 5.1: the virtual crinoid."""
    m = res["morphology"]
    rows = [[k, _f(v), _f(m[k], 4), _dev(m[k], v)] for k, v in T.TAB_5_1.items()]
    return ["", "## Tab 5.1 — virtual crinoid (kinematic mean model)", "",
            _table(["quantity", "thesis", "ours", "Δ"], rows)]


def _head(names: Sequence[str], ens: dict | None) -> list[str]:
    """Columns of the per-stroke tables: quantity, thesis, one per stroke, the ensemble range."""
    return ["quantity", "thesis", *[f"{n}" for n in names]] + (["ensemble range"] if ens else [])


def _compare(label: str, thesis: float | str | None, values: Sequence[float | None],
             ens: dict | None, ens_entry: object, digits: int = 3) -> list[str]:
    """One row of a per-stroke table: thesis, each stroke's value (with Δ), ensemble range."""
    cells = [label, _f(thesis, digits) if isinstance(thesis, float | int) else
             (thesis if thesis is not None else "–")]
    for v in values:
        cells.append(_f(v, digits) + (f" ({_dev(v, thesis)})" if isinstance(thesis, float)
                                      and v is not None else ""))
    if ens:
        cells.append(_rng(ens_entry, digits))
    return cells


#: Sec 5.3 quantities of the force-split table (and of the alternatives' check).
_SWIM_KEYS = ["thrust_mN", "arm_drag_mN", "weight_mN", "body_drag_mN", "vertical_speed_mm_s",
              "horizontal_speed_mm_s", "payload_g"]


def _force_split_lines(strokes: dict, ens: dict | None) -> list[str]:
    """Sec 5.3: force split, speeds and energy at 15 fps, with the work balance."""
    names = list(strokes)
    rows = [_compare(k, T.SEC_5_3[k], [strokes[n]["swim"][k] for n in names], ens,
                     _get(ens, "swim", k)) for k in _SWIM_KEYS]
    for k, label in (("energy_cal_h", "energy_cal_h (not identified)"),
                     ("cot_cal_g_km", "cot_cal_g_km (not identified)"),
                     ("energy_other_omega_cal_h", "energy_cal_h with omega = segment"),
                     ("fluid_work_energy_cal_h", "floor: net work on the water and against "
                                                 "gravity ÷ η")):
        thesis = T.SEC_5_3.get(k, T.SEC_5_3["energy_cal_h"] if "omega" in k else None)
        rows.append(_compare(label, thesis, [strokes[n]["swim"][k] for n in names], ens,
                             _get(ens, "swim", k)))
    rows.append(["work-balance residual (added mass on, pose switching)", "–",
                 *[f"{strokes[n]['swim']['work_balance_residual']:+.2%}" for n in names],
                 *([_pct_rng(_get(ens, "swim", "work_balance_residual"))] if ens else [])])
    return ["", "## Sec 5.3 — force split, speeds and energy at 15 fps", "",
            _table(_head(names, ens), rows)]


def _reynolds_lines(strokes: dict, ens: dict | None) -> list[str]:
    """Fig 5.10: statistics of the segment Reynolds numbers."""
    names = list(strokes)
    rows = [_compare(k, v, [strokes[n]["swim"]["reynolds"][k] for n in names], ens,
                     _get(ens, "swim", "reynolds", k)) for k, v in T.REYNOLDS.items()]
    rows.append(_compare("share_above_2000", "0",
                         [strokes[n]["swim"]["reynolds"]["share_above_2000"] for n in names],
                         ens, _get(ens, "swim", "reynolds", "share_above_2000")))
    return ["", "### Reynolds numbers (Fig 5.10)", "",
            _table(["statistic", *_head(names, ens)[1:]], rows)]


def _alternatives_lines(res: dict) -> list[str]:
    """SPEC switches and model alternatives on the default stroke (moves of more than 2 %)."""
    d = res["default"]
    strokes = res["strokes"]
    akeys = [*_SWIM_KEYS, "energy_cal_h", "cot_cal_g_km"]
    rows = []
    for name, alt in res["alternatives"].items():
        moved = {k: alt[k] for k in akeys if np.isfinite(d[k]) and d[k] != 0
                 and abs(alt[k] - d[k]) > 0.02 * abs(d[k])}
        if not moved:
            rows.append([name, "all within 2 %", ""])
            continue
        rows.append([name, ", ".join(f"{k} {_f(alt[k])} ({_dev(alt[k], d[k])} vs default)"
                                     for k in moved), ""])
    na = res["no_added_mass"]
    rows.append(["added mass off (inverse dynamics)",
                 f"energy_cal_h {_f(na['energy_cal_h'])} "
                 f"({_dev(na['energy_cal_h'], d['energy_cal_h'])} vs default)", ""])
    rows.append(["omega = segment (Eq 4.81 literal)",
                 f"energy_cal_h {_f(d['energy_other_omega_cal_h'])} "
                 f"({_dev(d['energy_other_omega_cal_h'], d['energy_cal_h'])} vs default)", ""])
    for n in strokes:
        th = strokes[n]["thesis_moment"]
        rows.append([f"moment = thesis (Eq 4.71 as printed; reproduction device), {n} stroke",
                     f"energy_cal_h {_f(th['energy_cal_h'])} (omega = segment "
                     f"{_f(th['energy_other_omega_cal_h'])}), peak base moment "
                     f"{_f(th['peak_base_moment_mNm'])} mN m, work-balance residual "
                     f"{th['work_balance_residual']:+.0%}; floor "
                     f"{_f(th['fluid_work_energy_cal_h'])} cal h⁻¹",
                     "below the floor: not physical" if th["energy_cal_h"]
                     < th["fluid_work_energy_cal_h"] else ""])
    return ["", "### SPEC switches and model alternatives (default stroke)", "",
            "Each row changes one switch from the default; listed when it moves a number by "
            "more than 2 %.", "", _table(["alternative", "effect", "note"], rows)]


def _payload_lines(res: dict, ens: dict | None) -> list[str]:
    """Tab 5.4: body mass and payload."""
    strokes = res["strokes"]
    names = list(strokes)
    m = res["morphology"]
    rows = [["wet mass [g]", "5.57", *[_f(m["mass_g"])] * len(names),
             *([_f(m["mass_g"])] if ens else [])],
            ["mass in water [g]", "0.29", *[_f(m["weight_in_water_g"])] * len(names),
             *([_f(m["weight_in_water_g"])] if ens else [])],
            _compare("max payload Avg_kin [g]", 1.40, [strokes[n]["swim"]["payload_g"]
                                                       for n in names], ens,
                     _get(ens, "swim", "payload_g")),
            _compare("max payload at MRV [g]", 0.73, [strokes[n]["payload_mrv_g"] for n in names],
                     ens, _get(ens, "payload_mrv_g")),
            ["max payload Avg_dyn (53 cycles) [g]", "1.36 ± 0.26",
             *["– (needs the 53 tracked cycles, not published)"] * len(names),
             *(["–"] if ens else [])]]
    return ["", "## Tab 5.4 — body mass and payload", "", _table(_head(names, ens), rows)]


def _pinnule_angle_lines(strokes: dict, ens: dict | None) -> list[str]:
    """Tab 5.5: thrust and vertical speed at each pinnule angle of attack."""
    names = list(strokes)
    rows = []
    for i, r in enumerate(strokes["default"]["pinnule_study"]):
        ang = r["pinnule_angle_deg"]
        key = None if ang is None else int(round(ang))
        tm, tt, tv = T.TAB_5_5[key]
        label = "without" if ang is None else f"{ang:g}°"
        for qty, thesis, digits in (("thrust_mN", tt, 3), ("vertical_speed_mm_s", tv, 3)):
            vals = [strokes[n]["pinnule_study"][i][qty] for n in names]
            rows.append(_compare(f"{label} {qty}", thesis, vals, ens,
                                 _get(ens, "pinnule_study", _angle_key(ang), qty), digits))
    return ["", "## Tab 5.5 — pinnule angle of attack", "",
            _table(["angle, quantity", *_head(names, ens)[1:]], rows),
            "", "Payload = thrust / g in every row (Tab 5.5 mass column)."]


def _sweep_lines(res: dict, ens: dict | None) -> list[str]:
    """Tab 5.7: the stroke-frequency sweep per column and the MRV."""
    strokes = res["strokes"]
    names = list(strokes)
    columns = _head(names, ens)[1:]
    lines = ["", "## Tab 5.7 — stroke-frequency sweep and MRV", ""]
    for col, label in (("v_mm_s", "v [mm s⁻¹]"), ("u_mm_s", "u [mm s⁻¹]"),
                       ("energy_cal_h", "E [cal h⁻¹] (not identified)"),
                       ("cot_cal_g_km", "COT [cal g⁻¹ km⁻¹] (not identified)")):
        rows = []
        for i, r in enumerate(strokes["default"]["sweep"]["sweep"]):
            fps = r["fps"]
            vals = [strokes[n]["sweep"]["sweep"][i][col] for n in names]
            rows.append(_compare(f"{fps:g} fps ({T.TAB_5_7['frequency_hz'][i]:.2f} Hz)",
                                 float(T.TAB_5_7[col][i]), vals, ens,
                                 _get(ens, "sweep", "sweep", f"{fps:g}", col)))
        lines += [f"**{label}**", "", _table(["fps", *columns], rows), ""]
    rows = []
    for k, v in T.MRV.items():
        rows.append(_compare(k + ("" if k in ("v_mrv_mm_s", "u_mrv_mm_s") else
                                  " (not identified)"), v,
                             [strokes[n]["sweep"].get(k) for n in names], ens,
                             _get(ens, "sweep", k)))
    s_seg, s_th = res["sweep_segment"], res["sweep_thesis_moment"]
    rows.append(["energy_mrv_cal_h, default stroke, omega = segment", _f(T.MRV["energy_mrv_cal_h"]),
                 _f(s_seg.get("energy_mrv_cal_h")), *["–"] * (len(names) - 1),
                 *(["–"] if ens else [])])
    rows.append(["energy_mrv_cal_h, default stroke, moment = thesis",
                 _f(T.MRV["energy_mrv_cal_h"]), _f(s_th.get("energy_mrv_cal_h")),
                 *["–"] * (len(names) - 1), *(["–"] if ens else [])])
    return [*lines, _table(["MRV", *columns], rows),
            "", "The MRV fit itself reproduces the thesis exactly on Tab 5.7's own columns "
            "(v 17.59, E 12.35, u 28.96, COT 35.0 / 21.3; `tests/energetics/test_mrv.py`)."]


def _joint_load_lines(strokes: dict, ens: dict | None) -> list[str]:
    """Sec 5.4: peak joint loads, with cross-product and printed (thesis) moments."""
    names = list(strokes)
    rows = [_compare(k, v, [strokes[n]["loads"][k] for n in names], ens, _get(ens, "loads", k))
            for k, v in T.SEC_5_4.items()]
    for k in ("max_moment_mNm", "recovery_moment_mNm"):
        rows.append(_compare(f"{k}, moment = thesis", T.SEC_5_4[k],
                             [strokes[n]["thesis_moment_loads"][k] for n in names], ens,
                             _get(ens, "thesis_moment_loads", k)))
    return ["", "## Sec 5.4 — joint loads (not identified)", "", _table(_head(names, ens), rows)]


def _swimmer_lines(strokes: dict, figure_dir: str | None) -> list[str]:
    """Sec 6.3, Tab 6.1: against a fish of the same mass (and the COT-mass figure)."""
    lines = ["", "## Sec 6.3, Tab 6.1 — against other swimmers", "",
             "Horizontal swimming at the MRV (u_MRV, horizontal COT), as in Tab 6.1. COT per "
             "time = COT per distance × u; effective COT = COT per time × the share of thrust "
             "left after gravity, √(1 − (W/T)²) at the MRV stroke frequency (thesis: 0.92); "
             "drag = that horizontal thrust. The fish is of the same mass: Videler (1993) "
             "u_MRV = 0.47 m^0.17, COT = 1.1 m^−0.38 J kg⁻¹ m⁻¹ (m in kg); drag from Eq "
             "6.1–6.3 (Nesteruk et al. 2014, Bilo & Nachtigall 1980) × 3 for undulation. "
             "`featherstar swimmers --species FILE --stroke …` gives the same for any species.",
             ""]
    sw_names = [n for n in strokes if "swimmers" in strokes[n]]
    rows = []
    labels = {"u_mrv_mm_s": "u_MRV [mm s⁻¹]", "cot_cal_g_km": "COT [cal g⁻¹ km⁻¹]",
              "cot_cal_g_h": "COT [cal g⁻¹ h⁻¹]",
              "cot_effective_cal_g_h": "COT_eff [cal g⁻¹ h⁻¹]", "drag_mN": "drag [mN]",
              "drag_at_fish_speed_mN": "drag at the fish's u_MRV [mN]"}
    for k, label in labels.items():
        tc, tf = T.TAB_6_1[k]
        fish = strokes[sw_names[0]]["swimmers"]["fish"][k] if sw_names else None
        rows.append([label, _f(tc), *[_f(strokes[n]["swimmers"]["crinoid"][k]) for n in sw_names],
                     _f(tf), _f(fish)])
    if sw_names:
        first = strokes[sw_names[0]]["swimmers"]
        rows.append(["share of thrust left after gravity", "0.92",
                     *[_f(strokes[n]["swimmers"]["thrust_share_after_gravity"])
                       for n in sw_names], "–", "–"])
        rows.append(["Brett & Glass (1973) COT of the same mass [cal g⁻¹ km⁻¹]", "–",
                     *["–"] * len(sw_names), _f(T.BRETT_GLASS_COT),
                     _f(first["brett_glass_cot_cal_g_km"])])
    lines.append(_table(["quantity", "thesis: P. kerguelensis",
                         *[f"ours: {n}" for n in sw_names], "thesis: fish", "ours: fish"], rows))
    if figure_dir is not None:
        lines += ["", f"![COT against body mass]({figure_dir}/cot_mass.png)"]
    return lines


def write_reproduction(out: PathLike = "docs/reproduction.md", res: dict | None = None, *,
                       dispersal_block: str | None = None) -> Path:
    """Write the reproduction report and its figure (``figures/cot_mass.png`` next to it).

    *dispersal_block* is the generated Sec 5.8 section
    (:func:`featherstar.report.dispersal_outcomes.dispersal_section`), appended between its
    markers; None leaves it out.
    """
    from ..io import write_text_atomic
    from .dispersal_outcomes import splice
    from .figures import plot_cot_mass

    out = Path(out)
    res = res or compute()
    comparisons = {n: r["swimmers"] for n, r in res["strokes"].items() if "swimmers" in r}
    plot_cot_mass(comparisons, out.parent / "figures" / "cot_mass")
    return write_text_atomic(out, splice(reproduction_markdown(res, figure_dir="figures"),
                                         dispersal_block))


WHY = [
    "- **The stroke itself.** The thesis's 53 tracked cycles are not published. The default "
    "stroke is a parametric arm fitted to the published kinematic descriptors and to the "
    "published zero-speed thrust (`featherstar reference-stroke show` lists the residuals); it "
    "swims too slowly (v, u, MRV). The 8-parameter family cannot meet T₀, v(15 fps) and the "
    "descriptors together — any two can be met — so the speed-calibrated stroke meets T₀ and "
    "v(15) and misses descriptors instead (its descriptor misfit is printed above). Everything "
    "that depends on the detailed distribution of velocity along the arm and over the cycle — "
    "the pinnule pose, the joint moments, the energy — can differ from the tracked stroke "
    "although the descriptors agree; the ensemble range shows by how much.",
    "- **Energy and COT.** Not identified by the published data: strokes of equal descriptor "
    "misfit and equal speed give the ensemble range above. With the joint angular velocity "
    "(SPEC §5 default, Winter 2009) the power |M (ω_i − ω_(i−1))| is small because neighbouring "
    "brachials turn almost together; the literal Eq 4.81 with the segment's own ω counts every "
    "joint moment times the whole arm's rotation. The thesis's 33.6 cal h⁻¹ lies between the "
    "two. The floor (the net work on the water and against gravity ÷ η) holds for every "
    "physical option (tested); the thesis's printed moment (`moment = thesis`) can fall below "
    "it because it is not a moment, so no reading of Eq 4.71 reproduces all of the thesis's "
    "energy numbers.",
    "- **Horizontal speed u.** Low by about a tenth with every stroke, also when v is "
    "calibrated: the thesis's horizontal balance (Eq 4.65–4.66) is read with arm drag (SPEC §4), "
    "and the printed 4.66 omits it.",
    "- **Reynolds numbers below 1.** The thesis counts 23 % of 190 008 segment-frames below "
    "Re 1; our cross-flow Reynolds numbers of brachials, fused cylinders and unfolded "
    "pinnulars give far fewer. The thesis's count (190 008 per cycle) does not match 29 frames × "
    "79 brachials × 41 elements either, so it probably counts a different set (e.g. axial "
    "Reynolds numbers of pinnulars, or folded pinnules).",
    "- **Joint moments.** The thesis's peak moment (0.12 mN m) and its 1:4 power/recovery "
    "ratio come from Eq 4.71 as printed (products R_x y_p + R_y x_p, not cross products); with "
    "true moments (SPEC §5) the recovery stroke, with the arm swung forward against the flow, "
    "loads the base joint about as much as the power stroke. Not identified: see the ensemble "
    "range.",
    "- **Arms without pinnules.** Bare brachials (pinnules removed) push back less in the power "
    "stroke than they drag in the recovery stroke of these strokes, so the net thrust is "
    "small or negative where the thesis finds +0.25 mN; both are far below the weight.",
    "- **Pinnule angle study.** The radial flow of a brachial is normal to its pinnules at any "
    "angle (SPEC §4), so only the axial share of the flow depends on ψ; with a stroke dominated "
    "by radial motion the thrust varies less with ψ than the thesis's Tab 5.5.",
    "- **Against other swimmers.** The thesis's 21.3 cal g⁻¹ km⁻¹ rests on its 33.6 cal h⁻¹ "
    "energy, which the published data do not pin down; our COT is the default or calibrated "
    "stroke's, with the ensemble's spread behind it. The fish side reproduces the thesis.",
]
