"""The committed reference stroke: fitted parameters (TOML) and its tracked-points file (CSV).

``featherstar reference-stroke fit`` regenerates both (see :mod:`.reference`).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from .._typing import PathLike
from ..errors import InputError
from ..io import write_text_atomic
from ..validation import AnyKeys, Flag, Number, check_table, read_toml
from .points import TrackedPoints, read_tracks, write_tracks
from .reference import FPS, LOWER, UPPER, StrokeParameters, stroke_arm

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


#: Units of the stroke parameters, for messages.
_UNITS = {"theta_m": "rad", "c0": "rad", "A0": "rad", "A1": "rad", "lam": "cycles",
          "q": "", "r": "", "p": "of the cycle"}


def parameter_schema() -> dict:
    """Schema of a stroke's ``[parameters]`` table: every field, within the fit's bounds.

    The bounds are those of the fit (:data:`~.reference.LOWER`, :data:`~.reference.UPPER`):
    mean angle and base curvature within ±1.5 and ±3 rad, amplitudes A0, A1 of 0.05-2 and
    0.05-2.5 rad, the phase lag ``lam`` within ±1 cycle, the shape exponents q, r of 0.3-4 and
    0.2-5, and the power-stroke fraction p within the warp's range.

    Returns
    -------
    dict
        Field name → :class:`~featherstar.validation.Number` (low, high, unit).
    """
    low, high = LOWER.as_dict(), UPPER.as_dict()
    return {k: Number(low=low[k], high=high[k], unit=_UNITS.get(k, "")) for k in low}


#: Layout of a stroke TOML (``reference-stroke fit`` writes it; ``--stroke FILE.toml`` reads it).
_DESCRIPTOR_ROW = {"target": None, "model": None, "residual": None}
STROKE_SCHEMA = {"calibrate_thrust": Flag(), "calibrate_speed": Flag(),
                 "descriptor_misfit": Number(), "starts": Number(low=1, integer=True),
                 "seed": Number(integer=True), "spread": Number(low=0.0),
                 "max_nfev": Number(low=1, integer=True),
                 "refine_nfev": Number(low=0, integer=True),
                 "parameters": None, "descriptors": AnyKeys(_DESCRIPTOR_ROW)}


def check_stroke_parameters(table: object, *, source: PathLike | None = None,
                            where: str = "parameters") -> StrokeParameters:
    """A ``[parameters]`` table as :class:`StrokeParameters`: every key given, in range.

    Parameters
    ----------
    table : dict
        The ``[parameters]`` table of a stroke TOML (angles in rad).
    source : str or Path, optional
        The file, for the error messages.
    where : str
        The table's name in the file (``parameters``, or an ensemble member's).

    Returns
    -------
    StrokeParameters

    Raises
    ------
    InputError
        Not a table, an unknown key (with the closest known one), a missing parameter (never
        a default), a value that is not a finite number or outside :func:`parameter_schema`.
    """
    schema = parameter_schema()
    checked = check_table(table, schema, source=source, where=where)  # a dict
    missing = [k for k in schema if k not in checked]
    if missing:
        raise InputError(f"missing {', '.join(missing)}", source=source, variable=where,
                         fix=f"give all of {', '.join(schema)} (angles in rad)")
    return StrokeParameters(**{k: float(checked[k]) for k in schema})


def load_reference_parameters(path: PathLike | None = None) -> tuple[StrokeParameters, dict]:
    """Fitted stroke parameters and the stored descriptor residuals of a stroke TOML.

    The file is checked against :data:`STROKE_SCHEMA` (unknown keys named, with the closest
    known one) and its ``[parameters]`` by :func:`check_stroke_parameters`.

    Parameters
    ----------
    path : str or Path, optional
        A stroke TOML (``[parameters]``, ``[descriptors.*]``); default the shipped one.

    Returns
    -------
    params : StrokeParameters
    descriptors : dict
        The ``[descriptors]`` tables (target, model, residual per descriptor).

    Raises
    ------
    InputError
        Missing, unreadable or invalid file (see :func:`check_stroke_parameters`).
    """
    path = Path(path) if path else data_dir() / PARAMS_NAME
    data = read_toml(path, what="stroke file",
                     fix="give a stroke TOML as written by featherstar reference-stroke fit")
    check_table(data, STROKE_SCHEMA, source=path)
    if "parameters" not in data:
        raise InputError("no [parameters] table", source=path, variable="parameters",
                         fix=f"add [parameters] with {', '.join(parameter_schema())}")
    return check_stroke_parameters(data["parameters"], source=path), data.get("descriptors", {})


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
