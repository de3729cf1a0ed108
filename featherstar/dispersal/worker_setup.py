"""Set-up of the dask worker processes of a local cluster (a dask preload module).

A Ctrl-C in a terminal goes to the whole process group, the worker processes of the
LocalCluster included: each died printing its own KeyboardInterrupt traceback and the nanny
tried to restart it while the client was closing the cluster (seconds of shutdown, tracebacks
on the screen). The workers ignore SIGINT instead; the client, which receives it too, stops
the run and closes the cluster, which ends them.
"""

from __future__ import annotations

import signal
import threading


def dask_setup(worker: object) -> None:
    """Make this worker process ignore SIGINT (called by dask when the worker starts)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
