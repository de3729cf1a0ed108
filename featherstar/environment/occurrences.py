"""Occurrence records (Darwin Core points) read from OBIS, GBIF or plain lat/lon tables.

:func:`read_occurrences` reads a delimited text file of occurrence points:

* coordinates from the Darwin Core terms ``decimalLatitude`` / ``decimalLongitude`` (as OBIS
  and GBIF export them), or plain ``lat`` / ``lon`` (also ``latitude`` / ``longitude``);
  column names are matched without regard to case;
* the delimiter sniffed from the header line: GBIF's "simple" download is TAB-separated
  (and unquoted: a ``"`` in a locality is a character, not a quote), an OBIS CSV is
  comma-separated; ``;`` and ``|`` are recognised too;
* an optional depth, m: ``depth``, else the middle of ``minimumDepthInMeters`` /
  ``maximumDepthInMeters`` (or whichever of the two is given);
* a record id from ``occurrenceID``, ``gbifID``, ``id`` or ``catalogNumber`` (the first
  column present and filled), else ``row N`` (N the line number in the file).

Rows whose coordinates are empty, not numbers or outside the globe (|lat| > 90°, lon outside
[-180°, 360°]) are not dropped: they are kept with NaN coordinates, counted per reason and
named (:attr:`OccurrenceRecords.invalid`). Placing the records on a grid and scoring the
habitat at them is :mod:`featherstar.dispersal.habitat_check`.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .._typing import FloatArray, PathLike
from ..errors import InputError

__all__ = [
    "COORDINATE_COLUMNS",
    "DEPTH_COLUMNS",
    "ID_COLUMNS",
    "OccurrenceRecords",
    "read_occurrences",
]

#: (latitude, longitude) column pairs tried in order (case-insensitive).
COORDINATE_COLUMNS = (("decimalLatitude", "decimalLongitude"), ("lat", "lon"),
                      ("latitude", "longitude"))
#: Depth columns, m: a single depth, or the Darwin Core range (its middle is used).
DEPTH_COLUMNS = ("depth", "minimumDepthInMeters", "maximumDepthInMeters")
#: Columns that name a record, first filled one wins.
ID_COLUMNS = ("occurrenceID", "gbifID", "id", "catalogNumber")
_DELIMITERS = ",\t;|"
#: Reasons a row has no usable position.
INVALID_REASONS = ("missing", "non-numeric", "out of range")


@dataclasses.dataclass(frozen=True, eq=False)
class OccurrenceRecords:
    """Occurrence points read from one file.

    Attributes
    ----------
    source : pathlib.Path or None
        The file read.
    ids : list of str
        One name per row (record id, or ``row N``).
    lat, lon : numpy.ndarray
        Degrees north / east; NaN for a row without a usable position.
    depth : numpy.ndarray
        Depth of the record, m positive down (NaN when not given).
    invalid : dict
        {reason: list of ids} for the rows without a usable position, reasons from
        ``"missing"``, ``"non-numeric"``, ``"out of range"``.
    columns : dict
        The columns used: ``lat``, ``lon``, ``depth`` (None when absent), ``id`` (the
        column that named most rows; None: row numbers), and ``delimiter``.
    """

    source: Path | None
    ids: list[str]
    lat: FloatArray
    lon: FloatArray
    depth: FloatArray
    invalid: dict[str, list[str]]
    columns: dict[str, str | None]

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def valid(self) -> np.ndarray:
        """Rows with a usable position (bool array)."""
        return np.isfinite(self.lat) & np.isfinite(self.lon)

    @classmethod
    def from_points(cls, lat: FloatArray, lon: FloatArray, *,
                    ids: list[str] | None = None,
                    depth: FloatArray | None = None) -> OccurrenceRecords:
        """Records from coordinate arrays (degrees), e.g. in a notebook or a test.

        Non-finite or out-of-range coordinates are marked invalid as :func:`read_occurrences`
        does.
        """
        lat = np.asarray(lat, dtype=float).ravel()
        lon = np.asarray(lon, dtype=float).ravel()
        if lat.shape != lon.shape:
            raise InputError(f"{lat.size} latitudes for {lon.size} longitudes",
                             variable="lat")
        ids = [f"point {k}" for k in range(lat.size)] if ids is None else [str(i) for i in ids]
        depth = np.full(lat.size, np.nan) if depth is None else np.asarray(depth, float).ravel()
        invalid: dict[str, list[str]] = {r: [] for r in INVALID_REASONS}
        bad = ~(np.isfinite(lat) & np.isfinite(lon))
        out = ~bad & ((np.abs(lat) > 90.0) | (lon < -180.0) | (lon > 360.0))
        invalid["missing"] = [ids[k] for k in np.flatnonzero(bad)]
        invalid["out of range"] = [ids[k] for k in np.flatnonzero(out)]
        lat, lon = np.where(bad | out, np.nan, lat), np.where(bad | out, np.nan, lon)
        return cls(None, ids, lat, lon, depth, invalid,
                   {"lat": None, "lon": None, "depth": None, "id": None, "delimiter": None})


def _delimiter(header: str, source: Path) -> str:
    counts = {d: header.count(d) for d in _DELIMITERS}
    if counts["\t"]:  # GBIF: a tab in the header is never part of a column name
        return "\t"
    try:
        return csv.Sniffer().sniff(header, delimiters=_DELIMITERS).delimiter
    except csv.Error:
        best = max(counts, key=counts.__getitem__)
        if counts[best] == 0:
            raise InputError("cannot tell the delimiter: the header has a single column "
                             f"({header.strip()[:60]!r})", source=source,
                             fix="give a comma- or TAB-separated file with a header line "
                             "naming decimalLatitude and decimalLongitude (or lat, lon)"
                             ) from None
        return best


def _find(header: list[str], name: str) -> int | None:
    lowered = [h.strip().lower() for h in header]
    return lowered.index(name.lower()) if name.lower() in lowered else None


def _coordinates(header: list[str]) -> tuple[str, str, int, int] | None:
    """The first pair of :data:`COORDINATE_COLUMNS` in *header*: both names, both indices."""
    for la, lo in COORDINATE_COLUMNS:
        i, j = _find(header, la), _find(header, lo)
        if i is not None and j is not None:
            return la, lo, i, j
    return None


def _number(text: str) -> float | None:
    text = text.strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        return math.nan  # not a number
    return value


def read_occurrences(path: PathLike) -> OccurrenceRecords:
    """Read occurrence points from an OBIS / GBIF export or a lat/lon table.

    Parameters
    ----------
    path : str or path
        Delimited text file with a header line (see the module docstring for the columns).

    Returns
    -------
    OccurrenceRecords
        Every data row, those without a usable position with NaN coordinates and named in
        ``invalid``.

    Raises
    ------
    InputError
        File missing or unreadable, no coordinate columns (the message lists the columns
        found), or no data rows.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path,
                         fix="give the occurrence table (OBIS or GBIF download, or lat,lon)")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        text = path.read_text(encoding="latin-1")
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", source=path) from None
    lines = text.splitlines()
    first = next((k for k, line in enumerate(lines) if line.strip()), None)
    if first is None:
        raise InputError("empty file", source=path, fix="give a table with a header line")
    delimiter = _delimiter(lines[first], path)
    reader = csv.reader(lines[first:], delimiter=delimiter,
                        quoting=csv.QUOTE_NONE if delimiter == "\t" else csv.QUOTE_MINIMAL)
    header = next(reader)
    found = _coordinates(header)
    if found is None:
        shown = ", ".join(h.strip() for h in header[:12]) + (", ..." if len(header) > 12
                                                             else "")
        raise InputError(f"no coordinate columns (found {shown})", source=path,
                         variable="decimalLatitude/decimalLongitude",
                         fix="name the columns decimalLatitude and decimalLongitude (Darwin "
                         "Core, as OBIS and GBIF export them) or lat and lon")
    pair, i_lat, i_lon = found[:2], found[2], found[3]
    i_depth = {name: _find(header, name) for name in DEPTH_COLUMNS}
    id_cols = [(name, _find(header, name)) for name in ID_COLUMNS
               if _find(header, name) is not None]
    ids, lat, lon, depth = [], [], [], []
    named_by: dict[str | None, int] = {}
    invalid: dict[str, list[str]] = {r: [] for r in INVALID_REASONS}
    for k, row in enumerate(reader):
        line = first + 2 + k
        if not any(cell.strip() for cell in row):
            continue

        def cell(i: int | None, row: list[str] = row) -> str:
            return row[i] if i is not None and i < len(row) else ""

        col = next((c for c, i in id_cols if cell(i).strip()), None)
        name = cell(dict(id_cols)[col]).strip() if col else f"row {line}"
        named_by[col] = named_by.get(col, 0) + 1
        ids.append(name)
        la, lo = _number(cell(i_lat)), _number(cell(i_lon))
        if la is None or lo is None:
            reason = "missing"
        elif math.isnan(la) or math.isnan(lo) or math.isinf(la) or math.isinf(lo):
            reason = "non-numeric"
        elif abs(la) > 90.0 or not -180.0 <= lo <= 360.0:
            reason = "out of range"
        else:
            reason = None
        if reason is not None:
            invalid[reason].append(f"{name} ({pair[0]}={cell(i_lat).strip()!r}, "
                                   f"{pair[1]}={cell(i_lon).strip()!r})")
            la = lo = math.nan
        lat.append(la)
        lon.append(lo)
        depth.append(_depth(cell, i_depth))
    if not ids:
        raise InputError("no data rows under the header", source=path,
                         fix="give at least one occurrence record")
    used_depth = next((i for i in i_depth.values() if i is not None), None)  # DEPTH_COLUMNS order
    columns = {"lat": header[i_lat].strip(), "lon": header[i_lon].strip(),
               "depth": None if used_depth is None else header[used_depth].strip(),
               "id": max(named_by, key=named_by.__getitem__),
               "delimiter": "TAB" if delimiter == "\t" else delimiter}
    return OccurrenceRecords(path, ids, np.asarray(lat, float), np.asarray(lon, float),
                             np.asarray(depth, float), invalid, columns)


def _depth(cell: Callable[[int | None], str], index: dict[str, int | None]) -> float:
    """Depth of one row, m: ``depth``, else the middle of the min/max range (NaN: none)."""
    values = {}
    for name, i in index.items():
        v = _number(cell(i)) if i is not None else None
        values[name] = v if v is not None and math.isfinite(v) else None
    if values["depth"] is not None:
        return abs(values["depth"])
    ends = [abs(v) for v in (values["minimumDepthInMeters"],
                             values["maximumDepthInMeters"]) if v is not None]
    return float(np.mean(ends)) if ends else math.nan
