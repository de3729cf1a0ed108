"""CCSM POP time-mean velocity at 5 m from Debian's ``libncarg-data`` (``pop.nc``).

NCAR Graphics ships, as example data for its NCL scripts, one field of the Parallel Ocean
Program (POP) of the Community Climate System Model: ``/usr/share/ncarg/data/cdf/pop.nc``
(``apt-get install -y --no-install-recommends libncarg-data``). Layout (read from the file;
it carries no global provenance attributes):

* ``urot``, ``vrot`` (``nlat`` × ``nlon`` = 384 × 320, float32, ``centimeter/s``) — "Zonal" and
  "Meridional Velocity", ``cell_methods = "time: mean"``, at ``z_t = 500.622`` (cm, i.e. the
  first model level at 5 m); the "rot" names say the components are already rotated from the
  model's displaced-pole grid axes to east and north;
* ``lat2d``, ``lon2d`` — the 2-D latitudes and longitudes of the velocity (U) points, degrees
  (the nominal 1° gx1 grid of POP);
* ``t`` — potential temperature at the same level (not read).

The default environment uses it to hold the parametric Antarctic Slope / Coastal Current
against a real (model) field, and as an optional source of the currents in the Antarctic shelf
band (``FieldPhysics.shelf_currents = "pop"``; docs/decisions.md, Default environment). Like
every reader it returns the source's native grid, names and units; the builder converts units
and regrids.

Reference
---------
Smith, R. et al. (2010). The Parallel Ocean Program (POP) Reference Manual. Los Alamos
National Laboratory, LAUR-10-01853. NCAR (2019). NCAR Command Language / NCAR Graphics
example data (Debian package libncarg-data).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..._typing import PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import require_variables

__all__ = ["POP_FILE", "POP_INSTALL", "read_pop_velocity"]

#: Where Debian's libncarg-data puts the file.
POP_FILE = Path("/usr/share/ncarg/data/cdf/pop.nc")
#: How to install it.
POP_INSTALL = "apt-get install -y --no-install-recommends libncarg-data"


def read_pop_velocity(path: PathLike | None = None) -> xr.Dataset:
    """Read the POP time-mean 5 m velocity of ``pop.nc`` on its native curvilinear grid.

    Parameters
    ----------
    path : str or Path, optional
        The file; default :data:`POP_FILE`.

    Returns
    -------
    xarray.Dataset
        ``u_east``, ``v_north`` (dims ``(j, i)``, units ``cm s-1`` as in the file, NaN on the
        model's land), 2-D coordinates ``lon`` (degrees east, −180…180) and ``lat`` (degrees
        north); attributes ``depth`` (m) and ``provenance``.

    Raises
    ------
    InputError
        Missing file (with the apt command), unreadable file, missing variables, or velocity
        units other than cm s-1 / m s-1.
    """
    path = Path(path) if path is not None else POP_FILE
    if not path.is_file():
        raise InputError("file not found (CCSM POP velocity of libncarg-data)", source=path,
                         fix=f"install it with `{POP_INSTALL}`")
    try:
        ds = xr.open_dataset(path, decode_times=False)
    except (OSError, ValueError, RuntimeError, KeyError, TypeError) as exc:
        raise InputError(f"cannot be read as NetCDF ({type(exc).__name__}: {exc})",
                         source=path, fix=f"reinstall it (`{POP_INSTALL}`)") from None
    require_variables(ds, ("urot", "vrot", "lat2d", "lon2d"), source=path)
    out = {}
    for name, new in (("urot", "u_east"), ("vrot", "v_north")):
        da = ds[name]
        units = str(da.attrs.get("units", "")).strip().lower().replace(" ", "")
        if units in ("centimeter/s", "centimeters/s", "cm/s", "cms-1", "cm/sec"):
            units_out = "cm s-1"
        elif units in ("m/s", "ms-1", "meter/s", "meters/s"):
            units_out = "m s-1"
        else:
            raise InputError(f"unknown velocity units {da.attrs.get('units')!r}", source=path,
                             variable=name, fix="expected centimeter/s")
        values = np.asarray(da.values, float)
        values = np.where(np.abs(values) < 1e10, values, np.nan)  # fill values, if any
        comp = "eastward" if new == "u_east" else "northward"
        out[new] = xr.DataArray(values, dims=("j", "i"), attrs={
            "units": units_out, "long_name": f"POP time-mean {comp} velocity"})
    z_t = float(ds["urot"].attrs.get("z_t", np.nan))
    depth = z_t / 100.0 if np.isfinite(z_t) else np.nan  # POP's z_t is in cm
    lon = (np.asarray(ds["lon2d"].values, float) + 180.0) % 360.0 - 180.0
    lat = np.asarray(ds["lat2d"].values, float)
    prov = provenance(f"CCSM POP time-mean velocity at {depth:g} m (Debian libncarg-data "
                      f"{path.name}; the file has no provenance attributes)", "unknown years",
                      "urot/vrot as eastward/northward")
    res = xr.Dataset(out, coords={"lon": (("j", "i"), lon, {"units": "degrees_east"}),
                                  "lat": (("j", "i"), lat, {"units": "degrees_north"})},
                     attrs={"depth": depth, "provenance": prov})
    for var in res.data_vars:
        res[var].attrs["provenance"] = prov
    return res
