"""Per-field sources of the environment build (issue 10 item 1) and the ENV.nc contract's
writer (item 2)."""

import shutil

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli.env import app
from featherstar.environment import EnvironmentSources, build_environment, load_sources
from featherstar.environment.config import BuildConfig
from featherstar.environment.contract import (
    ENV_REQUIRED_VARIABLES,
    environment_encoding,
    write_environment,
)
from featherstar.environment.readers import ferret
from featherstar.environment.sources import FIELDS
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())
needs_ferret = pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")
runner = CliRunner()


def _ibcso_and_modis(root):
    """Only IBCSO and the NEO MODIS chlorophyll, in the real formats (the user of the issue)."""
    from test_demo import _real_files

    _real_files(root)
    for name in ("neo_cloud_fraction", "giomas", "oscar_v1", "nsidc_icemotion", "cats2008"):
        shutil.rmtree(root / name)


# --------------------------------------------------------------------------------------------
# EnvironmentSources and the TOML file
# --------------------------------------------------------------------------------------------
def test_sources_presets_and_kind():
    assert EnvironmentSources().kind == "demo"
    real = EnvironmentSources.preset("real")
    assert real.kind == "real" and real.real_fields == FIELDS and not real.default_fields
    mixed = EnvironmentSources.preset("demo", bathymetry="IBCSO", chlorophyll="modis")
    assert mixed.kind == "mixed" and mixed.bathymetry == "ibcso"
    assert mixed.real_fields == ("bathymetry", "chlorophyll")
    assert mixed.describe().startswith("bathymetry=ibcso chlorophyll=modis clouds=default")
    with pytest.raises(InputError, match="unknown source 'hycom' for currents"):
        EnvironmentSources(currents="hycom")
    with pytest.raises(InputError, match="use --source demo, real or mixed"):
        EnvironmentSources.preset("satellite")


def test_sources_toml(tmp_path):
    path = tmp_path / "sources.toml"
    path.write_text('data_dir = "/data"\n[sources]\nbathymetry = "ibcso"\nchlorophyll = "real"\n')
    s = load_sources(path)
    assert (s.bathymetry, s.chlorophyll, s.clouds) == ("ibcso", "real", "default")
    assert str(s.data_dir) == "/data"
    # keys the file leaves out keep the base
    assert load_sources(path, base=EnvironmentSources.preset("real")).tides == "real"


@pytest.mark.parametrize("text, pieces", [
    ('[sources]\nbathymetri = "ibcso"\n', ("sources.bathymetri", "did you mean 'bathymetry'")),
    ('[sources]\nice = "cryosat"\n', ("ice", "unknown source 'cryosat'", "giomas")),
    ('[sources]\ntides = 3\n', ("sources.tides", "must be a string")),
    ('data = "/x"\n', ("unknown key 'data'", "data_dir")),
])
def test_sources_toml_errors_name_file_key_and_fix(tmp_path, text, pieces):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_sources(path)
    message = str(err.value)
    assert "bad.toml" in message
    for piece in pieces:
        assert piece in message, (piece, message)


# --------------------------------------------------------------------------------------------
# Mixed builds
# --------------------------------------------------------------------------------------------
def test_mixed_build_asks_only_for_the_files_of_its_real_fields(tmp_path):
    sources = EnvironmentSources(currents="oscar", data_dir=tmp_path)
    with pytest.raises(InputError) as err:
        build_environment(BuildConfig(sources=sources, resolution=500_000.0, years=(2003, 2003)))
    text = str(err.value)
    assert "oscar_vel2003.nc" in text and "icemotion_daily_sh_25km_2003" in text
    for other in ("IBCSO", "MY1DMM", "MODAL2", "heff", "CATS2008"):
        assert other not in text, other


def test_real_files_missing_for_a_field_do_not_matter_when_it_is_default(tmp_path):
    # nothing at all in the data directory and every field default: only ferret is needed
    sources = EnvironmentSources(data_dir=tmp_path, ferret_dir=tmp_path / "nowhere")
    with pytest.raises(InputError, match="ferret-datasets") as err:
        build_environment(BuildConfig(sources=sources, resolution=500_000.0))
    assert "IBCSO" not in str(err.value)


@needs_ferret
def test_mixed_build_from_ibcso_and_modis_only(tmp_path):
    _ibcso_and_modis(tmp_path)
    sources = EnvironmentSources(bathymetry="ibcso", chlorophyll="modis", data_dir=tmp_path)
    env = build_environment(BuildConfig(sources=sources, resolution=250_000.0, years=(2003, 2003)))
    for name in ENV_REQUIRED_VARIABLES:
        assert name in env and env[name].dims == ("y", "x"), name
        assert env[name].attrs.get("provenance"), name
    assert env.attrs["source"] == "mixed"
    assert env.attrs["field_sources"].startswith("bathymetry=ibcso chlorophyll=modis "
                                                 "clouds=default")
    assert "chlorophyll" not in env.attrs["default_inputs"]
    # the fields keep their provenance: IBCSO depth, NEO chlorophyll in the NPP, the default
    # (synthetic) tides and the Levitus geostrophy in the currents
    assert "IBCSO" in env["depth"].attrs["provenance"]
    assert "MY1DMM" in env["npp"].attrs["provenance"] or "NEO" in env["npp"].attrs[
        "provenance"]
    assert "synthetic" in env["tidal_speed"].attrs["provenance"]
    assert "Levitus" in env["current_x"].attrs["provenance"]
    assert "geostrophic_valid" in env
    # IBCSO's idealised world: a 3000 m sea around a 400 m shelf and a continent
    ocean = env["ocean"].values
    assert ocean.any() and not ocean.all()
    assert np.nanmax(env["depth"].values) == pytest.approx(3000.0, rel=0.05)
    # the NEO chlorophyll is a uniform 0.3 mg m-3: the ocean NPP is finite wherever it is seen
    assert np.isfinite(env["npp"].values[ocean]).all()
    assert env.sizes["year"] == 1


@needs_ferret
def test_cli_builds_a_mixed_environment(tmp_path):
    _ibcso_and_modis(tmp_path)
    out = tmp_path / "ENV.nc"
    result = runner.invoke(app, ["build", "--bathymetry", "ibcso", "--chlorophyll", "modis",
                                 "--data-dir", str(tmp_path), "--years", "2003",
                                 "--resolution", "500000", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "mixed: bathymetry ibcso, chlorophyll modis" in " ".join(result.output.split())
    with xr.open_dataset(out) as env:
        assert env.attrs["source"] == "mixed"
        assert "IBCSO" in env["depth"].attrs["provenance"]
    # the same from a TOML file
    config = tmp_path / "sources.toml"
    config.write_text(f'data_dir = "{tmp_path}"\n[sources]\nbathymetry = "ibcso"\n'
                      'chlorophyll = "modis"\n')
    out2 = tmp_path / "ENV2.nc"
    result = runner.invoke(app, ["build", "--config", str(config), "--years", "2003",
                                 "--resolution", "500000", "--out", str(out2)])
    assert result.exit_code == 0, result.output
    with xr.open_dataset(out) as a, xr.open_dataset(out2) as b:
        np.testing.assert_array_equal(a["seabed_energy"].values, b["seabed_energy"].values)


def test_cli_refuses_an_unknown_field_source(tmp_path):
    result = runner.invoke(app, ["build", "--ice", "cryosat", "--out", str(tmp_path / "E.nc")])
    assert result.exit_code == 2
    assert "--ice" in result.output and "giomas" in result.output


# --------------------------------------------------------------------------------------------
# The contract's writer
# --------------------------------------------------------------------------------------------
def test_write_environment_encoding(tmp_path):
    ds = synthetic_environment(resolution=100_000.0, half_width=500_000.0)
    ds["extra_map"] = ds["depth"] * 2.0
    enc = environment_encoding(ds)
    assert "dtype" not in enc["depth"] and enc["extra_map"]["dtype"] == "float32"
    path = write_environment(ds, tmp_path / "ENV.nc")
    with xr.open_dataset(path) as back:
        assert back["depth"].dtype == np.float64
        assert back["extra_map"].dtype == np.float32
        np.testing.assert_array_equal(back["depth"].values, ds["depth"].values)
    with pytest.raises(InputError, match="missing variable.*npp"):
        write_environment(ds.drop_vars("npp"), tmp_path / "bad.nc")
    assert not (tmp_path / "bad.nc").exists()


@needs_ferret
def test_real_build_with_default_clouds_and_tides(tmp_path):
    from test_demo import _real_files

    _real_files(tmp_path)
    shutil.rmtree(tmp_path / "neo_cloud_fraction")
    shutil.rmtree(tmp_path / "cats2008")
    sources = EnvironmentSources.preset("real", clouds="default", tides="default",
                                        data_dir=tmp_path)
    env = build_environment(BuildConfig(sources=sources, resolution=250_000.0, years=(2003, 2003)))
    assert env.attrs["source"] == "mixed"
    assert "Esbensen" in env["cloud_fraction_mean"].attrs["provenance"]
    assert "synthetic" in env["tidal_speed"].attrs["provenance"]
    assert "GIOMAS" in env["ice_thickness_mean"].attrs["provenance"].upper()
    # real currents: no default geostrophy, and no ice-cover map without the default ice
    assert "geostrophic_valid" not in env and "ice_cover_mean" not in env
    ocean = env["ocean"].values
    assert np.isfinite(env["seabed_energy"].values[ocean]).all()


def test_cli_shelf_currents_apply_to_the_default_currents_only(tmp_path):
    result = runner.invoke(app, ["build", "--source", "real", "--currents", "pop",
                                 "--data-dir", str(tmp_path), "--out", str(tmp_path / "E.nc")])
    assert result.exit_code == 2 and "--shelf-currents" in result.output
