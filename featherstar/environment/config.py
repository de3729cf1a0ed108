"""One configuration object per environment build: :class:`BuildConfig`.

A build is fully described by a :class:`BuildConfig`: the grid (``resolution``,
``half_width``), the ``years``, the source of each field and the data folders
(:class:`~.sources.EnvironmentSources`), the optional bottom layer, the physics of the
default fields (:class:`~.defaults.FieldPhysics`), the habitability of the species
(``feeding_radius``, ``cost_of_living``; None: the species preset) and the execution
(``workers``, ``chunk_x``). It is validated when it is made (one-line
:class:`~featherstar.errors.InputError` naming the parameter), estimates its memory
(:meth:`BuildConfig.memory_estimate`) and goes to and from a plain dict
(:meth:`~BuildConfig.to_dict`, :meth:`~BuildConfig.from_dict`: JSON and TOML alike).

The TOML file (:meth:`BuildConfig.from_toml`) has the layout of :meth:`~BuildConfig.to_dict`;
every key is optional, and the ``data_dir`` / ``ferret_dir`` / ``[sources]`` of the older
sources files (:func:`load_sources`) are a subset of it::

    resolution = 25000.0                     # m
    half_width = 3333076.28                  # m
    years = "2003-2018"                      # or 2010, or [2003, 2018]
    data_dir = "~/featherstar-data"          # the thesis datasets
    ferret_dir = "/usr/share/ferret-vis/data"
    bottom_currents = "glorys"               # optional: the swimmers' layer

    [sources]                                # default | parametric | real | a dataset name
    bathymetry = "ibcso"

    [physics]                                # FieldPhysics (nested climatologies as tables)
    shelf_currents = "pop"
    [physics.slope_current]
    slope_speed = 0.08

    [habitability]                           # default: the species preset
    feeding_radius = 0.142                   # m (old name arm_length, accepted)
    cost_of_living = 3.5                     # cal d-1

    [execution]
    workers = 2
    chunk_x = 401

The precedence of :meth:`BuildConfig.resolve` is preset (``source``) < file < explicit
arguments.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._typing import PathLike
from ..errors import InputError
from .defaults import FieldPhysics, parse_years
from .grid import DEFAULT_HALF_WIDTH, DEFAULT_RESOLUTION
from .sources import FIELDS, EnvironmentSources

__all__ = ["BuildConfig", "load_sources"]

#: Keys of the ``[habitability]`` and ``[execution]`` tables (fields of :class:`BuildConfig`).
HABITABILITY = ("feeding_radius", "cost_of_living")
EXECUTION = ("workers", "chunk_x")
#: Top-level keys of the layout that are fields of :class:`BuildConfig` itself.
_TOP = ("resolution", "half_width", "years", "bottom_currents")
#: Top-level keys of the layout that belong to the sources.
_FOLDERS = ("data_dir", "ferret_dir")
#: Bytes per grid cell of a build over *n* years: ~60 float64 maps plus the per-year and
#: per-month working stacks of the builders.
_MAPS, _PER_YEAR, _MONTHS = 60, 2, 24


@functools.cache
def _schema() -> dict:
    """The schema of the dict / TOML layout (:func:`featherstar.validation.check_table`)."""
    from ..validation import Number, Text, schema_from_example

    positive = Number(low=0.0, low_open=True, unit="m")
    physics: dict[str, Any] = {}
    for f in dataclasses.fields(FieldPhysics):
        default = getattr(FieldPhysics(), f.name)
        if dataclasses.is_dataclass(default) and not isinstance(default, type):
            physics[f.name] = schema_from_example(dataclasses.asdict(default))
        elif f.name == "pop_file":
            physics[f.name] = Text()
        else:
            physics.update(schema_from_example({f.name: default}))
    return {
        "resolution": positive, "half_width": positive, "years": None,
        "bottom_currents": Text(), "data_dir": Text(), "ferret_dir": Text(),
        "sources": {f: Text() for f in FIELDS},
        "physics": physics,
        "habitability": {"feeding_radius": Number(low=0.0, low_open=True, unit="m"),
                         "cost_of_living": Number(low=0.0, unit="cal d-1")},
        "execution": {"workers": Number(low=1, integer=True),
                      "chunk_x": Number(low=1, integer=True)},
    }


def _renamed(data: dict[str, Any], source: PathLike | None) -> dict[str, Any]:
    """*data* with ``[habitability] arm_length`` (the old name) read as ``feeding_radius``."""
    hab = data.get("habitability")
    if not isinstance(hab, dict) or "arm_length" not in hab:
        return data
    if "feeding_radius" in hab:
        raise InputError("both habitability.feeding_radius and its old name arm_length",
                         source=source, variable="habitability.arm_length",
                         fix="keep feeding_radius only")
    hab = {("feeding_radius" if k == "arm_length" else k): v for k, v in hab.items()}
    return {**data, "habitability": hab}


def _tuples(value: object) -> object:
    """Lists (JSON / TOML arrays) back to the tuples of the frozen dataclasses."""
    if isinstance(value, list | tuple):
        return tuple(_tuples(v) for v in value)
    return value


def _plain(value: object) -> Any:
    """*value* as JSON / TOML types: tuples → lists, paths → strings, None dropped."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items() if v is not None}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


@functools.cache
def _observed_ice_years() -> tuple[int, int]:
    from .observed import observed_ice_years

    return observed_ice_years()


@dataclass(frozen=True)
class BuildConfig:
    """Everything an environment build needs, validated (thesis Sec 4.7; SPEC §8).

    Attributes
    ----------
    resolution, half_width : float
        Grid cell size and centre-to-edge distance, m (801 × 801 cells of 8 322.29 m);
        0 < resolution ≤ half_width.
    years : (int, int)
        First and last year (also ``"2003-2018"`` or one year); with the default (observed)
        sea ice within the packaged NSIDC years.
    sources : EnvironmentSources
        The source of each field and the data / ferret-datasets folders (default: every
        field default, the demo).
    physics : FieldPhysics
        The physics of the default fields, the Suess cap and the coastal boundary.
    bottom_currents : {"glorys"}, optional
        Add the swimmers' bottom layer from that reanalysis in the data directory
        (:func:`.bottom_currents.add_bottom_currents`); None: no bottom layer.
    feeding_radius, cost_of_living : float, optional
        Habitability: feeding radius l (m; the arm length as the radius of the feeding area
        π·l², Eq 4.105) and cost of living (cal d-1); None takes them from
        the default species preset (P. kerguelensis: 0.142 m, 3.5 cal d-1 → 55.25 cal m-2
        d-1, :func:`featherstar.morphology.species.default_habitability`).
    workers : int, optional
        Threads (≥ 1; default: CPU count).
    chunk_x : int
        Columns per dask chunk of the monthly NPP chain (≥ 1).

    Raises
    ------
    InputError
        At construction, for the first value out of its range (one line naming it).
    """

    resolution: float = DEFAULT_RESOLUTION
    half_width: float = DEFAULT_HALF_WIDTH
    years: tuple[int, int] = (2003, 2018)
    sources: EnvironmentSources = field(default_factory=EnvironmentSources)
    physics: FieldPhysics = field(default_factory=FieldPhysics)
    bottom_currents: str | None = None
    feeding_radius: float | None = None
    cost_of_living: float | None = None
    workers: int | None = None
    chunk_x: int = 401

    def __post_init__(self) -> None:
        from ..validation import check_number

        def put(name: str, value: object) -> None:
            object.__setattr__(self, name, value)

        put("half_width", check_number(self.half_width, "half_width", low=0.0, low_open=True,
                                       unit="m", fix="give e.g. half_width = 3333076.28"))
        put("resolution", check_number(self.resolution, "resolution", low=0.0, low_open=True,
                                       high=self.half_width, unit="m",
                                       fix="give e.g. resolution = 8322.29 (the thesis grid)"))
        put("years", parse_years(self.years))
        for name, kind in (("sources", EnvironmentSources), ("physics", FieldPhysics)):
            if not isinstance(getattr(self, name), kind):
                raise InputError(f"must be a {kind.__name__}, got {getattr(self, name)!r}",
                                 variable=name)
        if self.bottom_currents is not None:
            from .bottom_currents import BOTTOM_SOURCES

            bottom = str(self.bottom_currents).strip().lower()
            if bottom not in BOTTOM_SOURCES:
                raise InputError(f"unknown bottom-current source {self.bottom_currents!r}",
                                 variable="bottom_currents",
                                 fix=f"use one of {', '.join(BOTTOM_SOURCES)}")
            put("bottom_currents", bottom)
        if self.feeding_radius is not None:
            put("feeding_radius", check_number(self.feeding_radius, "feeding_radius", low=0.0,
                                           low_open=True, unit="m"))
        if self.cost_of_living is not None:
            put("cost_of_living", check_number(self.cost_of_living, "cost_of_living",
                                               low=0.0, unit="cal d-1"))
        if self.workers is not None:
            put("workers", check_number(self.workers, "workers", low=1, integer=True))
        put("chunk_x", check_number(self.chunk_x, "chunk_x", low=1, integer=True))
        self._check_combination()

    def _check_combination(self) -> None:
        """What the sources allow: the observed ice's years, the shelf band of the currents."""
        if self.sources.ice == "default":
            first, last = _observed_ice_years()
            if self.years[0] < first or self.years[1] > last:
                raise InputError(f"years {self.years[0]}-{self.years[1]} outside the observed "
                                 f"sea-ice years {first}-{last}", variable="years",
                                 fix=f"build years within {first}-{last}, or take the ice "
                                     "from parametric or a real dataset")
        if self.physics.shelf_currents != "parametric" and self.sources.is_real("currents"):
            raise InputError(f"shelf_currents {self.physics.shelf_currents!r} applies to the "
                             "default currents only", variable="shelf_currents",
                             fix="the real currents are OSCAR everywhere: leave "
                                 "--shelf-currents / physics.shelf_currents unset")

    # ---- size -----------------------------------------------------------------------------
    @property
    def cells(self) -> int:
        """Grid cells per side (``round(2·half_width / resolution)``)."""
        return max(int(round(2.0 * self.half_width / self.resolution)), 1)

    def memory_estimate(self) -> float:
        """Peak memory of the build, bytes (~60 float64 maps plus the working stacks)."""
        years = self.years[1] - self.years[0] + 1
        return float(self.cells) ** 2 * 8.0 * (_MAPS + _PER_YEAR * years + _MONTHS)

    def check_memory(self) -> None:
        """Refuse a build that would not fit in memory (the estimate in the message).

        Raises
        ------
        InputError
            When :meth:`memory_estimate` exceeds 80 % of the available memory.
        """
        from ..validation import check_memory

        n, years = self.cells, self.years[1] - self.years[0] + 1
        check_memory(self.memory_estimate(), f"a {n} x {n} grid over {years} years",
                     variable="resolution",
                     fix="choose a coarser resolution (--resolution), e.g. 8322.29")

    # ---- dict, TOML and merge -------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The config as JSON / TOML types, in the layout of the module docstring.

        ``BuildConfig.from_dict(c.to_dict()) == c``; None values are left out (TOML has no
        null, and a missing key keeps the default).
        """
        src = self.sources
        return _plain({
            "resolution": self.resolution, "half_width": self.half_width,
            "years": list(self.years), "bottom_currents": self.bottom_currents,
            "data_dir": src.data_dir, "ferret_dir": src.ferret_dir,
            "sources": {f: getattr(src, f) for f in FIELDS},
            "physics": dataclasses.asdict(self.physics),
            "habitability": {k: getattr(self, k) for k in HABITABILITY},
            "execution": {k: getattr(self, k) for k in EXECUTION},
        })

    @classmethod
    def from_dict(cls, data: dict[str, Any], *, base: BuildConfig | None = None,
                  source: PathLike | None = None) -> BuildConfig:
        """The config of *data* (layout of :meth:`to_dict`) over *base* (default: defaults).

        Parameters
        ----------
        data : dict
            Every key optional; what it leaves out keeps the value of *base*.
        base : BuildConfig, optional
            The config the keys of *data* replace values of.
        source : str or Path, optional
            Where *data* came from (a file), for the messages.

        Raises
        ------
        InputError
            Unknown keys (with the closest known one), wrong types, values out of range.
        """
        from ..validation import check_table

        data = _renamed(data, source)
        check_table(data, _schema(), source=source)
        base = base or cls()
        top: dict[str, Any] = {k: data[k] for k in _TOP if k in data}
        for table in ("habitability", "execution"):
            top.update(data.get(table, {}))
        srcs: dict[str, Any] = dict(data.get("sources", {}))
        srcs.update({k: Path(data[k]).expanduser() for k in _FOLDERS if k in data})
        physics = base.physics
        changes: dict[str, Any] = {}
        for key, value in data.get("physics", {}).items():
            part = getattr(physics, key)
            if dataclasses.is_dataclass(part) and not isinstance(part, type):
                value = dataclasses.replace(part, **{k: _tuples(v) for k, v in value.items()})
            changes[key] = value
        try:
            return dataclasses.replace(
                base, **top, sources=dataclasses.replace(base.sources, **srcs),
                physics=dataclasses.replace(physics, **changes))
        except InputError as exc:
            if source is None or exc.source is not None:
                raise
            raise InputError(str(exc), source=source) from None

    @classmethod
    def from_toml(cls, path: PathLike, *, base: BuildConfig | None = None) -> BuildConfig:
        """The config of a TOML file (layout of the module docstring) over *base*.

        Raises
        ------
        InputError
            Naming the file and key: syntax errors, unknown keys (with the closest known
            one), wrong types, values out of range.
        """
        from ..validation import read_toml

        path = Path(path)
        return cls.from_dict(read_toml(path, what="build configuration"), base=base,
                             source=path)

    @classmethod
    def resolve(cls, source: str = "demo", config: PathLike | None = None,
                **overrides: object) -> BuildConfig:
        """The config of a build: preset < file < explicit arguments.

        Parameters
        ----------
        source : {"demo", "real", "mixed"}
            The preset of every field's source (:meth:`.EnvironmentSources.preset`).
        config : str or Path, optional
            A TOML file (:meth:`from_toml`) over the preset.
        **overrides
            Any key of the layout, flat: a top-level key (``resolution``, ``years``,
            ``data_dir`` …), a field's source (``ice="giomas"``), a key of ``[habitability]``,
            ``[execution]`` or ``[physics]`` (``shelf_currents="pop"``); None leaves the
            value of the file or preset. With every field default and no bottom layer,
            ``data_dir`` given without ``ferret_dir`` is the ferret-datasets folder.

        Raises
        ------
        InputError
            An unknown override (with the closest name), or a bad value from any source.
        """
        given = {k: v for k, v in overrides.items() if v is not None}
        cfg = cls(sources=EnvironmentSources.preset(source))
        if config is not None:
            cfg = cls.from_toml(config, base=cfg)
        nested: dict[str, Any] = {}
        physics = {f.name for f in dataclasses.fields(FieldPhysics)}
        for key, value in given.items():
            value = str(value) if isinstance(value, Path) else value
            if key in (*_TOP, *_FOLDERS):
                nested[key] = list(value) if isinstance(value, tuple) else value
            elif key in FIELDS:
                nested.setdefault("sources", {})[key] = value
            elif key in HABITABILITY:
                nested.setdefault("habitability", {})[key] = value
            elif key in EXECUTION:
                nested.setdefault("execution", {})[key] = value
            elif key in physics:
                nested.setdefault("physics", {})[key] = value
            else:
                known = [*_TOP, *_FOLDERS, *FIELDS, *HABITABILITY, *EXECUTION, *physics]
                close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
                raise InputError(f"unknown build setting {key!r}", variable=key,
                                 fix=f"did you mean {close[0]!r}?" if close else
                                 f"known: {', '.join(known)}")
        if "data_dir" in nested and "ferret_dir" not in nested:
            every_default = not dataclasses.replace(
                cfg.sources, **nested.get("sources", {})).real_fields
            if every_default and nested.get("bottom_currents", cfg.bottom_currents) is None:
                nested["ferret_dir"] = nested.pop("data_dir")
        return cls.from_dict(nested, base=cfg)


def load_sources(path: PathLike, base: EnvironmentSources | None = None) -> EnvironmentSources:
    """:class:`EnvironmentSources` from a TOML file (layout in :mod:`.sources`).

    The file is read as a whole build configuration
    (:meth:`BuildConfig.from_toml`: that layout is a subset of it), and its
    sources returned.

    Parameters
    ----------
    path : str or Path
        The TOML file.
    base : EnvironmentSources, optional
        What the keys the file leaves out keep (default: every field default).

    Raises
    ------
    InputError
        Naming the file and key: unknown keys (with the closest known one), values that are
        not strings, unknown sources.
    """
    start = BuildConfig(sources=base or EnvironmentSources(), years=(2003, 2003))
    return BuildConfig.from_toml(path, base=start).sources
