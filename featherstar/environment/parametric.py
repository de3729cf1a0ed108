"""Parametric climatologies of the demo environment: chlorophyll, sea ice, tides, years.

The default environment (``featherstar env build --source demo``, docs/decisions.md) takes
bathymetry, currents, clouds and part of the sea-ice cover from the NOAA/PMEL climatologies of
Debian's ``ferret-datasets`` (:mod:`.demo`). Three inputs of the thesis's chain have no
counterpart there: surface chlorophyll, sea-ice thickness (and cover where COADS has no data)
and tidal constants. This module supplies them as *parametric climatologies of the project's
own*: closed formulas of latitude, longitude, depth and time whose few constants are set to the
published magnitudes named below. Everything they produce is marked ``synthetic`` in its
provenance (:data:`SYNTHETIC_TAG`). They are meant to give the right orders of magnitude and
spatial structure, not to reproduce any observed map.

Conventions
-----------
* ``t`` is the month-of-year time in months since 1 January 00:00 (mid-January = 0.5,
  mid-December = 11.5); ``year`` is the calendar year (for the interannual variation).
* Longitudes in degrees east, latitudes in degrees north (negative south), depths in m,
  positive down, NaN on land.
* All functions are vectorised and pure: arguments are NumPy or dask arrays (broadcastable;
  dask stays lazy), or Python numbers.

Formulas
--------
Chlorophyll (:class:`ChlorophyllClimatology`), mg m-3::

    Chl_sat = [c_open + c_summer·S(t; σ_open) + c_shelf·W(h)·S(t; σ_bloom)] · A(λ, year)

with the summer pulse S(t; σ) = exp(−½ (d(t, t_peak)/σ)²) (d the circular distance in months,
t_peak = 0, i.e. 1 January), the shelf weight W(h) = 1/(1 + exp((h − h_shelf)/Δh)) and the
interannual factor A of :class:`InterannualVariation`. Masked (NaN) under sea ice (cover ≥ ½):
the satellite sees no water there, and the ice algae take over (thesis Eq 4.91, Tab 4.6).
Defaults: open ocean 0.20 mg m-3 in winter to 0.35 in summer (the high-nutrient low-chlorophyll
Southern Ocean, 0.2–0.4 mg m-3: Moore & Abbott 2000; Arrigo et al. 2008), shelf blooms of
≈ 3 mg m-3 in December–January, ≈ 1 mg m-3 in November and February (Ross Sea and coastal
polynyas, 2–10 mg m-3: Arrigo & van Dijken 2003; Smith & Comiso 2008).

Sea ice (:class:`SeaIceClimatology`): the ice edge latitude moves between a summer and a
winter position with the asymmetric seasonal cycle w(t) ∈ [0, 1] (7-month advance from late
February to late September, 5-month retreat)::

    φ_edge(t, λ) = φ_summer(λ) + [φ_winter(λ) − φ_summer(λ)]·w(t) + δφ_ACW(λ, year)
    cover       = clip(½ + (φ_edge − φ)/Δφ, 0, 1)
    h_ice       = h_min + (h_max − h_min)·w(t) + h_weddell·G(λ, φ)      (m)
    h_eff       = cover · h_ice                                          (GIOMAS "heff", m)

Summer coastal polynyas open the ice next to the coast and the ice-shelf fronts, where
offshore winds keep water open and the most productive blooms of the Southern Ocean form
(37 systems, the Amundsen Sea Polynya the largest: Arrigo & van Dijken 2003)::

    cover ← cover · (1 − o · exp(−d/L_p) · S(t; σ_p))

with d the distance of the cell from land or ice shelf, o = 0.8, L_p = 100 km and the summer
pulse S of width σ_p = 1.5 months peaking on 1 January (open from about November to February).

φ_winter = −60° + 4°·g(λ; 0°E, 30°) (the Atlantic-sector bulge to 56°S), φ_summer = −74° +
10°·g(λ; 50°W, 15°) + 4°·g(λ; 100°W, 25°) (perennial ice of the western Weddell Sea to 64°S
and of the Amundsen–Bellingshausen Seas to 70°S) with g Gaussian bumps in longitude; pack ice
h_min = 0.3 m in February to h_max = 0.8 m in September (Worby et al. 2008); a Gaussian
G (σ 10° × 4°) centred on the western Weddell Sea (52°W, 69°S) whose amplitude h_weddell is
set so that the 12-month mean thickness at its centre is 2.4 m, the maximum of thesis Fig 5.20a.

Tides (:class:`TidalClimatology`): for each constituent k with share q_k of the transport
scale Q0, a depth-integrated transport along the principal axis β with ellipticity ε and a
westward-propagating phase (a Kelvin wave round Antarctica, wavenumber 1)::

    |U_k| = q_k · Q0 · h/(h + h_c)        →  u_k = |U_k|/h = q_k · Q0/(h + h_c)   (Eq 4.96)
    hc_along = |U_k| e^{−iλ},  hc_across = −i ε |U_k| e^{−iλ}

With Q0 = 30 m² s-1 and h_c = 15 m the speed is ≈ 7.5 mm s-1 over a 4 000 m deep sea,
≈ 6 cm s-1 at 500 m, ≈ 0.26 m s-1 at 100 m and up to 2 m s-1 in the shallowest cells
(thesis Sec 5.7: "from millimetres per second in the deep sea region to several metres per
second in shallow waters"). β is east–west (along the parallels) in the open sea and turns
along the isobaths where the seabed slopes (Sec 5.7: "east-west oriented as long as no
geological barrier diverts the current"): the doubled-angle blend
2β = arg[(1 − s) e^{2iβ_east} + s e^{2iβ_isobath}], s = |∇h|/(|∇h| + slope_scale).

Interannual variation (:class:`InterannualVariation`): the Antarctic Circumpolar Wave (White &
Peterson 1996), a wavenumber-2 pattern travelling eastward with a 4-year period, modulates the
chlorophyll by ±15 % and shifts the ice edge by ±1° latitude::

    a(λ, year, t) = cos(2·λ − 2π·(year + t/12 − year0)/P)
    A = 1 + amp_chl·a,   δφ_ACW = −amp_edge·a   (ice edge further north where A < 1)

References
----------
Arrigo, K. R. & van Dijken, G. L. (2003). Phytoplankton dynamics within 37 Antarctic coastal
polynya systems. J. Geophys. Res. 108(C8), 3271.
Arrigo, K. R., van Dijken, G. L. & Bushinsky, S. (2008). Primary production in the Southern
Ocean, 1997–2006. J. Geophys. Res. 113, C08004.
Moore, J. K. & Abbott, M. R. (2000). Phytoplankton chlorophyll distributions and primary
production in the Southern Ocean. J. Geophys. Res. 105(C12), 28709–28722.
Smith, W. O. & Comiso, J. C. (2008). Influence of sea ice on primary production in the
Southern Ocean: a satellite perspective. J. Geophys. Res. 113, C05S93.
White, W. B. & Peterson, R. G. (1996). An Antarctic circumpolar wave in surface pressure, wind,
temperature and sea-ice extent. Nature 380, 699–702.
Worby, A. P. et al. (2008). Thickness distribution of Antarctic sea ice. J. Geophys. Res. 113,
C05S92.
Padman, L., Fricker, H. A., Coleman, R., Howard, S. & Erofeeva, L. (2002). A new tide model
for the Antarctic ice shelves and seas. Ann. Glaciol. 34, 247–254 (magnitudes of CATS).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .._typing import ArrayLike, FloatArray

if TYPE_CHECKING:
    from typing import TypeAlias

    from dask.array import Array as DaskArray

    #: An argument of the formulas: a NumPy or dask array of floats or a Python number
    #: (broadcastable; not a list, the formulas compute on it as it is).
    FieldLike: TypeAlias = float | NDArray[np.floating] | DaskArray
    #: A result of the formulas: a NumPy array, or a lazy dask array for dask arguments.
    Field: TypeAlias = NDArray[np.floating] | DaskArray

__all__ = [
    "SYNTHETIC_TAG",
    "ChlorophyllClimatology",
    "InterannualVariation",
    "SeaIceClimatology",
    "TidalClimatology",
    "month_distance",
    "seasonal_ice_cycle",
]

#: Word put into the provenance of every parametric field.
SYNTHETIC_TAG = "synthetic"


def _gauss(x: FieldLike, centre: float, width: float) -> Field:
    return np.exp(-0.5 * ((x - centre) / width) ** 2)


def _lon_gauss(lon: FieldLike, centre: float, width: float) -> Field:
    """Gaussian bump in longitude (degrees) with the circular distance."""
    d = (lon - centre + 180.0) % 360.0 - 180.0
    return np.exp(-0.5 * (d / width) ** 2)


def month_distance(t: FieldLike, t_peak: FieldLike) -> Field:
    """Circular distance in months between month-of-year times (period 12).

    Parameters
    ----------
    t, t_peak : float, ndarray or dask array
        Months since 1 January (mid-January = 0.5).

    Returns
    -------
    numpy.ndarray or dask array
        |t − t_peak| folded into [0, 6] months.
    """
    d = (t - t_peak) % 12.0
    return np.minimum(d, 12.0 - d)


def seasonal_ice_cycle(t: FieldLike, t_min: float = 1.7, t_max: float = 8.7) -> Field:
    """Asymmetric seasonal cycle w(t) of the sea-ice extent, 0 at the minimum, 1 at the maximum.

    Parameters
    ----------
    t : float, ndarray or dask array
        Months since 1 January (mid-January = 0.5).
    t_min, t_max : float
        Times of the minimum (late February) and maximum (late September) extent, months.

    Returns
    -------
    numpy.ndarray or dask array
        w in [0, 1]: a half cosine rising over the advance (t_min → t_max, 7 months) and
        falling over the faster retreat (5 months), as the observed Antarctic cycle
        (e.g. Parkinson & Cavalieri 2012).
    """
    advance = t_max - t_min
    retreat = 12.0 - advance
    s = (t - t_min) % 12.0
    rising = 0.5 * (1.0 - np.cos(np.pi * s / advance))
    falling = 0.5 * (1.0 + np.cos(np.pi * (s - advance) / retreat))
    return np.where(s <= advance, rising, falling)


@dataclass(frozen=True)
class InterannualVariation:
    """Antarctic Circumpolar Wave modulation of the synthetic years (White & Peterson 1996).

    Attributes
    ----------
    period : float
        Period of the wave at a fixed place, years (4).
    wavenumber : int
        Zonal wavenumber (2): the pattern circles Antarctica in ``period · wavenumber`` years.
    year0 : float
        Year of phase zero (a maximum at 0°E).
    chlorophyll_amplitude : float
        Relative chlorophyll anomaly (0.15 = ±15 %).
    ice_edge_amplitude : float
        Ice-edge shift, degrees latitude (±1°; northward where chlorophyll is low).
    """

    period: float = 4.0
    wavenumber: int = 2
    year0: float = 2003.0
    chlorophyll_amplitude: float = 0.15
    ice_edge_amplitude: float = 1.0

    def phase(self, lon: FieldLike, year: FieldLike, t: FieldLike = 0.0) -> Field:
        """cos(k·λ − 2π·(year + t/12 − year0)/P), dimensionless in [−1, 1]."""
        time = year + t / 12.0 - self.year0
        return np.cos(self.wavenumber * np.deg2rad(lon) - 2.0 * np.pi * time / self.period)

    def chlorophyll_factor(self, lon: FieldLike, year: FieldLike, t: FieldLike = 0.0) -> Field:
        """Multiplicative chlorophyll anomaly A = 1 + amp·a (dimensionless)."""
        return 1.0 + self.chlorophyll_amplitude * self.phase(lon, year, t)

    def ice_edge_shift(self, lon: FieldLike, year: FieldLike, t: FieldLike = 0.0) -> Field:
        """Ice-edge shift δφ (degrees latitude; negative = further south, less ice)."""
        return -self.ice_edge_amplitude * self.phase(lon, year, t)


@dataclass(frozen=True)
class ChlorophyllClimatology:
    """Monthly surface chlorophyll (mg m-3) of the demo (see the module docstring).

    Attributes
    ----------
    open_ocean : float
        Winter open-ocean chlorophyll c_open, mg m-3 (0.20).
    open_summer : float
        Summer increase c_summer of the open ocean, mg m-3 (0.15 → 0.35 in January).
    open_width : float
        Width σ_open of the open-ocean summer pulse, months (1.5).
    shelf_bloom : float
        Peak shelf bloom c_shelf, mg m-3 (3.0).
    bloom_width : float
        Width σ_bloom of the shelf bloom, months (1.0: Dec–Jan 2.6, Nov/Feb 1 mg m-3).
    peak : float
        Time of the summer peak, months since 1 January (0 = 1 January).
    shelf_depth : float
        Depth h_shelf of the shelf-break transition, m (1000).
    shelf_transition : float
        Width Δh of the transition, m (150).
    """

    open_ocean: float = 0.20
    open_summer: float = 0.15
    open_width: float = 1.5
    shelf_bloom: float = 3.0
    bloom_width: float = 1.0
    peak: float = 0.0
    shelf_depth: float = 1000.0
    shelf_transition: float = 150.0

    def shelf_weight(self, depth: FieldLike) -> Field:
        """W(h) = 1/(1 + exp((h − h_shelf)/Δh)); 0 on land (NaN depth)."""
        arg = np.clip((depth - self.shelf_depth) / self.shelf_transition, -50.0, 50.0)
        weight = 1.0 / (1.0 + np.exp(arg))
        return np.where(np.isnan(depth), 0.0, weight)

    def __call__(self, t: FieldLike, depth: FieldLike, lon: FieldLike | None = None,
                 year: FieldLike | None = None,
                 variation: InterannualVariation | None = None) -> Field:
        """Chl_sat (mg m-3) at month-of-year time ``t``; no masking (see :meth:`masked`)."""
        pulse_open = np.exp(-0.5 * (month_distance(t, self.peak) / self.open_width) ** 2)
        pulse_bloom = np.exp(-0.5 * (month_distance(t, self.peak) / self.bloom_width) ** 2)
        chl = (self.open_ocean + self.open_summer * pulse_open
               + self.shelf_bloom * self.shelf_weight(depth) * pulse_bloom)
        if variation is not None and lon is not None and year is not None:
            chl = chl * variation.chlorophyll_factor(lon, year, t)
        return chl


@dataclass(frozen=True)
class SeaIceClimatology:
    """Parametric sea-ice cover and thickness (see the module docstring).

    Attributes
    ----------
    winter_edge, summer_edge : float
        Base ice-edge latitudes, degrees (−60, −74).
    winter_bumps, summer_bumps : tuple of (amplitude °, centre °E, width °)
        Longitudinal Gaussian bumps added to the edge latitude.
    edge_width : float
        Width Δφ of the cover transition across the edge, degrees latitude (2).
    thickness_min, thickness_max : float
        Pack-ice thickness at the minimum / maximum of the cycle, m (0.3, 0.8).
    weddell_centre : (float, float)
        (lon, lat) of the thick perennial ice of the western Weddell Sea, degrees.
    weddell_width : (float, float)
        Gaussian widths (lon, lat), degrees (10, 4).
    weddell_mean_thickness : float
        12-month mean thickness at ``weddell_centre``, m (2.4, thesis Fig 5.20a).
    t_min, t_max : float
        Times of the minimum and maximum extent, months since 1 January.
    polynya_opening : float
        Largest fraction o of the ice removed by a coastal polynya, at the coast (0.8).
    polynya_width : float
        e-folding distance L_p of the polynyas from the coast, m (100 km).
    polynya_peak, polynya_duration : float
        Peak time (months since 1 January, 0) and width σ_p (months, 1.5) of the polynya
        season.
    """

    winter_edge: float = -60.0
    summer_edge: float = -74.0
    winter_bumps: tuple = ((4.0, 0.0, 30.0),)
    summer_bumps: tuple = ((10.0, -50.0, 15.0), (4.0, -100.0, 25.0))
    edge_width: float = 2.0
    thickness_min: float = 0.3
    thickness_max: float = 0.8
    weddell_centre: tuple = (-52.0, -69.0)
    weddell_width: tuple = (10.0, 4.0)
    weddell_mean_thickness: float = 2.4
    t_min: float = 1.7
    t_max: float = 8.7
    polynya_opening: float = 0.8
    polynya_width: float = 100e3
    polynya_peak: float = 0.0
    polynya_duration: float = 1.5

    def _edge(self, base: float, bumps: Sequence[tuple[float, float, float]],
              lon: FieldLike) -> Field | float:
        out = base + 0.0 * lon
        for amp, centre, width in bumps:
            out = out + amp * _lon_gauss(lon, centre, width)
        return out

    def cycle(self, t: FieldLike) -> Field:
        """Seasonal cycle w(t) in [0, 1] (:func:`seasonal_ice_cycle`)."""
        return seasonal_ice_cycle(t, self.t_min, self.t_max)

    def edge_latitude(self, t: FieldLike, lon: FieldLike, year: FieldLike | None = None,
                      variation: InterannualVariation | None = None) -> Field:
        """Ice-edge latitude φ_edge (degrees) at time ``t`` and longitude ``lon``."""
        w = self.cycle(t)
        summer = self._edge(self.summer_edge, self.summer_bumps, lon)
        winter = self._edge(self.winter_edge, self.winter_bumps, lon)
        edge = summer + (winter - summer) * w
        if variation is not None and year is not None:
            edge = edge + variation.ice_edge_shift(lon, year, t)
        return edge

    def polynya_factor(self, t: FieldLike, coast_distance: FieldLike) -> Field:
        """Share of the ice left by coastal polynyas, 1 − o·exp(−d/L_p)·S(t; σ_p).

        Parameters
        ----------
        t : float, ndarray or dask array
            Month-of-year time, months since 1 January.
        coast_distance : float, ndarray or dask array
            Distance of the cell from land or ice shelf, m.
        """
        pulse = np.exp(-0.5 * (month_distance(t, self.polynya_peak)
                               / self.polynya_duration) ** 2)
        return 1.0 - self.polynya_opening * np.exp(-coast_distance / self.polynya_width) * pulse

    def cover(self, t: FieldLike, lon: FieldLike, lat: FieldLike, year: FieldLike | None = None,
              variation: InterannualVariation | None = None,
              coast_distance: FieldLike | None = None) -> Field:
        """Ice concentration in [0, 1]: clip(½ + (φ_edge − φ)/Δφ, 0, 1).

        Opened by coastal polynyas (:meth:`polynya_factor`) when ``coast_distance`` (m) is
        given.
        """
        edge = self.edge_latitude(t, lon, year, variation)
        cover = np.clip(0.5 + (edge - lat) / self.edge_width, 0.0, 1.0)
        if coast_distance is not None:
            cover = cover * self.polynya_factor(t, coast_distance)
        return cover

    def weddell_weight(self, lon: FieldLike, lat: FieldLike) -> Field:
        """Gaussian G(λ, φ) of the western Weddell Sea, 1 at its centre."""
        (lc, pc), (lw, pw) = self.weddell_centre, self.weddell_width
        return _lon_gauss(lon, lc, lw) * _gauss(lat, pc, pw)

    @property
    def weddell_amplitude(self) -> float:
        """h_weddell (m), the amplitude of the Weddell Sea's thick perennial ice.

        It makes the 12-month mean at the Weddell centre equal ``weddell_mean_thickness``
        (ice cover there is 1 all year).
        """
        months = np.arange(12) + 0.5
        pack = self.thickness_min + (self.thickness_max - self.thickness_min) * self.cycle(
            months)
        return float(self.weddell_mean_thickness - pack.mean())

    def thickness(self, t: FieldLike, lon: FieldLike, lat: FieldLike) -> Field:
        """Thickness of the ice itself h_ice (m), not weighted by the cover."""
        w = self.cycle(t)
        pack = self.thickness_min + (self.thickness_max - self.thickness_min) * w
        return pack + self.weddell_amplitude * self.weddell_weight(lon, lat)

    def effective_thickness(self, t: FieldLike, lon: FieldLike, lat: FieldLike,
                            year: FieldLike | None = None,
                            variation: InterannualVariation | None = None) -> Field:
        """Effective (cell-mean) thickness h_eff = cover·h_ice (m), as GIOMAS ``heff``."""
        return self.cover(t, lon, lat, year, variation) * self.thickness(t, lon, lat)


@dataclass(frozen=True)
class TidalClimatology:
    """Parametric harmonic constants of the tidal transports (see the module docstring).

    Attributes
    ----------
    transport_scale : float
        Q0, m² s-1 (30).
    shallow_depth : float
        h_c, m (15): limits the speed in the shallowest cells to Q0/h_c.
    shares : tuple of (str, float)
        Share q_k of Q0 per constituent (M2 0.40, S2 0.20, K1 0.22, O1 0.18: semi-diurnal
        dominant with strong diurnal tides, as round Antarctica, Padman et al. 2002).
    ellipticity : float
        Minor/major axis ratio ε (0.3, counter-clockwise).
    slope_scale : float
        Seabed slope (m m-1) at which the axis is half-way between east–west and along the
        isobaths (0.01).
    wavenumber : int
        Zonal wavenumber of the westward-propagating phase (1).
    """

    transport_scale: float = 30.0
    shallow_depth: float = 15.0
    shares: tuple = (("m2", 0.40), ("s2", 0.20), ("k1", 0.22), ("o1", 0.18))
    ellipticity: float = 0.3
    slope_scale: float = 0.01
    wavenumber: int = 1

    def speed_scale(self, depth: FieldLike) -> Field | float:
        """Sum over constituents of the major-axis amplitude, Q0/(h + h_c) (m s-1)."""
        return self.transport_scale / (depth + self.shallow_depth)

    def axis(self, depth: ArrayLike, dx: float, east_angle: float | FloatArray) -> FloatArray:
        """Principal axis β (rad from grid x) on a grid with square cells of ``dx`` m.

        Parameters
        ----------
        depth : array_like (y, x)
            Depth, m, NaN on land (rows with y decreasing, as the model grid).
        dx : float
            Cell size, m.
        east_angle : float or ndarray (y, x)
            Angle of local east from grid x (the grid convergence γ), rad.
        """
        h = np.nan_to_num(np.asarray(depth, float), nan=0.0)
        dh_drow, dh_dcol = np.gradient(h, dx)
        gx, gy = dh_dcol, -dh_drow  # y decreases with the row index
        slope = np.hypot(gx, gy)
        s = slope / (slope + self.slope_scale)
        iso = np.arctan2(gy, gx) + np.pi / 2.0
        zx = (1.0 - s) * np.cos(2.0 * east_angle) + s * np.cos(2.0 * iso)
        zy = (1.0 - s) * np.sin(2.0 * east_angle) + s * np.sin(2.0 * iso)
        return 0.5 * np.arctan2(zy, zx)

    def grid_transports(self, depth: ArrayLike, lon: ArrayLike, axis: ArrayLike
                        ) -> dict[str, tuple[NDArray[np.complex128], NDArray[np.complex128]]]:
        """Complex transports (U_x, U_y) per constituent in grid axes, m² s-1.

        Returns
        -------
        dict of str -> (numpy.ndarray, numpy.ndarray)
            Complex harmonic constants (pyTMD convention u = Re(hc) cos θ − Im(hc) sin θ) of
            the transports along grid x and y; NaN on land.
        """
        h = np.asarray(depth, float)
        mag = self.transport_scale * h / (h + self.shallow_depth)
        phase = np.exp(-1j * self.wavenumber * np.deg2rad(lon))
        c, s = np.cos(axis), np.sin(axis)
        out = {}
        for name, q in self.shares:
            along = q * mag * phase
            across = -1j * self.ellipticity * along
            out[name] = (along * c - across * s, along * s + across * c)
        return out
