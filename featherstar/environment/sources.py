"""Which source each field of an environment build takes.

Six fields — ``bathymetry``, ``chlorophyll``, ``clouds``, ``ice``, ``currents``, ``tides`` —
each from the offline default (``"default"``: the observations packaged with FeatherStar for
the chlorophyll and the sea ice, :mod:`.observed`; ferret-datasets and the parametric
climatologies for the rest, :mod:`.default_fields`), from the parametric climatology of the
project (``"parametric"``, chlorophyll and ice only: :data:`PARAMETRIC_FIELDS`, for
sensitivity runs) or from the thesis's dataset in a data directory (``"real"``, or the
dataset's own name: :data:`REAL_NAMES`; :mod:`.real_fields`). A user who has downloaded only
IBCSO and MODIS builds ``EnvironmentSources(bathymetry="ibcso", chlorophyll="modis")``; every
field keeps its provenance and the ENV.nc records the choice (global ``field_sources``).

A TOML file says the same (:func:`.config.load_sources`, part of a build configuration)::

    data_dir = "~/featherstar-data"          # optional: the thesis datasets
    ferret_dir = "/usr/share/ferret-vis/data" # optional: the ferret-datasets folder

    [sources]                                 # every key optional (default "default")
    bathymetry = "ibcso"                      # default | real | ibcso | gebco
    chlorophyll = "modis"                     # default | parametric | real | modis
    clouds = "default"                        # default | real | ncep (modis: same)
    ice = "default"                           # default | parametric | real | giomas
    currents = "default"                      # default | real | oscar
    tides = "default"                         # default | real | cats2008
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .._typing import PathLike
from ..errors import InputError

__all__ = ["FIELDS", "PARAMETRIC_FIELDS", "REAL_NAMES", "EnvironmentSources", "source_choices"]

#: The fields of a build whose source is chosen, in the order of the chain.
FIELDS = ("bathymetry", "chlorophyll", "clouds", "ice", "currents", "tides")
#: Names of the real dataset(s) each field accepts besides "real".
REAL_NAMES = {
    "bathymetry": ("ibcso", "gebco"),
    "chlorophyll": ("modis",),
    # the real clouds are NCEP/NCAR R1 total cloud cover (or an old NEO MODIS archive):
    # "modis" is kept as an alias for files and scripts that name it
    "clouds": ("ncep", "modis"),
    "ice": ("giomas",),
    "currents": ("oscar",),
    "tides": ("cats2008",),
}
#: The fields whose offline default is observed and which also have a parametric climatology.
PARAMETRIC_FIELDS = ("chlorophyll", "ice")
#: The whole-build presets of ``--source``.
PRESETS = {"demo": "default", "real": "real", "mixed": "default"}


def source_choices(field: str) -> tuple[str, ...]:
    """The sources *field* accepts: default, parametric (where it has one), real, names."""
    extra = ("parametric",) if field in PARAMETRIC_FIELDS else ()
    return ("default", *extra, "real", *REAL_NAMES[field])


def _choice(field: str, value: object, source: PathLike | None = None) -> str:
    text = str(value).strip().lower()
    allowed = source_choices(field)
    if text not in allowed:
        raise InputError(f"unknown source {value!r} for {field}", source=source,
                         variable=field, fix=f"use one of {', '.join(allowed)}")
    return text


@dataclass(frozen=True)
class EnvironmentSources:
    """Source of each field of a build, and where the inputs are.

    Attributes
    ----------
    bathymetry, chlorophyll, clouds, ice, currents, tides : str
        ``"default"`` (offline: the packaged observations, ferret-datasets), ``"parametric"``
        (chlorophyll and ice: the project's parametric climatologies), ``"real"`` (the
        thesis dataset, :mod:`.real_fields`) or a dataset name of :data:`REAL_NAMES`
        (``"ibcso"`` / ``"gebco"`` restrict the bathymetry to that product).
    data_dir : str or Path, optional
        Data directory of the real datasets (default
        :func:`featherstar.environment.catalog.default_data_dir`).
    ferret_dir : str or Path, optional
        Folder of ferret-datasets (default :data:`.readers.ferret.FERRET_DATA`).
    """

    bathymetry: str = "default"
    chlorophyll: str = "default"
    clouds: str = "default"
    ice: str = "default"
    currents: str = "default"
    tides: str = "default"
    data_dir: str | Path | None = None
    ferret_dir: str | Path | None = None

    def __post_init__(self) -> None:
        for f in FIELDS:
            object.__setattr__(self, f, _choice(f, getattr(self, f)))
        for key in ("data_dir", "ferret_dir"):  # one type, so a config's round trip is equal
            value = getattr(self, key)
            if value is not None:
                object.__setattr__(self, key, Path(value).expanduser())

    @classmethod
    def preset(cls, source: str = "demo", **changes: str | Path | None) -> EnvironmentSources:
        """Every field from ``"demo"`` (offline default) or ``"real"``, then *changes*.

        ``"mixed"`` is the default preset with the per-field choices of *changes*; changes
        that are None are ignored.
        """
        kind = str(source).strip().lower()
        if kind not in PRESETS:
            raise InputError(f"unknown source {source!r}", source="--source",
                             fix="use --source demo, real or mixed")
        base = cls(**dict.fromkeys(FIELDS, PRESETS[kind]))
        # the fields differ in type (choice str, directory); __post_init__ checks each one
        kept: dict[str, Any] = {k: v for k, v in changes.items() if v is not None}
        return replace(base, **kept)

    def is_real(self, field: str) -> bool:
        """True when *field* comes from a real dataset (in the data directory)."""
        return getattr(self, field) not in ("default", "parametric")

    def is_parametric(self, field: str) -> bool:
        """True when *field* comes from the project's parametric climatology."""
        return getattr(self, field) == "parametric"

    @property
    def real_fields(self) -> tuple[str, ...]:
        """The fields taken from a real dataset, in the order of :data:`FIELDS`."""
        return tuple(f for f in FIELDS if self.is_real(f))

    @property
    def default_fields(self) -> tuple[str, ...]:
        """The fields built offline (default or parametric), in the order of :data:`FIELDS`."""
        return tuple(f for f in FIELDS if not self.is_real(f))

    @property
    def parametric_fields(self) -> tuple[str, ...]:
        """The fields taken from the parametric climatologies."""
        return tuple(f for f in FIELDS if self.is_parametric(f))

    @property
    def kind(self) -> str:
        """``"demo"`` (all default), ``"real"`` (all real) or ``"mixed"``."""
        n = len(self.real_fields)
        return "demo" if n == 0 else "real" if n == len(FIELDS) else "mixed"

    def describe(self) -> str:
        """``"bathymetry=ibcso chlorophyll=default …"`` (the ``field_sources`` attribute)."""
        return " ".join(f"{f}={getattr(self, f)}" for f in FIELDS)
