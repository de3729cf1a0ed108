"""Safe outputs: checked before the work starts, locked while it runs, written then swapped.

The rules every command follows:

* **check first** — :class:`Outputs` checks every output path before any work starts (a folder
  where a file is expected, an unwritable or missing parent, an output that is one of the
  inputs, a wrong suffix) and raises one :class:`~featherstar.errors.InputError`;
* **lock** — while a command runs it holds a lock file ``.<name>.lock`` next to each target
  (:func:`output_lock`, ``fcntl.flock``: released by the kernel when the process ends, even on
  SIGKILL, so a stale lock file never blocks); a second run writing the same target is refused
  with a clear message;
* **write, then swap** — :func:`atomic_path` writes into a temporary file next to the target
  and renames it onto the target on success; inside an :class:`Outputs` block the rename of
  the registered outputs is deferred until the whole command succeeded, so a failing map or
  figure step leaves every earlier output untouched;
* **never delete what we did not create** — only our own temporaries
  (``.<name>.part-<8 random characters><suffix>``, left by a killed run) are removed, and only
  while holding the target's lock.
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import json
import math
import os
import re
import tempfile
import threading
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Literal

from ._typing import PathLike
from .errors import InputError

#: Locks held by this process: resolved target -> [file descriptor, depth].
_HELD: dict = {}
_HELD_GUARD = threading.Lock()
#: The :class:`Outputs` block in force (deferred renames), if any.
_CURRENT: contextvars.ContextVar[Outputs | None] = contextvars.ContextVar(
    "featherstar_outputs", default=None
)


def _key(path: PathLike) -> Path:
    return Path(os.path.abspath(Path(path).expanduser()))


#: Ctrl-C state of this process: SIGINTs seen during the command, the depth of the critical
#: sections in force and whether one of them holds back an interrupt.
_SIGINT = {"seen": False, "depth": 0, "pending": False}


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _defer_sigint(signum: int, frame: object) -> None:
    _SIGINT["seen"] = True
    if _SIGINT["depth"] > 0:
        _SIGINT["pending"] = True  # raised when the critical section ends
        return
    raise KeyboardInterrupt


@contextlib.contextmanager
def critical_section() -> Iterator[None]:
    """Hold back Ctrl-C while the block runs; raise it (KeyboardInterrupt) when it ends.

    The NetCDF/HDF5 libraries are not interrupt-safe: a KeyboardInterrupt that lands while
    xarray holds its HDF5 lock leaves the lock taken, and the ``close`` in xarray's own
    ``finally`` then waits for it forever (the hang of issue 17). Every write of
    :func:`atomic_path` and every NetCDF read of a run runs in such a section: a Ctrl-C lets
    the short I/O finish, then stops the command; the temporary file is removed, nothing is
    replaced. Outside the main thread (signals are delivered there only) this does nothing.
    """
    import signal

    if not _main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if _SIGINT["depth"] == 0:
        _SIGINT["pending"] = False
        signal.signal(signal.SIGINT, _defer_sigint)
    _SIGINT["depth"] += 1
    try:
        yield
    finally:
        _SIGINT["depth"] -= 1
        if _SIGINT["depth"] == 0:
            signal.signal(signal.SIGINT, previous)
    if _SIGINT["depth"] == 0 and _SIGINT["pending"]:
        _SIGINT["pending"] = False
        _SIGINT["seen"] = False  # delivered now, as it would have been without the section
        raise KeyboardInterrupt


@contextlib.contextmanager
def interrupts_noticed() -> Iterator[None]:
    """Run a command so that no Ctrl-C is ever lost.

    A KeyboardInterrupt can be swallowed by library code (raised inside a ``__del__`` or a
    callback, it is only printed as "Exception ignored"); the command then went on and ended
    with exit 0. Inside this block every SIGINT is also recorded, no output is swapped in
    after one (:func:`check_interrupted` in :func:`atomic_path` and :meth:`Outputs.commit`),
    and a block that ends normally after one raises KeyboardInterrupt.
    """
    import signal

    if not _main_thread() or _SIGINT.get("command"):
        yield
        return
    import sys

    previous = signal.getsignal(signal.SIGINT)
    hook = sys.unraisablehook

    # the swallowed Ctrl-C: recorded, not printed
    def unraisable(info: sys.UnraisableHookArgs) -> None:
        if not isinstance(getattr(info, "exc_value", None), KeyboardInterrupt):
            hook(info)

    _SIGINT.update(seen=False, pending=False, command=True)
    signal.signal(signal.SIGINT, _defer_sigint)
    sys.unraisablehook = unraisable
    try:
        yield
        check_interrupted()
    finally:
        signal.signal(signal.SIGINT, previous)
        sys.unraisablehook = hook
        _SIGINT.update(command=False)


def check_interrupted() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C reached this command (even one swallowed since)."""
    if _SIGINT["seen"]:
        _SIGINT["seen"] = False
        raise KeyboardInterrupt


def _case_insensitive(folder: Path) -> bool:
    """Whether the existing *folder* lies on a case-insensitive file system (macOS, Windows)."""
    for part in (folder, *folder.parents):
        if part.name != part.name.swapcase():
            other = part.with_name(part.name.swapcase())
            try:
                return os.path.samefile(part, other)
            except OSError:
                return False
    return False


def _real(path: PathLike) -> tuple[Path, bool]:
    """*path* with symlinks and ``..`` resolved, and whether its folder ignores case."""
    real = Path(os.path.realpath(_key(path)))
    parent = real.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    return real, _case_insensitive(parent)


def same_file(a: PathLike, b: PathLike) -> bool:
    """Whether the paths *a* and *b* name one file (or folder).

    Symbolic links and ``..`` are resolved, the case of the names is ignored on a
    case-insensitive file system, and two existing names of one file (hard links) are the
    same file.
    """
    (ra, ia), (rb, ib) = _real(a), _real(b)
    if ra == rb or ((ia or ib) and str(ra).casefold() == str(rb).casefold()):
        return True
    try:
        return os.path.samefile(ra, rb)
    except OSError:
        return False


def check_not_an_input(path: PathLike, inputs: Mapping[str, PathLike | None],
                       option: str | None = None) -> None:
    """Refuse the output *path* when it is one of the *inputs* (``{option: path}``).

    The one rule that no command writes onto a file it reads: :class:`Outputs` applies it to
    every declared output, and :func:`atomic_path` to every file written inside an
    :class:`Outputs` block (sidecars included).

    Raises
    ------
    InputError
        *path* is (by :func:`same_file`) one of the inputs.
    """
    for opt, inp in inputs.items():
        if inp is not None and same_file(path, inp):
            raise InputError(f"{path} is also the input {opt}", source=option,
                             fix=f"write {option or 'the output'} to another file; the input "
                             "would be destroyed")


def lock_path(path: PathLike) -> Path:
    """The lock file of *path*: ``.<name>.lock`` in the same folder."""
    path = _key(path)
    return path.with_name(f".{path.name}.lock")


@contextlib.contextmanager
def output_lock(path: PathLike, *, option: str | None = None) -> Iterator[Path]:
    """Hold the exclusive lock of the output *path* (re-entrant within one process).

    Parameters
    ----------
    path : str or Path
        Output file or folder.
    option : str, optional
        Command-line option that named it (for the message).

    Raises
    ------
    InputError
        Another process holds the lock.
    """
    import fcntl

    target = _key(path)
    with _HELD_GUARD:
        held = _HELD.get(target)
        if held is not None:
            held[1] += 1
    if held is not None:
        try:
            yield target
        finally:
            with _HELD_GUARD:
                held[1] -= 1
        return
    lock = lock_path(target)
    created = []  # folders made for the lock file: removed again if still empty at the end
    parent = lock.parent
    while not parent.exists():
        created.append(parent)
        parent = parent.parent
    lock.parent.mkdir(parents=True, exist_ok=True)
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                raise
            try:
                owner = lock.read_text().strip() or "?"
            except OSError:
                owner = "?"
            for folder in created:
                with contextlib.suppress(OSError):
                    folder.rmdir()
            raise InputError(f"another featherstar run (pid {owner}) is writing {target}",
                             source=option, fix="wait until it has finished, or write "
                             "elsewhere") from None
        try:  # the file may have been removed by its previous owner in between: retry
            same = os.path.samestat(os.fstat(fd), os.stat(lock))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    os.ftruncate(fd, 0)
    os.write(fd, str(os.getpid()).encode())
    with _HELD_GUARD:
        _HELD[target] = [fd, 1]
    try:
        remove_stale_temporaries(target)
        yield target
    finally:
        with _HELD_GUARD:
            _HELD[target][1] -= 1
            last = _HELD[target][1] == 0
            if last:
                del _HELD[target]
        if last:
            with contextlib.suppress(OSError):
                lock.unlink()
            os.close(fd)
            for folder in created:  # innermost first; only empty ones go
                try:
                    folder.rmdir()
                except OSError:
                    break


def remove_stale_temporaries(path: PathLike) -> list[Path]:
    """Remove the temporaries of *path* that a killed run left (call with its lock held).

    Only names of the form ``.<name>.part-<8 characters of mkstemp><suffix>`` are removed:
    files that :func:`atomic_path` created, never anything else.
    """
    path = _key(path)
    if not path.parent.is_dir():
        return []
    pattern = re.compile(rf"^\.{re.escape(path.name)}\.part-[a-z0-9_]{{8}}(\.[A-Za-z0-9]+)?$")
    removed = []
    for entry in path.parent.iterdir():
        if pattern.match(entry.name) and entry.is_file() and not entry.is_symlink():
            with contextlib.suppress(OSError):
                entry.unlink()
                removed.append(entry)
    return removed


@contextlib.contextmanager
def atomic_path(path: PathLike, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to *path*; rename it onto *path* on success.

    Nothing is left behind when the block raises: the temporary file is removed. The target's
    lock (:func:`output_lock`) is held meanwhile. Inside an :class:`Outputs` block that
    registered *path*, the rename happens when the block ends successfully.
    """
    path = Path(path)
    outputs = _CURRENT.get()
    if outputs is not None:
        check_not_an_input(path, outputs._inputs)
    path.parent.mkdir(parents=True, exist_ok=True)
    with output_lock(path):
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{path.name}.part-", suffix=suffix or path.suffix or ".tmp",
            dir=path.parent
        )
        os.close(fd)
        tmp = Path(tmp_name)
        umask = os.umask(0)
        os.umask(umask)
        staged = False
        try:
            try:
                with critical_section():
                    yield tmp
            except Exception as exc:
                if not isinstance(exc, InputError) and _disk_full(path.parent, tmp):
                    raise InputError(f"the disk filled up while writing {path} "
                                     f"({type(exc).__name__}: {exc})", source=path,
                                     fix="free disk space or write elsewhere, then run "
                                     "again; nothing was replaced") from None
                raise
            if tmp.exists():
                os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual mode
            check_interrupted()  # a Ctrl-C swallowed during the write: replace nothing
            if outputs is not None and outputs.defers(path):
                outputs._stage(tmp, path)
                staged = True
            else:
                os.replace(tmp, path)
        finally:
            if not staged and tmp.exists():
                tmp.unlink()


def _disk_full(folder: Path, tmp: Path) -> bool:
    """Whether a failed write into *folder* is explained by a full file system."""
    import shutil

    try:
        free = shutil.disk_usage(folder).free
        written = tmp.stat().st_size if tmp.exists() else 0
    except OSError:
        return False
    return free < max(1 << 20, written // 10)


def _check_writable_target(path: Path, option: str | None, kind: str) -> None:
    if path.exists():
        if kind == "file" and path.is_dir():
            raise InputError(f"{path} is a folder", source=option,
                             fix="give a file name, e.g. inside that folder")
        if kind == "folder" and not path.is_dir():
            raise InputError(f"{path} is a file, not a folder", source=option,
                             fix="give a folder name")
        if kind == "file" and not path.is_file():
            raise InputError(f"{path} is not a regular file", source=option,
                             fix="give a file name")
        if not os.access(path, os.W_OK):
            raise InputError(f"{path} is not writable", source=option,
                             fix="check the permissions or choose another path")
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{parent} is a file, not a folder", source=option,
                         fix="choose an output path whose folders are folders")
    try:  # a real probe: os.access says yes to root even on a read-only file system
        fd, probe = tempfile.mkstemp(prefix=".featherstar-probe-", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"cannot write in {parent} ({exc.strerror or exc})", source=option,
                         fix="check the permissions or choose another folder") from None


class Outputs:
    """All outputs of one command: checked now, locked in the block, swapped in at its end.

    Parameters
    ----------
    inputs : dict, optional
        ``{option: path}`` of the command's inputs; an output equal to one is refused (it
        would destroy the input).

    Examples
    --------
    >>> with Outputs({"--env": env}) as outs:          # doctest: +SKIP
    ...     outs.file(out, "--out", suffixes=(".nc",))
    ...     write_run(run, out)                          # renamed onto out at the end
    """

    def __init__(self, inputs: Mapping[str, PathLike | None] | None = None) -> None:
        self._inputs = {opt: _key(p) for opt, p in (inputs or {}).items() if p is not None}
        self._files: dict[Path, str] = {}
        self._locks: dict[Path, str] = {}
        self._deferred_folders: list[Path] = []
        self._staged: list[tuple[Path, Path]] = []
        self._stack: contextlib.ExitStack | None = None
        self._token: contextvars.Token[Outputs | None] | None = None

    # -- declaring -------------------------------------------------------------------------
    def _not_an_input(self, path: Path, option: str) -> None:
        check_not_an_input(path, self._inputs, option)
        for other, opt in {**self._files, **self._locks}.items():
            if same_file(other, path) and opt != option:
                raise InputError(f"{path} is also given as {opt}", source=option,
                                 fix="give each output its own path")

    def file(self, path: PathLike, option: str, *, suffixes: Sequence[str] | None = None,
             defer: bool = True) -> Path:
        """Check the output file *path* (and lock it inside the block); returns it.

        Parameters
        ----------
        path : str or Path
            Output file.
        option : str
            Option or argument that named it (for messages).
        suffixes : sequence of str, optional
            Accepted suffixes (lower case, with the dot).
        defer : bool, optional
            Rename the finished file onto *path* only when the block succeeds (True), or as
            soon as it is written (False: files reread or resumed during the run).
        """
        path = Path(path)
        key = _key(path)
        self._not_an_input(key, option)
        _check_writable_target(key, option, "file")
        if suffixes is not None and path.suffix.lower() not in suffixes:
            raise InputError(f"{path} must end in {' or '.join(suffixes)}", source=option,
                             fix=f"pass e.g. {option} out{suffixes[0]}")
        (self._files if defer else self._locks)[key] = option
        if self._stack is not None:
            self._stack.enter_context(output_lock(key, option=option))
        return path

    def folder(self, path: PathLike, option: str, *, defer: bool = False) -> Path:
        """Check the output folder *path* and lock it inside the block; returns it.

        Parameters
        ----------
        path : str or Path
            Output folder.
        option : str
            Option or argument that named it (for messages).
        defer : bool, optional
            Hold back every file written into the folder (through :func:`atomic_path`) until
            the block succeeds, so that a failure half-way replaces none of them (True); or
            let each file land as soon as it is written (False: resumable runs).
        """
        path = Path(path)
        key = _key(path)
        _check_writable_target(key, option, "folder")
        for opt, inp in self._inputs.items():
            if same_file(inp, key):
                raise InputError(f"{path} is also the input {opt}", source=option,
                                 fix=f"write {option} to another folder")
        self._locks[key] = option
        if defer:
            self._deferred_folders.append(key)
        if self._stack is not None:
            self._stack.enter_context(output_lock(key, option=option))
        return path

    def defers(self, path: PathLike) -> bool:
        """Whether the rename of *path* waits for the end of the block.

        True for a file declared with ``file(defer=True)`` and for any file inside a folder
        declared with ``folder(defer=True)``.
        """
        key = _key(path)
        return key in self._files or any(key.is_relative_to(f) for f in self._deferred_folders)

    def _stage(self, tmp: Path, path: Path) -> None:
        key = _key(path)
        for i, (old, target) in enumerate(self._staged):
            if target == key:  # written twice: keep the newer file
                with contextlib.suppress(OSError):
                    old.unlink()
                del self._staged[i]
                break
        self._staged.append((tmp, key))

    # -- the block -------------------------------------------------------------------------
    def __enter__(self) -> Outputs:
        self._stack = contextlib.ExitStack().__enter__()
        try:
            for key, opt in {**self._files, **self._locks}.items():
                self._stack.enter_context(output_lock(key, option=opt))
        except BaseException:
            self._stack.close()
            raise
        self._token = _CURRENT.set(self)
        return self

    def commit(self) -> None:
        """Rename every finished output onto its target (called at the end of the block)."""
        check_interrupted()
        while self._staged:
            tmp, target = self._staged.pop(0)
            os.replace(tmp, target)

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> Literal[False]:
        assert self._token is not None and self._stack is not None  # set by __enter__
        try:
            _CURRENT.reset(self._token)
            if exc_type is None:
                self.commit()
        finally:
            for tmp, _ in self._staged:
                with contextlib.suppress(OSError):
                    tmp.unlink()
            self._staged.clear()
            self._stack.close()
        return False


def write_text_atomic(path: PathLike, text: str) -> Path:
    """Write *text* to *path* atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def jsonable(obj: object) -> object:
    """Make *obj* JSON-serialisable: NumPy scalars and arrays to Python, NaN/inf to None."""
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def write_json_atomic(path: PathLike, obj: object) -> Path:
    """Write *obj* as pretty JSON to *path* atomically (NaN written as null)."""
    return write_text_atomic(path, json.dumps(jsonable(obj), indent=2) + "\n")
