"""``featherstar disperse``: one dispersal run on an environment (issue 4 item 8; SPEC §9)."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Annotated

import typer

from ..errors import InputError
from .common import cli_errors, console, emit_json, err_console


def _scenario(origins, pelagic_days, no_swim, tides, years, productivity, maturity_delay,
              no_currents):
    from ..dispersal.scenario import Scenario

    return Scenario(
        origins=tuple(origins), pelagic_days=pelagic_days, swim=not no_swim, tides=tides,
        years=years, productivity=productivity, maturity_delay=maturity_delay,
        currents=not no_currents, name="disperse " + "+".join(origins),
    )


def register(app: typer.Typer) -> None:
    """Add the ``disperse`` command to *app*."""

    @app.command("disperse")
    @cli_errors
    def disperse(
        env: Annotated[Path, typer.Option("--env", help="Environment file (ENV.nc).")],
        out: Annotated[Path, typer.Option("--out", help="Output NetCDF (RUN.nc).")],
        origin: Annotated[list[str], typer.Option(
            "--origin", help="AP, AS, KP, RS, WS or LAT,LON in degrees; repeat for several.")],
        pelagic_days: Annotated[float, typer.Option(
            "--pelagic-days", help="Larval drift per year, d.")] = 75.0,
        no_swim: Annotated[bool, typer.Option(
            "--no-swim", help="Drift only (no adult swimming).")] = False,
        tides: Annotated[str, typer.Option(
            "--tides", help="favourable (better of U_c ± A) or off.")] = "favourable",
        years: Annotated[int, typer.Option("--years", help="Simulated years.")] = 1000,
        productivity: Annotated[str, typer.Option(
            "--productivity", help="max, mean, min or cycle (annual maps in order).")] = "max",
        maturity_delay: Annotated[float, typer.Option(
            "--maturity-delay", help="Days before settled larvae swim or spawn.")] = 0.0,
        no_currents: Annotated[bool, typer.Option(
            "--no-currents", help="Still water (no currents, no passive drift).")] = False,
        geotiff: Annotated[bool, typer.Option(
            "--geotiff", help="Also write <out>_arrival_time.tif and <out>_mechanism.tif.")
        ] = False,
        map_png: Annotated[Path | None, typer.Option(
            "--map", help="Also draw the arrival map (PNG, Fig 5.36 style).")] = None,
        as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")
                           ] = False,
    ) -> None:
        """Colonisation from an origin by swimming and yearly larval drift (SPEC §9).

        Defaults: the P. kerguelensis preset of Tab 5.9 (swim 0.029 m s-1 at 12.3 cal h-1, 2.7 + 0.8 cal d-1, arm length 0.142 m, 75 pelagic days, currents and tides on, max-productivity year).
        """  # noqa: E501  (one line: typer keeps docstring line breaks in --help)
        from ..dispersal import load_environment, simulate, summarize, write_geotiff, write_run

        scenario = _scenario(origin, pelagic_days, no_swim, tides, years, productivity,
                             maturity_delay, no_currents)
        if out.suffix.lower() not in (".nc", ".nc4", ".netcdf"):
            raise InputError("output must be a NetCDF file (.nc)", source="--out",
                             fix="pass e.g. --out RUN.nc")
        ds = load_environment(env, productivity=scenario.productivity)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", UserWarning)
            run = simulate(ds, scenario)
        for w in caught:
            if issubclass(w.category, UserWarning):
                err_console.print(f"[yellow]warning:[/] {w.message}", highlight=False,
                                  soft_wrap=True)
        summary = summarize(run)
        write_run(run, out, summary=summary)
        written = [out]
        if geotiff:
            written += write_geotiff(run, out)
        if map_png is not None:
            from ..dispersal import plot_arrival_map

            written.append(plot_arrival_map(run, ds, map_png))
        if as_json:
            emit_json(summary)
            return
        fmt = lambda v: "never" if v is None else f"{v:.4g} years"  # noqa: E731
        console.print(
            f"wrote {', '.join(str(p) for p in written)}: colonised share "
            f"{summary['colonised_share']:.3f} of {summary['n_habitable']} habitable cells; "
            f"50 % after {fmt(summary['years_to_50'])}, all after "
            f"{fmt(summary['years_to_all'])}, ring closed {fmt(summary['ring_closed_years'])}",
            highlight=False)
