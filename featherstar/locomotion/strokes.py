"""The shipped reference strokes and how a command picks one.

The choices behind them are in docs/decisions.md ("Reference stroke calibration", "Speed
calibration target", "Stroke ensemble").

``default``
    fitted to the published kinematic descriptors and T0 = 13.72 mN (``reference_stroke``):
    the stroke that honours the published kinematics.
``speed-calibrated``
    fitted to the descriptors, T0 and v(15 fps) = 36.3 mm s-1
    (``reference_stroke_speed_calibrated``); it gives up some descriptor fit for the speed.
``kinematic-only``
    fitted to the descriptors alone (``reference_stroke_kinematic_only``).

Any other value is a file: a tracked-points CSV (its first arm, or ``arm``) or a stroke
parameters TOML as written by ``featherstar reference-stroke fit``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from .._typing import PathLike
from ..errors import InputError
from ..kinematics import TrackedArm, read_tracks
from ..kinematics.reference import StrokeParameters, stroke_arm
from ..kinematics.reference_data import (
    check_stroke_parameters,
    data_dir,
    load_reference_parameters,
    load_reference_tracks,
)
from ..validation import Items, Number, Text, check_table, read_toml

#: Shipped strokes: name -> file stem in the package data.
STROKES = {
    "default": "reference_stroke",
    "speed-calibrated": "reference_stroke_speed_calibrated",
    "kinematic-only": "reference_stroke_kinematic_only",
}
#: The shipped stroke ensemble (equally good speed-calibrated fits).
ENSEMBLE_NAME = "reference_stroke_ensemble.toml"


def stroke_parameters_path(name: str) -> Path:
    """Parameters TOML of a shipped stroke."""
    if name not in STROKES:
        raise InputError(f"unknown stroke {name!r}", variable="stroke",
                         fix=f"use one of {', '.join(STROKES)} or a file")
    return data_dir() / f"{STROKES[name]}.toml"


def load_stroke(stroke: str | Path | None = "default", arm: str | None = None) -> TrackedArm:
    """The tracked arm of a stroke: a shipped name (see module docstring) or a file.

    Parameters
    ----------
    stroke : str or Path, optional
        ``default`` (None), ``speed-calibrated``, ``kinematic-only``, a tracked-points CSV or a
        stroke parameters TOML.
    arm : str, optional
        Arm id in a tracked-points file.
    """
    if stroke is None or str(stroke) == "default":
        return load_reference_tracks().arm(arm)
    key = str(stroke)
    if key in STROKES:
        path = stroke_parameters_path(key)
        if not path.is_file():
            raise InputError("this stroke is not shipped with this installation", source=path,
                             fix="run featherstar reference-stroke fit to create it")
        return stroke_arm(load_reference_parameters(path)[0])
    path = Path(stroke)
    if not path.is_file():
        raise InputError("is a folder" if path.is_dir() else "stroke file not found",
                         source=path,
                         fix=f"give a tracks CSV, a stroke TOML or one of {', '.join(STROKES)}")
    if path.suffix.lower() == ".toml":
        return stroke_arm(load_reference_parameters(path)[0])
    return read_tracks(path, arm=arm).arm(arm)


def stroke_label(stroke: str | Path | None) -> str:
    """Name of a stroke for reports and provenance (the shipped name or the file name)."""
    if stroke is None:
        return "default"
    return str(stroke) if str(stroke) in STROKES else Path(stroke).name


@dataclass(frozen=True)
class StrokeEnsemble:
    """Strokes that the published data do not tell apart (see :attr:`criterion`).

    Attributes
    ----------
    members : tuple of StrokeParameters
    info : tuple of dict
        Per member: descriptor misfit, T0 [mN], v(15 fps) [mm s-1], basin.
    criterion : str
        The stated acceptance criterion.
    """

    members: tuple[StrokeParameters, ...]
    info: tuple[dict, ...]
    criterion: str

    def __len__(self) -> int:
        return len(self.members)

    def arms(self) -> list[TrackedArm]:
        """The members as tracked arms."""
        return [stroke_arm(p) for p in self.members]


def load_stroke_ensemble(path: PathLike | None = None) -> StrokeEnsemble:
    """Read a stroke ensemble TOML (default: the shipped one).

    The file has ``criterion`` and one ``[[member]]`` table per stroke with a ``parameters``
    table and its fit summary; every member is validated as :class:`StrokeParameters`.
    """
    path = Path(path) if path else data_dir() / ENSEMBLE_NAME
    data = read_toml(path, what="stroke ensemble",
                     fix="run featherstar reference-stroke ensemble")
    member = {"basin": None, "start": None, "descriptor_misfit": Number(),
              "thrust_mN": Number(), "v_15fps_mm_s": Number(), "parameters": None}
    check_table(data, {"criterion": Text(), "member": Items(member, min_length=1)},
                source=path)
    rows = data.get("member")
    if not rows:
        raise InputError("no [[member]] tables", source=path, variable="member")
    members, info = [], []
    for i, row in enumerate(rows):
        members.append(check_stroke_parameters(row.get("parameters"), source=path,
                                               where=f"member[{i}].parameters"))
        info.append({k: v for k, v in row.items() if k != "parameters"})
    return StrokeEnsemble(members=tuple(members), info=tuple(info),
                          criterion=str(data.get("criterion", "")))


def write_stroke_ensemble(path: PathLike, members: Sequence[StrokeParameters],
                          info: Sequence[Mapping[str, object]], criterion: str) -> Path:
    """Write a stroke ensemble TOML (see :func:`load_stroke_ensemble`)."""
    from ..io import write_text_atomic

    lines = ["# Stroke ensemble of the parametric arm model (SPEC §3), written by",
             "# `featherstar reference-stroke ensemble`: fits that the published data do not",
             "# tell apart. Angles in rad.", f"criterion = {_q(criterion)}", ""]
    for p, row in zip(members, info, strict=True):
        lines.append("[[member]]")
        lines += [f"{k} = {_v(v)}" for k, v in row.items()]
        lines.append("[member.parameters]")
        lines += [f"{k} = {float(v)!r}" for k, v in p.as_dict().items()]
        lines.append("")
    return write_text_atomic(path, "\n".join(lines))


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _v(v: object) -> str:
    if isinstance(v, str):
        return _q(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v)) if isinstance(v, float) else repr(v)


def load_stroke_parameters(stroke: str | Path) -> StrokeParameters:
    """Parameters of a shipped stroke name or a stroke TOML."""
    key = str(stroke)
    path = stroke_parameters_path(key) if key in STROKES else Path(stroke)
    return load_reference_parameters(path)[0]
