"""The observed default fields: MODIS chlorophyll, the real sea-ice years, ASPeCt thickness.

The default environment (``featherstar env build --source demo``) takes its ocean
chlorophyll and its sea ice from the observations packaged with FeatherStar
(:mod:`.packing`, ``featherstar/data/observed``), so the habitat every dispersal result rests
on is observed, not invented (docs/decisions.md, "The default environment"):

* **chlorophyll** — the thesis's own product (Sec 4.7.1), NASA NEO MODIS-Aqua monthly
  chlorophyll-a (MY1DMM_CHLORA, 0.1°) of 2015-01 and 2015-08 … 2016-07: a monthly
  climatology (:func:`chlorophyll_climatology`; the two Januaries averaged, cloud gaps filled
  from the neighbouring months, then from ≥ 3 of the 8 neighbouring pixels), bilinear to the
  grid, remaining ocean gaps from the nearest value; seen only where the ice cover of the
  year is < ½ (satellite chlorophyll where the satellite sees open water, thesis Sec 4.7.1;
  the ice algae take over under the ice, Eq 4.91). One real year exists, so every year
  repeats it (:data:`CHLOROPHYLL_YEARS_RULE`);
* **ice cover** — from the monthly NSIDC-0051 15 % edge of each real year
  (:func:`ice_cover_from_edge`), opened where the satellite saw open water south of the
  edge of its own month (coastal polynyas and the summer-open shelf,
  :func:`polynya_mask`);
* **ice thickness** — the ASPeCt ship observations by region and season (Worby et al.
  2008, :func:`aspect_thickness`) times the cover (GIOMAS-like effective thickness).

References
----------
Cavalieri, D. J. et al. NSIDC-0051, NASA NSIDC DAAC. Hu, C., Lee, Z. & Franz, B. (2012)
J. Geophys. Res. 117, C01011. Worby, A. P. et al. (2008) J. Geophys. Res. 113, C05S92.
Arrigo, K. R. & van Dijken, G. L. (2003) J. Geophys. Res. 108(C8), 3271 (coastal polynyas).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .. import __version__
from .._typing import BoolArray, FloatArray, PathLike
from ..errors import InputError
from .grid import provenance
from .packing import ASPECT_FILE, EDGE_FILE, NEO_FILE, PACKED_DIR

__all__ = [
    "ASPECT_REGIONS",
    "CHLOROPHYLL_YEARS_RULE",
    "EDGE_COVER_WIDTH",
    "aspect_thickness",
    "chlorophyll_climatology",
    "edge_at_longitudes",
    "ice_cover_from_edge",
    "january_difference",
    "observed_ice_years",
    "observed_monthly",
    "polynya_mask",
    "read_aspect_table",
    "read_packed_chlorophyll",
    "read_packed_ice_edge",
]

#: Latitude distance over which the ice concentration rises from 15 % at the edge to 100 %,
#: degrees (≈ 110 km, the width of the marginal ice zone: Strong & Rigor 2013).
EDGE_COVER_WIDTH = 1.0
#: Cover at and above which the satellite sees no water (chlorophyll masked, as the
#: parametric default and the NEO files: land, cloud and ice are no data).
ICE_MASK_COVER = 0.5
#: What the build does about the unknown year-to-year variation of the chlorophyll.
CHLOROPHYLL_YEARS_RULE = ("the one observed year (2015-16) repeated in every year; the years "
                          "differ by their observed sea ice only")
#: ASPeCt sectors (Worby et al. 2008): name → (west, east) longitude, degrees east.
ASPECT_REGIONS = {
    "Weddell W": (-60.0, -45.0),
    "Weddell E": (-45.0, 20.0),
    "Indian": (20.0, 90.0),
    "West Pacific": (90.0, 160.0),
    "Ross": (160.0, 230.0),
    "Bellingshausen-Amundsen": (230.0, 300.0),
}
#: Calendar month → ASPeCt season.
_SEASON = {12: "summer", 1: "summer", 2: "summer", 3: "autumn", 4: "autumn", 5: "autumn",
           6: "winter", 7: "winter", 8: "winter", 9: "spring", 10: "spring", 11: "spring"}


def _packed(name: str, folder: PathLike | None) -> Path:
    path = Path(folder or PACKED_DIR) / name
    if not path.is_file():
        raise InputError("packaged observation file missing", source=path,
                         fix="reinstall featherstar, or remake it with `python -m "
                             "featherstar.environment.packing RAW_DIR`")
    return path


def _prov(source: str, processing: str) -> str:
    return provenance(source, f"featherstar {__version__}", "observed: " + processing)


# ---------------------------------------------------------------------------------------------
# Readers of the packaged files
# ---------------------------------------------------------------------------------------------
def read_packed_chlorophyll(folder: PathLike | None = None) -> xr.DataArray:
    """The packaged NEO months as chlorophyll-a [mg m-3] ``(time, lat, lon)``, NaN = no data.

    Parameters
    ----------
    folder : str or Path, optional
        Folder of the packed files (default the package's ``data/observed``).

    Returns
    -------
    xarray.DataArray
        float32, decoded with the palette of the file's attributes (``10**(offset +
        slope·index)``); its attributes carry the source, citation and licence.
    """
    from .readers.neo import PaletteScale

    path = _packed(NEO_FILE, folder)
    with xr.open_dataset(path, engine="netcdf4") as ds:
        index = ds["chl_index"].load()
        attrs = dict(ds.attrs)
    a = index.attrs
    scale = PaletteScale(float(a["offset"]), float(a["slope"]), True, int(a["first_index"]),
                         int(a["last_index"]))
    chl = xr.DataArray(scale.decode(index.values), dims=index.dims, coords=index.coords,
                       name="chlor_a", attrs={"units": "mg m-3", **attrs,
                                              "file": str(path)})
    return chl


def read_packed_ice_edge(folder: PathLike | None = None) -> xr.DataArray:
    """The packaged monthly ice-edge latitude [degrees north] ``(year, month, lon)``."""
    path = _packed(EDGE_FILE, folder)
    with xr.open_dataset(path, engine="netcdf4") as ds:
        edge = ds["edge_lat"].load()
        edge.attrs.update({k: v for k, v in ds.attrs.items()}, file=str(path))
    return edge


def observed_ice_years(folder: PathLike | None = None) -> tuple[int, int]:
    """First and last year of the packaged NSIDC ice edge (the years the default ice allows)."""
    edge = read_packed_ice_edge(folder)
    return int(edge["year"].min()), int(edge["year"].max())


def read_aspect_table(folder: PathLike | None = None) -> dict[tuple[str, str], float]:
    """The ASPeCt table: (region, season) → mean ice thickness [m]."""
    path = _packed(ASPECT_FILE, folder)
    with path.open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    return {(r["region"], r["season"]): float(r["thickness_m"]) for r in rows}


# ---------------------------------------------------------------------------------------------
# Pure models
# ---------------------------------------------------------------------------------------------
def chlorophyll_climatology(chl: xr.DataArray, min_neighbours: int = 3) -> xr.DataArray:
    """Monthly climatology ``(month, lat, lon)`` of monthly chlorophyll with cloud gaps filled.

    The months of each calendar month are averaged (NaN-skipping); a gap is then filled
    with the mean of the previous and next calendar months where they have values, and a
    gap still left with the mean of its 8 neighbouring pixels where at least
    *min_neighbours* have values (one pass; longitude periodic).

    Parameters
    ----------
    chl : xarray.DataArray (time, lat, lon)
        Monthly chlorophyll-a [mg m-3], NaN where not seen.
    min_neighbours : int
        Least number of valid neighbours for the spatial fill (3 of 8).

    Returns
    -------
    xarray.DataArray
        ``(month, lat, lon)`` for months 1–12 [mg m-3]; NaN where neither fill applies
        (under the ice and in the polar night).
    """
    months = chl["time"].dt.month.values
    values = np.asarray(chl.values, float)
    clim = np.full((12, *values.shape[1:]), np.nan)
    for m in range(1, 13):
        sel = values[months == m]
        seen = np.isfinite(sel)
        n = seen.sum(axis=0)
        if sel.size:
            clim[m - 1] = np.where(n > 0, np.where(seen, sel, 0.0).sum(axis=0)
                                   / np.maximum(n, 1), np.nan)
    before, after = np.roll(clim, 1, axis=0), np.roll(clim, -1, axis=0)
    pair = np.stack([before, after])
    n_pair = np.isfinite(pair).sum(axis=0)
    with np.errstate(invalid="ignore"):
        pair_mean = np.where(n_pair > 0, np.nansum(pair, axis=0) / np.maximum(n_pair, 1),
                             np.nan)
    clim = np.where(np.isfinite(clim), clim, pair_mean)
    valid = np.isfinite(clim)
    total = np.zeros_like(clim)
    count = np.zeros(clim.shape, int)
    filled = np.where(valid, clim, 0.0)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy == dx == 0:
                continue
            shifted_v = np.roll(filled, dx, axis=2)
            shifted_m = np.roll(valid, dx, axis=2)
            if dy:
                shifted_v = np.roll(shifted_v, dy, axis=1)
                shifted_m = np.roll(shifted_m, dy, axis=1)
                edge = 0 if dy == 1 else -1
                shifted_m[:, edge] = False
            total += np.where(shifted_m, shifted_v, 0.0)
            count += shifted_m
    with np.errstate(invalid="ignore", divide="ignore"):
        neighbour = np.where(count >= min_neighbours, total / np.maximum(count, 1), np.nan)
    clim = np.where(valid, clim, neighbour)
    coords = {"month": np.arange(1, 13), "lat": chl["lat"].values, "lon": chl["lon"].values}
    return xr.DataArray(clim.astype("float32"), dims=("month", "lat", "lon"), coords=coords,
                        name="chlor_a", attrs={"units": "mg m-3"})


def edge_at_longitudes(edge: FloatArray, edge_lon: FloatArray, lon: FloatArray) -> FloatArray:
    """Ice-edge latitude at arbitrary longitudes, linear and periodic in longitude.

    Parameters
    ----------
    edge : ndarray (..., n)
        Edge latitude [degrees north] at the *n* whole longitudes *edge_lon* (a regular
        global series, e.g. −180 … 179); NaN gaps are bridged along the longitude first.
    edge_lon : ndarray (n,)
        Their longitudes, degrees east, ascending, spacing 360/n.
    lon : ndarray
        Longitudes of the cells, degrees east (any range).

    Returns
    -------
    ndarray (..., *lon.shape)
        Edge latitude at every cell.
    """
    edge = _bridge_gaps(np.asarray(edge, float))
    n = edge.shape[-1]
    step = 360.0 / n
    pos = np.mod(np.asarray(lon, float) - float(edge_lon[0]), 360.0) / step
    i0 = np.floor(pos).astype(int) % n
    w = pos - np.floor(pos)
    i1 = (i0 + 1) % n
    return edge[..., i0] * (1.0 - w) + edge[..., i1] * w


def _bridge_gaps(edge: FloatArray) -> FloatArray:
    """NaN gaps along the last (periodic) axis filled linearly; all-NaN rows stay NaN."""
    flat = edge.reshape(-1, edge.shape[-1]).copy()
    n = flat.shape[1]
    x = np.arange(n)
    gappy = ~np.isfinite(flat).all(axis=1) & np.isfinite(flat).any(axis=1)
    for i in np.flatnonzero(gappy):
        ok = np.isfinite(flat[i])
        xs = np.concatenate([x[ok] - n, x[ok], x[ok] + n])
        flat[i, ~ok] = np.interp(x[~ok], xs, np.tile(flat[i, ok], 3))
    return flat.reshape(edge.shape)


def ice_cover_from_edge(lat: FloatArray, edge_lat: FloatArray,
                        width: float = EDGE_COVER_WIDTH) -> FloatArray:
    """Sea-ice concentration [0–1] south of a 15 % edge.

    ``cover = 0`` north of the edge, ``0.15 + 0.85·(φ_edge − φ)/width`` south of it, capped
    at 1: the marginal ice zone (15–100 %) *width* degrees wide, pack ice beyond.

    Parameters
    ----------
    lat : ndarray
        Cell latitude, degrees north (negative south).
    edge_lat : ndarray
        Edge latitude at the cell, degrees north (broadcast against *lat*).
    width : float
        Width of the marginal ice zone, degrees latitude (:data:`EDGE_COVER_WIDTH`).
    """
    south = np.asarray(edge_lat, float) - np.asarray(lat, float)
    cover = np.clip(0.15 + 0.85 * south / width, 0.0, 1.0)
    return np.where(south >= 0.0, cover, 0.0)


def aspect_thickness(lon: FloatArray, month: int, table: dict[tuple[str, str], float]
                     ) -> FloatArray:
    """ASPeCt mean sea-ice thickness [m] of the sector of each longitude in *month*.

    Parameters
    ----------
    lon : ndarray
        Longitudes, degrees east.
    month : int
        Calendar month 1–12 (summer Dec–Feb, autumn Mar–May, winter Jun–Aug, spring
        Sep–Nov).
    table : dict
        :func:`read_aspect_table`.
    """
    east = np.mod(np.asarray(lon, float) + 60.0, 360.0) - 60.0  # −60 … 300
    out = np.full(east.shape, np.nan)
    for name, (west, east_end) in ASPECT_REGIONS.items():
        out = np.where((east >= west) & (east < east_end), table[(name, _SEASON[month])], out)
    return out


def polynya_mask(seen_open: BoolArray, source_cover: FloatArray) -> BoolArray:
    """Cells the satellite saw as open water although the 15 % edge of the month says ice.

    Parameters
    ----------
    seen_open : ndarray of bool
        NEO has a chlorophyll value (the satellite saw water) in the cell.
    source_cover : ndarray
        Ice cover of the same month from the edge (:func:`ice_cover_from_edge`).

    Returns
    -------
    ndarray of bool
        Coastal polynyas and the summer-open shelf that the outer edge misses.
    """
    return np.asarray(seen_open, bool) & (np.asarray(source_cover, float) >= ICE_MASK_COVER)


# ---------------------------------------------------------------------------------------------
# The observed monthly fields on the model grid
# ---------------------------------------------------------------------------------------------
def _nearest_fill(values: FloatArray, ocean: BoolArray) -> FloatArray:
    """Ocean NaNs of each (y, x) layer from the nearest valid value of the same layer."""
    from scipy.ndimage import distance_transform_edt

    out = values.copy()
    for k in range(values.shape[0]):
        layer = out[k]
        missing = ~np.isfinite(layer)
        if missing.all() or not (missing & ocean).any():
            continue
        idx = distance_transform_edt(missing, return_distances=False, return_indices=True)
        layer[missing & ocean] = layer[tuple(i[missing & ocean] for i in idx)]
    return np.where(ocean[None], out, np.nan)


def _year_edges(edge: xr.DataArray, time: pd.DatetimeIndex) -> FloatArray:
    """Edge latitude (time, lon) of every month of *time*; a missing month from the mean."""
    first, last = int(edge["year"].min()), int(edge["year"].max())
    years = time.year.values
    if years.min() < first or years.max() > last:
        raise InputError(f"years {years.min()}-{years.max()} outside the observed sea-ice "
                         f"years {first}-{last}", variable="years",
                         fix=f"build years within {first}-{last}, or use --ice parametric "
                             "or a real ice dataset")
    values = np.asarray(edge.sel(year=xr.DataArray(years), month=xr.DataArray(
        time.month.values)).values, float)
    clim = np.asarray(edge.mean("year", skipna=True).values, float)
    empty = ~np.isfinite(values).any(axis=1)
    values[empty] = clim[time.month.values[empty] - 1]
    return values


def observed_monthly(grid: xr.Dataset, ocean: xr.DataArray, time: pd.DatetimeIndex, *,
                     folder: PathLike | None = None, chunk_x: int = 401,
                     ice: bool = True, chlorophyll: bool = True,
                     ice_cover: xr.DataArray | None = None,
                     ice_edge_shift: float = 0.0) -> dict[str, xr.DataArray]:
    """Lazy (time, y, x) observed chlorophyll, ice cover and effective ice thickness.

    Parameters
    ----------
    grid : xarray.Dataset
        Model grid (:func:`.grid.polar_stereographic_grid`: ``lon``, ``lat`` in degrees).
    ocean : xarray.DataArray of bool (y, x)
        Ocean cells.
    time : pandas.DatetimeIndex
        The months of the build (within the packaged ice years).
    folder : str or Path, optional
        Folder of the packed files (default the package's).
    chunk_x : int
        Columns per dask chunk.
    ice, chlorophyll : bool
        Which observed fields to return.
    ice_cover : xarray.DataArray (time, y, x), optional
        The build's ice cover when it is not the observed one (the chlorophyll is masked
        where it is ≥ ½); default the observed cover.
    ice_edge_shift : float
        Degrees latitude (positive north) added to the edge of every month before the cover
        is computed (a what-if, :mod:`.perturbation`); the polynya mask stays that of the
        observed edge.

    Returns
    -------
    dict
        ``chl_sat`` [mg m-3], ``ice_cover`` [1], ``ice_thickness`` [m] as asked, dask-backed,
        each with an ``observed`` provenance naming the product and years.
    """
    import dask.array as da

    from .readers import pad_longitudes, regrid_to
    from .readers._common import geographic

    lon = np.asarray(grid["lon"].values, float)
    lat = np.asarray(grid["lat"].values, float)
    ocean_np = np.asarray(ocean.values, bool)
    ny, nx = lat.shape
    cx = min(chunk_x, nx)
    midx = time.month.values - 1
    dims = ("time", "y", "x")
    coords = {"time": time, "y": grid["y"].values, "x": grid["x"].values}
    out: dict[str, xr.DataArray] = {}

    edge = read_packed_ice_edge(folder)
    edges = _year_edges(edge, time) + float(ice_edge_shift)
    edge_lon = np.asarray(edge["lon"].values, float)
    chl_raw = read_packed_chlorophyll(folder)
    sources = pd.DatetimeIndex(chl_raw["time"].values)
    seen = regrid_to(pad_longitudes(geographic(chl_raw.notnull().astype("float32"))), grid,
                     "bilinear")
    seen_open = np.nan_to_num(np.asarray(seen.values, float)) > 0.5
    src_edges = np.asarray(edge.sel(year=xr.DataArray(sources.year.values),
                                    month=xr.DataArray(sources.month.values)).values, float)
    src_cover = ice_cover_from_edge(lat[None], edge_at_longitudes(src_edges, edge_lon, lon))
    polynya = np.zeros((12, ny, nx), bool)
    for k, month in enumerate(sources.month.values):
        polynya[month - 1] |= polynya_mask(seen_open[k], src_cover[k]) & ocean_np
    src_names = f"NASA NEO MODIS-Aqua MY1DMM_CHLORA {sources[0]:%Y-%m} ... {sources[-1]:%Y-%m}"
    years = f"{time.year.min()}-{time.year.max()}"

    def cover_block(t: np.ndarray, lat_b: np.ndarray, lon_b: np.ndarray,
                    ocean_b: np.ndarray) -> np.ndarray:
        k = t[:, 0, 0]
        e = edge_at_longitudes(edges[k], edge_lon, lon_b[0])
        return np.where(ocean_b, ice_cover_from_edge(lat_b, e), 0.0)

    t_arr = da.arange(time.size, chunks=12)[:, None, None]
    lat_d = da.from_array(lat, chunks=(ny, cx))[None]
    lon_d = da.from_array(lon, chunks=(ny, cx))[None]
    ocean_d = da.from_array(ocean_np, chunks=(ny, cx))[None]
    cover = da.map_blocks(cover_block, t_arr, lat_d, lon_d, ocean_d, dtype=float,
                          chunks=(t_arr.chunks[0], (ny,), lat_d.chunks[2]))
    cover = cover * ~da.from_array(polynya, chunks=(12, ny, cx))[midx]
    ice_prov = _prov(f"NSIDC-0051 15 % sea-ice edge, monthly, {years} (packaged: "
                     f"{EDGE_FILE}; {edge.attrs.get('citation', '')})",
                     f"cover 0.15 at the edge rising to 1 over {EDGE_COVER_WIDTH} deg south; "
                     + (f"edge moved {ice_edge_shift:+g} deg latitude (what-if); "
                        if ice_edge_shift else "")
                     + f"opened where {src_names} saw open water south of its own month's edge "
                     "(coastal polynyas, summer-open shelf)")
    if ice:
        table = read_aspect_table(folder)
        h = np.stack([aspect_thickness(lon, m, table) for m in range(1, 13)])
        thick = cover * da.from_array(h, chunks=(12, ny, cx))[midx]
        out["ice_cover"] = xr.DataArray(cover, dims=dims, coords=coords, name="ice_cover",
                                        attrs={"long_name": "sea-ice cover", "units": "1",
                                               "provenance": ice_prov})
        out["ice_thickness"] = xr.DataArray(thick, dims=dims, coords=coords,
                                            name="ice_thickness", attrs={
            "long_name": "effective sea-ice thickness (cover x ice thickness)", "units": "m",
            "provenance": _prov(f"ASPeCt ship observations by region and season (Worby et al."
                                f" 2008 Table 3; packaged: {ASPECT_FILE})",
                                "regional seasonal mean thickness x ice cover; cover: "
                                + ice_prov)})
    if chlorophyll:
        clim = chlorophyll_climatology(chl_raw)
        on_grid = regrid_to(pad_longitudes(geographic(clim)), grid, "bilinear")
        filled = _nearest_fill(np.asarray(on_grid.values, float), ocean_np)
        mask_cover = cover if ice_cover is None else ice_cover.data
        chl = da.from_array(filled, chunks=(12, ny, cx))[midx]
        chl = da.where(ocean_d & (mask_cover < ICE_MASK_COVER), chl, np.nan)
        masked_by = ("the observed ice cover" if ice_cover is None
                     else "the build's ice cover")
        out["chl_sat"] = xr.DataArray(chl, dims=dims, coords=coords, name="chl_sat", attrs={
            "long_name": "surface chlorophyll-a", "units": "mg m-3",
            "provenance": _prov(f"{src_names} (packaged: {NEO_FILE}; NASA open data)",
                                "monthly climatology (Januaries averaged; gaps from the "
                                "neighbouring months, then >= 3 of 8 neighbouring pixels); "
                                "bilinear; remaining ocean gaps nearest; NaN on land and where"
                                f" {masked_by} >= {ICE_MASK_COVER}; years {years}: "
                                + CHLOROPHYLL_YEARS_RULE)})
    return {k: v.chunk({"time": 12}) for k, v in out.items()}


def january_difference(folder: PathLike | None = None, south_of: float = -60.0) -> float:
    """Median relative difference per pixel between the two packaged Januaries (2015, 2016).

    The evidence on the chlorophyll's own year-to-year variation at hand: the share
    ``|chl_2016 / chl_2015 − 1|``, median over the pixels south of *south_of* seen in both.

    Parameters
    ----------
    folder : str or Path, optional
        Folder of the packed files (default the package's).
    south_of : float
        Northern limit, degrees north (−60).
    """
    chl = read_packed_chlorophyll(folder)
    jan = chl.sel(time=chl["time"].dt.month == 1).sel(lat=slice(None, south_of))
    if jan.sizes["time"] < 2:
        raise InputError("fewer than two Januaries in the packaged chlorophyll",
                         source=chl.attrs.get("file"))
    a, b = (np.asarray(jan.isel(time=i).values, float) for i in (0, 1))
    both = np.isfinite(a) & np.isfinite(b)
    return float(np.median(np.abs(b[both] / a[both] - 1.0)))
