"""Catalogue of the real datasets of thesis Sec 4.7 and their download.

Every dataset has its licence, approximate size, citation and download URL. Datasets with
fixed download URLs are fetched with ``featherstar data fetch NAME`` (:mod:`.download`): every
file has an expected size range and its format is checked by its first bytes (HTML pages are
refused); none of the providers publishes a SHA-256 for these files, so none is claimed. An
interrupted download resumes from its ``.part`` file (HTTP range request); a refused one is
deleted. Datasets behind a login (NASA Earthdata, USAP-DC) or without fixed file URLs cannot
be fetched automatically; the error for a missing file then gives their URL.

The data directory is ``--data-dir``, else ``$FEATHERSTAR_DATA``, else the user cache
(``pooch.os_cache("featherstar")``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import pooch

from .._typing import PathLike
from ..errors import InputError
from . import packing

__all__ = [
    "CATALOG",
    "DataFile",
    "DataSource",
    "default_data_dir",
    "fetch",
    "get_source",
    "how_to_get",
    "require_data_file",
]

#: Years of the thesis's monthly averages (Sec 4.7).
YEARS = range(2003, 2019)


@dataclass(frozen=True)
class DataFile:
    """One file of a dataset: its name in the data directory, URL and what it must be.

    ``size`` is the expected size range in bytes (min, max); ``sha256`` the checksum where the
    provider publishes one or the file is fixed (else None: the fetch then relies on the size
    range and the format's first bytes); ``kind`` the format (``tiff``, ``netcdf``, ``zip``,
    ``gzip``; default from the name). ``unpack`` names the members of a zip archive that the
    build reads; the fetch extracts them into the dataset folder and removes the archive.
    """

    name: str
    url: str
    sha256: str | None = None
    unpack: tuple[str, ...] = ()
    size: tuple[int, int] | None = None
    kind: str | None = None

    @property
    def format(self) -> str | None:
        """Expected format of the downloaded file (``kind`` or from the file name)."""
        from .download import kind_of

        return self.kind or kind_of(self.name)

    @property
    def targets(self) -> tuple[str, ...]:
        """Names the build reads: the unpacked members, or the file itself."""
        return self.unpack or (self.name,)


MB, GB = 1_000_000, 1_000_000_000


@dataclass(frozen=True)
class DataSource:
    """A real dataset used by the environment build.

    ``access`` is ``"direct"`` (downloadable with ``featherstar data fetch``), ``"open"``
    (open, no login, but no fixed file URLs: download by hand from ``url``),
    ``"registration"`` (free but behind a login: download by hand from ``url``), ``"apt"``
    (a Debian package), ``"packaged"`` (a compact subset shipped inside FeatherStar, made by
    :mod:`.packing`: nothing to download) or ``"retired"`` (the provider is gone:
    ``retired`` says since when and what replaces it; files already downloaded are still
    read).
    """

    name: str
    title: str
    licence: str
    size: str
    citation: str
    url: str
    access: str = "direct"
    files: tuple[DataFile, ...] = field(default_factory=tuple)
    folder: str = ""
    notes: str = ""
    retired: str = ""

    @property
    def needs(self) -> str:
        """What getting the data takes: retired, login, open, package or packaged."""
        return {"direct": "open", "open": "open", "registration": "login", "apt": "package",
                "retired": "retired", "packaged": "packaged"}.get(self.access, self.access)

    def to_dict(self) -> dict:
        """Plain dict (for ``featherstar data list --json``)."""
        return {
            "name": self.name, "title": self.title, "licence": self.licence,
            "size": self.size, "citation": self.citation, "url": self.url,
            "access": self.access, "needs": self.needs, "folder": self.folder or self.name,
            "files": [f.name for f in self.files], "notes": self.notes,
            "retired": self.retired,
        }


def _monthly(code: str, base: str, suffix: str, size: tuple[int, int]
             ) -> tuple[DataFile, ...]:
    return tuple(
        DataFile(f"{code}_{y}-{m:02d}{suffix}", f"{base}/{code}_{y}-{m:02d}{suffix}",
                 size=size)
        for y in YEARS for m in range(1, 13)
    )


_NEO = "https://neo.gsfc.nasa.gov/archive/geotiff.float"
_NEO_RETIRED = ("NASA decommissioned NEO in September 2026 (its URLs answer with an HTML "
                "notice); files downloaded before are still read")

CATALOG: dict[str, DataSource] = {s.name: s for s in (
    DataSource(
        "ibcso_v1", "IBCSO v1.0 bathymetry, 500 m polar stereographic true scale 71°S "
        "(thesis Sec 4.7)",
        "CC-BY 3.0", "≈ 0.5 GB",
        "Arndt, J. E. et al. (2013) The International Bathymetric Chart of the Southern Ocean "
        "(IBCSO) Version 1.0. Geophys. Res. Lett. 40, 3111–3117. doi:10.1002/grl.50413; "
        "grids: doi:10.1594/PANGAEA.805734",
        "https://doi.pangaea.de/10.1594/PANGAEA.805734", access="open",
        notes="open download from PANGAEA (no login): put ibcso_v1_is.grd (ice surface, GMT "
              "netCDF grid, PS71 = EPSG:3031) into ibcso_v1/",
    ),
    DataSource(
        "ibcso_v2", "IBCSO v2 ice-surface elevation, 500 m GeoTIFF, EPSG:9354 (grounded ice "
        "and ice shelves above sea level)", "CC-BY 4.0", "≈ 1.5 GB",
        "Dorschel, B. et al. (2022) The International Bathymetric Chart of the Southern Ocean "
        "Version 2. Sci. Data 9, 275. doi:10.1594/PANGAEA.937574",
        "https://doi.pangaea.de/10.1594/PANGAEA.937574",
        files=(DataFile("IBCSO_v2_ice-surface.tif",
                        "https://download.pangaea.de/dataset/937574/files/"
                        "IBCSO_v2_ice-surface.tif", size=(300 * MB, 3 * GB)),),
        notes="the bed grid (IBCSO_v2_bed.tif) is used only with BedMachine's mask",
    ),
    DataSource(
        "gebco_2024", "GEBCO 2024 global bathymetry, 15 arc-second NetCDF (zip)",
        "public domain (attribution requested)", "≈ 4 GB (7.5 GB unzipped)",
        "GEBCO Compilation Group (2024) GEBCO 2024 Grid. "
        "doi:10.5285/1c44ce99-0a0d-5f4f-e063-7086abc0ea0f",
        "https://www.gebco.net/data-products/gridded-bathymetry-data",
        files=(DataFile("gebco_2024.zip",
                        "https://www.bodc.ac.uk/data/open_download/gebco/gebco_2024/zip/",
                        unpack=("GEBCO_2024.nc",), size=(3 * GB, 6 * GB)),),
        notes="south of 50°S GEBCO 2024 is IBCSO v2; the fetch unzips GEBCO_2024.nc",
    ),
    DataSource(
        "bedmachine_antarctica", "BedMachine Antarctica v3 (NSIDC-0756): ice thickness, "
        "surface, bed, mask", "NSIDC terms of use (free, cite)", "≈ 5 GB",
        "Morlighem, M. (2022) MEaSUREs BedMachine Antarctica, Version 3. NSIDC-0756. "
        "doi:10.5067/FPSU0V1MWUB6", "https://nsidc.org/data/nsidc-0756/versions/3",
        access="registration", notes="NASA Earthdata login; file BedMachineAntarctica-v3.nc",
    ),
    DataSource(
        "neo_chlorophyll", "NASA NEO MODIS-Aqua monthly chlorophyll-a (MY1DMM_CHLORA), "
        "0.1° float GeoTIFF, 2003–2018", "NASA open data (no restriction)",
        "≈ 5 MB a month, ≈ 1 GB for 192 months",
        "NASA Earth Observations, MODIS Aqua chlorophyll concentration; Hu, C. et al. (2012) "
        "J. Geophys. Res. 117, C01011",
        "https://neo.gsfc.nasa.gov/view.php?datasetId=MY1DMM_CHLORA", access="retired",
        retired=_NEO_RETIRED + "; real builds take oceancolor_l3m_chl",
        files=_monthly("MY1DMM_CHLORA", f"{_NEO}/MY1DMM_CHLORA", ".FLOAT.TIFF",
                       (500_000, 60 * MB)),
    ),
    DataSource(
        "neo_cloud_fraction", "NASA NEO MODIS monthly cloud fraction (MODAL2_M_CLD_FR), 0.1° "
        "float GeoTIFF, 2003–2018", "NASA open data (no restriction)",
        "≈ 10 MB a month, ≈ 2 GB for 192 months",
        "NASA Earth Observations, MODIS cloud fraction (MOD06 derived)",
        "https://neo.gsfc.nasa.gov/view.php?datasetId=MODAL2_M_CLD_FR", access="retired",
        retired=_NEO_RETIRED + "; real builds take ncep_cloud_cover",
        files=_monthly("MODAL2_M_CLD_FR", f"{_NEO}/MODAL2_M_CLD_FR", ".FLOAT.TIFF",
                       (500_000, 60 * MB)),
    ),
    DataSource(
        "oceancolor_l3m_chl", "NASA OceanColor MODIS-Aqua L3m monthly chlorophyll (chlor_a, "
        "9 km NetCDF)", "NASA open data (Earthdata login)", "≈ 20 MB a month",
        "NASA OBPG (2022) MODIS-Aqua Level-3 Mapped Chlorophyll Data, R2022.0. "
        "doi:10.5067/AQUA/MODIS/L3M/CHL/2022",
        "https://oceandata.sci.gsfc.nasa.gov/l3/", access="registration",
        notes="the chlorophyll of real builds: one file a month, "
              "AQUA_MODIS.YYYYMMDD_YYYYMMDD.L3m.MO.CHL.chlor_a.9km.nc (or .4km.nc), first to "
              "last day of the month, into oceancolor_l3m_chl/ (NASA Earthdata login)",
    ),
    DataSource(
        "ncep_cloud_cover", "NCEP/NCAR Reanalysis 1 monthly total cloud cover (tcdc, entire "
        "atmosphere), T62 Gaussian grid, 1948–present, one NetCDF",
        "NOAA PSL open data (public domain; cite)", "≈ 70 MB",
        "Kalnay, E. et al. (1996) The NCEP/NCAR 40-year reanalysis project. Bull. Amer. "
        "Meteor. Soc. 77, 437–471. NOAA PSL, Boulder, https://psl.noaa.gov",
        "https://psl.noaa.gov/data/gridded/data.ncep.reanalysis.derived.html",
        files=(DataFile("tcdc.eatm.mon.mean.nc",
                        "https://downloads.psl.noaa.gov/Datasets/ncep.reanalysis/Monthlies/"
                        "other_gauss/tcdc.eatm.mon.mean.nc", size=(10 * MB, 400 * MB)),),
        notes="the clouds of real builds since NEO's retirement: a reanalysis diagnostic, "
              "not the MODIS retrieval the thesis used",
    ),
    DataSource(
        "giomas", "GIOMAS monthly sea-ice thickness (heff), global curvilinear grid",
        "free for research (cite)", "≈ 5 MB a year",
        "Zhang, J. & Rothrock, D. A. (2003) Mon. Wea. Rev. 131, 845–861",
        "https://psc.apl.washington.edu/zhang/Global_seaice/data.html", access="open",
        notes="open download from the Polar Science Center (no login; no fixed file URLs "
              "kept here): heff.HYYYY[.gz] for every year and grid.dat into giomas/",
    ),
    DataSource(
        "oscar_v2", "OSCAR 2.0 daily surface currents, 0.25° NetCDF (PO.DAAC)",
        "NASA open data (Earthdata login)", "≈ 32 MB a day",
        "ESR (2022) OSCAR third degree / OSCAR 2.0 ocean surface currents. "
        "doi:10.5067/OSCAR-25F20",
        "https://podaac.jpl.nasa.gov/dataset/OSCAR_L4_OC_FINAL_V2.0", access="registration",
    ),
    DataSource(
        "oscar_v1", "OSCAR v1 third-degree 5-day surface currents, yearly NetCDF "
        "(PO.DAAC collection OSCAR_L4_OC_third-deg_YEARLY)",
        "NASA open data (Earthdata login)", "≈ 300 MB a year",
        "Bonjean, F. & Lagerloef, G. S. E. (2002) J. Phys. Oceanogr. 32, 2938–2954. "
        "doi:10.5067/OSCAR-03D01",
        "https://podaac.jpl.nasa.gov/dataset/OSCAR_L4_OC_third-deg_YEARLY",
        access="registration",
        notes="files oscar_vel{YYYY}.nc into oscar_v1/ (NASA Earthdata login)",
    ),
    DataSource(
        "nsidc_icemotion", "NSIDC-0116 v4 Polar Pathfinder daily 25 km EASE-grid sea-ice "
        "motion, southern hemisphere", "NSIDC terms of use (free, cite)", "≈ 150 MB a year",
        "Tschudi, M. et al. (2019) Polar Pathfinder Daily 25 km EASE-Grid Sea Ice Motion "
        "Vectors, Version 4. doi:10.5067/INAWUWO7QH7B",
        "https://nsidc.org/data/nsidc-0116/versions/4", access="registration",
        notes="files icemotion_daily_sh_25km_YYYY0101_YYYY1231_v4.1.nc (Earthdata login)",
    ),
    DataSource(
        "cats2008", "CATS2008 circum-Antarctic tide model (OTIS binaries or 2023 NetCDF)",
        "USAP-DC terms (free, cite)", "≈ 300 MB",
        "Howard, S. L., Padman, L. & Erofeeva, S. (2019) CATS2008: Circum-Antarctic Tidal "
        "Simulation version 2008. USAP-DC, doi:10.15784/601235 (2023 NetCDF: 601772)",
        "https://www.usap-dc.org/view/dataset/601235", access="registration",
        notes="unpack into the data directory as CATS2008/ or CATS2008_v2023/",
    ),
    DataSource(
        "ferret_datasets", "NOAA/PMEL climatologies (ETOPO5, Levitus, FNOC winds, COADS) for "
        "the demo environment", "public domain (NOAA)", "≈ 84 MB",
        "Debian package ferret-datasets (NOAA/PMEL Ferret demonstration data)",
        "https://packages.debian.org/ferret-datasets", access="apt",
        folder="/usr/share/ferret-vis/data",
        notes="apt-get install -y --no-install-recommends ferret-datasets",
    ),
    DataSource(
        "packaged_modis_chlorophyll", "NASA NEO MODIS-Aqua monthly chlorophyll-a, 12 months "
        "of 2015-16 at 0.1 deg south of 47 S: the default chlorophyll", packing.NEO_LICENCE,
        "3.5 MB", packing.NEO_CITATION, "https://neo.gsfc.nasa.gov (retired 2026)",
        access="packaged", folder=str(packing.PACKED_DIR), files=(),
        notes=f"{packing.NEO_FILE}; remade by `make pack-data`",
    ),
    DataSource(
        "packaged_ice_edge", "NSIDC-0051 15 % sea-ice edge latitude, monthly 1979-2018 at "
        "every whole longitude: the default sea-ice cover", packing.EDGE_LICENCE, "0.13 MB",
        packing.EDGE_CITATION, "https://github.com/AustralianAntarcticDivision/sospatial",
        access="packaged", folder=str(packing.PACKED_DIR),
        notes=f"{packing.EDGE_FILE}; remade by `make pack-data`",
    ),
    DataSource(
        "packaged_aspect_thickness", "ASPeCt mean sea-ice thickness by region and season "
        "(ship observations 1981-2005): the default ice thickness", packing.ASPECT_LICENCE,
        "1 kB", packing.ASPECT_CITATION, "https://doi.org/10.1029/2007JC004254",
        access="packaged", folder=str(packing.PACKED_DIR),
        notes=f"{packing.ASPECT_FILE}; remade by `make pack-data`",
    ),
)}


# ---- CMEMS GLORYS12V1 monthly means: the bottom-layer current of the swimmers (issue 19) ----
#: ``copernicusmarine subset`` command of the bottom currents (Southern Ocean south of 50°S).
GLORYS_SUBSET = (
    "copernicusmarine login; copernicusmarine subset --dataset-id "
    "cmems_mod_glo_phy_my_0.083deg_P1M-m --variable uo --variable vo "
    "--minimum-longitude -180 --maximum-longitude 180 --minimum-latitude -80 "
    "--maximum-latitude -50 --minimum-depth 0 --maximum-depth 6000 "
    "--start-datetime 2003-01-01 --end-datetime 2018-12-31 "
    "--output-directory DATA_DIR/glorys12_monthly --output-filename glorys12_uo_vo.nc")
CATALOG["glorys12_monthly"] = DataSource(
    "glorys12_monthly", "CMEMS GLORYS12V1 monthly mean currents uo, vo (GLOBAL_MULTIYEAR_"
    "PHY_001_030, cmems_mod_glo_phy_my_0.083deg_P1M-m, 1/12°, 50 levels): the bottom layer "
    "of `env build --bottom-currents glorys`",
    "Copernicus Marine Service licence (free, cite: E.U. Copernicus Marine Service "
    "Information)", "≈ 7.5 GB a year south of 50°S (float32, all 50 levels)",
    "Lellouche, J.-M. et al. (2021) The Copernicus Global 1/12° Oceanic and Sea Ice GLORYS12 "
    "Reanalysis. Front. Earth Sci. 9, 698876. E.U. Copernicus Marine Service Information, "
    "doi:10.48670/moi-00021",
    "https://data.marine.copernicus.eu/product/GLOBAL_MULTIYEAR_PHY_001_030/description",
    access="registration",
    notes="free Copernicus Marine login (pip install copernicusmarine), then: "
          + GLORYS_SUBSET + " (any *.nc files of the folder are read; every month of the "
          "build's --years is needed)",
)

def get_source(name: str) -> DataSource:
    """The catalogue entry *name*, or :class:`InputError` listing the known names."""
    try:
        return CATALOG[name]
    except KeyError:
        raise InputError(f"unknown dataset {name!r}", variable="NAME",
                         fix=f"known: {', '.join(sorted(CATALOG))}") from None


def how_to_get(name: str) -> str:
    """One sentence telling how to obtain dataset *name* (used in missing-file errors)."""
    source = CATALOG.get(name)
    if source is None:
        return "check the path"
    if source.access == "direct":
        return f"get it with `featherstar data fetch {name}` ({source.url})"
    if source.access == "apt":
        return f"install it with `{source.notes}`"
    if source.access == "packaged":
        return f"it is packaged with FeatherStar ({source.folder}): reinstall featherstar"
    if source.access == "retired":
        return f"{source.title} is retired: {source.retired}"
    if source.access == "open":
        return (f"download it by hand (open, no login) from {source.url}"
                + (f"; {source.notes}" if source.notes else ""))
    return (f"{source.title} needs a login (free registration): download it from {source.url}"
            + (f"; {source.notes}" if source.notes else ""))


def default_data_dir() -> Path:
    """``$FEATHERSTAR_DATA`` or the user cache folder of FeatherStar."""
    env = os.environ.get("FEATHERSTAR_DATA")
    return Path(env) if env else Path(pooch.os_cache("featherstar"))


def _folder(source: DataSource, data_dir: PathLike | None) -> Path:
    if source.access in ("apt", "packaged"):
        return Path(source.folder)
    return Path(data_dir or default_data_dir()) / (source.folder or source.name)


def require_data_file(name: str, filename: str, data_dir: PathLike | None = None) -> Path:
    """Path of *filename* of dataset *name* in the data directory.

    Raises :class:`InputError` naming the missing file and how to get it when it is absent.
    """
    path = _folder(get_source(name), data_dir) / filename
    if not path.exists():
        raise InputError("missing input file", source=path, fix=how_to_get(name))
    return path


def _present(folder: Path, f: DataFile) -> bool:
    """Whether the files the build reads from *f* are in *folder* and look right.

    A present file of the wrong format (an HTML page saved by an older fetch) is deleted so
    that it is fetched again.
    """
    from .download import content_kind

    paths = [folder / t for t in f.targets]
    if not all(p.exists() for p in paths):
        return False
    if not f.unpack and f.format is not None:
        with open(paths[0], "rb") as fh:
            if content_kind(fh.read(512)) != f.format:
                paths[0].unlink()
                return False
    return True


def fetch(name: str | DataSource, data_dir: PathLike | None = None,
          progress: bool = False) -> list[Path]:
    """Download every file of dataset *name* into ``DATA_DIR/NAME`` (skips files present).

    Each file is verified (not HTML, size range, format's first bytes, SHA-256 where known:
    :mod:`.download`) before it gets its name; archives are unpacked into the layout the
    build reads.

    Parameters
    ----------
    name : str or DataSource
        Catalogue name (or an entry).
    data_dir : str or Path, optional
        Data directory; default :func:`default_data_dir`.
    progress : bool
        Unused placeholder for a progress bar (kept for the CLI).

    Returns
    -------
    list of Path
        Local paths of the files the build reads.

    Raises
    ------
    InputError
        For datasets that are retired or need a registration or a package, a failed
        download, or a refused file (HTML, wrong format, size or SHA-256).
    """
    from .download import download, unpack_zip

    source = name if isinstance(name, DataSource) else get_source(name)
    if source.access == "retired":
        raise InputError("this dataset is retired", variable=source.name,
                         fix=source.retired)
    if source.access != "direct" or not source.files:
        raise InputError("this dataset cannot be downloaded automatically",
                         variable=source.name, fix=how_to_get(source.name))
    folder = _folder(source, data_dir)
    paths: list[Path] = []
    for f in source.files:
        if _present(folder, f):
            paths.extend(folder / t for t in f.targets)  # nothing to fetch
            continue
        path = download(f.url, folder / f.name, kind=f.format, size=f.size, sha256=f.sha256,
                        variable=source.name)
        paths.extend(unpack_zip(path, f.unpack, folder) if f.unpack else [path])
    return paths


