"""The Sec 5.8 outcome table: criteria on hand-made facts, the markdown block and its splice."""

import numpy as np
import pytest

from featherstar.dispersal.outputs import NAMED_SECTORS
from featherstar.dispersal.scenario import NAMED_ORIGINS
from featherstar.environment.synthetic import synthetic_environment
from featherstar.report.dispersal_outcomes import (
    BEGIN,
    END,
    existing_block,
    outcome_rows,
    outcomes_markdown,
    splice,
    thesis_outcomes,
)

ALL = list(NAMED_SECTORS)


def _fact(share, sectors, **kw):
    f = dict(share=share, n=int(1000 * share), sectors=list(sectors), west_years=None,
             east_years=None, n_west=0, n_east=0, shelf=False, median_lat=None,
             median_dlon=None, origin_lat=-70.0, years_to_all=None, distance_km=1.0,
             seeded=False, nearest_habitable_km=1.0, nearest_shelf_km=100.0, ring_years=None)
    f.update(kw)
    return f


def _thesis_like():
    """Facts that satisfy every statement of Sec 5.8."""
    f = {}
    for o in ("AP", "AS", "RS"):
        f[o, "swim75"] = _fact(0.8, ALL, west_years=100.0, east_years=300.0)
        f[o, "swim10"] = _fact(0.3, ["Bellingshausen-Amundsen Seas", "Ross Sea"])
    for o in ("WS", "KP"):
        f[o, "swim75"] = _fact(0.1, ["Weddell Sea"] if o == "WS" else ["Indian Ocean"],
                               shelf=True)
        f[o, "swim10"] = _fact(0.05, f[o, "swim75"]["sectors"])
    for o in NAMED_ORIGINS:
        f[o, "drift75"] = _fact(0.05, ["Weddell Sea"], n_west=50, n_east=10)
    f["AS", "drift75"]["sectors"] = ALL[:4]
    f["AP", "drift75"].update(median_lat=-60.0, origin_lat=-62.7, median_dlon=10.0)
    return f


def test_thesis_like_facts_pass_every_statement():
    rows = outcome_rows(_thesis_like())
    assert [r["key"] for r in rows] == list("abcdef")
    assert all(r["ok"] and r["why"] == "" for r in rows), rows


@pytest.mark.parametrize("key, change, needle", [
    ("a", lambda f: f["AS", "swim75"].update(sectors=["Ross Sea"]), "AS miss"),
    ("b", lambda f: f["KP", "swim75"].update(shelf=False), "KP never reaches the shelf"),
    ("c", lambda f: [f[o, "swim75"].update(east_years=50.0) for o in ("AP", "AS")],
     "westward is not faster"),
    ("d", lambda f: f["WS", "swim10"].update(share=0.1), "WS colonise as much"),
    ("e", lambda f: f["RS", "drift75"].update(sectors=["Ross Sea"]), "RS larvae miss"),
    ("f", lambda f: f["WS", "swim75"].update(share=0.9), "East origin"),
])
def test_each_statement_fails_for_its_own_reason(key, change, needle):
    f = _thesis_like()
    change(f)
    rows = {r["key"]: r for r in outcome_rows(f)}
    assert not rows[key]["ok"] and needle in rows[key]["why"]
    assert all(r["ok"] for k, r in rows.items() if k != key)


def test_markdown_and_splice_keep_the_block():
    res = {m: {"facts": _thesis_like(), "rows": outcome_rows(_thesis_like()), "warnings": []}
           for m in ("zigzag", "slack")}
    md = outcomes_markdown(res, title="T", env_note="note")
    assert md.count("| ✓ |") == 12 and "tides=slack" in md and "AS-drift75" in md
    doc = splice("# locomotion\n\nnumbers\n", md)
    assert doc.startswith("# locomotion") and BEGIN in doc and doc.rstrip().endswith(END)
    assert existing_block(doc) == md.strip("\n")
    # regenerating the locomotion part keeps the block; a new block replaces it
    again = splice("# locomotion v2\n", existing_block(doc))
    assert again.count(BEGIN) == 1 and "v2" in again and existing_block(again) == md.strip()
    assert existing_block(splice(again, "new")) == "new"


@pytest.mark.slow
def test_thesis_outcomes_runs_the_15_scenarios():
    half = 3_333_076.28                       # the default square: every origin on the grid
    env = synthetic_environment(resolution=half / 15, half_width=half, current=(0.02, 0.0))
    names = []
    res = thesis_outcomes(env, ("off", "zigzag"), years=20, progress=names.append)
    assert len(names) == 30
    for mode in ("off", "zigzag"):
        assert len(res[mode]["facts"]) == 15 and len(res[mode]["rows"]) == 6
    # tides only widen what is reachable
    for k, f in res["off"]["facts"].items():
        assert res["zigzag"]["facts"][k]["share"] >= f["share"] - 1e-12
    assert np.isfinite([f["share"] for f in res["zigzag"]["facts"].values()]).all()


def test_performance_table_has_one_row_per_set_and_origin():
    from featherstar.report.dispersal_outcomes import SETS, performance_markdown

    perf = {"Tab 5.9": (0.029, 12.3), "ours": (0.018, 2.35)}
    shares = {lab: {(o, k): 0.5 if lab == "ours" else 0.25 for o in NAMED_ORIGINS for k in SETS}
              for lab in perf}
    md = performance_markdown(shares, perf)
    rows = [r for r in md.splitlines() if r.startswith("| swim") or r.startswith("| drift")]
    assert len(rows) == 15 and "29.0 mm s⁻¹, 12.30 cal h⁻¹" in md and "18.0 mm s⁻¹" in md
    assert all(r.endswith("| 25.0 % | 50.0 % |") for r in rows)


@pytest.mark.slow
def test_performance_rows_share_the_drift_runs_and_swim_faster_reaches_no_less():
    from featherstar.report.dispersal_outcomes import SETS, performance_rows

    half = 3_333_076.28
    env = synthetic_environment(resolution=half / 15, half_width=half, current=(0.02, 0.0))
    perf = {"slow": (0.005, 12.3), "fast": (0.05, 12.3)}
    names = []
    shares = performance_rows(env, perf, years=20, progress=names.append)
    assert len(names) == 10 * 2 + 5           # drift-only runs once for every performance
    for o in NAMED_ORIGINS:
        assert shares["slow"][o, "drift75"] == shares["fast"][o, "drift75"]
        for kind in SETS[:2]:
            assert shares["fast"][o, kind] >= shares["slow"][o, kind]
