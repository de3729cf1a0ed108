"""The ENV.nc contract: the one place that says what an environment holds.

Builders (:mod:`.builder`, :func:`.synthetic.synthetic_environment`) produce it; the
dispersal engine consumes it; nobody else re-lists its variables. :data:`VARIABLES` is the
table — name, units, dims, the physical range checked on ocean cells (or on every cell), whether
every ENV.nc must hold it, whether the dispersal engine reads it and which productivity modes
need it — and the functions open (:func:`open_environment`), validate
(:func:`validate_environment`, values, not only names), describe (:func:`environment_info`,
``featherstar env info``) and write it (:func:`write_environment`, with its encoding, atomic).

Dims ``(y, x)`` on EPSG:3031 (x, y in m); ``depth`` m positive down, NaN on land; ``ocean``
bool; ``npp`` g_C m-2 d-1; ``seabed_energy`` and ``seabed_energy_max/mean/min``
cal m-2 d-1; ``current_x``, ``current_y`` m s-1 in grid axes; ``tidal_speed`` m s-1,
``tidal_axis`` rad from grid x; ``lon``, ``lat``. Optional: ``bottom_current_x``,
``bottom_current_y`` (m s-1, grid axes), the mean current of the layer the adults swim in
(the deepest valid level above the seabed of a reanalysis; :data:`SWIM_LAYERS`), always as a
pair and validated like ``current_x/y`` when present. The cycling productivity mode also needs the
annual maps, ``seabed_energy_annual(year, y, x)`` (as :func:`.food.productivity_statistics`
writes them) or ``seabed_energy`` with a ``year`` dimension.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import get_args

import numpy as np
import xarray as xr

from .._typing import BoolArray, FloatArray, PathLike, SwimLayer
from ..errors import InputError
from ..io import critical_section
from .food import habitability_threshold
from .grid import GRID_CRS, check_grid

__all__ = [
    "BOTTOM_CURRENTS",
    "DISPERSAL_VARIABLES",
    "ENV_REQUIRED_VARIABLES",
    "SWIM_LAYERS",
    "VALUE_RANGES",
    "VARIABLES",
    "Variable",
    "annual_energy",
    "check_swim_layer",
    "has_bottom_currents",
    "environment_encoding",
    "environment_info",
    "environment_years",
    "load_environment",
    "open_environment",
    "require_variables",
    "validate_environment",
    "validate_values",
    "write_environment",
]

_FIX = "rebuild it with `featherstar env build` or `featherstar env synthetic`"


@dataclass(frozen=True)
class Variable:
    """One variable of ENV.nc.

    Attributes
    ----------
    name, units, long_name : str
    dims : tuple of str
        Spatial dims (an optional leading ``year`` is allowed for the energy maps).
    low, high : float or None
        Physical range, checked by :func:`validate_values` (None: not checked). The bounds are
        generous limits of the real ocean, not of the Southern Ocean: fastest currents
        ~2.5 m s-1 (Gulf Stream, Agulhas), tidal streams up to ~5 m s-1, deepest trench
        ~11 km, and a seabed energy flux far above any NPP (1 g C m-2 d-1 is ~1e4
        cal m-2 d-1).
    where : {"ocean", "all"}
        Cells the range is checked on (land may be NaN).
    required : bool
        Every ENV.nc holds it (written as float64; other floats are float32).
    dispersal : bool
        Read by the dispersal engine (checked by :func:`validate_environment`).
    modes : tuple of str
        Productivity modes that need it although it is optional.
    """

    name: str
    units: str
    long_name: str
    dims: tuple = ("y", "x")
    low: float | None = None
    high: float | None = None
    where: str = "ocean"
    required: bool = True
    dispersal: bool = True
    modes: tuple = ()


_ENERGY = (0.0, 1e6)
#: The table of the contract.
VARIABLES = (
    Variable("depth", "m", "depth of the seabed (positive down, NaN on land)",
             low=0.0, high=11_000.0),
    Variable("ocean", "1", "ocean cell (not land)"),
    Variable("npp", "g m-2 d-1", "net primary production", dispersal=False),
    Variable("seabed_energy", "cal m-2 d-1", "energy reaching the seabed", low=_ENERGY[0],
             high=_ENERGY[1]),
    *(Variable(f"seabed_energy_{s}", "cal m-2 d-1", f"{s} year of the seabed energy",
               low=_ENERGY[0], high=_ENERGY[1]) for s in ("max", "mean", "min")),
    Variable("seabed_energy_annual", "cal m-2 d-1", "annual mean seabed energy",
             dims=("year", "y", "x"), low=_ENERGY[0], high=_ENERGY[1], required=False,
             dispersal=False, modes=("cycle", "leanest", "richest")),
    Variable("current_x", "m s-1", "mean surface current along grid x", low=-5.0, high=5.0),
    Variable("current_y", "m s-1", "mean surface current along grid y", low=-5.0, high=5.0),
    Variable("bottom_current_x", "m s-1", "mean bottom current along grid x", low=-5.0,
             high=5.0, required=False, dispersal=False),
    Variable("bottom_current_y", "m s-1", "mean bottom current along grid y", low=-5.0,
             high=5.0, required=False, dispersal=False),
    Variable("tidal_speed", "m s-1", "tidal current speed", low=0.0, high=5.0),
    Variable("tidal_axis", "rad", "principal axis of the tidal current from grid x",
             low=-2 * np.pi, high=2 * np.pi),
    Variable("lon", "degrees_east", "longitude", low=-180.0, high=360.0, where="all",
             required=False),
    Variable("lat", "degrees_north", "latitude", low=-90.0, high=90.0, where="all",
             required=False),
)
_BY_NAME = {v.name: v for v in VARIABLES}
#: Variables every ENV.nc must hold (besides the coordinates x, y, lon, lat).
ENV_REQUIRED_VARIABLES = tuple(v.name for v in VARIABLES if v.required)
#: Variables (data and coordinates) the dispersal engine reads from ENV.nc.
DISPERSAL_VARIABLES = tuple(v.name for v in VARIABLES if v.dispersal)
#: Physical range of the variables with one: (low, high, unit, where).
VALUE_RANGES = {v.name: (v.low, v.high, v.units, v.where) for v in VARIABLES
                if v.low is not None}
#: The optional current pair of the layer the adults swim in (grid axes, m s-1).
BOTTOM_CURRENTS = ("bottom_current_x", "bottom_current_y")
#: Layers whose current the swimmers' edges use: the surface current (the thesis's choice)
#: or the bottom current; larvae always drift in the surface layer.
SWIM_LAYERS = get_args(SwimLayer)
#: How to add the bottom layer to an environment (the fix of the missing-layer error).
BOTTOM_FIX = ("rebuild ENV.nc with `featherstar env build ... --bottom-currents glorys` "
              "(CMEMS GLORYS12V1 monthly uo/vo in the data directory, see `featherstar data "
              "list`), or use swim_layer = \"surface\"")


# ---------------------------------------------------------------------------------------------
# Open
# ---------------------------------------------------------------------------------------------
def open_environment(path: PathLike, *, load: bool = False) -> xr.Dataset:
    """Open ENV.nc (lazy, or into memory with *load*), or one :class:`InputError` naming it.

    Raises
    ------
    InputError
        File not found or not readable as NetCDF.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", source=path, fix=_FIX)
    try:
        with critical_section():  # HDF5 is not interrupt-safe: Ctrl-C waits for the read
            if load:
                with xr.open_dataset(path) as ds:
                    return ds.load()
            return xr.open_dataset(path)
    except Exception as exc:  # corrupt or not NetCDF
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read as NetCDF ({first})", source=path,
                         fix=_FIX + " (partial outputs are never written)") from None


def load_environment(path: PathLike, *, productivity: str = "max") -> xr.Dataset:
    """Open ENV.nc into memory and validate it for a run (:func:`validate_environment`).

    Parameters
    ----------
    path : str or path
        NetCDF file.
    productivity : str, optional
        Productivity mode the run will use.

    Raises
    ------
    InputError
        File not found, not readable as NetCDF, or not satisfying the contract.
    """
    env = open_environment(path, load=True)
    validate_environment(env, source=Path(path), productivity=productivity)
    return env


# ---------------------------------------------------------------------------------------------
# Validate
# ---------------------------------------------------------------------------------------------
def require_variables(ds: xr.Dataset, names: Iterable[str] | None = None,
                      source: PathLike | None = None) -> None:
    """Raise one :class:`InputError` naming the missing variables.

    The variables checked are *names*, by default the required ones and the coordinates
    ``x``, ``y``, ``lat``.
    """
    names = (*ENV_REQUIRED_VARIABLES, "x", "y", "lat") if names is None else names
    missing = [v for v in names if v not in ds.variables]
    if missing:
        raise InputError(f"missing variable(s) {', '.join(missing)}", source=source,
                         variable=missing[0], fix=_FIX)


def annual_energy(env: xr.Dataset) -> xr.DataArray | None:
    """The annual seabed-energy maps (year, y, x), cal m-2 d-1, or None when absent."""
    if "seabed_energy_annual" in env and "year" in env["seabed_energy_annual"].dims:
        return env["seabed_energy_annual"].transpose("year", "y", "x")
    if "seabed_energy" in env and "year" in env["seabed_energy"].dims:
        return env["seabed_energy"].transpose("year", "y", "x")
    return None


def has_bottom_currents(env: xr.Dataset) -> bool:
    """True when *env* carries the bottom current pair (:data:`BOTTOM_CURRENTS`)."""
    return all(name in env.variables for name in BOTTOM_CURRENTS)


def check_swim_layer(env: xr.Dataset, swim_layer: str = "surface",
                     source: PathLike | None = None) -> str:
    """Check that *env* has the current of *swim_layer*; return the layer (lower case).

    Raises
    ------
    InputError
        An unknown layer, or ``"bottom"`` on an environment without
        ``bottom_current_x/y`` (the fix says how to add them).
    """
    layer = str(swim_layer).strip().lower()
    if layer not in SWIM_LAYERS:
        raise InputError(f"unknown swim layer {swim_layer!r}", source=source,
                         variable="swim_layer", fix=f"use one of {', '.join(SWIM_LAYERS)}")
    if layer == "bottom" and not has_bottom_currents(env):
        raise InputError("swim_layer 'bottom' needs bottom_current_x/bottom_current_y, "
                         "absent from this environment", source=source,
                         variable="swim_layer", fix=BOTTOM_FIX)
    return layer


_METRES_PER_SECOND = ("m s-1", "m/s", "m s**-1", "m.s-1", "m s^-1", "meter second-1",
                      "meters/second")


def _check_bottom_pair(env: xr.Dataset, source: PathLike | None) -> None:
    """The bottom currents come as a pair on (y, x), in m s-1."""
    present = [n for n in BOTTOM_CURRENTS if n in env.variables]
    if not present:
        return
    if len(present) == 1:
        missing = next(n for n in BOTTOM_CURRENTS if n not in present)
        raise InputError(f"{present[0]} without {missing}", source=source, variable=missing,
                         fix="write both components of the bottom current (or neither)")
    for name in BOTTOM_CURRENTS:
        if set(env[name].dims) != {"y", "x"}:
            raise InputError(f"dims {env[name].dims} (expected (y, x))", source=source,
                             variable=name, fix=_FIX)
        units = env[name].attrs.get("units")
        if units is not None and str(units).strip().lower() not in _METRES_PER_SECOND:
            raise InputError(f"units {units!r} (expected m s-1)", source=source,
                             variable=name, fix="convert the bottom current to m s-1")


def validate_environment(env: xr.Dataset, source: PathLike | None = None, *,
                         productivity: str = "max", env_year: int | None = None,
                         swim_layer: str = "surface") -> None:
    """Check that *env* satisfies the ENV.nc contract for a dispersal run.

    Parameters
    ----------
    env : xarray.Dataset
        The environment.
    source : str or path, optional
        File name for the error message.
    productivity : str, optional
        Productivity mode of the run; ``"cycle"``, ``"leanest"`` and ``"richest"`` require
        the annual maps.
    env_year : int, optional
        One year of the environment the run uses (its annual map): requires the annual maps
        with that year.
    swim_layer : {"surface", "bottom"}, optional
        Layer of the swimmers' current; ``"bottom"`` requires ``bottom_current_x/y``
        (:func:`check_swim_layer`).

    Raises
    ------
    InputError
        One clear error naming the file, the first missing/bad variable and the fix.
    """
    if not isinstance(env, xr.Dataset):
        raise InputError(f"expected an xarray.Dataset, got {type(env).__name__}",
                         source=source, variable="env")
    require_variables(env, DISPERSAL_VARIABLES, source)
    import rioxarray  # noqa: F401  (registers .rio)

    check_grid(env, source=source, crs=GRID_CRS if env.rio.crs is not None else None)
    for name in DISPERSAL_VARIABLES:
        dims = env[name].dims
        if name.startswith("seabed_energy") and "year" in dims:
            dims = tuple(d for d in dims if d != "year")
        if set(dims) != {"y", "x"}:
            raise InputError(f"dims {dims} (expected (y, x))", source=source, variable=name,
                             fix=_FIX)
    if env.sizes["y"] < 2 or env.sizes["x"] < 2:
        raise InputError("grid needs at least 2 x 2 cells", source=source, variable="x")
    needs = [v.name for v in VARIABLES if productivity in v.modes]
    if needs and annual_energy(env) is None:
        raise InputError(f"productivity mode {productivity!r} needs the annual seabed-energy "
                         "maps, absent from this environment", source=source,
                         variable=needs[0],
                         fix="build ENV.nc with the annual maps, or use --productivity max")
    if env_year is not None:
        environment_years(env, source=source, env_year=env_year)
    _check_bottom_pair(env, source)
    check_swim_layer(env, swim_layer, source)
    validate_values(env, source)


def environment_years(env: xr.Dataset, source: PathLike | None = None, *,
                      env_year: int | None = None) -> np.ndarray:
    """The year labels of the annual seabed-energy maps (int), checked against *env_year*.

    Raises
    ------
    InputError
        Without annual maps (``seabed_energy_annual``), or when *env_year* is not one of the
        years: one line naming the years available.
    """
    annual = annual_energy(env)
    if annual is None:
        what = "the years" if env_year is None else f"env_year = {env_year}"
        raise InputError(f"{what} need(s) the annual seabed-energy maps, absent from this "
                         "environment", source=source, variable="seabed_energy_annual",
                         fix="build ENV.nc with the annual maps (featherstar env build), or "
                             "use productivity max/mean/min without env_year")
    years = (np.asarray(annual["year"].values) if "year" in annual.coords
             else np.arange(annual.sizes["year"]))
    years = years.astype(np.int64)
    if env_year is not None and int(env_year) not in years:
        span = (f"{years[0]}-{years[-1]}" if np.array_equal(years, np.arange(
            years[0], years[-1] + 1)) else ", ".join(str(y) for y in years))
        raise InputError(f"env_year {env_year} is not a year of this environment (it has "
                         f"{span})", source=source, variable="env_year",
                         fix=f"give one of the years {span}, or remove env_year")
    return years


def _first_cell(mask: BoolArray, dims: Sequence[Hashable]) -> str:
    index = np.unravel_index(int(np.flatnonzero(mask)[0]), mask.shape)
    return ", ".join(f"{d}={i}" for d, i in zip(dims, index, strict=True))


def validate_values(env: xr.Dataset, source: PathLike | None = None) -> None:
    """Check the values of the variables: finite and physically possible.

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


# ---------------------------------------------------------------------------------------------
# Describe
# ---------------------------------------------------------------------------------------------
def _percentile(values: FloatArray, q: float) -> float | None:
    values = values[np.isfinite(values)]
    return float(np.percentile(values, q)) if values.size else None


def _mean(values: FloatArray) -> float | None:
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else None


def environment_info(ds: xr.Dataset, *, feeding_radius: float | None = None,
                     cost_of_living: float | None = None,
                     source: PathLike | None = None) -> dict:
    """Summary of an environment (the keys of ``featherstar env info --json``).

    Parameters
    ----------
    ds : xarray.Dataset
        An ENV.nc dataset (see :data:`VARIABLES`).
    feeding_radius : float, optional
        Feeding radius of the species (radius of the feeding area π·l², Eq 4.105), m
        (habitability, SPEC §8).
    cost_of_living : float, optional
        Cost of living, cal d-1.
    source : str or path, optional
        File name for error messages.

    Returns
    -------
    dict
        ``shape``, ``resolution`` (m), ``n_cells``, ``n_ocean_cells``,
        ``n_ocean_cells_south_of_60``, ``habitability_threshold`` (cal m-2 d-1),
        ``habitable_share`` (of all ocean cells of the grid), ``habitable_share_south_of_60``,
        ``habitable_share_max`` / ``habitable_share_min`` (from the max / min year maps),
        ``mean_npp`` and ``mean_npp_south_of_60`` (g_C m-2 d-1), ``mean_seabed_energy``
        (cal m-2 d-1), ``current_speed_p50`` / ``current_speed_p95`` / ``current_speed_max``
        (m s-1), ``bottom_currents`` (bool: ``bottom_current_x/y`` present, the layer
        ``swim_layer = "bottom"`` needs), ``bottom_current_speed_p50`` /
        ``bottom_current_speed_p95`` (m s-1, None without them), ``tidal_speed_p50`` /
        ``tidal_speed_p95`` (m s-1), ``depth_min`` /
        ``depth_median`` / ``depth_max`` (m), ``synthetic`` (bool), ``synthetic_fields``,
        ``field_provenance`` (field → "observed: …" or "parametric: …", from the build's
        ``provenance_<field>`` attributes), ``variables``.

    Raises
    ------
    InputError
        When a required variable or coordinate is missing.
    """
    require_variables(ds, None, source)
    ocean = np.asarray(ds["ocean"].values).astype(bool)
    lat = np.asarray(ds["lat"].values, dtype=float)
    south = ocean & (lat <= -60.0)
    threshold = habitability_threshold(feeding_radius, cost_of_living)

    def share(name: str, mask: BoolArray) -> float | None:
        energy = np.asarray(ds[name].values, dtype=float)
        n = int(mask.sum())
        if n == 0:
            return None
        return float(((energy >= threshold) & mask).sum() / n)

    def values(name: str, mask: BoolArray = ocean) -> FloatArray:
        return np.asarray(ds[name].values, dtype=float)[mask]

    speed = np.hypot(values("current_x"), values("current_y"))
    bottom = has_bottom_currents(ds)
    bottom_speed = np.hypot(values("bottom_current_x"), values("bottom_current_y")) if \
        bottom else np.zeros(0)
    res = ds.attrs.get("resolution")
    if res is None and ds.sizes.get("x", 0) > 1:
        res = float(abs(ds["x"].values[1] - ds["x"].values[0]))
    # an idealised world as a whole, versus real-data builds some of whose fields are
    # parametric (the demo's chlorophyll, ice and tides carry "synthetic" in their provenance)
    synthetic = bool(ds.attrs.get("synthetic", 0)) or str(ds.attrs.get("source", "")) == \
        "synthetic"
    synthetic_fields = sorted(v for v in ENV_REQUIRED_VARIABLES if v in ds and "synthetic" in
                              str(ds[v].attrs.get("provenance", "")))
    depth = values("depth")
    return {
        "shape": [int(ds.sizes["y"]), int(ds.sizes["x"])],
        "resolution": None if res is None else float(res),
        "n_cells": int(ds.sizes["y"] * ds.sizes["x"]),
        "n_ocean_cells": int(ocean.sum()),
        "n_ocean_cells_south_of_60": int(south.sum()),
        "habitability_threshold": threshold,
        "habitable_share": share("seabed_energy", ocean),
        "habitable_share_south_of_60": share("seabed_energy", south),
        "habitable_share_max": share("seabed_energy_max", ocean),
        "habitable_share_min": share("seabed_energy_min", ocean),
        "mean_npp": _mean(values("npp")),
        "mean_npp_south_of_60": _mean(values("npp", south)),
        "mean_seabed_energy": _mean(values("seabed_energy")),
        "current_speed_p50": _percentile(speed, 50),
        "current_speed_p95": _percentile(speed, 95),
        "current_speed_max": _percentile(speed, 100),
        "bottom_currents": bottom,
        "bottom_current_speed_p50": _percentile(bottom_speed, 50),
        "bottom_current_speed_p95": _percentile(bottom_speed, 95),
        "tidal_speed_p50": _percentile(values("tidal_speed"), 50),
        "tidal_speed_p95": _percentile(values("tidal_speed"), 95),
        "depth_min": _percentile(depth, 0),
        "depth_median": _percentile(depth, 50),
        "depth_max": _percentile(depth, 100),
        "source": str(ds.attrs.get("source", "")) or None,
        "synthetic": synthetic,
        "synthetic_fields": synthetic_fields,
        "field_provenance": {k.removeprefix("provenance_"): str(v)
                             for k, v in ds.attrs.items() if k.startswith("provenance_")},
        "variables": sorted(str(v) for v in ds.data_vars),
    }


# ---------------------------------------------------------------------------------------------
# Write
# ---------------------------------------------------------------------------------------------
def environment_encoding(ds: xr.Dataset) -> dict:
    """NetCDF encoding of ENV.nc, variable by variable (for :meth:`xarray.Dataset.to_netcdf`).

    zlib level 1 everywhere; the required variables float64, every other floating variable
    float32 (to keep the file small).
    """
    enc = {}
    for name, var in ds.data_vars.items():
        if var.ndim == 0 or name == "spatial_ref":
            continue
        e: dict[str, bool | int | str] = {"zlib": True, "complevel": 1}
        if np.issubdtype(var.dtype, np.floating) and name not in ENV_REQUIRED_VARIABLES:
            e["dtype"] = "float32"
        enc[name] = e
    return enc


def write_environment(ds: xr.Dataset, path: PathLike, *, check: bool = True) -> Path:
    """Write ENV.nc atomically (:func:`.grid.write_netcdf`) with :func:`environment_encoding`.

    Parameters
    ----------
    ds : xarray.Dataset
        An environment (holding at least :data:`ENV_REQUIRED_VARIABLES`).
    path : str or Path
        Output file.
    check : bool, default True
        Check the variables and the grid first.

    Raises
    ------
    InputError
        A required variable missing, or a bad grid (nothing is written).
    """
    from .grid import write_netcdf

    if check:
        require_variables(ds, (*ENV_REQUIRED_VARIABLES, "x", "y"), source=path)
    return write_netcdf(ds, path, check=check, encoding=environment_encoding(ds))
