"""`featherstar env build` and `env plot` (issue 3 item 8 and §10)."""

import json

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli.env import app
from featherstar.environment.contract import ENV_REQUIRED_VARIABLES
from featherstar.environment.readers import ferret

runner = CliRunner()

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())
needs_ferret = pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")

EXPECTED_MAPS = {
    "bathymetry.png", "fig5_20_sea_ice_thickness.png", "fig5_21_chlorophyll_ocean.png",
    "fig5_22_chlorophyll_ice.png", "fig5_23_cloud_fraction.png", "fig5_24_par.png",
    "fig5_25_npp_ocean.png", "fig5_26_npp_ice.png", "fig5_27_npp.png",
    "fig5_28_seabed_energy.png", "fig5_30_habitable_share.png", "fig5_31_years_habitable.png",
    "fig5_32_currents.png", "fig5_33_tides.png", "fig5_35_habitable_scenarios.png",
}


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    if not HAVE_FERRET:
        pytest.skip("ferret-datasets not installed")
    out = tmp_path_factory.mktemp("env") / "ENV.nc"
    result = runner.invoke(app, ["build", "--source", "demo", "--resolution", "100000",
                                 "--years", "2003-2006", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "habitable share" in result.output
    return out


@pytest.fixture
def offline(monkeypatch):
    """Fail on any cartopy download (Natural Earth) or socket connection."""
    import socket

    import cartopy.io

    def refuse(*args, **kwargs):
        raise AssertionError("network access attempted while plotting")

    monkeypatch.setattr(cartopy.io.Downloader, "acquire_resource", refuse)
    monkeypatch.setattr(socket.socket, "connect", refuse)


@needs_ferret
def test_build_demo_writes_the_contract(demo_file):
    with xr.open_dataset(demo_file) as ds:
        for name in ENV_REQUIRED_VARIABLES:
            assert name in ds and ds[name].dims == ("y", "x"), name
        assert ds.sizes["year"] == 4
        assert ds.attrs["source"] == "demo"
        assert ds["ocean"].dtype == bool
        assert np.isfinite(ds["npp"].values[ds["ocean"].values]).all()
    # no temporary files left next to the output
    assert [p.name for p in demo_file.parent.iterdir()] == ["ENV.nc"]


@needs_ferret
def test_env_info_on_the_demo(demo_file):
    result = runner.invoke(app, ["info", str(demo_file), "--json"])
    assert result.exit_code == 0, result.output
    info = json.loads(result.output)
    assert 0.0 < info["habitable_share"] < 0.3
    assert 0.0 < info["habitable_share_south_of_60"] < 0.3
    assert 0.05 < info["mean_npp"] < 0.4
    assert info["current_speed_p95"] < 0.5


@needs_ferret
def test_env_plot_writes_the_maps_offline(demo_file, tmp_path, offline):
    out = tmp_path / "maps"
    result = runner.invoke(app, ["plot", str(demo_file), "--out", str(out), "--dpi", "40"])
    assert result.exit_code == 0, result.output
    names = {p.name for p in out.iterdir()}
    assert names == EXPECTED_MAPS
    for p in out.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 1000


def test_env_plot_of_a_synthetic_world(tmp_path, offline):
    env = tmp_path / "ENV.nc"
    assert runner.invoke(app, ["synthetic", "--out", str(env), "--current", "0.05,0",
                               "--tidal-speed", "0.1"]).exit_code == 0
    result = runner.invoke(app, ["plot", str(env), "--dpi", "40"])
    assert result.exit_code == 0, result.output
    names = {p.name for p in (tmp_path / "ENV_maps").iterdir()}
    assert {"bathymetry.png", "fig5_27_npp.png", "fig5_28_seabed_energy.png",
            "fig5_32_currents.png", "fig5_33_tides.png",
            "fig5_35_habitable_scenarios.png"} <= names


def test_build_demo_without_ferret_files_says_how_to_install(tmp_path):
    out = tmp_path / "ENV.nc"
    result = runner.invoke(app, ["build", "--source", "demo", "--data-dir", str(tmp_path),
                                 "--resolution", "500000", "--out", str(out)])
    assert result.exit_code == 2
    text = " ".join(result.output.split())
    assert "apt-get install -y --no-install-recommends ferret-datasets" in text
    assert "etopo5.cdf" in text
    assert not out.exists()


def test_build_demo_with_the_default_folder_patched(tmp_path, monkeypatch):
    monkeypatch.setattr(ferret, "FERRET_DATA", tmp_path / "nowhere")
    result = runner.invoke(app, ["build", "--resolution", "500000",
                                 "--out", str(tmp_path / "ENV.nc")])
    assert result.exit_code == 2
    assert "ferret-datasets" in result.output


def test_build_real_names_the_missing_files(tmp_path):
    out = tmp_path / "ENV.nc"
    result = runner.invoke(app, ["build", "--source", "real", "--data-dir", str(tmp_path),
                                 "--years", "2003-2003", "--out", str(out)])
    assert result.exit_code == 2
    text = " ".join(result.output.split())
    for piece in ("IBCSO_v2_ice-surface.tif",
                  "AQUA_MODIS.20030101_20030131.L3m.MO.CHL.chlor_a.9km.nc", "heff.H2003",
                  "oscar_vel2003.nc", "CATS2008", "featherstar data fetch"):
        assert piece in text, piece
    assert not out.exists()


@pytest.mark.parametrize("args, message", [
    (["--source", "bogus"], "unknown source"),
    (["--years", "2018-2003"], "not in order"),
    (["--resolution", "-5"], "resolution"),
])
def test_build_rejects_bad_options(tmp_path, args, message):
    result = runner.invoke(app, ["build", *args, "--out", str(tmp_path / "ENV.nc")])
    assert result.exit_code == 2
    assert message in " ".join(result.output.split())


def test_plot_rejects_missing_and_incomplete_files(tmp_path):
    result = runner.invoke(app, ["plot", str(tmp_path / "none.nc")])
    assert result.exit_code == 2 and "file not found" in result.output
    bad = tmp_path / "bad.nc"
    xr.Dataset({"depth": (("y", "x"), np.ones((2, 2)))},
               coords={"x": [0.0, 1.0], "y": [1.0, 0.0]}).to_netcdf(bad)
    result = runner.invoke(app, ["plot", str(bad)])
    assert result.exit_code == 2 and "missing variable" in result.output
