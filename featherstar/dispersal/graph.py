"""Travel model: 8-neighbour swimming and passive-drift graphs on the model grid (SPEC §9).

Every cell is a node (flat index ``row * nx + col``); edges join each ocean cell to its 8
neighbours, built vectorised over the whole grid (no Python loop over cells) and stored as
``scipy.sparse`` CSR matrices of travel times in days, ready for
:func:`scipy.sparse.csgraph.dijkstra`.

Geometry (SPEC §9, replacing the thesis's ill-posed Eq 4.102-4.104):

* edge length L = √(L_g² + Δz²), L_g the geodesic distance between the two cell centres on
  the WGS 84 ellipsoid (:class:`pyproj.Geod`), Δz the depth difference (m);
* ê = unit vector from source to target in grid axes (EPSG:3031 is conformal, so grid-axis
  directions are true directions locally); ê⊥ = ê rotated by +90°;
* the current on an edge is the mean of its two cells (grid axes, m s-1), of the surface
  layer and, when ENV.nc has ``bottom_current_x/y``, of the bottom layer: the swimmers use
  the layer their scenario names (``swim_layer``, default the surface as in the thesis), the
  larval drift always the surface (:func:`edge_currents`); the tidal vector is
  the mean of the two cells' A·(cos θ, sin θ) after aligning their signs (an axis has no sign);
* diagonal edges need at least one of the two cells beside the diagonal to be ocean (no
  squeezing between two land corners).

Swimming (the thesis's baseline rule, Sec 4.8.2, Eq 4.102-4.104, Fig 4.23, made well-posed
by SPEC §9): the animal starts anywhere on the baseline through the source cell, perpendicular
to the edge, within b/2 of the centre (b = the cell's extent along the baseline: the cell
width on axis edges, √2 × it on diagonals, i.e. b = L_g), and chooses its heading d̂. With the
ground velocity v = U_c + U_s·d̂ the edge is open iff some heading gives v·ê > 0 and a lateral
miss |v·ê⊥|·L/(v·ê) ≤ T, T = b/2 + s_tide; the travel time is the least L/(v·ê) over those
headings (:func:`baseline_rule_speed`, closed form). At U_s = 0 this is the larval drift rule;
at T = 0 the old "boat crossing a river" test |u_c| < U_s. Swimming hours per day
h = clip((π·l²·E_avl − E_living)/E_swim, 0, 24) in the source cell (Eq 4.105 with the energy
budget of SPEC §9), edge time L/(v·ê·3600·h) d; no edge where h = 0; targets must be
habitable.

Tides only widen what is reachable (SPEC §9; thesis Sec 6.4 "the tidal currents always
support the migration"): ``tides="zigzag"`` (default) adds the tidal excursion
s_tide = A/c (Eq 4.101, c = 2π/43 200 s) to the tolerance of every swim and drift edge;
``"slack"`` lets swimmers also use the along-edge tide (the best of U_c, U_c + A·ê_tide and
U_c − A·ê_tide, each with that tolerance; selective tidal-stream transport, which passive
larvae cannot do, so their drift keeps the zigzag tolerance); ``"off"`` ignores tides.

Passive drift: the same rule with U_s = 0: edge i→j iff u_a > 0 and the lateral miss
|u_c|·L/u_a ≤ b/2 + s_tide; time L/u_a.

Anisotropy of the 8-neighbour graph: a shortest path to a cell at grid offset (a, b),
a ≥ b ≥ 0, has (a − b) straight and b diagonal steps, longer than the straight line by the
factor cos θ + (√2 − 1)·sin θ (θ = atan(b/a)): 1 along the axes and diagonals, at most
sec(π/8) ≈ 1.0824 at θ = 22.5°. In still water with uniform food the front is therefore an
octagon whose speed lies between U_s·h·cos(π/8) and U_s·h per day (tested in
``tests/dispersal/test_simulate.py``).
"""

from __future__ import annotations

import dataclasses
from typing import cast, get_args

import numpy as np
import pyproj
import scipy.sparse as sp
import xarray as xr

from .._typing import ArrayLike, BoolArray, FloatArray, SwimLayer, Tides
from ..environment.contract import BOTTOM_CURRENTS, SWIM_LAYERS
from ..environment.food import is_habitable
from ..environment.tides import C_SEMIDIURNAL as TIDAL_FREQUENCY
from ..environment.tides import tidal_excursion
from ..errors import InputError

__all__ = [
    "OFFSETS",
    "SWIM_LAYERS",
    "TIDAL_FREQUENCY",
    "TIDES_MODES",
    "EdgeGeometry",
    "baseline_rule_speed",
    "check_tides",
    "drift_graph",
    "edge_currents",
    "edge_geometry",
    "edge_tolerance",
    "ground_speed",
    "habitable_cells",
    "swim_ground_speed",
    "swim_graph",
    "swim_layer_note",
    "swimming_hours",
    "tidal_excursion",
]

#: The 8 neighbour offsets (d_row, d_col); the first four are "forward", the last four their
#: reverses in the same order (OFFSETS[k + 4] == -OFFSETS[k]).
OFFSETS = ((0, 1), (1, 0), (1, 1), (1, -1), (0, -1), (-1, 0), (-1, -1), (-1, 1))
_GEOD = pyproj.Geod(ellps="WGS84")


@dataclasses.dataclass(frozen=True, eq=False)
class EdgeGeometry:
    """The 8-neighbour edges of an environment and the fields on them.

    Edges are sorted by source node, so ``src`` gives a CSR row pointer directly.

    Attributes
    ----------
    shape : tuple of int
        Grid shape (ny, nx); node index = row * nx + col.
    src, dst : numpy.ndarray of int32
        Source and target node of every edge (both ocean).
    length : numpy.ndarray
        L = √(L_g² + Δz²), m.
    width : numpy.ndarray
        Cell width across the edge direction, L_g / |step| (step 1 or √2 cells), m.
    baseline : numpy.ndarray
        b, the source cell's extent along the baseline perpendicular to the edge: the cell
        width on axis edges, √2 × it on diagonals (= L_g), m (Fig 4.23).
    ex, ey : numpy.ndarray
        Unit vector from source to target in grid axes.
    current_x, current_y : numpy.ndarray
        Mean current of the two cells along grid x, y, m s-1 (NaN treated as 0).
    tide_x, tide_y : numpy.ndarray
        Sign-aligned mean tidal vector A·ê_tide of the two cells, m s-1.
    tide_amplitude : numpy.ndarray
        Mean tidal amplitude A of the two cells, m s-1.
    bottom_current_x, bottom_current_y : numpy.ndarray or None
        Mean bottom current of the two cells along grid x, y, m s-1 (NaN treated as 0);
        None when the environment has no bottom layer. Both layers live on the same
        geometry, so one geometry serves every ``swim_layer``.
    """

    shape: tuple
    src: np.ndarray
    dst: np.ndarray
    length: np.ndarray
    width: np.ndarray
    baseline: np.ndarray
    ex: np.ndarray
    ey: np.ndarray
    current_x: np.ndarray
    current_y: np.ndarray
    tide_x: np.ndarray
    tide_y: np.ndarray
    tide_amplitude: np.ndarray
    bottom_current_x: np.ndarray | None = None
    bottom_current_y: np.ndarray | None = None

    @property
    def has_bottom(self) -> bool:
        """True when the bottom-layer currents are on the edges."""
        return self.bottom_current_x is not None and self.bottom_current_y is not None

    @property
    def n_nodes(self) -> int:
        """Number of grid cells (nodes)."""
        return int(self.shape[0] * self.shape[1])

    @property
    def n_edges(self) -> int:
        """Number of edges."""
        return int(self.src.size)

    def indptr(self, mask: np.ndarray | None = None) -> np.ndarray:
        """CSR row pointer (int32) of the edges selected by *mask* (all when None)."""
        src = self.src if mask is None else self.src[mask]
        counts = np.bincount(src, minlength=self.n_nodes)
        out = np.zeros(self.n_nodes + 1, dtype=np.int64)
        np.cumsum(counts, out=out[1:])
        if out[-1] >= np.iinfo(np.int32).max:
            return out
        return out.astype(np.int32)

    def matrix(self, weights: np.ndarray, mask: np.ndarray) -> sp.csr_matrix:
        """CSR matrix of *weights* on the edges where *mask* is True (times in days)."""
        indptr = self.indptr(mask)
        indices = self.dst[mask].astype(indptr.dtype, copy=False)
        data = np.ascontiguousarray(weights[mask], dtype=np.float64)
        return sp.csr_matrix((data, indices, indptr), shape=(self.n_nodes, self.n_nodes))


def _pair_slices(d_row: int, d_col: int, ny: int,
                 nx: int) -> tuple[tuple[slice, slice], tuple[slice, slice]]:
    """Slices (source, target) of all in-bounds cell pairs of one offset."""
    def axis(d: int, n: int) -> tuple[slice, slice]:
        if d > 0:
            return slice(0, n - d), slice(d, n)
        if d < 0:
            return slice(-d, n), slice(0, n + d)
        return slice(0, n), slice(0, n)

    rs, rt = axis(d_row, ny)
    cs, ct = axis(d_col, nx)
    return (rs, cs), (rt, ct)


def _values(env: xr.Dataset, name: str, fill: float = 0.0) -> np.ndarray:
    a = np.asarray(env[name].transpose("y", "x").values, dtype=float)
    return np.where(np.isfinite(a), a, fill)


def edge_geometry(env: xr.Dataset) -> EdgeGeometry:
    """Build the 8-neighbour edges of *env* with lengths, directions, currents and tides.

    Parameters
    ----------
    env : xarray.Dataset
        Environment (ENV.nc contract): ``ocean``, ``depth`` (m, positive down), ``lon``,
        ``lat`` (degrees), ``current_x``, ``current_y`` (m s-1, grid axes; optionally
        ``bottom_current_x``, ``bottom_current_y``), ``tidal_speed``
        (m s-1), ``tidal_axis`` (rad from grid x), on dims (y, x) with y decreasing down the
        rows (the north-up layout of :func:`featherstar.environment.grid.
        polar_stereographic_grid`).

    Returns
    -------
    EdgeGeometry
        All edges between ocean cells, sorted by source. Geodesic lengths are computed once
        per unordered pair (4 of the 8 offsets) and mirrored.

    Notes
    -----
    SPEC §9 "Graph"; the geodesic replaces the thesis's gdaltransform step (Sec 4.8.2).
    """
    ocean = np.asarray(env["ocean"].transpose("y", "x").values).astype(bool)
    ny, nx = ocean.shape
    depth = _values(env, "depth")
    lon = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
    lat = np.asarray(env["lat"].transpose("y", "x").values, dtype=float)
    ux, uy = _values(env, "current_x"), _values(env, "current_y")
    amp = np.abs(_values(env, "tidal_speed"))
    axis = _values(env, "tidal_axis")
    tx, ty = amp * np.cos(axis), amp * np.sin(axis)
    # y decreases with the row index: a step of +1 row is −y.
    ydir = -1.0 if (env["y"].size < 2 or env["y"].values[1] < env["y"].values[0]) else 1.0

    k8 = len(OFFSETS)
    valid = np.zeros((ny, nx, k8), dtype=bool)
    lgeo = np.full((ny, nx, k8), np.nan)
    for k, (dr, dc) in enumerate(OFFSETS[:4]):
        s, t = _pair_slices(dr, dc, ny, nx)
        ok = ocean[s] & ocean[t]
        if dr != 0 and dc != 0:  # diagonal: one of the two side cells must be ocean
            side_row = ocean[t[0], s[1]]          # (r + dr, c)
            side_col = ocean[s[0], t[1]]          # (r, c + dc)
            ok &= side_row | side_col
        dist = np.full(ok.shape, np.nan)
        if ok.any():
            _, _, d = _GEOD.inv(lon[s][ok], lat[s][ok], lon[t][ok], lat[t][ok])
            dist[ok] = d
        valid[s + (k,)] = ok
        lgeo[s + (k,)] = dist
        valid[t + (k + 4,)] = ok
        lgeo[t + (k + 4,)] = dist

    rows, cols, ks = np.nonzero(valid)  # C order: sorted by source node
    off = np.asarray(OFFSETS)
    drow, dcol = off[ks, 0], off[ks, 1]
    trow, tcol = rows + drow, cols + dcol
    step = np.hypot(drow, dcol)
    lg = lgeo[rows, cols, ks]
    dz = depth[trow, tcol] - depth[rows, cols]
    src = (rows * nx + cols).astype(np.int32)
    dst = (trow * nx + tcol).astype(np.int32)
    ex, ey = dcol / step, ydir * drow / step
    t1x, t1y = tx[rows, cols], ty[rows, cols]
    t2x, t2y = tx[trow, tcol], ty[trow, tcol]
    sign = np.where(t1x * t2x + t1y * t2y < 0.0, -1.0, 1.0)
    bottom = {}
    if all(name in env.variables for name in BOTTOM_CURRENTS):
        bx, by = _values(env, BOTTOM_CURRENTS[0]), _values(env, BOTTOM_CURRENTS[1])
        bottom = {"bottom_current_x": 0.5 * (bx[rows, cols] + bx[trow, tcol]),
                  "bottom_current_y": 0.5 * (by[rows, cols] + by[trow, tcol])}
    return EdgeGeometry(
        shape=(ny, nx), src=src, dst=dst,
        length=np.hypot(lg, dz), width=lg / step, baseline=lg, ex=ex, ey=ey,
        current_x=0.5 * (ux[rows, cols] + ux[trow, tcol]),
        current_y=0.5 * (uy[rows, cols] + uy[trow, tcol]),
        tide_x=0.5 * (t1x + sign * t2x), tide_y=0.5 * (t1y + sign * t2y),
        tide_amplitude=0.5 * (amp[rows, cols] + amp[trow, tcol]), **bottom,
    )


TIDES_MODES = get_args(Tides)


def baseline_rule_speed(u_along: ArrayLike, u_cross: ArrayLike, swim_speed: ArrayLike,
                        tolerance: ArrayLike, length: ArrayLike) -> FloatArray:
    """Best along-edge ground speed of the thesis's baseline rule (SPEC §9, Eq 4.102-4.104).

    The animal starts anywhere on the baseline of the source cell within *tolerance* of the
    line between the cell centres and chooses its heading d̂; its ground velocity is
    v = U_c + U_s·d̂. An edge is open iff some heading gives v·ê > 0 and a lateral miss
    |v·ê⊥|·L/(v·ê) ≤ T, i.e. v lies in the wedge |v_c| ≤ (T/L)·v_a around ê; the result is
    the largest v·ê over the circle |v − U_c| = U_s inside that wedge.

    Parameters
    ----------
    u_along, u_cross : array_like
        Current along the edge u_a = U_c·ê and across it u_c = U_c·ê⊥, m s-1.
    swim_speed : float or array_like
        Swimming speed through the water U_s ≥ 0, m s-1 (0: passive drift).
    tolerance : array_like
        Lateral tolerance T = b/2 + s_tide, m (0: hold the line between the centres).
    length : array_like
        Edge length L, m (> 0).

    Returns
    -------
    numpy.ndarray
        max v·ê over admissible headings, m s-1 (the edge time is L divided by it); NaN where
        no heading reaches the target.

    Notes
    -----
    Closed form (a linear objective over the convex set disc ∩ wedge, whose maximum lies on
    the circle): the unconstrained best heading d̂ = ê gives v = (u_a + U_s, u_c), admissible
    iff u_a + U_s > 0 and |u_c| ≤ k·(u_a + U_s), k = T/L. Otherwise the optimum lies on the
    wedge side nearer the current, v = τ·(1, ±k)/√(1 + k²): with the projection
    p = (u_a + k·|u_c|)/√(1 + k²) and the squared distance of U_c from that side
    q = (|u_c| − k·u_a)²/(1 + k²), the largest τ on the circle is
    p + √(U_s² − q), open iff U_s² ≥ q and τ > 0; then v·ê = τ/√(1 + k²). With U_s = 0 this is
    the drift rule (u_a > 0 and |u_c|·L/u_a ≤ T); with T = 0 the "boat crossing a river"
    speed u_a + √(U_s² − u_c²) for |u_c| ≤ U_s.
    """
    a = np.asarray(u_along, dtype=float)
    c = np.abs(np.asarray(u_cross, dtype=float))
    us = np.asarray(swim_speed, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.asarray(tolerance, dtype=float) / np.asarray(length, dtype=float)
        free = a + us
        open_free = (free > 0.0) & (c <= k * free)
        n = np.sqrt(1.0 + k * k)
        p = (a + k * c) / n
        disc = us * us - (c - k * a) ** 2 / (n * n)  # U_s² − squared distance to the side
        tau = p + np.sqrt(np.maximum(disc, 0.0))
        open_side = (free > 0.0) & (disc >= 0.0) & (tau > 0.0)
        return np.where(open_free, free, np.where(open_side, tau / n, np.nan))


def ground_speed(u_along: ArrayLike, u_cross: ArrayLike, swim_speed: float) -> FloatArray:
    """Ground speed holding the line between the centres, m s-1 (zero-tolerance rule).

    Parameters
    ----------
    u_along, u_cross : array_like
        Current along (u_a = U_c·ê) and across (u_c = U_c·ê⊥) the edge, m s-1.
    swim_speed : float
        Swimming speed through the water U_s, m s-1.

    Returns
    -------
    numpy.ndarray
        u_a + √(U_s² − u_c²) where |u_c| ≤ U_s and it is positive; NaN elsewhere.
        :func:`baseline_rule_speed` with zero tolerance.
    """
    return baseline_rule_speed(u_along, u_cross, swim_speed, 0.0, 1.0)


def edge_currents(geom: EdgeGeometry, currents: bool = True,
                  layer: str = "surface") -> tuple[FloatArray, FloatArray]:
    """Mean current (u_x, u_y) on every edge, m s-1; zeros when *currents* is False.

    *layer* is ``"surface"`` (``current_x/y``; the larval drift always) or ``"bottom"``
    (``bottom_current_x/y``; the swimmers of a ``swim_layer = "bottom"`` scenario).

    Raises
    ------
    InputError
        An unknown layer, or ``"bottom"`` on a geometry without the bottom layer.
    """
    if layer not in SWIM_LAYERS:
        raise InputError(f"unknown swim layer {layer!r}", variable="swim_layer",
                         fix=f"use one of {', '.join(SWIM_LAYERS)}")
    if not currents:
        zero = np.zeros_like(geom.current_x)
        return zero, zero
    if layer == "surface":
        return geom.current_x, geom.current_y
    bottom_x, bottom_y = geom.bottom_current_x, geom.bottom_current_y
    if bottom_x is None or bottom_y is None:  # not geom.has_bottom, spelled out for mypy
        raise InputError("this edge geometry has no bottom currents", variable="geometry",
                         fix="build it from an ENV.nc with bottom_current_x/y "
                             "(featherstar.dispersal.graph.edge_geometry)")
    return bottom_x, bottom_y


#: The run note when the swimmers use the surface layer because ENV.nc has no other.
NO_BOTTOM_NOTE = "swimmers use the surface current (no bottom layer in ENV.nc)"


def swim_layer_note(layer: str, has_bottom: bool) -> str:
    """One line saying which current the swimmers use (run attributes and summaries).

    Parameters
    ----------
    layer : {"surface", "bottom"}
        The scenario's ``swim_layer``.
    has_bottom : bool
        The environment carries ``bottom_current_x/y``.
    """
    if layer == "bottom":
        return ("swimmers use the bottom current (bottom_current_x/y of ENV.nc); larvae "
                "drift in the surface current")
    if not has_bottom:
        return NO_BOTTOM_NOTE
    return "swimmers use the surface current (swim_layer = surface; ENV.nc also has a " \
        "bottom layer)"


def check_tides(tides: str) -> Tides:
    """Validate a tides mode, naming the withdrawn ``"favourable"`` rule (SPEC §9)."""
    mode = str(tides).lower()
    if mode == "favourable":
        raise InputError(
            "tides = 'favourable' is withdrawn (it closed edges that are open without tides, "
            "SPEC §9 revised 2026-12-16)", variable="tides",
            fix=f"use one of {', '.join(TIDES_MODES)} (zigzag: the former tide-on default)")
    if mode not in TIDES_MODES:
        raise InputError(f"unknown tides mode {tides!r}", variable="tides",
                         fix=f"use one of {', '.join(TIDES_MODES)}")
    return cast("Tides", mode)


def edge_tolerance(geom: EdgeGeometry, tides: Tides = "zigzag") -> np.ndarray:
    """Lateral tolerance T = b/2 + s_tide of every edge, m (SPEC §9, Fig 4.23, Eq 4.101).

    b = L_g, the source cell's extent along the baseline (the cell width on axis edges, √2 ×
    it on diagonals); s_tide = A/c, the tidal excursion of the edge's mean tidal amplitude,
    for every mode but ``"off"``.
    """
    tol = 0.5 * geom.baseline
    if check_tides(tides) != "off":
        tol = tol + tidal_excursion(geom.tide_amplitude)
    return tol


def swim_ground_speed(geom: EdgeGeometry, swim_speed: float, *, currents: bool = True,
                      tides: Tides = "zigzag", layer: SwimLayer = "surface") -> np.ndarray:
    """Along-edge swimming ground speed of the baseline rule on every edge, m s-1.

    Parameters
    ----------
    geom : EdgeGeometry
        Edges of the environment.
    swim_speed : float
        U_s, m s-1.
    currents : bool, optional
        Include the mean current U_c (False: still water).
    tides : {"zigzag", "slack", "off"}, optional
        ``"zigzag"``: tolerance b/2 + A/c; ``"slack"``: the best of U_c, U_c + A·ê_tide and
        U_c − A·ê_tide, each with that tolerance; ``"off"``: U_c with tolerance b/2.
    layer : {"surface", "bottom"}, optional
        Layer whose mean current U_c the swimmers meet (:func:`edge_currents`).

    Returns
    -------
    numpy.ndarray
        v·ê per edge (:func:`baseline_rule_speed`); NaN where unreachable. Tides never
        lower it nor close an edge (the admissible set only grows).
    """
    mode = check_tides(tides)
    cx, cy = edge_currents(geom, currents, layer)
    tol = edge_tolerance(geom, mode)

    def speed(ux: FloatArray, uy: FloatArray) -> FloatArray:
        return baseline_rule_speed(ux * geom.ex + uy * geom.ey, -ux * geom.ey + uy * geom.ex,
                                   swim_speed, tol, geom.length)

    best = speed(cx, cy)
    if mode == "slack":
        best = np.fmax(best, speed(cx + geom.tide_x, cy + geom.tide_y))
        best = np.fmax(best, speed(cx - geom.tide_x, cy - geom.tide_y))
    return best


def swimming_hours(energy: ArrayLike, *, feeding_area: float, cost_of_living: float,
                   swim_cost: float) -> FloatArray:
    """Hours per day an animal can swim on the cell's food (SPEC §9, Eq 4.105).

    Parameters
    ----------
    energy : array_like
        Seabed energy E_avl, cal m-2 d-1.
    feeding_area : float
        π·l², m².
    cost_of_living : float
        E_living (metabolic + reproductive), cal d-1.
    swim_cost : float
        E_swim, cal h-1 (> 0).

    Returns
    -------
    numpy.ndarray
        h = clip((π·l²·E_avl − E_living)/E_swim, 0, 24), h d-1 (0 for NaN energy).
    """
    if swim_cost <= 0:
        raise InputError("must be positive", variable="swim_cost")
    energy = np.nan_to_num(np.asarray(energy, dtype=float), nan=0.0)
    return np.clip((feeding_area * energy - cost_of_living) / swim_cost, 0.0, 24.0)


def habitable_cells(energy: ArrayLike, ocean: ArrayLike, *, feeding_radius: float,
                    cost_of_living: float) -> BoolArray:
    """Habitable ocean cells as a bool array (SPEC §8).

    The rule of :func:`featherstar.environment.food.is_habitable`, with NaN energy not
    habitable.

    Parameters
    ----------
    energy : array_like
        Seabed energy E_avl, cal m-2 d-1.
    ocean : array_like of bool
        Ocean cells (broadcast against *energy*).
    feeding_radius : float
        Feeding radius l, m (feeding area π·l², Eq 4.105).
    cost_of_living : float
        E_living, cal d-1.

    Returns
    -------
    numpy.ndarray of bool
        True for habitable ocean cells (the broadcast shape of *energy* and *ocean*).
    """
    energy = np.nan_to_num(np.asarray(energy, dtype=float), nan=-np.inf)
    return np.asarray(ocean, dtype=bool) & np.asarray(
        is_habitable(energy, feeding_radius=feeding_radius, cost_of_living=cost_of_living))


def swim_graph(geom: EdgeGeometry, hours: np.ndarray, habitable: np.ndarray,
               ground: np.ndarray) -> sp.csr_matrix:
    """Swimming travel times between neighbours, d (SPEC §9).

    Parameters
    ----------
    geom : EdgeGeometry
        Edges of the environment.
    hours : numpy.ndarray
        Swimming hours per day h of every cell (flat or (ny, nx)), h d-1.
    habitable : numpy.ndarray of bool
        Habitable cells (flat or (ny, nx)); only habitable targets get edges.
    ground : numpy.ndarray
        Ground speed per edge from :func:`swim_ground_speed`, m s-1 (NaN: unreachable).

    Returns
    -------
    scipy.sparse.csr_matrix
        (n, n) matrix of edge times L/(g·3600·h_source), d; an edge exists only where
        h_source > 0, g is finite and the target is habitable.
    """
    h = np.asarray(hours, dtype=float).ravel()[geom.src]
    hab = np.asarray(habitable, dtype=bool).ravel()
    mask = (h > 0.0) & np.isfinite(ground) & hab[geom.dst] & hab[geom.src]
    with np.errstate(divide="ignore", invalid="ignore"):
        days = geom.length / (ground * 3600.0 * h)
    return geom.matrix(days, mask)


def drift_graph(geom: EdgeGeometry, *, currents: bool = True,
                tides: Tides = "zigzag") -> sp.csr_matrix:
    """Passive larval drift times between neighbours, d (SPEC §9).

    Parameters
    ----------
    geom : EdgeGeometry
        Edges of the environment.
    currents : bool, optional
        Use the mean current; False gives an empty graph (no passive transport).
    tides : {"zigzag", "slack", "off"}, optional
        Widen the lateral tolerance by the tidal excursion A/c (Eq 4.101) unless ``"off"``;
        larvae cannot time the along-edge tide, so ``"slack"`` drifts as ``"zigzag"``.

    Returns
    -------
    scipy.sparse.csr_matrix
        (n, n) matrix of drift times L/u_a, d, in the surface current whatever layer the
        swimmers use, on the edges with u_a > 0 and
        |u_c|·L/u_a ≤ b/2 + s_tide (:func:`baseline_rule_speed` with U_s = 0).
    """
    cx, cy = edge_currents(geom, currents)
    ua = baseline_rule_speed(cx * geom.ex + cy * geom.ey, -cx * geom.ey + cy * geom.ex, 0.0,
                             edge_tolerance(geom, tides), geom.length)
    mask = np.isfinite(ua) if currents else np.zeros(ua.shape, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        days = geom.length / ua / 86_400.0
    return geom.matrix(days, mask)
