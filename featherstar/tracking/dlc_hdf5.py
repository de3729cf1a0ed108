"""DeepLabCut HDF5 predictions read without ever unpickling.

DeepLabCut writes its predictions with ``DataFrame.to_hdf`` (key ``df_with_missing``), through
pandas' HDFStore on PyTables. Reading that back with pandas (or with plain PyTables) calls
:func:`pickle.loads` on attributes and on object columns, so a crafted ``.h5`` file runs any code
its author likes. This module reads the same two pandas layouts from the raw HDF5 content:

``fixed`` (``to_hdf`` default)
    numeric ``block<i>_values`` arrays, column labels as fixed-width string arrays
    (``block<i>_items_level<k>`` / ``_label<k>``), row index ``axis1``;
``table`` (``format="table"``, what DeepLabCut itself writes)
    one PyTables table with an ``index`` field and numeric ``values_block_<i>`` fields; pandas
    keeps the column labels in protocol-0 pickle *attributes* (``values_block_<i>_kind``,
    ``info``), which are decoded here by :func:`decode_data_pickle`, a reader of the
    plain-data subset of the pickle opcodes (strings, numbers, lists, tuples, dicts) that refuses
    every opcode able to import or call anything.

While a file is open, PyTables' own calls to ``pickle.loads`` are replaced by one that refuses
(PyTables then keeps the raw bytes), and nodes that hold pickled Python objects (``VLArray`` with
an object atom: pandas' object columns) are refused before they are read.
"""

from __future__ import annotations

import contextlib
import pickletools
import threading
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any, NoReturn, cast

import numpy as np

from .._typing import ArrayLike, PathLike
from ..errors import InputError

if TYPE_CHECKING:
    import pandas as pd
    from tables import Group, Node

#: Pickle opcodes that only build plain data (no import, no call, no persistent id).
_DATA_OPCODES = frozenset("""
    PROTO FRAME STOP MARK POP POP_MARK DUP NONE NEWTRUE NEWFALSE
    INT BININT BININT1 BININT2 LONG LONG1 LONG4 FLOAT BINFLOAT
    STRING BINSTRING SHORT_BINSTRING BINBYTES SHORT_BINBYTES BINBYTES8 BYTEARRAY8
    UNICODE BINUNICODE SHORT_BINUNICODE BINUNICODE8
    EMPTY_LIST LIST APPEND APPENDS EMPTY_TUPLE TUPLE TUPLE1 TUPLE2 TUPLE3
    EMPTY_DICT DICT SETITEM SETITEMS EMPTY_SET ADDITEMS FROZENSET
    PUT BINPUT LONG_BINPUT MEMOIZE GET BINGET LONG_BINGET
""".split())

_MARK = object()
_LOCK = threading.Lock()


class UnsafePickle(ValueError):
    """A pickle that would import or call something (or is malformed)."""


def decode_data_pickle(data: bytes) -> object:
    """Decode a pickle that holds plain data only, without :mod:`pickle` (nothing is executed).

    Every opcode is checked against the plain-data allow-list before it is carried out, on a
    stack of builtin containers.

    Parameters
    ----------
    data : bytes
        Pickle bytes (any protocol).

    Returns
    -------
    object
        The value: ``None``, bool, int, float, str, bytes, list, tuple, dict, set or frozenset.

    Raises
    ------
    UnsafePickle
        The pickle uses an opcode that imports, calls or builds an object (``GLOBAL``,
        ``STACK_GLOBAL``, ``REDUCE``, ``BUILD``, ``INST``, ``OBJ``, ``NEWOBJ``, ``EXT*``,
        ``PERSID``...), or is malformed.
    """
    stack: list = []
    memo: dict = {}
    try:
        for op, arg, _pos in pickletools.genops(bytes(data)):
            name = op.name
            if name not in _DATA_OPCODES:
                raise UnsafePickle(f"opcode {name} would import or call code")
            if name == "STOP":
                if len(stack) != 1 or _holds_mark(stack[0]):
                    raise UnsafePickle("malformed pickle")
                return stack[0]
            _apply_opcode(name, arg, stack, memo)
    except UnsafePickle:
        raise
    except (ValueError, KeyError, IndexError, TypeError, AttributeError) as exc:
        raise UnsafePickle(f"malformed pickle ({exc})") from None
    raise UnsafePickle("pickle without STOP")


#: Opcodes that create an empty container, and its type.
_EMPTY = {"EMPTY_LIST": list, "EMPTY_DICT": dict, "EMPTY_SET": set, "EMPTY_TUPLE": tuple}
#: Opcodes that build a container from the items on top of the stack.
_COLLECTIONS = frozenset({"LIST", "TUPLE", "TUPLE1", "TUPLE2", "TUPLE3", "DICT", "FROZENSET"})
#: Opcodes that add items to the container below them on the stack.
_UPDATES = frozenset({"APPEND", "APPENDS", "ADDITEMS", "SETITEM", "SETITEMS"})


def _holds_mark(value: object) -> bool:
    """True when the internal MARK is *value* or inside one of its (possibly cyclic) containers."""
    seen: set[int] = set()
    todo = [value]
    while todo:
        item = todo.pop()
        if item is _MARK:
            return True
        if isinstance(item, list | tuple | set | frozenset | dict) and id(item) not in seen:
            seen.add(id(item))
            todo.extend(item.items() if isinstance(item, dict) else item)
    return False


def _pop_mark(stack: list) -> list:
    """Remove the items above the topmost MARK, and the MARK, from *stack*; return the items."""
    for i in range(len(stack) - 1, -1, -1):
        if stack[i] is _MARK:
            items = stack[i + 1:]
            del stack[i:]
            return items
    raise UnsafePickle("MARK missing")


def _apply_opcode(name: str, arg: object, stack: list, memo: dict) -> None:
    """Carry out one allow-listed opcode other than STOP on *stack* and *memo*."""
    if name in ("PROTO", "FRAME"):
        return
    if name == "POP":
        stack.pop()
    elif name == "POP_MARK":
        _pop_mark(stack)
    elif name in ("PUT", "BINPUT", "LONG_BINPUT"):
        memo[arg] = stack[-1]
    elif name == "MEMOIZE":
        memo[len(memo)] = stack[-1]
    elif name in _UPDATES:
        _update_container(name, stack)
    else:
        stack.append(_new_value(name, arg, stack, memo))


def _update_container(name: str, stack: list) -> None:
    """APPEND, APPENDS, ADDITEMS, SETITEM or SETITEMS: add items to the container below them."""
    if name == "APPEND":
        value = stack.pop()
        stack[-1].append(value)
    elif name == "APPENDS":
        items = _pop_mark(stack)
        stack[-1].extend(items)
    elif name == "ADDITEMS":
        items = _pop_mark(stack)
        stack[-1].update(items)
    elif name == "SETITEM":
        value = stack.pop()
        key = stack.pop()
        stack[-1][key] = value
    else:  # SETITEMS
        items = _pop_mark(stack)
        stack[-1].update(zip(items[::2], items[1::2], strict=True))


def _new_value(name: str, arg: object, stack: list, memo: dict) -> object:
    """The value an opcode pushes (items it consumes are taken off *stack* first)."""
    if name == "MARK":
        return _MARK
    if name == "DUP":
        return stack[-1]
    if name == "NONE":
        return None
    if name in ("NEWTRUE", "NEWFALSE"):
        return name == "NEWTRUE"
    if name in _EMPTY:
        return _EMPTY[name]()
    if name in _COLLECTIONS:
        return _collection(name, stack)
    if name in ("GET", "BINGET", "LONG_BINGET"):
        return memo[arg]
    if name == "BYTEARRAY8":
        return bytearray(cast(bytes, arg))  # genops decodes BYTEARRAY8's argument to bytes
    return arg  # numbers, strings, bytes: genops has decoded the argument


def _collection(name: str, stack: list) -> list | tuple | dict | frozenset:
    """LIST, TUPLE, TUPLE1-3, DICT or FROZENSET of the items taken off the top of *stack*."""
    if name in ("TUPLE1", "TUPLE2", "TUPLE3"):
        n = int(name[-1])
        top = tuple(stack[-n:])
        del stack[-n:]
        return top
    items = _pop_mark(stack)
    if name == "LIST":
        return items
    if name == "TUPLE":
        return tuple(items)
    if name == "DICT":
        return dict(zip(items[::2], items[1::2], strict=True))
    return frozenset(items)  # FROZENSET


class _RefusingPickle:
    """Stands in for :mod:`pickle` inside PyTables: every ``loads`` is refused."""

    class Refused(Exception):
        pass

    @staticmethod
    def loads(*_args: object, **_kwargs: object) -> NoReturn:
        """Refuse to unpickle."""
        raise _RefusingPickle.Refused("unpickling refused")

    @staticmethod
    def dumps(*_args: object, **_kwargs: object) -> NoReturn:
        """Refuse to pickle."""
        raise _RefusingPickle.Refused("pickling refused")


@contextlib.contextmanager
def _pytables_without_pickle() -> Iterator[ModuleType]:
    """Open PyTables files with ``pickle.loads`` disabled in PyTables; yields :mod:`tables`.

    A pickled attribute is then returned as its raw bytes, and an object atom cannot be decoded.
    """
    import tables.atom
    import tables.attributeset

    modules = (tables.attributeset, tables.atom)
    with _LOCK:
        saved = [m.pickle for m in modules]
        for m in modules:
            m.pickle = _RefusingPickle
        try:
            yield tables
        finally:
            for m, p in zip(modules, saved, strict=True):
                m.pickle = p


def _attr(node: Node, name: str, default: object = None) -> Any:
    # Any: an HDF5 attribute holds whatever the file holds (PyTables is untyped here)
    attrs = node._v_attrs
    if name not in attrs._v_attrnames:
        return default
    value = getattr(attrs, name)
    if isinstance(value, np.generic):
        value = value.item()
    return value


def _text(value: Any) -> Any:
    # Any: the decoded text or plain data of a file's attribute (checked where it is used)
    if isinstance(value, bytes):
        if value.endswith(b"."):  # a pickled attribute kept raw: decode the data only
            return decode_data_pickle(value)
        return value.decode("utf-8", "replace")
    return value


def _read_leaf(tables: ModuleType, node: Node, source: PathLike, *, allow_text: bool = False
               ) -> np.ndarray:
    """Read a numeric (or, with *allow_text*, fixed-width string) array; refuse anything else."""
    if isinstance(node, tables.VLArray) or not isinstance(node, (tables.Array, tables.Table)):
        raise InputError(f"node {node._v_pathname} holds pickled Python objects "
                         "(an object column); refusing to unpickle it", source=source,
                         variable=node._v_name,
                         fix="export the predictions again with DeepLabCut (numeric columns)")
    if isinstance(node, tables.Table):
        kinds = {node.coldtypes[c].base.kind for c in node.colnames}
    else:
        kinds = {node.dtype.kind}
    allowed = set("biuf") | (set("SU") if allow_text else set())
    if not kinds <= allowed:
        raise InputError(f"node {node._v_pathname} has non-numeric values "
                         f"(dtype kinds {''.join(sorted(kinds))})", source=source,
                         variable=node._v_name, fix="the coordinates must be numbers")
    return node.read()


def _strings(arr: ArrayLike) -> list[str]:
    return [v.decode("utf-8") if isinstance(v, bytes) else str(v) for v in np.asarray(arr)]


def _fixed_index(tables: ModuleType, group: Group, prefix: str, source: PathLike
                 ) -> tuple[list, list[str | None]]:
    """A pandas fixed-format Index/MultiIndex as (list of label tuples, names)."""
    variety = _text(_attr(group, f"{prefix}_variety"))
    if variety == "multi":
        nlevels = int(_attr(group, f"{prefix}_nlevels"))
        levels, codes, names = [], [], []
        for k in range(nlevels):
            lev = getattr(group, f"{prefix}_level{k}")
            levels.append(_strings(_read_leaf(tables, lev, source, allow_text=True)))
            codes.append(np.asarray(_read_leaf(tables, getattr(group, f"{prefix}_label{k}"),
                                               source), dtype=int))
            name = _text(_attr(lev, "name"))
            names.append(name if isinstance(name, str) else None)
        n = codes[0].size if codes else 0
        tuples = [tuple(levels[k][codes[k][i]] if codes[k][i] >= 0 else "" for k in
                        range(nlevels)) for i in range(n)]
        return tuples, names
    if variety == "regular":
        node = getattr(group, prefix)
        values = _read_leaf(tables, node, source, allow_text=True)
        name = _text(_attr(node, "name"))
        return list(values), [name if isinstance(name, str) else None]
    raise InputError(f"unsupported pandas index layout {variety!r} for {prefix}", source=source,
                     variable=prefix, fix="export the predictions again with DeepLabCut")


def _read_fixed(tables: ModuleType, group: Group, source: PathLike) -> pd.DataFrame:
    import pandas as pd

    columns, names = _fixed_index(tables, group, "axis0", source)
    n_blocks = int(_attr(group, "nblocks", 0))
    by_col = {}
    for i in range(n_blocks):
        node = getattr(group, f"block{i}_values")
        values = np.asarray(_read_leaf(tables, node, source), dtype=float)
        if not _attr(node, "transposed", False):
            values = values.T
        items, _ = _fixed_index(tables, group, f"block{i}_items", source)
        if values.ndim != 2 or values.shape[1] != len(items):
            raise InputError(f"block{i}_values has shape {values.shape} for {len(items)} "
                             "columns", source=source, variable=f"block{i}_values")
        for j, col in enumerate(items):
            by_col[col] = values[:, j]
    missing = [c for c in columns if c not in by_col]
    if missing:
        raise InputError(f"column {missing[0]} has no values", source=source, variable="axis0")
    rows, _ = _fixed_index(tables, group, "axis1", source)
    data = np.column_stack([by_col[c] for c in columns]) if columns else np.empty((0, 0))
    index = rows if len(rows) == data.shape[0] else None
    cols = (pd.MultiIndex.from_tuples(columns, names=names) if columns and
            isinstance(columns[0], tuple) else pd.Index(columns, name=names[0]))
    return pd.DataFrame(data, columns=cols, index=index)


def _read_table(tables: ModuleType, group: Group, source: PathLike) -> pd.DataFrame:
    import pandas as pd

    table = group.table
    rows = _read_leaf(tables, table, source)
    blocks = [n for n in table.colnames if n.startswith("values_block_")]
    others = [n for n in table.colnames if n != "index" and n not in blocks]
    if others:
        raise InputError(f"unexpected data column(s) {', '.join(others)}", source=source,
                         variable=others[0], fix="export the predictions again with DeepLabCut")
    try:
        info = _text(_attr(group, "info", b"N.")) or {}
        names = list((info.get(1) or {}).get("names") or [])
        columns, parts = [], []
        for b in blocks:
            kind = _text(_attr(table, f"{b}_kind"))
            if not isinstance(kind, list):
                raise UnsafePickle(f"{b}_kind is not a list of column labels")
            values = np.asarray(rows[b], dtype=float).reshape(len(rows), -1)
            if values.shape[1] != len(kind):
                raise UnsafePickle(f"{b} has {values.shape[1]} values for {len(kind)} labels")
            columns += [tuple(c) if isinstance(c, (list, tuple)) else c for c in kind]
            parts.append(values)
    except UnsafePickle as exc:
        raise InputError(f"refusing a pickled attribute ({exc})", source=source,
                         variable="column labels",
                         fix="export the predictions again with DeepLabCut") from None
    data = np.concatenate(parts, axis=1) if parts else np.empty((len(rows), 0))
    if columns and all(isinstance(c, tuple) for c in columns):
        nl = len(columns[0])
        cols = pd.MultiIndex.from_tuples(columns, names=(names + [None] * nl)[:nl]
                                         if len(names) != nl else names)
    else:
        cols = pd.Index([str(c) for c in columns])
    index = rows["index"] if "index" in table.colnames else None
    return pd.DataFrame(data, columns=cols, index=index)


def read_deeplabcut_hdf5(path: PathLike, key: str | None = None) -> pd.DataFrame:
    """Read a DeepLabCut ``.h5`` predictions table as a DataFrame, never unpickling anything.

    Parameters
    ----------
    path : str or Path
        DeepLabCut ``.h5`` file (pandas ``fixed`` or ``table`` layout).
    key : str, optional
        HDF5 key; default ``df_with_missing`` or the file's only table.

    Returns
    -------
    pandas.DataFrame
        Numeric values, column labels (a MultiIndex ``scorer, [individuals,] bodyparts,
        coords``) and the frame index.

    Raises
    ------
    InputError
        Unreadable or corrupt HDF5, a missing key, an object (pickled) column, a pickled
        attribute that is more than plain data, or non-numeric coordinates.
    """
    path = Path(path)
    try:
        with _pytables_without_pickle() as tables, tables.open_file(str(path), "r") as h5:
            groups = [g for g in h5.walk_groups("/")
                      if _attr(g, "pandas_type") is not None]
            keys = {g._v_pathname.lstrip("/"): g for g in groups}
            if key is None:
                key = "df_with_missing" if "df_with_missing" in keys else (
                    next(iter(keys)) if len(keys) == 1 else None)
            key = None if key is None else key.lstrip("/")
            if key is None or key not in keys:
                raise InputError(f"HDF5 keys are {', '.join(sorted(keys)) or 'none'}",
                                 source=path, variable="key", fix="pass key=... naming the table")
            group = keys[key]
            kind = _text(_attr(group, "pandas_type"))
            if kind == "frame":
                return _read_fixed(tables, group, path)
            if kind == "frame_table":
                return _read_table(tables, group, path)
            raise InputError(f"HDF5 table {key!r} is a pandas {kind!r}, not a DataFrame",
                             source=path, variable="key", fix="give a DeepLabCut .h5 file")
    except InputError:
        raise
    except (UnsafePickle, _RefusingPickle.Refused) as exc:
        raise InputError(f"refusing pickled content ({exc})", source=path,
                         fix="export the predictions again with DeepLabCut") from None
    except Exception as exc:  # PyTables/HDF5 raise many types on a corrupt file  # noqa: BLE001
        detail = " ".join(str(exc).split())
        if "HDF5 error back trace" in detail or type(exc).__name__ == "HDF5ExtError":
            detail = "not an HDF5 file, or corrupt or truncated"
        raise InputError(f"cannot read HDF5 ({type(exc).__name__}: {detail[:200]})",
                         source=path, fix="give an uncorrupted DeepLabCut .h5 file") from None
