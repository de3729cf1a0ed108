"""The committed reference stroke: fitted parameters (TOML) and its tracked-points file (CSV).

``featherstar reference-stroke fit`` regenerates both (see :mod:`.reference`).
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from .._typing import PathLike
from ..io import write_text_atomic
from .points import TrackedPoints, read_tracks, write_tracks
from .reference import FPS, StrokeParameters, stroke_arm

TRACKS_NAME = "reference_stroke.csv"
PARAMS_NAME = "reference_stroke.toml"


def data_dir() -> Path:
    """Folder of the package's embedded data.

    Returns
    -------
    Path
        ``featherstar/data``.
    """
    return Path(str(resources.files("featherstar").joinpath("data")))


def reference_tracks_path() -> Path:
    """Path of the shipped reference-stroke tracked-points file.

    Returns
    -------
    Path
    """
    return data_dir() / TRACKS_NAME


def load_reference_tracks() -> TrackedPoints:
    """Read the shipped reference stroke (the same reader as a user's file).

    Returns
    -------
    TrackedPoints
        One right arm, "R".
    """
    return read_tracks(reference_tracks_path())


def load_reference_parameters(path: PathLike | None = None) -> tuple[StrokeParameters, dict]:
    """Fitted stroke parameters and the stored descriptor residuals.

    Parameters
    ----------
    path : str or Path, optional
        A stroke TOML (``[parameters]``, ``[descriptors.*]``); default the shipped one.

    Returns
    -------
    params : StrokeParameters
    descriptors : dict
        The ``[descriptors]`` tables (target, model, residual per descriptor).
    """
    path = Path(path) if path else data_dir() / PARAMS_NAME
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    return StrokeParameters(**data["parameters"]), data.get("descriptors", {})


def _toml_value(v: object) -> str:
    if isinstance(v, str):
        return '"' + v.replace('"', '\\"') + '"'
    if v is None:
        return '"none"'
    return repr(float(v)) if isinstance(v, float) else repr(v)


def write_reference(params: StrokeParameters, residuals: dict, out_dir: PathLike | None = None,
                    *, calibrate_thrust: bool = True, calibrate_speed: bool = False,
                    name: str = "reference_stroke", extra: dict | None = None
                    ) -> tuple[Path, Path]:
    """Write the parameters (with descriptor residuals) and the tracked-points file.

    Parameters
    ----------
    params : StrokeParameters
    residuals : dict
        Residual table (target, model, residual per row).
    out_dir : path, optional
        Folder (default: the package data).
    calibrate_thrust, calibrate_speed : bool
        The targets the stroke was fitted to (recorded in the file).
    name : str
        File stem: ``<name>.toml`` and ``<name>.csv``.
    extra : dict, optional
        More top-level scalar keys (e.g. the descriptor misfit).

    Returns
    -------
    toml, csv : Path
        ``<name>.toml`` and ``<name>.csv`` in *out_dir*.
    """
    out = Path(out_dir) if out_dir else data_dir()
    lines = ["# Reference stroke of the parametric arm model (SPEC §3), fitted by",
             "# `featherstar reference-stroke fit`. Angles in rad; see",
             "# featherstar/kinematics/reference.py for the model.",
             f"calibrate_thrust = {'true' if calibrate_thrust else 'false'}",
             f"calibrate_speed = {'true' if calibrate_speed else 'false'}"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in (extra or {}).items()]
    lines += ["", "[parameters]"]
    lines += [f"{k} = {float(v)!r}" for k, v in params.as_dict().items()]
    for row_name, row in residuals.items():
        lines += ["", f"[descriptors.{row_name}]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in row.items()]
    p_params = write_text_atomic(out / f"{name}.toml", "\n".join(lines) + "\n")
    arm = stroke_arm(params)
    p_tracks = write_tracks(out / f"{name}.csv", [arm], fps=FPS,
                            metadata={"source": "featherstar reference stroke (SPEC §3)",
                                      "arm": arm.arm, "side": "right"})
    return p_params, p_tracks
