"""Parametric Antarctic Slope / Coastal Current (issue 12 item 4) on an idealised margin."""

import numpy as np
import pyproj
import pytest

from featherstar.environment.slope_current import (
    AntarcticSlopeCurrent,
    antarctic_margin,
    raised_cosine_step,
)
from featherstar.errors import InputError

RES = 10e3
COAST, BREAK = 600e3, 800e3  # continent radius, radius of the 1000 m isobath


def _world(island=False):
    """A round continent at the pole, a 500 m shelf to 800 km, then 1000 m deepening to 4000 m."""
    x = (np.arange(300) - 149.5) * RES
    y = x[::-1].copy()
    xx, yy = np.meshgrid(x, y)
    r = np.hypot(xx, yy)
    depth = np.where(r < COAST, np.nan, np.where(r < BREAK, 500.0,
                                                 np.minimum(1000.0 + (r - BREAK) * 0.05, 4e3)))
    if island:  # a sub-Antarctic bank with its own 1000 m isobath and an island
        rb = np.hypot(xx - 1.2e6, yy)
        depth = np.where(rb < 100e3, 600.0, depth)
        depth = np.where(rb < 30e3, np.nan, depth)
    to_ll = pyproj.Transformer.from_crs("EPSG:3031", "EPSG:4326", always_xy=True)
    lon, lat = to_ll.transform(xx, yy)
    return depth, x, y, xx, yy, r, lon, lat


def test_raised_cosine_step():
    np.testing.assert_allclose(raised_cosine_step([0.0, 0.5, 1.0, 2.0], 0.0, 1.0),
                               [0.0, 0.5, 1.0, 1.0])
    np.testing.assert_allclose(raised_cosine_step([-2.0, 0.0, 1.0], 1.0, 0.0), [1.0, 1.0, 0.0])


def test_margin_is_only_the_antarctic_one():
    depth, x, y, *_ = _world(island=True)
    continent, shelf = antarctic_margin(depth, x, y)
    r = np.hypot(*np.meshgrid(x, y))
    assert continent[r < COAST - RES].all() and not continent[r > COAST + RES].any()
    assert shelf[r < BREAK - RES].all() and not shelf[r > BREAK + RES].any()


def test_slope_current_flows_counter_clockwise_and_peaks_on_the_isobath():
    depth, x, y, xx, yy, r, lon, lat = _world(island=True)
    asc = AntarcticSlopeCurrent(wap_lon=(0.0, 0.0), wap_lon_ramp=0.0)  # no WAP window here
    ux, uy = asc.grid_velocity(depth, x, y, lon, lat)
    speed = np.hypot(ux, uy)
    ocean = np.isfinite(depth)
    # counter-clockwise round the pole (westward) wherever there is a jet
    jet = ocean & (speed > 0.1 * asc.slope_speed)
    ccw = (xx * uy - yy * ux)[jet] / (r[jet] * speed[jet])
    assert jet.sum() > 1000 and np.all(ccw > 0.95)
    # at the eastward-pointing meridian (lon 90 E: +x) westward is +y... check one cell too
    # (local east at lon 90 E is -y on EPSG:3031, so westward is +y)
    j, i = np.unravel_index(np.argmin(np.abs(yy) + np.abs(xx - (BREAK + 0.5 * RES))), xx.shape)
    assert uy[j, i] > 0.9 * asc.slope_speed and abs(ux[j, i]) < 0.05 * asc.slope_speed
    # the speed peaks at the isobath at the core speed and falls as a Gaussian of sigma 30 km
    ring = ocean & (np.abs(r - BREAK) < RES)
    assert np.all(speed[ring] > 0.95 * asc.slope_speed)
    assert speed.max() <= asc.slope_speed + 1e-12
    s = r - BREAK
    band = ocean & (s > RES) & (s < 90e3)  # offshore side: no coastal jet there

    def gauss(dist):
        return asc.slope_speed * np.exp(-0.5 * (dist / asc.slope_width) ** 2)

    # within the half-cell uncertainty of where a grid puts the isobath
    assert np.all(speed[band] <= gauss(s[band] - 0.75 * RES))
    assert np.all(speed[band] >= gauss(s[band] + 0.75 * RES))
    # the coastal jet: core speed next to the coast, nothing mid-shelf
    coast = ocean & (r < COAST + RES)
    assert np.all(speed[coast] > 0.9 * asc.coastal_speed)
    mid = ocean & (np.abs(r - 0.5 * (COAST + BREAK)) < RES)
    assert np.all(speed[mid] < 0.05 * asc.coastal_speed)
    # the sub-Antarctic bank gets nothing
    bank = ocean & (np.hypot(xx - 1.2e6, yy) < 150e3)
    assert np.all(speed[bank] < 1e-6)


def test_zero_core_speeds_give_no_current():
    depth, x, y, xx, yy, r, lon, lat = _world()
    asc = AntarcticSlopeCurrent(slope_speed=0.0, coastal_speed=0.0)
    ux, uy = asc.grid_velocity(depth, x, y, lon, lat)
    assert np.all(ux == 0.0) and np.all(uy == 0.0)
    with pytest.raises(InputError):
        AntarcticSlopeCurrent(slope_speed=-0.1)
    with pytest.raises(InputError):
        AntarcticSlopeCurrent(coastal_width=0.0)


def test_no_slope_jet_at_the_west_antarctic_peninsula_shelf_break():
    asc = AntarcticSlopeCurrent()
    assert asc.wap_weight(-68.0, -65.0) == pytest.approx(0.0)
    assert asc.wap_weight(292.0, -65.0) == pytest.approx(0.0)  # 0-360 longitudes
    assert asc.wap_weight(-30.0, -65.0) == pytest.approx(1.0)  # Weddell
    assert asc.wap_weight(-54.0, -65.0) == pytest.approx(1.0)  # western Weddell shelf break
    assert asc.wap_weight(-68.0, -72.0) == pytest.approx(1.0)  # south of the window
    depth, x, y, xx, yy, r, lon, lat = _world()
    # put the idealised margin at WAP latitudes: pretend every cell lies at 65 S
    j = asc.jets(depth, x, y, lon, np.full_like(lat, -65.0))
    wap = (lon > -76) & (lon < -61) & np.isfinite(depth)
    assert np.all(j["slope_speed"][wap] < 1e-12)
    elsewhere = (lon > 0) & (np.abs(r - BREAK) < RES) & np.isfinite(depth)
    assert np.all(j["slope_speed"][elsewhere] > 0.9 * asc.slope_speed)
    # the coastal current stays (Bellingshausen -> Amundsen; Schubert et al. 2021)
    coast = wap & (r < COAST + RES)
    assert np.all(j["coastal_speed"][coast] > 0.9 * asc.coastal_speed)
