"""A user's stroke-frequency sweep table and its MRV (thesis Tab 5.7, Sec 4.6; SPEC §6).

For sweeps measured or computed elsewhere: read the table, fit the MRV with the same
exponential energy fit as the model's own sweep.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._typing import PathLike
from ..energetics import MRVResult, maximum_range_velocity
from ..errors import InputError
from ..units import cot_cal_per_g_km

#: Columns a sweep table must have (frequency [Hz], v and u [mm s-1], E [cal h-1]).
SWEEP_COLUMNS = ("frequency_hz", "v_mm_s", "u_mm_s", "energy_cal_h")


def read_sweep_table(path: PathLike) -> list[dict]:
    """Read a sweep table: CSV with columns ``frequency_hz,v_mm_s,u_mm_s,energy_cal_h``.

    Lines starting with ``#`` are comments. Every value must be a finite number and the table
    must have at least two rows.

    Returns
    -------
    list of dict
        One mapping per row, column name -> value (units as the column names say).
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path, fix="give a CSV sweep table")
    from ..validation import read_text

    with io.StringIO(read_text(path, what="sweep table"), newline="") as fh:
        reader = csv.DictReader(line for line in fh if not line.startswith("#"))
        cols = [c.strip() for c in (reader.fieldnames or [])]
        missing = [c for c in SWEEP_COLUMNS if c not in cols]
        if missing:
            raise InputError(f"missing column(s) {', '.join(missing)}", source=path,
                             variable="columns", fix=f"columns must be {','.join(SWEEP_COLUMNS)}")
        rows: list[dict[str, float]] = []
        for i, raw in enumerate(reader, start=2):
            try:
                row = {c: float(raw[c]) for c in SWEEP_COLUMNS}
            except (TypeError, ValueError):
                raise InputError(f"row {i} is not numeric", source=path) from None
            if not all(np.isfinite(list(row.values()))):
                raise InputError(f"row {i} has NaN", source=path, variable="values",
                                 fix="give finite numbers")
            if any(v <= 0 for v in row.values()):
                raise InputError(f"row {i} has a value ≤ 0", source=path, variable="values",
                                 fix="frequencies, speeds and energies are positive")
            if any(r["frequency_hz"] == row["frequency_hz"] for r in rows):
                raise InputError(f"row {i} repeats frequency {row['frequency_hz']:g} Hz",
                                 source=path, variable="frequency_hz",
                                 fix="give each stroke frequency once")
            rows.append(row)
    if len(rows) < 2:
        raise InputError("need at least two rows", source=path,
                         fix=f"give rows of {','.join(SWEEP_COLUMNS)}")
    return rows


@dataclass(frozen=True)
class TableSweep:
    """MRV fitted to a sweep table, with the table's rows and their COT per distance."""

    rows: tuple[dict, ...]
    mrv: MRVResult
    mass_g: float

    def as_dict(self) -> dict:
        """The same layout as :meth:`featherstar.locomotion.SweepResult.as_dict`."""
        out = self.mrv.as_dict()
        out["sweep"] = [r | {"cot_cal_g_km": float(cot_cal_per_g_km(
            r["energy_cal_h"], self.mass_g, r["v_mm_s"] / 1e3))} for r in self.rows]
        return out


def mrv_from_sweep_table(rows: Sequence[dict] | str | Path, mass_g: float) -> TableSweep:
    """MRV of a sweep table by the fit of SPEC §6 (``ln E = a + b v``, v_MRV = 1/b).

    Parameters
    ----------
    rows : sequence of dict or path
        Rows from :func:`read_sweep_table` (or a path to read).
    mass_g : float
        Body mass in air [g] for the COT per distance.
    """
    if isinstance(rows, str | Path):
        rows = read_sweep_table(rows)
    if not (np.isfinite(mass_g) and mass_g > 0):
        raise InputError(f"body mass must be positive, got {mass_g}", variable="mass")
    v, u, E = (np.array([r[k] for r in rows], dtype=float)
               for k in ("v_mm_s", "u_mm_s", "energy_cal_h"))
    res = maximum_range_velocity(v / 1e3, u / 1e3, E, float(mass_g))
    return TableSweep(rows=tuple(rows), mrv=res, mass_g=float(mass_g))
