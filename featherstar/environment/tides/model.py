"""Tidal fields from a tide model (CATS2008 through pyTMD) interpolated to the grid.

See :mod:`featherstar.environment.tides` for the method and conventions.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any, cast

import numpy as np
import xarray as xr

from ...errors import InputError
from .fields import (
    _constituent_names,
    tidal_fields,
)


# --------------------------------------------------------------------------------------------
# From a tide model
# --------------------------------------------------------------------------------------------
def _model_transports(model: object) -> tuple[xr.Dataset, xr.Dataset]:
    """(U, V) pyTMD Datasets from a pyTMD model object, a DataTree, a mapping or a pair."""
    try:
        import pyTMD.io
        is_model = isinstance(model, pyTMD.io.model)
    except ImportError:  # pragma: no cover - pyTMD is a dependency
        is_model = False
    if is_model:
        try:
            with warnings.catch_warnings():  # pyTMD writes its CRS as a PROJ dict
                warnings.filterwarnings("ignore", "You will likely lose", UserWarning)
                # pyTMD is untyped: the isinstance above cannot narrow *model*
                return (model.open_dataset(group="U"),  # type: ignore[attr-defined]
                        model.open_dataset(group="V"))  # type: ignore[attr-defined]
        except (FileNotFoundError, OSError) as exc:
            raise InputError(f"cannot open the tide model files: {exc}",
                             source=getattr(model, "directory", None), variable="U",
                             fix="download CATS2008 (featherstar data fetch cats2008)") from exc
    if isinstance(model, tuple | list) and len(model) == 2:
        return model[0], model[1]
    getter = model.get if hasattr(model, "get") else None
    if getter is not None:
        mapping = cast("Mapping[str, Any]", model)  # has .get: a mapping or a DataTree
        for ku, kv in (("U", "V"), ("u", "v")):
            if ku in mapping and kv in mapping:
                a, b = mapping[ku], mapping[kv]
                a = a.to_dataset() if hasattr(a, "to_dataset") else a
                b = b.to_dataset() if hasattr(b, "to_dataset") else b
                return a, b
    raise InputError(f"cannot read tidal transports from a {type(model).__name__}",
                     variable="model",
                     fix="pass pyTMD.io.model(...).from_database('CATS2008') or (U, V) Datasets")


def _interp_to_grid(ds: xr.Dataset, grid: xr.Dataset, extrapolate: bool,
                    cutoff: float) -> xr.Dataset:
    """Interpolate a pyTMD constants Dataset (in its own ``crs``) to the EPSG:3031 grid."""
    names = _constituent_names(ds, "tide model")
    xx, yy = np.meshgrid(grid["x"].values, grid["y"].values)
    with warnings.catch_warnings():  # pyTMD round-trips the CRS through a PROJ string
        warnings.filterwarnings("ignore", "You will likely lose", UserWarning)
        X, Y = ds.tmd.coords_as(xx.ravel(), yy.ravel(), crs=3031, type="trajectory")
        pts = ds[names].tmd.interp(X, Y, extrapolate=extrapolate, cutoff=cutoff)
    coords = {"y": grid["y"], "x": grid["x"]}
    return xr.Dataset(
        {n: xr.DataArray(np.asarray(pts[n].values).reshape(xx.shape), dims=("y", "x"),
                         coords=coords, attrs=ds[n].attrs) for n in names},
        attrs=ds.attrs)


def tidal_fields_from_model(model: object, grid: xr.Dataset, *, depth: xr.DataArray | None = None,
                            extrapolate: bool = True,
                            cutoff: float = 10.0, **kwargs: Any) -> xr.Dataset:
    """``tidal_speed`` and ``tidal_axis`` on the grid from a tide model (CATS2008).

    Parameters
    ----------
    model : pyTMD.io.model, xarray.DataTree, mapping or (U, V) tuple
        The tide model: what ``readers.cats2008.cats2008_model(directory)`` returns, or
        ``pyTMD.io.model(directory).from_database("CATS2008")`` (OTIS binaries, Egbert &
        Erofeeva 2002; CATS2008, Padman et al. 2008) or ``"CATS2008-v2023"`` (TMD3 NetCDF), or
        transports ``U``, ``V`` [m^2 s-1] as pyTMD Datasets on the model's own grid (with its
        ``crs`` attribute) or already on ``grid``.
    grid : xarray.Dataset
        The EPSG:3031 grid with coordinates ``x``, ``y`` [m], ``depth`` [m, positive down] and
        (optionally) ``grid_convergence`` [rad], as from
        :func:`featherstar.environment.grid.polar_stereographic_grid` plus bathymetry.
    depth : xarray.DataArray, optional
        Depth [m] to divide by instead of ``grid["depth"]``.
    extrapolate : bool
        Fill ocean cells outside the model's wet area from the nearest model cells (pyTMD).
    cutoff : float
        Maximum extrapolation distance [km].
    **kwargs
        Passed to :func:`tidal_fields` (``times``, ``infer_minor``, ``chunk_cells`` ...);
        ``corrections`` defaults to the model's own scheme.

    Returns
    -------
    xarray.Dataset
        ``tidal_speed`` [m s-1], ``tidal_axis`` [rad from grid x] and the other variables of
        :func:`tidal_fields`.
    """
    if depth is None:
        if "depth" not in grid:
            raise InputError("grid has no 'depth' variable", variable="depth",
                             fix="pass depth= or build the grid with bathymetry")
        depth = grid["depth"]
    tu, tv = _model_transports(model)
    kwargs.setdefault("corrections", getattr(model, "corrections", None) or "OTIS")
    on_grid = all(
        c in tu.coords and tu[c].size == grid[c].size
        and np.allclose(tu[c].values, grid[c].values, rtol=0, atol=1e-3) for c in ("x", "y"))
    if not on_grid:
        tu, tv = (_interp_to_grid(ds, grid, extrapolate, cutoff) for ds in (tu, tv))
    conv = grid if "grid_convergence" in grid else None
    return tidal_fields(tu, tv, depth, convergence=conv, **kwargs)
