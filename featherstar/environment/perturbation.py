"""What a what-if environment changes: :class:`Perturbation` and its CLI spellings.

The request only — validated at construction, one-line errors naming the option, the value
and the range. The rebuild of an ENV.nc with it is :func:`.whatif.perturb_environment`
(the module docstring there says how each perturbation acts).
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, SupportsFloat, SupportsIndex

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:
    from .config import BuildConfig

__all__ = ["MAX_EDGE_SHIFT", "MAX_FACTOR", "Perturbation", "parse_factor", "parse_shift"]

#: Largest ice-edge shift accepted, degrees latitude (either way).
MAX_EDGE_SHIFT = 10.0
#: Largest scaling factor accepted (chlorophyll, currents).
MAX_FACTOR = 10.0
def _number(value: object, option: str, expected: str) -> float:
    try:
        if not isinstance(value, str | bytes | SupportsFloat | SupportsIndex):
            raise TypeError  # what float() rejects anyway
        out = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{value!r} is not a number", source=option,
                         fix=f"expected {expected}") from None
    if not math.isfinite(out):
        raise InputError(f"{value!r} is not finite", source=option, fix=f"expected {expected}")
    return out


@dataclass(frozen=True)
class Perturbation:
    """What a what-if environment changes (the identity by default).

    Attributes
    ----------
    ice_edge_shift : float
        Shift of the sea-ice edge, degrees latitude, positive north (more ice), within
        ±:data:`MAX_EDGE_SHIFT`.
    chlorophyll_factor : float
        Factor on the monthly surface chlorophyll, 0 … :data:`MAX_FACTOR`.
    current_speed_factor : float
        Factor on the surface currents, 0 … :data:`MAX_FACTOR`.
    slope_current : bool
        Keep the parametric Antarctic Slope and Coastal Current (False: both core speeds 0).

    Raises
    ------
    InputError
        A non-finite value, a negative or too large factor, a shift beyond the range: one
        line naming the option, the value and the range.
    """

    ice_edge_shift: float = 0.0
    chlorophyll_factor: float = 1.0
    current_speed_factor: float = 1.0
    slope_current: bool = True

    def __post_init__(self) -> None:
        shift = _number(self.ice_edge_shift, "--ice-edge",
                        f"degrees latitude within +-{MAX_EDGE_SHIFT:g}, e.g. +2deg")
        if abs(shift) > MAX_EDGE_SHIFT:
            raise InputError(f"ice-edge shift {shift:+g} deg is out of range", source="--ice-edge",
                             fix=f"expected -{MAX_EDGE_SHIFT:g} ... +{MAX_EDGE_SHIFT:g} degrees "
                                 "latitude (positive north)")
        object.__setattr__(self, "ice_edge_shift", shift)
        for name, option in (("chlorophyll_factor", "--chlorophyll"),
                             ("current_speed_factor", "--current-speed")):
            value = _number(getattr(self, name), option,
                            f"a factor 0 ... {MAX_FACTOR:g}, e.g. x0.8")
            if not 0.0 <= value <= MAX_FACTOR:
                raise InputError(f"factor {value:g} is out of range", source=option,
                                 fix=f"expected a factor 0 ... {MAX_FACTOR:g}, e.g. x0.8")
            object.__setattr__(self, name, value)
        if not isinstance(self.slope_current, bool | np.bool_):
            raise InputError(f"{self.slope_current!r} is not on/off", source="--slope-current",
                             fix="expected on or off")
        object.__setattr__(self, "slope_current", bool(self.slope_current))

    @classmethod
    def from_options(cls, ice_edge: str | None = None, chlorophyll: str | None = None,
                     current_speed: str | None = None,
                     slope_current: str | None = None) -> Perturbation:
        """From the CLI spellings ``"+2deg"``, ``"x0.8"``, ``"x1.2"``, ``"off"`` (None: as is)."""
        switch = True
        if slope_current is not None:
            text = str(slope_current).strip().lower()
            if text not in ("on", "off"):
                raise InputError(f"{slope_current!r} is not on/off", source="--slope-current",
                                 fix="expected on or off")
            switch = text == "on"
        return cls(
            ice_edge_shift=0.0 if ice_edge is None else parse_shift(ice_edge, "--ice-edge"),
            chlorophyll_factor=1.0 if chlorophyll is None else parse_factor(chlorophyll,
                                                                            "--chlorophyll"),
            current_speed_factor=1.0 if current_speed is None else parse_factor(
                current_speed, "--current-speed"),
            slope_current=switch)

    @property
    def changes(self) -> dict[str, float | bool]:
        """The fields that differ from the identity, by name."""
        base = Perturbation()
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if getattr(self, f.name) != getattr(base, f.name)}

    @property
    def is_identity(self) -> bool:
        """True when nothing changes."""
        return not self.changes

    def describe(self) -> str:
        """``"ice edge +2 deg latitude (north); chlorophyll x0.8; …"`` or ``"none"``."""
        words = {
            "ice_edge_shift": lambda v: f"ice edge {v:+g} deg latitude "
                                        f"({'north' if v > 0 else 'south'})",
            "chlorophyll_factor": lambda v: f"chlorophyll x{v:g}",
            "current_speed_factor": lambda v: f"surface currents x{v:g}",
            "slope_current": lambda v: "Antarctic Slope and Coastal Current "
                                       + ("on" if v else "off (core speeds 0)"),
        }
        return "; ".join(words[k](v) for k, v in self.changes.items()) or "none"

    def then(self, other: Perturbation) -> Perturbation:
        """The perturbation followed by *other*: shifts add, factors multiply.

        Raises
        ------
        InputError
            When the sum leaves the ranges of :class:`Perturbation`.
        """
        return Perturbation(
            ice_edge_shift=self.ice_edge_shift + other.ice_edge_shift,
            chlorophyll_factor=self.chlorophyll_factor * other.chlorophyll_factor,
            current_speed_factor=self.current_speed_factor * other.current_speed_factor,
            slope_current=self.slope_current and other.slope_current)

    def apply(self, config: BuildConfig) -> BuildConfig:
        """*config* with the parametric ice edges moved and the slope current switched off."""
        physics = config.physics
        if self.ice_edge_shift:
            ice = physics.sea_ice
            physics = dataclasses.replace(physics, sea_ice=dataclasses.replace(
                ice, winter_edge=ice.winter_edge + self.ice_edge_shift,
                summer_edge=ice.summer_edge + self.ice_edge_shift))
        if not self.slope_current:
            physics = dataclasses.replace(physics, slope_current=dataclasses.replace(
                physics.slope_current, slope_speed=0.0, coastal_speed=0.0))
        return dataclasses.replace(config, physics=physics)


def parse_shift(text: str | float, option: str = "--ice-edge") -> float:
    """``"+2deg"``, ``"-1.5"``, ``"2°"`` → degrees latitude (positive north)."""
    if isinstance(text, int | float):
        return float(text)
    match = re.fullmatch(r"\s*([+-]?[0-9.]+(?:e[+-]?\d+)?)\s*(deg|degrees?|°)?\s*",
                         str(text), re.IGNORECASE)
    if match is None:
        raise InputError(f"{text!r} is not a shift in degrees", source=option,
                         fix=f"expected e.g. +2deg (north) or -1deg (south), within "
                             f"+-{MAX_EDGE_SHIFT:g}")
    return _number(match.group(1), option, "a shift in degrees latitude")


def parse_factor(text: str | float, option: str) -> float:
    """``"x0.8"``, ``"*1.2"``, ``"0.8"`` → the factor."""
    if isinstance(text, int | float):
        return float(text)
    match = re.fullmatch(r"\s*[x*×]?\s*([+-]?[0-9.]+(?:e[+-]?\d+)?|nan|inf)\s*", str(text),
                         re.IGNORECASE)
    if match is None:
        raise InputError(f"{text!r} is not a factor", source=option,
                         fix=f"expected e.g. x0.8, a factor 0 ... {MAX_FACTOR:g}")
    return _number(match.group(1), option, f"a factor 0 ... {MAX_FACTOR:g}")
