"""Locomotion commands: seawater, morphology, swim, mrv, reference-stroke (thesis ch. 4.1-4.6)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from .common import cli_errors, console, emit_json

Json = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]
Species = Annotated[
    str | None,
    typer.Option("--species", help="Species preset name or TOML file (default P. kerguelensis)."),
]
Tracks = Annotated[
    Path | None,
    typer.Option("--tracks", help="Tracked-points CSV (default: the shipped reference stroke)."),
]


def _table(title: str, rows: dict) -> Table:
    t = Table(title=title)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for k, v in rows.items():
        t.add_row(k, f"{v:.4g}" if isinstance(v, float) else str(v))
    return t


def register(app: typer.Typer) -> None:
    """Add the locomotion commands to *app*."""

    @app.command()
    @cli_errors
    def seawater(
        temperature: Annotated[float, typer.Option(help="Temperature [degC].")] = -1.84,
        pressure: Annotated[float, typer.Option(help="Pressure [MPa].")] = 2.70,
        salinity: Annotated[float, typer.Option(help="NaCl mass fraction [kg/kg].")] = 0.0344,
        method: Annotated[str, typer.Option(help="kuder2011 or teos10.")] = "kuder2011",
        json: Json = False,
    ):
        """Density and viscosity of seawater (Sec 4.3.1, Tab 5.6)."""
        from ..seawater import seawater_properties

        props = seawater_properties(temperature, pressure, salinity, method=method)
        out = props.as_dict()
        if json:
            emit_json(out)
        else:
            console.print(_table(f"Seawater ({method})", out))

    @app.command()
    @cli_errors
    def morphology(
        arm_length: Annotated[float | None, typer.Option(help="Arm length [m].")] = None,
        arms: Annotated[int | None, typer.Option(help="Number of arms.")] = None,
        pinnule_angle: Annotated[float | None, typer.Option(help="Pinnule angle [deg].")] = None,
        density_excess: Annotated[
            float | None, typer.Option(help="Tissue density over seawater [kg m-3].")] = None,
        species: Species = None,
        json: Json = False,
    ):
        """Virtual crinoid: segment counts, volume, mass, weight in water (Sec 4.1, Tab 5.1)."""
        from ..morphology import virtual_crinoid

        c = virtual_crinoid(species, arm_length=arm_length, arms=arms,
                            pinnule_angle=pinnule_angle, density_excess=density_excess)
        out = c.summary()
        if json:
            emit_json(out)
        else:
            console.print(_table("Virtual crinoid", out))

    @app.command()
    @cli_errors
    def swim(
        tracks: Tracks = None,
        arm: Annotated[str | None, typer.Option(help="Arm id in the tracks file.")] = None,
        fps: Annotated[float | None, typer.Option(help="Replay frame rate [s-1].")] = None,
        pinnule_angle: Annotated[
            float | None, typer.Option(help="Unfolded pinnule angle [deg].")] = None,
        no_pinnules: Annotated[bool, typer.Option("--no-pinnules",
                                                  help="Arms without pinnules.")] = False,
        omega: Annotated[str, typer.Option(help="Joint power with 'joint' or 'segment' omega.")]
        = "joint",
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
    ):
        """Thrust, drag, speeds, payload, energy and COT of one stroke (Sec 4.3-4.5)."""
        from ..locomotion import analyse

        analysis = analyse(_model(tracks, arm, species, fps=fps, pinnule_angle=pinnule_angle,
                             pinnules=not no_pinnules, omega=omega, pinnule_z=pinnule_z,
                             pinnule_normal=pinnule_normal, added_mass=added_mass,
                             smooth_passes=smooth_passes, cirri_angle=cirri_angle,
                             seawater_method=seawater_method))
        out = analysis.as_dict()
        if json:
            emit_json(out)
        else:
            flat = {k: v for k, v in out.items() if not isinstance(v, dict)}
            flat |= {f"reynolds {k}": v for k, v in out["reynolds"].items()}
            console.print(_table("Swimming performance", flat))

    @app.command()
    @cli_errors
    def mrv(
        tracks: Tracks = None,
        table: Annotated[Path | None, typer.Option(
            help="CSV with frequency_hz,v_mm_s,u_mm_s,energy_cal_h to fit instead of the model.")]
        = None,
        mass: Annotated[float | None, typer.Option(help="Body mass in air [g] for --table.")]
        = None,
        arm: Annotated[str | None, typer.Option(help="Arm id in the tracks file.")] = None,
        omega: Annotated[str, typer.Option(help="'joint' or 'segment'.")] = "joint",
        species: Species = None,
        json: Json = False,
    ):
        """Stroke-frequency sweep 6-15 fps and the maximum range velocity (Sec 4.6, Tab 5.7)."""
        if table is not None:
            from ..locomotion import mrv_from_sweep_table
            from ..morphology import virtual_crinoid

            m = mass if mass is not None else virtual_crinoid(species).mass_in_air * 1e3
            out = mrv_from_sweep_table(table, m).as_dict()
        else:
            from ..locomotion import frequency_sweep

            out = frequency_sweep(_model(tracks, arm, species, omega=omega)).as_dict()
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

    ref = typer.Typer(help="The shipped reference stroke (SPEC §3).")
    app.add_typer(ref, name="reference-stroke")

    @ref.command("fit")
    @cli_errors
    def reference_fit(
        out_dir: Annotated[Path | None, typer.Option(
            help="Where to write reference_stroke.toml/.csv (default: the package data).")]
        = None,
        calibrate_thrust: Annotated[bool, typer.Option(
            help="Also fit the published zero-speed thrust (13.72 mN).")] = True,
        json: Json = False,
    ):
        """Refit the parametric stroke to the published descriptors and rewrite the files."""
        from ..kinematics.reference_data import load_reference_parameters, write_reference
        from ..locomotion.stroke_fit import fit_reference_stroke
        from ..morphology import virtual_crinoid

        crinoid = virtual_crinoid()
        start, _ = load_reference_parameters()
        with console.status("fitting the reference stroke ..."):
            params, res = fit_reference_stroke(crinoid.brachial_length, start, crinoid=crinoid,
                                               calibrate_thrust=calibrate_thrust)
        p1, p2 = write_reference(params, res, out_dir, calibrate_thrust=calibrate_thrust)
        _print_residuals(params, res, json)
        if not json:
            console.print(f"wrote {p1} and {p2}")

    @ref.command("show")
    @cli_errors
    def reference_show(json: Json = False):
        """Print the committed stroke parameters and descriptor residuals."""
        from ..kinematics.reference_data import load_reference_parameters

        params, res = load_reference_parameters()
        _print_residuals(params, res, json)


def _print_residuals(params, res, json):
    if json:
        emit_json({"parameters": params.as_dict(), "descriptors": res})
        return
    console.print(_table("Stroke parameters", params.as_dict()))
    t = Table(title="Descriptor residuals")
    for col in ("descriptor", "target", "model", "residual"):
        t.add_column(col, justify="right")
    for name, row in res.items():
        t.add_row(name, *(f"{row.get(k):.4g}" if isinstance(row.get(k), float) else
                          str(row.get(k, "")) for k in ("target", "model", "residual")))
    console.print(t)


def _model(tracks, arm, species, *, fps=None, pinnule_angle=None, pinnules=True,
           omega="joint", pinnule_z="drop", pinnule_normal="separate", added_mass=True,
           smooth_passes=2, cirri_angle=None, seawater_method=None):
    from ..hydrodynamics import HydroOptions
    from ..kinematics import read_tracks
    from ..kinematics.reference_data import load_reference_tracks
    from ..locomotion import AnalysisOptions, build_model

    points = load_reference_tracks() if tracks is None else read_tracks(tracks, arm=arm)
    opts = AnalysisOptions(pinnule_angle=pinnule_angle, pinnules=pinnules, omega=omega,
                           added_mass=added_mass, smooth_passes=smooth_passes, fps=fps,
                           cirri_angle=cirri_angle, seawater_method=seawater_method,
                           hydro=HydroOptions(pinnule_z=pinnule_z, pinnule_normal=pinnule_normal))
    return build_model(points.arm(arm), species, opts)
