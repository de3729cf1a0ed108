"""A fetch that knows what it got: against a local HTTP server on 127.0.0.1 (no network).

The server (http.server in a thread, started here) serves good files, an HTML notice with
HTTP 200 (what NASA NEO's archive URLs answer since its retirement), the same notice under a
binary content type, a redirect to it, a file cut short mid-transfer and a file that is
complete but too small, and a zip archive.
"""

import hashlib
import http.server
import io
import threading
import zipfile
from functools import partial

import pytest
from typer.testing import CliRunner

from featherstar.cli.data import app
from featherstar.environment.catalog import CATALOG, DataFile, DataSource, fetch
from featherstar.environment.download import content_kind
from featherstar.errors import InputError

TIFF = b"II*\x00" + bytes(range(256)) * 40  # ≈ 10 kB little-endian TIFF header + data
NETCDF = b"CDF\x01" + bytes(10_000)
NOTICE = (b"<!DOCTYPE html>\n<html><head><title>NEO has been retired</title></head>"
          b"<body>NASA Earth Observations was decommissioned.</body></html>")


def _zip() -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        zf.writestr("GEBCO_2024.nc", NETCDF)
        zf.writestr("GEBCO_Grid_documentation.pdf", b"%PDF-1.4")
    return buf.getvalue()


ROUTES = {
    "/good.tif": (200, "image/tiff", TIFF),
    "/good.nc": (200, "application/x-netcdf", NETCDF),
    "/notice.tif": (200, "text/html; charset=utf-8", NOTICE),
    "/notice-binary.tif": (200, "application/octet-stream", NOTICE),
    "/small.tif": (200, "image/tiff", TIFF[:2000]),
    "/archive.zip": (200, "application/zip", _zip()),
}


class Handler(http.server.BaseHTTPRequestHandler):
    """The routes above, a redirect to the notice and a transfer cut short."""

    def log_message(self, *args):  # keep test output quiet
        pass

    def do_GET(self):
        if self.path == "/moved.tif":
            self.send_response(302)
            self.send_header("Location", "/notice.tif")
            self.end_headers()
            return
        if self.path == "/cut.tif":  # announces the whole file, sends a third, hangs up
            self.send_response(200)
            self.send_header("Content-Type", "image/tiff")
            self.send_header("Content-Length", str(len(TIFF)))
            self.end_headers()
            self.wfile.write(TIFF[: len(TIFF) // 3])
            self.wfile.flush()
            self.close_connection = True
            return
        if self.path not in ROUTES:
            self.send_error(404)
            return
        status, ctype, body = ROUTES[self.path]
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)


@pytest.fixture(scope="module")
def server():
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), partial(Handler))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def _one(url, name="month.tif", **kw):
    return DataSource("testdata", "test dataset", "CC0", "10 kB", "nobody (2026)", url,
                      files=(DataFile(name, url, size=kw.pop("size", (5000, 20_000)), **kw),))


def _left(folder):
    return sorted(p.name for p in folder.rglob("*")) if folder.exists() else []


def test_magic_bytes():
    assert content_kind(TIFF) == "tiff" and content_kind(b"MM\x00*rest") == "tiff"
    assert content_kind(NETCDF) == "netcdf" and content_kind(b"CDF\x02") == "netcdf"
    assert content_kind(b"\x89HDF\r\n\x1a\nxx") == "netcdf"
    assert content_kind(b"PK\x03\x04") == "zip" and content_kind(b"\x1f\x8b\x08") == "gzip"
    assert content_kind(b"\xef\xbb\xbf  <!doctype HTML>") == "html"
    assert content_kind(b"hello") is None


def test_good_files_are_fetched_and_verified(server, tmp_path):
    sha = hashlib.sha256(TIFF).hexdigest()
    [path] = fetch(_one(f"{server}/good.tif", sha256=sha), tmp_path)
    assert path == tmp_path / "testdata" / "month.tif" and path.read_bytes() == TIFF
    assert _left(tmp_path / "testdata") == ["month.tif"]  # no .part left
    [nc] = fetch(_one(f"{server}/good.nc", name="x.nc"), tmp_path)
    assert nc.read_bytes()[:4] == b"CDF\x01"


@pytest.mark.parametrize("route, message", [
    ("notice.tif", "HTML page"),           # HTTP 200, text/html
    ("notice-binary.tif", "HTML page"),    # HTTP 200, HTML under a binary content type
    ("moved.tif", "redirected to"),        # 302 to the HTML notice
    ("small.tif", "size 2.0 kB outside"),  # complete but too small for the product
    ("good.nc", "not a tiff file"),        # another format under a .tif name
])
def test_refused_downloads_leave_nothing(server, tmp_path, route, message):
    with pytest.raises(InputError, match=message) as err:
        fetch(_one(f"{server}/{route}"), tmp_path)
    assert err.value.variable == "testdata" and route in err.value.source
    assert _left(tmp_path / "testdata") == []


def test_a_cut_transfer_keeps_only_its_part_file(server, tmp_path):
    with pytest.raises(InputError, match="download failed"):
        fetch(_one(f"{server}/cut.tif"), tmp_path)
    assert _left(tmp_path / "testdata") in ([], ["month.tif.part"])  # never month.tif


def test_checksum_mismatch_is_refused(server, tmp_path):
    with pytest.raises(InputError, match="checksum mismatch"):
        fetch(_one(f"{server}/good.tif", sha256="0" * 64), tmp_path)
    assert _left(tmp_path / "testdata") == []


def test_an_html_page_saved_by_an_old_fetch_is_fetched_again(server, tmp_path):
    folder = tmp_path / "testdata"
    folder.mkdir()
    (folder / "month.tif").write_bytes(NOTICE)
    [path] = fetch(_one(f"{server}/good.tif"), tmp_path)
    assert path.read_bytes() == TIFF


def test_archives_are_unpacked_into_the_build_layout(server, tmp_path):
    source = DataSource("gebco_test", "t", "l", "s", "c", server, files=(
        DataFile("gebco_2024.zip", f"{server}/archive.zip", unpack=("GEBCO_2024.nc",),
                 size=(1000, 100_000)),))
    [path] = fetch(source, tmp_path)
    assert path == tmp_path / "gebco_test" / "GEBCO_2024.nc" and path.read_bytes() == NETCDF
    assert _left(tmp_path / "gebco_test") == ["GEBCO_2024.nc"]
    assert fetch(source, tmp_path) == [path]  # present: nothing fetched, no loop


def test_cli_fetch_of_an_html_answer_fails_in_one_line(server, tmp_path, monkeypatch):
    monkeypatch.setitem(CATALOG, "testdata", _one(f"{server}/moved.tif"))
    result = CliRunner().invoke(app, ["fetch", "testdata", "--data-dir", str(tmp_path)])
    assert result.exit_code == 2
    assert "HTML page" in result.output and "Traceback" not in result.output
    assert _left(tmp_path / "testdata") == []


def test_every_downloadable_catalogue_file_has_a_size_range_and_format():
    for source in CATALOG.values():
        for f in source.files:
            assert f.size is not None and 0 < f.size[0] < f.size[1], (source.name, f.name)
            assert f.format in ("tiff", "netcdf", "zip", "gzip"), (source.name, f.name)
            assert f.sha256 is None or len(f.sha256) == 64
