"""Sec 5.7 rows of docs/reproduction.md: the thesis's NPP range and Fig 5.30's yearly shares."""

import numpy as np
import xarray as xr

from featherstar.report.environment_numbers import environment_markdown, environment_rows


def _env(shares, npp_max=0.6):
    years = np.arange(2003, 2003 + len(shares))
    npp = np.array([[0.01, npp_max], [0.1, np.nan]])
    return xr.Dataset({"npp": (("y", "x"), npp),
                       "ocean": (("y", "x"), np.isfinite(npp)),
                       "habitable_share_south_of_60": ("year", np.asarray(shares, float))},
                      coords={"year": years})


def test_rows_pass_on_the_thesis_numbers_and_fail_off_them():
    shares = np.full(16, 0.08)
    shares[2014 - 2003], shares[2010 - 2003] = 0.06, 0.095
    rows = {r["key"]: r for r in environment_rows(_env(shares))}
    assert all(r["ok"] for r in rows.values())
    assert rows["year_min"]["ours"] == 2014 and rows["year_max"]["ours"] == 2010
    shares[2014 - 2003], shares[2005 - 2003] = 0.08, 0.075
    rows = {r["key"]: r for r in environment_rows(_env(shares, npp_max=2.0))}
    assert not rows["npp_max"]["ok"] and not rows["share_min"]["ok"]
    assert rows["year_min"]["ours"] == 2005 and not rows["year_min"]["ok"]


def test_markdown_has_a_column_per_environment_and_the_yearly_table():
    a = _env(np.linspace(0.06, 0.09, 16))
    b = _env(np.full(3, 0.13))
    text = environment_markdown({"default": a, "parametric": b},
                                why={"share_max": "because of the test"})
    assert "ours, default" in text and "ours, parametric" in text
    assert "| 2003 | 6.00 % | 13.00 % |" in text and "| 2018 | 9.00 % | – |" in text
    assert "because of the test" in text
