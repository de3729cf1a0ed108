"""Independent locomotion jobs (fit starts, ensemble members) run in worker processes."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

J = TypeVar("J")
R = TypeVar("R")


def map_jobs(func: Callable[[J], R], jobs: Sequence[J], workers: int) -> list[R]:
    """``[func(job) for job in jobs]``, in *workers* forked processes when that can help.

    The result, in the order of *jobs*, does not depend on *workers*; one worker or one job
    runs in this process.
    """
    if workers <= 1 or len(jobs) <= 1:
        return [func(job) for job in jobs]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        return list(pool.map(func, jobs))
