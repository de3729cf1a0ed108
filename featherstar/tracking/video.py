"""Frames from ROV video (thesis Sec 4.2: footage converted to 15 fps, 1280 x 720 with ffmpeg).

ffmpeg is the binary bundled with the ``imageio-ffmpeg`` package, so no system installation is
needed. Frame *k* of the output is the picture shown at time ``k / fps`` seconds after the start
of the video (ffmpeg ``fps`` filter); the times are written to ``frames.csv`` next to the images.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

from .._typing import PathLike
from ..errors import InputError
from ..io import write_text_atomic

#: Thesis frame rate [frames s-1] and size [px] of the image sequences (Sec 4.2).
THESIS_FPS = 15.0
THESIS_SIZE = (1280, 720)


@dataclass(frozen=True)
class VideoInfo:
    """Basic properties of a video file.

    Attributes
    ----------
    fps : float
        Native frame rate [frames s-1].
    duration : float
        Duration [s].
    size : tuple of int
        Width and height [px].
    n_frames : int
        Number of native frames.
    """

    fps: float
    duration: float
    size: tuple[int, int]
    n_frames: int


@dataclass(frozen=True)
class FrameSequence:
    """Extracted frames.

    Attributes
    ----------
    paths : list of Path
        Image files in frame order (frame 0 first).
    times : ndarray (n_frames,)
        Time of each frame after the start of the video [s].
    fps : float
        Extraction rate [frames s-1].
    index : Path
        The ``frames.csv`` table (frame, time_s, file).
    """

    paths: list[Path]
    times: np.ndarray
    fps: float
    index: Path

    @property
    def n_frames(self) -> int:
        """Number of extracted frames."""
        return len(self.paths)


def ffmpeg_executable() -> str:
    """Path of the ffmpeg binary shipped with imageio-ffmpeg."""
    try:
        import imageio_ffmpeg
    except ImportError:  # pragma: no cover - dependency of the project
        raise InputError("imageio-ffmpeg is not installed", variable="ffmpeg",
                         fix="pip install imageio-ffmpeg") from None
    return imageio_ffmpeg.get_ffmpeg_exe()


def probe_video(video: PathLike) -> VideoInfo:
    """Read frame rate, size, duration and frame count of *video*.

    Raises
    ------
    InputError
        The file does not exist or ffmpeg cannot read it.
    """
    import imageio_ffmpeg

    video = Path(video)
    if not video.is_file():
        raise InputError("video file not found", source=video, fix="give the path of a video")
    try:
        reader = imageio_ffmpeg.read_frames(str(video))
        meta = next(reader)
        reader.close()
        n_frames, duration = imageio_ffmpeg.count_frames_and_secs(str(video))
    except (RuntimeError, OSError, StopIteration) as exc:
        detail = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
        raise InputError(f"ffmpeg cannot read the video ({detail})", source=video,
                         fix="give a video file that ffmpeg can play") from None
    return VideoInfo(fps=float(meta.get("fps") or np.nan), duration=float(duration),
                     # imageio-ffmpeg's "size" is always (width, height)
                     size=cast(tuple[int, int], tuple(int(v) for v in meta["size"])),
                     n_frames=int(n_frames))


_TIME = re.compile(r"out_time_(?:us|ms)=(\d+)")


def _listed_frames(out_dir: Path) -> list[Path]:
    """Frame files listed in the ``frames.csv`` of an earlier extraction into *out_dir*."""
    index = out_dir / "frames.csv"
    if not index.is_file():
        return []
    try:
        lines = index.read_text(encoding="utf-8").splitlines()[1:]
    except (OSError, UnicodeDecodeError):
        return []
    names = [line.rsplit(",", 1)[-1].strip() for line in lines if line.count(",") >= 2]
    return [out_dir / n for n in names if n and "/" not in n and n not in (".", "..")]


def _run_ffmpeg(video: Path, folder: Path, pattern: str, fps: float,
                size: tuple[int, int] | None, info: VideoInfo, progress: bool) -> None:
    vf = f"fps={fps:g}"
    if size is not None:
        vf += f",scale={int(size[0])}:{int(size[1])}"
    # absolute paths never start with "-" (an option to ffmpeg), "file:" keeps a ":" in a
    # name from selecting a protocol, and a "%" of the folder is escaped ("%%") so that the
    # image2 muxer numbers only the pattern's own %05d
    target = str(Path(os.path.abspath(folder))).replace("%", "%%") + os.sep + pattern
    cmd = [ffmpeg_executable(), "-hide_banner", "-loglevel", "error", "-nostats", "-y",
           "-i", "file:" + os.path.abspath(video), "-vf", vf, "-start_number", "0",
           "-progress", "pipe:1", "-f", "image2", "file:" + target]
    total = max(info.duration, 1e-9)
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True) as proc:
        err = _follow_ffmpeg(proc, video, total, progress)
    if proc.returncode != 0:
        raise InputError(f"ffmpeg failed ({ffmpeg_summary(err)})", source=video,
                         fix="check that ffmpeg can play the video")


def ffmpeg_summary(stderr: str, limit: int = 160) -> str:
    """The error output of ffmpeg as one short line (its last message)."""
    lines = [" ".join(line.split()) for line in (stderr or "").splitlines() if line.strip()]
    if not lines:
        return "no message"
    text = lines[-1]
    if len(lines) > 1 and text.lower().startswith(("conversion failed", "error")):
        text = f"{lines[-2]}; {text}"
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _follow_ffmpeg(proc: subprocess.Popen[str], video: Path, total: float, progress: bool) -> str:
    """Read ffmpeg's progress lines (a progress bar when asked); returns its stderr."""
    assert proc.stdout is not None and proc.stderr is not None  # both opened as pipes
    if progress:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        with Progress(TextColumn("frames {task.description}", markup=False), BarColumn(),
                      TextColumn("{task.percentage:>3.0f}%"), TimeRemainingColumn(),
                      console=Console(stderr=True, markup=False), transient=True) as bar:
            task = bar.add_task(video.name, total=total)
            for line in proc.stdout:
                m = _TIME.match(line.strip())
                if m:
                    bar.update(task, completed=min(int(m.group(1)) * 1e-6, total))
            bar.update(task, completed=total)
    else:
        proc.stdout.read()
    err = proc.stderr.read()
    proc.wait()
    return err


def extract_frames(video: PathLike, out_dir: PathLike, *, fps: float = THESIS_FPS,
                   size: tuple[int, int] | None = None,
                   pattern: str = "frame_%05d.png", progress: bool = True,
                   overwrite: bool = True) -> FrameSequence:
    """Extract frames from *video* at *fps* frames per second into *out_dir*.

    Parameters
    ----------
    video : str or Path
        Input video (any format ffmpeg reads).
    out_dir : str or Path
        Output folder (created).
    fps : float
        Output frame rate [frames s-1]; the thesis used 15 (Sec 4.2).
    size : (int, int), optional
        Output width and height [px], e.g. (1280, 720) as in the thesis; default: native.
    pattern : str
        printf-style file name pattern, numbered from 0.
    progress : bool
        Show a rich progress bar (on stderr).
    overwrite : bool
        Replace existing frames; the frames of an earlier extraction (listed in its
        ``frames.csv``) that the new one does not replace are removed once the new frames and
        ``frames.csv`` are in place. The frames are extracted into a temporary folder first,
        so a failing extraction leaves the earlier frames and ``frames.csv`` as they were.

    Returns
    -------
    FrameSequence
        Files, times ``k / fps`` [s] and the path of the ``frames.csv`` index.

    Raises
    ------
    InputError
        Missing video, non-positive fps, ffmpeg failure.
    """
    video = Path(video)
    if not video.is_file():
        raise InputError("video file not found", source=video, fix="give the path of a video")
    if not np.isfinite(fps) or fps <= 0:
        raise InputError(f"frame rate must be positive, got {fps}", variable="fps")
    out_dir = Path(out_dir)
    if not re.search(r"%0?\d*d", pattern):
        raise InputError(f"pattern {pattern!r} has no frame number", variable="pattern",
                         fix="use a printf pattern such as frame_%05d.png")
    glob = re.sub(r"%0?\d*d", "*", pattern)
    info = probe_video(video)
    out_dir.mkdir(parents=True, exist_ok=True)
    for stale in out_dir.glob(".frames-part-*"):  # left by a killed extraction
        if stale.is_dir():
            shutil.rmtree(stale, ignore_errors=True)
    # extract into a temporary folder: a failing run leaves the old frames and frames.csv
    work = Path(tempfile.mkdtemp(prefix=".frames-part-", dir=out_dir))
    try:
        _run_ffmpeg(video, work, pattern, fps, size, info, progress)
        new = sorted(work.glob(glob))
        if not new:
            raise InputError("ffmpeg wrote no frames", source=video,
                             fix="check that the video holds pictures and fps is not too low")
        if not overwrite and any((out_dir / p.name).exists() for p in new):
            raise InputError(f"{out_dir} already holds frames", variable="overwrite",
                             fix="extract into an empty folder or pass overwrite=True")
        old = _listed_frames(out_dir) if overwrite else []
        for p in new:
            os.replace(p, out_dir / p.name)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    paths = [out_dir / p.name for p in new]
    times = np.arange(len(paths)) / float(fps)
    lines = ["frame,time_s,file"] + [f"{k},{t:.6f},{p.name}"
                                      for k, (t, p) in enumerate(zip(times, paths, strict=True))]
    index = write_text_atomic(out_dir / "frames.csv", "\n".join(lines) + "\n")
    keep = {p.name for p in paths}
    for p in old:  # frames of the previous extraction (listed in its frames.csv) only
        if p.name not in keep and p.is_file():
            p.unlink()
    return FrameSequence(paths=paths, times=times, fps=float(fps), index=index)


def write_test_video(path: PathLike, *, n_frames: int = 30, fps: float = 30.0,
                     size: tuple[int, int] = (64, 48)) -> Path:
    """Write a small synthetic video (a bright square moving right) for tests and examples.

    Parameters
    ----------
    path : str or Path
        Output file (e.g. ``.mp4``).
    n_frames : int
        Number of frames.
    fps : float
        Frame rate [frames s-1].
    size : (int, int)
        Width and height [px] (multiples of 16 avoid encoder resizing).
    """
    import imageio_ffmpeg

    w, h = int(size[0]), int(size[1])
    k = np.arange(n_frames)[:, None, None]
    x = np.arange(w)[None, None, :]
    y = np.arange(h)[None, :, None]
    cx = (k * max(w - 8, 1)) // max(n_frames - 1, 1)
    img = ((x >= cx) & (x < cx + 8) & (y >= h // 2 - 4) & (y < h // 2 + 4)).astype(np.uint8) * 255
    rgb = np.repeat(img[..., None], 3, axis=-1)
    writer = imageio_ffmpeg.write_frames(str(path), (w, h), fps=fps, macro_block_size=1,
                                         output_params=["-loglevel", "error"])
    writer.send(None)
    writer.send(np.ascontiguousarray(rgb).tobytes())
    writer.close()
    return Path(path)
