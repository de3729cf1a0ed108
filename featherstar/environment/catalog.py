"""Catalogue of the real datasets of thesis Sec 4.7 and their download.

Every dataset has its licence, approximate size, citation and download URL. Datasets that are
openly downloadable are fetched with pooch (``featherstar data fetch NAME``): files are checked
against a known SHA-256 where one exists, and an interrupted download resumes from its
``.part`` file (HTTP range request). Datasets behind a registration (NASA Earthdata, USAP-DC)
cannot be fetched automatically; the error for a missing file then gives their URL.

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
    """One file of a dataset: its name in the data directory, URL and SHA-256 (or None)."""

    name: str
    url: str
    sha256: str | None = None


@dataclass(frozen=True)
class DataSource:
    """A real dataset used by the environment build.

    ``access`` is ``"direct"`` (downloadable with ``featherstar data fetch``),
    ``"registration"`` (free but behind a login: download by hand from ``url``) or ``"apt"``
    (a Debian package).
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

    def to_dict(self) -> dict:
        """Plain dict (for ``featherstar data list --json``)."""
        return {
            "name": self.name, "title": self.title, "licence": self.licence,
            "size": self.size, "citation": self.citation, "url": self.url,
            "access": self.access, "folder": self.folder or self.name,
            "files": [f.name for f in self.files], "notes": self.notes,
        }


def _monthly(code: str, base: str, suffix: str) -> tuple[DataFile, ...]:
    return tuple(
        DataFile(f"{code}_{y}-{m:02d}{suffix}", f"{base}/{code}_{y}-{m:02d}{suffix}")
        for y in YEARS for m in range(1, 13)
    )


_NEO = "https://neo.gsfc.nasa.gov/archive/geotiff.float"

CATALOG: dict[str, DataSource] = {s.name: s for s in (
    DataSource(
        "ibcso_v1", "IBCSO v1.0 bathymetry, 500 m polar stereographic (thesis Sec 4.7)",
        "CC-BY 3.0", "≈ 0.5 GB",
        "Arndt, J. E. et al. (2013) The International Bathymetric Chart of the Southern Ocean "
        "(IBCSO) Version 1.0. Geophys. Res. Lett. 40, 3111–3117. doi:10.1594/PANGAEA.805736",
        "https://doi.pangaea.de/10.1594/PANGAEA.805736", access="registration",
        notes="download the bed GeoTIFF by hand from PANGAEA into the data directory",
    ),
    DataSource(
        "ibcso_v2", "IBCSO v2 bathymetry (bed), 500 m, EPSG:9354", "CC-BY 4.0", "≈ 1.5 GB",
        "Dorschel, B. et al. (2022) The International Bathymetric Chart of the Southern Ocean "
        "Version 2. Sci. Data 9, 275. doi:10.1594/PANGAEA.937574",
        "https://doi.pangaea.de/10.1594/PANGAEA.937574",
        files=(DataFile("IBCSO_v2_bed.tif",
                        "https://download.pangaea.de/dataset/937574/files/IBCSO_v2_bed.tif"),),
    ),
    DataSource(
        "gebco_2024", "GEBCO 2024 global bathymetry, 15 arc-second NetCDF (zip)",
        "public domain (attribution requested)", "≈ 4 GB (7.5 GB unzipped)",
        "GEBCO Compilation Group (2024) GEBCO 2024 Grid. "
        "doi:10.5285/1c44ce99-0a0d-5f4f-e063-7086abc0ea0f",
        "https://www.gebco.net/data-products/gridded-bathymetry-data",
        files=(DataFile("gebco_2024.zip",
                        "https://www.bodc.ac.uk/data/open_download/gebco/gebco_2024/zip/"),),
        notes="south of 50°S GEBCO 2024 is IBCSO v2",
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
        "https://neo.gsfc.nasa.gov/view.php?datasetId=MY1DMM_CHLORA",
        files=_monthly("MY1DMM_CHLORA", f"{_NEO}/MY1DMM_CHLORA", ".FLOAT.TIFF"),
    ),
    DataSource(
        "neo_cloud_fraction", "NASA NEO MODIS monthly cloud fraction (MODAL2_M_CLD_FR), 0.1° "
        "float GeoTIFF, 2003–2018", "NASA open data (no restriction)",
        "≈ 10 MB a month, ≈ 2 GB for 192 months",
        "NASA Earth Observations, MODIS cloud fraction (MOD06 derived)",
        "https://neo.gsfc.nasa.gov/view.php?datasetId=MODAL2_M_CLD_FR",
        files=_monthly("MODAL2_M_CLD_FR", f"{_NEO}/MODAL2_M_CLD_FR", ".FLOAT.TIFF"),
    ),
    DataSource(
        "oceancolor_l3m_chl", "NASA OceanColor MODIS-Aqua L3m monthly chlorophyll (chlor_a, "
        "9 km NetCDF)", "NASA open data (Earthdata login)", "≈ 20 MB a month",
        "NASA OBPG (2022) MODIS-Aqua Level-3 Mapped Chlorophyll Data, R2022.0. "
        "doi:10.5067/AQUA/MODIS/L3M/CHL/2022",
        "https://oceandata.sci.gsfc.nasa.gov/l3/", access="registration",
        notes="files AQUA_MODIS.YYYYMMDD_YYYYMMDD.L3m.MO.CHL.chlor_a.9km.nc",
    ),
    DataSource(
        "giomas", "GIOMAS monthly sea-ice thickness (heff), global curvilinear grid",
        "free for research (cite)", "≈ 5 MB a year",
        "Zhang, J. & Rothrock, D. A. (2003) Mon. Wea. Rev. 131, 845–861",
        "https://psc.apl.washington.edu/zhang/Global_seaice/data.html", access="registration",
        notes="download heff.HYYYY and the grid file by hand (no stable direct URLs)",
    ),
    DataSource(
        "oscar_v2", "OSCAR 2.0 daily surface currents, 0.25° NetCDF (PO.DAAC)",
        "NASA open data (Earthdata login)", "≈ 8 MB a day",
        "ESR (2022) OSCAR third degree / OSCAR 2.0 ocean surface currents. "
        "doi:10.5067/OSCAR-25F20",
        "https://podaac.jpl.nasa.gov/dataset/OSCAR_L4_OC_FINAL_V2.0", access="registration",
    ),
    DataSource(
        "oscar_v1", "OSCAR v1 third-degree 5-day surface currents (yearly NetCDF)",
        "NASA open data (Earthdata login)", "≈ 300 MB a year",
        "Bonjean, F. & Lagerloef, G. S. E. (2002) J. Phys. Oceanogr. 32, 2938–2954. "
        "doi:10.5067/OSCAR-03D01",
        "https://podaac.jpl.nasa.gov/dataset/OSCAR_L4_OC_third-deg", access="registration",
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
        "the demo environment", "public domain (NOAA)", "28 MB",
        "Debian package ferret-datasets (NOAA/PMEL Ferret demonstration data)",
        "https://packages.debian.org/ferret-datasets", access="apt",
        folder="/usr/share/ferret-vis/data",
        notes="apt-get install -y --no-install-recommends ferret-datasets",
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
    return (f"{source.title} needs a registration: download it from {source.url}"
            + (f"; {source.notes}" if source.notes else ""))


def default_data_dir() -> Path:
    """``$FEATHERSTAR_DATA`` or the user cache folder of FeatherStar."""
    env = os.environ.get("FEATHERSTAR_DATA")
    return Path(env) if env else Path(pooch.os_cache("featherstar"))


def _folder(source: DataSource, data_dir: PathLike | None) -> Path:
    if source.access == "apt":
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


class ResumingDownloader:
    """pooch downloader that keeps a ``.part`` file and resumes it with an HTTP Range request.

    pooch calls it with the URL and a temporary output file; the bytes are accumulated in
    ``<destination>.part`` (kept when the transfer breaks) and copied to the output file when
    complete, after which pooch checks the hash and moves the file into place.
    """

    def __init__(self, destination: PathLike, timeout: float = 60.0,
                 chunk: int = 1 << 20) -> None:
        self.destination = Path(destination)
        self.timeout = timeout
        self.chunk = chunk

    def __call__(self, url: str, output_file: PathLike,
                 pooch_obj: pooch.Pooch | None = None) -> None:
        import requests

        part = self.destination.with_name(self.destination.name + ".part")
        part.parent.mkdir(parents=True, exist_ok=True)
        start = part.stat().st_size if part.exists() else 0
        headers = {"Range": f"bytes={start}-"} if start else {}
        with requests.get(url, headers=headers, stream=True, timeout=self.timeout) as resp:
            if resp.status_code == 416:  # already complete
                pass
            else:
                resp.raise_for_status()
                mode = "ab" if start and resp.status_code == 206 else "wb"
                with open(part, mode) as fh:
                    for block in resp.iter_content(self.chunk):
                        fh.write(block)
        with open(part, "rb") as src, open(output_file, "wb") as dst:
            while block := src.read(self.chunk):
                dst.write(block)
        part.unlink()


def fetch(name: str | DataSource, data_dir: PathLike | None = None,
          progress: bool = False) -> list[Path]:
    """Download every file of dataset *name* into ``DATA_DIR/NAME`` (skips files present).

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
        Local paths of the files.

    Raises
    ------
    InputError
        For datasets that need a registration or a package, a failed download or a file
        whose SHA-256 does not match.
    """
    import requests

    source = name if isinstance(name, DataSource) else get_source(name)
    if source.access != "direct" or not source.files:
        raise InputError("this dataset cannot be downloaded automatically",
                         variable=source.name, fix=how_to_get(source.name))
    folder = _folder(source, data_dir)
    paths = []
    for f in source.files:
        dest = folder / f.name
        try:
            path = pooch.retrieve(
                f.url, known_hash=f"sha256:{f.sha256}" if f.sha256 else None, fname=f.name,
                path=folder, downloader=ResumingDownloader(dest), progressbar=False,
            )
        except ValueError as exc:  # pooch: hash mismatch
            raise InputError(f"checksum mismatch: {exc}", source=dest, variable=source.name,
                             fix="the download is corrupt; run the fetch again") from None
        except (requests.RequestException, OSError) as exc:
            raise InputError(f"download failed: {exc}", source=f.url, variable=source.name,
                             fix="check the network and run the fetch again (it resumes)"
                             ) from None
        paths.append(Path(path))
    return paths
