"""Independent output jobs (figures, the GIF, CSV files) run in forked worker processes, their
results handed back in the order the jobs were given.

Drawing a figure is pure Python (matplotlib holds the GIL), so threads cannot share the work;
forked processes can, and they inherit everything a job reads (the plan, the scenario, an
imported matplotlib) without pickling it. Only the jobs' results travel back: the paths
written. Each job is the same function with the same inputs either way, so the files are the
same bytes in parallel and in series (tests/test_capture.py checks it).

With ``workers <= 1``, where ``fork`` does not exist, or for a single job, the jobs run in the
calling process, in order. The core's batch functions, which use a thread pool, run in the
calling thread of a forked child (crates/freefloat/src/model/batch.rs), so a child never waits
for threads its parent started.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

T = TypeVar("T")

#: The jobs of the pool being run, read by the forked workers by index (set before the fork).
_JOBS: Sequence[Callable[[], Any]] = ()


def _run(i: int) -> Any:
    return _JOBS[i]()


def default_workers() -> int:
    """The cores this process may run on (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_ordered(jobs: Sequence[Callable[[], T]], workers: int, costs: Sequence[float] | None = None) -> Iterator[T]:
    """Runs ``jobs`` on up to ``workers`` forked processes and yields their results in the order
    of ``jobs`` (each as soon as it and the ones before it are done). ``costs`` (one estimate per
    job, any unit) starts the costliest first, so that the last to finish is a short one."""
    global _JOBS
    n = min(workers, len(jobs))
    if n <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        for job in jobs:
            yield job()
        return
    order = sorted(range(len(jobs)), key=lambda i: -costs[i]) if costs is not None else list(range(len(jobs)))
    previous, _JOBS = _JOBS, jobs
    try:
        with ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("fork")) as pool:
            # With `fork`, the pool starts every worker at the first submit, before anything else
            # runs: the workers see `_JOBS` as set here.
            futures = {i: pool.submit(_run, i) for i in order}
            for i in range(len(jobs)):
                yield futures[i].result()
    finally:
        _JOBS = previous
