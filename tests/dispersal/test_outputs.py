"""RUN.nc, GeoTIFF, summary (shares, quantiles, ring, sectors) and the maps."""

import json
import warnings

import numpy as np
import pytest
import rioxarray  # noqa: F401
import xarray as xr

from featherstar.dispersal import (
    Scenario,
    drift_reachable,
    simulate,
    summarise,
    write_geotiff,
    write_run,
)
from featherstar.dispersal.outputs import NAMED_SECTORS
from featherstar.report.dispersal_maps import plot_arrival_map, plot_habitat_map

from .conftest import world


@pytest.fixture(scope="module")
def run_env():
    env = world(current=(0.02, 0.01))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = simulate(env, Scenario(origins=[(-90.0, 0.0)], years=40))
    return run, env


def test_summary_is_a_typed_dict_with_its_declared_keys(run_env):
    from typing import get_type_hints

    from featherstar.dispersal import RunSummary

    s = summarise(run_env[0])
    assert list(s) == list(get_type_hints(RunSummary))
    assert list(s["scaled"]) == ["factor", "years_to_50", "years_to_90", "years_to_all",
                                 "ring_closed_years", "sectors"]
    assert s["scaled"]["years_to_all"] == pytest.approx(16.0 * s["years_to_all"])
    assert json.loads(json.dumps(s)) == s


def test_summary_definitions(run_env):
    run, _ = run_env
    s = summarise(run)
    t = run.arrival_time.values
    times = np.sort(t[np.isfinite(t)])
    assert s["colonised_share"] == pytest.approx(times.size / t.size)
    assert s["years_to_all"] == pytest.approx(times[-1])
    assert s["years_to_50"] == pytest.approx(times[int(np.ceil(0.5 * times.size)) - 1])
    assert s["years_to_50"] <= s["years_to_90"] <= s["years_to_all"]
    assert s["scaled"]["years_to_90"] == pytest.approx(16 * s["years_to_90"])
    shares = s["share_over_time"]["colonised_share"]
    assert shares[0] == pytest.approx(1 / t.size) and np.all(np.diff(shares) >= 0)
    assert shares[-1] == pytest.approx(s["colonised_share"])
    # ring: every 10° sector holds cells around the pole; closed when each has one colonised
    lon = run.lon.values
    sector = np.floor((lon + 180.0) / 10.0).astype(int) % 36
    first = [np.nanmin(np.where(sector == k, t, np.nan)) for k in range(36)]
    assert s["ring_closed_years"] == pytest.approx(max(first))
    assert set(s["sectors"]) == set(NAMED_SECTORS)
    ross = ((lon - 160.0) % 360.0) < 70.0
    assert s["sectors"]["Ross Sea"] == pytest.approx(np.nanmin(np.where(ross, t, np.nan)))
    json.dumps(s)  # JSON-serialisable


def test_summary_of_a_run_that_never_closes_the_ring():
    env = world()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        run = simulate(env, Scenario(origins=[(-88.0, 45.0)], years=1, swim=False))
    s = summarise(run)
    assert s["ring_closed_years"] is None and s["years_to_all"] == 0.0
    assert s["sectors"]["Ross Sea"] is None


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")
def test_write_run_roundtrip_and_geotiff(run_env, tmp_path):
    run, _ = run_env
    path = write_run(run, tmp_path / "RUN.nc", summary=summarise(run))
    assert not list(tmp_path.glob(".RUN.nc*"))      # atomic: no temporary left
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back.arrival_time.values, run.arrival_time.values)
        np.testing.assert_array_equal(back.mechanism.values, run.mechanism.values)
        assert back.arrival_time.attrs["units"] == "year"
        assert "provenance" in back.arrival_time.attrs and "summary" in back.attrs
        assert json.loads(back.attrs["scenario"])["origins"] == [[-90.0, 0.0]]
    tifs = write_geotiff(run, tmp_path / "RUN.nc")
    assert [p.name for p in tifs] == ["RUN_arrival_time.tif", "RUN_mechanism.tif"]
    with rioxarray.open_rasterio(tifs[0]) as tif:
        assert tif.rio.crs.to_epsg() == 3031
        np.testing.assert_allclose(tif.values[0], run.arrival_time.values.astype("float32"),
                                   equal_nan=True)
        np.testing.assert_allclose(tif.x.values, run.x.values)


def test_maps_are_drawn_offline(run_env, tmp_path, monkeypatch):
    """No socket may open while drawing (cartopy's Natural Earth downloads are not used)."""
    import socket

    import matplotlib.image as mpimg

    def refuse(*args, **kwargs):
        raise AssertionError("a map tried to reach the network")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)
    run, env = run_env
    png = plot_arrival_map(run, env, tmp_path / "arrival.png")
    rgb = mpimg.imread(png)[..., :3]
    # the colonised cells are drawn yellow to red: strongly red, little blue
    assert ((rgb[..., 0] > 0.8) & (rgb[..., 2] < 0.3)).sum() > 500
    reach = drift_reachable(env, Scenario())
    png = plot_habitat_map(reach, env, tmp_path / "habitat.png")
    rgb = mpimg.imread(png)[..., :3]
    gold = (rgb[..., 0] > 0.9) & (rgb[..., 1] > 0.75) & (rgb[..., 2] < 0.2)   # #ffd700
    assert gold.sum() > 500
