"""Dataset catalogue and downloads (pooch) against a local HTTP server on 127.0.0.1."""

import hashlib
import http.server
import json
import threading
from functools import partial
from pathlib import Path

import pytest
from typer.testing import CliRunner

from featherstar.cli.data import app
from featherstar.environment import catalog
from featherstar.environment.catalog import CATALOG, DataFile, DataSource, fetch
from featherstar.errors import InputError

PAYLOAD = bytes(range(256)) * 400  # 100 kB


class RangeHandler(http.server.SimpleHTTPRequestHandler):
    """Static files with HTTP Range support (206), recording the Range headers seen."""

    ranges: list = []

    def log_message(self, *args):  # keep test output quiet
        pass

    def do_GET(self):
        path = self.translate_path(self.path)
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError:
            self.send_error(404)
            return
        header = self.headers.get("Range")
        type(self).ranges.append(header)
        start = 0
        if header and header.startswith("bytes="):
            start = int(header[6:].split("-")[0])
            if start >= len(data):
                self.send_response(416)
                self.end_headers()
                return
            self.send_response(206)
            self.send_header("Content-Range", f"bytes {start}-{len(data) - 1}/{len(data)}")
        else:
            self.send_response(200)
        self.send_header("Content-Length", str(len(data) - start))
        self.end_headers()
        self.wfile.write(data[start:])


@pytest.fixture
def server(tmp_path):
    root = tmp_path / "www"
    root.mkdir()
    (root / "a.bin").write_bytes(PAYLOAD)
    (root / "b.bin").write_bytes(PAYLOAD[::-1])
    RangeHandler.ranges = []
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                            partial(RangeHandler, directory=str(root)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def _source(url, sha_a=None, name="testdata"):
    return DataSource(
        name, "test dataset", "CC0", "100 kB", "nobody (2026)", url,
        files=(DataFile("a.bin", f"{url}/a.bin", sha_a), DataFile("b.bin", f"{url}/b.bin")),
    )


def test_catalog_entries_are_complete():
    for name, s in CATALOG.items():
        assert s.name == name
        for attr in ("title", "licence", "size", "citation", "url"):
            assert getattr(s, attr), (name, attr)
        assert s.access in ("direct", "open", "registration", "apt", "retired", "packaged")
        assert s.needs in ("open", "login", "package", "retired", "packaged")
        if s.access == "packaged":  # shipped inside the package: its file is there
            assert (Path(s.folder) / s.notes.split(";")[0]).is_file(), name
        assert bool(s.retired) == (s.access == "retired")
        if s.access == "direct":
            assert s.files and all(f.url.startswith("https://") for f in s.files)
    assert len(CATALOG["neo_chlorophyll"].files) == 192  # 16 years of months (Sec 4.7)
    assert {s.name for s in CATALOG.values() if s.access == "packaged"} == {
        "packaged_modis_chlorophyll", "packaged_ice_edge", "packaged_aspect_thickness"}


def test_a_packaged_dataset_is_not_fetched():
    with pytest.raises(InputError, match="packaged with FeatherStar"):
        fetch("packaged_ice_edge")


def test_fetch_downloads_checks_hash_and_skips_existing(server, tmp_path):
    sha = hashlib.sha256(PAYLOAD).hexdigest()
    paths = fetch(_source(server, sha), tmp_path / "data")
    assert [p.name for p in paths] == ["a.bin", "b.bin"]
    assert paths[0].read_bytes() == PAYLOAD
    assert paths[0].parent == tmp_path / "data" / "testdata"
    n = len(RangeHandler.ranges)
    fetch(_source(server, sha), tmp_path / "data")
    assert len(RangeHandler.ranges) == n  # nothing downloaded again


def test_fetch_resumes_a_partial_download(server, tmp_path):
    folder = tmp_path / "data" / "testdata"
    folder.mkdir(parents=True)
    (folder / "a.bin.part").write_bytes(PAYLOAD[:30000])
    sha = hashlib.sha256(PAYLOAD).hexdigest()
    paths = fetch(_source(server, sha), tmp_path / "data")
    assert paths[0].read_bytes() == PAYLOAD
    assert "bytes=30000-" in RangeHandler.ranges
    assert not (folder / "a.bin.part").exists()


def test_fetch_hash_mismatch_and_http_error(server, tmp_path):
    with pytest.raises(InputError, match="checksum mismatch"):
        fetch(_source(server, "0" * 64), tmp_path / "data")
    assert not (tmp_path / "data" / "testdata" / "a.bin").exists()
    bad = DataSource("bad", "t", "l", "s", "c", server,
                     files=(DataFile("nope.bin", f"{server}/nope.bin"),))
    with pytest.raises(InputError, match="download failed"):
        fetch(bad, tmp_path / "data")


def test_registration_only_and_missing_file_errors(tmp_path):
    with pytest.raises(InputError, match="cannot be downloaded") as exc:
        fetch("bedmachine_antarctica", tmp_path)
    assert "https://nsidc.org/data/nsidc-0756" in exc.value.fix
    with pytest.raises(InputError, match="missing input file") as exc:
        catalog.require_data_file("ncep_cloud_cover", "tcdc.eatm.mon.mean.nc", tmp_path)
    assert exc.value.source.endswith("tcdc.eatm.mon.mean.nc")
    assert "featherstar data fetch ncep_cloud_cover" in exc.value.fix
    with pytest.raises(InputError, match="unknown dataset"):
        fetch("nope", tmp_path)


def test_retired_neo_fails_in_one_line_and_leaves_nothing(tmp_path):
    for name in ("neo_chlorophyll", "neo_cloud_fraction"):
        assert CATALOG[name].needs == "retired"
        with pytest.raises(InputError, match="retired") as exc:
            fetch(name, tmp_path)
        assert "September 2026" in exc.value.fix
    assert not any(tmp_path.iterdir())
    result = CliRunner().invoke(app, ["fetch", "neo_chlorophyll", "--data-dir", str(tmp_path)])
    assert result.exit_code == 2 and "retired" in result.output
    assert "oceancolor_l3m_chl" in result.output


def test_list_says_what_each_source_needs():
    entries = {e["name"]: e for e in json.loads(CliRunner().invoke(app, ["list", "--json"])
                                                .stdout)}
    assert entries["neo_chlorophyll"]["needs"] == "retired"
    assert entries["oceancolor_l3m_chl"]["needs"] == "login"
    assert entries["ncep_cloud_cover"]["needs"] == "open"
    assert entries["ferret_datasets"]["needs"] == "package"


def test_catalogue_facts(tmp_path):
    # open direct downloads without a login, even if not fetched automatically
    for name in ("giomas", "ibcso_v1"):
        assert CATALOG[name].needs == "open" and "no login" in catalog.how_to_get(name)
    assert "PANGAEA.805734" in CATALOG["ibcso_v1"].url
    assert CATALOG["oscar_v1"].url.endswith("OSCAR_L4_OC_third-deg_YEARLY")
    assert "32 MB" in CATALOG["oscar_v2"].size and "84 MB" in CATALOG["ferret_datasets"].size
    assert "checksum" not in (catalog.__doc__ or "").replace("SHA-256", "")
    with pytest.raises(InputError, match="cannot be downloaded automatically") as err:
        fetch("giomas", tmp_path)
    assert "psc.apl.washington.edu" in err.value.fix


def test_list_is_readable_at_80_columns():
    result = CliRunner().invoke(app, ["list"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    blocks = result.stdout.strip().split("\n\n")
    assert len(blocks) == len(CATALOG)
    for block, source in zip(blocks, CATALOG.values(), strict=True):
        first, *rest = block.splitlines()
        assert first.startswith(source.name) and f"[{source.needs}" in first
        for line in rest:
            assert len(line) <= 78 or line.strip().startswith("https://"), line
    neo = blocks[list(CATALOG).index("neo_chlorophyll")]
    assert "[retired]" in neo and "retired: NASA decommissioned NEO" in neo


def test_default_data_dir_env(monkeypatch, tmp_path):
    monkeypatch.setenv("FEATHERSTAR_DATA", str(tmp_path))
    assert catalog.default_data_dir() == tmp_path


def test_cli_list_and_fetch(server, tmp_path, monkeypatch):
    runner = CliRunner()
    result = runner.invoke(app, ["list", "--json"])
    assert result.exit_code == 0, result.output
    entries = json.loads(result.stdout)
    names = {e["name"] for e in entries}
    assert {"ibcso_v2", "gebco_2024", "neo_chlorophyll", "cats2008"} <= names
    assert all(e["licence"] and e["url"] and e["citation"] and e["size"] for e in entries)
    table = runner.invoke(app, ["list"])
    assert table.exit_code == 0 and "gebco_2024" in table.stdout
    monkeypatch.setitem(CATALOG, "testdata", _source(server))
    result = runner.invoke(app, ["fetch", "testdata", "--data-dir", str(tmp_path / "d")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "d" / "testdata" / "b.bin").read_bytes() == PAYLOAD[::-1]
    result = runner.invoke(app, ["fetch", "cats2008", "--data-dir", str(tmp_path / "d")])
    assert result.exit_code == 2
    assert "usap-dc.org" in result.output
