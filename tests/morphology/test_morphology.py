"""Virtual crinoid against Tab 5.1 and SPEC §2."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from featherstar.errors import InputError
from featherstar.morphology import brachial_dimensions, load_species, virtual_crinoid


@pytest.fixture(scope="module")
def crinoid():
    return virtual_crinoid()


def test_tab_5_1_volume_mass_weight_within_2_percent(crinoid):
    s = crinoid.summary()
    assert s["volume_cm3"] == pytest.approx(5.15, rel=0.02)
    assert s["mass_g"] == pytest.approx(5.57, rel=0.02)
    assert s["weight_in_water_g"] == pytest.approx(0.29, rel=0.02)
    assert s["weight_in_water_mN"] == pytest.approx(2.83, rel=0.02)


def test_tab_5_1_counts(crinoid):
    assert crinoid.n_brachials == 79
    assert crinoid.pinnular_length.size == 20
    assert crinoid.pinnular_length.sum() == pytest.approx(0.012, abs=2e-4)  # pinnule length
    assert crinoid.cirral_length.sum() == pytest.approx(0.042)
    assert crinoid.cirral_length.size == 29


def test_eq_5_1_end_members(crinoid):
    # first brachial ~3.2 mm long, ~2.7 mm wide (Sec 5.1)
    assert crinoid.brachial_length[0] == pytest.approx(3.2e-3, rel=0.01)
    assert crinoid.brachial_diameter[0] == pytest.approx(2.7e-3, rel=0.01)
    assert crinoid.brachial_length.sum() <= crinoid.arm_length
    assert crinoid.arm_length - crinoid.brachial_length.sum() < crinoid.brachial_length[-1]


def test_fused_cylinder_preserves_volume(crinoid):
    fused = np.pi / 4 * crinoid.fused_diameter**2 * crinoid.brachial_length
    np.testing.assert_allclose(fused, crinoid.segment_volume, rtol=1e-12)
    assert np.all(crinoid.fused_diameter > crinoid.brachial_diameter)


def test_mass_identities(crinoid):
    assert crinoid.mass_in_air == pytest.approx(crinoid.mass_in_water
                                                + crinoid.volume * crinoid.water_density)


def test_without_pinnules_is_lighter(crinoid):
    bare = virtual_crinoid(pinnules=False)
    assert bare.volume < crinoid.volume
    np.testing.assert_allclose(bare.fused_diameter, bare.brachial_diameter)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.03, 0.3), st.floats(0.03, 0.3))
def test_longer_arm_more_brachials_and_volume(a, b):
    sp = load_species()
    la, _ = brachial_dimensions(sp, min(a, b))
    lb, _ = brachial_dimensions(sp, max(a, b))
    assert la.size <= lb.size
    assert la.sum() <= lb.sum() + 1e-15


def test_user_species_file(tmp_path):
    from importlib import resources

    text = resources.files("featherstar.morphology").joinpath(
        "presets", "promachocrinus_kerguelensis.toml").read_text()
    path = tmp_path / "sp.toml"
    path.write_text(text.replace("arms = 12", "arms = 10"))
    c = virtual_crinoid(str(path))
    assert c.arms == 10
    assert c.volume < virtual_crinoid().volume


@pytest.mark.parametrize("old, new, variable", [
    ("arm_length = 0.140", "arm_length = 140", "arm_length"),
    ("angle = 67.1", "angle = 120", "pinnule.angle"),
    ("[calyx]", "[calyxx]", "calyx"),
    ('method = "kuder2011"', 'method = "unesco"', "water.method"),
])
def test_bad_species_file(tmp_path, old, new, variable):
    from importlib import resources

    text = resources.files("featherstar.morphology").joinpath(
        "presets", "promachocrinus_kerguelensis.toml").read_text()
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new))
    with pytest.raises(InputError, match=variable.split(".")[-1]) as exc:
        load_species(path)
    assert str(path) in str(exc.value)


def test_missing_species_file():
    with pytest.raises(InputError, match="not found"):
        load_species("/nonexistent/species.toml")
