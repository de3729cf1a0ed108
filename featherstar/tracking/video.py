"""Frames from ROV video (thesis Sec 4.2: footage converted to 15 fps, 1280 x 720 with ffmpeg).

ffmpeg is the binary bundled with the ``imageio-ffmpeg`` package, so no system installation is
needed. Frame *k* of the output is the picture shown at time ``k / fps`` seconds after the start
of the video (ffmpeg ``fps`` filter); the times are written to ``frames.csv`` next to the images.
"""

from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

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
        return len(self.paths)


def ffmpeg_executable() -> str:
    """Path of the ffmpeg binary shipped with imageio-ffmpeg."""
    try:
        import imageio_ffmpeg
    except ImportError:  # pragma: no cover - dependency of the project
        raise InputError("imageio-ffmpeg is not installed", variable="ffmpeg",
                         fix="pip install imageio-ffmpeg") from None
    return imageio_ffmpeg.get_ffmpeg_exe()


def probe_video(video) -> VideoInfo:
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
        raise InputError(f"ffmpeg cannot read the video ({exc})", source=video) from None
    return VideoInfo(fps=float(meta.get("fps") or np.nan), duration=float(duration),
                     size=tuple(int(v) for v in meta["size"]), n_frames=int(n_frames))


_TIME = re.compile(r"out_time_(?:us|ms)=(\d+)")


def extract_frames(video, out_dir, *, fps: float = THESIS_FPS, size=None,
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
        Replace existing frames matching *pattern*.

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
    out_dir.mkdir(parents=True, exist_ok=True)
    glob = re.sub(r"%0?\d*d", "*", pattern)
    if overwrite:
        for old in out_dir.glob(glob):
            old.unlink()
    info = probe_video(video)
    vf = f"fps={fps:g}"
    if size is not None:
        vf += f",scale={int(size[0])}:{int(size[1])}"
    cmd = [ffmpeg_executable(), "-hide_banner", "-loglevel", "error", "-nostats", "-y",
           "-i", str(video), "-vf", vf, "-start_number", "0", "-progress", "pipe:1",
           str(out_dir / pattern)]
    total = max(info.duration, 1e-9)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if progress:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        with Progress(TextColumn("[bold]frames[/] {task.description}"), BarColumn(),
                      TextColumn("{task.percentage:>3.0f}%"), TimeRemainingColumn(),
                      console=Console(stderr=True), transient=True) as bar:
            task = bar.add_task(video.name, total=total)
            for line in proc.stdout:
                m = _TIME.match(line.strip())
                if m:
                    bar.update(task, completed=min(int(m.group(1)) * 1e-6, total))
            bar.update(task, completed=total)
    else:
        proc.stdout.read()
    err = proc.stderr.read()
    if proc.wait() != 0:
        raise InputError(f"ffmpeg failed: {err.strip()[-400:]}", source=video)
    paths = sorted(out_dir.glob(glob))
    if not paths:
        raise InputError("ffmpeg wrote no frames", source=video,
                         fix="check that the video holds pictures and fps is not too low")
    times = np.arange(len(paths)) / float(fps)
    lines = ["frame,time_s,file"] + [f"{k},{t:.6f},{p.name}"
                                      for k, (t, p) in enumerate(zip(times, paths, strict=True))]
    index = write_text_atomic(out_dir / "frames.csv", "\n".join(lines) + "\n")
    return FrameSequence(paths=paths, times=times, fps=float(fps), index=index)


def write_test_video(path, *, n_frames: int = 30, fps: float = 30.0, size=(64, 48)) -> Path:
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
