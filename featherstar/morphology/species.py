"""Species presets: the morphological regressions, counts, density and ambient water of a crinoid.

A species is described by a TOML file (see ``presets/promachocrinus_kerguelensis.toml``);
:func:`load_species` validates it at load time and returns a frozen :class:`Species`.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

from ..errors import InputError
from ..validation import read_text

PRESETS = {"promachocrinus_kerguelensis": "promachocrinus_kerguelensis.toml"}
DEFAULT_SPECIES = "promachocrinus_kerguelensis"


@dataclass(frozen=True)
class ExponentialRegression:
    """``value [mm] = a * exp(b * n + c) + d0`` over the position ``n`` (Eq 5.1)."""

    a: float
    b: float
    c: float = 0.0
    d0: float = 0.0

    def __call__(self, n):
        return self.a * math.e ** (self.b * n + self.c) + self.d0


@dataclass(frozen=True)
class LinearRegression:
    """``value [mm] = slope * n + intercept`` over the position ``n`` (Eq 5.2, 5.3)."""

    slope: float
    intercept: float

    def __call__(self, n):
        return self.slope * n + self.intercept


@dataclass(frozen=True)
class Water:
    """Ambient water: temperature [degC], pressure [MPa], NaCl mass fraction, seawater model."""

    temperature: float
    pressure: float
    salinity: float
    method: str = "kuder2011"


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
    metabolic_cost: float = 2.7  # cal d-1
    reproductive_cost: float = 0.8  # cal d-1
    swim_speed: float = 0.029  # m s-1
    swim_cost: float = 12.3  # cal h-1
    source: str | None = None

    def with_(self, **changes) -> Species:
        """Return a copy with some fields replaced (validated)."""
        out = replace(self, **changes)
        _validate(out, self.source)
        return out


def _get(table: dict, key: str, src, section: str):
    try:
        return table[key]
    except (KeyError, TypeError):
        raise InputError(f"missing key {key!r} in [{section}]", source=src,
                         variable=f"{section}.{key}",
                         fix="see the shipped preset for the layout") from None


def _regression(cls, table, src, name):
    try:
        return cls(**{k: float(v) for k, v in table.items()})
    except (TypeError, ValueError) as exc:
        raise InputError(f"bad regression ({exc})", source=src, variable=name) from None


def species_from_dict(data: dict, source=None) -> Species:
    """Build and validate a :class:`Species` from a parsed TOML mapping."""
    s = source
    sec = {k: data.get(k) for k in ("species", "water", "body", "brachial", "pinnule", "calyx",
                                     "primibrachial", "cirri")}
    for k, v in sec.items():
        if not isinstance(v, dict):
            raise InputError(f"missing table [{k}]", source=s, variable=k,
                             fix="see the shipped preset for the layout")
    w, b, br, pi, ci = sec["water"], sec["body"], sec["brachial"], sec["pinnule"], sec["cirri"]
    en = data.get("energetics", {})
    sp = Species(
        name=str(_get(sec["species"], "name", s, "species")),
        water=Water(float(_get(w, "temperature", s, "water")),
                    float(_get(w, "pressure", s, "water")),
                    float(_get(w, "salinity", s, "water")), str(w.get("method", "kuder2011"))),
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
        metabolic_cost=float(en.get("metabolic_cost", 2.7)),
        reproductive_cost=float(en.get("reproductive_cost", 0.8)),
        swim_speed=float(en.get("swim_speed", 0.029)),
        swim_cost=float(en.get("swim_cost", 12.3)),
        source=None if source is None else str(source),
    )
    _validate(sp, source)
    return sp


def _validate(sp: Species, src) -> None:
    positive = ["arm_length", "calyx_diameter", "primibrachial_length", "primibrachial_diameter",
                "cirrus_length", "muscle_efficiency"]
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


def load_species(path_or_name: str | Path | None = None) -> Species:
    """Load a species preset by name (``promachocrinus_kerguelensis``) or from a TOML file.

    Parameters
    ----------
    path_or_name : str or Path, optional
        Preset name or path to a user's TOML file; ``None`` gives the default preset.

    Raises
    ------
    InputError
        Unknown preset, missing file, invalid TOML or invalid values.
    """
    if path_or_name is None:
        path_or_name = DEFAULT_SPECIES
    key = str(path_or_name)
    if key in PRESETS:
        preset = resources.files("featherstar.morphology").joinpath("presets", PRESETS[key])
        text = preset.read_text(encoding="utf-8")
        src = f"preset:{key}"
    else:
        path = Path(path_or_name)
        if not path.is_file():
            raise InputError("species file not found", source=path,
                             fix=f"give a TOML file or one of the presets {', '.join(PRESETS)}")
        text, src = read_text(path, what="species file"), str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"invalid TOML ({exc})", source=src) from None
    if key not in PRESETS:
        check_species_keys(data, src)
    return species_from_dict(data, source=src)


def check_species_keys(data: dict, source=None) -> None:
    """Refuse unknown keys and wrong types in a species TOML (a typo never passes silently).

    The accepted layout is that of the default preset (every table and key it has, with the
    type of its value: integers must be whole numbers, numbers finite).
    """
    from ..validation import check_table, schema_from_example

    preset = resources.files("featherstar.morphology").joinpath("presets",
                                                                 PRESETS[DEFAULT_SPECIES])
    check_table(data, schema_from_example(tomllib.loads(preset.read_text(encoding="utf-8"))),
                source=source)
