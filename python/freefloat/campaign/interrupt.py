"""Ctrl-C during a campaign, taken between runs.

A KeyboardInterrupt raised wherever the main thread happens to be can land inside Dask's client
code, which may swallow it (measured: a SIGINT sent while the client waited for results left the
campaign running to its end and exiting 0). So while a campaign runs, the first SIGINT only sets
a flag that the result loop reads after each stored run, and raises KeyboardInterrupt there (the
runs stored so far stay stored; a rerun resumes); a second SIGINT interrupts at once.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Callable


@contextmanager
def interrupt_between_runs() -> Iterator[Callable[[], None]]:
    """Yields ``check()``, which raises KeyboardInterrupt once a SIGINT arrived. Outside the
    main thread (no signal handler can be set there) Python's own handling stays, and ``check``
    never raises."""
    if threading.current_thread() is not threading.main_thread():
        yield lambda: None
        return
    asked: list[bool] = []
    previous = signal.getsignal(signal.SIGINT)

    def handler(signum: int, frame: FrameType | None) -> None:
        if asked:
            signal.default_int_handler(signum, frame)
        asked.append(True)

    def check() -> None:
        if asked:
            raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    try:
        yield check
    finally:
        signal.signal(signal.SIGINT, previous)
