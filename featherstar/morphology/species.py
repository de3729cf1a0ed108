"""Species presets: the morphological regressions, counts, density and ambient water of a crinoid.

A species is described by a TOML file (see ``presets/promachocrinus_kerguelensis.toml``);
:func:`load_species` validates it at load time and returns a frozen :class:`Species`.

The optional ``[performance]`` table carries the swimming speed and cost at the maximum range
velocity (MRV, Sec 4.6, Tab 5.9) with their provenance, for the dispersal engine:
``featherstar mrv --species FILE --write-performance OUT.toml`` writes it from a stroke's MRV
(:func:`species_toml_with_performance`).
"""

from __future__ import annotations

import functools
import math
import re
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any, TypeVar, cast, get_args

import numpy as np

from .._typing import FloatArray, PathLike, SeawaterMethod
from ..errors import InputError
from ..validation import parse_toml, read_text

PRESETS = {"promachocrinus_kerguelensis": "promachocrinus_kerguelensis.toml"}
DEFAULT_SPECIES = "promachocrinus_kerguelensis"
#: Keys of ``[energetics]`` / ``[performance]`` whose one source is the default preset: every
#: default of them (Species, SwimPerformance, Scenario, the build's habitability) reads it.
PRESET_KEYS = {"feeding_radius": "energetics", "metabolic_cost": "energetics",
               "reproductive_cost": "energetics", "swim_speed": "performance",
               "swim_cost": "performance"}


@functools.lru_cache(maxsize=1)
def preset_defaults() -> MappingProxyType[str, float]:
    """Feeding radius, costs and MRV swimming of the default preset, read once from its TOML.

    P. kerguelensis: ``feeding_radius`` 0.142 m (the arm length taken as the radius of the
    circular feeding area π·l² = 0.0633 m², Eq 4.105, Tab 5.9), ``metabolic_cost`` 2.7 and
    ``reproductive_cost`` 0.8 cal d-1 (Tab 5.8), ``swim_speed`` 0.029 m s-1 and
    ``swim_cost`` 12.3 cal h-1 (Tab 5.9).

    Returns
    -------
    mapping
        {key of :data:`PRESET_KEYS`: value} (read-only).
    """
    preset = resources.files("featherstar.morphology").joinpath("presets",
                                                                 PRESETS[DEFAULT_SPECIES])
    data = tomllib.loads(preset.read_text(encoding="utf-8"))
    return MappingProxyType({k: float(data[table][k]) for k, table in PRESET_KEYS.items()})


def preset_default(key: str) -> float:
    """One value of :func:`preset_defaults` (the default of a field, read at each call).

    Parameters
    ----------
    key : str
        ``feeding_radius`` [m], ``metabolic_cost`` / ``reproductive_cost`` [cal d-1],
        ``swim_speed`` [m s-1] or ``swim_cost`` [cal h-1].

    Returns
    -------
    float
        The default preset's value.
    """
    return preset_defaults()[key]


def _preset_field(key: str) -> Any:
    """A dataclass field whose default is the default preset's *key*."""
    return field(default_factory=functools.partial(preset_default, key))


@dataclass(frozen=True)
class ExponentialRegression:
    """``value [mm] = a * exp(b * n + c) + d0`` over the position ``n`` (Eq 5.1)."""

    a: float
    b: float
    c: float = 0.0
    d0: float = 0.0

    def __call__(self, n: float | np.ndarray) -> FloatArray | float:
        """Value [mm] at the position(s) *n* (a float for a scalar *n*)."""
        return self.a * math.e ** (self.b * n + self.c) + self.d0


@dataclass(frozen=True)
class LinearRegression:
    """``value [mm] = slope * n + intercept`` over the position ``n`` (Eq 5.2, 5.3)."""

    slope: float
    intercept: float

    def __call__(self, n: float | np.ndarray) -> FloatArray | float:
        """Value [mm] at the position(s) *n* (a float for a scalar *n*)."""
        return self.slope * n + self.intercept


@dataclass(frozen=True)
class Water:
    """Ambient water: temperature [degC], pressure [MPa], NaCl mass fraction, seawater model."""

    temperature: float
    pressure: float
    salinity: float
    method: SeawaterMethod = "kuder2011"


@dataclass(frozen=True)
class SwimPerformance:
    """Swimming at the maximum range velocity, with its provenance (``[performance]``).

    Attributes
    ----------
    swim_speed : float
        Swimming speed at the MRV [m s-1] (the vertical MRV speed, Tab 5.7, 5.9).
    swim_cost : float
        Metabolic cost of swimming at the MRV [cal h-1] (E_MRV, Tab 5.7, 5.9).
    stroke : str
        Stroke the numbers come from (``default``, ``speed-calibrated``, a file name, or
        ``thesis`` for the printed Tab 5.9 values).
    source : str
        Who computed them (e.g. ``featherstar 0.1.0 mrv``, or the thesis table).
    date : str
        ISO date of the computation ("" when unknown).
    swim_speed_range, swim_cost_range : (float, float) or None
        Range over a stroke ensemble [m s-1], [cal h-1], when one was run.
    """

    swim_speed: float = _preset_field("swim_speed")
    swim_cost: float = _preset_field("swim_cost")
    stroke: str = "thesis"
    source: str = "Owsianowski thesis Tab 5.9 (MRV)"
    date: str = ""
    swim_speed_range: tuple[float, float] | None = None
    swim_cost_range: tuple[float, float] | None = None

    def as_dict(self) -> dict:
        """The ``[performance]`` table: the ranges as lists, and only when they are set.

        Returns
        -------
        dict
            ``swim_speed``, ``swim_cost``, ``stroke``, ``source``, ``date`` and the ranges
            that are set, TOML-ready.
        """
        out = {"swim_speed": self.swim_speed, "swim_cost": self.swim_cost,
               "stroke": self.stroke, "source": self.source, "date": self.date}
        if self.swim_speed_range is not None:
            out["swim_speed_range"] = list(self.swim_speed_range)
        if self.swim_cost_range is not None:
            out["swim_cost_range"] = list(self.swim_cost_range)
        return out


#: The keys of ``[performance]`` (the others are rejected as typos).
PERFORMANCE_KEYS = ("swim_speed", "swim_cost", "stroke", "source", "date", "swim_speed_range",
                    "swim_cost_range")


def performance_from_dict(table: dict, source: PathLike | None = None) -> SwimPerformance:
    """Build and validate :class:`SwimPerformance` from a ``[performance]`` table.

    Parameters
    ----------
    table : dict
        The parsed ``[performance]`` table (keys :data:`PERFORMANCE_KEYS`).
    source : str or Path, optional
        File named in the errors.

    Returns
    -------
    SwimPerformance

    Raises
    ------
    InputError
        Not a table, unknown or missing keys, values out of range.
    """
    if not isinstance(table, dict):
        raise InputError("[performance] must be a table", source=source, variable="performance")
    unknown = sorted(set(table) - set(PERFORMANCE_KEYS))
    if unknown:
        raise InputError(f"unknown key(s) {', '.join(unknown)}", source=source,
                         variable="performance", fix=f"use {', '.join(PERFORMANCE_KEYS)}")
    out: dict[str, Any] = {}
    for key, upper, unit in (("swim_speed", 1.0, "m s-1"), ("swim_cost", 1e4, "cal h-1")):
        if key not in table:
            raise InputError(f"missing key {key!r} in [performance]", source=source,
                             variable=f"performance.{key}")
        try:
            v = float(table[key])
        except (TypeError, ValueError):
            raise InputError("must be a number", source=source,
                             variable=f"performance.{key}") from None
        if not (math.isfinite(v) and 0 <= v <= upper):
            raise InputError(f"{v} {unit} outside 0...{upper:g}", source=source,
                             variable=f"performance.{key}",
                             fix="swim_speed is in m/s (0.029, not 29)" if key == "swim_speed"
                             else None)
        out[key] = v
        rng = table.get(f"{key}_range")
        if rng is not None:
            try:
                lo, hi = (float(x) for x in rng)
            except (TypeError, ValueError):
                raise InputError("must be [min, max]", source=source,
                                 variable=f"performance.{key}_range") from None
            if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo <= hi):
                raise InputError(f"[{lo}, {hi}] is not a range of non-negative numbers",
                                 source=source, variable=f"performance.{key}_range")
            out[f"{key}_range"] = (lo, hi)
    for key in ("stroke", "source", "date"):
        if key in table:
            if not isinstance(table[key], str):
                raise InputError("must be a string", source=source,
                                 variable=f"performance.{key}")
            out[key] = table[key]
    return SwimPerformance(**out)


@dataclass(frozen=True)
class Species:
    """Morphological blueprint of a feather star (thesis Sec 4.1, 5.1; SPEC §2).

    Lengths in metres except the regressions, which are in millimetres as printed.
    """

    name: str
    water: Water
    arm_length: float
    arms: int
    density_excess: float  # kg m-3 over seawater
    brachial_length: ExponentialRegression
    brachial_diameter: ExponentialRegression
    pinnules_per_brachial: int
    pinnulars: int
    pinnular_length: LinearRegression
    pinnular_diameter_ratio: ExponentialRegression
    pinnule_angle: float  # deg
    calyx_diameter: float
    primibrachials: int
    primibrachial_length: float
    primibrachial_diameter: float
    cirri: int
    cirrals: int
    cirral_length: LinearRegression
    cirral_diameter: LinearRegression
    cirrus_length: float
    cirri_angle: float  # deg
    muscle_efficiency: float = 0.25
    metabolic_cost: float = _preset_field("metabolic_cost")  # cal d-1
    reproductive_cost: float = _preset_field("reproductive_cost")  # cal d-1
    # m: the arm length taken as the radius of the circular feeding area (Eq 4.105, Tab 5.9)
    feeding_radius: float = _preset_field("feeding_radius")
    performance: SwimPerformance = field(default_factory=SwimPerformance)
    source: str | None = None

    @property
    def cost_of_living(self) -> float:
        """Metabolic + reproductive cost E_living [cal d-1] (Tab 5.8; 3.5 for the preset)."""
        return self.metabolic_cost + self.reproductive_cost

    @property
    def swim_speed(self) -> float:
        """Swimming speed at the MRV [m s-1] (``[performance] swim_speed``)."""
        return self.performance.swim_speed

    @property
    def swim_cost(self) -> float:
        """Metabolic cost of swimming at the MRV [cal h-1] (``[performance] swim_cost``)."""
        return self.performance.swim_cost

    def with_(self, **changes: Any) -> Species:
        """Return a copy with some fields replaced (validated).

        Parameters
        ----------
        **changes
            :class:`Species` fields and their new values.

        Returns
        -------
        Species
        """
        out = replace(self, **changes)
        _validate(out, self.source)
        return out


def _get(table: Any, key: str, src: PathLike | None, section: str) -> Any:
    try:
        return table[key]
    except (KeyError, TypeError):
        raise InputError(f"missing key {key!r} in [{section}]", source=src,
                         variable=f"{section}.{key}",
                         fix="see the shipped preset for the layout") from None


_Regression = TypeVar("_Regression", ExponentialRegression, LinearRegression)


def _regression(cls: type[_Regression], table: dict, src: PathLike | None,
                name: str) -> _Regression:
    try:
        return cls(**{k: float(v) for k, v in table.items()})
    except (TypeError, ValueError) as exc:
        raise InputError(f"bad regression ({exc})", source=src, variable=name) from None


def _water_method(water: dict, source: PathLike | None) -> SeawaterMethod:
    """``[water] method`` of a species file, checked against the seawater models."""
    method = water.get("method", "kuder2011")
    if method not in get_args(SeawaterMethod):
        raise InputError(f"unknown seawater method {method!r}", source=source,
                         variable="water.method",
                         fix=f"use one of {', '.join(get_args(SeawaterMethod))}")
    return cast("SeawaterMethod", method)


def species_from_dict(data: dict, source: PathLike | None = None) -> Species:
    """Build and validate a :class:`Species` from a parsed TOML mapping.

    Parameters
    ----------
    data : dict
        The parsed species TOML (the layout of the shipped preset).
    source : str or Path, optional
        File or preset named in the errors.

    Returns
    -------
    Species

    Raises
    ------
    InputError
        Missing tables or keys, bad regressions, values out of range.
    """
    s = source
    sec = {k: data.get(k) for k in ("species", "water", "body", "brachial", "pinnule", "calyx",
                                     "primibrachial", "cirri")}
    for k, v in sec.items():
        if not isinstance(v, dict):
            raise InputError(f"missing table [{k}]", source=s, variable=k,
                             fix="see the shipped preset for the layout")
    tables: dict[str, dict] = {k: v for k, v in sec.items() if isinstance(v, dict)}
    w, b, br, pi, ci = (tables[k] for k in ("water", "body", "brachial", "pinnule", "cirri"))
    en = data.get("energetics", {})
    legacy = {k: en[k] for k in ("swim_speed", "swim_cost") if k in en}
    if "performance" in data:
        if legacy:
            raise InputError("swim_speed/swim_cost in both [energetics] and [performance]",
                             source=s, variable="energetics.swim_speed",
                             fix="keep them in [performance] only")
        perf = performance_from_dict(data["performance"], s)
    elif legacy:  # older species files: the MRV numbers in [energetics], no provenance
        perf = performance_from_dict({"swim_speed": legacy.get("swim_speed",
                                                               preset_default("swim_speed")),
                                      "swim_cost": legacy.get("swim_cost",
                                                              preset_default("swim_cost")),
                                      "stroke": "unknown", "source": "[energetics]"}, s)
    else:
        perf = SwimPerformance()
    sp = Species(
        name=str(_get(sec["species"], "name", s, "species")),
        water=Water(float(_get(w, "temperature", s, "water")),
                    float(_get(w, "pressure", s, "water")),
                    float(_get(w, "salinity", s, "water")), _water_method(w, s)),
        arm_length=float(_get(b, "arm_length", s, "body")),
        arms=int(_get(b, "arms", s, "body")),
        density_excess=float(_get(b, "density_excess", s, "body")),
        brachial_length=_regression(ExponentialRegression, _get(br, "length", s, "brachial"), s,
                                    "brachial.length"),
        brachial_diameter=_regression(ExponentialRegression, _get(br, "diameter", s, "brachial"), s,
                                      "brachial.diameter"),
        pinnules_per_brachial=int(_get(pi, "per_brachial", s, "pinnule")),
        pinnulars=int(_get(pi, "pinnulars", s, "pinnule")),
        pinnular_length=_regression(LinearRegression, _get(pi, "length", s, "pinnule"), s,
                                    "pinnule.length"),
        pinnular_diameter_ratio=_regression(ExponentialRegression,
                                            _get(pi, "diameter_ratio", s, "pinnule"), s,
                                            "pinnule.diameter_ratio"),
        pinnule_angle=float(_get(pi, "angle", s, "pinnule")),
        calyx_diameter=float(_get(sec["calyx"], "diameter", s, "calyx")),
        primibrachials=int(_get(sec["primibrachial"], "count", s, "primibrachial")),
        primibrachial_length=float(_get(sec["primibrachial"], "length", s, "primibrachial")),
        primibrachial_diameter=float(_get(sec["primibrachial"], "diameter", s, "primibrachial")),
        cirri=int(_get(ci, "count", s, "cirri")),
        cirrals=int(_get(ci, "cirrals", s, "cirri")),
        cirral_length=_regression(LinearRegression, _get(ci, "length", s, "cirri"), s,
                                  "cirri.length"),
        cirral_diameter=_regression(LinearRegression, _get(ci, "diameter", s, "cirri"), s,
                                    "cirri.diameter"),
        cirrus_length=float(_get(ci, "total_length", s, "cirri")),
        cirri_angle=float(ci.get("angle", 45.0)),
        muscle_efficiency=float(en.get("muscle_efficiency", 0.25)),
        metabolic_cost=float(en.get("metabolic_cost", preset_default("metabolic_cost"))),
        reproductive_cost=float(en.get("reproductive_cost",
                                       preset_default("reproductive_cost"))),
        feeding_radius=_feeding_radius(en, b, s),
        performance=perf,
        source=None if source is None else str(source),
    )
    _validate(sp, source)
    return sp


def _feeding_radius(en: dict, body: dict, src: PathLike | None) -> float:
    """``[energetics] feeding_radius``: the radius l of the feeding area π·l² (Eq 4.105).

    ``arm_length`` is its old name there (an accepted alias); a species file with neither
    feeds over the arm length of its body.
    """
    if "feeding_radius" in en and "arm_length" in en:
        raise InputError("both energetics.feeding_radius and its old name energetics.arm_length",
                         source=src, variable="energetics.arm_length",
                         fix="keep feeding_radius only")
    value = en.get("feeding_radius", en.get("arm_length"))
    return float(_get(body, "arm_length", src, "body") if value is None else value)


def _validate(sp: Species, src: PathLike | None) -> None:
    positive = ["arm_length", "calyx_diameter", "primibrachial_length", "primibrachial_diameter",
                "cirrus_length", "muscle_efficiency", "feeding_radius"]
    for name in positive:
        v = getattr(sp, name)
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"must be a positive number, got {v}", source=src, variable=name)
    for name in ("arms", "pinnules_per_brachial", "pinnulars", "cirrals"):
        if getattr(sp, name) < 1:
            raise InputError("must be at least 1", source=src, variable=name)
    for name in ("primibrachials", "cirri"):
        if getattr(sp, name) < 0:
            raise InputError("must not be negative", source=src, variable=name)
    if not 0.0 <= sp.pinnule_angle <= 90.0:
        raise InputError(f"pinnule angle {sp.pinnule_angle} deg outside 0...90", source=src,
                         variable="pinnule.angle")
    if not 0.0 <= sp.cirri_angle <= 90.0:
        raise InputError(f"cirri angle {sp.cirri_angle} deg outside 0...90", source=src,
                         variable="cirri.angle")
    if not (math.isfinite(sp.density_excess) and sp.density_excess >= 0):
        raise InputError(f"must be a finite number ≥ 0, got {sp.density_excess}", source=src,
                         variable="body.density_excess", fix="give the tissue density over "
                         "seawater in kg m-3, e.g. 56")
    if sp.arm_length > 1.0:
        raise InputError(f"arm length {sp.arm_length} m is implausible", source=src,
                         variable="body.arm_length", fix="lengths are in metres (0.14, not 140)")
    if sp.muscle_efficiency > 1:
        raise InputError("must be at most 1", source=src, variable="energetics.muscle_efficiency")


def species_text(path_or_name: PathLike | None = None) -> tuple[str, str]:
    """TOML text and source label of a species preset or file.

    Parameters
    ----------
    path_or_name : str or Path, optional
        Preset name (:data:`PRESETS`) or TOML file; None the default preset.

    Returns
    -------
    text, source : str
        The file's text and ``"preset:<name>"`` or the file's path.
    """
    if path_or_name is None:
        path_or_name = DEFAULT_SPECIES
    key = str(path_or_name)
    if key in PRESETS:
        preset = resources.files("featherstar.morphology").joinpath("presets", PRESETS[key])
        return preset.read_text(encoding="utf-8"), f"preset:{key}"
    path = Path(path_or_name)
    if not path.is_file():
        raise InputError("species file not found", source=path,
                         fix=f"give a TOML file or one of the presets {', '.join(PRESETS)}")
    return read_text(path, what="species file"), str(path)


def _toml_scalar(v: str | float | Sequence[float]) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, Sequence):
        return "[" + ", ".join(_toml_scalar(x) for x in v) + "]"
    return repr(float(v))


_TABLE = re.compile(r"^\s*\[")


def species_toml_with_performance(text: str, performance: SwimPerformance) -> str:
    """A species TOML text with its ``[performance]`` table replaced by *performance*.

    The rest of the file (comments included) is kept; swim_speed/swim_cost lines of an old
    ``[energetics]`` table are dropped so that the file has one source of them.

    Parameters
    ----------
    text : str
        A species TOML text.
    performance : SwimPerformance
        The new ``[performance]`` table.

    Returns
    -------
    str
        The new TOML text.
    """
    out, section = [], None
    for line in text.splitlines():
        if _TABLE.match(line):
            section = line.strip().split("]")[0].lstrip("[").strip()
        if section == "performance":
            continue
        if section == "energetics" and re.match(r"^\s*(swim_speed|swim_cost)\s*=", line):
            continue
        out.append(line)
    while out and not out[-1].strip():
        out.pop()
    out += ["", "[performance]                # swimming at the MRV (Sec 4.6, Tab 5.9)"]
    for k, v in performance.as_dict().items():
        out.append(f"{k} = {_toml_scalar(v)}")
    return "\n".join(out) + "\n"


def write_species_with_performance(path_or_name: PathLike | None, performance: SwimPerformance,
                                   out: PathLike) -> Path:
    """Write a species preset or file, with a new ``[performance]`` table, to *out*.

    The copy of *path_or_name*, with *performance* as its ``[performance]`` table, is
    checked to load and then written to *out*.

    Parameters
    ----------
    path_or_name : str or Path or None
        Species preset name or TOML file (None: the default preset).
    performance : SwimPerformance
    out : str or Path
        The new species TOML.

    Returns
    -------
    Path
        *out*, written atomically.
    """
    from ..io import write_text_atomic

    text, src = species_text(path_or_name)
    new = species_toml_with_performance(text, performance)
    species_from_dict(tomllib.loads(new), source=out)  # validate before writing
    return write_text_atomic(out, new)


def load_species(path_or_name: str | Path | None = None) -> Species:
    """Load a species preset by name (``promachocrinus_kerguelensis``) or from a TOML file.

    Parameters
    ----------
    path_or_name : str or Path, optional
        Preset name or path to a user's TOML file; ``None`` gives the default preset.

    Returns
    -------
    Species

    Raises
    ------
    InputError
        Unknown preset, missing file, invalid TOML or invalid values.
    """
    text, src = species_text(path_or_name)
    data = parse_toml(text, source=src)
    if not src.startswith("preset:"):
        check_species_keys(data, src)
    return species_from_dict(data, source=src)


def default_habitability() -> tuple[float, float]:
    """(feeding radius m, cost of living cal d-1) of the default species preset.

    The one source of the habitability defaults of the environment chain (0.142 m and
    2.7 + 0.8 = 3.5 cal d-1 for P. kerguelensis, Tab 5.8-5.9).

    Returns
    -------
    feeding_radius, cost_of_living : float
        [m] and [cal d-1].
    """
    d = preset_defaults()
    return d["feeding_radius"], d["metabolic_cost"] + d["reproductive_cost"]


def check_species_keys(data: dict, source: PathLike | None = None) -> None:
    """Refuse unknown keys and wrong types in a species TOML (a typo never passes silently).

    The accepted layout is that of the default preset (every table and key it has, with the
    type of its value: integers must be whole numbers, numbers finite).

    Parameters
    ----------
    data : dict
        The parsed species TOML.
    source : str or Path, optional
        File named in the errors.

    Raises
    ------
    InputError
        An unknown key or a wrongly typed value, naming its table and key.
    """
    from ..validation import Items, Number, check_table, schema_from_example

    preset = resources.files("featherstar.morphology").joinpath("presets",
                                                                 PRESETS[DEFAULT_SPECIES])
    schema = schema_from_example(tomllib.loads(preset.read_text(encoding="utf-8")))
    # keys a preset need not have: ensemble ranges of the performance, and the old place of
    # swim_speed/swim_cost in [energetics] (files written before [performance] existed)
    schema["performance"].update({"swim_speed_range": Items(Number()),
                                  "swim_cost_range": Items(Number())})
    schema["energetics"].update({"swim_speed": Number(), "swim_cost": Number(),
                                 "arm_length": Number()})  # old name of feeding_radius
    check_table(data, schema,
                source=source)
