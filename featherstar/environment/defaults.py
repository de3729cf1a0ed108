"""Settings of the environment build and of its offline default fields.

:class:`DemoSettings` holds every parameter of a build — grid, years, the physics of the
default fields (geostrophy, Ekman layer, COADS ice cover, the parametric climatologies of
:mod:`.parametric` and the slope current of :mod:`.slope_current`), the tidal window and the
habitability of P. kerguelensis — with the documented defaults. The ferret-datasets files
the default fields read, and how to install them, are in :mod:`.readers.ferret`
(:data:`~.readers.ferret.FERRET_DATA`, :data:`~.readers.ferret.FERRET_INSTALL`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from .grid import DEFAULT_HALF_WIDTH, DEFAULT_RESOLUTION
from .parametric import (
    ChlorophyllClimatology,
    InterannualVariation,
    SeaIceClimatology,
    TidalClimatology,
)
from .readers.ferret import FERRET_DATA, FERRET_INSTALL
from .slope_current import AntarcticSlopeCurrent

__all__ = ["COADS_BLEND", "DemoSettings", "FERRET_DATA", "FERRET_INSTALL", "SHELF_CURRENTS",
           "parse_years"]

#: Width (Gaussian sigma) of the blending of the COADS ice cover into the parametric one, m.
COADS_BLEND = 150_000.0
#: Sources of the currents of the Antarctic shelf band in the default currents.
SHELF_CURRENTS = ("parametric", "pop")


@dataclass(frozen=True)
class DemoSettings:
    """Parameters of the demo build (all have the documented defaults of docs/decisions.md).

    Attributes
    ----------
    resolution, half_width : float
        Grid cell size and centre-to-edge distance, m (801 × 801 cells of 8 322.29 m).
    years : (int, int)
        First and last synthetic year.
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
    arm_length, cost_of_living : float, optional
        Habitability: feeding radius (m) and cost of living (cal d-1); None takes them from
        the default species preset (P. kerguelensis: 0.142 m, 3.5 cal d-1 → 55.25 cal m-2
        d-1, :func:`featherstar.morphology.species.default_habitability`).
    chunk_x : int
        Columns per dask chunk of the monthly NPP chain.
    coastal_boundary, coastal_width : bool, float
        Remove the onshore component of the surface current next to the coast (no flow into
        land): fully in the first 1.5 cells, then with an e-folding width in m
        (:func:`.currents.coastal_no_normal_flow`; the real build uses the same function).
    workers : int, optional
        Threads (default: CPU count).
    """

    resolution: float = DEFAULT_RESOLUTION
    half_width: float = DEFAULT_HALF_WIDTH
    years: tuple = (2003, 2018)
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
    arm_length: float | None = None
    cost_of_living: float | None = None
    chunk_x: int = 401
    workers: int | None = None
    coastal_boundary: bool = True
    coastal_width: float = 25e3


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
