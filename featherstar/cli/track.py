"""``featherstar track``: from ROV video to arm kinematics (thesis Sec 4.2, 4.2.1, 4.2.2)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.table import Table

from ..errors import InputError
from .common import cli_errors, console, emit_json, err_console

if TYPE_CHECKING:
    from ..tracking.cycles import CycleAverage

app = typer.Typer(
    help="From ROV video to arm kinematics: extract frames, rectify and scale tracked points "
         "(DeepLabCut or CSV), swim track, cut and average stroke cycles (Sec 4.2).",
    no_args_is_help=True,
)

Json = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON on stdout.")]
Figure = Annotated[Path | None, typer.Option("--figure", help="Write a diagnostic PNG figure.")]


def _size(text: str | None) -> tuple[int, int] | None:
    if text is None:
        return None
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise InputError(f"size must look like 1280x720, got {text!r}", variable="--size") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise InputError(f"width and height must be 1-16384 pixels, got {text!r}",
                         variable="--size", fix="pass e.g. --size 1280x720")
    return w, h


def _numbers(**values: float | None) -> None:
    """Command-line numbers: finite and in range, or one line naming the option."""
    from ..validation import check_number

    limits: dict[str, dict[str, Any]] = {
        "fps": dict(low=0.0, low_open=True, high=10_000.0, unit="frames s-1"),
        "p_cutoff": dict(low=0.0, high=1.0),
        "swim_speed": dict(low=0.0, high=2.0, unit="m s-1")}
    for name, value in values.items():
        if value is not None:
            check_number(value, "--" + name.replace("_", "-"), **limits[name])


@app.command()
@cli_errors
def frames(
    video: Annotated[Path, typer.Argument(help="Video file (any format ffmpeg reads).")],
    out: Annotated[Path, typer.Option("--out", help="Output folder for the frames.")],
    fps: Annotated[float, typer.Option(help="Frame rate [frames/s] (thesis: 15).")] = 15.0,
    size: Annotated[str | None, typer.Option(help="Output size WxH, e.g. 1280x720.")] = None,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
    figure: Figure = None,
    json: Json = False,
) -> None:
    """Extract frames at FPS with the ffmpeg bundled in imageio-ffmpeg; writes frames.csv."""
    from ..io import Outputs
    from ..tracking.video import extract_frames, probe_video

    _numbers(fps=fps)
    dims = _size(size)  # checked before any work
    outs = Outputs({"VIDEO": video})
    outs.folder(out, "--out")
    if figure is not None:
        outs.file(figure, "--figure", suffixes=(".png",))
    with outs:
        info = probe_video(video)
        seq = extract_frames(video, out, fps=fps, size=dims,
                             progress=progress and not json)
        if figure is not None:
            from ..tracking.figures import plot_frames

            plot_frames(seq, figure)
    result = {"video": str(video), "native_fps": info.fps, "duration_s": info.duration,
              "size": list(info.size), "fps": fps, "frames": seq.n_frames,
              "first_time_s": float(seq.times[0]), "last_time_s": float(seq.times[-1]),
              "index": str(seq.index)}
    if figure is not None:
        result["figure"] = str(figure)
    if json:
        emit_json(result)
    else:
        console.print(f"{seq.n_frames} frames at {fps:g} fps -> {out} (index {seq.index.name})")


@app.command()
@cli_errors
def process(
    points: Annotated[Path, typer.Argument(help="Tracked image points: DeepLabCut .csv/.h5 or "
                                                "featherstar image-points CSV.")],
    camera: Annotated[Path, typer.Option("--camera", help="Tracking configuration TOML "
                                                          "(camera, lasers, labels, scale).")],
    out: Annotated[Path, typer.Option("--out", help="Tracked-points CSV for the locomotion "
                                                    "engine (metres, body frame).")],
    method: Annotated[str | None, typer.Option(help="Rectification: exact or thesis "
                                                    "(overrides the TOML).")] = None,
    fps: Annotated[float | None, typer.Option(help="Frame rate [frames/s].")] = None,
    p_cutoff: Annotated[float | None, typer.Option(help="Likelihood threshold.")] = None,
    individual: Annotated[str | None, typer.Option(help="Individual of a multi-animal "
                                                        "DeepLabCut file.")] = None,
    figure: Figure = None,
    json: Json = False,
) -> None:
    """Rectify, orient and scale tracked points; swim track; write the points file."""
    from ..tracking.deeplabcut import read_points_file
    from ..tracking.pipeline import load_config, process_figure, process_points, write_result

    _numbers(fps=fps, p_cutoff=p_cutoff)
    over: dict[str, dict[str, object]] = {}
    if method is not None:
        over["rectification"] = {"method": method}
    if p_cutoff is not None:
        over["labels"] = {"p_cutoff": p_cutoff}
    from ..io import Outputs

    outs = Outputs({"POINTS": points, "--camera": camera})
    outs.file(out, "--out", suffixes=(".csv",))
    if figure is not None:
        outs.file(figure, "--figure", suffixes=(".png",))
    with outs:
        cfg = load_config(camera, **over)
        kwargs = {"individual": individual} if individual else {}
        pts = read_points_file(points, **kwargs)
        result = process_points(pts, cfg, fps=fps)
        write_result(result, out, source=points)
        if figure is not None:
            process_figure(result, figure)
    summary = result.summary()
    summary["out"] = str(out)
    if figure is not None:
        summary["figure"] = str(figure)
    if json:
        emit_json(summary)
        return
    err_console.print(result.drops.summary(), highlight=False)
    t = Table(title=f"track process ({result.method})")
    t.add_column("arm")
    t.add_column("length [mm]", justify="right")
    t.add_column("scl range", justify="right")
    t.add_column("a", justify="right")
    t.add_column("b", justify="right")
    t.add_column("thesis vs exact [% L]", justify="right")
    cmp = summary["thesis_vs_exact"]["rms_difference_pct_of_arm_length"]
    for a, reg in result.regressions.items():
        f = result.factors[a]
        t.add_row(a, f"{summary['arm_length_mm'][a]:.1f}", f"{f.min():.3f}-{f.max():.3f}",
                  f"{reg.a:.4g}", f"{reg.b:.4g}", f"{cmp[a]:.2f}")
    console.print(t)
    if result.swim is not None:
        console.print(f"swim track: vertical {result.swim.vertical_speed * 1e3:.1f} mm/s, "
                      f"horizontal {result.swim.velocity[0] * 1e3:.1f} mm/s")
    if result.vertical is not None:
        v = result.vertical
        console.print(f"Tab 5.3 vertical speed: {v.speed * 1e3:.1f} mm/s "
                      f"({v.minimum * 1e3:.1f}, {v.maximum * 1e3:.1f})")
    console.print(f"wrote {out}")


@app.command()
@cli_errors
def average(
    cycles: Annotated[list[Path], typer.Argument(help="Tracked-points CSV files (each: one "
                                                      "organism; arms cut into cycles).")],
    out: Annotated[Path, typer.Option("--out", help="Averaged model as a tracked-points CSV.")],
    cut: Annotated[bool, typer.Option(help="Cut each arm into cycles at the power-stroke "
                                           "starts (--no-cut: each arm is one cycle).")] = True,
    arm: Annotated[list[str] | None, typer.Option(help="Use only these arms.")] = None,
    fps: Annotated[float | None, typer.Option(help="Frame rate of the files and the "
                                                   "averaged model [frames/s].")] = None,
    start: Annotated[str, typer.Option(help="Power-stroke start criterion: angle or "
                                            "thrust.")] = "angle",
    swim_speed: Annotated[float, typer.Option(help="Swimming speed [m/s] for "
                                                   "--start thrust.")] = 0.0,
    performance: Annotated[bool, typer.Option(help="Run the locomotion analysis on every cycle "
                                                   "and on the average.")] = False,
    species: Annotated[str | None, typer.Option(help="Species preset or TOML.")] = None,
    figure: Figure = None,
    json: Json = False,
) -> None:
    """Cut, time-normalise, synchronise and average stroke cycles (Eq 4.30-4.35)."""
    from ..io import Outputs

    _numbers(fps=fps, swim_speed=swim_speed)
    outs = Outputs({f"CYCLES[{i}]": p for i, p in enumerate(cycles)})
    outs.file(out, "--out", suffixes=(".csv",))
    if figure is not None:
        outs.file(figure, "--figure", suffixes=(".png",))
    with outs:
        report, avg = _average(cycles, out, cut, arm, fps, start, swim_speed, performance,
                               species, figure)
    if json:
        emit_json(report)
        return
    _print_average(report, avg, performance)


def _average(cycles: list[Path], out: Path, cut: bool, arm: list[str] | None, fps: float | None,
             start: str, swim_speed: float, performance: bool, species: str | None,
             figure: Path | None) -> tuple[dict, CycleAverage]:
    from ..kinematics.points import read_tracks, write_tracks
    from ..tracking.cycles import average_cycles, cycles_from_arm

    all_cycles = []
    for path in cycles:
        tp = read_tracks(path, fps=fps)
        for name, tr in tp.arms.items():
            if arm and name not in arm:
                continue
            all_cycles += cycles_from_arm(tr, group=Path(path).stem, cut=cut)
    if not all_cycles:
        raise InputError("no cycles found", variable="CYCLES", fix="check --arm and the files")
    avg = average_cycles(all_cycles, fps=fps, start=start, swim_speed=swim_speed)
    meta = {"model": "cycle average (Eq 4.30-4.35)", "cycles": len(all_cycles),
            "mean_period_s": f"{avg.mean_period:.4f}", "arm_length_m": f"{avg.arm_length:.5f}"}
    write_tracks(out, [avg.to_tracked_arm()], fps=avg.fps, metadata=meta)
    report = {"out": str(out), **avg.spread()}
    if performance:
        from ..locomotion import cycle_performance

        report["performance"] = cycle_performance(avg, all_cycles, species)
    if figure is not None:
        from ..tracking.figures import plot_cycle_average

        plot_cycle_average(avg, figure)
        report["figure"] = str(figure)
    return report, avg


def _print_average(report: dict, avg: CycleAverage, performance: bool) -> None:
    console.print(f"{report['n_cycles']} cycles, mean period {avg.mean_period:.3f} s "
                  f"-> {report['frames']} frames; arm length {avg.arm_length * 1e3:.1f} mm; "
                  f"angle s.d. mean {report['mean_angle_sd_deg']:.1f} deg")
    if performance:
        perf = report["performance"]
        t = Table(title="averaged kinematics vs cycles (mean ± s.d.)")
        t.add_column("quantity")
        t.add_column("average model", justify="right")
        t.add_column("cycles mean ± s.d.", justify="right")
        for k, v in perf["average"].items():
            if k in perf["cycles"]:
                c = perf["cycles"][k]
                t.add_row(k, f"{v:.4g}", f"{c['mean']:.4g} ± {c['sd']:.2g}")
        console.print(t)
    console.print(f"wrote {report['out']}")
