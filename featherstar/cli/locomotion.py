"""Locomotion commands: seawater, morphology, swim, mrv, swimmers, reference-stroke.

The commands of the thesis's ch. 4.1-4.6 and 6.3.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, cast

import typer
from rich.table import Table

from ..errors import InputError
from .common import cli_errors, console, emit_json

if TYPE_CHECKING:
    from .. import _typing
    from .._typing import PathLike
    from ..io import Outputs
    from ..kinematics import TrackedArm
    from ..locomotion import AnalysisOptions, SweepResult

Json = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]
Species = Annotated[
    str | None,
    typer.Option("--species", help="Species preset name or TOML file (default P. kerguelensis)."),
]
Tracks = Annotated[
    Path | None,
    typer.Option("--tracks", help="Tracked-points CSV (default: the shipped reference stroke)."),
]
StrokeOpt = Annotated[
    str | None,
    typer.Option("--stroke", help="default | speed-calibrated | kinematic-only | FILE (tracks "
                                  "CSV or stroke TOML); default: the shipped default stroke."),
]
EnsembleOpt = Annotated[
    bool,
    typer.Option("--stroke-ensemble", help="Run every stroke of the shipped ensemble and report "
                                           "the median and range of each output."),
]
Moment = Annotated[
    str,
    typer.Option(help="Joint moments: 'cross' (r x R, SPEC §5) or 'thesis' (Eq 4.71 as printed; "
                      "a reproduction device that breaks the work balance)."),
]


def _table(title: str, rows: dict) -> Table:
    t = Table(title=title)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for k, v in rows.items():
        t.add_row(k, f"{v:.4g}" if isinstance(v, float) else str(v))
    return t


@cli_errors
def seawater(
    temperature: Annotated[float, typer.Option(help="Temperature [degC].")] = -1.84,
    pressure: Annotated[float, typer.Option(help="Pressure [MPa].")] = 2.70,
    salinity: Annotated[float, typer.Option(help="NaCl mass fraction [kg/kg].")] = 0.0344,
    method: Annotated[str, typer.Option(help="kuder2011 or teos10.")] = "kuder2011",
    json: Json = False,
) -> None:
    """Density and viscosity of seawater (Sec 4.3.1, Tab 5.6)."""
    from ..seawater import seawater_properties

    props = seawater_properties(temperature, pressure, salinity,  # it checks the method
                                method=cast("_typing.SeawaterMethod", method))
    out = props.as_dict()
    if json:
        emit_json(out)
    else:
        console.print(_table(f"Seawater ({method})", out))


@cli_errors
def morphology(
    arm_length: Annotated[float | None, typer.Option(help="Arm length [m].")] = None,
    arms: Annotated[int | None, typer.Option(help="Number of arms.")] = None,
    pinnule_angle: Annotated[float | None, typer.Option(help="Pinnule angle [deg].")] = None,
    density_excess: Annotated[
        float | None, typer.Option(help="Tissue density over seawater [kg m-3].")] = None,
    species: Species = None,
    json: Json = False,
) -> None:
    """Virtual crinoid: segment counts, volume, mass, weight in water (Sec 4.1, Tab 5.1)."""
    from ..morphology import virtual_crinoid

    c = virtual_crinoid(species, arm_length=arm_length, arms=arms,
                        pinnule_angle=pinnule_angle, density_excess=density_excess)
    out = c.summary()
    if json:
        emit_json(out)
    else:
        console.print(_table("Virtual crinoid", out))


@cli_errors
def swim(
    tracks: Tracks = None,
    stroke: StrokeOpt = None,
    stroke_ensemble: EnsembleOpt = False,
    arm: Annotated[str | None, typer.Option(help="Arm id in the tracks file.")] = None,
    fps: Annotated[float | None, typer.Option(help="Replay frame rate [s-1].")] = None,
    pinnule_angle: Annotated[
        float | None, typer.Option(help="Unfolded pinnule angle [deg].")] = None,
    no_pinnules: Annotated[bool, typer.Option("--no-pinnules",
                                              help="Arms without pinnules.")] = False,
    omega: Annotated[str, typer.Option(help="Joint power with 'joint' or 'segment' omega.")]
    = "joint",
    moment: Moment = "cross",
    pinnule_z: Annotated[str, typer.Option(help="'drop' or 'thesis' (SPEC §4).")] = "drop",
    pinnule_normal: Annotated[str, typer.Option(help="'separate' or 'combined'.")]
    = "separate",
    added_mass: Annotated[bool, typer.Option(help="Added mass in the inverse dynamics.")]
    = True,
    smooth_passes: Annotated[int, typer.Option(help="Moving-average passes.")] = 2,
    cirri_angle: Annotated[float | None, typer.Option(
        help="Cirri angle to the oral-aboral axis [deg].")] = None,
    seawater_method: Annotated[str | None, typer.Option(
        help="kuder2011 or teos10 (default: the species file's).")] = None,
    species: Species = None,
    json: Json = False,
) -> None:
    """Thrust, drag, speeds, payload, energy and COT of one stroke (Sec 4.3-4.5)."""
    _check_options(fps=fps, pinnule_angle=pinnule_angle, cirri_angle=cirri_angle,
                   smooth_passes=smooth_passes)
    opts = _options(fps=fps, pinnule_angle=pinnule_angle, pinnules=not no_pinnules,
                    omega=omega, moment=moment, pinnule_z=pinnule_z,
                    pinnule_normal=pinnule_normal, added_mass=added_mass,
                    smooth_passes=smooth_passes, cirri_angle=cirri_angle,
                    seawater_method=seawater_method)
    if stroke_ensemble:
        from ..locomotion import ensemble_swim

        _no_stroke_with_ensemble(tracks, stroke)
        out = ensemble_swim(None, species, opts)
        _print_ensemble(out, "Swimming performance over the stroke ensemble", json)
        return
    from ..locomotion import analyse, build_model

    out = analyse(build_model(_arm(tracks, stroke, arm), species, opts)).as_dict()
    if json:
        emit_json(out)
    else:
        flat = {k: v for k, v in out.items() if not isinstance(v, dict)}
        flat |= {f"reynolds {k}": v for k, v in out["reynolds"].items()}
        console.print(_table("Swimming performance", flat))


@cli_errors
def mrv(
    tracks: Tracks = None,
    stroke: StrokeOpt = None,
    stroke_ensemble: EnsembleOpt = False,
    table: Annotated[Path | None, typer.Option(
        help="CSV with frequency_hz,v_mm_s,u_mm_s,energy_cal_h to fit instead of the model.")]
    = None,
    mass: Annotated[float | None, typer.Option(help="Body mass in air [g] for --table.")]
    = None,
    arm: Annotated[str | None, typer.Option(help="Arm id in the tracks file.")] = None,
    omega: Annotated[str, typer.Option(help="'joint' or 'segment'.")] = "joint",
    moment: Moment = "cross",
    species: Species = None,
    write_performance: Annotated[Path | None, typer.Option(
        "--write-performance",
        help="Write a copy of the species file with the stroke's MRV as its [performance] "
             "table (swim_speed, swim_cost; for the dispersal engine); with "
             "--stroke-ensemble the ensemble's ranges are added.")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="Let --write-performance replace an existing file (never one of "
                        "the inputs).")] = False,
    workers: Annotated[int, typer.Option(
        help="Processes for the ensemble members.")] = 1,
    json: Json = False,
) -> None:
    """Stroke-frequency sweep 6-15 fps and the maximum range velocity (Sec 4.6, Tab 5.7)."""
    _check_options(mass=mass, workers=workers)
    opts = _options(omega=omega, moment=moment)
    outs = None
    if write_performance is not None:
        outs = _performance_output(write_performance, force, tracks=tracks, stroke=stroke,
                                   species=species, table=table)
    if table is not None:
        from ..locomotion import mrv_from_sweep_table
        from ..morphology import virtual_crinoid

        if write_performance is not None:
            raise InputError("--write-performance needs a stroke, not --table",
                             variable="--write-performance")
        m = mass if mass is not None else virtual_crinoid(species).mass_in_air * 1e3
        out = mrv_from_sweep_table(table, m).as_dict()
    elif stroke_ensemble and write_performance is None:
        from ..locomotion import ensemble_mrv

        _no_stroke_with_ensemble(tracks, stroke)
        _print_ensemble(ensemble_mrv(None, species, opts, workers=workers),
                        "MRV over the stroke ensemble", json)
        return
    else:
        from ..locomotion import build_model, frequency_sweep

        sweep = frequency_sweep(build_model(_arm(tracks, stroke, arm), species, opts))
        out = sweep.as_dict()
        if outs is not None and write_performance is not None:  # set together
            with outs:
                out["performance"] = _write_performance(sweep, tracks, stroke, species,
                                                        opts, write_performance,
                                                        stroke_ensemble, workers)
    if json:
        emit_json(out)
    else:
        t = Table(title="Frequency sweep")
        for col in ("frequency_hz", "v_mm_s", "u_mm_s", "energy_cal_h", "cot_cal_g_km"):
            t.add_column(col, justify="right")
        for r in out["sweep"]:
            t.add_row(*(f"{r[c]:.3g}" for c in ("frequency_hz", "v_mm_s", "u_mm_s",
                                                "energy_cal_h", "cot_cal_g_km")))
        console.print(t)
        console.print(_table("MRV", {k: v for k, v in out.items()
                                     if isinstance(v, float)}))
        if "performance" in out:
            console.print(f"wrote {out['performance']['file']}")


@cli_errors
def swimmers(
    tracks: Tracks = None,
    stroke: StrokeOpt = None,
    arm: Annotated[str | None, typer.Option(help="Arm id in the tracks file.")] = None,
    species: Species = None,
    figure: Annotated[Path | None, typer.Option(
        help="Write the COT-against-mass figure (PNG and SVG, suffix added).")] = None,
    json: Json = False,
) -> None:
    """Our MRV next to a fish of the same mass (Sec 6.3, Tab 6.1, Fig 6.3)."""
    from ..io import Outputs
    from ..locomotion import build_model, frequency_sweep, stroke_label
    from ..locomotion.swimmers import swimmer_comparison

    outs = Outputs({"--tracks": tracks, "--stroke": stroke, "--species": species})
    if figure is not None:
        for ext in (".png", ".svg"):
            outs.file(figure.with_suffix(ext), "--figure")
    model = build_model(_arm(tracks, stroke, arm), species)
    sweep = frequency_sweep(model)
    if sweep.mrv is None:
        raise InputError("the sweep has no MRV (energy does not rise with speed)",
                         variable="stroke")
    out = swimmer_comparison(model, sweep)
    out["stroke"] = stroke_label(tracks if tracks is not None else stroke)
    if figure is not None:
        from ..report.figures import plot_cot_mass

        with outs:
            out["figure"] = [str(p) for p in plot_cot_mass({out["stroke"]: out},
                                                            figure.with_suffix(""))]
    if json:
        emit_json(out)
        return
    t = Table(title=f"Against a fish of {out['mass_g']:.2f} g ({out['stroke']} stroke)")
    for col in ("quantity", "P. kerguelensis", "fish"):
        t.add_column(col, justify="right")
    for k, v in out["crinoid"].items():
        f = out["fish"][k]
        t.add_row(k, f"{v:.4g}", "–" if f is None else f"{f:.4g}")
    console.print(t)
    console.print(f"share of thrust left after gravity {out['thrust_share_after_gravity']:.3f}"
                  f"; Brett & Glass COT {out['brett_glass_cot_cal_g_km']:.3g} cal/g/km")
    for p in out.get("figure", []):
        console.print(f"wrote {p}")


@cli_errors
def reference_fit(
    out_dir: Annotated[Path | None, typer.Option(
        help="Where to write the stroke .toml/.csv (default: the package data).")]
    = None,
    calibrate_thrust: Annotated[bool, typer.Option(
        help="Also fit the published zero-speed thrust (13.72 mN).")] = True,
    calibrate_speed: Annotated[bool, typer.Option(
        help="Also fit v(15 fps) = 36.3 mm/s (writes reference_stroke_speed_calibrated).")]
    = False,
    starts: Annotated[int, typer.Option(help="Number of starts (seeded).")] = 4,
    seed: Annotated[int, typer.Option(help="Seed of the perturbed starts.")] = 0,
    spread: Annotated[float, typer.Option(
        help="Start perturbation, share of each parameter's bound range.")] = 0.15,
    max_nfev: Annotated[int, typer.Option(
        help="Evaluations per start with the smoothed pinnule pose.")] = 200,
    refine_nfev: Annotated[int, typer.Option(
        help="Evaluations per start of the refine with the real pose.")] = 40,
    workers: Annotated[int, typer.Option(help="Processes for the starts.")] = 1,
    write: Annotated[bool, typer.Option(help="Write the fitted stroke files.")] = True,
    write_ensemble: Annotated[bool, typer.Option(
        help="With --calibrate-speed: also write the ensemble of equally good starts.")]
    = False,
    json: Json = False,
) -> None:
    """Refit the parametric stroke (multi-start, smoothed pose then real pose).

    The starts are the default and the kinematic-only strokes (both, with
    --calibrate-speed) and seeded perturbations of them, so a rerun with the same
    options reproduces the shipped files.
    """
    from ..kinematics.reference_data import data_dir, write_reference
    from ..locomotion.stroke_fit import (
        build_stroke_ensemble,
        descriptor_misfit,
        fit_reference_stroke,
    )
    from ..locomotion.strokes import ENSEMBLE_NAME, STROKES, load_stroke_parameters
    from ..morphology import virtual_crinoid

    _check_options(workers=workers, starts=starts)
    if out_dir is not None:  # checked before the fit
        from ..io import Outputs

        Outputs().folder(out_dir, "--out-dir")
    crinoid = virtual_crinoid()
    name = "speed-calibrated" if calibrate_speed else (
        "default" if calibrate_thrust else "kinematic-only")
    centres = {"speed-calibrated": ["default", "kinematic-only"],
               "default": ["default"], "kinematic-only": ["kinematic-only"]}[name]
    start = [load_stroke_parameters(c) for c in centres]
    with console.status(f"fitting the {name} stroke ({starts} starts) ..."):
        fit = fit_reference_stroke(crinoid, start, calibrate_thrust=calibrate_thrust,
                                   calibrate_speed=calibrate_speed, starts=starts,
                                   seed=seed, spread=spread, max_nfev=max_nfev,
                                   refine_nfev=refine_nfev, workers=workers)
    out: dict[str, Any] = fit.as_dict() | {  # JSON values: numbers, texts, lists, tables
        "stroke": name,
        "default_descriptor_misfit": descriptor_misfit(load_stroke_parameters("default"),
                                                       crinoid)}
    if write:
        p1, p2 = write_reference(fit.params, fit.residuals, out_dir,
                                 calibrate_thrust=calibrate_thrust,
                                 calibrate_speed=calibrate_speed, name=STROKES[name],
                                 extra={"descriptor_misfit": fit.misfit, "starts": starts,
                                        "seed": seed, "spread": spread,
                                        "max_nfev": max_nfev, "refine_nfev": refine_nfev})
        out["files"] = [str(p1), str(p2)]
    if write_ensemble:
        if not calibrate_speed:
            raise InputError("--write-ensemble needs --calibrate-speed",
                             variable="--write-ensemble")
        folder = out_dir if out_dir is not None else data_dir()
        ens = build_stroke_ensemble(crinoid, fit=fit, out=Path(folder) / ENSEMBLE_NAME)
        out["ensemble"] = {k: ens[k] for k in ("members", "criterion", "file", "table")}
        if ens["file"] is not None:
            out.setdefault("files", []).append(ens["file"])
    _print_fit(out, json)


@cli_errors
def reference_ensemble(
    out: Annotated[Path | None, typer.Option(
        help="Ensemble TOML (default: the package's reference_stroke_ensemble.toml).")]
    = None,
    starts: Annotated[int, typer.Option(help="Number of speed-calibrated starts.")] = 40,
    seed: Annotated[int, typer.Option(help="Seed of the perturbed starts.")] = 1,
    spread: Annotated[float, typer.Option(
        help="Start perturbation, share of each parameter's bound range.")] = 0.15,
    max_nfev: Annotated[int, typer.Option(help="Smoothed-pose evaluations per start.")]
    = 120,
    refine_nfev: Annotated[int, typer.Option(help="Real-pose evaluations per start.")]
    = 20,
    workers: Annotated[int, typer.Option(help="Processes for the starts.")] = 1,
    json: Json = False,
) -> None:
    """Fit many speed-calibrated strokes and keep the equally good ones (docs/decisions.md)."""
    from ..io import Outputs
    from ..kinematics.reference_data import data_dir
    from ..locomotion.stroke_fit import build_stroke_ensemble
    from ..locomotion.strokes import ENSEMBLE_NAME, load_stroke_parameters, stroke_parameters_path
    from ..morphology import virtual_crinoid

    _check_options(workers=workers, starts=starts)
    target = out or data_dir() / ENSEMBLE_NAME
    Outputs({f"the {c} stroke": stroke_parameters_path(c) for c in ("default",
             "kinematic-only")}).file(target, "--out", suffixes=(".toml",))
    centres = [load_stroke_parameters(c) for c in ("default", "kinematic-only")]
    with console.status(f"fitting {starts} speed-calibrated strokes ..."):
        res = build_stroke_ensemble(virtual_crinoid(), centres, starts=starts, seed=seed,
                                    spread=spread, max_nfev=max_nfev,
                                    refine_nfev=refine_nfev, workers=workers, out=target)
    if json:
        emit_json(res)
    else:
        console.print(f"{res['members']} of {starts} starts meet: {res['criterion']}")
        console.print(f"wrote {res['file']}")


@cli_errors
def reference_show(stroke: StrokeOpt = None, json: Json = False) -> None:
    """Print a stroke's parameters and its stored residual table."""
    from ..kinematics.reference_data import load_reference_parameters
    from ..locomotion.stroke_fit import descriptor_misfit
    from ..locomotion.strokes import STROKES, load_stroke_parameters, stroke_parameters_path
    from ..morphology import virtual_crinoid

    key = stroke or "default"
    path = stroke_parameters_path(key) if key in STROKES else Path(key)
    params, res = load_reference_parameters(path)
    crinoid = virtual_crinoid()
    _print_fit({"stroke": key, "parameters": params.as_dict(), "descriptors": res,
                "descriptor_misfit": descriptor_misfit(params, crinoid),
                "default_descriptor_misfit": descriptor_misfit(
                    load_stroke_parameters("default"), crinoid)}, json)


def register(app: typer.Typer) -> None:
    """Add the locomotion commands and the ``reference-stroke`` group to *app*."""
    for command in (seawater, morphology, swim, mrv, swimmers):
        app.command()(command)
    ref = typer.Typer(help="The shipped reference strokes (SPEC §3).")
    app.add_typer(ref, name="reference-stroke")
    ref.command("fit")(reference_fit)
    ref.command("ensemble")(reference_ensemble)
    ref.command("show")(reference_show)


def _check_options(**values: float | None) -> None:
    """Command-line numbers: finite and within range, or one clear error naming the option."""
    from ..validation import check_number

    limits: dict[str, dict[str, Any]] = {
              "fps": dict(low=0.0, low_open=True, high=10_000.0, unit="frames s-1"),
              "pinnule_angle": dict(low=0.0, high=90.0, unit="deg"),
              "cirri_angle": dict(low=0.0, high=90.0, unit="deg"),
              "smooth_passes": dict(low=0, high=1000, integer=True),
              "mass": dict(low=0.0, low_open=True, high=1e6, unit="g"),
              "workers": dict(low=1, high=1024, integer=True),
              "starts": dict(low=1, high=100_000, integer=True)}
    for name, value in values.items():
        if value is not None:
            check_number(value, "--" + name.replace("_", "-"), **limits[name])


def _print_fit(out: dict, json: bool) -> None:
    if json:
        emit_json(out)
        return
    console.print(_table(f"Stroke parameters ({out.get('stroke', '')})", out["parameters"]))
    t = Table(title="Residual table")
    for col in ("quantity", "target", "model", "residual"):
        t.add_column(col, justify="right")
    for name, row in out["descriptors"].items():
        t.add_row(name, *(f"{row.get(k):.4g}" if isinstance(row.get(k), float) else
                          str(row.get(k, "")) for k in ("target", "model", "residual")))
    console.print(t)
    if "descriptor_misfit" in out:
        console.print(f"descriptor misfit {out['descriptor_misfit']:.3f} "
                      f"(default stroke {out['default_descriptor_misfit']:.3f})")
    if out.get("starts"):
        t = Table(title="Starts")
        for col in ("start", "basin", "cost", "descriptor misfit", "T0 [mN]",
                    "v(15 fps) [mm/s]", "nfev"):
            t.add_column(col, justify="right")
        for s in out["starts"]:
            t.add_row(str(s["start"]), str(s["basin"]), f"{s['cost']:.4g}",
                      f"{s['descriptor_misfit']:.3f}", f"{s['thrust_mN']:.3f}",
                      f"{s['v_15fps_mm_s']:.2f}", str(s["nfev"]))
        console.print(t)
    for f in out.get("files", []):
        console.print(f"wrote {f}")


def _print_ensemble(out: dict, title: str, json: bool) -> None:
    if json:
        emit_json(out)
        return
    t = Table(title=f"{title} ({out['members']} strokes)")
    for col in ("quantity", "median", "min", "max"):
        t.add_column(col, justify="right")

    def rows(d: dict, prefix: str = "") -> None:
        for k, v in d.items():
            if isinstance(v, dict) and "median" in v:
                t.add_row(prefix + k, *(f"{v[c]:.4g}" if v[c] is not None else "–"
                                        for c in ("median", "min", "max")))
            elif isinstance(v, dict):
                rows(v, f"{prefix}{k} ")

    rows({k: v for k, v in out.items() if k != "sweep"})
    console.print(t)


def _no_stroke_with_ensemble(tracks: Path | None, stroke: str | None) -> None:
    if tracks is not None or stroke is not None:
        raise InputError("--stroke-ensemble runs the shipped ensemble; leave out --stroke "
                         "and --tracks", variable="--stroke-ensemble")


def _performance_output(path: Path, force: bool, **inputs: PathLike | None) -> Outputs:
    """The checked species file of ``--write-performance``: a .toml file, never an input.

    An existing file is replaced only with ``--force``, and never when it is one of the
    inputs (the species file is not rewritten in place).
    """
    from ..io import Outputs

    outs = Outputs({f"--{k}": v for k, v in inputs.items()})
    outs.file(path, "--write-performance", suffixes=(".toml",))
    if path.exists() and not force:
        raise InputError(f"{path} exists", source="--write-performance",
                         fix="choose a new file name, or pass --force to replace it")
    return outs


def _write_performance(sweep: SweepResult, tracks: Path | None, stroke: str | None,
                       species: str | None, opts: AnalysisOptions, path: Path,
                       with_ensemble: bool, workers: int) -> dict:
    from ..locomotion import ensemble_mrv, stroke_label, swim_performance_from_mrv
    from ..locomotion import write_performance as write

    label = stroke_label(tracks if tracks is not None else stroke)
    ens = ensemble_mrv(None, species, opts, workers=workers) if with_ensemble else None
    perf = swim_performance_from_mrv(sweep.mrv, label, ensemble=ens)
    written = write(species, perf, path)
    return perf.as_dict() | {"file": str(written)}


def _options(*, fps: float | None = None, pinnule_angle: float | None = None,
             pinnules: bool = True, omega: str = "joint", moment: str = "cross",
             pinnule_z: str = "drop", pinnule_normal: str = "separate", added_mass: bool = True,
             smooth_passes: int = 2, cirri_angle: float | None = None,
             seawater_method: str | None = None) -> AnalysisOptions:
    from ..hydrodynamics import HydroOptions
    from ..locomotion import AnalysisOptions

    # the option strings as given: AnalysisOptions and HydroOptions check omega, moment and
    # the pinnule switches, seawater_properties the method (each an InputError)
    hydro = HydroOptions(pinnule_z=cast("_typing.PinnuleZ", pinnule_z),
                         pinnule_normal=cast("_typing.PinnuleNormal", pinnule_normal))
    return AnalysisOptions(pinnule_angle=pinnule_angle, pinnules=pinnules,
                           omega=cast("_typing.Omega", omega),
                           moment=cast("_typing.Moment", moment),
                           added_mass=added_mass, smooth_passes=smooth_passes, fps=fps,
                           cirri_angle=cirri_angle,
                           seawater_method=cast("_typing.SeawaterMethod | None", seawater_method),
                           hydro=hydro)


def _arm(tracks: Path | None, stroke: str | None, arm: str | None) -> TrackedArm:
    from ..locomotion import load_stroke

    if tracks is not None and stroke is not None:
        raise InputError("give --tracks or --stroke, not both", variable="--stroke")
    return load_stroke(tracks if tracks is not None else stroke, arm=arm)
