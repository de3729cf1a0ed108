"""The scenario panel shows the spread inside each map and the habitat (issue 16 item 5)."""

import json

import numpy as np
import pytest
import xarray as xr
from PIL import Image

from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError
from featherstar.report.dispersal_maps import (
    panel_colour_values,
    panel_time_limits,
    plot_scenario_panel,
    time_to_share,
)

HABITAT_GREY = (0xCF, 0xCF, 0xCF)


def ring_like(n_fast=95, n_tail=5):
    """Arrival times of a ring: most cells within 10 years, a few stragglers at 300."""
    return np.concatenate([np.linspace(0.5, 10.0, n_fast), np.full(n_tail, 300.0)])


def test_time_to_share_is_the_ceiling_rank():
    t = np.array([np.nan, 4.0, 1.0, 3.0, 2.0, np.nan, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0])
    assert time_to_share(t, 0.9) == 9.0        # ⌈0.9·10⌉ = 9th of the 10 arrivals
    assert time_to_share(t, 1.0) == 10.0
    assert np.isnan(time_to_share(np.full(3, np.nan), 0.9))


def test_t90_colours_spread_a_ring_that_the_last_arrival_flattens():
    t = ring_like()
    relative_to_last = t / t.max()
    values = panel_colour_values(t, "t90")
    fast = slice(0, 95)
    # relative to the last arrival 95 % of the cells sit in the bottom 4 % of the colours
    assert relative_to_last[fast].max() < 0.04
    # over the time to 90 % they span the colour bar, and only the stragglers exceed it
    assert values[fast].min() < 0.1 and values[fast].max() == pytest.approx(10.0 / 9.5, 0.1)
    assert (values > 1.0).sum() == 10 - 0    # ⌈0.9·100⌉ = 90: the last 10 cells are above 1
    np.testing.assert_allclose(values, t / time_to_share(t, 0.9))


def test_log_limits_follow_the_data_of_every_panel():
    a = np.array([[0.0, 2.0], [np.nan, 50.0]])
    b = np.array([[0.0, 0.5], [7.0, np.nan]])
    assert panel_time_limits([a, b]) == (0.5, 50.0)
    assert panel_time_limits([10 * a, 10 * b]) == (5.0, 500.0)   # not fixed: scale with data
    assert panel_time_limits([np.zeros(3)]) == (0.1, 1.0)        # only origins
    low, _ = panel_time_limits([a, b])
    shown = panel_colour_values(a, "log", (low, 50.0))
    assert shown[0, 0] == low and shown[1, 1] == 50.0 and np.isnan(shown[1, 0])


def test_unknown_colour_scale():
    with pytest.raises(InputError, match="unknown colour scale"):
        panel_colour_values(np.ones(3), "rainbow")


def _band_runs(env):
    """Two runs on a habitable band round the pole, spreading round it at different speeds."""
    lat = np.asarray(env["lat"].values)
    lon = np.asarray(env["lon"].values)
    band = (lat > -88.0) & (lat < -86.0)
    runs = []
    for name, years in (("fast", 20.0), ("slow", 400.0)):
        angle = np.mod(lon + 180.0, 360.0) / 360.0
        arrival = np.where(band & (angle < 0.8), years * angle, np.nan)
        runs.append(xr.Dataset(
            {"arrival_time": (("y", "x"), arrival), "habitable": (("y", "x"), band)},
            coords={"x": env["x"], "y": env["y"]},
            attrs={"scenario": json.dumps({"name": name, "time_scale": 16.0}),
                   "origins": json.dumps([{"label": "O", "cell_lat": -87.0,
                                           "cell_lon": -179.0}])}))
    return runs


@pytest.mark.parametrize("colour", ["t90", "log"])
def test_panel_draws_a_graded_spread_over_the_grey_habitat(tmp_path, colour):
    env = synthetic_environment(resolution=25_000.0, half_width=500_000.0)
    path = plot_scenario_panel(_band_runs(env), env, tmp_path / "panel.png", colour=colour)
    pixels = np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3)
    colours, counts = np.unique(pixels, axis=0, return_counts=True)
    # the habitable cells the runs never reached (20 % of the band) are light grey
    assert any(tuple(c) == HABITAT_GREY and k > 50 for c, k in zip(colours, counts,
                                                                   strict=True))
    # the colonised cells are graded: many distinct saturated colours, not one flat colour
    saturated = colours[(colours.max(axis=1).astype(int) - colours.min(axis=1)) > 80]
    assert len(saturated) > 40
