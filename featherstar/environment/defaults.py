"""The physics of the offline default fields of an environment build, and the years parser.

:class:`FieldPhysics` holds the parameters only the default fields read — geostrophy, Ekman
layer, COADS ice cover, the parametric climatologies of :mod:`.parametric`, the slope current
of :mod:`.slope_current`, the tidal window, the Suess cap and the coastal boundary — with the
documented defaults; it is the ``physics`` part of a build's :class:`~.config.BuildConfig`
(grid, years, sources, habitability and execution). The ferret-datasets files
the default fields read, and how to install them, are in :mod:`.readers.ferret`
(:data:`~.readers.ferret.FERRET_DATA`, :data:`~.readers.ferret.FERRET_INSTALL`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from .parametric import (
    ChlorophyllClimatology,
    InterannualVariation,
    SeaIceClimatology,
    TidalClimatology,
)
from .readers.ferret import FERRET_DATA, FERRET_INSTALL
from .slope_current import AntarcticSlopeCurrent

__all__ = ["COADS_BLEND", "FERRET_DATA", "FERRET_INSTALL", "SHELF_CURRENTS", "FieldPhysics",
           "parse_years"]

#: Width (Gaussian sigma) of the blending of the COADS ice cover into the parametric one, m.
COADS_BLEND = 150_000.0
#: Sources of the currents of the Antarctic shelf band in the default currents.
SHELF_CURRENTS = ("parametric", "pop")


@dataclass(frozen=True)
class FieldPhysics:
    """Physics of the offline default fields (defaults documented in docs/decisions.md).

    The ``physics`` part of a build's :class:`~.config.BuildConfig`: the parameters of the
    default (offline) fields, and the Suess cap and coastal boundary every build applies;
    grid, years, sources, habitability and execution are in the config itself.

    Attributes
    ----------
    reference_pressure : float
        Level of no motion of the geostrophic currents, dbar (1000).
    ekman_coefficient : float
        Surface Ekman drift per wind speed at 90° latitude, 0.0127 (speed 0.0127·W/√sin|φ|).
    ekman_angle : float
        Deflection of the surface drift from the wind, degrees (45; to the left in the south).
    ekman_depth_coefficient : float
        Ekman depth per wind speed at the pole, m per m s-1 (4.3: D_E = 4.3·W/√sin|φ|).
    ekman_layer_depth : float
        Depth over which the Ekman spiral is averaged, m (30: OSCAR's surface current is the
        0–30 m mean, Bonjean & Lagerloef 2002); see :func:`ekman_layer_mean_drift`.
    ice_ramp : float
        K above the freezing point over which the COADS ice cover falls from 1 to 0.
    ice_salinity : float
        Absolute salinity for the freezing point of surface water, g kg-1.
    chlorophyll, sea_ice, tides : parametric climatologies (:mod:`.parametric`)
    slope_current : AntarcticSlopeCurrent
        Parametric Antarctic Slope and Coastal Current added to the background currents
        (:mod:`.slope_current`; core speeds 0 switch it off).
    shelf_currents : {"parametric", "pop"}
        Source of the currents in the Antarctic shelf-and-slope band: the background plus the
        parametric overlay (default), or the CCSM POP 1° time-mean 5 m velocity of Debian's
        libncarg-data (:func:`.readers.read_pop_velocity`), blended in with
        :func:`.slope_current.shelf_band_weight` (1 on the shelf and to 60 km offshore of
        the 1000 m isobath, 0 beyond 120 km; the parametric composition where POP has land).
    pop_file : str or Path, optional
        The POP file (default :data:`.readers.pop.POP_FILE`).
    variation : InterannualVariation
        Year-to-year modulation (Antarctic Circumpolar Wave).
    tide_start : str
        First time of the tidal prediction (UTC).
    tide_days, tide_step_hours : float
        Length and step of the prediction window (28 days hourly, thesis Sec 4.7.3).
    tide_min_depth : float
        Least depth the tidal transports are divided by, m (10; SPEC §8,
        :func:`.tides.bounded_depth`).
    suess_cap : bool
        Cap the Suess ratio at 1 (SPEC §8).
    coastal_boundary, coastal_width : bool, float
        Remove the onshore component of the surface current next to the coast (no flow into
        land): fully in the first 1.5 cells, then with an e-folding width in m
        (:func:`.currents.coastal_no_normal_flow`; the real build uses the same function).

    Raises
    ------
    InputError
        At construction, for a value out of its range (one line naming the parameter).
    """

    reference_pressure: float = 1000.0
    ekman_coefficient: float = 0.0127
    ekman_angle: float = 45.0
    ekman_depth_coefficient: float = 4.3
    ekman_layer_depth: float = 30.0
    ice_ramp: float = 0.5
    ice_salinity: float = 34.3
    chlorophyll: ChlorophyllClimatology = field(default_factory=ChlorophyllClimatology)
    sea_ice: SeaIceClimatology = field(default_factory=SeaIceClimatology)
    tides: TidalClimatology = field(default_factory=TidalClimatology)
    slope_current: AntarcticSlopeCurrent = field(default_factory=AntarcticSlopeCurrent)
    shelf_currents: str = "parametric"
    pop_file: str | Path | None = None
    variation: InterannualVariation = field(default_factory=InterannualVariation)
    tide_start: str = "2018-01-01T00:00:00"
    tide_days: float = 28.0
    tide_step_hours: float = 1.0
    tide_min_depth: float = 10.0
    suess_cap: bool = True
    coastal_boundary: bool = True
    coastal_width: float = 25e3

    def __post_init__(self) -> None:
        from ..validation import check_number

        def put(name: str, value: object) -> None:
            object.__setattr__(self, name, value)

        for name, low, strict in _PHYSICS_RANGES:
            put(name, check_number(getattr(self, name), f"physics.{name}", low=low,
                                   low_open=strict))
        put("ekman_angle", check_number(self.ekman_angle, "physics.ekman_angle", low=-90.0,
                                        high=90.0, unit="degrees"))
        shelf = str(self.shelf_currents).strip().lower()
        if shelf not in SHELF_CURRENTS:
            raise InputError(f"unknown shelf-band currents {self.shelf_currents!r}",
                             variable="physics.shelf_currents",
                             fix=f"use one of {', '.join(SHELF_CURRENTS)}")
        put("shelf_currents", shelf)
        for name in ("suess_cap", "coastal_boundary"):
            if not isinstance(getattr(self, name), bool):
                raise InputError(f"must be true or false, got {getattr(self, name)!r}",
                                 variable=f"physics.{name}")
        for name, kind in _PHYSICS_PARTS.items():
            if not isinstance(getattr(self, name), kind):
                raise InputError(f"must be a {kind.__name__}, got {getattr(self, name)!r}",
                                 variable=f"physics.{name}")


#: The numbers of :class:`FieldPhysics` with their lower bound (and whether it is excluded).
_PHYSICS_RANGES = (("reference_pressure", 0.0, True), ("ekman_coefficient", 0.0, False),
                   ("ekman_depth_coefficient", 0.0, False), ("ekman_layer_depth", 0.0, True),
                   ("ice_ramp", 0.0, True), ("ice_salinity", 0.0, False),
                   ("tide_days", 0.0, True), ("tide_step_hours", 0.0, True),
                   ("tide_min_depth", 0.0, True), ("coastal_width", 0.0, True))
#: The parametric parts of :class:`FieldPhysics` and their classes.
_PHYSICS_PARTS = {"chlorophyll": ChlorophyllClimatology, "sea_ice": SeaIceClimatology,
                  "tides": TidalClimatology, "slope_current": AntarcticSlopeCurrent,
                  "variation": InterannualVariation}


def parse_years(text: str | int | tuple[int | str, ...] | list[int | str]) -> tuple[int, int]:
    """``"2003-2018"`` (or ``"2010"``, or a pair) → (first, last) year.

    Raises
    ------
    InputError
        For anything that is not one or two years with first ≤ last.
    """
    if isinstance(text, tuple | list):
        parts = [str(p) for p in text]
    else:
        parts = [p for p in str(text).replace(":", "-").split("-") if p.strip()]
    try:
        if len(parts) not in (1, 2):
            raise ValueError
        first, last = int(parts[0]), int(parts[-1])
    except ValueError:
        raise InputError(f"expected YEAR or FIRST-LAST, got {text!r}", source="--years",
                         fix="pass e.g. --years 2003-2018") from None
    if last < first or first < 1:
        raise InputError(f"years {first}-{last} are not in order", source="--years",
                         fix="pass e.g. --years 2003-2018")
    return first, last
