"""The sweep-table reader and its MRV fit live in the library (issue 10 item 4)."""

import pytest

from featherstar.errors import InputError
from featherstar.locomotion import mrv_from_sweep_table, read_sweep_table

TAB_5_7 = {"frequency_hz": [0.21, 0.24, 0.28, 0.31, 0.34, 0.38, 0.42, 0.45, 0.48, 0.52],
           "v_mm_s": [3.7, 7.6, 11.5, 15.2, 18.9, 22.5, 26.0, 29.4, 32.9, 36.3],
           "u_mm_s": [12.3, 18.5, 23.2, 27.3, 31.3, 34.8, 38.1, 41.4, 44.6, 47.8],
           "energy_cal_h": [5.2, 6.9, 8.9, 11.2, 13.9, 17.0, 20.5, 24.4, 28.7, 33.6]}


def _write(tmp_path, cols=TAB_5_7):
    path = tmp_path / "sweep.csv"
    names = list(cols)
    lines = ["# Tab 5.7", ",".join(names)]
    lines += [",".join(str(cols[c][i]) for c in names) for i in range(len(cols[names[0]]))]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_tab_5_7_gives_the_thesis_mrv(tmp_path):
    res = mrv_from_sweep_table(read_sweep_table(_write(tmp_path)), 5.57)
    assert res.mrv.v_mrv * 1e3 == pytest.approx(17.59, rel=0.005)
    assert res.mrv.energy_mrv == pytest.approx(12.35, rel=0.005)
    out = res.as_dict()
    assert out["sweep"][-1]["cot_cal_g_km"] == pytest.approx(46.2, rel=0.01)  # Tab 5.7 row 15


def test_a_path_is_read_too(tmp_path):
    assert mrv_from_sweep_table(_write(tmp_path), 5.57).mrv.u_mrv * 1e3 == pytest.approx(
        28.96, rel=0.005)


def test_missing_column_is_named(tmp_path):
    cols = {k: v for k, v in TAB_5_7.items() if k != "u_mm_s"}
    with pytest.raises(InputError, match="u_mm_s"):
        read_sweep_table(_write(tmp_path, cols))


def test_mass_must_be_positive(tmp_path):
    with pytest.raises(InputError, match="mass"):
        mrv_from_sweep_table(_write(tmp_path), 0.0)
