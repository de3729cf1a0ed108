r"""Downloads of catalogue files that know what they got (``featherstar data fetch``).

A file is fetched to ``<name>.part`` (an interrupted transfer resumes from it with an HTTP
Range request), then checked before it is given its name:

* the answer is not an HTML page (a provider's notice served with HTTP 200, or a redirect to
  one: NASA NEO's retirement page);
* its size is within the catalogue's expected range, and the transfer delivered the
  ``Content-Length`` announced;
* its first bytes are those of its format (TIFF ``II*\0``/``MM\0*``, netCDF ``CDF\1``,
  ``CDF\2``, ``CDF\5``, HDF5, zip ``PK\3\4``, gzip ``\x1f\x8b``);
* its SHA-256, where the catalogue has one.

A refused file is deleted: nothing that looks like data is left. Only a broken transfer keeps
its ``.part`` (not data by its name) for the next fetch to resume. Archives are unpacked
member by member (each to a temporary name, then renamed) and removed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from collections.abc import Iterable
from pathlib import Path

from .._typing import PathLike
from ..errors import InputError

__all__ = ["MAGIC", "content_kind", "download", "kind_of", "unpack_zip", "verify"]

#: First bytes of each format a catalogue file may have.
MAGIC = {
    "tiff": (b"II*\x00", b"MM\x00*"),
    "netcdf": (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n"),
    "zip": (b"PK\x03\x04",),
    "gzip": (b"\x1f\x8b",),
}
_SUFFIX_KIND = {".tif": "tiff", ".tiff": "tiff", ".nc": "netcdf", ".nc4": "netcdf",
                ".grd": "netcdf", ".zip": "zip", ".gz": "gzip"}
_MOVED = ("the provider may have moved or retired the file: see `featherstar data list` "
          "and the dataset's page")
_HTML = (b"<!doctype html", b"<html", b"<head", b"<!--", b"<?xml", b"<body")


def kind_of(name: str) -> str | None:
    """Format expected from a file name (``tiff``, ``netcdf``, ``zip``, ``gzip``) or None."""
    return _SUFFIX_KIND.get(Path(name.lower()).suffix)


def content_kind(head: bytes) -> str | None:
    """Format of a file from its first bytes: a key of :data:`MAGIC`, ``"html"`` or None."""
    for kind, magics in MAGIC.items():
        if head.startswith(magics):
            return kind
    text = head.lstrip(b"\xef\xbb\xbf \t\r\n").lower()
    if text.startswith(_HTML):
        return "html"
    return None


def _size_text(n: float) -> str:
    for unit in ("B", "kB", "MB", "GB"):
        if n < 1000 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000.0
    return f"{n:.1f} GB"


def verify(path: Path, *, kind: str | None, size: tuple[int, int] | None,
           sha256: str | None, url: str, variable: str | None = None) -> None:
    """Raise :class:`InputError` unless *path* has the format, size and hash expected."""
    with open(path, "rb") as fh:
        head = fh.read(512)
    found = content_kind(head)
    if found == "html":
        raise InputError("the server answered with an HTML page, not the data file",
                         source=url, variable=variable, fix=_MOVED)
    if kind is not None and found != kind:
        raise InputError(f"not a {kind} file (first bytes {head[:8]!r})", source=url,
                         variable=variable, fix="not the expected product: check the URL")
    n = path.stat().st_size
    if size is not None and not size[0] <= n <= size[1]:
        raise InputError(f"size {_size_text(n)} outside the expected "
                         f"{_size_text(size[0])}–{_size_text(size[1])}", source=url,
                         variable=variable, fix="truncated or another product: fetch again")
    if sha256 is not None:
        digest = hashlib.sha256()
        with open(path, "rb") as fh:
            while block := fh.read(1 << 20):
                digest.update(block)
        if digest.hexdigest() != sha256.lower():
            raise InputError(f"checksum mismatch: SHA-256 {digest.hexdigest()}, expected "
                             f"{sha256}", source=url, variable=variable,
                             fix="the download is corrupt; run the fetch again")


def download(url: str, dest: PathLike, *, kind: str | None = None,
             size: tuple[int, int] | None = None, sha256: str | None = None,
             timeout: float = 60.0, chunk: int = 1 << 20, variable: str | None = None
             ) -> Path:
    """Fetch *url* to *dest* through ``dest.part``, verified before it is renamed.

    Raises
    ------
    InputError
        A failed transfer (the ``.part`` is kept to resume), or a refused file (HTML,
        wrong format, size or hash: deleted).
    """
    import requests

    dest = Path(dest)
    part = dest.with_name(dest.name + ".part")
    part.parent.mkdir(parents=True, exist_ok=True)
    start = part.stat().st_size if part.exists() else 0
    headers = {"Range": f"bytes={start}-"} if start else {}
    try:
        with requests.get(url, headers=headers, stream=True, timeout=timeout) as resp:
            if resp.status_code != 416:  # 416: the .part is already complete
                resp.raise_for_status()
                if "html" in resp.headers.get("Content-Type", "").lower():
                    part.unlink(missing_ok=True)
                    raise InputError(
                        "the server answered with an HTML page, not the data file"
                        + (f" (redirected to {resp.url})" if resp.url != url else ""),
                        source=url, variable=variable, fix=_MOVED)
                resumed = bool(start) and resp.status_code == 206
                expected = resp.headers.get("Content-Length")
                got = 0
                with open(part, "ab" if resumed else "wb") as fh:
                    for block in resp.iter_content(chunk):
                        fh.write(block)
                        got += len(block)
                if expected is not None and got < int(expected):
                    raise requests.exceptions.ChunkedEncodingError(
                        f"transfer ended after {got} of {expected} bytes")
    except requests.RequestException as exc:
        raise InputError(f"download failed: {exc}", source=url, variable=variable,
                         fix="check the network and run the fetch again (it resumes)") from None
    try:
        verify(part, kind=kind, size=size, sha256=sha256, url=url, variable=variable)
    except InputError:
        part.unlink(missing_ok=True)
        raise
    os.replace(part, dest)
    return dest


def unpack_zip(archive: Path, members: Iterable[str], folder: Path) -> list[Path]:
    """Extract *members* (matched by base name) of zip *archive* into *folder*, then delete it.

    Each member is written to a temporary name and renamed when complete.
    """
    import zipfile

    out = []
    try:
        with zipfile.ZipFile(archive) as zf:
            names = {Path(n).name: n for n in zf.namelist() if not n.endswith("/")}
            for member in members:
                if member not in names:
                    raise InputError(f"archive lacks {member} (has: {', '.join(sorted(names))})",
                                     source=archive, fix="is this the right product?")
                target = folder / member
                tmp = target.with_name(target.name + ".unpacking")
                try:
                    with zf.open(names[member]) as src, open(tmp, "wb") as dst:
                        shutil.copyfileobj(src, dst, 1 << 20)
                except (OSError, zipfile.BadZipFile, EOFError) as exc:
                    tmp.unlink(missing_ok=True)
                    raise InputError(f"cannot unpack {member} ({exc})", source=archive,
                                     fix="the archive is corrupt: run the fetch again") from None
                tmp.replace(target)
                out.append(target)
    except zipfile.BadZipFile as exc:
        archive.unlink(missing_ok=True)
        raise InputError(f"not a valid zip archive ({exc})", source=archive,
                         fix="the download is corrupt; run the fetch again") from None
    except InputError:
        archive.unlink(missing_ok=True)
        raise
    archive.unlink()
    return out
