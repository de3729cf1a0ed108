"""`featherstar env build --bottom-currents glorys` and the catalogue entry (issue 19 item 3)."""

import json

import numpy as np
import pytest
import xarray as xr
from glorys_files import axis, columns, write_glorys
from typer.testing import CliRunner

from featherstar.cli.data import app as data_app
from featherstar.cli.env import app
from featherstar.environment.readers import ferret

runner = CliRunner()
HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())


def test_data_list_shows_glorys_with_the_download_command():
    result = runner.invoke(data_app, ["list", "--json"])
    assert result.exit_code == 0, result.output
    entry = next(e for e in json.loads(result.output) if e["name"] == "glorys12_monthly")
    assert entry["access"] == "registration"
    assert "doi:10.48670/moi-00021" in entry["citation"]
    assert "E.U. Copernicus Marine Service Information" in entry["citation"]
    for piece in ("copernicusmarine subset", "cmems_mod_glo_phy_my_0.083deg_P1M-m",
                  "--variable uo --variable vo", "--maximum-latitude -50", "login"):
        assert piece in entry["notes"], piece
    table = runner.invoke(data_app, ["list"], terminal_width=400)
    assert "glorys12_monthly" in table.output


def test_build_without_glorys_files_says_how_to_get_them(tmp_path):
    out = tmp_path / "ENV.nc"
    result = runner.invoke(app, ["build", "--resolution", "500000", "--bottom-currents",
                                 "glorys", "--data-dir", str(tmp_path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    text = " ".join(result.output.split())
    assert "glorys12_monthly" in text and "copernicusmarine subset" in text
    assert not out.exists()


@pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")
def test_build_with_glorys_bottom_currents(tmp_path):
    from featherstar.environment.config import BuildConfig
    from featherstar.environment.grid import polar_stereographic_grid

    folder = tmp_path / "glorys12_monthly"
    folder.mkdir()
    # a thin ring at the real 1/12 deg spacing round the centres of the 500 km cells at 60 S
    grid = polar_stereographic_grid(500000.0, BuildConfig().half_width)
    centre = float(grid["lat"].values.flat[np.argmin(np.abs(grid["lat"].values + 60.0))])
    first = -80.0 + np.floor((centre + 80.0) * 12.0) / 12.0 - 1.0 / 12.0
    lat, lon = axis(first, 4), axis(-180.0, 4320)
    levels = 3 + np.arange(lon.size)[None, :] % 47 + 0 * np.arange(lat.size)[:, None]
    u = columns(levels, 0.5, 0.1)
    for m in range(1, 13):   # one file a month, as a split download would give
        write_glorys(folder / f"glorys_2010-{m:02d}.nc", u, np.where(np.isfinite(u), 0, np.nan),
                     lat=lat, lon=lon, months=[f"2010-{m:02d}-01"])
    out = tmp_path / "ENV.nc"
    result = runner.invoke(app, ["build", "--resolution", "500000", "--years", "2010-2010",
                                 "--bottom-currents", "glorys", "--data-dir", str(tmp_path),
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "bottom layer: observed: CMEMS GLORYS12V1" in " ".join(result.output.split())
    with xr.open_dataset(out) as ds:
        ocean = ds["ocean"].values.astype(bool)
        lam = np.deg2rad(ds["lon"].values)
        bx = ds["bottom_current_x"].values
        assert np.isfinite(bx[ocean]).all()
        # the deepest level (0.1 east), not the water above it (0.5), rotated to grid axes;
        # away from the coast, where the no-normal-flow condition leaves it untouched
        from featherstar.environment.currents import coast_distance_of

        far = ocean & (coast_distance_of(ocean, 500e3) >= 2 * 500e3)
        assert far.sum() >= 4
        np.testing.assert_allclose(bx[far], 0.1 * np.cos(lam[far]), atol=2e-3)
        assert np.nanmax(np.hypot(bx, ds["bottom_current_y"].values)) <= 0.1 + 1e-6
