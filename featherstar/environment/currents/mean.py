"""Mean surface currents on the grid (thesis Sec 5.7, Fig 5.32; SPEC §8).

Monthly fields, ice-drift gap filling, the long-term mean and its rotation to grid axes.

See :mod:`featherstar.environment.currents` for the conventions (units, grid convergence,
directions).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import overload

import numpy as np
import xarray as xr

from ..._typing import ArrayLike, FloatArray, PathLike
from ...errors import InputError
from ..grid import GRID_CRS, check_grid, convergence_angle, rotate_to_grid

#: Longitude of the central meridian of EPSG:3031 [degrees east].
GRID_LON_0 = 0.0
#: Default minimum number of valid months per cell for the long-term mean (one year).
MIN_MONTHS = 12
#: Flag values of ``current_source``.
SOURCE_FLAGS = {"missing": 0, "ocean_current": 1, "ice_drift": 2}

_UNIT_FACTORS = {
    "m s-1": 1.0, "m/s": 1.0, "m s**-1": 1.0, "m s^-1": 1.0, "m.s-1": 1.0, "meter second-1": 1.0,
    "meters/second": 1.0, "cm s-1": 0.01, "cm/s": 0.01, "cm s**-1": 0.01, "cm s^-1": 0.01,
    "km d-1": 1000.0 / 86400.0, "km/day": 1000.0 / 86400.0, "km day-1": 1000.0 / 86400.0,
    "km/d": 1000.0 / 86400.0,
}


# --------------------------------------------------------------------------------------------
# Grid geometry (rotation and numeric convergence come from featherstar.environment.grid)
# --------------------------------------------------------------------------------------------
def convergence_from_longitude(lon: xr.DataArray | FloatArray | float
                               ) -> xr.DataArray | FloatArray | float:
    """Grid convergence of EPSG:3031 from longitude, in closed form.

    Meridians of a polar stereographic projection are straight lines through the pole, so on
    EPSG:3031 (south pole, ``lon_0 = 0``, ``x = rho sin(lon)``, ``y = rho cos(lon)``) true north
    at a point points along ``(sin lon, cos lon)`` and local east along ``(cos lon, -sin lon)``.

    Parameters
    ----------
    lon : array_like or xarray.DataArray
        Longitude [degrees east].

    Returns
    -------
    same type as ``lon``
        gamma = -(lon - lon_0) [rad], wrapped to (-pi, pi]: the counter-clockwise angle from grid
        +x to local east (the convention of :func:`featherstar.environment.grid.rotate_to_grid`),
        equal to PROJ's ``meridian_convergence`` (clockwise from true north to grid north).
    """
    g = -np.deg2rad(lon - GRID_LON_0)
    return np.pi - np.mod(np.pi - g, 2.0 * np.pi)


def convergence_on(like: xr.Dataset | xr.DataArray,
                   convergence: xr.Dataset | xr.DataArray | None = None) -> xr.DataArray:
    """Grid convergence [rad] as a (y, x) DataArray on the grid of ``like``.

    Parameters
    ----------
    like : xarray.Dataset or xarray.DataArray
        Field with EPSG:3031 coordinates ``x``, ``y`` [m].
    convergence : xarray.Dataset, xarray.DataArray, optional
        A grid from :func:`featherstar.environment.grid.polar_stereographic_grid` (its
        ``grid_convergence``), or the convergence itself [rad, or degree by its ``units``].
        Computed with :func:`featherstar.environment.grid.convergence_angle` when omitted.

    Returns
    -------
    xarray.DataArray
        gamma [rad], dims (y, x), coordinates of ``like``.

    Raises
    ------
    InputError
        Missing coordinates or variable, unknown units, or a convergence on another grid.
    """
    for c in ("x", "y"):
        if c not in like.coords:
            raise InputError(f"no {c!r} coordinate", variable=c,
                             fix="attach EPSG:3031 x, y [m] or pass the grid")
    if convergence is None:
        xx, yy = np.meshgrid(like["x"].values, like["y"].values)
        gamma = xr.DataArray(convergence_angle(GRID_CRS, xx, yy), dims=("y", "x"),
                             attrs={"units": "rad"})
    else:
        if isinstance(convergence, xr.Dataset):
            if "grid_convergence" not in convergence:
                raise InputError("grid has no grid_convergence variable",
                                 variable="grid_convergence",
                                 fix="build it with grid.polar_stereographic_grid")
            convergence = convergence["grid_convergence"]
        _check_same_grid(like, convergence, "field", "grid convergence")
        gamma = angle_in_radians(convergence).transpose("y", "x").reset_coords(drop=True)
    return gamma.assign_coords(x=like["x"].values, y=like["y"].values)


def angle_in_radians(angle: xr.DataArray) -> xr.DataArray:
    """An angle DataArray in radians, converted from its ``units`` attribute.

    Parameters
    ----------
    angle : xarray.DataArray
        Angle [rad, or degrees when ``units`` says so; no units means radians].

    Returns
    -------
    xarray.DataArray
        The angle [rad] with ``units = "rad"``.
    """
    units = str(angle.attrs.get("units", "rad")).strip().lower()
    if units in ("degree", "degrees", "deg", "degrees_east", "degree_east"):
        # a ufunc of a DataArray is a DataArray (__array_ufunc__); numpy's stubs say ndarray
        return np.deg2rad(angle).assign_attrs(  # type: ignore[attr-defined]
            {**angle.attrs, "units": "rad"})
    if units not in ("rad", "radian", "radians", "1", ""):
        raise InputError(f"unknown angle units {units!r}",
                         variable=None if angle.name is None else str(angle.name),
                         fix="give the grid convergence in rad or degree")
    return angle


def grid_angle_to_bearing(angle: ArrayLike | xr.DataArray, convergence: ArrayLike | xr.DataArray
                          ) -> FloatArray | xr.DataArray:
    """Compass bearing of a direction given as an angle from grid +x.

    Parameters
    ----------
    angle : array_like or xarray.DataArray
        Direction [rad], counter-clockwise from grid +x.
    convergence : array_like or xarray.DataArray
        Grid convergence gamma [rad].

    Returns
    -------
    bearing : same type
        Degrees clockwise from true north, in [0, 360).
    """
    return np.mod(90.0 - np.rad2deg(angle) + np.rad2deg(convergence), 360.0)


@overload
def speed_and_direction(u_x: xr.DataArray, u_y: xr.DataArray,
                        convergence: ArrayLike | xr.DataArray
                        ) -> tuple[xr.DataArray, xr.DataArray, xr.DataArray]: ...
@overload
def speed_and_direction(u_x: ArrayLike | xr.DataArray, u_y: ArrayLike | xr.DataArray,
                        convergence: ArrayLike | xr.DataArray
                        ) -> tuple[FloatArray | xr.DataArray, FloatArray | xr.DataArray,
                                   FloatArray | xr.DataArray]: ...
def speed_and_direction(u_x: ArrayLike | xr.DataArray, u_y: ArrayLike | xr.DataArray,
                        convergence: ArrayLike | xr.DataArray
                        ) -> tuple[FloatArray | xr.DataArray, FloatArray | xr.DataArray,
                                   FloatArray | xr.DataArray]:
    """Speed, direction from grid x and compass bearing of a grid-axis vector (Fig 5.32).

    Parameters
    ----------
    u_x, u_y : array_like or xarray.DataArray
        Components along grid +x and +y [m s-1].
    convergence : array_like or xarray.DataArray
        Grid convergence gamma [rad].

    Returns
    -------
    speed : same type
        Magnitude [m s-1].
    direction : same type
        Angle counter-clockwise from grid +x [rad], in (-pi, pi].
    bearing : same type
        Direction the current flows towards, degrees clockwise from true north, [0, 360).
    """
    speed = np.hypot(u_x, u_y)
    direction = np.arctan2(u_y, u_x)
    return speed, direction, grid_angle_to_bearing(direction, convergence)


# --------------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------------
def _source_of(ds: xr.Dataset | xr.DataArray) -> str | None:
    return ds.encoding.get("source") or ds.attrs.get("source_file") or None


def _provenance_of(ds: xr.Dataset, names: Sequence[str], default: str) -> str:
    for obj in (ds[n] for n in names):
        if "provenance" in obj.attrs:
            return str(obj.attrs["provenance"])
    for key in ("provenance", "title", "source"):
        if key in ds.attrs:
            return str(ds.attrs[key])
    return default


def _require(ds: xr.Dataset, names: Sequence[str], what: str) -> None:
    if not isinstance(ds, xr.Dataset):
        raise InputError(f"{what} must be an xarray.Dataset, got {type(ds).__name__}",
                         fix="open the file with xarray.open_dataset or a featherstar reader")
    for n in names:
        if n not in ds.variables:
            raise InputError(f"{what} has no variable {n!r} (has {sorted(map(str, ds.data_vars))})",
                             source=_source_of(ds), variable=n,
                             fix="pass the variable names with variables=(east, north)")
        dims = set(ds[n].dims)
        if not {"time", "y", "x"} <= dims:
            raise InputError(f"{what} variable {n!r} has dims {ds[n].dims}, expected "
                             "(time, y, x)", source=_source_of(ds), variable=n,
                             fix="regrid the months onto the EPSG:3031 grid first")


def _to_m_per_s(da: xr.DataArray, source: PathLike | None) -> xr.DataArray:
    units = da.attrs.get("units")
    if units is None:
        factor = 1.0
    else:
        key = " ".join(str(units).strip().split())
        if key not in _UNIT_FACTORS:
            raise InputError(f"unknown velocity units {units!r}", source=source,
                             variable=None if da.name is None else str(da.name),
                             fix="use m s-1, cm s-1 or km d-1")
        factor = _UNIT_FACTORS[key]
    return da.astype(float) * factor if factor != 1.0 else da.astype(float)


def _check_same_grid(a: xr.Dataset | xr.DataArray, b: xr.Dataset | xr.DataArray, what_a: str,
                     what_b: str, source: PathLike | None = None) -> None:
    """``a`` (``what_a``) must have the x, y coordinates of ``b`` (``what_b``) to 1 mm."""
    check_grid(a, source=source or what_a, crs=None, like=b)


def _month_labels(time: xr.DataArray) -> np.ndarray:
    if np.issubdtype(time.dtype, np.datetime64) or time.dtype == object:
        try:
            return time.dt.strftime("%Y-%m").values
        except (AttributeError, TypeError):
            pass
    return time.values


def _empty_months(valid: xr.DataArray) -> list[str]:
    per_month = valid.any(dim=("y", "x"))
    any_valid = np.asarray(per_month.values if not hasattr(per_month.data, "compute")
                           else per_month.compute().values)
    return [str(t) for t, ok in zip(valid["time"].values, any_valid, strict=True) if not ok]


# --------------------------------------------------------------------------------------------
# Processing
# --------------------------------------------------------------------------------------------
def fill_with_ice_drift(currents: xr.Dataset, ice_drift: xr.Dataset | None = None, *,
                        variables: Sequence[str] = ("u_east", "v_north"),
                        ice_variables: Sequence[str] = ("u_east", "v_north")) -> xr.Dataset:
    """Monthly surface currents with sea-ice drift in their gaps.

    Parameters
    ----------
    currents : xarray.Dataset
        Monthly surface currents (OSCAR-like, Bonjean & Lagerloef 2002) on the grid, dims
        ``(time, y, x)``; eastward and northward components [m s-1, or ``units`` attribute],
        NaN in gaps.
    ice_drift : xarray.Dataset, optional
        Monthly sea-ice drift on the same grid, eastward and northward [m s-1, or ``units``].
        Matched to ``currents`` by calendar month (``YYYY-MM``) when times are datetimes, else
        by equal ``time`` values; months without ice drift are not filled. An all-NaN ice month
        is allowed (no ice). ``None`` fills nothing.
    variables : tuple of str
        Names of the (east, north) components in ``currents``.
    ice_variables : tuple of str
        Names of the (east, north) components in ``ice_drift``.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` [m s-1] (time, y, x) and ``current_source`` (int8 flags
        0 = missing, 1 = ocean current, 2 = ice drift). Ice drift is used only where the ocean
        vector is missing (either component NaN) and both ice components are finite.

    Raises
    ------
    InputError
        Missing variables or dims, unknown units, different grids, or a month with no valid
        current anywhere (an empty or corrupt month; drop it before calling).
    """
    ue, vn = variables
    _require(currents, variables, "currents")
    src = _source_of(currents)
    u = _to_m_per_s(currents[ue], src)
    v = _to_m_per_s(currents[vn], src)
    valid = u.notnull() & v.notnull()
    empty = _empty_months(valid)
    if empty:
        raise InputError(f"{len(empty)} month(s) have no valid current anywhere: "
                         f"{', '.join(empty[:5])}{' ...' if len(empty) > 5 else ''}",
                         source=src, variable=ue,
                         fix="drop the empty months (ds.dropna('time', how='all')) or re-read "
                             "the files")
    prov = _provenance_of(currents, variables, "surface currents (unknown source)")
    source = xr.where(valid, np.int8(SOURCE_FLAGS["ocean_current"]),
                      np.int8(SOURCE_FLAGS["missing"])).astype(np.int8)
    if ice_drift is not None:
        _require(ice_drift, ice_variables, "ice_drift")
        isrc = _source_of(ice_drift)
        _check_same_grid(currents, ice_drift, "currents", "ice_drift", source=isrc)
        iu = _to_m_per_s(ice_drift[ice_variables[0]], isrc)
        iv = _to_m_per_s(ice_drift[ice_variables[1]], isrc)
        labels, ilabels = _month_labels(currents["time"]), _month_labels(ice_drift["time"])
        if len(set(ilabels)) != len(ilabels):
            raise InputError("ice_drift has more than one field per month", source=isrc,
                             variable="time", fix="average the ice drift to monthly means")
        pos = {lab: i for i, lab in enumerate(ilabels)}
        idx = [pos.get(lab, -1) for lab in labels]
        sel = xr.DataArray([max(i, 0) for i in idx], dims="time")
        has = xr.DataArray([i >= 0 for i in idx], dims="time", coords={"time": u["time"]})
        iu = iu.isel(time=sel).drop_vars("time").assign_coords(time=u["time"])
        iv = iv.isel(time=sel).drop_vars("time").assign_coords(time=u["time"])
        iu = iu.transpose(*u.dims).assign_coords(x=u["x"].values, y=u["y"].values)
        iv = iv.transpose(*u.dims).assign_coords(x=u["x"].values, y=u["y"].values)
        fill = ~valid & iu.notnull() & iv.notnull() & has
        u = xr.where(fill, iu, u)
        v = xr.where(fill, iv, v)
        source = xr.where(fill, np.int8(SOURCE_FLAGS["ice_drift"]), source).astype(np.int8)
        prov += "; gaps filled with sea-ice drift (" + _provenance_of(
            ice_drift, ice_variables, "unknown source") + ")"
        valid = valid | fill
    u = u.where(valid)
    v = v.where(valid)
    coords = {k: currents.coords[k] for k in currents.coords if set(currents[k].dims) <= set(
        u.dims)}
    out = xr.Dataset(
        {
            "u_east": u.assign_attrs(units="m s-1", standard_name="eastward_sea_water_velocity",
                                     long_name="monthly eastward surface current",
                                     provenance=prov),
            "v_north": v.assign_attrs(units="m s-1",
                                      standard_name="northward_sea_water_velocity",
                                      long_name="monthly northward surface current",
                                      provenance=prov),
            "current_source": source.assign_attrs(
                long_name="source of the monthly current vector",
                flag_values=np.array(list(SOURCE_FLAGS.values()), dtype=np.int8),
                flag_meanings=" ".join(SOURCE_FLAGS), provenance=prov),
        },
        coords=coords,
    )
    out.attrs["provenance"] = prov
    return out


def long_term_mean(monthly: xr.Dataset, *, min_months: int = MIN_MONTHS,
                   variables: Sequence[str] = ("u_east", "v_north")) -> xr.Dataset:
    """Long-term mean of monthly current vectors (thesis: 192 months, 2003-2018).

    Parameters
    ----------
    monthly : xarray.Dataset
        Monthly east/north components [m s-1], dims ``(time, y, x)``, e.g. from
        :func:`fill_with_ice_drift`.
    min_months : int
        Minimum number of months with a valid vector for a cell to get a mean; cells with
        fewer are NaN. Default 12 (one year's worth, 6 % of the thesis's 192 months; for a
        12-month climatology it requires every month).
    variables : tuple of str
        Names of the (east, north) components.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` [m s-1] (y, x), the vector mean of the valid months, and
        ``current_months`` (int, number of valid months).

    Raises
    ------
    InputError
        Missing variables, or ``min_months`` < 1 or larger than the number of months.
    """
    _require(monthly, variables, "monthly currents")
    n_time = monthly.sizes["time"]
    if not 1 <= int(min_months) <= n_time:
        raise InputError(f"min_months={min_months} must be between 1 and the number of months "
                         f"({n_time})", variable="min_months",
                         fix=f"pass min_months <= {n_time}")
    u, v = (monthly[n] for n in variables)
    valid = u.notnull() & v.notnull()
    count = valid.sum("time")
    enough = count >= int(min_months)
    um = (u.where(valid).sum("time") / count).where(enough)
    vm = (v.where(valid).sum("time") / count).where(enough)
    prov = _provenance_of(monthly, variables, "monthly currents")
    prov += f"; mean of {n_time} months (cells with < {int(min_months)} valid months NaN)"
    out = xr.Dataset({
        "u_east": um.assign_attrs(units="m s-1", standard_name="eastward_sea_water_velocity",
                                  long_name="long-term mean eastward surface current",
                                  provenance=prov),
        "v_north": vm.assign_attrs(units="m s-1", standard_name="northward_sea_water_velocity",
                                   long_name="long-term mean northward surface current",
                                   provenance=prov),
        "current_months": count.astype(np.int32).assign_attrs(
            units="1", long_name="number of valid months in the mean", provenance=prov),
    })
    out.attrs["provenance"] = prov
    return out


def currents_on_grid(mean: xr.Dataset, convergence: xr.Dataset | xr.DataArray | None = None, *,
                     variables: Sequence[str] = ("u_east", "v_north")) -> xr.Dataset:
    """Rotate mean east/north currents to grid axes; add speed and direction (Fig 5.32).

    Parameters
    ----------
    mean : xarray.Dataset
        East/north components [m s-1] on the EPSG:3031 grid with coordinates ``x``, ``y`` [m].
    convergence : xarray.Dataset or xarray.DataArray, optional
        The grid (its ``grid_convergence``) or the grid convergence gamma [rad] on the same
        grid (see module notes); computed from ``x``, ``y`` when omitted.
    variables : tuple of str
        Names of the (east, north) components.

    Returns
    -------
    xarray.Dataset
        ``current_x``, ``current_y`` [m s-1] (grid axes, the ENV.nc contract),
        ``current_speed`` [m s-1], ``current_direction`` [rad from grid +x],
        ``current_bearing`` [degrees from true north], plus the inputs' other variables.

    Raises
    ------
    InputError
        Missing variables or coordinates, or a convergence on a different grid.
    """
    for n in variables:
        if n not in mean.variables:
            raise InputError(f"mean currents have no variable {n!r}", source=_source_of(mean),
                             variable=n, fix="pass variables=(east, north)")
    ue, vn = (mean[n] for n in variables)
    gamma = convergence_on(mean, convergence)
    gprov = ("grid convergence from PROJ (grid.convergence_angle)" if convergence is None
             else "grid convergence of the grid")
    cx, cy = rotate_to_grid(ue, vn, gamma)
    speed, direction, bearing = speed_and_direction(cx, cy, gamma)
    prov = _provenance_of(mean, variables, "mean currents") + f"; rotated to grid axes ({gprov})"
    out = mean.copy()
    out["current_x"] = cx.assign_attrs(units="m s-1", long_name="mean surface current along "
                                       "grid x (EPSG:3031 easting axis)", provenance=prov)
    out["current_y"] = cy.assign_attrs(units="m s-1", long_name="mean surface current along "
                                       "grid y (EPSG:3031 northing axis)", provenance=prov)
    out["current_speed"] = speed.assign_attrs(units="m s-1", standard_name="sea_water_speed",
                                              long_name="mean surface current speed",
                                              provenance=prov)
    out["current_direction"] = direction.assign_attrs(
        units="rad", long_name="mean surface current direction, counter-clockwise from grid x",
        provenance=prov)
    out["current_bearing"] = bearing.assign_attrs(
        units="degree", standard_name="sea_water_velocity_to_direction",
        long_name="mean surface current direction, clockwise from true north",
        provenance=prov)
    out.attrs["provenance"] = prov
    return out


def mean_grid_currents(currents: xr.Dataset, ice_drift: xr.Dataset | None = None, *,
                       convergence: xr.Dataset | xr.DataArray | None = None,
                       min_months: int = MIN_MONTHS,
                       variables: Sequence[str] = ("u_east", "v_north"),
                       ice_variables: Sequence[str] = ("u_east", "v_north")) -> xr.Dataset:
    """Fig 5.32 chain: monthly currents + ice drift in gaps -> mean -> grid axes.

    Parameters
    ----------
    currents : xarray.Dataset
        Monthly surface currents, east/north [m s-1], dims ``(time, y, x)`` (OSCAR, Bonjean &
        Lagerloef 2002, or the demo's OSCAR-like field).
    ice_drift : xarray.Dataset, optional
        Monthly sea-ice drift on the same grid, east/north [m s-1].
    convergence : xarray.Dataset or xarray.DataArray, optional
        The grid or its convergence [rad] (computed from ``x``, ``y`` when omitted).
    min_months : int
        Minimum number of valid months per cell (see :func:`long_term_mean`).
    variables, ice_variables : tuple of str
        Names of the (east, north) components in each input.

    Returns
    -------
    xarray.Dataset
        Variables of :func:`currents_on_grid` and :func:`long_term_mean`, plus
        ``ice_drift_months`` (number of months filled with ice drift).
    """
    monthly = fill_with_ice_drift(currents, ice_drift, variables=variables,
                                  ice_variables=ice_variables)
    mean = long_term_mean(monthly, min_months=min_months)
    out = currents_on_grid(mean, convergence)
    out["ice_drift_months"] = (monthly["current_source"] == SOURCE_FLAGS["ice_drift"]).sum(
        "time").astype(np.int32).assign_attrs(units="1", long_name="number of months filled "
                                              "with sea-ice drift",
                                              provenance=monthly.attrs["provenance"])
    return out
