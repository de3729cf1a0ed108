"""The fields of the environment from the thesis's real datasets (Sec 4.7).

One function per field on the model grid, with the readers of :mod:`.readers` (regridding
happens here).

Layout (``DATA_DIR/<dataset>/…``, as ``featherstar data fetch`` writes it) — each field needs
only its own files (:data:`REAL_FIELD_DATASETS`):

* bathymetry: an ice-surface product — ``ibcso_v2/IBCSO_v2_ice-surface.tif`` (or
  ``ibcso_v1/ibcso_v1_is.grd``, or ``gebco_2024/GEBCO_2024.nc``), where grounded ice and ice
  shelves stand above sea level — or a bed product (``IBCSO_v2_bed.tif``,
  ``ibcso_v1_bed.grd``) together with ``bedmachine_antarctica/BedMachineAntarctica-v3.nc``,
  whose full mask keeps only its open ocean (the bed under grounded and floating ice is not
  seabed habitat); BedMachine, when present, masks every product the same way;
* chlorophyll: ``oceancolor_l3m_chl/AQUA_MODIS.YYYYMMDD_YYYYMMDD.L3m.MO.CHL.chlor_a.9km.nc``
  (or ``.4km.nc``) for every month; an old archive of the retired NEO
  (``neo_chlorophyll/MY1DMM_CHLORA_YYYY-MM.FLOAT.TIFF``, every month) is still read;
* clouds: ``ncep_cloud_cover/tcdc.eatm.mon.mean.nc`` (NCEP/NCAR R1, all years in one file); an
  old NEO archive (``neo_cloud_fraction/MODAL2_M_CLD_FR_YYYY-MM.FLOAT.TIFF``) is still read;
* ice: ``giomas/heff.HYYYY`` (or ``.gz``) for every year and ``giomas/grid.dat``;
* currents: ``oscar_v1/oscar_vel{YYYY}.nc`` and
  ``nsidc_icemotion/icemotion_daily_sh_25km_YYYY0101_YYYY1231_v4.1.nc`` for every year;
* tides: ``cats2008/CATS2008_v2023/CATS2008_v2023.nc`` or ``cats2008/CATS2008/…`` (OTIS).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

import xarray as xr

from .._typing import PathLike
from ..errors import InputError
from .catalog import how_to_get
from .defaults import parse_years

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "BATHYMETRY_PRODUCTS",
    "REAL_FIELD_DATASETS",
    "real_bathymetry",
    "real_currents",
    "real_ice_thickness",
    "real_input_files",
    "real_monthly",
    "real_tides",
]

#: Datasets of each field of a real build (``featherstar data list``).
REAL_FIELD_DATASETS = {
    "bathymetry": ("ibcso_v2", "ibcso_v1", "gebco_2024", "bedmachine_antarctica"),
    "chlorophyll": ("oceancolor_l3m_chl", "neo_chlorophyll"),
    "clouds": ("ncep_cloud_cover", "neo_cloud_fraction"),
    "ice": ("giomas",),
    "currents": ("oscar_v1", "nsidc_icemotion"),
    "tides": ("cats2008",),
}
#: Bathymetry products in the order they are looked for: (dataset, file names, reader,
#: surface). ``surface`` products (ice surface over the ice sheet and the ice shelves) make
#: ocean only where the elevation is below 0; bed products need BedMachine's mask.
BATHYMETRY_PRODUCTS = (("ibcso_v2", ("IBCSO_v2_ice-surface.tif",), "ibcso", True),
                       ("ibcso_v1", ("ibcso_v1_is.grd",), "ibcso", True),
                       ("gebco_2024", ("GEBCO_2024.nc",), "gebco", True),
                       ("ibcso_v2", ("IBCSO_v2_bed.tif",), "ibcso", False),
                       ("ibcso_v1", ("ibcso_v1_bed.grd",), "ibcso", False))
#: BedMachine file names looked for (v3, then v2).
BEDMACHINE_FILES = ("BedMachineAntarctica-v3.nc", "BedMachineAntarctica_2020-07-15_v02.nc")

def _dataset_dir(data_dir: PathLike, name: str) -> Path:
    from .catalog import get_source

    source = get_source(name)
    return Path(data_dir) / (source.folder or source.name)


def _first_existing(folder: Path, names: Iterable[str]) -> Path | None:
    for n in names:
        for candidate in (folder / n, folder / f"{n}.gz"):
            if candidate.exists():
                return candidate
    return None


def real_input_files(data_dir: PathLike, years: str | tuple[int, int] = (2003, 2018),
                     fields: Iterable[str] = tuple(REAL_FIELD_DATASETS), *,
                     bathymetry: str | None = None) -> dict:
    """The files of the real fields, or one :class:`InputError` naming every missing file.

    Parameters
    ----------
    data_dir : str or Path
        The data directory (layout in the module docstring).
    years : (int, int) or str
        First and last year.
    fields : iterable of str, optional
        The fields taken from real data (keys of :data:`REAL_FIELD_DATASETS`; default all).
    bathymetry : {"ibcso", "gebco"}, optional
        Restrict the bathymetry to one product (default: the first found of
        :data:`BATHYMETRY_PRODUCTS`).

    Returns
    -------
    dict
        As *fields* ask: ``bathymetry`` (Path, reader name) and ``bedmachine`` (Path or None),
        ``chlorophyll``, ``cloud`` (lists of Paths), ``giomas`` (list), ``giomas_grid``,
        ``oscar`` (list), ``icemotion`` (list), ``cats2008`` (folder).

    Raises
    ------
    InputError
        Listing every missing file, grouped by dataset, with how to get each dataset.
    """
    data_dir = Path(data_dir)
    fields = tuple(fields)
    first, last = parse_years(years)
    yrs = range(first, last + 1)
    missing: dict[str, list[str]] = {}
    out: dict = {}

    def need(name: str, filenames: Iterable[str]) -> list[Path | None]:
        return _need_files(data_dir, name, filenames, missing)

    if "bathymetry" in fields:
        out.update(_bathymetry_files(data_dir, bathymetry, missing))
    if "chlorophyll" in fields:
        out["chlorophyll"] = _chlorophyll_files(data_dir, yrs, missing)
    if "clouds" in fields:
        out["cloud"] = _cloud_files(data_dir, missing)
    if "ice" in fields:
        out["giomas"] = need("giomas", [f"heff.H{y}" for y in yrs])
        out["giomas_grid"] = need("giomas", ["grid.dat"])[0]
    if "currents" in fields:
        out["oscar"] = need("oscar_v1", [f"oscar_vel{y}.nc" for y in yrs])
        out["icemotion"] = need("nsidc_icemotion", [
            f"icemotion_daily_sh_25km_{y}0101_{y}1231_v4.1.nc" for y in yrs])
    if "tides" in fields:
        out.update(_cats2008_folder(data_dir, missing))
    if missing:
        _raise_missing(missing, data_dir)
    return out


def _need_files(data_dir: Path, name: str, filenames: Iterable[str],
                missing: dict[str, list[str]]) -> list[Path | None]:
    """The files *filenames* of dataset *name* (None where absent, added to *missing*)."""
    folder = _dataset_dir(data_dir, name)
    found = []
    for fn in filenames:
        p = _first_existing(folder, [fn])
        if p is None:
            missing.setdefault(name, []).append(str(folder / fn))
        found.append(p)
    return found


def l3m_monthly_name(year: int, month: int, resolution: str = "9km") -> str:
    """OceanColor name of a MODIS-Aqua L3m monthly chlorophyll file (first to last day)."""
    import calendar

    last = calendar.monthrange(year, month)[1]
    return (f"AQUA_MODIS.{year}{month:02d}01_{year}{month:02d}{last:02d}"
            f".L3m.MO.CHL.chlor_a.{resolution}.nc")


def _old_neo_archive(data_dir: Path, name: str, code: str, yrs: range) -> list[Path] | None:
    """Every month of a retired NEO product's archive, or None if any is missing."""
    folder = _dataset_dir(data_dir, name)
    found = [_first_existing(folder, [f"{code}_{y}-{m:02d}.FLOAT.TIFF"])
             for y in yrs for m in range(1, 13)]
    paths = [p for p in found if p is not None]
    return paths if len(paths) == len(found) else None


def _chlorophyll_files(data_dir: Path, yrs: range, missing: dict[str, list[str]]
                       ) -> list[Path | None]:
    """Monthly OceanColor L3m files (9 km, else 4 km), else a complete old NEO archive."""
    folder = _dataset_dir(data_dir, "oceancolor_l3m_chl")
    found = [_first_existing(folder, [l3m_monthly_name(y, m, r) for r in ("9km", "4km")])
             for y in yrs for m in range(1, 13)]
    if all(p is not None for p in found):
        return found
    neo = _old_neo_archive(data_dir, "neo_chlorophyll", "MY1DMM_CHLORA", yrs)
    if neo is not None:
        return list[Path | None](neo)
    names = [l3m_monthly_name(y, m) for y in yrs for m in range(1, 13)]
    missing["oceancolor_l3m_chl"] = [str(folder / n) for n, p in zip(names, found, strict=True)
                                     if p is None]
    return found


def _cloud_files(data_dir: Path, missing: dict[str, list[str]]) -> list[Path | None]:
    """NCEP/NCAR R1 monthly total cloud cover (one file), else a complete old NEO archive."""
    from .readers import NCEP_CLOUD_FILE

    folder = _dataset_dir(data_dir, "ncep_cloud_cover")
    path = _first_existing(folder, [NCEP_CLOUD_FILE])
    if path is not None:
        return [path]
    neo_folder = _dataset_dir(data_dir, "neo_cloud_fraction")
    old = sorted(neo_folder.glob("MODAL2_M_CLD_FR_*.FLOAT.TIFF")) if neo_folder.is_dir() else []
    if old:  # an old archive: the months asked are checked when it is read
        return list[Path | None](old)
    missing["ncep_cloud_cover"] = [str(folder / NCEP_CLOUD_FILE)]
    return [None]


def _bathymetry_files(data_dir: Path, bathymetry: str | None, missing: dict[str, list[str]]
                      ) -> dict[str, tuple[Path, str] | Path | None]:
    """``bathymetry`` (the first product found, with its reader) and ``bedmachine``.

    A bed product counts only with BedMachine beside it (its mask removes the grounded and
    floating ice); without BedMachine the missing ice-surface file is reported.
    """
    products = [p for p in BATHYMETRY_PRODUCTS if bathymetry in (None, p[2])]
    bedmachine = _first_existing(_dataset_dir(data_dir, "bedmachine_antarctica"),
                                 BEDMACHINE_FILES)
    bathy = None
    for name, fns, reader, surface in products:
        if not surface and bedmachine is None:
            continue
        p = _first_existing(_dataset_dir(data_dir, name), fns)
        if p is not None:
            bathy = (p, reader)
            break
    if bathy is None:
        name, fns, _, _ = products[0]
        missing[name] = [str(_dataset_dir(data_dir, name) / fns[0])]
        beds = [p for p in products if not p[3]]
        if bedmachine is None and any(_first_existing(_dataset_dir(data_dir, b[0]), b[1])
                                      for b in beds):
            missing[name][0] += (" (a bed grid alone is not enough: grounded ice and ice "
                                 "shelves lie over it; add BedMachine's mask or take the "
                                 "ice-surface grid)")
    return {"bathymetry": bathy, "bedmachine": bedmachine}


def _cats2008_folder(data_dir: Path, missing: dict[str, list[str]]) -> dict[str, Path]:
    """``cats2008`` (the model folder) when pyTMD's files are there, else added to *missing*."""
    from .readers import find_cats2008

    cats = _dataset_dir(data_dir, "cats2008")
    try:
        find_cats2008(cats)
    except InputError:
        missing["cats2008"] = [str(cats / "CATS2008_v2023/CATS2008_v2023.nc") + " (or "
                               + str(cats / "CATS2008/grid_CATS2008") + " + uv.CATS2008.out)"]
        return {}
    return {"cats2008": cats}


def _raise_missing(missing: Mapping[str, list[str]], data_dir: Path) -> NoReturn:
    """One :class:`InputError` listing the *missing* files by dataset, with how to get each."""
    lines = []
    for name, files in missing.items():
        shown = files if len(files) <= 4 else [*files[:2], "…", files[-1]]
        lines.append(f"{name}: {len(files)} file(s) missing: {', '.join(shown)} — "
                     f"{how_to_get(name)}")
    n = sum(len(f) for f in missing.values())
    raise InputError(f"{n} input file(s) of the real build are missing:\n  "
                     + "\n  ".join(lines), source=data_dir,
                     fix="fetch or download them (see `featherstar data list`), or take "
                         "the offline default for those fields (--source demo, or e.g. "
                         "--chlorophyll default)")


def _grid_only(da: xr.DataArray, keep: Sequence[str] = ("time", "y", "x")) -> xr.DataArray:
    return da.drop_vars([c for c in da.coords if c not in keep])


def real_bathymetry(files: dict, grid: xr.Dataset) -> xr.DataArray:
    """Depth [m, NaN on land] on *grid*: IBCSO or GEBCO (cubic).

    Ocean is where the elevation is below 0 and, when BedMachine is present, where its mask
    says open ocean (mask 0; land, grounded ice, floating ice and Lake Vostok are not seabed
    habitat). GEBCO's global NetCDF is read in windows (:func:`.readers.gebco_on_grid`).
    """
    from .readers import depth_from_elevation, gebco_on_grid, read_gebco, read_ibcso, regrid_to

    path, reader = files["bathymetry"]
    if reader == "gebco" and Path(path).suffix.lower() == ".nc":
        elev = gebco_on_grid(path, grid, "cubic")
    else:
        elev = regrid_to((read_ibcso if reader == "ibcso" else read_gebco)(path), grid, "cubic")
    depth = depth_from_elevation(elev)
    if files.get("bedmachine") is not None:
        ocean, how = _bedmachine_ocean(files["bedmachine"], grid)
        depth = depth.where(ocean)
        depth.attrs["provenance"] += f"; {how}"
    return _grid_only(depth, ("y", "x"))


def _bedmachine_ocean(path: Path, grid: xr.Dataset) -> tuple[xr.DataArray, str]:
    """Cells of *grid* that BedMachine calls open ocean (≥ half their area mask 0).

    Outside BedMachine's extent every cell passes. A file without ``mask`` falls back to the
    flotation criterion (ice shelves only).
    """
    from .readers import ice_shelf_mask, read_bedmachine, regrid_to
    from .readers._common import open_netcdf

    with open_netcdf(path, "bedmachine_antarctica") as ds:
        has_mask = "mask" in ds.variables
    if not has_mask:
        bm = regrid_to(read_bedmachine(path, ("thickness", "surface")), grid, "bilinear")
        return ~ice_shelf_mask(bm), "ice shelves (BedMachine flotation) are not ocean"
    mask = read_bedmachine(path, ("mask",))["mask"]
    frac = regrid_to((mask == 0).astype("float32").rio.write_crs(mask.rio.crs), grid,
                     "average")
    ocean = frac.isnull() | (frac >= 0.5)
    return ocean, ("BedMachine mask: only open ocean (mask 0) is ocean; land, grounded ice, "
                   "floating ice and Lake Vostok are not")


def real_monthly(paths: Sequence[Path], product: str, grid: xr.Dataset,
                 time: pd.DatetimeIndex) -> xr.DataArray:
    """Monthly ``chlorophyll`` or ``cloud_fraction`` (time, y, x) on *grid* (bilinear).

    The files are OceanColor L3m NetCDF (one a month), the NCEP/NCAR R1 cloud cover (one file
    for all months) or an old archive of NEO GeoTIFFs (one a month). The months are labelled
    with *time* (one per month).
    """
    from .readers import NCEP_CLOUD_FILE, pad_longitudes, read_neo_series, regrid_to

    north = float(grid["lat"].max()) + 1.0
    if len(paths) == 1 and Path(paths[0]).name.startswith(NCEP_CLOUD_FILE.split(".")[0]):
        from .readers import read_ncep_cloud_cover

        da = read_ncep_cloud_cover(paths[0], (int(time[0].year), int(time[-1].year)))
        da = da.where(da["lat"] <= north, drop=True)  # only the window of the grid
        if da.sizes["time"] != time.size:
            raise InputError(f"{da.sizes['time']} months of {time[0].year}–{time[-1].year} in "
                             f"the file, expected {time.size}", source=paths[0],
                             variable="time", fix="download the current file again")
        out = regrid_to(pad_longitudes(da), grid, "bilinear")
        return _months(_grid_only(out), time, paths)
    if all(Path(p).suffix.lower() == ".nc" for p in paths):
        from .readers import read_oceancolor_l3m

        parts = []
        for p in paths:
            da = read_oceancolor_l3m(p)
            da = da.where(da["lat"] <= north, drop=True)  # only the window of the grid
            parts.append(regrid_to(pad_longitudes(da.rename("chlorophyll")), grid,
                                   "bilinear").expand_dims("time"))
        return _months(_grid_only(xr.concat(parts, "time")), time, paths)
    if product == "cloud_fraction" and len(paths) > time.size:  # an old NEO archive
        wanted = {f"{t.year}-{t.month:02d}" for t in time}
        paths = [p for p in paths if any(w in Path(p).name for w in wanted)]
    parts = [regrid_to(pad_longitudes(read_neo_series(paths[i:i + 12], product)), grid,
                       "bilinear") for i in range(0, len(paths), 12)]
    return _months(_grid_only(xr.concat(parts, "time")), time, paths)


def _months(da: xr.DataArray, time: pd.DatetimeIndex, paths: Sequence[PathLike]) -> xr.DataArray:
    if da.sizes["time"] != time.size:
        raise InputError(f"{da.name}: {da.sizes['time']} months, expected {time.size}",
                         source=Path(paths[0]).parent, variable=str(da.name))
    return da.assign_coords(time=time)


def real_ice_thickness(files: dict, grid: xr.Dataset, time: pd.DatetimeIndex) -> xr.DataArray:
    """GIOMAS monthly effective ice thickness [m] (time, y, x) on *grid*, 0 where none."""
    from .readers import read_giomas, regrid_to

    heff = xr.concat([regrid_to(read_giomas(p, files["giomas_grid"]), grid, "bilinear")
                      for p in files["giomas"]], "time")
    return _months(_grid_only(heff).fillna(0.0), time, files["giomas"])


def _monthly_means(ds: xr.Dataset) -> xr.Dataset:
    return ds.resample(time="MS").mean()


def real_currents(files: dict, grid: xr.Dataset) -> tuple[xr.Dataset, xr.Dataset]:
    """OSCAR monthly currents and NSIDC monthly ice drift on *grid* (bilinear)."""
    from .readers import pad_longitudes, read_nsidc_icemotion, read_oscar, regrid_to

    oscar = xr.concat([_monthly_means(read_oscar(p)) for p in files["oscar"]], "time")
    oscar = regrid_to(xr.Dataset({k: pad_longitudes(v) for k, v in oscar.data_vars.items()},
                                 attrs=oscar.attrs), grid, "bilinear")
    ice = xr.concat([_monthly_means(read_nsidc_icemotion(p)) for p in files["icemotion"]],
                    "time")
    ice = regrid_to(ice.drop_vars([c for c in ("lon", "lat") if c in ice.coords]), grid,
                    "bilinear")
    oscar, ice = (d.drop_vars([c for c in ("lon", "lat") if c in d.coords]) for d in (oscar, ice))
    return oscar, ice


def real_tides(files: dict, grid: xr.Dataset, depth: xr.DataArray, *,
               workers: int | None = None, **kwargs: Any) -> xr.Dataset:
    """CATS2008 tides through pyTMD on *grid* (transport ÷ bounded depth).

    The fields are those of :func:`.tides.tidal_fields_from_model`; *kwargs* go to it.
    """
    from .readers import cats2008_model
    from .tides import tidal_fields_from_model

    return tidal_fields_from_model(cats2008_model(files["cats2008"]), grid.assign(depth=depth),
                                   workers=workers, **kwargs)
