"""NASA Earth Observations (NEO) monthly chlorophyll and cloud fraction.

The thesis downloads the MODIS monthly chlorophyll-a (``MY1DMM_CHLORA``, Hu et al. 2012) and
cloud fraction (``MODAL2_M_CLD_FR``) at 3600 × 1800 pixels of 0.1° on EPSG:4326 and reprojects
them with GDAL to EPSG:3031 (Sec 4.7.1). NEO serves each month in three forms, all read here:

* float GeoTIFF (``*.FLOAT.TIFF``): physical values, 99999 = no data;
* palette GeoTIFF (8-bit index with a colour table): chlorophyll on a logarithmic scale
  0.01–65 mg m⁻³, cloud fraction on a linear scale 0–1; 255 (and the file's nodata 0)
  = no data (land, cloud, ice). See :class:`PaletteScale`;
* CSV: a header row ``lat/lon, lon₁ … lonₙ`` then one row per latitude ``lat, v₁ … vₙ``,
  99999 = no data.

For the chlorophyll palette, the default decoding :data:`NEO_CHL_PALETTE` is the fit of the
palette index against NEO's float composite given in ``../shared/data/neo_modis_chl/README.md``,
``chl = 10**(−1.9947 + 0.015066·b)`` for 1 ≤ b ≤ 254 (residual ≈ 0.02 decades); the nominal
log scale from 0.01 to 65 mg m⁻³ over indices 1–254 is :meth:`PaletteScale.logarithmic`.

Reference
---------
Hu, C., Lee, Z. & Franz, B. (2012). Chlorophyll a algorithms for oligotrophic oceans.
J. Geophys. Res. 117, C01011. doi:10.1029/2011JC007395
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Self, TypedDict

import numpy as np
import pandas as pd
import xarray as xr

from ..._typing import ArrayLike, PathLike
from ...errors import InputError
from ..grid import provenance
from ._common import date_from_name, finish, geographic, open_raster, require_file

__all__ = [
    "NEO_CHL_PALETTE",
    "NEO_CLOUD_PALETTE",
    "PaletteScale",
    "read_neo_csv",
    "read_neo_geotiff",
    "read_neo_series",
]

NEO_NODATA = 99999.0


@dataclass(frozen=True)
class PaletteScale:
    """Decoding of an 8-bit NEO palette index b into a physical value.

    ``value = 10**(offset + slope·b)`` when *log*, else ``offset + slope·b``, for
    ``first ≤ b ≤ last``; other indices are no data.
    """

    offset: float
    slope: float
    log: bool = True
    first: int = 1
    last: int = 254

    @classmethod
    def logarithmic(cls, vmin: float, vmax: float, first: int = 1, last: int = 254) -> Self:
        """Log scale with *vmin* at index *first* and *vmax* at *last*."""
        slope = (np.log10(vmax) - np.log10(vmin)) / (last - first)
        return cls(np.log10(vmin) - slope * first, slope, True, first, last)

    @classmethod
    def linear(cls, vmin: float, vmax: float, first: int = 0, last: int = 254) -> Self:
        """Linear scale with *vmin* at index *first* and *vmax* at *last*."""
        slope = (vmax - vmin) / (last - first)
        return cls(vmin - slope * first, slope, False, first, last)

    def decode(self, index: ArrayLike) -> np.ndarray:
        """Physical values (float32) of palette indices; NaN outside [first, last]."""
        b = np.asarray(index)
        value = self.offset + self.slope * b.astype("float64")
        if self.log:
            value = 10.0**value
        ok = (b >= self.first) & (b <= self.last)
        return np.where(ok, value, np.nan).astype("float32")


#: Chlorophyll-a palette (mg m⁻³), README fit against the float composite.
NEO_CHL_PALETTE = PaletteScale(-1.9947, 0.015066, True, 1, 254)
#: Cloud fraction palette (1), linear 0–1 over indices 0–254 (assumption; 255 = no data).
NEO_CLOUD_PALETTE = PaletteScale.linear(0.0, 1.0, 0, 254)

class _Product(TypedDict):
    """What the reader needs to know of one NEO product."""

    name: str
    units: str
    palette: PaletteScale
    standard_name: str
    long_name: str
    code: str
    dataset: str


_PRODUCTS: dict[str, _Product] = {
    "chlorophyll": _Product(name="chlor_a", units="mg m-3", palette=NEO_CHL_PALETTE,
                            standard_name="mass_concentration_of_chlorophyll_a_in_sea_water",
                            long_name="MODIS-Aqua chlorophyll-a concentration",
                            code="MY1DMM_CHLORA", dataset="neo_chlorophyll"),
    "cloud_fraction": _Product(name="cloud_fraction", units="1", palette=NEO_CLOUD_PALETTE,
                               standard_name="cloud_area_fraction",
                               long_name="MODIS cloud fraction", code="MODAL2_M_CLD_FR",
                               dataset="neo_cloud_fraction"),
}


def _product(product: str | None, path: Path) -> str:
    if product is None:
        product = "cloud_fraction" if "CLD" in path.name.upper() else "chlorophyll"
    if product not in _PRODUCTS:
        raise InputError(f"unknown NEO product {product!r}", source=path, variable="product",
                         fix=f"use one of {', '.join(_PRODUCTS)}")
    return product


def _finish(da: xr.DataArray, path: Path, product: str, how: str) -> xr.DataArray:
    meta = _PRODUCTS[product]
    values = da.values
    finite = np.isfinite(values)
    if product == "cloud_fraction" and finite.any() and np.nanmax(values) > 1.5:
        da = da / 100.0  # NEO float cloud fraction may be given in percent
        how += "; percent / 100"
    date = date_from_name(path)
    if date is not None:
        da = da.assign_coords(time=date)
    prov = provenance(f"NASA NEO {meta['code']} ({path.name})", str(date or "unknown"), how)
    return finish(da, meta["name"], units=meta["units"], long_name=meta["long_name"],
                  standard_name=meta["standard_name"], prov=prov)


def read_neo_geotiff(path: PathLike, product: str | None = None,
                     palette: PaletteScale | None = None) -> xr.DataArray:
    """Read a NEO GeoTIFF (float or palette) as a DataArray ``(lat, lon)`` on EPSG:4326.

    Parameters
    ----------
    path : str or Path
        ``MY1DMM_CHLORA_YYYY-MM.TIFF`` (palette), ``…FLOAT.TIFF`` (float) or the cloud
        fraction equivalents.
    product : {"chlorophyll", "cloud_fraction"}, optional
        Guessed from the file name (``CLD`` → cloud fraction).
    palette : PaletteScale, optional
        Decoding of 8-bit files; defaults to the product's scale.

    Returns
    -------
    xarray.DataArray
        ``chlor_a`` (mg m⁻³) or ``cloud_fraction`` (1), NaN where no data, scalar ``time``
        coordinate from the file name, CRS EPSG:4326.
    """
    path = Path(path)
    product = _product(product, path)
    raw = open_raster(path, _PRODUCTS[product]["dataset"]).squeeze("band", drop=True)
    if raw.rio.crs is None:
        raise InputError("GeoTIFF has no CRS", source=path, variable="spatial_ref",
                         fix="NEO GeoTIFFs are EPSG:4326; download the file again")
    crs = raw.rio.crs
    if raw.dtype == np.uint8:
        scale = palette or _PRODUCTS[product]["palette"]
        values = scale.decode(raw.values)
        how = (f"palette index decoded: {'10**' if scale.log else ''}({scale.offset:.5g} + "
               f"{scale.slope:.5g} b), valid {scale.first}..{scale.last}")
    elif np.issubdtype(raw.dtype, np.floating):
        values = raw.values.astype("float32")
        values = np.where((values >= NEO_NODATA * 0.999) | (values < 0), np.nan, values)
        how = "float GeoTIFF, 99999 = no data"
    else:
        raise InputError(f"unexpected data type {raw.dtype}", source=path,
                         variable=_PRODUCTS[product]["name"],
                         fix="expected NEO float (float32) or palette (uint8) GeoTIFF")
    da = xr.DataArray(values, dims=("lat", "lon"),
                      coords={"lat": raw["y"].values, "lon": raw["x"].values})
    da = geographic(da).rio.write_crs(crs)
    if not np.isfinite(values).any():
        raise InputError("no valid pixel (all no data)", source=path,
                         variable=_PRODUCTS[product]["name"],
                         fix="check the file (an empty month) or drop it")
    return _finish(da, path, product, how)


def read_neo_csv(path: PathLike, product: str | None = None) -> xr.DataArray:
    """Read a NEO CSV export (``lat/lon`` header row of longitudes, one row per latitude)."""
    path = require_file(Path(path), None)
    product = _product(product, path)
    try:
        table = pd.read_csv(path, index_col=0)
        lon = table.columns.astype(float).to_numpy()
        lat = table.index.astype(float).to_numpy()
        values = table.to_numpy(dtype="float32")
    except (ValueError, TypeError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot be read as a NEO CSV ({exc})", source=path,
                         fix="expected a 'lat/lon' header row of longitudes and one row per "
                         "latitude") from None
    if values.ndim != 2 or values.size == 0 or lon.size != values.shape[1]:
        raise InputError("CSV table is empty or ragged", source=path,
                         variable=_PRODUCTS[product]["name"])
    values = np.where(values >= NEO_NODATA * 0.999, np.nan, values)
    da = xr.DataArray(values, dims=("lat", "lon"), coords={"lat": lat, "lon": lon})
    da = geographic(da)
    if not np.isfinite(values).any():
        raise InputError("no valid value (all 99999)", source=path,
                         variable=_PRODUCTS[product]["name"])
    return _finish(da, path, product, "NEO CSV, 99999 = no data")


def read_neo_series(paths: Iterable[PathLike], product: str | None = None) -> xr.DataArray:
    """Read several monthly NEO files (GeoTIFF or CSV) into one DataArray ``(time, lat, lon)``.

    Months whose field is all no data raise :class:`InputError` naming the file.
    """
    fields = []
    for p in sorted(Path(p) for p in paths):
        reader = read_neo_csv if p.suffix.lower() == ".csv" else read_neo_geotiff
        da = reader(p, product)
        if "time" not in da.coords:
            raise InputError("no date in the file name", source=p, variable="time",
                             fix="keep NEO's names, e.g. MY1DMM_CHLORA_2015-01.TIFF")
        fields.append(da)
    if not fields:
        raise InputError("no NEO files given", variable="paths")
    out = xr.concat(fields, dim="time", combine_attrs="drop_conflicts")
    if np.unique(out.time.values).size != out.sizes["time"]:
        raise InputError("the same month appears twice in the NEO files",
                         variable="time", fix="pass one file per month")
    out.attrs["provenance"] = (
        f"{fields[0].attrs['provenance']}; series of {len(fields)} files, "
        f"{str(fields[0].time.values)[:10]} to {str(fields[-1].time.values)[:10]}"
    )
    return out.rio.write_crs("EPSG:4326")
