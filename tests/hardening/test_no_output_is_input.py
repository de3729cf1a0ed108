"""Issue 17, item 1: no path a command writes may be a file it reads.

Every case is refused before any work, with one line naming the output option and the input,
and the input is left byte for byte as it was.
"""

import hashlib
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from featherstar import io as fio
from featherstar.cli.main import app
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError
from featherstar.io import Outputs, atomic_path, check_not_an_input, same_file

PRESET = (Path(fio.__file__).parent / "morphology" / "presets"
          / "promachocrinus_kerguelensis.toml")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _refused(args, *protected, needle="is also the input"):
    """Run the command in process; it must be refused with one line and touch nothing."""
    before = {p: _digest(p) for p in protected}
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert needle in lines[0], lines[0]
    assert "internal error" not in lines[0]
    for p, digest in before.items():
        assert _digest(p) == digest, f"{p} was changed"
    return lines[0]


@pytest.fixture(scope="module")
def env_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("env") / "e.nc"
    synthetic_environment(resolution=50_000.0, half_width=300_000.0).to_netcdf(path)
    return path


@pytest.fixture
def species_file(tmp_path):
    path = tmp_path / "sp.toml"
    path.write_text("# my own comment\n" + PRESET.read_text(encoding="utf-8"), encoding="utf-8")
    return path


def test_connectivity_out_onto_the_env_is_refused(env_file):
    line = _refused(["connectivity", "--env", env_file, "--out", env_file], env_file)
    assert "--out" in line and "--env" in line


def test_connectivity_sidecar_onto_the_regions_is_refused(env_file, tmp_path):
    regions = tmp_path / "r.json"
    regions.write_text('{"type": "FeatureCollection", "features": []}', encoding="utf-8")
    line = _refused(["connectivity", "--env", env_file, "--regions", regions,
                     "--out", tmp_path / "r.nc"], env_file, regions)
    assert "--regions" in line and "r.json" in line


def test_mrv_write_performance_onto_the_tracks_is_refused(tmp_path):
    tracks = tmp_path / "t.csv"
    tracks.write_bytes((Path(fio.__file__).parent / "data" / "reference_stroke.csv")
                       .read_bytes())
    line = _refused(["mrv", "--tracks", tracks, "--write-performance", tracks], tracks)
    assert "--tracks" in line


@pytest.mark.parametrize("force", [[], ["--force"]], ids=["plain", "force"])
def test_write_performance_onto_the_input_species_is_refused_even_with_force(species_file,
                                                                            force):
    _refused(["mrv", "--species", species_file, "--write-performance", species_file, *force],
             species_file)


def test_a_symlink_and_a_dotdot_spelling_of_the_input_are_refused(species_file, tmp_path):
    link = tmp_path / "link.toml"
    os.symlink(species_file, link)
    _refused(["mrv", "--species", species_file, "--write-performance", link, "--force"],
             species_file)
    (tmp_path / "sub").mkdir()
    dotdot = tmp_path / "sub" / ".." / "sp.toml"
    _refused(["mrv", "--species", species_file, "--write-performance", dotdot, "--force"],
             species_file)
    env_link = tmp_path / "e-link.nc"
    real = tmp_path / "real.nc"
    real.write_bytes(b"CDF not really")
    os.symlink(real, env_link)
    _refused(["connectivity", "--env", real, "--out", env_link], real)


def test_write_performance_must_be_toml_and_new_unless_forced(species_file, tmp_path):
    _refused(["mrv", "--write-performance", tmp_path / "sp.csv"], needle="must end in .toml")
    other = tmp_path / "other.toml"
    other.write_text("x = 1\n", encoding="utf-8")
    _refused(["mrv", "--write-performance", other], other, needle="--force")


def test_same_file_resolves_case_on_a_case_insensitive_file_system(tmp_path, monkeypatch):
    (tmp_path / "ENV.nc").write_bytes(b"x")
    assert not same_file(tmp_path / "ENV.nc", tmp_path / "env.nc")  # Linux: two names
    monkeypatch.setattr(fio, "_case_insensitive", lambda folder: True)
    assert same_file(tmp_path / "ENV.nc", tmp_path / "env.nc")
    with pytest.raises(InputError, match="is also the input --env"):
        check_not_an_input(tmp_path / "Env.NC", {"--env": tmp_path / "ENV.nc"}, "--out")


def test_a_hard_link_is_the_same_file(tmp_path):
    a = tmp_path / "a.nc"
    a.write_bytes(b"x")
    os.link(a, tmp_path / "b.nc")
    assert same_file(a, tmp_path / "b.nc")


def test_an_undeclared_sidecar_written_onto_an_input_is_refused_inside_the_block(tmp_path):
    """The rule also holds for files a command writes without declaring them."""
    src = tmp_path / "in.json"
    src.write_text("{}", encoding="utf-8")
    with Outputs({"--regions": src}), pytest.raises(InputError, match="--regions"):
        with atomic_path(tmp_path / "sub" / ".." / "in.json") as tmp:
            tmp.write_text("overwritten", encoding="utf-8")
    assert src.read_text(encoding="utf-8") == "{}"


def test_the_stroke_ensemble_is_never_written_onto_a_shipped_stroke():
    from featherstar.locomotion.strokes import stroke_parameters_path

    default = stroke_parameters_path("default")
    line = _refused(["reference-stroke", "ensemble", "--out", default], default)
    assert "the default stroke" in line
