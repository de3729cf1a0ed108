"""Issue 17, item 3: stroke and region files through one validating reader.

Every bad file is one line naming the file, the key and what is expected (never the
"internal error" catch-all), a missing parameter is an error (never the default), values out
of the fit's physical bounds are refused, and regions report their habitable cells.
"""

import json
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from featherstar.cli.main import app
from featherstar.dispersal.lagrangian.regions import geojson_regions, region_cells
from featherstar.environment.synthetic import synthetic_environment
from featherstar.errors import InputError
from featherstar.kinematics.reference_data import load_reference_parameters
from featherstar.locomotion.strokes import STROKES, load_stroke_ensemble, load_stroke_parameters

GOOD = {"theta_m": 0.07, "c0": 1.1, "A0": 0.67, "A1": 1.2, "lam": 0.92, "q": 2.2, "r": 4.8,
        "p": 0.47}


def _stroke(tmp_path, body: str, name: str = "s.toml"):
    path = tmp_path / name
    path.write_text(body, encoding="utf-8")
    return path


def _params(**change) -> str:
    values = {**GOOD, **change}
    return "[parameters]\n" + "".join(f"{k} = {v}\n" for k, v in values.items()
                                      if v is not None)


def _one_line_error(args) -> str:
    result = CliRunner().invoke(app, [str(a) for a in args])
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2, result.output
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert "internal error" not in lines[0]
    return lines[0]


@pytest.mark.parametrize("body, needle", [
    ("x = [", "invalid TOML"),
    ("", "no [parameters] table"),
    ("parameters = 3\n", "must be a table"),
    (_params() + "A2 = 1.0\n", "unknown key 'A2'"),
    ("calibrat_thrust = true\n" + _params(), "did you mean 'calibrate_thrust'"),
    (_params(A0='"big"'), "parameters.A0: must be a number"),
    (_params(A1=None), "missing A1"),
    (_params(A0=1e6), "parameters.A0: must be in [0.05, 2] rad"),
    (_params(lam="nan"), "parameters.lam: must be finite"),
    (_params(p=0.95), "parameters.p: must be in"),
    (_params(q=-1), "parameters.q: must be in"),
    ("[parameters]\ntheta_m = true\n", "must be a number"),
], ids=["malformed", "empty", "not-a-table", "unknown", "typo", "string", "missing",
        "huge-amplitude", "nan-phase", "warp-range", "negative-exponent", "bool"])
def test_bad_stroke_files_are_one_clear_line(tmp_path, body, needle):
    path = _stroke(tmp_path, body)
    with pytest.raises(InputError, match=None) as err:
        load_reference_parameters(path)
    assert needle in str(err.value) and str(path) in str(err.value)
    line = _one_line_error(["swim", "--stroke", path])
    assert needle in line


def test_a_folder_is_named_a_folder(tmp_path):
    folder = tmp_path / "dir.toml"
    folder.mkdir()
    assert "is a folder" in _one_line_error(["swim", "--stroke", folder])
    assert "is a folder" in _one_line_error(["swim", "--tracks", folder])


def test_shipped_strokes_and_the_ensemble_pass_the_reader(tmp_path):
    for name in STROKES:
        load_stroke_parameters(name)
    assert len(load_stroke_ensemble()) > 1
    good = load_reference_parameters(_stroke(tmp_path, _params()))[0]
    assert good.A0 == GOOD["A0"] and good.p == GOOD["p"]


def test_an_ensemble_member_with_a_bad_parameter_is_named(tmp_path):
    path = _stroke(tmp_path, 'criterion = "x"\n[[member]]\nstart = 1\n[member.parameters]\n'
                   + "".join(f"{k} = {v}\n" for k, v in {**GOOD, "A1": 9.0}.items()),
                   "ens.toml")
    with pytest.raises(InputError, match=r"member\[0\]\.parameters\.A1: must be in"):
        load_stroke_ensemble(path)


# ---- regions ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def env():
    return synthetic_environment(resolution=100_000.0, half_width=500_000.0)


def _geojson(tmp_path, doc) -> object:
    path = tmp_path / "r.json"
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc), encoding="utf-8")
    return path


def _feature(coords, name="A", kind="Polygon"):
    return {"type": "Feature", "properties": {"name": name},
            "geometry": {"type": kind, "coordinates": coords}}


SQUARE = [[[-200e3, -200e3], [200e3, -200e3], [200e3, 200e3], [-200e3, 200e3],
           [-200e3, -200e3]]]
FAR = [[[5e6, 5e6], [6e6, 5e6], [6e6, 6e6], [5e6, 6e6], [5e6, 5e6]]]
CRS = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::3031"}}


@pytest.mark.parametrize("doc, needle", [
    ({"type": "FeatureCollection", "features": [1, "x"]},
     "features[0]: must be a GeoJSON Feature object, got 1"),
    ({"type": "FeatureCollection", "features": {"a": 1}}, "must be an array of features"),
    ({"type": "FeatureCollection", "features": [_feature([0, 0], kind="Point")]},
     "is a 'Point', not a polygon"),
    ({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": None}]},
     "not a polygon"),
    ({"type": "FeatureCollection", "features": [_feature([[["a", 1]]])]},
     "invalid polygon coordinates"),
    ({"type": "FeatureCollection", "features": [_feature(
        [[[0, -80], [10, -80], [10, float("nan")], [0, -80]]])]}, "must be finite"),
    ({"type": "FeatureCollection", "features": [_feature(
        [[[0, -80], [10, -70], [10, -80], [0, -70], [0, -80]]])]}, "Self-intersection"),
    ({"type": "FeatureCollection", "features": []}, "no polygon found"),
    ("{not json", "not JSON"),
    ([1, 2], "not a GeoJSON object"),
], ids=["numbers", "features-object", "point", "null-geometry", "string-coords", "nan",
        "bow-tie", "empty", "not-json", "array"])
def test_bad_regions_files_are_clear_errors(tmp_path, env, doc, needle):
    path = _geojson(tmp_path, doc)
    with pytest.raises(InputError) as err:
        geojson_regions(path, env)
    assert needle in str(err.value) and str(path) in str(err.value)


def test_each_region_counts_its_cells_and_an_empty_one_is_named(tmp_path, env):
    path = _geojson(tmp_path, {"type": "FeatureCollection", "crs": CRS, "features": [
        _feature(SQUARE, "inside"), _feature(FAR, "outside")]})
    names, masks = geojson_regions(path, env)
    habitable = np.ones(masks.shape[1:], dtype=bool)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        counts = region_cells(names, masks, habitable, source=path)
    assert counts[0] == int(masks[0].sum()) > 0 and counts[1] == 0
    assert [str(w.message) for w in caught] == [
        f"{path}: region 'outside' holds no cell of the grid: its rows and columns are empty"]
    with pytest.raises(InputError, match="no region holds a habitable cell"):
        region_cells(names, masks, np.zeros_like(habitable), source=path)


def test_connectivity_refuses_regions_that_all_miss_the_grid(tmp_path, env):
    env_file = tmp_path / "e.nc"
    env.to_netcdf(env_file)
    path = _geojson(tmp_path, {"type": "FeatureCollection", "crs": CRS,
                               "features": [_feature(FAR, "outside")]})
    line = _one_line_error(["connectivity", "--env", env_file, "--regions", path,
                            "--out", tmp_path / "c.nc"])
    assert "no region holds a habitable cell" in line
    assert not (tmp_path / "c.nc").exists()
