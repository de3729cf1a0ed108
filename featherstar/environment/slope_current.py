"""Parametric Antarctic Slope Current and Antarctic Coastal Current (SPEC §8).

The default environment's background current is the surface geostrophy of the Levitus (1982)
1° climatology plus the 0–30 m Ekman drift (:mod:`.demo`). A 1° T/S climatology cannot resolve
the narrow westward jets of the Antarctic margin, and its coastal geostrophy is mostly eastward
or noise; the thesis's OSCAR 1/3° currents (Bonjean & Lagerloef 2002) do show the westward flow
along the continental slope and the coast. This module supplies it as a parametric overlay
(marked ``synthetic`` in its provenance, as the other parametric fields of :mod:`.parametric`):

* the **Antarctic Slope Current** (ASC): a Gaussian jet centred on the 1000 m isobath of the
  Antarctic continental margin, ``A_s exp(−½ (s/σ_s)²)``, s the signed distance from that
  isobath (positive offshore). Westward (counter-clockwise round the pole on the map) along
  the slope almost everywhere (Thompson et al. 2018), but absent at the shelf break of the West
  Antarctic Peninsula (WAP), where the flow is the Antarctic Circumpolar Current towards the
  north-east: there the jet is tapered to 0 in a longitude × latitude window;
* the **Antarctic Coastal Current** (AACC): a Gaussian jet along the coast,
  ``A_c exp(−½ (d/σ_c)²)``, d the distance from the Antarctic coast (land or ice shelf),
  kept everywhere, including the westward coastal current that runs from the WAP through the
  Bellingshausen into the Amundsen Sea (Schubert et al. 2021).

The direction of each jet is along its contour with the coast on the left looking downstream
(the southern-hemisphere sense of a boundary current whose light coastal water lies to the
left, i.e. westward round Antarctica): ``t = (−n_y, n_x)`` with n the offshore unit normal, the
gradient of the (Gaussian-smoothed) distance field. Where both jets overlap (narrow shelves of
East Antarctica) the vectors are added and the sum rescaled to the larger of the two speeds, so
that no cell is faster than the core speed.

Only the Antarctic margin carries the jets: the "shelf" is the connected region of land and
water shallower than the isobath that contains the pole (sub-Antarctic islands, plateaus and
seamounts have their own 1000 m isobaths and get nothing), and the coast is that of the
connected land containing the pole.

Defaults (argued in docs/decisions.md): core speeds 0.06 m s-1 for both jets, Gaussian widths
σ_s = 30 km and σ_c = 20 km — what a 16-year mean of a 1/3° product shows, not the 0.2–0.3
m s-1 instantaneous cores of the literature; WAP window 57–80°W (full 59–78°W) north of 69°S
(1° ramp), where the ETOPO5 1000 m isobath of the WAP shelf break lies (62–78°W between 62 and
69°S) and the western Weddell's (54°W) stays outside.

References
----------
Thompson, A. F., Stewart, A. L., Spence, P. & Heywood, K. J. (2018). The Antarctic Slope
Current in a changing climate. Rev. Geophys. 56, 741–770.
Schubert, R., Thompson, A. F., Speer, K., Schulze Chretien, L. & Bebieva, Y. (2021). The
Antarctic Coastal Current in the Bellingshausen Sea. The Cryosphere 15, 4179–4199.
Bonjean, F. & Lagerloef, G. S. E. (2002). Diagnostic model and analysis of the surface currents
in the tropical Pacific Ocean. J. Phys. Oceanogr. 32, 2938–2954 (OSCAR).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._typing import ArrayLike, BoolArray, FloatArray
from ..errors import InputError

__all__ = ["AntarcticSlopeCurrent", "antarctic_margin", "raised_cosine_step",
           "shelf_band_weight"]


def raised_cosine_step(value: ArrayLike, start: float, end: float) -> FloatArray:
    """Smooth step from 0 at ``start`` to 1 at ``end`` (either order), ½(1 − cos πt).

    Parameters
    ----------
    value : array_like
        Coordinate (e.g. longitude or latitude) [any unit].
    start, end : float
        Where the step is 0 and 1 [same unit]; equal values give a hard step at that value.

    Returns
    -------
    numpy.ndarray
        Weight in [0, 1].
    """
    value = np.asarray(value, float)
    if end == start:
        return (value >= end).astype(float) if end >= start else (value <= end).astype(float)
    t = np.clip((value - start) / (end - start), 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * t))


def shelf_band_weight(isobath_distance: ArrayLike, inner: float = 60e3,
                      outer: float = 120e3) -> FloatArray:
    """Weight of the Antarctic shelf-and-slope band, from 1 on the shelf to 0 offshore.

    1 on the shelf and to ``inner`` offshore of the isobath, falling (raised cosine) to 0 at
    ``outer``.

    Parameters
    ----------
    isobath_distance : array_like
        Signed distance from the margin's isobath, positive offshore [m]
        (:meth:`AntarcticSlopeCurrent.jets`).
    inner, outer : float
        Offshore distances where the weight starts to fall and reaches 0 [m] (60 and 120 km:
        2 and 4 σ of the default slope jet).

    Returns
    -------
    numpy.ndarray
        Weight in [0, 1].
    """
    return raised_cosine_step(isobath_distance, outer, inner)


def _pole_index(x: ArrayLike, y: ArrayLike) -> tuple[int, int]:
    return int(np.argmin(np.abs(np.asarray(y, float)))), int(np.argmin(np.abs(np.asarray(x,
                                                                                      float))))


def antarctic_margin(depth: ArrayLike, x: ArrayLike, y: ArrayLike,
                     isobath: float = 1000.0) -> tuple[BoolArray, BoolArray]:
    """The Antarctic continent and its shelf on an EPSG:3031 grid.

    Parameters
    ----------
    depth : array_like (y, x)
        Depth [m, positive down], NaN (or ≤ 0) on land and ice shelves.
    x, y : array_like
        Cell-centre coordinates [m]; the pole is at (0, 0).
    isobath : float
        Depth of the shelf edge [m] (1000).

    Returns
    -------
    continent : numpy.ndarray of bool (y, x)
        Land connected to the cell nearest the pole (empty when that cell is ocean).
    shelf : numpy.ndarray of bool (y, x)
        Land or water shallower than ``isobath`` connected to the cell nearest the pole
        (4-connectivity: a diagonal touch does not join two regions).
    """
    from scipy.ndimage import label

    d = np.asarray(depth, float)
    land = ~(np.isfinite(d) & (d > 0))
    j, i = _pole_index(x, y)
    lab, _ = label(land)
    continent = (lab == lab[j, i]) if land[j, i] else np.zeros_like(land)
    lab, _ = label(land | (d < isobath))
    shelf = (lab == lab[j, i]) if lab[j, i] > 0 else np.zeros_like(land)
    return continent, shelf


def _along_contour(distance: FloatArray, x: FloatArray, y: FloatArray,
                   smooth: float) -> tuple[FloatArray, FloatArray]:
    """Unit vector along the contours of ``distance`` with its increase to the right.

    That is, the lower values (the coast) on the left: t = (−n_y, n_x),
    n = ∇distance/|∇distance|, after a Gaussian smoothing of width *smooth* [m] (none at 0).
    """
    from scipy.ndimage import gaussian_filter

    res = abs(float(x[1] - x[0]))
    f = gaussian_filter(distance, smooth / res, mode="nearest") if smooth > 0 else distance
    gy, gx = np.gradient(f, np.asarray(y, float), np.asarray(x, float))
    norm = np.hypot(gx, gy)
    nx = np.divide(gx, norm, out=np.zeros_like(gx), where=norm > 0)
    ny = np.divide(gy, norm, out=np.zeros_like(gy), where=norm > 0)
    return -ny, nx


@dataclass(frozen=True)
class AntarcticSlopeCurrent:
    """Parameters of the parametric ASC + coastal current (see the module docstring).

    Attributes
    ----------
    slope_speed : float
        Core speed of the slope jet A_s [m s-1] (0.06; 0 switches it off).
    slope_width : float
        Gaussian σ_s of the slope jet across the isobath [m] (30 km).
    isobath : float
        Depth of the slope jet's axis [m] (1000).
    coastal_speed : float
        Core speed of the coastal jet A_c [m s-1] (0.06; 0 switches it off).
    coastal_width : float
        Gaussian σ_c of the coastal jet from the coast [m] (20 km).
    wap_lon : (float, float)
        Longitudes [degrees east] between which the slope jet is absent at the WAP
        (−78, −59); it returns over ``wap_lon_ramp`` degrees outside them.
    wap_lon_ramp : float
        Width of the longitude ramps [degrees] (2).
    wap_south : float
        Southern limit of the WAP window [degrees north] (−69): the jet is absent north of
        ``wap_south + wap_lat_ramp / 2`` and present south of ``wap_south − wap_lat_ramp / 2``.
    wap_lat_ramp : float
        Width of the latitude ramp [degrees] (1).
    """

    slope_speed: float = 0.06
    slope_width: float = 30e3
    isobath: float = 1000.0
    coastal_speed: float = 0.06
    coastal_width: float = 20e3
    wap_lon: tuple = (-78.0, -59.0)
    wap_lon_ramp: float = 2.0
    wap_south: float = -69.0
    wap_lat_ramp: float = 1.0

    def __post_init__(self) -> None:
        for name in ("slope_speed", "coastal_speed"):
            if not getattr(self, name) >= 0:
                raise InputError(f"{name} must be >= 0, got {getattr(self, name)}",
                                 variable=name, fix="pass a core speed in m s-1")
        for name in ("slope_width", "coastal_width"):
            if not getattr(self, name) > 0:
                raise InputError(f"{name} must be > 0, got {getattr(self, name)}",
                                 variable=name, fix="pass a jet width in m")

    def wap_weight(self, lon: ArrayLike, lat: ArrayLike) -> FloatArray:
        """Factor of the slope jet, 0 at the WAP shelf break, 1 elsewhere.

        Parameters
        ----------
        lon, lat : array_like
            Longitude [degrees east, −180…180 or 0…360] and latitude [degrees north].

        Returns
        -------
        numpy.ndarray
            ``1 − L(lon)·P(lat)``, L and P raised-cosine windows (see the attributes).
        """
        lon = (np.asarray(lon, float) + 180.0) % 360.0 - 180.0
        west, east = self.wap_lon
        r = self.wap_lon_ramp
        inside_lon = (raised_cosine_step(lon, west - r, west)
                      * raised_cosine_step(lon, east + r, east))
        half = 0.5 * self.wap_lat_ramp
        north = raised_cosine_step(lat, self.wap_south - half, self.wap_south + half)
        return 1.0 - inside_lon * north

    def jets(self, depth: ArrayLike, x: ArrayLike, y: ArrayLike, lon: ArrayLike,
             lat: ArrayLike) -> dict[str, FloatArray]:
        """Speeds and directions of the two jets on a grid.

        Parameters
        ----------
        depth : array_like (y, x)
            Depth [m, positive down], NaN on land and ice shelves.
        x, y : array_like
            EPSG:3031 cell-centre coordinates [m] (square cells).
        lon, lat : array_like (y, x)
            Cell-centre longitude and latitude [degrees].

        Returns
        -------
        dict of numpy.ndarray (y, x)
            ``slope_speed``, ``coastal_speed`` [m s-1]; ``slope_tx``, ``slope_ty``,
            ``coastal_tx``, ``coastal_ty`` (unit vectors in grid axes);
            ``isobath_distance`` (signed, positive offshore) and ``coast_distance`` [m] of the
            cell centres from the isobath and the coast, taken on the cell edges (a cell next
            to them is half a cell away).
        """
        from scipy.ndimage import distance_transform_edt

        x, y = np.asarray(x, float), np.asarray(y, float)
        res = abs(float(x[1] - x[0]))
        continent, shelf = antarctic_margin(depth, x, y, self.isobath)
        shape = continent.shape
        if shelf.any() and not shelf.all():
            # distances between cell centres, less half a cell: the isobath and the coast
            # lie on the cell edges, so the nearest cells are half a cell from them
            out, inside = distance_transform_edt(~shelf), distance_transform_edt(shelf)
            s = (np.maximum(out - 0.5, 0.0) - np.maximum(inside - 0.5, 0.0)) * res
            s_tx, s_ty = _along_contour(s, x, y, 0.5 * self.slope_width)
            slope = (self.slope_speed * np.exp(-0.5 * (s / self.slope_width) ** 2)
                     * self.wap_weight(lon, lat))
        else:
            s = np.full(shape, np.inf)
            s_tx = s_ty = slope = np.zeros(shape)
        if continent.any() and not continent.all():
            d = np.maximum(distance_transform_edt(~continent) - 0.5, 0.0) * res
            c_tx, c_ty = _along_contour(d, x, y, 0.5 * self.coastal_width)
            coastal = self.coastal_speed * np.exp(-0.5 * (d / self.coastal_width) ** 2)
        else:
            d = np.full(shape, np.inf)
            c_tx = c_ty = coastal = np.zeros(shape)
        ocean = np.isfinite(np.asarray(depth, float)) & (np.asarray(depth, float) > 0)
        return {"slope_speed": np.where(ocean, slope, 0.0),
                "coastal_speed": np.where(ocean, coastal, 0.0),
                "slope_tx": s_tx, "slope_ty": s_ty, "coastal_tx": c_tx, "coastal_ty": c_ty,
                "isobath_distance": s, "coast_distance": d}

    def grid_velocity(self, depth: ArrayLike, x: ArrayLike, y: ArrayLike, lon: ArrayLike,
                      lat: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The overlay current in grid axes.

        Parameters
        ----------
        depth, x, y, lon, lat
            As in :meth:`jets`.

        Returns
        -------
        u_x, u_y : numpy.ndarray (y, x)
            Velocity along grid x and y [m s-1]: the sum of the two jets rescaled to the
            larger of their speeds; 0 on land and far from the Antarctic margin.
        """
        j = self.jets(depth, x, y, lon, lat)
        ux = j["slope_speed"] * j["slope_tx"] + j["coastal_speed"] * j["coastal_tx"]
        uy = j["slope_speed"] * j["slope_ty"] + j["coastal_speed"] * j["coastal_ty"]
        speed = np.maximum(j["slope_speed"], j["coastal_speed"])
        norm = np.hypot(ux, uy)
        scale = np.divide(speed, norm, out=np.zeros_like(norm), where=norm > 1e-12 * (
            speed + 1e-30))
        return ux * scale, uy * scale

    def __str__(self) -> str:
        return (f"AntarcticSlopeCurrent(slope {self.slope_speed:g} m/s, sigma "
                f"{self.slope_width / 1e3:g} km on the {self.isobath:g} m isobath; coastal "
                f"{self.coastal_speed:g} m/s, sigma {self.coastal_width / 1e3:g} km; absent at "
                f"the WAP shelf break {self.wap_lon[0]:g}..{self.wap_lon[1]:g} E (ramp "
                f"{self.wap_lon_ramp:g} deg) north of {self.wap_south:g} N)")
