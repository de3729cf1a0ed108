"""The idealised world (`env synthetic`), `env info` and the ENV.nc contract (issue 3 item 8)."""

import json

import numpy as np
import pyproj
import pytest
import typer
import xarray as xr
from typer.testing import CliRunner

from featherstar.cli.env import app
from featherstar.environment.contract import ENV_REQUIRED_VARIABLES, environment_info
from featherstar.environment.food import habitability_threshold
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError

runner = CliRunner()


def _check_contract(ds: xr.Dataset):
    for name in ENV_REQUIRED_VARIABLES:
        assert name in ds, name
        assert ds[name].dims == ("y", "x"), name
        assert "provenance" in ds[name].attrs, name
        assert ds[name].attrs.get("grid_mapping") == "spatial_ref", name
    for name in ("x", "y", "lon", "lat"):
        assert name in ds.coords
    assert ds["x"].attrs["units"] == "m" and ds["y"].attrs["units"] == "m"
    assert ds["depth"].attrs["units"] == "m" and ds["depth"].attrs["positive"] == "down"
    assert ds["ocean"].dtype == bool
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean", "seabed_energy_min"):
        assert ds[name].attrs["units"] == "cal m-2 d-1"
    assert ds["npp"].attrs["units"] == "g m-2 d-1"
    for name in ("current_x", "current_y", "tidal_speed"):
        assert ds[name].attrs["units"] == "m s-1"
    assert ds["tidal_axis"].attrs["units"] == "rad"
    crs = pyproj.CRS.from_wkt(ds["spatial_ref"].attrs["crs_wkt"])
    assert crs.to_epsg() == 3031


def test_contract_and_defaults_are_habitable():
    ds = synthetic_environment()
    _check_contract(ds)
    assert all("synthetic" in ds[v].attrs["provenance"] for v in ENV_REQUIRED_VARIABLES)
    assert ds.attrs["source"] == "synthetic"
    assert np.all(ds["ocean"].values)
    assert np.all(ds["seabed_energy"].values >= habitability_threshold())
    assert float(ds["seabed_energy"][0, 0]) == pytest.approx(0.19 / 12.112 * 11400)


def test_centred_on_the_pole_with_half_width_to_the_edges():
    ds = synthetic_environment(resolution=10_000.0, half_width=100_000.0)
    assert ds.sizes == {"y": 20, "x": 20}
    x = ds["x"].values
    assert x[0] - 5_000.0 == pytest.approx(-100_000.0)
    assert x[-1] + 5_000.0 == pytest.approx(100_000.0)
    assert x.mean() == pytest.approx(0.0, abs=1e-6) and ds["y"].values.mean() == pytest.approx(
        0.0, abs=1e-6)
    assert float(ds["lat"].min()) > -90.0 and float(ds["lat"].max()) < -88.0


def test_uniform_fields():
    ds = synthetic_environment(resolution=50_000.0, half_width=200_000.0, depth=1200.0, npp=0.05,
                               current=(0.03, -0.04), tidal_speed=0.2, tidal_axis=0.5)
    np.testing.assert_array_equal(ds["depth"].values, 1200.0)
    np.testing.assert_array_equal(ds["current_x"].values, 0.03)
    np.testing.assert_array_equal(ds["current_y"].values, -0.04)
    np.testing.assert_array_equal(ds["tidal_speed"].values, 0.2)
    np.testing.assert_array_equal(ds["tidal_axis"].values, 0.5)
    info = environment_info(ds)
    assert info["current_speed_p50"] == pytest.approx(0.05)
    assert info["current_speed_p95"] == pytest.approx(0.05)
    assert info["mean_npp"] == pytest.approx(0.05)
    # 0.05 g_C at 1200 m gives 19.8 cal m-2 d-1: not habitable
    assert info["habitable_share"] == 0.0 and info["habitable_share_south_of_60"] == 0.0


def test_info_keys():
    info = environment_info(synthetic_environment())
    for key in ("habitable_share", "habitable_share_south_of_60", "mean_npp",
                "current_speed_p50", "current_speed_p95", "tidal_speed_p50", "n_ocean_cells",
                "habitability_threshold", "synthetic"):
        assert key in info
    assert info["habitable_share"] == 1.0
    assert info["synthetic"] is True
    assert info["habitability_threshold"] == pytest.approx(55.25, abs=0.01)
    with pytest.raises(InputError, match="tidal_axis"):
        environment_info(synthetic_environment().drop_vars("tidal_axis"))


@pytest.mark.parametrize("kwargs,name", [
    ({"depth": -10.0}, "depth"), ({"depth": 0.0}, "depth"), ({"npp": -1.0}, "npp"),
    ({"tidal_speed": -0.1}, "tidal_speed"), ({"current": (1.0,)}, "current"),
    ({"current": ("a", 0)}, "current"), ({"resolution": 0.0}, "resolution"),
])
def test_bad_input(kwargs, name):
    with pytest.raises(InputError, match=name):
        synthetic_environment(**kwargs)


def test_netcdf_round_trip(tmp_path):
    ds = synthetic_environment(current=(0.1, 0.0))
    path = tmp_path / "ENV.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        _check_contract(back)
        assert back["ocean"].dtype == bool
        assert environment_info(back) == environment_info(ds)


def _cli():
    root = typer.Typer()
    root.add_typer(app, name="env")
    return root


def test_cli_synthetic_and_info(tmp_path):
    out = tmp_path / "sub" / "ENV.nc"
    res = runner.invoke(_cli(), ["env", "synthetic", "--resolution", "50000", "--half-width",
                                 "250000", "--depth", "300", "--npp", "0.3", "--current",
                                 "-0.1,0.05", "--tidal-speed", "0.2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert out.is_file()
    assert [p.name for p in out.parent.iterdir()] == ["ENV.nc"]
    res = runner.invoke(_cli(), ["env", "info", str(out), "--json"])
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["shape"] == [10, 10]
    assert info["current_speed_p50"] == pytest.approx(np.hypot(0.1, 0.05))
    assert info["tidal_speed_p95"] == pytest.approx(0.2)
    assert info["habitable_share"] == 1.0
    res = runner.invoke(_cli(), ["env", "info", str(out)])
    assert res.exit_code == 0 and "habitable_share" in res.output


def test_cli_errors(tmp_path):
    out = tmp_path / "ENV.nc"
    res = runner.invoke(_cli(), ["env", "synthetic", "--current", "1,2,3", "--out", str(out)])
    assert res.exit_code == 2 and "--current" in res.output
    res = runner.invoke(_cli(), ["env", "synthetic", "--depth", "-5", "--out", str(out)])
    assert res.exit_code == 2 and "depth" in res.output
    assert list(tmp_path.iterdir()) == []
    res = runner.invoke(_cli(), ["env", "info", str(tmp_path / "missing.nc")])
    assert res.exit_code == 2 and "missing.nc" in res.output
    bad = tmp_path / "bad.nc"
    bad.write_text("not a netcdf file")
    res = runner.invoke(_cli(), ["env", "info", str(bad)])
    assert res.exit_code == 2 and "bad.nc" in res.output
