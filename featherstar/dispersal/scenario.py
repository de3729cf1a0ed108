"""Dispersal scenarios: the frozen, validated parameter set of one run (SPEC §9, Tab 5.9-5.10).

A :class:`Scenario` holds everything :func:`featherstar.dispersal.simulate` needs besides the
environment: origins, the species' swimming and costs, larval drift, tides, currents,
productivity mode, simulated years and maturity delay. It is immutable and validated at
construction, so an ensemble driver can hash, pickle and ship it to workers; every bad value
raises :class:`featherstar.errors.InputError` naming the parameter and the fix.

The species' defaults come from the species preset, read once
(:func:`featherstar.morphology.species.preset_defaults`); for *P. kerguelensis* (Tab 5.9):
swimming 0.029 m s-1 at 12.3 cal h-1 (the MRV of Tab 5.7), metabolic 2.7 + reproductive
0.8 cal d-1 (Tab 5.8), feeding radius 0.142 m (the arm length as the radius of the feeding
area, Eq 4.105). The other defaults: 75 pelagic days per year, currents and tides on, the
max-productivity year map (Fig 5.35a).
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, get_args

from .._typing import Drift, PathLike, Productivity, SwimLayer, Tides
from ..errors import InputError
from .graph import SWIM_LAYERS, TIDES_MODES, check_tides


def _preset_field(key: str) -> Any:
    """A field defaulting to the species preset's *key* (one source: the preset TOML).

    See :func:`featherstar.morphology.species.preset_defaults`.
    """
    def default() -> float:
        from ..morphology.species import preset_default

        return preset_default(key)

    return dataclasses.field(default_factory=default)


if TYPE_CHECKING:
    from ..morphology import Species

__all__ = [
    "DAYS_PER_YEAR",
    "NAMED_ORIGINS",
    "DRIFT_ENGINES",
    "EACH_YEAR",
    "PRODUCTIVITY_MODES",
    "SWIM_LAYERS",
    "TIDES_MODES",
    "Scenario",
    "parse_origin",
]

#: Length of a simulated year, d (Julian year; arrival times are reported in these years).
DAYS_PER_YEAR = 365.25

#: Source localities of Tab 5.10 / SPEC §9 as (latitude, longitude) in degrees north / east.
NAMED_ORIGINS: Mapping[str, tuple[float, float]] = {
    "AP": (-62.676, -54.646),   # Antarctic Peninsula
    "AS": (-74.013, -106.621),  # Amundsen Sea
    "KP": (-60.513, 81.952),    # Kerguelen Plateau
    "RS": (-67.259, -179.682),  # Ross Sea
    "WS": (-74.621, -26.819),   # Weddell Sea
}

#: Productivity modes: the per-cell max / mean / min of the annual maps, the annual maps
#: cycled in order (realistic times; no ×16 scaling needed), or the whole annual map of the
#: leanest / richest year (lowest / highest habitable share south of 60°S).
PRODUCTIVITY_MODES = get_args(Productivity)
#: ``env_year`` placeholder of a years sweep: one run per year of the environment, resolved
#: when the environment is known (:func:`~featherstar.dispersal.scenario_files.expand_env_years`).
EACH_YEAR = "each"
#: Larval drift engines: the thesis's grid rule (drift graph) or particle-tracking footprints.
DRIFT_ENGINES = get_args(Drift)
#: Largest accepted origin snap radius, km (a quarter of the way across the default grid).
MAX_SNAP_RADIUS_KM = 1000.0


def parse_origin(value: object) -> str | tuple[float, float]:
    """Normalise one origin: a name of :data:`NAMED_ORIGINS` or a (lat, lon) pair.

    Parameters
    ----------
    value : str or tuple of float
        ``"AS"`` (case-insensitive), ``"-74.0,-106.6"`` (latitude, longitude in degrees) or
        a ``(lat, lon)`` pair in degrees north / east.

    Returns
    -------
    str or tuple of float
        The upper-case name or ``(lat, lon)`` in degrees.

    Raises
    ------
    InputError
        For an unknown name, a malformed pair or a latitude outside [-90, 90].
    """
    names = ", ".join(NAMED_ORIGINS)
    if isinstance(value, str):
        text = value.strip()
        if text.upper() in NAMED_ORIGINS:
            return text.upper()
        parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
        if len(parts) != 2:
            raise InputError(f"unknown origin {value!r}", variable="origin",
                             fix=f"use one of {names} or LAT,LON in degrees, e.g. -74.0,-106.6")
        value = parts
    try:
        # any user value: a non-pair or a non-number raises TypeError/ValueError, caught below
        lat, lon = (float(v) for v in value)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise InputError(f"unknown origin {value!r}", variable="origin",
                         fix=f"use one of {names} or LAT,LON in degrees") from None
    if not (math.isfinite(lat) and math.isfinite(lon)) or abs(lat) > 90.0:
        raise InputError(f"origin ({lat}, {lon}) is not a valid latitude, longitude",
                         variable="origin", fix="give LAT in [-90, 90] and LON in degrees")
    return (lat, ((lon + 180.0) % 360.0) - 180.0)


#: Why the upper limits are what they are (shown in the message).
_LIMITS = {
    "pelagic_days": "larvae drift at most one year (365.25 d) per spawning",
    "swim_speed": "give the adult swimming speed in m s-1 (0.029 for P. kerguelensis)",
}


def _number(name: str, value: object, *, minimum: float | None = None, strict: bool = False,
            maximum: float | None = None, integer: bool = False) -> int | float:
    if isinstance(value, bool):
        raise InputError(f"expected a number, got {value!r}", variable=name,
                         fix="give a number, not true/false")
    try:
        # any user value: a non-number raises TypeError/ValueError, caught below
        v = int(value) if integer else float(value)  # type: ignore[call-overload,arg-type]
        if integer and float(value) != v:  # type: ignore[arg-type]
            raise ValueError
    except (TypeError, ValueError):
        kind = "an integer" if integer else "a number"
        raise InputError(f"expected {kind}, got {value!r}", variable=name,
                         fix=f"give {kind}, without quotes") from None
    if not math.isfinite(v):
        raise InputError(f"must be finite, got {value!r}", variable=name,
                         fix="give a finite number")
    if minimum is not None and (v <= minimum if strict else v < minimum):
        rel = ">" if strict else "≥"
        raise InputError(f"must be {rel} {minimum}, got {value!r}", variable=name,
                         fix=f"give a value {rel} {minimum}")
    if maximum is not None and v > maximum:
        raise InputError(f"must be ≤ {maximum:g}, got {value!r}", variable=name,
                         fix=_LIMITS.get(name, f"give a value ≤ {maximum:g}"))
    return v


def _spawning_date(value: object) -> tuple[int, int]:
    if isinstance(value, str):
        parts = value.strip().replace("/", "-").split("-")
        value = parts[-2:] if len(parts) >= 2 else parts
    try:
        # any user value: a non-pair or a non-integer raises TypeError/ValueError, caught below
        month, day = (int(v) for v in value)  # type: ignore[attr-defined]
        _dt.date(2001, month, day)  # a non-leap year: 29 February is refused
    except (TypeError, ValueError):
        raise InputError(f"invalid spawning date {value!r}", variable="spawning_date",
                         fix="give (month, day) or 'MM-DD', e.g. '12-01' for 1 December") from None
    return month, day


def _env_year(value: object, productivity: str) -> int | str | None:
    """Validate ``env_year``: None, a year (integer) or :data:`EACH_YEAR`."""
    if value is None:
        return None
    if isinstance(value, str) and value.strip().lower() == EACH_YEAR:
        year: int | str = EACH_YEAR
    elif isinstance(value, str) and value.strip().lstrip("-").isdigit():
        year = int(value.strip())
    else:
        year = int(_number("env_year", value, integer=True))
    if productivity != "max":
        raise InputError(f"env_year = {year!r} picks one year's map, which conflicts with "
                         f"productivity {productivity!r}", variable="env_year",
                         fix="leave productivity at max (the default) with env_year, or "
                             "remove env_year")
    return year


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One dispersal run (SPEC §9; defaults: *P. kerguelensis*, Tab 5.9).

    Parameters
    ----------
    origins : tuple
        One or more origins, each a name of :data:`NAMED_ORIGINS` (AP, AS, KP, RS, WS) or a
        ``(lat, lon)`` pair in degrees; a single origin may be passed bare. Each is snapped to
        the nearest habitable cell at run time (with a warning when it moves).
    name : str, optional
        Label stored in the outputs.
    swim : bool, optional
        Adults swim (False: drift only, e.g. stalked crinoids, sponges, corals).
    swim_speed : float, optional
        Swimming speed through the water U_s, m s-1 (0.029, the MRV speed of Tab 5.7/5.9).
    swim_cost : float, optional
        Energy of swimming E_swim, cal h-1 (12.3).
    feeding_radius : float, optional
        Feeding radius l, m: radius of the circular feeding area π·l² (0.142 m → 0.0633 m²);
        Eq 4.105 takes the arm length for it. ``arm_length``, its old name, is accepted by
        :meth:`from_dict` (scenario files).
    metabolic_cost, reproductive_cost : float, optional
        Costs of living, cal d-1 (2.7 and 0.8, Tab 5.8; SPEC §7).
    pelagic_days : float, optional
        Larval drift duration per year, d (75; 0 disables drift).
    spawning_date : tuple of int or str, optional
        (month, day) of the yearly larval release, default (12, 1) = 1 December.
    tides : {"zigzag", "slack", "off"}, optional
        Tides only widen what is reachable (SPEC §9): ``"zigzag"`` adds the tidal excursion
        A/c to the lateral tolerance of every swim and drift edge; ``"slack"`` also lets
        swimmers use the along-edge tide; ``"off"``. ``"on"``/``true`` mean ``"zigzag"``.
    currents : bool, optional
        Use the mean currents (False: still water; then there is no passive drift).
    productivity : {"max", "mean", "min", "cycle", "leanest", "richest"}, optional
        Seabed-energy map: per-cell max / mean / min year (Fig 5.35 a-c), the annual maps
        cycled in order from the first year, or the whole annual map of the leanest /
        richest year, the one whose habitable share south of 60°S (for this species) is
        lowest / highest (the last three need ``seabed_energy_annual``).
    env_year : int or "each", optional
        One year of the environment: its whole annual map (``seabed_energy_annual``) instead
        of the *productivity* map, which must then be left at ``"max"``. ``"each"`` is the
        years-sweep placeholder: one run per year, resolved by
        :func:`~featherstar.dispersal.run_ensemble` once the environment is known (it cannot
        be simulated as such). Not :attr:`years`, the simulated years.
    years : int, optional
        Simulated years (≥ 1); the run stops earlier once nothing more can change.
    maturity_delay : float, optional
        Days before a cell settled by larvae swims or spawns (0). Swimming adults and the
        origin are mature on arrival.
    time_scale : float, optional
        Factor of the "scaled" times reported next to the raw ones (16: the thesis's
        one-in-sixteen rich year, Sec 5.8).
    snap_radius : float, optional
        Largest distance an origin is moved to the nearest habitable cell, km (50; 0 to
        1000). Beyond it the origin's own cell is seeded as a source population (SPEC §9).
    drift : {"lagrangian", "grid"}, optional
        Larval drift engine: ``"lagrangian"`` (default; footprints of particles tracked with
        RK4, :mod:`featherstar.dispersal.lagrangian.connectivity`; tides ``"zigzag"``/
        ``"slack"`` widen them by the tidal excursion A/c of Eq 4.101, ``"off"`` not) or
        ``"grid"`` (the thesis's edge rule on the drift graph: the reproduction mode, pinned
        in the thesis scenario file). See docs/decisions.md.
    swim_layer : {"surface", "bottom"}, optional
        Layer whose mean current the swimming adults meet: ``"surface"`` (default, the
        thesis's choice: ``current_x/y``) or ``"bottom"`` (``bottom_current_x/y`` of ENV.nc,
        e.g. the deepest valid level of GLORYS12; a run on an ENV.nc without them is an
        :class:`InputError`). Larvae always drift in the surface layer.

    Raises
    ------
    InputError
        For any invalid value (unknown origin, negative pelagic days, unknown mode, ...).
    """

    origins: tuple = ("AS",)
    name: str = ""
    swim: bool = True
    swim_speed: float = _preset_field("swim_speed")
    swim_cost: float = _preset_field("swim_cost")
    feeding_radius: float = _preset_field("feeding_radius")
    metabolic_cost: float = _preset_field("metabolic_cost")
    reproductive_cost: float = _preset_field("reproductive_cost")
    pelagic_days: float = 75.0
    spawning_date: tuple = (12, 1)
    tides: Tides = "zigzag"
    currents: bool = True
    productivity: Productivity = "max"
    env_year: int | str | None = None
    years: int = 1000
    maturity_delay: float = 0.0
    time_scale: float = 16.0
    snap_radius: float = 50.0
    drift: Drift = "lagrangian"
    swim_layer: SwimLayer = "surface"

    def __post_init__(self) -> None:
        def put(field: str, value: object) -> None:
            object.__setattr__(self, field, value)

        origins = self.origins
        if isinstance(origins, str) or (
            isinstance(origins, tuple | list) and len(origins) == 2
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in origins)
        ):
            origins = (origins,)
        try:
            origins = tuple(origins)
        except TypeError:
            raise InputError(f"origins must be a list, got {self.origins!r}",
                             variable="origins") from None
        if not origins:
            raise InputError("no origin given", variable="origins",
                             fix="give at least one origin, e.g. 'AS' or '-74.0,-106.6'")
        put("origins", tuple(parse_origin(o) for o in origins))
        put("name", str(self.name))
        for flag in ("swim", "currents"):
            if not isinstance(getattr(self, flag), bool):
                raise InputError(f"must be true or false, got {getattr(self, flag)!r}",
                                 variable=flag)
        put("swim_speed", _number("swim_speed", self.swim_speed, minimum=0.0, maximum=2.0))
        put("swim_cost", _number("swim_cost", self.swim_cost, minimum=0.0, strict=True))
        put("feeding_radius", _number("feeding_radius", self.feeding_radius, minimum=0.0,
                                      strict=True))
        put("metabolic_cost", _number("metabolic_cost", self.metabolic_cost, minimum=0.0))
        put("reproductive_cost", _number("reproductive_cost", self.reproductive_cost,
                                         minimum=0.0))
        if isinstance(self.pelagic_days, int | float) and not isinstance(
                self.pelagic_days, bool) and self.pelagic_days < 0:
            raise InputError(f"must be ≥ 0, got {self.pelagic_days!r}", variable="pelagic_days",
                             fix="give the larval drift duration in days, e.g. 75 (0: no drift)")
        put("pelagic_days", _number("pelagic_days", self.pelagic_days, minimum=0.0,
                                    maximum=DAYS_PER_YEAR))
        put("spawning_date", _spawning_date(self.spawning_date))
        tides = self.tides
        if tides is True or str(tides).lower() in ("on", "true"):
            tides = "zigzag"
        elif tides is False:
            tides = "off"
        put("tides", check_tides(tides))
        mode = str(self.productivity).lower()
        if mode not in PRODUCTIVITY_MODES:
            raise InputError(f"unknown productivity mode {self.productivity!r}",
                             variable="productivity",
                             fix=f"use one of {', '.join(PRODUCTIVITY_MODES)}")
        put("productivity", mode)
        put("env_year", _env_year(self.env_year, mode))
        put("years", int(_number("years", self.years, minimum=1, integer=True)))
        put("maturity_delay", _number("maturity_delay", self.maturity_delay, minimum=0.0))
        put("time_scale", _number("time_scale", self.time_scale, minimum=0.0, strict=True))
        radius = _number("snap_radius", self.snap_radius, minimum=0.0)
        if radius > MAX_SNAP_RADIUS_KM:
            raise InputError(f"snap radius {radius:g} km is absurd", variable="snap_radius",
                             fix=f"give at most {MAX_SNAP_RADIUS_KM:g} km (default 50)")
        put("snap_radius", radius)
        drift = str(self.drift).lower()
        if drift not in DRIFT_ENGINES:
            raise InputError(f"unknown drift engine {self.drift!r}", variable="drift",
                             fix=f"use one of {', '.join(DRIFT_ENGINES)}")
        put("drift", drift)
        layer = str(self.swim_layer).strip().lower()
        if layer not in SWIM_LAYERS:
            raise InputError(f"unknown swim layer {self.swim_layer!r}", variable="swim_layer",
                             fix=f"use one of {', '.join(SWIM_LAYERS)} (surface: the thesis)")
        put("swim_layer", layer)

    # ---- the machine (checked where a run starts, not here: a Scenario is parameters) ----
    def memory_estimate(self) -> float:
        """Memory of the run's event list, bytes (~400 per simulated year)."""
        return self.years * 400.0

    def check_memory(self) -> None:
        """Refuse a run whose event list would not fit in memory (called by the runners).

        Raises
        ------
        InputError
            When :meth:`memory_estimate` exceeds 80 % of the available memory.
        """
        from ..validation import check_memory

        check_memory(self.memory_estimate(), f"{self.years} simulated years (the event list)",
                     variable="years", fix="simulate fewer years (runs stop early once "
                     "nothing changes)")

    # ---- derived quantities -------------------------------------------------------------
    @property
    def cost_of_living(self) -> float:
        """Metabolic + reproductive cost E_living, cal d-1 (3.5 for the preset)."""
        return self.metabolic_cost + self.reproductive_cost

    @property
    def feeding_area(self) -> float:
        """Feeding area π·l², m² (Eq 4.105; 0.0633 m² for l = 0.142 m)."""
        return math.pi * self.feeding_radius**2

    @property
    def swims(self) -> bool:
        """True when adults swim (``swim`` and a positive swimming speed)."""
        return self.swim and self.swim_speed > 0.0

    @property
    def spawning_offset(self) -> float:
        """Days from 1 January (t = 0 of every simulated year) to the spawning date."""
        month, day = self.spawning_date
        return float(_dt.date(2001, month, day).timetuple().tm_yday - 1)

    def replace(self, **changes: Any) -> Scenario:
        """A copy with *changes* applied (and validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain, JSON-serialisable parameters (origins as names or [lat, lon])."""
        out = dataclasses.asdict(self)
        out["origins"] = [o if isinstance(o, str) else list(o) for o in self.origins]
        out["spawning_date"] = "{:02d}-{:02d}".format(*self.spawning_date)
        return out

    @classmethod
    def from_species(cls, species: Species | PathLike | None = None,
                     **changes: Any) -> Scenario:
        """A scenario with the swimming performance and costs of a species (Fig 2.3's link).

        Parameters
        ----------
        species : Species, str or path, optional
            A :class:`featherstar.morphology.Species`, a preset name or a species TOML file
            (default: the P. kerguelensis preset). Its ``[performance]`` table gives
            ``swim_speed`` (m s-1) and ``swim_cost`` (cal h-1) at the MRV (e.g. written by
            ``featherstar mrv --write-performance``), ``[energetics]`` the metabolic and
            reproductive costs (cal d-1) and the feeding radius (m).
        **changes
            Any other Scenario field (origins, pelagic_days, ...).

        Returns
        -------
        Scenario
        """
        from ..morphology import Species, load_species

        sp = species if isinstance(species, Species) else load_species(
            species if species is None or isinstance(species, str) else Path(species))
        params: dict[str, Any] = dict(
            swim_speed=sp.swim_speed, swim_cost=sp.swim_cost, feeding_radius=sp.feeding_radius,
            metabolic_cost=sp.metabolic_cost, reproductive_cost=sp.reproductive_cost)
        params.update(changes)
        return cls(**params)

    @classmethod
    def from_dict(cls, data: Mapping) -> Scenario:
        """Build from a mapping (e.g. a TOML table); unknown keys raise :class:`InputError`.

        ``arm_length`` is read as ``feeding_radius`` (its old name).
        """
        data = dict(data)
        if "arm_length" in data:  # the old name of feeding_radius (older scenario files)
            if "feeding_radius" in data:
                raise InputError("both feeding_radius and its old name arm_length given",
                                 variable="arm_length", fix="keep feeding_radius only")
            data["feeding_radius"] = data.pop("arm_length")
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - fields)
        if unknown:
            raise InputError(f"unknown scenario key(s) {', '.join(unknown)}",
                             variable=unknown[0], fix=f"use only {', '.join(sorted(fields))}")
        if "origins" in data and isinstance(data["origins"], list):
            data["origins"] = tuple(tuple(o) if isinstance(o, list) else o
                                    for o in data["origins"])
        return cls(**data)
