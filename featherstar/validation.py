"""Validation at the boundary: text files, TOML tables, numbers and memory estimates.

One small vocabulary shared by the loaders (species, camera and scenario TOML, CSV readers)
and the commands, so that every bad input raises one :class:`~featherstar.errors.InputError`
naming the file, the variable and the fix:

* :func:`read_text` / :func:`read_toml` — a file as UTF-8 text / parsed TOML (missing file,
  non-UTF-8 bytes and TOML syntax errors become one clear error);
* :func:`check_table` — a parsed TOML table against a schema of :class:`Number`,
  :class:`Text`, :class:`Flag`, :class:`Items`, :class:`Table` and :class:`AnyKeys`: unknown
  keys (with the closest known key as a hint: a typo never passes silently), wrong types,
  integers given as 2.5, NaN/inf and out-of-range numbers;
* :func:`check_number` — one number (a command-line option or a library argument);
* :func:`check_memory` — refuse a job whose memory estimate exceeds what the machine has,
  with the estimate in the message, before minutes are spent filling it.
"""

from __future__ import annotations

import difflib
import math
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, TypeAlias, overload

from ._typing import PathLike
from .errors import InputError

__all__ = [
    "AnyKeys",
    "Flag",
    "Items",
    "Number",
    "Table",
    "Text",
    "available_memory",
    "check_memory",
    "check_number",
    "check_table",
    "parse_toml",
    "read_text",
    "read_toml",
]


# ---- files --------------------------------------------------------------------------------

def read_text(path: PathLike, *, what: str = "file", fix: str | None = None) -> str:
    """The content of *path* as UTF-8 text (a byte-order mark is dropped).

    Raises
    ------
    InputError
        Missing file, a folder, or bytes that are not UTF-8 (with their offset).
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} not found" if not path.is_dir() else f"{what} is a folder",
                         source=path, fix=fix or "check the path")
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start})", source=path,
                         fix="save the file as UTF-8") from None


def read_toml(path: PathLike, *, what: str = "TOML file", fix: str | None = None) -> dict:
    """Parse *path* as TOML (UTF-8), or raise one :class:`InputError` naming it.

    The one TOML reader of the project: every TOML file (species, stroke, stroke ensemble,
    scenario, camera, side-car) is read here, then checked with :func:`check_table`.
    """
    return parse_toml(read_text(path, what=what, fix=fix), source=path, fix=fix)


def parse_toml(text: str, *, source: PathLike | None = None, fix: str | None = None) -> dict:
    """Parse the TOML *text* (of *source*), or raise one :class:`InputError` naming it."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"invalid TOML ({exc})", source=source,
                         fix=fix or "fix the TOML syntax") from None


# ---- numbers ------------------------------------------------------------------------------

def _range_text(low: float | None, high: float | None, low_open: bool, high_open: bool,
                unit: str) -> str:
    if low is not None and high is not None:
        text = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        return f"in {text}{' ' + unit if unit else ''}"
    if low is not None:
        return f"{'>' if low_open else '≥'} {low:g}{' ' + unit if unit else ''}"
    if high is not None:
        return f"{'<' if high_open else '≤'} {high:g}{' ' + unit if unit else ''}"
    return ""


@overload
def check_number(value: object, name: str, *, source: PathLike | None = None,
                 low: float | None = None, high: float | None = None, low_open: bool = False,
                 high_open: bool = False, integer: Literal[True], unit: str = "",
                 fix: str | None = None) -> int: ...
@overload
def check_number(value: object, name: str, *, source: PathLike | None = None,
                 low: float | None = None, high: float | None = None, low_open: bool = False,
                 high_open: bool = False, integer: bool = False, unit: str = "",
                 fix: str | None = None) -> int | float: ...
def check_number(value: object, name: str, *, source: PathLike | None = None,
                 low: float | None = None, high: float | None = None, low_open: bool = False,
                 high_open: bool = False, integer: bool = False, unit: str = "",
                 fix: str | None = None) -> int | float:
    """Check that *value* is a finite number within the given bounds; return it.

    Parameters
    ----------
    value : object
        The value (an int, float or NumPy scalar; bool and strings are refused).
    name : str
        Variable or option name for the message.
    source : str or path, optional
        File or option the value came from.
    low, high : float, optional
        Bounds (inclusive unless *low_open* / *high_open*).
    integer : bool, optional
        Require a whole number (``2.5`` is refused, never truncated); returns an int.
    unit : str, optional
        Unit for the message.
    fix : str, optional
        What to do instead (default: the accepted range).

    Returns
    -------
    float or int
    """
    kind = "an integer" if integer else "a number"
    want = _range_text(low, high, low_open, high_open, unit)
    hint = fix or f"give {kind} {want}".rstrip()
    if isinstance(value, bool) or not isinstance(value, int | float) and not hasattr(
            value, "__float__"):
        raise InputError(f"must be {kind}, got {value!r}", source=source, variable=name,
                         fix=hint)
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError(f"must be {kind}, got {value!r}", source=source, variable=name,
                         fix=hint) from None
    if not math.isfinite(number):
        raise InputError(f"must be finite, got {value!r}", source=source, variable=name,
                         fix=hint)
    if integer and number != int(number):
        raise InputError(f"must be a whole number, got {value!r}", source=source,
                         variable=name, fix=hint)
    bad = (low is not None and (number <= low if low_open else number < low)) or (
        high is not None and (number >= high if high_open else number > high))
    if bad:
        raise InputError(f"must be {want}, got {value!r}", source=source, variable=name,
                         fix=fix or f"give {kind} {want}")
    return int(number) if integer else number


# ---- TOML schemas -------------------------------------------------------------------------

@dataclass(frozen=True)
class Number:
    """A TOML number (int or float; never bool, NaN or inf)."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    unit: str = ""

    def check(self, value: object, name: str, source: PathLike | None) -> int | float:
        """The number *value* within the bounds, an int when ``integer`` (:func:`check_number`)."""
        return check_number(value, name, source=source, low=self.low, high=self.high,
                            low_open=self.low_open, high_open=self.high_open,
                            integer=self.integer, unit=self.unit)


@dataclass(frozen=True)
class Text:
    """A TOML string, optionally one of *choices*."""

    choices: tuple = ()

    def check(self, value: object, name: str, source: PathLike | None) -> str:
        """The string *value*, one of ``choices`` when they are given."""
        if not isinstance(value, str):
            raise InputError(f"must be a string, got {value!r}", source=source, variable=name,
                             fix=f'write {name.rsplit(".", 1)[-1]} = "..."')
        if self.choices and value not in self.choices:
            raise InputError(f"unknown value {value!r}", source=source, variable=name,
                             fix=f"use one of {', '.join(map(repr, self.choices))}")
        return value


@dataclass(frozen=True)
class Flag:
    """A TOML boolean."""

    def check(self, value: object, name: str, source: PathLike | None) -> bool:
        """The boolean *value* (``true``/``false``, never a number or a string)."""
        if not isinstance(value, bool):
            raise InputError(f"must be true or false, got {value!r}", source=source,
                             variable=name, fix="write true or false (no quotes)")
        return value


@dataclass(frozen=True)
class Items:
    """A TOML array whose items all match *of* (and, if given, of length *length*)."""

    of: Spec
    length: int | None = None
    min_length: int = 0

    def check(self, value: object, name: str, source: PathLike | None) -> list:
        """The array *value* with each item checked against ``of``."""
        if not isinstance(value, list):
            raise InputError(f"must be an array, got {value!r}", source=source, variable=name,
                             fix=f"write {name.rsplit('.', 1)[-1]} = [...]")
        if self.length is not None and len(value) != self.length:
            raise InputError(f"must have {self.length} items, got {len(value)}", source=source,
                             variable=name)
        if len(value) < self.min_length:
            raise InputError(f"must have at least {self.min_length} items, got {len(value)}",
                             source=source, variable=name)
        return [_check(self.of, v, f"{name}[{i}]", source) for i, v in enumerate(value)]


@dataclass(frozen=True)
class Table:
    """A TOML table with known keys (*fields*: key -> spec); unknown keys are refused."""

    fields: dict = field(default_factory=dict)

    def check(self, value: object, name: str, source: PathLike | None) -> dict:
        """The table *value*, unchanged, after :func:`check_table` against ``fields``."""
        return check_table(value, self.fields, source=source, where=name)


@dataclass(frozen=True)
class AnyKeys:
    """A TOML table with free keys, each value matching *of* (e.g. one entry per arm)."""

    of: Spec

    def check(self, value: object, name: str, source: PathLike | None) -> dict:
        """The table *value* with each entry checked against ``of``."""
        if not isinstance(value, dict):
            raise InputError(f"must be a table, got {value!r}", source=source, variable=name,
                             fix=f"write [{name}] with one entry per key")
        return {k: _check(self.of, v, f"{name}.{k}", source) for k, v in value.items()}


#: What a value is checked against: a spec, a plain dict (a table's fields) or None (anything).
Spec: TypeAlias = Number | Text | Flag | Items | Table | AnyKeys | dict | None


def _check(spec: Spec, value: object, name: str, source: PathLike | None) -> object:
    if isinstance(spec, dict):
        return check_table(value, spec, source=source, where=name)
    if spec is None:  # anything
        return value
    return spec.check(value, name, source)


def check_table(data: object, schema: dict, *, source: PathLike | None = None,
                where: str = "") -> dict:
    """Check a parsed TOML table against *schema* (key -> spec, a nested dict is a table).

    Parameters
    ----------
    data : dict
        Parsed TOML (or a sub-table).
    schema : dict
        Allowed keys and their specs (:class:`Number`, :class:`Text`, :class:`Flag`,
        :class:`Items`, :class:`Table`, :class:`AnyKeys`, a nested dict, or None for any).
    source : str or path, optional
        The file, for messages.
    where : str, optional
        Dotted name of *data* in the file.

    Returns
    -------
    dict
        *data* (unchanged: checking only).

    Raises
    ------
    InputError
        The first unknown key (with the closest known key), wrong type or bad value.
    """
    if not isinstance(data, dict):
        raise InputError(f"must be a table, got {data!r}", source=source,
                         variable=where or "file", fix=f"write [{where}] as a table")
    for key, value in data.items():
        name = f"{where}.{key}" if where else key
        if key not in schema:
            close = difflib.get_close_matches(key, list(schema), n=1, cutoff=0.6)
            hint = (f"did you mean {close[0]!r}?" if close else
                    f"known keys: {', '.join(schema) or 'none'}")
            raise InputError(f"unknown key {key!r}", source=source, variable=name, fix=hint)
        _check(schema[key], value, name, source)
    return data


def schema_from_example(example: dict) -> dict:
    """A schema that accepts the keys of *example* with the types of its values.

    Integers stay integers (2.5 is refused), floats accept any number, strings, booleans,
    arrays (of the first item's type) and tables recursively. Used for files whose reference
    layout is a shipped example (the species presets).
    """
    def spec(value: object) -> Number | Text | Flag | Items | dict | None:
        if isinstance(value, bool):
            return Flag()
        if isinstance(value, int):
            return Number(integer=True)
        if isinstance(value, float):
            return Number()
        if isinstance(value, str):
            return Text()
        if isinstance(value, dict):
            return schema_from_example(value)
        if isinstance(value, list):
            return Items(spec(value[0]) if value else None)
        return None

    return {k: spec(v) for k, v in example.items()}


# ---- memory -------------------------------------------------------------------------------

def available_memory() -> int:
    """Bytes of memory available to a new job (``MemAvailable`` of Linux, else the total)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 1 << 62


def _gib(n: float) -> str:
    return f"{n / 2**30:.3g} GiB"


def check_memory(nbytes: float, what: str, *, variable: str, source: PathLike | None = None,
                 fix: str | None = None, share: float = 0.8) -> None:
    """Refuse a job that would need more than *share* of the available memory.

    Parameters
    ----------
    nbytes : float
        Estimated peak memory of the job, bytes.
    what : str
        What is estimated (for the message), e.g. ``"a 2001 x 2001 grid"``.
    variable : str
        The option or parameter that makes it large.
    """
    available = available_memory()
    if not math.isfinite(nbytes) or nbytes > share * available:
        size = "an unbounded amount" if not math.isfinite(nbytes) else f"about {_gib(nbytes)}"
        raise InputError(f"{what} would need {size} of memory; {_gib(available)} available",
                         source=source, variable=variable,
                         fix=fix or f"choose a smaller {variable}")
