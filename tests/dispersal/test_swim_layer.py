"""Seabed currents for swimmers (issue 19 item 3): ``swim_layer`` picks the swimmers' current,
larvae always drift in the surface current, and a missing bottom layer is one clear error."""

import warnings

import numpy as np
import pytest

from featherstar.dispersal import Scenario, comparison_table, run_ensemble, simulate, summarise
from featherstar.dispersal.comparison import comparison_markdown
from featherstar.dispersal.graph import NO_BOTTOM_NOTE, edge_currents, edge_geometry
from featherstar.environment.contract import environment_info, validate_environment
from featherstar.errors import InputError

from .conftest import CENTRE, world

#: Surface current well above the swimming speed (0.029 m s-1): swimmers cannot go upstream.
STRONG = (0.05, 0.0)


def _run(env, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # cell-centred origin: no snapping
        return simulate(env, Scenario(**{"origins": ((-90.0, 0.0),), "drift": "grid",
                                         "pelagic_days": 0, "years": 12, **kw}))


@pytest.fixture(scope="module")
def layered():
    """Strong surface current along +x, still water at the seabed."""
    return world(current=STRONG, bottom_current=(0.0, 0.0))


def _arms(arrival, k):
    r, c = CENTRE
    return {"+x": arrival[r, c + k], "-x": arrival[r, c - k],
            "+row": arrival[r + k, c], "-row": arrival[r - k, c]}


def test_bottom_layer_swimmers_spread_as_in_still_water(layered):
    """swim_layer = bottom in still bottom water: the same cells at the same times in every
    direction, and the very times of a world without any current."""
    bottom = _run(layered, swim_layer="bottom").arrival_time.values
    still = _run(world()).arrival_time.values
    np.testing.assert_allclose(bottom, still, rtol=1e-12, equal_nan=True)
    for k in (1, 3, 5):
        arms = np.array(list(_arms(bottom, k).values()))
        assert np.all(np.isfinite(arms))
        np.testing.assert_allclose(arms, arms[0], rtol=1e-9)
    # the reached set is mirror-symmetric about both axes through the origin
    reached = np.isfinite(bottom)
    r, c = CENTRE
    assert np.array_equal(reached[:, c - 10:c + 11], reached[:, c - 10:c + 11][:, ::-1])
    assert np.array_equal(reached[r - 10:r + 11], reached[r - 10:r + 11][::-1])


def test_surface_layer_swimmers_are_advected(layered):
    """swim_layer = surface (the default): downstream quickly, never upstream."""
    surface = _run(layered).arrival_time.values
    default = _run(layered, swim_layer="surface").arrival_time.values
    np.testing.assert_array_equal(surface, default)
    bottom = _run(layered, swim_layer="bottom").arrival_time.values
    arms = _arms(surface, 3)
    assert np.isfinite(arms["+x"]) and not np.isfinite(arms["-x"])
    assert arms["+x"] < _arms(bottom, 3)["+x"]
    assert np.isfinite(surface).sum() != np.isfinite(bottom).sum()


def test_larval_drift_does_not_depend_on_the_swim_layer(layered):
    """Larvae drift in the surface current whatever the swimmers use or the bottom holds."""
    other = world(current=STRONG, bottom_current=(-0.04, 0.02))
    runs = [_run(env, swim=False, pelagic_days=75, swim_layer=layer).arrival_time.values
            for env in (layered, other) for layer in ("surface", "bottom")]
    assert np.isfinite(runs[0]).sum() > 1          # the larvae did go somewhere
    for run in runs[1:]:
        np.testing.assert_array_equal(run, runs[0])
    # downstream of the surface current only
    arms = _arms(runs[0], 2)
    assert np.isfinite(arms["+x"]) and not np.isfinite(arms["-x"])


def test_edge_currents_of_each_layer(layered):
    geom = edge_geometry(layered)
    sx, _ = edge_currents(geom, True, "surface")
    bx, by = edge_currents(geom, True, "bottom")
    np.testing.assert_allclose(sx, STRONG[0])
    assert not bx.any() and not by.any()
    with pytest.raises(InputError, match="no bottom currents"):
        edge_currents(edge_geometry(world()), True, "bottom")


def test_bottom_layer_without_bottom_currents_is_one_clear_error():
    with pytest.raises(InputError) as info:
        simulate(world(), Scenario(origins=((-90.0, 0.0),), swim_layer="bottom"))
    text = str(info.value)
    assert "bottom_current_x" in text and "\n" not in text
    assert "--bottom-currents glorys" in text
    with pytest.raises(InputError, match="bottom_current_x"):
        run_ensemble(world(), [Scenario(origins=((-90.0, 0.0),), swim_layer="bottom",
                                        name="b")], serial=True, progress=False)


def test_unknown_swim_layer_is_refused():
    with pytest.raises(InputError, match="swim layer"):
        Scenario(swim_layer="midwater")
    assert Scenario(swim_layer=" Bottom ").swim_layer == "bottom"
    assert Scenario().swim_layer == "surface"
    assert Scenario().to_dict()["swim_layer"] == "surface"


def test_the_choice_is_recorded_in_run_summary_and_comparison(layered):
    plain = _run(world(), years=2)
    assert plain.attrs["swim_layer"] == "surface"
    assert plain.attrs["swim_layer_note"] == NO_BOTTOM_NOTE
    assert summarise(plain)["swim_layer_note"] == NO_BOTTOM_NOTE
    bottom = _run(layered, years=2, swim_layer="bottom")
    assert bottom.attrs["swim_layer"] == "bottom"
    assert "bottom current" in summarise(bottom)["swim_layer_note"]
    ens = run_ensemble(world(), [Scenario(origins=((-90.0, 0.0),), name="a", years=2,
                                          drift="grid", pelagic_days=0)],
                       serial=True, progress=False)
    table = comparison_table(ens)
    assert list(table["swim_layer"]) == ["surface"]
    md = comparison_markdown(table)
    assert "swimmers use the surface current (no bottom layer in ENV.nc)" in md


def test_contract_checks_the_bottom_currents_when_present(layered):
    validate_environment(layered, swim_layer="bottom")
    info = environment_info(layered)
    assert info["bottom_currents"] is True and info["bottom_current_speed_p50"] == 0.0
    assert environment_info(world())["bottom_currents"] is False
    bad = layered.copy()
    values = bad["bottom_current_x"].values.copy()
    values[3, 4] = np.nan
    bad["bottom_current_x"] = bad["bottom_current_x"].copy(data=values)
    with pytest.raises(InputError, match="bottom_current_x"):
        validate_environment(bad)
    with pytest.raises(InputError, match="without bottom_current_y"):
        validate_environment(layered.drop_vars("bottom_current_y"))
    wrong = layered.copy()
    wrong["bottom_current_y"] = wrong["bottom_current_y"].assign_attrs(units="cm/s")
    with pytest.raises(InputError, match="units"):
        validate_environment(wrong)


def test_lagrangian_larval_drift_ignores_the_bottom_layer(layered):
    """The particle-tracking drift also reads the surface current only."""
    other = world(current=STRONG, bottom_current=(-0.04, 0.02))
    runs = [_run(env, swim=False, pelagic_days=30, years=3, drift="lagrangian",
                 swim_layer=layer).arrival_time.values
            for env, layer in ((layered, "surface"), (other, "bottom"))]
    assert np.isfinite(runs[0]).sum() > 1
    np.testing.assert_array_equal(runs[1], runs[0])
