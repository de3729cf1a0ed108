"""Particle-tracking drift engine (issue 9): analytic kernels, engines agree, the
``drift="lagrangian"`` simulation, the footprint cache, the connectivity product and bad
input."""

import json
import warnings

import numpy as np
import pyproj
import pytest
import typer
from typer.testing import CliRunner

from featherstar.cli import dispersal as cli_dispersal
from featherstar.dispersal import Scenario, run_ensemble, simulate
from featherstar.dispersal.graph import TIDAL_FREQUENCY
from featherstar.dispersal.lagrangian import (
    cached_footprints,
    footprint_cache_path,
    footprint_targets,
    lagrangian_connectivity,
    lagrangian_footprints,
)
from featherstar.dispersal.lagrangian.regions import (
    connectivity_dataset,
    geojson_regions,
    sector_regions,
)
from featherstar.dispersal.scenario import DAYS_PER_YEAR
from featherstar.errors import InputError

from .conftest import CENTRE, HALF, RES, world

SPECIES = Scenario()
NX = 41
runner = CliRunner()


def _targets(env):
    return footprint_targets(env, feeding_area=SPECIES.feeding_area,
                             cost_of_living=SPECIES.cost_of_living)


def _row_of(fp, node):
    """{target: first-visit days} of one source."""
    _, tgt, days, _ = fp.rows([node])
    return dict(zip(tgt.tolist(), days.tolist(), strict=True))


def _scale(env):
    """EPSG:3031 point scale factor k at the cell centres (y, x)."""
    f = pyproj.Proj("EPSG:3031").get_factors(env.lon.values, env.lat.values)
    return np.asarray(f.meridional_scale).reshape(env.lon.shape)


# ---- analytic kernels --------------------------------------------------------------------

def test_uniform_current_gives_a_strip_of_length_u_times_t():
    """Uniform U along +x, one particle at the centre of the source cell: the footprint is
    the straight strip downstream; the particle enters cell j (j cells downstream) after
    travelling (j − ½) cells in grid metres at the grid speed k·U, so its first-visit time
    is ∫ dx / (k·U) over that distance (k bilinear, from pyproj) and the strip ends at the
    last cell entered within U·T true metres."""
    u, days = 0.05, 40.0
    env = world(current=(u, 0.0))
    r0, c0 = CENTRE
    fp = lagrangian_connectivity(env, _targets(env), sources=[r0 * NX + c0],
                                 pelagic_days=days, particles_per_cell=1, tides=False,
                                 env_fingerprint="")
    row = _row_of(fp, r0 * NX + c0)
    cells = np.array(sorted(row))
    assert np.all(cells // NX == r0)                       # one row
    j = cells % NX - c0
    assert np.array_equal(j, np.arange(j.size))           # contiguous from the source
    k = _scale(env)[r0]
    x = env.x.values
    # time to reach grid position s along the row: ∫ ds / (k(s)·U), k linear between centres
    fine = np.linspace(x[c0], x[-1], 20001)
    kk = np.interp(fine, x, k)
    t = np.concatenate([[0.0], np.cumsum(np.diff(fine) / (0.5 * (kk[1:] + kk[:-1]) * u))])
    expected = np.interp(x[c0] + (j[1:] - 0.5) * RES, fine, t) / 86400.0
    np.testing.assert_allclose(np.array([row[c] for c in cells[1:]]), expected, rtol=1e-4)
    n_expected = int(np.sum(expected <= days))
    assert j.size - 1 == n_expected                        # the strip ends at U·T


def test_solid_body_rotation_visits_an_arc_of_the_right_angle():
    """Grid velocity Ω × r (solid-body rotation): the particle released at radius R on the
    x axis sweeps the angle Ω·T; every visited cell's centre lies within a cell of the
    circle, its first visit at the angle of the centre (within half a cell / R), and the
    arc ends at Ω·T."""
    omega = 2 * np.pi / (60 * 86400.0)                     # one turn in 60 d
    env = world()
    k = _scale(env)
    x, y = np.meshgrid(env.x.values, env.y.values)
    env["current_x"] = env["current_x"].copy(data=-omega * y / k)
    env["current_y"] = env["current_y"].copy(data=omega * x / k)
    radius = 12 * RES
    r0, c0 = CENTRE[0], CENTRE[1] + 12
    days = 20.0
    fp = lagrangian_connectivity(env, _targets(env), sources=[r0 * NX + c0],
                                 pelagic_days=days, particles_per_cell=1, tides=False,
                                 env_fingerprint="")
    row = _row_of(fp, r0 * NX + c0)
    cells = np.array(sorted(row, key=row.get))
    cx, cy = env.x.values[cells % NX], env.y.values[cells // NX]
    assert np.all(np.abs(np.hypot(cx, cy) - radius) <= 0.75 * RES)
    theta = np.unwrap(np.arctan2(cy, cx))
    t = np.array([row[c] for c in cells]) * 86400.0
    np.testing.assert_array_less(np.abs(theta - omega * t), 0.75 * RES / radius)
    assert abs(theta.max() - omega * days * 86400.0) <= RES / radius


@pytest.mark.parametrize("excursion_cells, reach", [(1.2, 1), (1.8, 2)])
def test_tide_moves_larvae_by_the_excursion_a_over_c(excursion_cells, reach):
    """Still water with a tide of amplitude A along x: the tide (Eq 4.98) moves a larva
    ± A/c (Eq 4.101) about its release point, so it visits the cells within A/c (grid
    metres k·A/c) — and no others; without tides only its own cell."""
    from featherstar.environment.synthetic import synthetic_environment

    fine = RES / 10.0   # 2.5 km cells keep the tide physical (A < 1 m s-1, the ENV contract)

    def fine_world(**kw):
        return synthetic_environment(resolution=fine, half_width=20.5 * fine, **kw)

    k = float(_scale(fine_world())[CENTRE])
    amp = excursion_cells * fine * TIDAL_FREQUENCY / k
    env = fine_world(tidal_speed=amp, tidal_axis=0.0)
    node = CENTRE[0] * NX + CENTRE[1]
    fp = lagrangian_connectivity(env, _targets(env), sources=[node], pelagic_days=2.0,
                                 particles_per_cell=1, tides=True, env_fingerprint="")
    cells = np.array(sorted(_row_of(fp, node)))
    assert np.array_equal(cells - node, np.arange(-reach, reach + 1))
    off = lagrangian_connectivity(env, _targets(env), sources=[node], pelagic_days=2.0,
                                  particles_per_cell=1, tides=False, env_fingerprint="")
    assert sorted(_row_of(off, node)) == [node]


def test_tides_never_close_a_cell_nor_delay_a_first_visit():
    """SPEC §9: tides only widen what is reachable — every (source, target) of the
    tide-off matrix is in the tide-on one, never later; some are new."""
    env = _swirl_world()
    kw = dict(pelagic_days=20.0, env_fingerprint="")
    on = lagrangian_connectivity(env, _targets(env), tides=True, **kw)
    off = lagrangian_connectivity(env, _targets(env), tides=False, **kw)
    n = NX * NX
    key_on = on.rows(on.sources)[0] * n + on.targets
    key_off = off.rows(off.sources)[0] * n + off.targets
    pos = np.searchsorted(key_on, key_off)
    assert np.array_equal(key_on[np.minimum(pos, key_on.size - 1)], key_off)
    assert np.all(on.days[pos] <= off.days + 1e-6)
    assert on.nnz > off.nnz


def _swirl_world():
    """A rotating current with a land block and a tide: paths curve, some beach."""
    env = world(tidal_speed=0.05, tidal_axis=0.6)
    x, y = np.meshgrid(env.x.values, env.y.values)
    r = np.maximum(np.hypot(x, y), 1.0)
    speed = 0.06 * np.exp(-(((r - 2.5e5) / 1.5e5) ** 2))
    env["current_x"] = env["current_x"].copy(data=-speed * y / r + 0.01)
    env["current_y"] = env["current_y"].copy(data=speed * x / r)
    ocean = env["ocean"].values.copy()
    ocean[5:9, 24:30] = False
    env["ocean"] = env["ocean"].copy(data=ocean)
    return env


SWIRL_SOURCES = [(20, 30), (10, 20), (28, 14)]


def _agree(env, engine, tides, days, min_cells=6):
    targets = _targets(env)
    rows, cols = zip(*SWIRL_SOURCES, strict=True)
    fp = lagrangian_connectivity(env, targets, sources=[r * NX + c for r, c in SWIRL_SOURCES],
                                 pelagic_days=days, tides=tides, env_fingerprint="")
    ref = lagrangian_footprints(env, rows, cols, engine=engine, pelagic_days=days,
                                particles_per_cell=4, record_interval=3600.0,
                                tides=tides) & targets[None]
    for k, (r, c) in enumerate(SWIRL_SOURCES):
        mine = np.zeros(NX * NX, bool)
        mine[list(_row_of(fp, r * NX + c))] = True
        mine = mine.reshape(NX, NX)
        assert mine.sum() >= min_cells
        # the same footprint within one cell (here: identical)
        assert (mine ^ ref[k]).sum() <= 0.1 * mine.sum()
        from scipy.ndimage import binary_dilation

        box = np.ones((3, 3), bool)
        assert not (mine & ~binary_dilation(ref[k], box)).any()
        assert not (ref[k] & ~binary_dilation(mine, box)).any()


@pytest.mark.parametrize("tides", [False, True])
def test_numba_kernel_agrees_with_the_numpy_rk4(tides):
    """The compiled kernel and the NumPy RK4 (hourly records, densified) give the same
    footprints on a curved current with land and tides."""
    _agree(_swirl_world(), "rk4", tides, 30.0)


@pytest.mark.slow
@pytest.mark.parametrize("tides", [False, True])
def test_built_in_engine_agrees_with_parcels(tides):
    """Parcels v4 (AdvectionRK4 on the same field, the same tidal band on its tracks) gives
    the built-in engine's footprints within one cell."""
    pytest.importorskip("parcels", minversion="4")
    _agree(_swirl_world(), "parcels", tides, 10.0, min_cells=3)


# ---- simulate with drift="lagrangian" ----------------------------------------------------

def test_lagrangian_drift_equals_the_grid_rule_on_an_axis_current():
    """Drift only, uniform current along grid x: both engines colonise the same downstream
    strip, only by drift; the Lagrangian larvae *enter* a cell ¾ cell before the grid rule's
    centre-to-centre time (4 particles on the ±¼-cell lattice), so each arrival is earlier
    by that much per release and never later."""
    env = world(current=(0.05, 0.0))
    kw = dict(origins=((-90.0, 0.0),), swim=False, pelagic_days=75.0, years=5, tides="off")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        grid = simulate(env, Scenario(drift="grid", **kw))
        lag = simulate(env, Scenario(drift="lagrangian", **kw))
    tg, tl = grid.arrival_time.values, lag.arrival_time.values
    assert np.array_equal(np.isfinite(tg), np.isfinite(tl))
    assert np.array_equal(grid.mechanism.values, lag.mechanism.values)
    reached = np.isfinite(tg)
    assert np.all(tl[reached] <= tg[reached] + 1e-12)
    first = reached & (tg < 1.0)                            # the first release (year 0)
    lead = (tg - tl)[first & (lag.mechanism.values == 2)] * DAYS_PER_YEAR
    k = float(_scale(env)[CENTRE])
    np.testing.assert_allclose(lead, 0.75 * RES / (k * 0.05) / 86400.0, rtol=0.01)
    assert json.loads(lag.attrs["scenario"])["drift"] == "lagrangian"


def test_simulate_rejects_footprints_of_other_parameters():
    env = world(current=(0.05, 0.0))
    fp = lagrangian_connectivity(env, _targets(env), pelagic_days=10.0, env_fingerprint="")
    s = Scenario(origins=((-90.0, 0.0),), swim=False, years=2, drift="lagrangian")
    with pytest.raises(InputError, match="pelagic_days"):
        simulate(env, s, footprints=fp)
    run = simulate(env, s.replace(pelagic_days=10.0), footprints=fp)
    assert np.isfinite(run.arrival_time.values).sum() > 1


def test_seeded_origin_gets_its_own_footprint():
    """An origin without food nearby (seeded) is not a row of the habitable-cell matrix; its
    larvae are tracked on the fly and settle downstream."""
    env = world(current=(0.05, 0.0))
    e = env["seabed_energy_max"].values.copy()
    e[:, :24] = 10.0                                        # barren upstream half
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean",
                 "seabed_energy_min"):
        env[name] = env[name].copy(data=e)
    fp = lagrangian_connectivity(env, _targets(env), env_fingerprint="")
    assert CENTRE[0] * NX + CENTRE[1] not in set(fp.sources.tolist())
    s = Scenario(origins=((-90.0, 0.0),), swim=False, years=3, drift="lagrangian",
                 snap_radius=0.0)
    with pytest.warns(UserWarning, match="seeded"):
        run = simulate(env, s, footprints=fp)
    assert np.isfinite(run.arrival_time.values[CENTRE[0], 24:]).all()


# ---- the cache ---------------------------------------------------------------------------

def _fp_kwargs():
    return dict(pelagic_days=20.0, feeding_area=SPECIES.feeding_area,
                cost_of_living=SPECIES.cost_of_living)


def test_cache_is_reused_and_rebuilt_with_a_warning_when_stale(tmp_path):
    env = world(current=(0.03, 0.01), tidal_speed=0.05)
    path, cache = tmp_path / "ENV.nc", tmp_path / "cache"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = cached_footprints(env, path, **_fp_kwargs(), cache_dir=cache)
        files = list((cache / "footprints").glob("*.npz"))
        assert len(files) == 1 and files[0] == footprint_cache_path(a.params, cache)
        b = cached_footprints(env, path, **_fp_kwargs(), cache_dir=cache)  # reused, quiet
    assert np.array_equal(a.targets, b.targets) and np.array_equal(a.days, b.days)
    changed = env.copy()
    changed["current_x"] = changed["current_x"] * 2.0
    c = cached_footprints(changed, path, **_fp_kwargs(), cache_dir=cache)  # its own file
    assert c.params["environment_fingerprint"] != a.params["environment_fingerprint"]
    assert c.nnz != a.nnz and len(list((cache / "footprints").glob("*.npz"))) == 2
    other = footprint_cache_path(c.params, cache)
    other.write_bytes(files[0].read_bytes())  # a file of another environment under its name
    with pytest.warns(UserWarning, match="stale footprint cache .*environment changed"):
        cached_footprints(changed, path, **_fp_kwargs(), cache_dir=cache)
    files[0].write_bytes(b"not a zip file")
    with pytest.warns(UserWarning, match="unreadable footprint cache"):
        d = cached_footprints(env, path, **_fp_kwargs(), cache_dir=cache)
    assert np.array_equal(d.days, a.days)


def test_ensemble_with_lagrangian_drift_uses_one_cached_matrix(tmp_path):
    env = world(current=(0.03, 0.01), tidal_speed=0.05)
    path = tmp_path / "ENV.nc"
    env.to_netcdf(path)
    scen = [Scenario(origins=[(-90.0, 0.0)], name=f"lag-{o}", years=10, pelagic_days=20,
                     drift="lagrangian", swim=o == "swim") for o in ("swim", "drift")]
    cache = tmp_path / "cache"
    ens = run_ensemble(path, scen, out_dir=tmp_path / "out", serial=True, progress=False,
                       cache_dir=cache)
    assert len(list((cache / "footprints").glob("*.npz"))) == 1
    assert not list(tmp_path.glob("ENV.footprints-*"))   # nothing beside the environment
    fp = cached_footprints(env, path, **_fp_kwargs(), cache_dir=cache)
    for k, s in enumerate(scen):
        direct = simulate(env, s, footprints=fp)
        np.testing.assert_array_equal(ens.arrival_time.values[k], direct.arrival_time.values)


# ---- the connectivity product ------------------------------------------------------------

def test_still_water_connectivity_is_the_identity():
    env = world()
    fp = lagrangian_connectivity(env, _targets(env), pelagic_days=30.0, env_fingerprint="")
    src, tgt, days, share = fp.rows(fp.sources)
    assert np.array_equal(src, tgt) and np.all(days == 0) and np.all(share == 1)
    names, masks = sector_regions(env)
    conn = connectivity_dataset(fp, env, names, masks)
    m = conn.region_connected_share.values
    np.testing.assert_array_equal(m, np.eye(len(names)))
    assert np.isnan(conn.region_first_visit_days.values[0, 1])
    assert conn["region"].attrs["grid_mapping"] == "spatial_ref"


def test_region_matrix_of_an_eastward_current():
    """A current along +x over the pole carries the larvae of the x < 0 half into the x > 0
    half (and never back): the region matrix is upper-triangular in that order."""
    env = world(current=(0.05, 0.0))
    fp = lagrangian_connectivity(env, _targets(env), pelagic_days=75.0, env_fingerprint="")
    x = np.broadcast_to(env.x.values[None, :], (NX, NX))
    masks = np.stack([x < 0, x > 0])
    conn = connectivity_dataset(fp, env, ["west", "east"], masks)
    m = conn.region_connected_share.values
    assert m[1, 0] == 0.0 and m[0, 1] > 0.4
    # exactly the west cells whose leading particle (¼ cell downstream of the centre) gets
    # to the first east cell (centre +RES, entered at +½ RES) within k·U·T grid metres
    k = float(_scale(env)[CENTRE])
    reach = 0.05 * 75 * 86400.0 * k
    xs = env.x.values
    n_west = (xs < 0).sum()
    n_close = ((xs < 0) & (0.25 * RES - xs <= reach)).sum()
    assert m[0, 1] == pytest.approx(n_close / n_west, abs=1.0 / n_west)


def _geojson(tmp_path, geom, crs=None):
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "box"}, "geometry": geom}]}
    if crs:
        doc["crs"] = {"type": "name", "properties": {"name": crs}}
    path = tmp_path / "regions.geojson"
    path.write_text(json.dumps(doc))
    return path


def test_geojson_regions_in_both_crs(tmp_path):
    env = world()
    h = HALF / 2
    square = {"type": "Polygon", "coordinates": [[[0, -h], [h, -h], [h, h], [0, h], [0, -h]]]}
    names, masks = geojson_regions(_geojson(tmp_path, square, "urn:ogc:def:crs:EPSG::3031"),
                                   env)
    x, y = np.meshgrid(env.x.values, env.y.values)
    assert names == ["box"]
    np.testing.assert_array_equal(masks[0], (x > 0) & (x < h) & (np.abs(y) < h))
    wedge = {"type": "Polygon", "coordinates": [[[0, -89.99], [90, -89.99], [90, -80],
                                                 [0, -80], [0, -89.99]]]}
    _, m2 = geojson_regions(_geojson(tmp_path, wedge), env)
    lon, lat = env.lon.values, env.lat.values
    inside = (lon > 0) & (lon < 90) & (lat > -89.99) & (lat < -80)
    np.testing.assert_array_equal(m2[0], inside)


# ---- bad input ---------------------------------------------------------------------------

@pytest.mark.parametrize("kw, var", [
    (dict(particles_per_cell=0), "particles_per_cell"),
    (dict(particles_per_cell=-3), "particles_per_cell"),
    (dict(dt=7000.0), "dt"),
    (dict(dt=0.0), "dt"),
    (dict(pelagic_days=400.0), "pelagic_days"),
    (dict(pelagic_days=-1.0), "pelagic_days"),
])
def test_bad_footprint_parameters(kw, var):
    env = world()
    with pytest.raises(InputError, match=var):
        lagrangian_connectivity(env, _targets(env), env_fingerprint="", **kw)


def test_scenario_drift_values():
    assert Scenario(drift="Lagrangian").drift == "lagrangian"
    with pytest.raises(InputError, match="drift"):
        Scenario(drift="boat")


def _app():
    app = typer.Typer()
    cli_dispersal.register(app)
    return app


@pytest.mark.parametrize("args, needle", [
    (["--particles", "0"], "particles_per_cell"),
    (["--dt", "7000"], "does not divide a day"),
    (["--pelagic-days", "400"], "0-365"),
    (["--regions", "LINE"], "not a polygon"),
    (["--regions", "CRS"], "unsupported CRS"),
    (["--regions", "DEG"], "not longitude/latitude"),
])
def test_connectivity_cli_bad_input_writes_nothing(tmp_path, args, needle):
    env_path = tmp_path / "ENV.nc"
    world(current=(0.02, 0.0)).to_netcdf(env_path)
    if args[0] == "--regions":
        geom = ({"type": "LineString", "coordinates": [[0, -80], [10, -80]]}
                if args[1] == "LINE" else
                {"type": "Polygon", "coordinates": [[[0, 0], [1e5, 0], [1e5, 1e5], [0, 0]]]})
        crs = "EPSG:32601" if args[1] == "CRS" else None
        args = ["--regions", str(_geojson(tmp_path, geom, crs))]
    out = tmp_path / "CONN.nc"
    res = runner.invoke(_app(), ["connectivity", "--env", str(env_path), "--out", str(out),
                                 *args])
    assert res.exit_code == 2
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0]
    assert not out.exists() and not out.with_suffix(".png").exists()
    assert not list(tmp_path.glob("*.footprints-*"))


def test_connectivity_cli_writes_the_product(tmp_path):
    env_path = tmp_path / "ENV.nc"
    world(current=(0.02, 0.01), tidal_speed=0.05).to_netcdf(env_path)
    out = tmp_path / "CONN.nc"
    res = runner.invoke(_app(), ["connectivity", "--env", str(env_path), "--out", str(out),
                                 "--pelagic-days", "30", "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert len(doc["regions"]) == 5 and doc["links"] > 1681
    assert out.exists() and out.with_suffix(".png").exists()
    import xarray as xr

    with xr.open_dataset(out) as conn:
        assert conn.sizes["link"] == doc["links"]
        assert conn.first_visit_days.attrs["units"] == "d"
        assert float(conn.first_visit_days.max()) <= 30.0
        assert "spatial_ref" in conn.variables


@pytest.mark.slow
def test_blocks_on_the_dask_cluster_equal_the_in_process_build():
    from featherstar.dispersal.cluster import dask_client as _client

    env = world(current=(0.03, 0.01), tidal_speed=0.05)
    targets = _targets(env)
    here = lagrangian_connectivity(env, targets, pelagic_days=20.0, env_fingerprint="")
    done = []
    with _client(2, None) as client:
        there = lagrangian_connectivity(env, targets, pelagic_days=20.0, env_fingerprint="",
                                        client=client, block_cells=400,
                                        progress=lambda d, n: done.append((d, n)))
    assert done[-1] == (targets.sum(), targets.sum()) and len(done) == 5
    for name in ("indptr", "targets", "days", "share", "sources"):
        np.testing.assert_array_equal(getattr(here, name), getattr(there, name))


def test_disperse_cli_with_lagrangian_drift(tmp_path):
    env_path = tmp_path / "ENV.nc"
    world(current=(0.05, 0.0)).to_netcdf(env_path)
    out = tmp_path / "RUN.nc"
    res = runner.invoke(_app(), ["disperse", "--env", str(env_path), "--out", str(out),
                                 "--origin", "-90,0", "--no-swim", "--years", "3",
                                 "--drift", "lagrangian", "--json", "--cache-dir",
                                 str(tmp_path / "cache")])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["n_colonised"] == 21          # the downstream strip
    assert len(list((tmp_path / "cache" / "footprints").glob("*.npz"))) == 1
    res = runner.invoke(_app(), ["disperse", "--env", str(env_path), "--out", str(out),
                                 "--origin", "-90,0", "--drift", "boat"])
    assert res.exit_code == 2 and "unknown drift engine" in res.stderr
