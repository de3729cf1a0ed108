"""The habitat the dispersal spreads on, checked against occurrence records (issue 16 item 4).

:func:`check_occurrences` places occurrence records (:mod:`featherstar.environment.occurrences`)
on the grid of an environment and asks how well the model's habitat agrees with them:

* **Habitat**: the cells a dispersal run of *scenario* settles, i.e. the seabed energy of its
  productivity mode (:func:`.environment.energy_maps`; the best-year map ``seabed_energy_max``
  by default, Fig 5.35a) at or above E_living/(π·l²) (:func:`.graph.habitable_cells`); with
  ``"cycle"``, habitable in any year and scored by the best year.
* **Records used**: a record at or south of 60°S whose position falls in an ocean cell of the
  grid. Every other record is counted and named, never dropped silently: no usable position
  (missing, not a number, off the globe), north of 60°S, off the grid, on land.
* **Shares**: of the records used, those in a habitable cell and within 1 and 3 cells of one
  (the record's cell or one of the (2k+1)² cells around it, diagonals included).
* **Chance rates**: the same shares for an ocean cell drawn at random south of 60°S, and for
  a shelf cell (depth < :data:`SHELF_DEPTH` m) — what a record would score if the habitat
  said nothing about where the species lives.
* **AUC**: seabed energy as a presence score, the records against the background cells
  (every ocean cell south of 60°S; every shelf cell; the absence records when given),
  Mann–Whitney U / (n₁ n₂) with ties counted half (:func:`scipy.stats.mannwhitneyu`). The
  background is every cell, not a random draw of them: the AUC against a uniform random
  sample has this value as its expectation, without the draw's noise. 0.5 is chance, 1 every
  record scores above every background cell.
* **Sectors**: all of the above per named Southern Ocean sector
  (:data:`.outputs.NAMED_SECTORS`), records by their own longitude, cells by theirs.

Records count one each (a cell sampled ten times counts ten times): the records are the
evidence, and their sampling bias is the user's to judge (``n_cells`` says how many distinct
cells they fall in).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
import pyproj
import xarray as xr
from scipy import ndimage, stats

from .._typing import BoolArray, FloatArray
from ..environment.contract import validate_environment
from ..environment.occurrences import OccurrenceRecords
from ..errors import InputError
from .environment import scenario_energy_maps
from .graph import habitable_cells
from .outputs import NAMED_SECTORS, _in_sector
from .scenario import Scenario

__all__ = [
    "SHELF_DEPTH",
    "STATUS",
    "HabitatCheck",
    "check_occurrences",
    "habitat_of",
    "summary_lines",
]

#: Deepest shelf cell, m (the thesis's shelf: depth < 1000 m, Sec 5.7).
SHELF_DEPTH = 1000.0
#: Southern limit of the records and cells compared (the model domain, SPEC §8), degrees.
SOUTH_OF = -60.0
#: Neighbourhood widths (cells) of the "within k cells" shares.
WITHIN = (1, 3)
#: How many record names each problem lists.
N_NAMED = 5
#: Status of a record, in this order (codes 0..5 of :attr:`HabitatCheck.status`).
STATUS = ("habitable", "not habitable", "on land", "off the grid", "north of 60S",
          "no usable position")
_TO_GRID = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:3031", always_xy=True)


@dataclasses.dataclass(frozen=True, eq=False)
class HabitatCheck:
    """The result of :func:`check_occurrences`.

    Attributes
    ----------
    summary : dict
        The report (``--json`` of ``featherstar env check-occurrences``); see
        :func:`check_occurrences`.
    habitable : numpy.ndarray of bool
        (ny, nx) habitat of the scenario.
    score : numpy.ndarray
        (ny, nx) seabed energy scored, cal m-2 d-1 (0 on land).
    lat, lon : numpy.ndarray
        Positions of the records, degrees (NaN: no usable position).
    status : numpy.ndarray of int
        Index into :data:`STATUS` per record.
    absence_lat, absence_lon, absence_status : numpy.ndarray or None
        The same for the absences.
    """

    summary: dict
    habitable: BoolArray
    score: FloatArray
    lat: FloatArray
    lon: FloatArray
    status: np.ndarray
    absence_lat: FloatArray | None = None
    absence_lon: FloatArray | None = None
    absence_status: np.ndarray | None = None


def habitat_of(env: xr.Dataset, scenario: Scenario | None = None
               ) -> tuple[BoolArray, FloatArray]:
    """The habitable cells a run of *scenario* settles and the energy that makes them.

    Parameters
    ----------
    env : xarray.Dataset
        A validated environment.
    scenario : Scenario, optional
        Species and productivity mode (default: :class:`Scenario`'s, the best-year map).

    Returns
    -------
    habitable : numpy.ndarray of bool
        (ny, nx); with ``"cycle"``, habitable in any year.
    energy : numpy.ndarray
        (ny, nx) seabed energy, cal m-2 d-1, of the mode's map (the best year with
        ``"cycle"``), 0 on land.
    """
    scenario = Scenario() if scenario is None else scenario
    maps, _ = scenario_energy_maps(env, scenario)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    hab = habitable_cells(maps, ocean[None], feeding_radius=scenario.feeding_radius,
                          cost_of_living=scenario.cost_of_living)
    # numpy's stubs type any(axis=) of an array as "scalar | array"
    return hab.any(axis=0), maps.max(axis=0)  # type: ignore[return-value]


@dataclasses.dataclass(frozen=True)
class _Placed:
    status: np.ndarray   # index into STATUS
    row: np.ndarray      # grid row (-1 when not on the grid)
    col: np.ndarray


def _place(records: OccurrenceRecords, env: xr.Dataset, ocean: BoolArray) -> _Placed:
    """Grid cell and status of every record."""
    x = np.asarray(env["x"].values, dtype=float)
    y = np.asarray(env["y"].values, dtype=float)
    n = len(records)
    lat, lon = records.lat, records.lon
    status = np.full(n, STATUS.index("no usable position"))
    row = np.full(n, -1)
    col = np.full(n, -1)
    ok = records.valid
    status[ok & (lat > SOUTH_OF)] = STATUS.index("north of 60S")
    south = ok & (lat <= SOUTH_OF)
    px, py = _TO_GRID.transform(np.where(south, lon, 0.0), np.where(south, lat, -90.0))
    c = np.rint((px - x[0]) / (x[1] - x[0]))
    r = np.rint((py - y[0]) / (y[1] - y[0]))
    inside = south & np.isfinite(c) & np.isfinite(r) & (c >= 0) & (c < x.size) & (r >= 0) & (
        r < y.size)
    status[south & ~inside] = STATUS.index("off the grid")
    row[inside], col[inside] = r[inside].astype(int), c[inside].astype(int)
    wet = np.zeros(n, dtype=bool)
    wet[inside] = ocean[row[inside], col[inside]]
    status[inside & ~wet] = STATUS.index("on land")
    status[inside & wet] = STATUS.index("not habitable")  # refined by the caller
    return _Placed(status, row, col)


def _auc(presence: FloatArray, background: FloatArray) -> dict:
    """AUC of *presence* against *background* scores (ties half) and its one-sided p."""
    if presence.size == 0 or background.size == 0:
        return {"auc": None, "p_value": None, "n_presence": int(presence.size),
                "n_background": int(background.size)}
    res = stats.mannwhitneyu(presence, background, alternative="greater")
    return {"auc": float(res.statistic) / (presence.size * background.size),
            "p_value": float(res.pvalue), "n_presence": int(presence.size),
            "n_background": int(background.size)}


def _share(mask: BoolArray) -> float | None:
    return float(mask.mean()) if mask.size else None


def _names(ids: list[str], mask: BoolArray, limit: int = N_NAMED) -> list[str]:
    return [ids[k] for k in np.flatnonzero(mask)[:limit]]


def _block(cells: BoolArray, habitable: BoolArray, near: dict[int, BoolArray],
           rec_cells: tuple[np.ndarray, np.ndarray], score: FloatArray,
           shelf: BoolArray, absence_scores: FloatArray | None) -> dict:
    """Shares, chance rates and AUCs of the records in *rec_cells* against the *cells*."""
    r, c = rec_cells
    out: dict[str, object] = {"n_records": int(r.size),
                              "n_cells": int(np.unique(r * habitable.shape[1] + c).size)}
    out["share_habitable"] = _share(habitable[r, c])
    for k in WITHIN:
        out[f"share_within_{k}"] = _share(near[k][r, c])
    ocean_cells, shelf_cells = cells, cells & shelf
    out["chance_habitable_ocean"] = _share(habitable[ocean_cells])
    out["chance_habitable_shelf"] = _share(habitable[shelf_cells])
    for k in WITHIN:
        out[f"chance_within_{k}_ocean"] = _share(near[k][ocean_cells])
    presence = score[r, c]
    out["auc_ocean"] = _auc(presence, score[ocean_cells])
    out["auc_shelf"] = _auc(presence, score[shelf_cells])
    if absence_scores is not None:
        out["auc_absences"] = _auc(presence, absence_scores)
    return out


def _problems(records: OccurrenceRecords, status: np.ndarray) -> dict:
    """Counts and first names of the records not used, by reason."""
    out = {}
    for reason in ("north of 60S", "off the grid", "on land"):
        mask = status == STATUS.index(reason)
        out[reason] = {"count": int(mask.sum()), "first": _names(records.ids, mask)}
    for reason, names in records.invalid.items():
        out[f"{reason} position"] = {"count": len(names), "first": names[:N_NAMED]}
    return out


def check_occurrences(env: xr.Dataset, records: OccurrenceRecords, *,
                      absences: OccurrenceRecords | None = None,
                      scenario: Scenario | None = None,
                      sectors: Mapping[str, tuple[float, float]] | None = None
                      ) -> HabitatCheck:
    """Compare the dispersal habitat of *env* with occurrence records.

    Parameters
    ----------
    env : xarray.Dataset
        The environment (ENV.nc contract; validated here).
    records : OccurrenceRecords
        Presences (:func:`featherstar.environment.occurrences.read_occurrences`).
    absences : OccurrenceRecords, optional
        Absences: a third background for the AUC.
    scenario : Scenario, optional
        Species (feeding radius, costs) and productivity mode of the habitat (default
        :class:`Scenario`: P. kerguelensis on the best-year map).
    sectors : dict, optional
        {name: (west, east)} longitude sectors (default :data:`.outputs.NAMED_SECTORS`).

    Returns
    -------
    HabitatCheck
        ``summary`` holds: ``records`` (file, columns, ``n_rows``, ``n_used``,
        ``n_cells``, ``not_used`` {reason: {count, first}}), ``habitat`` (productivity,
        threshold cal m-2 d-1, ``n_habitable``), ``all`` (the block below for every record
        used), ``sectors`` {name: block}, ``absences`` (the same record counts) when given,
        ``depth`` (records with a depth; median record and grid depth). A block:
        ``n_records``, ``n_cells``, ``share_habitable``, ``share_within_1``,
        ``share_within_3``, ``chance_habitable_ocean``, ``chance_habitable_shelf``,
        ``chance_within_1_ocean``, ``chance_within_3_ocean``, and ``auc_ocean``,
        ``auc_shelf`` (and ``auc_absences``) as {auc, p_value (one-sided, records higher),
        n_presence, n_background}; None where a share has nothing to count.

    Raises
    ------
    InputError
        An environment that breaks the contract, or no record usable (the message says
        why each was not).
    """
    scenario = Scenario() if scenario is None else scenario
    sectors = NAMED_SECTORS if sectors is None else dict(sectors)
    validate_environment(env, productivity=scenario.productivity)
    habitable, score = habitat_of(env, scenario)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    depth = np.asarray(env["depth"].transpose("y", "x").values, dtype=float)
    cell_lat = np.asarray(env["lat"].transpose("y", "x").values, dtype=float)
    cell_lon = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
    domain = ocean & (cell_lat <= SOUTH_OF)
    shelf = ocean & np.isfinite(depth) & (depth < SHELF_DEPTH)
    near = {k: ndimage.binary_dilation(habitable, structure=np.ones((2 * k + 1,) * 2, bool))
            for k in WITHIN}

    placed = _place(records, env, ocean)
    status = placed.status.copy()
    used = status == STATUS.index("not habitable")
    status[used & habitable[placed.row.clip(0), placed.col.clip(0)]] = STATUS.index("habitable")
    problems = _problems(records, status)
    if not used.any():
        reasons = "; ".join(f"{v['count']} {k}" for k, v in problems.items() if v["count"])
        raise InputError(f"none of the {len(records)} records lies in an ocean cell of the "
                         f"grid south of 60S ({reasons})", source=records.source,
                         variable=records.columns.get("lat") or "lat",
                         fix="check the coordinates (degrees north / east) and that the "
                         "environment covers the records")
    absence_scores = a_placed = None
    if absences is not None:
        a_placed = _place(absences, env, ocean)
        a_used = a_placed.status == STATUS.index("not habitable")
        a_status = a_placed.status.copy()
        a_status[a_used & habitable[a_placed.row.clip(0), a_placed.col.clip(0)]] = \
            STATUS.index("habitable")
        absence_scores = score[a_placed.row[a_used], a_placed.col[a_used]]
        a_placed = dataclasses.replace(a_placed, status=a_status)

    def block(rec_mask: BoolArray, cell_mask: BoolArray, abs_mask: BoolArray | None) -> dict:
        return _block(cell_mask, habitable, near, (placed.row[rec_mask], placed.col[rec_mask]),
                      score, shelf, None if absence_scores is None or abs_mask is None
                      else absence_scores[abs_mask])

    a_lon: FloatArray | None = None
    if absences is not None:
        assert a_placed is not None, "placed above together with the absences"
        a_lon = absences.lon[a_placed.status <= STATUS.index("not habitable")]
    summary = {
        "records": {
            "file": None if records.source is None else str(records.source),
            "columns": records.columns,
            "n_rows": len(records),
            "n_used": int(used.sum()),
            "n_cells": int(np.unique(placed.row[used] * ocean.shape[1]
                                     + placed.col[used]).size),
            "not_used": problems,
        },
        "habitat": {
            "productivity": scenario.productivity,
            "threshold": scenario.cost_of_living / scenario.feeding_area,
            "feeding_radius": scenario.feeding_radius,
            "cost_of_living": scenario.cost_of_living,
            "n_habitable": int(habitable.sum()),
            "n_habitable_south_of_60": int((habitable & domain).sum()),
            "shelf_depth": SHELF_DEPTH,
        },
        "all": block(used, domain, None if a_lon is None else np.ones(a_lon.size, bool)),
        "sectors": {name: block(used & _in_sector(records.lon, west, east),
                                domain & _in_sector(cell_lon, west, east),
                                None if a_lon is None else _in_sector(a_lon, west, east))
                    for name, (west, east) in sectors.items()},
        "depth": _depths(records, used, placed, depth),
    }
    if absences is not None:
        assert a_placed is not None and absence_scores is not None, "set above with absences"
        summary["absences"] = {
            "file": None if absences.source is None else str(absences.source),
            "n_rows": len(absences), "n_used": int(absence_scores.size),
            "not_used": _problems(absences, a_placed.status)}
    return HabitatCheck(summary, habitable, score, records.lat, records.lon, status,
                        None if absences is None else absences.lat,
                        None if absences is None else absences.lon,
                        None if a_placed is None else a_placed.status)


def _depths(records: OccurrenceRecords, used: BoolArray, placed: _Placed,
            depth: FloatArray) -> dict:
    """Record depths against the grid's depth at them (records that give one)."""
    has = used & np.isfinite(records.depth)
    grid = depth[placed.row[has], placed.col[has]]
    return {"n_with_depth": int(has.sum()),
            "median_record_depth": float(np.median(records.depth[has])) if has.any() else None,
            "median_grid_depth": float(np.nanmedian(grid)) if has.any() else None}


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{100 * value:.1f} %"


def _auc_text(entry: dict | None) -> str:
    if not entry or entry["auc"] is None:
        return "n/a"
    return f"{entry['auc']:.3f} (p {entry['p_value']:.2g}, {entry['n_background']} bg)"


def summary_lines(summary: Mapping) -> list[str]:
    """The report of :func:`check_occurrences` as plain text lines (the CLI prints them)."""
    rec, hab, block = summary["records"], summary["habitat"], summary["all"]
    lines = [
        f"records: {rec['n_rows']} rows, {rec['n_used']} used (ocean cells south of 60S) in "
        f"{rec['n_cells']} distinct cells",
        f"habitat: productivity {hab['productivity']}, threshold {hab['threshold']:.4g} "
        f"cal m-2 d-1, {hab['n_habitable_south_of_60']} habitable cells south of 60S",
    ]
    for reason, entry in rec["not_used"].items():
        if entry["count"]:
            lines.append(f"not used, {reason}: {entry['count']} (first: "
                         f"{', '.join(entry['first'])})")
    if "absences" in summary:
        a = summary["absences"]
        lines.append(f"absences: {a['n_rows']} rows, {a['n_used']} used")
    lines += [
        f"in habitable cells: {_pct(block['share_habitable'])} (chance: ocean "
        f"{_pct(block['chance_habitable_ocean'])}, shelf < {hab['shelf_depth']:g} m "
        f"{_pct(block['chance_habitable_shelf'])})",
        *(f"within {k} cell{'s' if k > 1 else ''}: {_pct(block[f'share_within_{k}'])} "
          f"(chance: ocean {_pct(block[f'chance_within_{k}_ocean'])})" for k in WITHIN),
        f"AUC of seabed energy: vs ocean {_auc_text(block['auc_ocean'])}; vs shelf "
        f"{_auc_text(block['auc_shelf'])}"
        + (f"; vs absences {_auc_text(block['auc_absences'])}" if "auc_absences" in block
           else ""),
        "by sector:",
    ]
    for name, s in summary["sectors"].items():
        auc = s["auc_ocean"]["auc"]
        plural = "" if s["n_records"] == 1 else "s"
        lines.append(f"  {name}: {s['n_records']} record{plural}, habitable "
                     f"{_pct(s['share_habitable'])} (chance {_pct(s['chance_habitable_ocean'])}"
                     f"), within 1 {_pct(s['share_within_1'])}, AUC vs ocean "
                     f"{'n/a' if auc is None else f'{auc:.3f}'}")
    return lines
