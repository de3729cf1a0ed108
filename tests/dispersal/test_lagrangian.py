"""Lagrangian cross-check of the larval drift (issue 4 item 7): analytic worlds, Parcels
versus the built-in RK4, land, the ``compare-drift`` command and a missing Parcels."""

import json
import sys

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from featherstar.cli import dispersal as cli_dispersal
from featherstar.dispersal.lagrangian import (
    advect_parcels,
    advect_rk4,
    compare_drift,
    jaccard,
    lagrangian_field,
    lagrangian_footprints,
    release_positions,
)
from featherstar.errors import InputError

from .conftest import CENTRE, RES, world

POLE = (-90.0, 0.0)
U_C = 0.05                    # m s-1 along grid +x
P_DAYS = 75.0
DT_PARCELS = 6 * 3600.0       # s; Parcels v4 costs ~20 ms a step, keep the tests short


def _strip(fp, row, col):
    """Columns of the footprint: asserts it lies in *row* and is contiguous from *col*."""
    rows, cols = np.nonzero(fp)
    assert set(rows.tolist()) == {row}
    cols = np.sort(cols)
    assert cols[0] == col and np.array_equal(cols, np.arange(col, col + cols.size))
    return cols.size - 1       # number of downstream cells


@pytest.mark.parametrize("engine", ["rk4", "parcels"])
def test_uniform_current_gives_the_downstream_strip(engine):
    """Uniform U_c along +x: both footprints are the strip of length U_c·P downstream.

    Grid engine: only the +x edges exist (a diagonal misses by L = √2·w > w/2), so it
    reaches N_g = ⌊U_c·P/L⌋ cells, L the true (geodesic) cell length. Lagrangian: the
    particle travels D = U_c·P true metres and *enters* cell n when it has gone (n − ½)·L,
    so it visits N_l = ⌊D/L + ½⌋ ∈ {N_g, N_g + 1} cells. With the source cell in both,
    J = (N_g + 1)/(N_l + 1) ≥ (N_g + 1)/(N_g + 2) — here N_g = 12, J ≥ 13/14 = 0.93.
    """
    env = world(current=(U_C, 0.0))
    res = compare_drift(env, [POLE], pelagic_days=P_DAYS, engine=engine,
                        dt=DT_PARCELS if engine == "parcels" else 3600.0)
    (row,) = res["origins"]
    assert (row["row"], row["col"]) == CENTRE
    n_g = row["grid_cells"] - 1
    n_l = row["lagrangian_cells"] - 1
    fp = lagrangian_footprints(env, [CENTRE[0]], [CENTRE[1]], pelagic_days=P_DAYS,
                               engine="rk4")[0]
    assert _strip(fp, *CENTRE) == n_l
    strip = U_C * P_DAYS * 86_400.0 / RES          # ≈ 13 grid cells (12.6 true lengths)
    assert 11 <= n_g <= strip and n_l in (n_g, n_g + 1)
    assert row["jaccard"] >= (n_g + 1) / (n_g + 2) - 1e-12
    assert row["jaccard"] >= 0.9
    assert row["jaccard_1cell"] >= row["jaccard"]
    assert res["grid_seconds"] > 0 and res["lagrangian_seconds"] > 0


@pytest.mark.parametrize("engine", ["rk4", "parcels"])
def test_zero_current_footprint_is_the_source_cell(engine):
    env = world()
    fp = lagrangian_footprints(env, [CENTRE[0], 5], [CENTRE[1], 7], pelagic_days=P_DAYS,
                               engine=engine, dt=86_400.0, particles_per_cell=4)
    assert fp.shape == (2, 41, 41)
    assert np.argwhere(fp[0]).tolist() == [list(CENTRE)]
    assert np.argwhere(fp[1]).tolist() == [[5, 7]]
    res = compare_drift(env, [POLE], engine=engine, dt=86_400.0)
    assert res["origins"][0]["jaccard"] == 1.0
    assert res["origins"][0]["grid_cells"] == res["origins"][0]["lagrangian_cells"] == 1


def test_parcels_tracks_match_the_builtin_rk4():
    """Same field, scheme and step: Parcels (float32 positions) and RK4 agree to < 1 m."""
    env = world(current=(0.03, -0.02))
    field = lagrangian_field(env)
    px, py, _ = release_positions(field, [20, 10], [20, 30], particles_per_cell=4)
    kw = dict(pelagic_days=20.0, dt=DT_PARCELS, record_interval=86_400.0)
    ax, ay = advect_rk4(field, px, py, **kw)
    bx, by = advect_parcels(field, px, py, **kw)
    assert ax.shape == bx.shape == (21, 8)
    assert np.allclose(ax, bx, atol=1.0, equal_nan=True)
    assert np.allclose(ay, by, atol=1.0, equal_nan=True)


def test_scale_factor_and_row_layout():
    """Velocities are k·u on ascending rows; k = 0.9728 at the pole (EPSG:3031)."""
    env = world(current=(0.1, 0.0))
    field = lagrangian_field(env)
    assert field.flip_rows and np.all(np.diff(field.y) > 0)
    assert field.u[20, 20] == pytest.approx(0.1 * 0.97276901, rel=1e-6)
    assert np.all(field.u[0] > field.u[20, 20])     # k grows away from the pole


def test_particles_beach_on_land():
    """A land wall 5 cells downstream ends the tracks; the footprint stops before it."""
    env = world(current=(U_C, 0.0))
    ocean = env["ocean"].values.copy()
    ocean[:, CENTRE[1] + 5] = False
    env["ocean"] = env["ocean"].copy(data=ocean)
    fp = lagrangian_footprints(env, [CENTRE[0]], [CENTRE[1]], engine="rk4")[0]
    assert _strip(fp, *CENTRE) <= 4


def test_leaving_the_grid_ends_the_track():
    """A track ends at its last record inside the hull of the cell centres (≤ 1 record
    interval, here 17 km < 1 cell, is lost), then nothing more is visited."""
    env = world(current=(0.2, 0.0))              # 1 296 km in 75 d: out of the 1 Mm world
    fp = lagrangian_footprints(env, [20], [30], engine="rk4")[0]
    assert _strip(fp, 20, 30) in (9, 10)         # up to the last column, no wrap-around


def test_helpers_validate():
    assert jaccard(np.array([1, 1, 0], bool), np.array([0, 1, 1], bool)) == pytest.approx(1 / 3)
    assert jaccard(np.zeros(3, bool), np.zeros(3, bool)) == 1.0
    field = lagrangian_field(world())
    with pytest.raises(InputError, match="square"):
        release_positions(field, [1], [1], particles_per_cell=3)
    with pytest.raises(InputError, match="engine"):
        lagrangian_footprints(world(), [1], [1], engine="euler")
    with pytest.raises(InputError, match="pelagic_days"):
        compare_drift(world(), [POLE], pelagic_days=-1.0, engine="rk4")


def test_missing_parcels_gives_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "parcels", None)      # `import parcels` fails
    with pytest.raises(InputError, match="OceanParcels is not installed.*rk4"):
        compare_drift(world(), [POLE], engine="parcels")
    with pytest.raises(InputError, match="not installed"):
        lagrangian_footprints(world(), [1], [1], engine="parcels")


# --- CLI ---------------------------------------------------------------------------------

runner = CliRunner()


def _app():
    app = typer.Typer()
    cli_dispersal.register(app)
    return app


@pytest.fixture
def tiny_env(tmp_path):
    path = tmp_path / "ENV.nc"
    world(current=(U_C, 0.0)).to_netcdf(path)
    return path


def test_cli_compare_drift_json(tiny_env):
    res = runner.invoke(_app(), ["compare-drift", "--env", str(tiny_env), "--origin",
                                 "-90,0", "--engine", "rk4", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["engine"] == "rk4" and out["pelagic_days"] == 75.0
    (row,) = out["origins"]
    assert row["label"] == "-90,0" and row["jaccard"] >= 0.9
    assert set(out) >= {"grid_seconds", "lagrangian_seconds", "speedup", "mean_jaccard"}


def test_cli_compare_drift_text_and_missing_parcels(tiny_env, monkeypatch):
    res = runner.invoke(_app(), ["compare-drift", "--env", str(tiny_env), "--origin",
                                 "-90,0", "--engine", "rk4", "--pelagic-days", "10"])
    assert res.exit_code == 0, res.output
    assert "Jaccard" in res.stdout and "faster" in res.stdout
    monkeypatch.setitem(sys.modules, "parcels", None)
    res = runner.invoke(_app(), ["compare-drift", "--env", str(tiny_env), "--origin",
                                 "-90,0"])
    assert res.exit_code == 2
    lines = [ln for ln in (res.stderr or "").splitlines() if ln.strip()]
    assert len(lines) == 1 and "OceanParcels is not installed" in lines[0]
