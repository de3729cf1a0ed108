"""Scenario files: TOML scenario sets and parameter sweeps, validated at load (SPEC §9).

:func:`load_scenarios` reads ``[defaults]``, ``[[scenario]]`` entries and ``[[sweep]]`` tables
(Cartesian products of ``[sweep.vary]`` lists, ``swim_speed_scale`` factors, ``origin_grid``
lat × lon); the layout is documented in the shipped ``featherstar/data/thesis_scenarios.toml``,
the 15 runs of Tab 5.9-5.10 (:func:`thesis_scenarios_path`). Every bad key or value raises
:class:`~featherstar.errors.InputError` naming the file, the table and the fix.
"""

from __future__ import annotations

import dataclasses
import itertools
import re
from collections.abc import Iterable, Mapping
from importlib import resources
from pathlib import Path

from .._typing import PathLike
from ..errors import InputError
from .scenario import EACH_YEAR, Scenario

__all__ = ["THESIS_SCENARIOS", "expand_env_years", "expand_sweep", "load_scenarios",
           "run_file_name", "thesis_scenarios_path"]



#: Package resource of the 15 thesis scenarios (Tab 5.9-5.10).
THESIS_SCENARIOS = "data/thesis_scenarios.toml"


_TOP_KEYS = {"defaults", "scenario", "sweep", "title", "description"}


_SWEEP_KEYS = {"name", "base", "vary"}


_SWEEP_AXES = {"swim_speed_scale", "origin_grid"}


_FIELDS = {f.name for f in dataclasses.fields(Scenario)}


def thesis_scenarios_path() -> Path:
    """Path of the shipped TOML of the thesis's 15 scenarios (Tab 5.9-5.10)."""
    return Path(str(resources.files("featherstar").joinpath(THESIS_SCENARIOS)))


def _build(params: Mapping, source: PathLike | None, where: str) -> Scenario:
    """A validated Scenario; errors name the file and the key (``where.key``)."""
    try:
        return Scenario.from_dict(params)
    except InputError as exc:
        field = "origins" if exc.variable == "origin" else exc.variable  # the TOML key
        key = f"{where}.{field}" if exc.variable else where
        message = str(exc)
        if exc.variable and message.startswith(f"{exc.variable}: "):
            message = message[len(exc.variable) + 2:]
        if exc.fix and message.endswith(f" ({exc.fix})"):
            message = message[:-len(exc.fix) - 3]
        raise InputError(message, source=source, variable=key, fix=exc.fix) from None


def _check_keys(table: Mapping, allowed: set, source: PathLike | None, where: str) -> None:
    if not isinstance(table, Mapping):
        raise InputError(f"must be a table, got {table!r}", source=source,
                         variable=where or "file", fix=f"write [{where or 'defaults'}] "
                         "(or [[...]] entries) with key = value lines")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(f"unknown key {unknown[0]!r}", source=source,
                         variable=f"{where}.{unknown[0]}" if where else unknown[0],
                         fix=f"use only {', '.join(sorted(allowed))}")


def _label(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list | tuple):
        return ",".join(_label(v) for v in value)
    return str(value)


def expand_sweep(sweep: Mapping, defaults: Mapping | None = None, *,
                 source: PathLike | None = None, where: str = "sweep") -> list[Scenario]:
    """Scenarios of one ``[[sweep]]`` table: the Cartesian product of its ``vary`` lists.

    Parameters
    ----------
    sweep : mapping
        ``name`` (prefix of the scenario names), ``base`` (fixed Scenario keys) and ``vary``
        {axis: list}: any Scenario key, ``swim_speed_scale`` (factors of the swimming speed,
        e.g. [0.7, 1.0, 1.3] for ±30 %), ``origins`` (one origin per run), ``origin_grid``
        {``lat``: [...], ``lon``: [...]} (degrees; one run per grid point), or ``env_year``:
        a list of years, or ``"each"`` (one run per year of the environment, expanded by
        :func:`expand_env_years` once the environment is known).
    defaults : mapping, optional
        The file's ``[defaults]``.
    source : str or path, optional
        File name for error messages.
    where : str, optional
        Position of the table for error messages (``sweep[0]``).

    Returns
    -------
    list of Scenario
        Named ``<name>-<axis>=<value>-...`` in product order (first axis slowest).

    Raises
    ------
    InputError
        Unknown keys or axes, empty or non-list axes, invalid scenario values.
    """
    _check_keys(sweep, _SWEEP_KEYS, source, where)
    name = str(sweep.get("name", where))
    base = dict(sweep.get("base", {}))
    vary = dict(sweep.get("vary", {}))
    _check_keys(base, _FIELDS - {"name"}, source, f"{where}.base")
    _check_keys(vary, (_FIELDS | _SWEEP_AXES) - {"name"}, source, f"{where}.vary")
    if not vary:
        raise InputError("nothing to vary", source=source, variable=f"{where}.vary",
                         fix="add [sweep.vary] with lists, e.g. pelagic_days = [60, 75, 90]")
    axes = []
    for axis, values in vary.items():
        if axis == "env_year" and isinstance(values, str):
            base["env_year"] = values  # "each": resolved by expand_env_years
            continue
        if axis == "origin_grid":
            if not isinstance(values, Mapping) or set(values) != {"lat", "lon"}:
                raise InputError("must be a table {lat = [...], lon = [...]}", source=source,
                                 variable=f"{where}.vary.origin_grid")
            values = [[lat, lon] for lat in values["lat"] for lon in values["lon"]]
        if not isinstance(values, list) or not values:
            raise InputError(f"must be a non-empty list, got {values!r}", source=source,
                             variable=f"{where}.vary.{axis}")
        axes.append((axis, values))
    params = {**dict(defaults or {}), **base}
    if not axes:  # only env_year = "each"
        return [_build({**params, "name": name}, source, where)]
    out = []
    for combo in itertools.product(*(values for _, values in axes)):
        p = dict(params)
        labels = []
        for (axis, _), value in zip(axes, combo, strict=True):
            if axis == "swim_speed_scale":
                speed = p.get("swim_speed", Scenario().swim_speed)
                try:
                    p["swim_speed"] = float(speed) * float(value)
                except (TypeError, ValueError):
                    raise InputError(f"expected numbers, got {value!r}", source=source,
                                     variable=f"{where}.vary.{axis}") from None
            elif axis in ("origins", "origin_grid"):
                p["origins"] = [value]
            else:
                p[axis] = value
            labels.append(f"{'origin' if axis == 'origin_grid' else axis}={_label(value)}")
        p["name"] = "-".join([name, *labels])
        out.append(_build(p, source, where))
    return out


def load_scenarios(path: PathLike) -> list[Scenario]:
    """Read and validate a scenario file (TOML), expanding its sweeps.

    Parameters
    ----------
    path : str or path
        TOML with optional ``title``/``description``, ``[defaults]`` (Scenario keys),
        ``[[scenario]]`` entries (``name`` + Scenario keys) and ``[[sweep]]`` tables (see
        :func:`expand_sweep`); the layout is documented in
        :func:`thesis_scenarios_path` (the 15 runs of Tab 5.9-5.10).

    Returns
    -------
    list of Scenario
        The ``[[scenario]]`` entries in order, then every sweep's runs.

    Raises
    ------
    InputError
        Naming the file and the key: file missing or not TOML, unknown key, unknown origin,
        pelagic days < 0 (and every other invalid value), missing or duplicate names, or no
        scenario at all.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path,
                         fix=f"start from a copy of {thesis_scenarios_path()}")
    from ..validation import read_toml

    data = read_toml(path, what="scenario file")
    _check_keys(data, _TOP_KEYS, path, "")
    defaults = data.get("defaults", {})
    if not isinstance(defaults, Mapping):
        raise InputError("must be a table", source=path, variable="defaults",
                         fix="write [defaults] followed by key = value lines")
    _check_keys(defaults, _FIELDS - {"name"}, path, "defaults")
    entries, sweeps = data.get("scenario", []), data.get("sweep", [])
    if isinstance(sweeps, Mapping):  # a single [sweep] table
        sweeps = [sweeps]
    if not isinstance(entries, list) or not isinstance(sweeps, list):
        raise InputError("use [[scenario]] and [[sweep]] (arrays of tables)", source=path,
                         variable="scenario" if not isinstance(entries, list) else "sweep")
    out = []
    for k, entry in enumerate(entries):
        where = f"scenario[{k}]"
        if not isinstance(entry, Mapping):
            raise InputError(f"must be a table, got {entry!r}", source=path, variable=where,
                             fix="write each scenario as a [[scenario]] table")
        if "name" in entry and not isinstance(entry["name"], str):
            raise InputError(f"must be a string, got {entry['name']!r}", source=path,
                             variable=f"{where}.name", fix='write name = "..."')
        _check_keys(entry, _FIELDS, path, where)
        if not str(entry.get("name", "")).strip():
            raise InputError("missing name", source=path, variable=f"{where}.name",
                             fix='give every [[scenario]] a unique name = "..."')
        out.append(_build({**defaults, **entry}, path, where))
    for k, sweep in enumerate(sweeps):
        out.extend(expand_sweep(sweep, defaults, source=path, where=f"sweep[{k}]"))
    if not out:
        raise InputError("no scenario", source=path, variable="scenario",
                         fix="add [[scenario]] entries or [[sweep]] tables")
    _check_names(out, path)
    return out


def expand_env_years(scenarios: Iterable[Scenario], years: Iterable[int]) -> list[Scenario]:
    """Resolve the years sweeps: every ``env_year = "each"`` scenario → one run per year.

    Parameters
    ----------
    scenarios : iterable of Scenario
        Scenarios, some with the placeholder ``env_year = "each"``.
    years : iterable of int
        The environment's years (:func:`~featherstar.dispersal.environment.environment_years`).

    Returns
    -------
    list of Scenario
        In order; a swept scenario is replaced by its runs ``<name>-env_year=<year>``, one per
        year in the order given; the others are kept as they are.

    Raises
    ------
    InputError
        When the expanded names collide, or a sweep meets an environment without years.
    """
    years = [int(y) for y in years]
    out = []
    for s in scenarios:
        if s.env_year != EACH_YEAR:
            out.append(s)
            continue
        if not years:
            raise InputError(f"scenario {s.name!r} sweeps env_year = 'each' but the "
                             "environment has no years", variable="env_year",
                             fix="use an environment with annual maps, or remove env_year")
        out.extend(s.replace(env_year=y, name=f"{s.name}-env_year={y}") for y in years)
    _check_names(out)
    return out


def run_file_name(scenario: Scenario) -> str:
    """File name of a scenario's result, ``<name>.nc`` (unsafe characters → ``_``)."""
    return re.sub(r"[^A-Za-z0-9._=+,-]", "_", scenario.name).strip(".") + ".nc"


def _check_names(scenarios: Iterable[Scenario], source: PathLike | None = None) -> None:
    seen: dict[str, str] = {}
    for k, s in enumerate(scenarios):
        if not s.name.strip():
            raise InputError(f"scenario {k} has no name", source=source, variable="name")
        stem = run_file_name(s).lower()
        if stem in seen:
            raise InputError(f"duplicate scenario name {s.name!r} (also {seen[stem]!r})",
                             source=source, variable="name", fix="give every run its own name")
        seen[stem] = s.name
