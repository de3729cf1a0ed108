"""The demo job writes its report, figures and results (the locomotion part; the environment
and dispersal parts are exercised by their own test suites and by `make demo`)."""

import json
import re

import numpy as np
import pytest
import xarray as xr

from featherstar.report.demo import _f, run_demo


def test_demo_locomotion_report(tmp_path):
    path = run_demo(tmp_path, environment=False)
    text = path.read_text()
    res = json.loads((tmp_path / "results.json").read_text())
    swim = res["locomotion"]["swim"]
    # the report prints the numbers of results.json, next to the thesis's 13.7 mN
    row = next(line for line in text.splitlines() if line.startswith("| total thrust"))
    assert row.split("|")[2].strip() == "13.7" and row.split("|")[3].strip() == _f(
        swim["thrust_mN"])
    assert abs(swim["thrust_mN"] - 13.72) < 0.1 * 13.72   # calibrated stroke (decisions.md)
    sweep = res["locomotion"]["mrv"]["sweep"]
    assert [r["fps"] for r in sweep] == list(range(6, 16))
    v = [r["v_mm_s"] for r in sweep]
    assert np.all(np.diff(v) > 0)                         # faster strokes swim faster
    rows = re.findall(r"^\| (\d+) \| [\d.]+ \| ([-\d.]+) \|", text, flags=re.M)
    assert [(int(f), x) for f, x in rows] == [(r["fps"], _f(r["v_mm_s"])) for r in sweep]
    mrv = next(line for line in text.splitlines() if line.startswith("| MRV vertical speed"))
    assert mrv.split("|")[2].strip() == "17.6"                  # Tab 5.7, a readable label
    assert mrv.split("|")[3].strip() == _f(res["locomotion"]["mrv"]["v_mrv_mm_s"])
    assert "_mm_s" not in text and "_cal_" not in text           # no raw keys as row names
    for name in ("fig5_7_arm_poses", "fig5_13_thrust", "fig5_19_cot"):
        assert (tmp_path / "figures" / f"{name}.png").stat().st_size > 0
        assert f"figures/{name}.png" in text


def test_demo_with_environment_and_dispersal(tmp_path):
    """The whole chain on a coarse default environment: env build -> maps -> 15 scenarios."""
    from featherstar.environment.readers.ferret import ferret_paths

    try:
        ferret_paths()
    except Exception as exc:  # noqa: BLE001 - the Makefile installs ferret-datasets
        pytest.skip(f"ferret-datasets not installed: {exc}")
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        path = run_demo(tmp_path, resolution=100_000.0, workers=1)
    # on 100 km cells some origins have no food within 50 km: the run says so, nothing else
    assert all("seeded as a source population" in str(w.message) or "snapped" in
               str(w.message) for w in caught), [str(w.message) for w in caught]
    text = path.read_text()
    assert "## Environment" in text and "## Dispersal" in text
    assert "Thesis statements (Sec 5.8)" in text and text.count("| (") >= 6
    assert text.count("in brackets") == 1                 # the ×16 convention is said once
    res = json.loads((tmp_path / "results.json").read_text())
    assert 0 < res["environment"]["habitable_share"] < 1
    with xr.open_dataset(tmp_path / "env.nc") as env:
        hab = float(env["habitable_share"].mean())
    assert len(res["dispersal"]) == 15
    for row in res["dispersal"]:   # the table is the runs' own numbers
        with xr.open_dataset(tmp_path / "dispersal" / "runs" / f"{row['scenario']}.nc") as run:
            t, h = run["arrival_time"].values, run["habitable"].values.astype(bool)
            assert row["colonised_share"] == pytest.approx((np.isfinite(t) & h).sum() / h.sum())
    assert 0 < hab < 1
    assert (tmp_path / "dispersal" / "panel.png").stat().st_size > 0
    # the what-if section: best against leanest year, and the ice edge 2 deg further north
    assert "## What if?" in text and text.count("Habitat by sector") == 2
    for name in ("leanest_year", "ice_edge_north"):
        assert (tmp_path / "whatif" / name / "comparison.png").stat().st_size > 0
        assert f"whatif/{name}/comparison.png" in text
    ice = res["whatif"]["The sea-ice edge 2° further north"]
    assert "ice edge +2 deg" in ice["environments"]["ice edge +2°"]["perturbation"]
    lean = res["whatif"]["Best year against the leanest year"]
    assert lean["gained_cells"] == 0 and lean["lost_cells"] > 0  # a lean year only loses
