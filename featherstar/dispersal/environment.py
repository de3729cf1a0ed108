"""Load and validate the environment of a dispersal run (the ENV.nc contract).

The engine reads an ENV.nc produced by :func:`featherstar.environment.synthetic.
synthetic_environment` or the real builder: dims ``(y, x)`` on EPSG:3031 (x, y in m), ``depth``
(m, positive down, NaN on land), ``ocean`` (bool), ``npp``, ``seabed_energy`` and
``seabed_energy_max/mean/min`` (cal m-2 d-1), ``current_x``, ``current_y`` (m s-1, grid axes),
``tidal_speed`` (m s-1), ``tidal_axis`` (rad from grid x), ``lon``, ``lat``. The cycling
productivity mode also needs the annual maps, ``seabed_energy_annual(year, y, x)`` (as written
by :func:`featherstar.environment.food.productivity_statistics`) or ``seabed_energy`` with a
``year`` dimension.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..environment.grid import GRID_CRS, check_grid
from ..errors import InputError

__all__ = [
    "REQUIRED_VARIABLES",
    "annual_energy",
    "energy_maps",
    "load_environment",
    "validate_environment",
    "validate_values",
]

#: Variables (data and coordinates) the dispersal engine reads from ENV.nc.
REQUIRED_VARIABLES = (
    "depth", "ocean", "seabed_energy", "seabed_energy_max", "seabed_energy_mean",
    "seabed_energy_min", "current_x", "current_y", "tidal_speed", "tidal_axis", "lon", "lat",
)
_FIX = "rebuild it with `featherstar env build` or `featherstar env synthetic`"

#: Physical range of every variable the engine reads: (low, high, unit, where). ``where`` is
#: "ocean" (checked on ocean cells only; land may be NaN) or "all". The bounds are generous
#: limits of the real ocean, not of the Southern Ocean: fastest currents ~2.5 m s-1 (Gulf
#: Stream, Agulhas), tidal streams up to ~5 m s-1, deepest trench ~11 km, and a seabed energy
#: flux far above any NPP (1 g C m-2 d-1 is ~1e4 cal m-2 d-1).
VALUE_RANGES = {
    "depth": (0.0, 11_000.0, "m", "ocean"),
    "current_x": (-5.0, 5.0, "m s-1", "ocean"),
    "current_y": (-5.0, 5.0, "m s-1", "ocean"),
    "tidal_speed": (0.0, 5.0, "m s-1", "ocean"),
    "tidal_axis": (-2 * np.pi, 2 * np.pi, "rad", "ocean"),
    "seabed_energy": (0.0, 1e6, "cal m-2 d-1", "ocean"),
    "seabed_energy_max": (0.0, 1e6, "cal m-2 d-1", "ocean"),
    "seabed_energy_mean": (0.0, 1e6, "cal m-2 d-1", "ocean"),
    "seabed_energy_min": (0.0, 1e6, "cal m-2 d-1", "ocean"),
    "seabed_energy_annual": (0.0, 1e6, "cal m-2 d-1", "ocean"),
    "lat": (-90.0, 90.0, "degrees_north", "all"),
    "lon": (-180.0, 360.0, "degrees_east", "all"),
}


def annual_energy(env: xr.Dataset) -> xr.DataArray | None:
    """The annual seabed-energy maps (year, y, x), cal m-2 d-1, or None when absent."""
    if "seabed_energy_annual" in env and "year" in env["seabed_energy_annual"].dims:
        return env["seabed_energy_annual"].transpose("year", "y", "x")
    if "seabed_energy" in env and "year" in env["seabed_energy"].dims:
        return env["seabed_energy"].transpose("year", "y", "x")
    return None


def validate_environment(env: xr.Dataset, source=None, *, productivity: str = "max") -> None:
    """Check that *env* satisfies the ENV.nc contract for a run.

    Parameters
    ----------
    env : xarray.Dataset
        The environment.
    source : str or path, optional
        File name for the error message.
    productivity : str, optional
        Productivity mode of the run; ``"cycle"`` requires the annual maps.

    Raises
    ------
    InputError
        One clear error naming the file, the first missing/bad variable and the fix.
    """
    if not isinstance(env, xr.Dataset):
        raise InputError(f"expected an xarray.Dataset, got {type(env).__name__}",
                         source=source, variable="env")
    missing = [v for v in REQUIRED_VARIABLES if v not in env.variables]
    if missing:
        raise InputError(f"missing variable(s) {', '.join(missing)}", source=source,
                         variable=missing[0], fix=_FIX)
    import rioxarray  # noqa: F401  (registers .rio)

    check_grid(env, source=source, crs=GRID_CRS if env.rio.crs is not None else None)
    for name in REQUIRED_VARIABLES:
        dims = env[name].dims
        if name.startswith("seabed_energy") and "year" in dims:
            dims = tuple(d for d in dims if d != "year")
        if set(dims) != {"y", "x"}:
            raise InputError(f"dims {dims} (expected (y, x))", source=source, variable=name,
                             fix=_FIX)
    if env.sizes["y"] < 2 or env.sizes["x"] < 2:
        raise InputError("grid needs at least 2 x 2 cells", source=source, variable="x")
    if productivity == "cycle" and annual_energy(env) is None:
        raise InputError("productivity mode 'cycle' needs the annual seabed-energy maps, "
                         "absent from this environment", source=source,
                         variable="seabed_energy_annual",
                         fix="build ENV.nc with the annual maps, or use --productivity max")
    validate_values(env, source)


def _first_cell(mask: np.ndarray, dims) -> str:
    index = np.unravel_index(int(np.flatnonzero(mask)[0]), mask.shape)
    return ", ".join(f"{d}={i}" for d, i in zip(dims, index, strict=True))


def validate_values(env: xr.Dataset, source=None) -> None:
    """Check the values of the variables the engine reads: finite and physically possible.

    Every variable of :data:`VALUE_RANGES` present in *env* must be finite and within its
    range on the ocean cells (``lat``, ``lon``: on every cell); ``ocean`` must be 0/1.

    Raises
    ------
    InputError
        Naming the variable, how many cells are bad, the first bad cell and its value.
    """
    ocean_raw = np.asarray(env["ocean"].transpose("y", "x").values)
    if ocean_raw.dtype != bool:
        with np.errstate(invalid="ignore"):
            bad = ~np.isin(ocean_raw, (0, 1))
        if bad.any():
            raise InputError(f"{int(bad.sum())} cells are neither 0 nor 1 (first at "
                             f"{_first_cell(bad, ('y', 'x'))}: "
                             f"{ocean_raw[bad].ravel()[0]!r})", source=source,
                             variable="ocean", fix=_FIX)
    ocean = ocean_raw.astype(bool)
    for name, (low, high, unit, where) in VALUE_RANGES.items():
        if name not in env.variables:
            continue
        da = env[name]
        order = [d for d in da.dims if d not in ("y", "x")] + ["y", "x"]
        if set(da.dims) - set(order) or not {"y", "x"} <= set(da.dims):
            continue
        da = da.transpose(*order)
        values = np.asarray(da.values)
        if values.dtype.kind not in "biuf":
            raise InputError(f"values of type {values.dtype} (expected numbers, {unit})",
                             source=source, variable=name, fix=_FIX)
        values = values.astype(float, copy=False)
        cells = np.broadcast_to(ocean, values.shape) if where == "ocean" else np.ones(
            values.shape, dtype=bool)
        n_cells = int(cells.sum())
        with np.errstate(invalid="ignore"):
            nonfinite = cells & ~np.isfinite(values)
            outside = cells & np.isfinite(values) & ((values < low) | (values > high))
        what = "ocean cells" if where == "ocean" else "cells"
        for mask, kind in ((nonfinite, "NaN or infinite"),
                           (outside, f"outside [{low:g}, {high:g}] {unit}")):
            if mask.any():
                raise InputError(
                    f"{int(mask.sum())} of {n_cells} {what} are {kind} (first at "
                    f"{_first_cell(mask, order)}: {values[mask].ravel()[0]:g})",
                    source=source, variable=name, fix=_FIX)


def load_environment(path, *, productivity: str = "max") -> xr.Dataset:
    """Open ENV.nc into memory and validate it (:func:`validate_environment`).

    Parameters
    ----------
    path : str or path
        NetCDF file.
    productivity : str, optional
        Productivity mode the run will use.

    Returns
    -------
    xarray.Dataset
        Loaded (not lazy) environment.

    Raises
    ------
    InputError
        File not found, not readable as NetCDF, or not satisfying the contract.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path, fix=_FIX)
    try:
        with xr.open_dataset(path) as ds:
            env = ds.load()
    except Exception as exc:  # corrupt or not NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read as NetCDF ({first})", source=path, fix=_FIX) from None
    validate_environment(env, source=path, productivity=productivity)
    return env


def energy_maps(env: xr.Dataset, productivity: str) -> tuple[np.ndarray, np.ndarray | None]:
    """Seabed-energy maps of a productivity mode, cal m-2 d-1.

    Parameters
    ----------
    env : xarray.Dataset
        Validated environment.
    productivity : {"max", "mean", "min", "cycle"}
        Mode (:data:`featherstar.dispersal.scenario.PRODUCTIVITY_MODES`).

    Returns
    -------
    maps : numpy.ndarray
        (n_maps, ny, nx): one map for max/mean/min, one per year for ``"cycle"``; NaN and land
        are set to 0 (not habitable).
    years : numpy.ndarray or None
        The year labels of the cycling maps (None otherwise).
    """
    ocean = np.asarray(env["ocean"].values).astype(bool)
    if productivity == "cycle":
        annual = annual_energy(env)
        if annual is None:
            validate_environment(env, productivity="cycle")
        maps = np.asarray(annual.values, dtype=float)
        years = np.asarray(annual["year"].values) if "year" in annual.coords else np.arange(
            maps.shape[0])
    else:
        maps = np.asarray(env[f"seabed_energy_{productivity}"].transpose("y", "x").values,
                          dtype=float)[None]
        years = None
    maps = np.where(np.isfinite(maps) & ocean[None], maps, 0.0)
    return maps, years
