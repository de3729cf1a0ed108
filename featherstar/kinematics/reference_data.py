"""The committed reference stroke: fitted parameters (TOML) and its tracked-points file (CSV).

``featherstar reference-stroke fit`` regenerates both (see :mod:`.reference`).
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from ..io import write_text_atomic
from .points import TrackedPoints, read_tracks, write_tracks
from .reference import FPS, StrokeParameters, stroke_arm

TRACKS_NAME = "reference_stroke.csv"
PARAMS_NAME = "reference_stroke.toml"


def data_dir() -> Path:
    """Folder of the package's embedded data."""
    return Path(str(resources.files("featherstar").joinpath("data")))


def reference_tracks_path() -> Path:
    """Path of the shipped reference-stroke tracked-points file."""
    return data_dir() / TRACKS_NAME


def load_reference_tracks() -> TrackedPoints:
    """Read the shipped reference stroke (the same reader as a user's file)."""
    return read_tracks(reference_tracks_path())


def load_reference_parameters(path=None) -> tuple[StrokeParameters, dict]:
    """Fitted stroke parameters and the stored descriptor residuals."""
    path = Path(path) if path else data_dir() / PARAMS_NAME
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    return StrokeParameters(**data["parameters"]), data.get("descriptors", {})


def _toml_value(v):
    if isinstance(v, str):
        return '"' + v.replace('"', '\\"') + '"'
    if v is None:
        return '"none"'
    return repr(float(v)) if isinstance(v, float) else repr(v)


def write_reference(params: StrokeParameters, residuals: dict, out_dir=None,
                    *, calibrate_thrust: bool = True) -> tuple[Path, Path]:
    """Write the parameters (with descriptor residuals) and the tracked-points file."""
    out = Path(out_dir) if out_dir else data_dir()
    lines = ["# Reference stroke of the parametric arm model (SPEC §3), fitted by",
             "# `featherstar reference-stroke fit`. Angles in rad; see",
             "# featherstar/kinematics/reference.py for the model.",
             f"calibrate_thrust = {'true' if calibrate_thrust else 'false'}", "",
             "[parameters]"]
    lines += [f"{k} = {float(v)!r}" for k, v in params.as_dict().items()]
    for name, row in residuals.items():
        lines += ["", f"[descriptors.{name}]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in row.items()]
    p_params = write_text_atomic(out / PARAMS_NAME, "\n".join(lines) + "\n")
    arm = stroke_arm(params)
    p_tracks = write_tracks(out / TRACKS_NAME, [arm], fps=FPS,
                            metadata={"source": "featherstar reference stroke (SPEC §3)",
                                      "arm": arm.arm, "side": "right"})
    return p_params, p_tracks
