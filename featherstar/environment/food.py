"""Food at the seabed, habitability and annual productivity statistics (Sec 4.7.2, 5.7).

* Carbon flux to the seabed after Suess (1980; thesis Eq 4.93), ratio capped at 1 by default;
* energy content 11.4 cal mg_C-1 (Platt & Irwin 1973) -> ``seabed_energy`` in cal m-2 d-1;
* habitability: π·l²·E_avl ≥ cost of living (SPEC §8), optional depth range;
* the per-year statistics of Fig 5.30-5.31 and the max / mean / min year maps;
* (the oxycalorific conversion of SPEC §7 is
  :func:`featherstar.energetics.oxygen_consumption_to_cal_per_day`).

All functions accept NumPy arrays and xarray DataArrays; dask-backed arrays stay lazy.
"""

from __future__ import annotations

from typing import overload

import numpy as np
import xarray as xr

from .._typing import ArrayLike, BoolArray, Numeric
from ..errors import InputError

__all__ = [
    "ENERGY_PER_CARBON",
    "suess_flux_ratio",
    "suess_carbon_flux",
    "seabed_energy",
    "habitability_threshold",
    "is_habitable",
    "annual_mean",
    "productivity_statistics",
]

#: Energy content of organic carbon, cal mg_C-1 (Platt & Irwin 1973).
ENERGY_PER_CARBON = 11.4


def _provenance(what: str) -> str:
    from .. import __version__
    from .grid import provenance

    return provenance(f"featherstar.environment.food (featherstar {__version__})",
                      processing=what)


def _check_depth(depth: ArrayLike | xr.DataArray, name: str = "depth") -> None:
    """Raise :class:`InputError` for negative depths (only on in-memory data)."""
    data = depth.data if isinstance(depth, xr.DataArray) else depth
    if isinstance(data, np.ndarray | float | int | np.generic | list | tuple):
        arr = np.asarray(data, dtype=float)
        if arr.size and np.nanmin(np.where(np.isnan(arr), 0.0, arr)) < 0:
            raise InputError(
                "negative depths found where depths positive down are expected",
                variable=name,
                fix="pass depth in metres positive down (e.g. -elevation), NaN on land",
            )


def suess_flux_ratio(depth: Numeric, *, suess_cap: bool = True) -> Numeric:
    """Fraction of surface production reaching depth z, 1/(0.0238 z + 0.212) (Suess 1980).

    Parameters
    ----------
    depth : float, ndarray or DataArray
        Water depth z, m, positive down (NaN on land).
    suess_cap : bool, optional
        Cap the ratio at 1 (default, SPEC §8). Uncapped, the formula exceeds 1 (more flux than
        production) at depths shallower than (1 − 0.212)/0.0238 ≈ 33.1 m.

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        C_flux(z)/C_prod, dimensionless.

    References
    ----------
    Suess, E. (1980) Particulate organic carbon flux in the oceans - surface productivity and
    oxygen utilization. Nature 288, 260-263, Eq 1 (thesis Eq 4.93).
    """
    _check_depth(depth)
    ratio = 1.0 / (0.0238 * depth + 0.212)
    if suess_cap:
        ratio = np.minimum(ratio, 1.0)
    return ratio


def suess_carbon_flux(npp: Numeric, depth: Numeric, *, suess_cap: bool = True) -> Numeric:
    """Carbon flux to the seabed, C_flux(z) = C_prod/(0.0238 z + 0.212) (Eq 4.93).

    Parameters
    ----------
    npp : float, ndarray or DataArray
        Surface production C_prod, g_C m-2 d-1.
    depth : float, ndarray or DataArray
        Water depth, m, positive down.
    suess_cap : bool, optional
        Cap the ratio at 1 (see :func:`suess_flux_ratio`).

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        Carbon flux at the seabed, g_C m-2 d-1.
    """
    return npp * suess_flux_ratio(depth, suess_cap=suess_cap)


@overload
def seabed_energy(npp: xr.DataArray, depth: Numeric, *, suess_cap: bool = True,
                  energy_per_carbon: float = ENERGY_PER_CARBON) -> xr.DataArray: ...
@overload
def seabed_energy(npp: Numeric, depth: Numeric, *, suess_cap: bool = True,
                  energy_per_carbon: float = ENERGY_PER_CARBON) -> Numeric: ...
def seabed_energy(npp: Numeric, depth: Numeric, *, suess_cap: bool = True,
                  energy_per_carbon: float = ENERGY_PER_CARBON) -> Numeric:
    """Energy reaching the seabed, cal m-2 d-1 (Suess 1980 flux × Platt & Irwin 1973).

    Parameters
    ----------
    npp : float, ndarray or DataArray
        Net primary production, g_C m-2 d-1.
    depth : float, ndarray or DataArray
        Water depth, m, positive down.
    suess_cap : bool, optional
        Cap the Suess ratio at 1.
    energy_per_carbon : float, optional
        Energy content of organic carbon, cal mg_C-1 (11.4).

    Returns
    -------
    float, numpy.ndarray or xarray.DataArray
        Seabed energy E_avl, cal m-2 d-1. DataArrays get CF attributes and provenance.
    """
    out = suess_carbon_flux(npp, depth, suess_cap=suess_cap) * 1e3 * energy_per_carbon
    if isinstance(out, xr.DataArray):
        out = out.rename("seabed_energy")
        out.attrs = {
            "long_name": "energy of organic matter reaching the seabed",
            "units": "cal m-2 d-1",
            "provenance": _provenance(
                f"Suess (1980) Eq 4.93 (suess_cap={suess_cap}) x {energy_per_carbon} cal mg_C-1 "
                "(Platt & Irwin 1973)"
            ),
        }
    return out


def _species_defaults(feeding_radius: float | None,
                      cost_of_living: float | None) -> tuple[float, float]:
    """Fill None with the default species' feeding radius and cost of living."""
    if feeding_radius is None or cost_of_living is None:
        from ..morphology.species import default_habitability

        radius, cost = default_habitability()
        feeding_radius = radius if feeding_radius is None else feeding_radius
        cost_of_living = cost if cost_of_living is None else cost_of_living
    return feeding_radius, cost_of_living


def habitability_threshold(feeding_radius: float | None = None,
                           cost_of_living: float | None = None) -> float:
    """Seabed energy needed to cover the cost of living, E_min = C/(π·l²) (SPEC §8).

    Parameters
    ----------
    feeding_radius : float, optional
        Feeding radius l, m: radius of the circular feeding area π·l² (Eq 4.105 takes the arm
        length for it; default: the species preset's, 0.142 m).
    cost_of_living : float, optional
        Metabolic + reproductive cost, cal d-1 (2.7 + 0.8 = 3.5, Tab 5.8).

    Returns
    -------
    float
        Threshold, cal m-2 d-1 (55.25 with the defaults: 3.5/0.0633 m²).
    """
    feeding_radius, cost_of_living = _species_defaults(feeding_radius, cost_of_living)
    if feeding_radius <= 0:
        raise InputError("feeding radius must be positive", variable="feeding_radius")
    return cost_of_living / (np.pi * feeding_radius**2)


@overload
def is_habitable(energy: xr.DataArray, *, feeding_radius: float | None = None,
                 cost_of_living: float | None = None,
                 depth: Numeric | None = None,
                 depth_range: tuple[float | None, float | None] | None = None
                 ) -> xr.DataArray: ...
@overload
def is_habitable(energy: Numeric, *, feeding_radius: float | None = None,
                 cost_of_living: float | None = None,
                 depth: Numeric | None = None,
                 depth_range: tuple[float | None, float | None] | None = None
                 ) -> BoolArray | xr.DataArray | bool: ...
def is_habitable(energy: Numeric, *, feeding_radius: float | None = None,
                 cost_of_living: float | None = None,
                 depth: Numeric | None = None,
                 depth_range: tuple[float | None, float | None] | None = None
                 ) -> BoolArray | xr.DataArray | bool:
    """Cells where the food on the seabed covers the cost of living, π·l²·E_avl ≥ C.

    Parameters
    ----------
    energy : float, ndarray or DataArray
        Seabed energy E_avl, cal m-2 d-1 (NaN: not habitable).
    feeding_radius : float, optional
        Feeding radius l (radius of the feeding area π·l², Eq 4.105), m.
    cost_of_living : float, optional
        Cost of living, cal d-1.
    depth : float, ndarray or DataArray, optional
        Water depth, m positive down; needed with ``depth_range``.
    depth_range : tuple of float, optional
        (shallowest, deepest) habitable depth, m; None for no limit on either side.

    Returns
    -------
    bool, numpy.ndarray or xarray.DataArray of bool
    """
    feeding_radius, cost_of_living = _species_defaults(feeding_radius, cost_of_living)
    ok = np.pi * feeding_radius**2 * energy >= cost_of_living
    if depth_range is not None:
        if depth is None:
            raise InputError("a depth range needs the depth field", variable="depth")
        lo, hi = depth_range
        if lo is not None:
            ok = ok & (depth >= lo)
        if hi is not None:
            ok = ok & (depth <= hi)
    return ok


def annual_mean(monthly: xr.DataArray, *, time_dim: str = "time") -> xr.DataArray:
    """Annual means of monthly fields (plain mean of the months present, as Fig 5.30).

    Parameters
    ----------
    monthly : xarray.DataArray
        Monthly field with a datetime ``time_dim`` (units kept).
    time_dim : str, optional
        Name of the time dimension.

    Returns
    -------
    xarray.DataArray
        Dims (year, ...), same units.
    """
    out = monthly.groupby(f"{time_dim}.year").mean(time_dim)
    out.attrs = dict(monthly.attrs)
    out.attrs["provenance"] = (
        monthly.attrs.get("provenance", "") + "; annual mean of the monthly values"
    ).lstrip("; ")
    return out


def productivity_statistics(
    energy: xr.DataArray,
    ocean: xr.DataArray,
    latitude: xr.DataArray,
    *,
    feeding_radius: float | None = None,
    cost_of_living: float | None = None,
    depth: xr.DataArray | None = None,
    depth_range: tuple[float | None, float | None] | None = None,
    time_dim: str = "time",
) -> xr.Dataset:
    """Per-year food statistics of Fig 5.30-5.31 and the max / mean / min year maps.

    Parameters
    ----------
    energy : xarray.DataArray
        Seabed energy, cal m-2 d-1: monthly with a ``time_dim`` (annual means are taken) or
        already annual with a ``year`` dimension.
    ocean : xarray.DataArray of bool
        Ocean cells of the grid, dims (y, x).
    latitude : xarray.DataArray
        Cell-centre latitude, degrees north.
    feeding_radius : float, optional
        Feeding radius l (radius of the feeding area π·l², Eq 4.105), m.
    cost_of_living : float, optional
        Cost of living, cal d-1.
    depth : xarray.DataArray, optional
        Water depth, m positive down (for ``depth_range``).
    depth_range : tuple of float, optional
        Habitable depth range, m.
    time_dim : str, optional
        Name of the monthly time dimension.

    Returns
    -------
    xarray.Dataset
        ``seabed_energy_annual`` (year, y, x); ``habitable`` (year, y, x, bool);
        ``habitable_share`` and ``habitable_share_south_of_60`` (year; fraction of all ocean
        cells / of the ocean south of 60°S); ``years_habitable`` (y, x, count);
        ``seabed_energy_max``, ``seabed_energy_mean``, ``seabed_energy_min`` (y, x; per-cell
        max / mean / min over the annual means, cal m-2 d-1); attributes
        ``most_productive_year`` and ``least_productive_year`` (by habitable share) when the
        data are in memory.
    """
    annual = energy if "year" in energy.dims else annual_mean(energy, time_dim=time_dim)
    ocean = ocean.astype(bool)
    annual = annual.where(ocean)
    feeding_radius, cost_of_living = _species_defaults(feeding_radius, cost_of_living)
    threshold = habitability_threshold(feeding_radius, cost_of_living)
    habitable = is_habitable(annual, feeding_radius=feeding_radius, cost_of_living=cost_of_living,
                             depth=depth, depth_range=depth_range) & ocean
    south = ocean & (latitude <= -60.0)
    spatial = [d for d in ocean.dims]
    share = habitable.sum(spatial) / ocean.sum()
    share_south = (habitable & south).sum(spatial) / south.sum()
    prov = _provenance(
        f"habitable if pi*l^2*E >= C (l={feeding_radius} m, C={cost_of_living} cal d-1, "
        f"threshold {threshold:.2f} cal m-2 d-1, depth_range={depth_range})"
    )
    units = energy.attrs.get("units", "cal m-2 d-1")
    ds = xr.Dataset(
        {
            "seabed_energy_annual": annual,
            "habitable": habitable,
            "habitable_share": share,
            "habitable_share_south_of_60": share_south,
            "years_habitable": habitable.sum("year").where(ocean, 0).astype("int16"),
            "seabed_energy_max": annual.max("year"),
            "seabed_energy_mean": annual.mean("year"),
            "seabed_energy_min": annual.min("year"),
        }
    )
    ds["seabed_energy_annual"].attrs = {
        "long_name": "annual mean seabed energy", "units": units,
        "provenance": annual.attrs.get("provenance", prov)}
    ds["habitable"].attrs = {"long_name": "food covers the cost of living", "provenance": prov}
    ds["habitable_share"].attrs = {
        "long_name": "share of all ocean cells of the grid that are habitable", "units": "1",
        "provenance": prov}
    ds["habitable_share_south_of_60"].attrs = {
        "long_name": "share of the ocean south of 60 S that is habitable", "units": "1",
        "provenance": prov}
    ds["years_habitable"].attrs = {
        "long_name": "number of years the cell is habitable", "units": "1", "provenance": prov}
    for stat in ("max", "mean", "min"):
        ds[f"seabed_energy_{stat}"].attrs = {
            "long_name": f"{stat} over years of the annual mean seabed energy", "units": units,
            "provenance": _provenance(f"per-cell {stat} of the annual means (Fig 5.35 scenarios)"),
        }
    ds.attrs["habitability_threshold"] = threshold
    if share.chunks is None and share.sizes["year"]:
        values = np.asarray(share.values)
        ds.attrs["most_productive_year"] = int(share["year"][int(np.argmax(values))])
        ds.attrs["least_productive_year"] = int(share["year"][int(np.argmin(values))])
    return ds
