"""The packing script of the observations shipped with FeatherStar (``featherstar/data/observed``).

The default environment rests on three real observation products that a fresh machine has
without a download, because the project packages compact subsets of them (docs/decisions.md,
"The default environment"). This module makes those files from the raw ones and is the only
code that reads the raw files; it runs at packing time, never during a build::

    python -m featherstar.environment.packing RAW_DIR [--out featherstar/data/observed]

``RAW_DIR`` holds ``neo_modis_chl/``, ``nsidc_ice_edge/`` and ``aspect_ice_thickness/`` as
described in their READMEs. The output is deterministic (the same raw files give the same
bytes; ``tests/environment/test_packing.py`` checks it against the shipped files):

* ``neo_modis_chl_2015_2016.nc`` — the 12 NASA NEO MODIS-Aqua monthly chlorophyll-a GeoTIFFs
  (MY1DMM_CHLORA, the product of thesis Sec 4.7.1), cropped to their native 0.1° geographic
  grid south of :data:`NEO_NORTH` (the default grid reaches 48.5°S in its corners) and kept
  as the 8-bit palette index ``chl_index`` with its decoding in attributes;
* ``nsidc_ice_edge_monthly.nc`` — the monthly mean latitude of the NSIDC-0051 15 % sea-ice
  edge at every whole longitude, :data:`EDGE_YEARS`, from the daily edges of the sospatial
  package (``edge_lat``, 0.1° resolution, with the number of days ``edge_days``);
* ``aspect_ice_thickness.csv`` — the ASPeCt regional and seasonal mean sea-ice thickness of
  Worby et al. (2008, Table 3), with its citation as comment lines.

Each file carries its source, citation, licence and :data:`PACKING_VERSION`; ``LICENCES.md``
beside them lists the licences (the code stays MIT, each dataset keeps its own).
"""

from __future__ import annotations

import argparse
import csv
import io
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .._typing import PathLike
from ..errors import InputError

__all__ = [
    "ASPECT_FILE",
    "EDGE_FILE",
    "EDGE_YEARS",
    "NEO_FILE",
    "NEO_NORTH",
    "PACKED_DIR",
    "PACKING_VERSION",
    "pack_observations",
]

#: Version of the packing rules, written into every packed file (bump when they change).
PACKING_VERSION = "1"
#: Where the packed files live in the package.
PACKED_DIR = Path(__file__).resolve().parent.parent / "data" / "observed"
NEO_FILE = "neo_modis_chl_2015_2016.nc"
EDGE_FILE = "nsidc_ice_edge_monthly.nc"
ASPECT_FILE = "aspect_ice_thickness.csv"
LICENCE_FILE = "LICENCES.md"
#: Northern edge of the packed NEO months, degrees (cell edge; the default grid's corners
#: lie at 48.46°S, one degree of margin for the interpolation).
NEO_NORTH = -47.0
#: The whole years of the packed monthly ice edge (the daily record runs 1978-10-26 …
#: 2019-04-16; the thesis averages 2003–2018).
EDGE_YEARS = (1979, 2018)
#: Least number of daily edges for a monthly mean (the record is two-daily until 1987).
EDGE_MIN_DAYS = 5

NEO_CITATION = ("NASA Earth Observations (NEO), MODIS-Aqua chlorophyll-a concentration, "
                "monthly (MY1DMM_CHLORA), 0.1 degree, NASA OceanColor processing (Hu, Lee & "
                "Franz 2012, J. Geophys. Res. 117, C01011)")
NEO_LICENCE = "NASA open data policy (no restriction; attribution requested)"
EDGE_CITATION = ("Cavalieri, D. J. et al., Sea Ice Concentrations from Nimbus-7 SMMR and DMSP "
                 "SSM/I-SSMIS Passive Microwave Data (NSIDC-0051), NASA NSIDC DAAC; 15 % edge "
                 "latitudes by the R package sospatial (M. D. Sumner, Australian Antarctic "
                 "Division, data-raw/calculate_sea_ice_extent.R)")
EDGE_LICENCE = "GPL-3 (data of the sospatial package)"
ASPECT_CITATION = ("Worby, A. P., Geiger, C. A., Paget, M. J., Van Woert, M. L., Ackley, S. F. "
                   "& DeLiberty, T. L. (2008) Thickness distribution of Antarctic sea ice. "
                   "J. Geophys. Res. 113, C05S92, doi:10.1029/2007JC004254, Table 3")
ASPECT_LICENCE = ("figures transcribed from a published paper (facts, cite the paper); two "
                  "cells are fills, see the note column")
#: NEO's palette decoding, the README fit against the float composite (mg m-3).
NEO_DECODING = {"offset": -1.9947, "slope": 0.015066, "first_index": 1, "last_index": 254}


def _packer(what: str) -> str:
    return (f"featherstar.environment.packing version {PACKING_VERSION}: {what}")


def _raw(raw_dir: Path, *parts: str) -> Path:
    path = raw_dir.joinpath(*parts)
    if not path.exists():
        raise InputError("raw observation file not found", source=path,
                         fix="pass the folder that holds neo_modis_chl/, nsidc_ice_edge/ and "
                             "aspect_ice_thickness/ (the project's shared data folder)")
    return path


def _write_netcdf(ds: xr.Dataset, path: Path, packing: dict | None = None) -> None:
    """Write *ds* deterministically (netCDF4, zlib) through a temporary file, then rename."""
    tmp = path.with_name(f".{path.name}.tmp")
    encoding = {name: {"zlib": True, "complevel": 9, "shuffle": True,
                       **(packing or {}).get(name, {})} for name in ds.data_vars}
    ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
    os.replace(tmp, path)


def pack_neo(raw_dir: Path, out: Path) -> Path:
    """Crop the NEO monthly chlorophyll GeoTIFFs south of :data:`NEO_NORTH` into one file."""
    import rasterio

    folder = _raw(raw_dir, "neo_modis_chl")
    files = sorted(folder.glob("MY1DMM_CHLORA_????-??.TIFF"))
    if not files:
        raise InputError("no NEO monthly chlorophyll GeoTIFF (MY1DMM_CHLORA_YYYY-MM.TIFF)",
                         source=folder, fix="pass the shared data folder")
    layers, dates = [], []
    for path in files:
        with rasterio.open(path) as src:
            t = src.transform
            if (src.width, src.height) != (3600, 1800) or abs(t.a - 0.1) > 1e-9:
                raise InputError(f"unexpected NEO layout {src.width}x{src.height}, "
                                 f"{t.a} deg", source=path, fix="use the 0.1 degree files")
            first = int(round((t.f - NEO_NORTH) / 0.1))
            layers.append(src.read(1)[first:])
        dates.append(np.datetime64(path.stem.split("_")[-1] + "-01", "ns"))
    index = np.stack(layers)
    # NEO's own nodata is 0 as well as 255 (land, cloud, ice): both become 255
    index = np.where(index == 0, 255, index).astype("uint8")
    nrow = index.shape[1]
    lat = NEO_NORTH - 0.05 - 0.1 * np.arange(nrow)
    lon = -180.0 + 0.05 + 0.1 * np.arange(3600)
    ds = xr.Dataset(
        {"chl_index": (("time", "lat", "lon"), index, {
            "long_name": "MODIS-Aqua chlorophyll-a, NEO 8-bit palette index",
            "flag_meaning": "255 = no data (land, cloud, sea ice, polar night)",
            "decoding": "chl_mg_m3 = 10**(offset + slope*index) for first_index <= index <= "
                        "last_index",
            **NEO_DECODING})},
        coords={"time": ("time", np.array(dates), {"long_name": "first day of the month"}),
                "lat": ("lat", np.round(lat, 2), {"units": "degrees_north",
                                                  "standard_name": "latitude"}),
                "lon": ("lon", np.round(lon, 2), {"units": "degrees_east",
                                                  "standard_name": "longitude"})},
        attrs={"title": "NASA NEO MODIS-Aqua monthly chlorophyll-a south of 47S",
               "source": ", ".join(p.name for p in files), "citation": NEO_CITATION,
               "licence": NEO_LICENCE, "crs": "EPSG:4326",
               "packing": _packer(f"rows south of {NEO_NORTH} deg of the 3600 x 1800 "
                                  "GeoTIFFs, values unchanged, index 0 -> 255")})
    target = out / NEO_FILE
    _write_netcdf(ds, target)
    return target


def pack_ice_edge(raw_dir: Path, out: Path) -> Path:
    """Monthly mean 15 % ice-edge latitude per whole longitude, :data:`EDGE_YEARS`."""
    path = _raw(raw_dir, "nsidc_ice_edge", "ice_edge_lat_daily.npz")
    with np.load(path, allow_pickle=False) as raw:
        lat10, dates, lon = raw["lat10"], raw["dates"], raw["lon"]
    first, last = EDGE_YEARS
    years = np.arange(first, last + 1)
    stamp = dates.astype("datetime64[M]").astype(int)  # months since 1970-01
    valid = lat10 != -32768
    values = np.where(valid, lat10, 0).astype("int64")
    nmonth = (last - first + 1) * 12
    slot = stamp - ((first - 1970) * 12)
    keep = (slot >= 0) & (slot < nmonth)
    total = np.zeros((nmonth, lon.size), "int64")
    count = np.zeros((nmonth, lon.size), "int64")
    np.add.at(total, slot[keep], values[keep])
    np.add.at(count, slot[keep], valid[keep].astype("int64"))
    days = np.zeros(nmonth, "int64")
    np.add.at(days, slot[keep], 1)
    enough = count >= EDGE_MIN_DAYS
    mean10 = np.where(enough, np.floor(total / np.maximum(count, 1) + 0.5), -32768)
    edge = np.where(mean10 == -32768, np.nan, mean10 / 10.0).reshape(years.size, 12, lon.size)
    ds = xr.Dataset(
        {"edge_lat": (("year", "month", "lon"), edge, {
            "long_name": "latitude of the 15 % sea-ice concentration edge, monthly mean",
            "units": "degrees_north"}),
         "edge_days": (("year", "month"), days.reshape(years.size, 12).astype("uint8"), {
             "long_name": "days with an edge in the month"})},
        coords={"year": ("year", years.astype("int16")),
                "month": ("month", np.arange(1, 13, dtype="int16")),
                "lon": ("lon", lon.astype("int16"), {"units": "degrees_east"})},
        attrs={"title": "Antarctic sea-ice edge latitude (NSIDC 25 km, 15 % contour), monthly",
               "source": path.name, "citation": EDGE_CITATION, "licence": EDGE_LICENCE,
               "caveat": "the outer edge only (the longest contour of each day); summer "
                         "values near the coast are unreliable, coastal polynyas are not in it",
               "packing": _packer(f"mean of the daily edges of each month (>= {EDGE_MIN_DAYS} "
                                  "days, else missing), rounded to 0.1 deg")})
    target = out / EDGE_FILE
    _write_netcdf(ds, target, {"edge_lat": {"dtype": "int16", "scale_factor": 0.1,
                                            "_FillValue": np.int16(-32768)}})
    return target


def pack_aspect(raw_dir: Path, out: Path) -> Path:
    """The ASPeCt thickness table as CSV with its citation in comment lines."""
    path = _raw(raw_dir, "aspect_ice_thickness", "aspect_thickness.csv")
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    need = {"region", "season", "thickness_m", "note"}
    if not rows or not need <= set(rows[0]):
        raise InputError(f"expected the columns {', '.join(sorted(need))}", source=path)
    buf = io.StringIO()
    buf.write(f"# citation: {ASPECT_CITATION}\n# licence: {ASPECT_LICENCE}\n"
              "# what: mean total sea-ice thickness (m, ridges included) by region and season"
              " (summer Dec-Feb, autumn Mar-May, winter Jun-Aug, spring Sep-Nov)\n"
              f"# packing: {_packer('rows and values unchanged')}\n")
    writer = csv.DictWriter(buf, fieldnames=["region", "season", "thickness_m", "note"],
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: r[k] for k in ("region", "season", "thickness_m", "note")}
                     for r in rows)
    target = out / ASPECT_FILE
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(buf.getvalue(), encoding="utf-8")
    os.replace(tmp, target)
    return target


def licence_notes() -> str:
    """``LICENCES.md`` of the packed folder: each file, its licence and citation."""
    rows = ((NEO_FILE, NEO_LICENCE, NEO_CITATION), (EDGE_FILE, EDGE_LICENCE, EDGE_CITATION),
            (ASPECT_FILE, ASPECT_LICENCE, ASPECT_CITATION))
    body = "\n".join(f"## {name}\n\n- licence: {lic}\n- citation: {cit}\n"
                     for name, lic, cit in rows)
    return ("# Observations packaged with FeatherStar\n\n"
            "The code of FeatherStar is MIT; each file here keeps the licence of its data. "
            "They are made by `python -m featherstar.environment.packing RAW_DIR` "
            f"(packing version {PACKING_VERSION}) from the raw files described in "
            "docs/decisions.md.\n\n" + body)


def pack_observations(raw_dir: PathLike, out: PathLike | None = None) -> list[Path]:
    """Make every packed observation file from the raw folder.

    Parameters
    ----------
    raw_dir : str or Path
        Folder with ``neo_modis_chl/``, ``nsidc_ice_edge/`` and ``aspect_ice_thickness/``.
    out : str or Path, optional
        Output folder (default :data:`PACKED_DIR`, the package's own).

    Returns
    -------
    list of Path
        The files written.
    """
    raw = Path(raw_dir).expanduser()
    target = Path(out).expanduser() if out is not None else PACKED_DIR
    target.mkdir(parents=True, exist_ok=True)
    written = [pack_neo(raw, target), pack_ice_edge(raw, target), pack_aspect(raw, target)]
    notes = target / LICENCE_FILE
    tmp = notes.with_name(f".{notes.name}.tmp")
    tmp.write_text(licence_notes(), encoding="utf-8")
    os.replace(tmp, notes)
    return [*written, notes]


def main(argv: Sequence[str] | None = None) -> int:
    """Command line of the packing script (``python -m featherstar.environment.packing``)."""
    parser = argparse.ArgumentParser(prog="python -m featherstar.environment.packing",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("raw_dir", help="folder of the raw observations")
    parser.add_argument("--out", default=None, help=f"output folder (default {PACKED_DIR})")
    args = parser.parse_args(argv)
    try:
        for path in pack_observations(args.raw_dir, args.out):
            print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB)")
    except InputError as err:
        print(f"error: {err}")
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
