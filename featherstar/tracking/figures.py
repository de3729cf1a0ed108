"""Diagnostic figures of the tracking steps: extracted frames and the cycle average.

Extracted frames: Sec 4.2; cycle average: Eq 4.30-4.35, Fig 5.11-5.12.

Plain :class:`matplotlib.figure.Figure` objects on an Agg canvas (no pyplot state), written
atomically as PNG, like :mod:`featherstar.report.figures`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.image import imread

from .._typing import PathLike
from ..io import atomic_path
from .cycles import CycleAverage
from .video import FrameSequence


def _figure(size: tuple[float, float]) -> Figure:
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save_png(fig: Figure, path: PathLike, dpi: int) -> Path:
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")
    return Path(path)


def make_frames_figure(seq: FrameSequence, n_show: int = 6) -> Figure:
    """Up to *n_show* evenly spaced extracted frames with their index and time [s].

    Parameters
    ----------
    seq : featherstar.tracking.video.FrameSequence
    n_show : int
    """
    picks = np.unique(np.linspace(0, seq.n_frames - 1, min(n_show, seq.n_frames)).astype(int))
    fig = _figure((3 * picks.size, 2.4))
    axes = fig.subplots(1, picks.size, squeeze=False)[0]
    for ax, k in zip(axes, picks, strict=True):
        ax.imshow(imread(seq.paths[k]))
        ax.set_title(f"#{k}  t = {seq.times[k]:.3f} s", fontsize=8)
        ax.axis("off")
    return fig


def plot_frames(seq: FrameSequence, path: PathLike) -> Path:
    """Write :func:`make_frames_figure` as a PNG at *path*."""
    return _save_png(make_frames_figure(seq), path, dpi=90)


def make_cycle_average_figure(average: CycleAverage) -> Figure:
    """The cycle average in three panels.

    The tip-segment angle of every cycle and the mean +- s.d.; the averaged arm poses [mm]; the
    angle s.d. over the cycles along the arm and the cycle.

    Parameters
    ----------
    average : featherstar.tracking.cycles.CycleAverage
    """
    fig = _figure((15, 4.5))
    ax = fig.subplots(1, 3)
    n = average.angles.shape[0]
    t = np.arange(n) / average.fps
    tip = np.degrees(average.resampled[:, :, -1])
    for k in range(tip.shape[0]):
        ax[0].plot(t, tip[k], color="0.7", lw=0.8)
    ax[0].plot(t, np.degrees(average.angles[:, -1]), "k", lw=2, label="mean")
    ax[0].fill_between(t, np.degrees(average.angles[:, -1] - average.angle_sd[:, -1]),
                       np.degrees(average.angles[:, -1] + average.angle_sd[:, -1]), alpha=0.3)
    ax[0].set(title="tip segment angle: cycles (grey), mean ± s.d.", xlabel="t [s]",
              ylabel="φ [deg]")
    S = average.kinematics.slicing_points
    for k in range(0, n, max(n // 10, 1)):
        ax[1].plot(S[k, :, 0] * 1e3, S[k, :, 1] * 1e3, lw=1)
    ax[1].set(title="averaged arm poses", xlabel="x [mm]", ylabel="y [mm]", aspect="equal")
    im = ax[2].imshow(np.degrees(average.angle_sd).T, aspect="auto", origin="lower",
                      extent=(0, t[-1], 0, 1))
    fig.colorbar(im, ax=ax[2], label="s.d. [deg]")
    ax[2].set(title="spread over cycles", xlabel="t [s]", ylabel="s/L")
    return fig


def plot_cycle_average(average: CycleAverage, path: PathLike) -> Path:
    """Write :func:`make_cycle_average_figure` as a PNG at *path*."""
    return _save_png(make_cycle_average_figure(average), path, dpi=100)
