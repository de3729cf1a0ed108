"""The dask.distributed client the ensembles and footprint builds run on (SPEC §9).

:func:`dask_client` connects to a scheduler or starts a quiet LocalCluster of processes on
127.0.0.1 (no dashboard), Ctrl-C safe while it starts; pass the client it yields to
:func:`~featherstar.dispersal.run_ensemble` (``scheduler=``) or
:func:`~featherstar.dispersal.connectivity` (``client=``).
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Iterator
from typing import TYPE_CHECKING

from ..errors import InputError
from ..io import critical_section

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["dask_client"]


@contextlib.contextmanager
def _quiet_distributed(level: int | None = None) -> Iterator[None]:
    """Keep dask.distributed's INFO chatter and its shutdown tracebacks off the user's screen.

    distributed sets its own loggers to INFO when it is imported, and a library elsewhere
    (pyTMD) may have given the root logger a handler; the ``distributed`` loggers (only
    these: never the root logger) are set to ERROR while the cluster lives, then restored.
    """
    import logging

    level = logging.ERROR if level is None else level
    names = ["distributed", "distributed.scheduler", "distributed.nanny", "distributed.worker",
             "distributed.core", "distributed.batched", "distributed.http.proxy",
             "distributed.comm", "distributed.client"]
    names += [n for n in logging.root.manager.loggerDict if n.startswith("distributed.")]
    saved = {n: logging.getLogger(n).level for n in dict.fromkeys(names)}
    for n in saved:
        logging.getLogger(n).setLevel(level)
    try:
        yield
    finally:
        for n, lvl in saved.items():
            logging.getLogger(n).setLevel(lvl)


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | Client | None = None
                ) -> Iterator[Client]:
    """A distributed Client: connected to *scheduler*, or on a new LocalCluster (closed after).

    Parameters
    ----------
    workers : int, optional
        Worker processes of the new LocalCluster (2), one thread each.
    scheduler : str or distributed.Client, optional
        Address of an existing scheduler (``tcp://host:8786``), or a Client (yielded as it
        is, not closed).

    Yields
    ------
    distributed.Client

    The LocalCluster has no dashboard, and its scheduler's HTTP endpoint listens on a free
    port of 127.0.0.1 only (never the dashboard's 8787); its logs are silenced.
    """
    import logging

    from distributed import Client, LocalCluster

    if scheduler is not None and not isinstance(scheduler, str):  # an existing Client
        yield scheduler
        return
    if scheduler:
        if not re.match(r"^(tcp|tls|inproc|ucx|ws|wss)://[^\s/]+(:\d+)?$", scheduler):
            raise InputError(f"not a scheduler address: {scheduler!r}", source="--scheduler",
                             fix="give e.g. tcp://host:8786")
        try:
            with _quiet_distributed():
                client = Client(scheduler, timeout=5)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the dask scheduler at {scheduler} "
                             f"({type(exc).__name__})", source="--scheduler",
                             fix="start it (dask scheduler) or leave out --scheduler to use a "
                             "local cluster") from None
        with client:
            yield client
        return
    with _quiet_distributed(), contextlib.ExitStack() as stack:
        # a half-started cluster cannot be closed (distributed's atexit hook then fails with
        # tracebacks): a Ctrl-C waits until it is up, then closes it; its workers ignore
        # SIGINT (worker_setup), so that they end when it is closed, quietly
        with critical_section(), _sigint_blocked():
            cluster = stack.enter_context(LocalCluster(
                n_workers=int(workers or 2), threads_per_worker=1, processes=True,
                host="127.0.0.1", dashboard_address="127.0.0.1:0",
                scheduler_kwargs={"dashboard": False}, silence_logs=logging.ERROR,
                preload=["featherstar.dispersal.worker_setup"]))
            client = stack.enter_context(Client(cluster))
        yield client


@contextlib.contextmanager
def _sigint_blocked() -> Iterator[None]:
    """Block SIGINT in this thread, and so in every thread and process started meanwhile.

    The threads of a LocalCluster and its worker processes inherit the signal mask of the
    thread that starts them: started inside this block they never receive the Ctrl-C that a
    terminal sends to the whole process group (a worker killed while starting made the
    cluster fail with "Nanny failed to start" and tracebacks). This thread gets the pending
    SIGINT when the block ends. multiprocessing's resource tracker, which unblocks SIGINT in
    the thread that first starts it, is started before.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)
