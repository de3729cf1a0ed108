"""Issue 8, item 1: a DeepLabCut .h5 is read without ever unpickling.

Each crafted file carries a pickle whose loading runs ``touch <marker>``. A control in a
subprocess shows that pandas/PyTables really run it; our reader must refuse the file with an
InputError and leave no marker. Genuine DeepLabCut layouts (pandas ``fixed`` and ``table``,
single and multi-animal) still read exactly.
"""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest

from featherstar.errors import InputError
from featherstar.tracking.deeplabcut import read_deeplabcut, read_points_file
from featherstar.tracking.dlc_hdf5 import UnsafePickle, decode_data_pickle
from featherstar.tracking.synthetic import to_deeplabcut_frame


class Payload:
    """Unpickling this runs a shell command that creates *marker*."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _object_column(footage, tmp_path):
    path, marker = tmp_path / "object_column.h5", tmp_path / "ran_object_column"
    df = to_deeplabcut_frame(footage.points)
    df[("DLC_synthetic", "evil", "x")] = [Payload(marker)] * len(df)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pandas' PerformanceWarning on object columns
        df.to_hdf(path, key="df_with_missing", mode="w")
    return path, marker


def _pickled_attribute(footage, tmp_path, where):
    import tables

    path, marker = tmp_path / f"attr_{where}.h5", tmp_path / f"ran_attr_{where}"
    to_deeplabcut_frame(footage.points).to_hdf(path, key="df_with_missing", mode="w",
                                               format="table")
    with tables.open_file(path, "a") as h5:
        node = {"root": h5.root, "group": h5.root.df_with_missing,
                "kind": h5.root.df_with_missing.table}[where]
        name = "values_block_0_kind" if where == "kind" else "evil"
        node._v_attrs[name] = Payload(marker)
    return path, marker


@pytest.fixture
def crafted(footage, tmp_path):
    return [_object_column(footage, tmp_path)] + [
        _pickled_attribute(footage, tmp_path, w) for w in ("root", "group", "kind")]


def test_crafted_files_are_live_exploits(crafted, tmp_path):
    """Control: the payloads do run when pandas reads the files (so the test below can fail)."""
    code = textwrap.dedent("""
        import sys, warnings
        import pandas as pd
        warnings.simplefilter("ignore")
        for p in sys.argv[1:]:
            try:
                pd.read_hdf(p, "df_with_missing")
            except Exception:
                pass
    """)
    subprocess.run([sys.executable, "-c", code, *[str(p) for p, _ in crafted]], check=True,
                   cwd=tmp_path, capture_output=True, timeout=120)
    assert all(m.exists() for _, m in crafted), [m.name for _, m in crafted if not m.exists()]


def test_pickled_content_never_executes(crafted):
    for path, marker in crafted:
        if path.name.startswith("attr_root") or path.name.startswith("attr_group"):
            # an unused pickled attribute is ignored (kept as raw bytes, never loaded)
            read_deeplabcut(path)
        else:
            with pytest.raises(InputError, match="(?i)pickle|object") as err:
                read_points_file(path)
            assert str(path) in str(err.value)
        assert not marker.exists(), f"{path.name} ran its payload"


def test_genuine_layouts_read_exactly(footage, tmp_path):
    ref = footage.points
    df = to_deeplabcut_frame(ref)
    for fmt in ("fixed", "table"):
        path = tmp_path / f"videoDLC_{fmt}.h5"
        df.to_hdf(path, key="df_with_missing", mode="w", format=fmt)
        pts = read_deeplabcut(path)
        assert pts.labels == ref.labels
        np.testing.assert_array_equal(pts.xy, ref.xy)
        np.testing.assert_array_equal(pts.frames, ref.frames)
        np.testing.assert_array_equal(pts.likelihood, ref.likelihood)
    ma = df.copy()
    ma.columns = pd.MultiIndex.from_tuples([(s, ind, b, c) for ind in ("ind1",)
                                            for s, b, c in df.columns],
                                           names=["scorer", "individuals", "bodyparts", "coords"])
    path = tmp_path / "ma.h5"
    ma.to_hdf(path, key="df_with_missing", mode="w", format="table")
    np.testing.assert_array_equal(read_deeplabcut(path).xy, ref.xy)


def test_corrupt_and_wrong_files(footage, tmp_path):
    bad = tmp_path / "corrupt.h5"
    good = tmp_path / "good.h5"
    to_deeplabcut_frame(footage.points).to_hdf(good, key="df_with_missing", mode="w")
    bad.write_bytes(good.read_bytes()[: good.stat().st_size // 3])
    with pytest.raises(InputError, match="cannot read HDF5"):
        read_deeplabcut(bad)
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(InputError, match="cannot read HDF5"):
        read_deeplabcut(tmp_path / "text.h5")
    pd.Series([1.0, 2.0]).to_hdf(tmp_path / "series.h5", key="s")
    with pytest.raises(InputError, match="not a DataFrame"):
        read_deeplabcut(tmp_path / "series.h5")


def test_data_pickle_decoder():
    import pickle

    value = [(1, ["a", ("b", 2.5)]), {"k": None, "t": True}, -(2**70)]
    for proto in range(pickle.HIGHEST_PROTOCOL + 1):
        assert decode_data_pickle(pickle.dumps(value, proto)) == value
    assert decode_data_pickle(pickle.dumps([b"x", {1, 2}], 4)) == [b"x", {1, 2}]
    for proto in (0, 2, pickle.HIGHEST_PROTOCOL):
        with pytest.raises(UnsafePickle, match="GLOBAL|REDUCE"):
            decode_data_pickle(pickle.dumps(Payload("/nonexistent/x"), proto))
    with pytest.raises(UnsafePickle):
        decode_data_pickle(b"(lp0\n")


@pytest.mark.parametrize("data", [b"(.", b"(\x87.", b"]((\x86a.", b"}K\x01(s."])
def test_a_dangling_mark_is_refused_not_returned(data):
    """Pickles whose value would hold the decoder's internal MARK are malformed."""
    with pytest.raises(UnsafePickle, match="malformed"):
        decode_data_pickle(data)


def test_a_self_referencing_list_still_decodes():
    import pickle

    value: list = [1]
    value.append(value)
    out = decode_data_pickle(pickle.dumps(value, 2))
    assert out[0] == 1 and out[1] is out
