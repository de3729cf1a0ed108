"""Idealised test worlds and the summary of an environment file (ENV.nc).

:func:`synthetic_environment` builds a world centred on the South Pole (x = y = 0) on
EPSG:3031 with a flat seabed, constant NPP and uniform currents in grid axes, satisfying the
ENV.nc contract of the dispersal engine:

dims ``(y, x)``; coordinates ``x``, ``y`` (m), ``lon``, ``lat``; variables ``depth`` (m,
positive down, NaN on land), ``ocean`` (bool), ``npp`` (g_C m-2 d-1), ``seabed_energy`` with
``seabed_energy_max/mean/min`` (cal m-2 d-1), ``current_x``, ``current_y`` (m s-1, grid axes),
``tidal_speed`` (m s-1), ``tidal_axis`` (rad from grid x); CF attributes, a grid mapping and a
``provenance`` attribute per variable (marked synthetic).

The contract itself (variables, ranges, open, validate, describe, write) is
:mod:`.contract`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..errors import InputError
from .food import seabed_energy
from .grid import polar_stereographic_grid, provenance

__all__ = ["synthetic_environment"]


#: Defaults of the idealised world: 40 × 40 cells of 25 km around the pole.
SYNTHETIC_RESOLUTION = 25_000.0
SYNTHETIC_HALF_WIDTH = 500_000.0
#: Circum-Antarctic mean NPP of the thesis, g_C m-2 d-1 (Sec 6; SPEC §8).
SYNTHETIC_NPP = 0.19


def _finite(value: object, name: str, *, positive: bool = False,
            nonnegative: bool = False) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]  # any input: float() refuses what it cannot
    except (TypeError, ValueError):
        raise InputError(f"not a number: {value!r}", variable=name,
                         fix="give a finite number") from None
    if not np.isfinite(v) or (positive and v <= 0) or (nonnegative and v < 0):
        need = ("finite" if not np.isfinite(v) else "positive" if positive else
                "non-negative")
        raise InputError(f"must be {need}, got {value!r}", variable=name,
                         fix=f"give a {need} number")
    return v


def synthetic_environment(
    resolution: float = SYNTHETIC_RESOLUTION,
    half_width: float = SYNTHETIC_HALF_WIDTH,
    depth: float = 500.0,
    npp: float = SYNTHETIC_NPP,
    current: tuple[float, float] = (0.0, 0.0),
    tidal_speed: float = 0.0,
    *,
    tidal_axis: float = 0.0,
    suess_cap: bool = True,
    bottom_current: tuple[float, float] | None = None,
) -> xr.Dataset:
    """Idealised environment centred on the South Pole (the ENV.nc contract).

    Parameters
    ----------
    resolution : float, optional
        Cell size, m (adjusted so that the edges lie at ±half_width; see
        :func:`featherstar.environment.grid.polar_stereographic_grid`).
    half_width : float, optional
        Distance from the centre (x = y = 0) to the outer cell edges, m.
    depth : float, optional
        Depth of the flat seabed, m, positive down (> 0; every cell is ocean).
    npp : float, optional
        Constant net primary production, g_C m-2 d-1 (≥ 0).
    current : tuple of float, optional
        Uniform current (u_x, u_y) along the grid axes, m s-1.
    tidal_speed : float, optional
        Uniform tidal current amplitude (mean of flood and ebb maxima), m s-1 (≥ 0).
    tidal_axis : float, optional
        Principal tidal axis, rad counter-clockwise from grid x.
    suess_cap : bool, optional
        Cap the Suess ratio at 1 (SPEC §8).
    bottom_current : tuple of float, optional
        Uniform bottom current (u_x, u_y) along the grid axes, m s-1: written as the
        optional ``bottom_current_x/y`` (None: no bottom layer).

    Returns
    -------
    xarray.Dataset
        The world (see the module docstring). With the defaults (500 m, 0.19 g_C m-2 d-1)
        seabed energy is 178.8 cal m-2 d-1, above the P. kerguelensis threshold of
        55.25 cal m-2 d-1: every cell is habitable.

    Raises
    ------
    InputError
        For a non-positive depth, resolution or half-width, a negative NPP or tidal speed, or
        a current that is not two finite numbers.
    """
    depth = _finite(depth, "depth", positive=True)
    npp = _finite(npp, "npp", nonnegative=True)
    tidal_speed = _finite(tidal_speed, "tidal_speed", nonnegative=True)
    tidal_axis = _finite(tidal_axis, "tidal_axis")
    try:
        u, v = (float(c) for c in current)
    except (TypeError, ValueError):
        raise InputError(f"current must be two numbers (u, v), got {current!r}",
                         variable="current", fix="pass e.g. --current 0.05,0") from None
    u = _finite(u, "current")
    v = _finite(v, "current")
    bottom = None
    if bottom_current is not None:
        try:
            bottom = tuple(_finite(c, "bottom_current") for c in bottom_current)
        except TypeError:
            bottom = ()
        if len(bottom) != 2:
            raise InputError(f"bottom current must be two numbers (u, v), got "
                             f"{bottom_current!r}", variable="bottom_current",
                             fix="pass e.g. (0.01, 0)")
    from ..validation import check_memory, check_number

    check_number(depth, "depth", high=11_000.0, unit="m", fix="give a depth in metres ≤ 11000")
    check_number(max(abs(u), abs(v)), "current", high=5.0, unit="m s-1",
                 fix="give a current in m s-1 (ocean currents are < 5 m s-1)")
    if bottom is not None:
        check_number(max(abs(bottom[0]), abs(bottom[1])), "bottom_current", high=5.0,
                     unit="m s-1", fix="give a current in m s-1 (ocean currents are < 5 m s-1)")
    check_number(tidal_speed, "tidal_speed", high=5.0, unit="m s-1",
                 fix="give a tidal speed in m s-1 (< 5)")
    check_number(npp, "npp", high=100.0, unit="g_C m-2 d-1")
    resolution = check_number(resolution, "resolution", low=0.0, low_open=True, unit="m")
    half_width = check_number(half_width, "half_width", low=0.0, low_open=True, unit="m")
    if resolution > half_width:
        raise InputError(f"must be at most the half-width {half_width:g} m (the grid needs at "
                         f"least 2 x 2 cells), got {resolution:g}", variable="resolution",
                         fix="choose a smaller resolution or a larger half-width")
    n = (2.0 * half_width / resolution) ** 2
    check_memory(n * 8.0 * 40, f"a grid of {n:.3g} cells", variable="resolution",
                 fix="choose a coarser resolution (or a smaller half-width)")

    ds = polar_stereographic_grid(resolution, half_width)
    shape = (ds.sizes["y"], ds.sizes["x"])
    dims = ("y", "x")

    def prov(what: str) -> str:
        return provenance("synthetic (featherstar.environment.synthetic)",
                          processing=f"synthetic idealised world: {what}")

    def field(value: float | bool, attrs: dict[str, str], dtype: type = float) -> xr.DataArray:
        return xr.DataArray(np.full(shape, value, dtype=dtype), dims=dims, attrs=attrs)

    ds["depth"] = field(depth, {
        "long_name": "sea floor depth below sea surface", "units": "m", "positive": "down",
        "standard_name": "sea_floor_depth_below_sea_surface",
        "provenance": prov(f"flat seabed at {depth} m; no land")})
    ds["ocean"] = field(True, {"long_name": "ocean cell (not land)",
                               "provenance": prov("all cells ocean")}, dtype=bool)
    ds["npp"] = field(npp, {
        "long_name": "net primary production", "units": "g m-2 d-1",
        "standard_name": "net_primary_productivity_of_biomass_expressed_as_carbon",
        "provenance": prov(f"constant NPP {npp} g_C m-2 d-1")})
    energy = seabed_energy(ds["npp"], ds["depth"], suess_cap=suess_cap)
    energy_attrs = {
        "long_name": "energy of organic matter reaching the seabed", "units": "cal m-2 d-1",
        "provenance": prov(f"Suess (1980) Eq 4.93 (suess_cap={suess_cap}) x 11.4 cal mg_C-1 "
                           "of the constant NPP")}
    ds["seabed_energy"] = energy.assign_attrs(energy_attrs)
    for stat in ("max", "mean", "min"):
        ds[f"seabed_energy_{stat}"] = energy.copy().assign_attrs({
            **energy_attrs,
            "long_name": f"{stat} over years of the annual mean seabed energy",
            "provenance": prov(f"constant in time: {stat} year = seabed_energy")})
    ds["current_x"] = field(u, {
        "long_name": "long-term mean surface current along grid x", "units": "m s-1",
        "provenance": prov(f"uniform current ({u}, {v}) m s-1 in grid axes")})
    ds["current_y"] = field(v, {
        "long_name": "long-term mean surface current along grid y", "units": "m s-1",
        "provenance": prov(f"uniform current ({u}, {v}) m s-1 in grid axes")})
    if bottom is not None:
        for name, axis, value in (("bottom_current_x", "x", bottom[0]),
                                  ("bottom_current_y", "y", bottom[1])):
            ds[name] = field(value, {
                "long_name": f"long-term mean bottom current along grid {axis}",
                "units": "m s-1", "provenance": prov(
                    f"uniform bottom current ({bottom[0]}, {bottom[1]}) m s-1 in grid axes")})
    ds["tidal_speed"] = field(tidal_speed, {
        "long_name": "mean of flood and ebb maximum tidal current speed", "units": "m s-1",
        "provenance": prov(f"uniform tidal speed {tidal_speed} m s-1")})
    ds["tidal_axis"] = field(tidal_axis, {
        "long_name": "principal tidal axis, counter-clockwise from grid x", "units": "rad",
        "provenance": prov(f"uniform tidal axis {tidal_axis} rad")})
    for var in ds.data_vars:
        if var != "spatial_ref" and ds[var].dims == dims:
            ds[var].attrs["grid_mapping"] = "spatial_ref"
        # rioxarray also keeps the mapping in .encoding; NetCDF writing refuses both
        ds[var].encoding.pop("grid_mapping", None)
    ds.attrs.update({
        "title": "FeatherStar synthetic environment (idealised world centred on the South Pole)",
        "source": "synthetic",
        "synthetic": 1,
        "provenance": prov(
            f"resolution={ds.attrs.get('resolution')} m, half_width={half_width} m, "
            f"depth={depth} m, npp={npp}, current=({u}, {v}), tidal_speed={tidal_speed}"),
    })
    return ds
