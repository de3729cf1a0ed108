"""CATS2008 circum-Antarctic tide model files, located and handed to pyTMD.

The thesis predicts tidal currents from CATS2008 (Padman et al. 2002, 2008; Howard et al.
2019) with the TMD toolbox (Sec 4.7.3). Here the tides module predicts them with pyTMD; this
module only finds the model files in a data directory, checks that they are readable and
returns the :class:`pyTMD.io.model` that points at them. Two distributions are recognised:

* OTIS binaries (USAP-DC doi:10.15784/601235): ``CATS2008/grid_CATS2008``,
  ``CATS2008/uv.CATS2008.out`` (transports, m² s⁻¹) and ``CATS2008/hf.CATS2008.out``
  (elevations), big-endian Fortran records, optionally gzipped;
* the 2023 NetCDF (TMD3 format, doi:10.15784/601772): ``CATS2008_v2023/CATS2008_v2023.nc`` with
  ``hRe``/``hIm``, ``URe``/``UIm``, ``VRe``/``VIm``, ``wct``, ``mask``, ``constituents`` and
  the ``mapping`` grid mapping.

*directory* may be the parent of these folders (pyTMD's layout) or the folder itself.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from ..._typing import PathLike
from ...errors import InputError
from ._common import open_netcdf, read_bytes

if TYPE_CHECKING:
    import pyTMD.io

__all__ = ["CATS2008_LAYOUTS", "cats2008_model", "find_cats2008"]

#: pyTMD model names and the files (relative to the data directory) each needs for currents.
CATS2008_LAYOUTS = {
    "CATS2008-v2023": ("CATS2008_v2023/CATS2008_v2023.nc",),
    "CATS2008": ("CATS2008/grid_CATS2008", "CATS2008/uv.CATS2008.out"),
}

_TMD3_VARIABLES = ("URe", "UIm", "VRe", "VIm", "wct", "mask", "constituents")


def _existing(path: Path) -> Path | None:
    for candidate in (path, path.with_name(path.name + ".gz")):
        if candidate.exists():
            return candidate
    return None


def find_cats2008(directory: PathLike, version: str | None = None) -> tuple[str, Path, bool]:
    """Locate CATS2008 files.

    Parameters
    ----------
    directory : str or Path
        Data directory holding ``CATS2008/`` or ``CATS2008_v2023/`` (or one of these folders).
    version : {"CATS2008-v2023", "CATS2008"}, optional
        Layout to look for; by default the 2023 NetCDF, then the OTIS binaries.

    Returns
    -------
    (model name, pyTMD directory, compressed)

    Raises
    ------
    InputError
        When the files are missing, with where to get them.
    """
    directory = Path(directory)
    names = [version] if version else list(CATS2008_LAYOUTS)
    for name in names:
        if name not in CATS2008_LAYOUTS:
            raise InputError(f"unknown CATS2008 version {name!r}", variable="version",
                             fix=f"use one of {', '.join(CATS2008_LAYOUTS)}")
        for base in (directory, directory.parent):
            found = [f for rel in CATS2008_LAYOUTS[name] if (f := _existing(base / rel))]
            if len(found) == len(CATS2008_LAYOUTS[name]):
                compressed = any(f.suffix == ".gz" for f in found)
                return name, base, compressed
    from ..catalog import how_to_get

    wanted = " or ".join(" + ".join(CATS2008_LAYOUTS[n]) for n in names)
    raise InputError(f"CATS2008 model files not found (looked for {wanted})",
                     source=directory, fix=how_to_get("cats2008"))


def _check_otis_grid(path: Path) -> None:
    raw = read_bytes(path, "CATS2008")
    if len(raw) < 48:
        raise InputError("too short for an OTIS grid file", source=path,
                         fix="corrupt or truncated: download CATS2008 again")
    nx, ny = np.frombuffer(raw, ">i4", 2, 4)
    (nob,) = np.frombuffer(raw, ">i4", 1, 32)
    if not (0 < nx < 100000 and 0 < ny < 100000 and 0 <= nob < 10**7):
        raise InputError(f"implausible OTIS grid header (nx={nx}, ny={ny}, nob={nob})",
                         source=path, fix="not an OTIS grid file, or corrupt")
    n = int(nx) * int(ny)
    expected = 4 + 32 + 8 + (8 * int(nob) if nob else 4) + 8 + 4 * n + 8 + 4 * n
    if len(raw) < expected:
        raise InputError(f"OTIS grid file truncated ({len(raw)} of {expected + 4} bytes)",
                         source=path, fix="download CATS2008 again")


def _check_otis_transport(path: Path) -> None:
    raw = read_bytes(path, "CATS2008")
    if len(raw) < 36:
        raise InputError("too short for an OTIS transport file", source=path,
                         fix="corrupt or truncated: download CATS2008 again")
    _, nx, ny, nc = np.frombuffer(raw, ">i4", 4, 0)
    if not (0 < nx < 100000 and 0 < ny < 100000 and 0 < nc < 100):
        raise InputError(f"implausible OTIS transport header (nx={nx}, ny={ny}, nc={nc})",
                         source=path, fix="not an OTIS transport file, or corrupt")
    expected = 4 + 28 + 4 * int(nc) + int(nc) * (8 + 16 * int(nx) * int(ny))
    if len(raw) < expected:
        raise InputError(f"OTIS transport file truncated ({len(raw)} of {expected + 4} bytes)",
                         source=path, fix="download CATS2008 again")


def _check_tmd3(path: Path) -> None:
    with open_netcdf(path, "cats2008") as ds:
        for name in _TMD3_VARIABLES:
            if name not in ds.variables:
                raise InputError("variable missing from the CATS2008 NetCDF", source=path,
                                 variable=name, fix="expected the TMD3 (2023) layout")
        if "constituent_order" not in ds["constituents"].attrs:
            raise InputError("constituents has no constituent_order attribute", source=path,
                             variable="constituents", fix="expected the TMD3 (2023) layout")


def cats2008_model(directory: PathLike, version: str | None = None, validate: bool = True
                   ) -> pyTMD.io.model:
    """A :class:`pyTMD.io.model` for CATS2008 currents from files in *directory*.

    Parameters
    ----------
    directory : str or Path
        Folder holding ``CATS2008/`` (OTIS) or ``CATS2008_v2023/`` (NetCDF), or one of them.
    version : {"CATS2008-v2023", "CATS2008"}, optional
        Which distribution; default the first found (2023 NetCDF first).
    validate : bool, default True
        Check the file headers and sizes (corrupt/truncated files raise :class:`InputError`).

    Returns
    -------
    pyTMD.io.model
        With groups ``u``, ``v`` (and ``z`` when its file exists); ``model.open_dataset(
        group="u")`` gives the transports divided by the model's water-column thickness.
    """
    import pyTMD.io

    name, base, compressed = find_cats2008(directory, version)
    # every file exists: find_cats2008 chose this base for it
    files = [cast(Path, _existing(base / rel)) for rel in CATS2008_LAYOUTS[name]]
    if validate:
        if name == "CATS2008":
            _check_otis_grid(files[0])
            _check_otis_transport(files[1])
        else:
            _check_tmd3(files[0])
    groups: tuple[str, ...] = ("u", "v")
    if name == "CATS2008" and _existing(base / "CATS2008/hf.CATS2008.out"):
        groups = ("z", "u", "v")
    elif name == "CATS2008-v2023":
        groups = ("z", "u", "v")
    try:
        model = pyTMD.io.model(base, compressed=compressed, verify=True)
        return model.from_database(name, group=groups)
    except (FileNotFoundError, ValueError) as exc:
        raise InputError(f"pyTMD cannot set up {name}: {exc}", source=base,
                         fix="check the CATS2008 folder layout") from None
