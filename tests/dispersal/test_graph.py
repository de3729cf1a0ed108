"""Travel model: ground speed, swimming hours, edge geometry and drift edges (SPEC §9)."""

import numpy as np
import pyproj
import pytest

from featherstar.dispersal.graph import (
    OFFSETS,
    drift_graph,
    edge_geometry,
    ground_speed,
    swim_ground_speed,
    swimming_hours,
    tidal_excursion,
)

from .conftest import CENTRE, world


def test_ground_speed_boat_crossing_a_river():
    us = 0.029
    assert ground_speed(0.0, 0.0, us) == pytest.approx(us)
    assert ground_speed(0.01, 0.0, us) == pytest.approx(0.039)
    assert ground_speed(0.0, 0.02, us) == pytest.approx(np.sqrt(us**2 - 0.02**2))
    assert np.isnan(ground_speed(-0.03, 0.0, us))      # g <= 0: swept back
    assert np.isnan(ground_speed(0.5, 0.03, us))       # |u_c| >= U_s: cannot hold the line
    assert np.isnan(ground_speed(0.0, 0.029, us))


def test_swimming_hours_clip():
    area = np.pi * 0.142**2
    h = swimming_hours([0.0, 55.25, 178.8, 1e6], feeding_area=area, cost_of_living=3.5,
                       swim_cost=12.3)
    assert h[0] == 0.0 and h[1] == pytest.approx(0.0, abs=1e-3) and h[3] == 24.0
    assert h[2] == pytest.approx((area * 178.8 - 3.5) / 12.3)


def test_tidal_excursion_eq_4_101():
    assert tidal_excursion(0.1) == pytest.approx(687.55, abs=0.01)


def test_geometry_counts_lengths_and_directions():
    env = world()
    geom = edge_geometry(env)
    ny, nx = geom.shape
    # interior 8, edge 5, corner 3 neighbours
    assert geom.n_edges == 8 * ny * nx - 6 * (nx + ny) + 4
    assert np.all(np.diff(geom.src) >= 0)
    lon, lat = env.lon.values.ravel(), env.lat.values.ravel()
    _, _, d = pyproj.Geod(ellps="WGS84").inv(lon[geom.src], lat[geom.src], lon[geom.dst],
                                             lat[geom.dst])
    np.testing.assert_allclose(geom.length, d, rtol=1e-12)   # flat seabed: Δz = 0
    # unit vectors: +1 column = +x, +1 row = -y
    r, c = CENTRE
    i = r * nx + c
    sel = geom.src == i
    pairs = {int(t): (ex, ey) for t, ex, ey in zip(geom.dst[sel], geom.ex[sel], geom.ey[sel],
                                                    strict=True)}
    assert pairs[i + 1] == pytest.approx((1.0, 0.0))
    assert pairs[i + nx] == pytest.approx((0.0, -1.0))
    assert pairs[i - nx + 1] == pytest.approx((np.sqrt(0.5), np.sqrt(0.5)))
    assert len(OFFSETS) == 8


def test_depth_difference_lengthens_edges():
    env = world()
    depth = env["depth"].values.copy()
    depth[:, 21:] = 2500.0
    env["depth"] = env["depth"].copy(data=depth)
    geom = edge_geometry(env)
    nx = geom.shape[1]
    k = np.flatnonzero((geom.src == 20 * nx + 20) & (geom.dst == 20 * nx + 21))[0]
    assert geom.length[k] == pytest.approx(np.hypot(geom.width[k], 2000.0))


def test_land_and_corner_rule():
    env = world()
    ocean = env["ocean"].values.copy()
    ocean[19, 20] = ocean[20, 21] = False       # the two cells beside the NE diagonal
    env["ocean"] = env["ocean"].copy(data=ocean)
    geom = edge_geometry(env)
    nx = geom.shape[1]
    i, ne = 20 * nx + 20, 19 * nx + 21
    assert not np.any((geom.src == i) & (geom.dst == ne))
    assert not np.any(geom.src == 19 * nx + 20) and not np.any(geom.dst == 19 * nx + 20)


def test_tides_favourable_is_the_better_of_both_phases():
    env = world(current=(-0.02, 0.0), tidal_speed=0.03)   # tidal axis along grid x
    geom = edge_geometry(env)
    g_off = swim_ground_speed(geom, 0.029, tides="off")
    g_fav = swim_ground_speed(geom, 0.029, tides="favourable")
    ua = lambda ux: ux * geom.ex                                        # noqa: E731
    uc = lambda ux: -ux * geom.ey                                       # noqa: E731
    expect = np.fmax(ground_speed(ua(0.01), uc(0.01), 0.029),
                     ground_speed(ua(-0.05), uc(-0.05), 0.029))
    np.testing.assert_allclose(g_fav, expect, rtol=1e-12)
    east = geom.ex == 1.0
    # against the current: off gives 0.009, favourable 0.039 (U_c + A along the tidal axis)
    assert np.nanmax(g_off[east]) == pytest.approx(0.009)
    assert np.nanmax(g_fav[east]) == pytest.approx(0.039)
    assert np.all(swim_ground_speed(geom, 0.029, currents=False, tides="off") == 0.029)


def test_drift_edges_uniform_current():
    env = world(current=(0.05, 0.0))
    geom = edge_geometry(env)
    g = drift_graph(geom, tides="off").tocoo()
    nx = geom.shape[1]
    # only +x neighbours: the diagonal misses by √2·w > w/2
    assert np.all(g.col - g.row == 1)
    k = (geom.ex == 1.0)
    np.testing.assert_allclose(np.sort(g.data), np.sort(geom.length[k] / 0.05 / 86400.0))
    assert drift_graph(geom, currents=False).nnz == 0
    assert g.nnz == (nx - 1) * geom.shape[0]


def test_tidal_excursion_widens_the_drift_tolerance():
    env = world()
    geom = edge_geometry(env)
    nx = geom.shape[1]
    k = np.flatnonzero((geom.src == 20 * nx + 20) & (geom.dst == 20 * nx + 21))[0]
    L, w = geom.length[k], geom.width[k]
    ua = 0.05
    uc = ua * (0.5 * w + 300.0) / L          # misses the target centre line by w/2 + 300 m
    for tides, amp, expect in (("off", 0.1, False), ("favourable", 0.0, False),
                               ("favourable", 0.1, True)):   # 0.1 m s-1 -> 687.5 m
        e = world(current=(ua, uc), tidal_speed=amp)
        g = drift_graph(edge_geometry(e), tides=tides)
        assert (g[20 * nx + 20, 20 * nx + 21] > 0) == expect, (tides, amp)


def test_slack_tides_never_block_what_the_mean_current_allows():
    """SPEC §9's favourable tides can block an edge under a strong cross-tide; 'slack' keeps
    the better of that and the mean current alone."""
    from featherstar.dispersal.graph import edge_geometry, swim_ground_speed
    from featherstar.environment.synthetic import synthetic_environment

    env = synthetic_environment(50e3, 500e3, tidal_speed=0.05, tidal_axis=np.pi / 2)
    geom = edge_geometry(env)
    off = swim_ground_speed(geom, 0.029, tides="off")
    fav = swim_ground_speed(geom, 0.029, tides="favourable")
    slack = swim_ground_speed(geom, 0.029, tides="slack")
    blocked = np.isnan(fav) & np.isfinite(off)
    assert blocked.any()  # a 0.05 m/s cross-tide blocks the edges along x
    assert np.all(np.isfinite(slack[np.isfinite(off)]))
    both = np.isfinite(fav)
    np.testing.assert_allclose(slack[both], np.fmax(fav[both], off[both]))
