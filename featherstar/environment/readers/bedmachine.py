"""BedMachine Antarctica (NetCDF): ice thickness, surface, bed and mask → ice-shelf mask.

The thesis takes the ice thickness from BedMachine (Morlighem et al., 2019) and determines
floating ice shelves "from the surface and ice thickness" (Sec 4.7). BedMachine v1–v3 NetCDF
files hold, on EPSG:3031 at 500 m, the 1-D ``x``, ``y`` (y decreasing) and 2-D ``thickness``,
``surface``, ``bed``, ``firn`` (m) and ``mask`` (0 ocean, 1 ice-free land, 2 grounded ice,
3 floating ice, 4 Lake Vostok).

Reference
---------
Morlighem, M. et al. (2020). Deep glacial troughs and stabilizing ridges unveiled beneath the
margins of the Antarctic ice sheet. Nat. Geosci. 13, 132–137. Data: NSIDC-0756,
doi:10.5067/FPSU0V1MWUB6
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import open_netcdf, require_variables

__all__ = ["BEDMACHINE_MASK", "ice_shelf_mask", "read_bedmachine"]

#: Meaning of the BedMachine ``mask`` values.
BEDMACHINE_MASK = {0: "ocean", 1: "ice_free_land", 2: "grounded_ice", 3: "floating_ice",
                   4: "lake_vostok"}
#: Densities (kg m⁻³) of ice and sea water for the flotation criterion.
RHO_ICE, RHO_SEAWATER = 917.0, 1027.0

_UNITS = {"thickness": "m", "surface": "m", "bed": "m", "firn": "m", "mask": "1"}
_LONG = {
    "thickness": "ice thickness",
    "surface": "ice or land surface elevation (positive up)",
    "bed": "bed elevation (positive up)",
    "firn": "firn air content",
    "mask": "BedMachine mask (0 ocean, 1 land, 2 grounded ice, 3 floating ice, 4 Vostok)",
}


def read_bedmachine(path: PathLike, variables: Sequence[str] = ("thickness", "surface", "mask")
                    ) -> xr.Dataset:
    """Read BedMachine Antarctica fields on their native 500 m EPSG:3031 grid.

    Parameters
    ----------
    path : str or Path
        ``BedMachineAntarctica-v3.nc`` (or v1/v2).
    variables : sequence of str
        Fields to read (``thickness``, ``surface``, ``bed``, ``firn``, ``mask``).

    Returns
    -------
    xarray.Dataset
        The variables with CF attributes and provenance, CRS EPSG:3031.
    """
    path = Path(path)
    ds = open_netcdf(path, "bedmachine_antarctica")
    require_variables(ds, ["x", "y", *variables], source=path)
    version = str(ds.attrs.get("version", ds.attrs.get("Title", "BedMachine Antarctica")))
    out = xr.Dataset(coords={"y": ds["y"].values.astype(float), "x": ds["x"].values.astype(float)})
    for name in variables:
        da = ds[name]
        if da.dims != ("y", "x"):
            raise InputError(f"expected dims (y, x), found {da.dims}", source=path, variable=name)
        values = da.values
        out[name] = (("y", "x"), values.astype("float32") if name != "mask" else values)
        out[name].attrs = {
            "long_name": _LONG.get(name, name),
            "units": _UNITS.get(name, da.attrs.get("units", "")),
            "provenance": provenance(f"BedMachine Antarctica ({path.name})", version),
        }
    out["x"].attrs = {"standard_name": "projection_x_coordinate", "units": "m"}
    out["y"].attrs = {"standard_name": "projection_y_coordinate", "units": "m"}
    return out.rio.write_crs("EPSG:3031")


def ice_shelf_mask(ds: xr.Dataset, tolerance: float = 5.0) -> xr.DataArray:
    """Floating ice (ice shelves), from the BedMachine mask or from surface and thickness.

    With a ``mask`` variable, floating ice is ``mask == 3``. Without it (or for regridded,
    non-integer masks) the flotation criterion is used: ice of thickness H > 0 floats when
    its surface s satisfies ``s ≤ H (1 − ρ_i/ρ_w) + tolerance`` (hydrostatic freeboard,
    ρ_i = 917, ρ_w = 1027 kg m⁻³; the tolerance covers firn air).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`read_bedmachine` (native or regridded).
    tolerance : float, default 5
        Freeboard tolerance (m).

    Returns
    -------
    xarray.DataArray of bool, named ``ice_shelf``.
    """
    if "mask" in ds and np.issubdtype(ds["mask"].dtype, np.integer):
        shelf = ds["mask"] == 3
        how = "BedMachine mask == 3 (floating ice)"
    else:
        require_variables(ds, ["thickness", "surface"], source="BedMachine dataset")
        h, s = ds["thickness"], ds["surface"]
        shelf = (h > 0) & (s <= h * (1.0 - RHO_ICE / RHO_SEAWATER) + tolerance)
        how = f"flotation: thickness > 0 and surface <= 0.107 thickness + {tolerance} m"
    shelf = shelf.rename("ice_shelf")
    base = next(iter(ds.data_vars.values())).attrs.get("provenance", "BedMachine")
    shelf.attrs = {"long_name": "floating ice shelf", "provenance": f"{base}; {how}"}
    return shelf
