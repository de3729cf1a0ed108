"""No flow into the coast: the onshore component of the mean current removed next to land.

Also the distance from the coast. The method is SPEC §8 "No flow into the coast"; the choice of
the weight is recorded in docs/decisions.md (Default environment, "No flow into the coast").
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, FloatArray
from .mean import convergence_on, speed_and_direction

#: Distance from the coast, in cells, within which the onshore component is fully removed.
COASTAL_FULL_CELLS = 1.5
#: Default e-folding distance of the coastal weight beyond the fully blocked band [m].
COASTAL_WIDTH = 25e3


def coastal_boundary_weight(coast_distance: ArrayLike, full_distance: float,
                            width: float = COASTAL_WIDTH) -> FloatArray:
    """Weight of the no-normal-flow condition: 1 next to the coast, decaying offshore.

    ``w(d) = 1`` for ``d <= full_distance`` and ``exp(-(d - full_distance)/width)`` beyond
    (continuous at ``full_distance``). The onshore component is removed completely in the
    first 1.5 cells from the coast, so no current carries water (or larvae) onto land from a
    coastal cell; the exponential tail lets the condition relax over a few tens of kilometres
    instead of switching off at one cell edge (docs/decisions.md, "No flow into the coast").

    Parameters
    ----------
    coast_distance : array_like
        Distance from the nearest land or ice-shelf cell [m] (NaN or inf: far from any coast).
    full_distance : float
        Distance up to which the weight is 1 [m] (1.5 cells by default in
        :func:`coastal_no_normal_flow`).
    width : float
        e-folding distance of the decay beyond ``full_distance`` [m]; 0 gives a step.

    Returns
    -------
    numpy.ndarray
        Weight in [0, 1], 0 where the distance is not finite.
    """
    d = np.asarray(coast_distance, dtype=float)
    excess = np.maximum(np.where(np.isfinite(d), d, np.inf) - float(full_distance), 0.0)
    if width <= 0:
        return (excess == 0.0).astype(float)
    return np.exp(-excess / float(width))


def coastal_no_normal_flow(u_x: ArrayLike, u_y: ArrayLike, coast_distance: ArrayLike,
                           x: ArrayLike, y: ArrayLike, *, width: float = COASTAL_WIDTH,
                           full_cells: float = COASTAL_FULL_CELLS
                           ) -> tuple[FloatArray, FloatArray]:
    """Remove the onshore component of a surface current next to the coast.

    The kinematic boundary condition of a coast: water cannot flow into land (SPEC §8, "no flow
    into the coast"). A surface field built from open-ocean physics (geostrophy plus Ekman drift
    under easterly coastal winds, which points onshore) or interpolated from a coarser product
    (OSCAR's 1/3° cells straddle the coast) violates it in the cells next to the coast; there
    the onshore part is removed, ``u <- u - w(d) min(u . n, 0) n``, with n the offshore unit
    normal (the gradient of the distance from the coast) and w the weight of
    :func:`coastal_boundary_weight`: 1 in the first ``full_cells`` cells from the coast, then
    ``exp(-(d - d_full)/width)``. The along-shore and offshore components are kept. This is the
    one place where the coastal treatment is decided; the default and the real-data builds both
    call it (through :func:`with_coastal_boundary`).

    Parameters
    ----------
    u_x, u_y : ndarray (y, x)
        Current along grid x and y [m s-1], NaN on land.
    coast_distance : ndarray (y, x)
        Distance of each ocean cell from land or ice shelf [m] (0 on land, inf or NaN when the
        grid has no land).
    x, y : ndarray
        Cell-centre coordinates [m] (either order; square cells).
    width : float
        e-folding distance of the weight beyond the fully blocked band [m] (25 km).
    full_cells : float
        Width of the fully blocked band, in cells (1.5: the cells sharing an edge or a corner
        with land, whose centres lie 1 and sqrt(2) cells from it).

    Returns
    -------
    u_x, u_y : ndarray (y, x)
        The current with no onshore component within ``full_cells`` of the coast [m s-1].

    References
    ----------
    docs/decisions.md ("No flow into the coast"); Pedlosky, J. (1987). Geophysical Fluid
    Dynamics, 2nd ed., Springer (kinematic boundary condition at a wall).
    """
    d = np.asarray(coast_distance, dtype=float)
    finite = np.isfinite(d)
    if not finite.any():
        return np.asarray(u_x, float), np.asarray(u_y, float)
    d_finite = np.where(finite, d, np.nanmax(np.where(finite, d, 0.0)))
    x, y = np.asarray(x, float), np.asarray(y, float)
    gy, gx = np.gradient(d_finite, y, x)
    norm = np.hypot(gx, gy)
    nx = np.divide(gx, norm, out=np.zeros_like(gx), where=norm > 0)
    ny = np.divide(gy, norm, out=np.zeros_like(gy), where=norm > 0)
    ux, uy = np.asarray(u_x, float), np.asarray(u_y, float)
    onshore = np.minimum(ux * nx + uy * ny, 0.0)
    w = coastal_boundary_weight(d, full_cells * abs(x[1] - x[0]), width)
    return ux - w * onshore * nx, uy - w * onshore * ny


def with_coastal_boundary(currents: xr.Dataset, coast_distance: ArrayLike, *,
                          convergence: xr.Dataset | xr.DataArray | None = None,
                          width: float = COASTAL_WIDTH,
                          full_cells: float = COASTAL_FULL_CELLS) -> xr.Dataset:
    """Currents on the grid with no flow into the coast (:func:`coastal_no_normal_flow`).

    Parameters
    ----------
    currents : xarray.Dataset
        Output of :func:`currents_on_grid`: ``current_x``, ``current_y`` [m s-1] (y, x) and
        ``grid_convergence`` or coordinates to compute it.
    coast_distance : array_like (y, x)
        Distance from land or ice shelf [m] (see :func:`coast_distance_of`).
    width : float
        e-folding distance beyond the fully blocked band [m].
    full_cells : float
        Width of the fully blocked band, in cells.

    Returns
    -------
    xarray.Dataset
        A copy with ``current_x``, ``current_y``, ``current_speed``, ``current_direction``,
        ``current_bearing`` recomputed and the treatment recorded in their provenance.
    """
    ux, uy = coastal_no_normal_flow(currents["current_x"].values, currents["current_y"].values,
                                    coast_distance, currents["x"].values, currents["y"].values,
                                    width=width, full_cells=full_cells)
    gamma = np.asarray(convergence_on(currents, convergence).values, float)
    speed, direction, bearing = speed_and_direction(ux, uy, gamma)
    note = (f"; onshore component removed next to the coast (no normal flow: fully within "
            f"{full_cells:g} cells, then exp(-(d - d_full)/{width / 1e3:g} km); "
            "currents.coastal_no_normal_flow)")
    out = currents.copy()
    for name, values in (("current_x", ux), ("current_y", uy), ("current_speed", speed),
                         ("current_direction", direction), ("current_bearing", bearing)):
        if name not in out:
            continue
        attrs = dict(out[name].attrs)
        attrs["provenance"] = attrs.get("provenance", "") + note
        out[name] = out[name].copy(data=values)
        out[name].attrs = attrs
    out.attrs["provenance"] = out.attrs.get("provenance", "") + note
    return out


def coast_distance_of(ocean: ArrayLike, resolution: float) -> np.ndarray:
    """Distance of every ocean cell from the nearest non-ocean cell [m] (0 on land).

    Euclidean distance transform of the ocean mask (``scipy.ndimage.distance_transform_edt``)
    in grid metres: a cell sharing an edge with land is 1 cell away, one sharing only a corner
    sqrt(2) cells.

    Parameters
    ----------
    ocean : array_like of bool (y, x)
        Ocean mask (False on land and ice shelves).
    resolution : float
        Cell size [m].

    Returns
    -------
    numpy.ndarray
        Distance [m]; inf everywhere when the grid has no land.
    """
    from scipy.ndimage import distance_transform_edt

    ocean = np.asarray(ocean, bool)
    if ocean.all():
        return np.full(ocean.shape, np.inf)
    return distance_transform_edt(ocean) * float(resolution)
