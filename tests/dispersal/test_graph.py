"""Travel model: ground speed, swimming hours, edge geometry and drift edges (SPEC §9)."""

import numpy as np
import pyproj
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.dispersal.graph import (
    OFFSETS,
    baseline_rule_speed,
    drift_graph,
    edge_geometry,
    ground_speed,
    swim_ground_speed,
    swimming_hours,
    tidal_excursion,
)

from .conftest import CENTRE, random_world, world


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


def _brute_force(a, c, us, tol, length, n=200_001):
    """max v·ê over headings sampled on the circle (the definition of the baseline rule)."""
    th = np.linspace(-np.pi, np.pi, n)
    va, vc = a + us * np.cos(th), c + us * np.sin(th)
    ok = (va > 0) & (np.abs(vc) * length <= tol * va)
    return va[ok].max() if ok.any() else np.nan


@settings(max_examples=150, deadline=None)
@given(a=st.floats(-0.1, 0.1), c=st.floats(-0.1, 0.1), us=st.floats(0.001, 0.06),
       tol=st.floats(0.0, 10_000.0))
def test_baseline_rule_is_the_best_admissible_heading(a, c, us, tol):
    length = 8_322.0
    got = float(baseline_rule_speed(a, c, us, tol, length))
    # sampled headings bracket the closed form: the tolerance itself (lower bound) and one a
    # few metres wider (the admissible wedge may be thinner than the sampling)
    lo = _brute_force(a, c, us, tol, length)
    hi = _brute_force(a, c, us, tol + 5.0, length)
    if np.isnan(got):
        assert np.isnan(lo)
    else:
        assert np.isfinite(hi) and got <= hi + 1e-9
        assert np.isnan(lo) or got >= lo - 1e-9


def test_baseline_rule_limits():
    L = 10_000.0
    # still water: full speed whatever the tolerance
    assert baseline_rule_speed(0.0, 0.0, 0.029, 0.0, L) == pytest.approx(0.029)
    # zero tolerance = boat crossing a river
    crab = np.sqrt(0.029**2 - 0.02**2)
    assert baseline_rule_speed(0.0, 0.02, 0.029, 0.0, L) == pytest.approx(crab)
    assert np.isnan(baseline_rule_speed(0.5, 0.03, 0.029, 0.0, L))
    # U_s = 0 is the drift rule: open iff u_a > 0 and |u_c| L / u_a <= T
    assert baseline_rule_speed(0.05, 0.01, 0.0, 2_000.0, L) == pytest.approx(0.05)
    assert np.isnan(baseline_rule_speed(0.05, 0.011, 0.0, 2_000.0, L))
    assert np.isnan(baseline_rule_speed(-0.05, 0.0, 0.0, 2_000.0, L))
    # a cross-current faster than U_s no longer blocks by itself: the start point absorbs it
    v = baseline_rule_speed(0.0, 0.031, 0.029, 0.5 * L, L)
    assert np.isfinite(v) and v > 0
    # downstream travel is never blocked
    assert baseline_rule_speed(0.2, 0.05, 0.029, 0.5 * L, L) == pytest.approx(0.229)


def test_favourable_tides_are_withdrawn():
    from featherstar.errors import InputError

    geom = edge_geometry(world())
    with pytest.raises(InputError, match="zigzag"):
        swim_ground_speed(geom, 0.029, tides="favourable")
    with pytest.raises(InputError, match="unknown tides"):
        drift_graph(geom, tides="sometimes")


def test_slack_tides_ride_the_along_edge_tide():
    env = world(current=(-0.04, 0.0), tidal_speed=0.03)   # tidal axis along grid x
    geom = edge_geometry(env)
    east = geom.ex == 1.0
    zig = swim_ground_speed(geom, 0.029, tides="zigzag")
    slack = swim_ground_speed(geom, 0.029, tides="slack")
    off = swim_ground_speed(geom, 0.029, tides="off")
    # against a 0.04 m/s current a 0.029 m/s swimmer cannot go east without the tide ...
    assert np.all(np.isnan(off[east])) and np.all(np.isnan(zig[east]))
    # ... but at flood it makes 0.029 - 0.04 + 0.03 = 0.019 m/s
    np.testing.assert_allclose(slack[east], 0.019, rtol=1e-9)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_tides_never_close_an_edge(seed):
    rng = np.random.default_rng(seed)
    geom = edge_geometry(random_world(rng, current=0.1, tide=0.3))
    us = float(rng.uniform(0.0, 0.05))
    off = swim_ground_speed(geom, us, tides="off")
    d_off = drift_graph(geom, tides="off")
    for mode in ("zigzag", "slack"):
        on = swim_ground_speed(geom, us, tides=mode)
        was_open = np.isfinite(off)
        assert np.all(np.isfinite(on[was_open]))
        assert np.all(on[was_open] >= off[was_open] * (1 - 1e-12))
        d_on = drift_graph(geom, tides=mode).todok()
        for (i, j), t in d_off.todok().items():   # no drift edge lost nor slowed
            assert 0 < d_on[i, j] <= t * (1 + 1e-12)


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
    for tides, amp, expect in (("off", 0.1, False), ("zigzag", 0.0, False),
                               ("zigzag", 0.1, True), ("slack", 0.1, True)):   # 687.5 m
        e = world(current=(ua, uc), tidal_speed=amp)
        g = drift_graph(edge_geometry(e), tides=tides)
        assert (g[20 * nx + 20, 20 * nx + 21] > 0) == expect, (tides, amp)
