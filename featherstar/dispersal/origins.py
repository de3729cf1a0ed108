"""Origins of a dispersal run placed on the grid (SPEC §9 revised: snap at most ``snap_radius``).

:func:`resolve_origins` moves an origin to the nearest habitable cell within the snap radius
(50 km by default) and otherwise seeds the origin's own ocean cell as a source population;
an origin off the grid, in the northern hemisphere or on land without habitat nearby is an
error naming the nearest habitable position.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Iterable, Sequence

import numpy as np
import pyproj
import xarray as xr

from ..errors import InputError
from .scenario import NAMED_ORIGINS

__all__ = ["OriginCell", "resolve_origins"]



_GEOD = pyproj.Geod(ellps="WGS84")


_TO_GRID = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:3031", always_xy=True)


@dataclasses.dataclass(frozen=True)
class OriginCell:
    """An origin placed on its grid cell.

    Attributes
    ----------
    label : str
        Name (AP, ...) or ``"LAT,LON"`` as given.
    lat, lon : float
        Requested position, degrees.
    row, col, index : int
        Grid cell (index = row * nx + col).
    cell_lat, cell_lon : float
        Centre of the cell, degrees.
    distance : float
        Geodesic distance from the requested position to the cell centre, m.
    snapped : bool
        True when the origin was moved out of the cell that contains it.
    seeded : bool
        True when no habitable cell lay within the snap radius and the origin's own
        (uninhabitable) cell was seeded as a source population.
    """

    label: str
    lat: float
    lon: float
    row: int
    col: int
    index: int
    cell_lat: float
    cell_lon: float
    distance: float
    snapped: bool
    seeded: bool = False


def _position(lat: float, lon: float) -> str:
    return f"{abs(lat):.3f}°{'S' if lat < 0 else 'N'} {abs(lon):.3f}°{'W' if lon < 0 else 'E'}"


def resolve_origins(env: xr.Dataset, origins: Iterable[str | Sequence[float]],
                    habitable: np.ndarray, *,
                    snap_radius: float = 50.0, energy: np.ndarray | None = None,
                    threshold: float | None = None) -> list[OriginCell]:
    """Place origins on the grid: snap within *snap_radius*, else seed their own cell (SPEC §9).

    Parameters
    ----------
    env : xarray.Dataset
        Environment with ``x``, ``y`` (EPSG:3031, m), ``lon``, ``lat``, ``ocean``.
    origins : iterable
        Names of :data:`~featherstar.dispersal.scenario.NAMED_ORIGINS` or (lat, lon) pairs,
        degrees (as normalised by :class:`~featherstar.dispersal.scenario.Scenario`).
    habitable : numpy.ndarray of bool
        (ny, nx) habitable cells.
    snap_radius : float, optional
        Largest snapping distance, km (50).
    energy : numpy.ndarray, optional
        (ny, nx) seabed energy, cal m-2 d-1, quoted in the warning of a seeded origin.
    threshold : float, optional
        Habitability threshold E_living/(π·l²), cal m-2 d-1, quoted likewise.

    Returns
    -------
    list of OriginCell
        The nearest habitable cell when one lies within *snap_radius* of the position (grid
        distance); otherwise the ocean cell that contains the position, ``seeded=True``: it
        spawns larvae every year and swims only where its own food allows.

    Raises
    ------
    InputError
        For a position outside the grid, or on land with no habitable cell within the snap
        radius (the message names the nearest habitable position).

    Warns
    -----
    UserWarning
        For every origin that is moved out of its cell or seeded.
    """
    habitable = np.asarray(habitable, dtype=bool)
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    x = np.asarray(env["x"].values, dtype=float)
    y = np.asarray(env["y"].values, dtype=float)
    lon = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
    lat = np.asarray(env["lat"].transpose("y", "x").values, dtype=float)
    res = abs(x[1] - x[0])
    rows, cols = np.nonzero(habitable)
    radius = float(snap_radius) * 1000.0
    out = []
    for origin in origins:
        if isinstance(origin, str):
            label, (olat, olon) = origin, NAMED_ORIGINS[origin]
        else:
            olat, olon = (float(v) for v in origin)
            label = f"{olat:g},{olon:g}"
        where = f"origin {label} ({_position(olat, olon)})"
        px, py = _TO_GRID.transform(olon, olat)
        c_in = int(np.rint((px - x[0]) / (x[1] - x[0])))
        r_in = int(np.rint((py - y[0]) / (y[1] - y[0])))
        inside_grid = olat < 0 and 0 <= r_in < y.size and 0 <= c_in < x.size and np.all(
            np.isfinite((px, py)))
        nearest = None
        if rows.size:
            d2 = (x[cols] - px) ** 2 + (y[rows] - py) ** 2
            k = int(np.argmin(d2))
            nearest = (int(rows[k]), int(cols[k]), float(np.sqrt(d2[k])))
        hint = ""
        if nearest is not None:
            la, lo = float(lat[nearest[:2]]), float(lon[nearest[:2]])
            hint = (f"; the nearest habitable cell is at {_position(la, lo)} "
                    f"(origin {la:.3f},{lo:.3f})")
        if not inside_grid:
            raise InputError(f"{where} lies outside the model grid (EPSG:3031 square of "
                             f"±{0.5 * res * x.size / 1000:.0f} km around the South Pole)",
                             variable="origin", fix="give a southern position on the grid"
                             + hint)
        if nearest is not None and (habitable[r_in, c_in] or nearest[2] <= radius):
            r, c = (r_in, c_in) if habitable[r_in, c_in] else nearest[:2]
            seeded = False
        elif ocean[r_in, c_in]:
            r, c, seeded = r_in, c_in, True
        else:
            raise InputError(f"{where} is on land and no habitable cell lies within the snap "
                             f"radius of {snap_radius:g} km", variable="origin",
                             fix="move the origin into the ocean or raise snap_radius" + hint)
        _, _, dist = _GEOD.inv(olon, olat, lon[r, c], lat[r, c])
        moved = (r, c) != (r_in, c_in)
        cell = OriginCell(label, olat, olon, r, c, r * x.size + c, float(lat[r, c]),
                          float(lon[r, c]), float(dist), moved, seeded)
        if seeded:
            e = "" if energy is None else f"{float(np.nan_to_num(energy[r, c])):.1f}"
            t = "" if threshold is None else f"{threshold:.2f}"
            warnings.warn(
                f"{where}: no habitable cell within {snap_radius:g} km; its own cell "
                f"(row {r}, col {c}) is seeded as a source population (it spawns larvae "
                f"every year but swims only where its own food allows"
                + (f": seabed energy {e} against the threshold {t} cal m-2 d-1" if e and t
                   else "") + ")", UserWarning, stacklevel=2)
        elif moved:
            warnings.warn(
                f"{where} is not in a habitable cell; snapped to the nearest habitable cell "
                f"(row {r}, col {c}, {cell.cell_lat:.3f}°, {cell.cell_lon:.3f}°), "
                f"{dist / 1000.0:.1f} km away", UserWarning, stacklevel=2)
        out.append(cell)
    return out
