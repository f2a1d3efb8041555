"""Progress of the CLI's long runs, on stderr: a bar on a terminal, otherwise (a pipe, a log, CI)
one line per update at most every :data:`LINE_INTERVAL_S` seconds and a last line when done, so a
piped run is never silent for long. ``freefloat --quiet`` shows none; ``--verbose`` prints every
step as its own line with its time.

>>> with Progress("planning", total=300) as p:  # doctest: +SKIP
...     for seed in range(300):
...         run(seed)
...         p.advance(f"rrt seed {seed}")

A single long call without steps (one plan) uses :meth:`Progress.step` without a total: the bar
is a spinner, and off a terminal a background thread prints "still ..." lines (the core releases
the GIL while it plans).
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Any, TextIO

#: Seconds between two one-line updates off a terminal.
LINE_INTERVAL_S = 5.0
#: Off a terminal, a run shorter than this that printed no update prints no closing line either.
QUIET_BELOW_S = 1.0

QUIET, NORMAL, VERBOSE = 0, 1, 2
_verbosity = NORMAL


def set_verbosity(level: int) -> None:
    """Set by the ``--quiet`` / ``--verbose`` options of the ``freefloat`` command."""
    global _verbosity
    _verbosity = level


def verbosity() -> int:
    return _verbosity


class Progress:
    """Progress of one task of ``total`` steps (None: unknown), see the module docstring."""

    def __init__(self, what: str, total: int | None = None, *, stream: TextIO | None = None,
                 interval_s: float = LINE_INTERVAL_S, terminal: bool | None = None) -> None:
        self.what, self.total, self.done = what, total, 0
        self.label = ""
        self.stream = stream if stream is not None else sys.stderr
        self.interval_s = interval_s
        self.terminal = self.stream.isatty() if terminal is None else terminal
        self._bar: Any = None
        self._task: Any = None
        self._t0 = self._last_line = self._last_step = 0.0
        self._stop = threading.Event()
        self._heartbeat: threading.Thread | None = None
        self._lock = threading.Lock()
        self._printed = False
        self._open_step = False  # a step() whose verbose line (with its time) is not printed yet

    # ---- lifecycle ----

    def __enter__(self) -> Progress:
        self._t0 = self._last_line = self._last_step = time.perf_counter()
        if _verbosity == QUIET:
            return self
        if self.terminal and _verbosity == NORMAL:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, SpinnerColumn, TextColumn, TimeElapsedColumn
            from rich.progress import Progress as Bar

            columns = [SpinnerColumn(), TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn()]
            if self.total is not None:
                columns.insert(3, MofNCompleteColumn())
            self._bar = Bar(*columns, console=Console(file=self.stream), transient=True)
            self._bar.start()
            self._task = self._bar.add_task(self.what, total=self.total)
        else:
            self._heartbeat = threading.Thread(target=self._beat, daemon=True)
            self._heartbeat.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close(failed=exc[0] is not None)

    def close(self, failed: bool = False) -> None:
        """Stops the bar / the heartbeat; off a terminal prints the closing line."""
        self._stop.set()
        if _verbosity == VERBOSE and self._open_step:
            self._line(f"{self.what}: {self.label} ({time.perf_counter() - self._last_step:.2f} s)")
            self._open_step = False
        if self._heartbeat is not None:
            self._heartbeat.join()
            self._heartbeat = None
            elapsed = time.perf_counter() - self._t0
            # A run under a second that printed nothing stays silent (a 2D plan, a small file).
            if not failed and (elapsed >= QUIET_BELOW_S or self._printed):
                self._line(f"{self.what}: done{self._count()} in {elapsed:.1f} s")
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    # ---- updates ----

    def step(self, label: str) -> None:
        """A new step begins (the previous one, if any, is done)."""
        now = time.perf_counter()
        if _verbosity == VERBOSE and self._open_step:
            self._line(f"{self.what}: {self.label} ({now - self._last_step:.2f} s)")
        self.label, self._last_step, self._open_step = label, now, bool(label)
        if self._bar is not None:
            self._bar.update(self._task, description=f"{self.what}: {label}" if label else self.what)

    def advance(self, label: str = "", n: int = 1) -> None:
        """``n`` steps are done; ``label`` names the last one."""
        with self._lock:
            self.done += n
        if _verbosity == VERBOSE and label:
            self._line(f"{self.what}: {label}{self._count()}")
        if self._bar is not None:
            self._bar.update(self._task, advance=n, description=f"{self.what}: {label}" if label else self.what)
        elif self._heartbeat is not None and time.perf_counter() - self._last_line >= self.interval_s:
            self._line(self._status(label))
        self.label = label if label else self.label

    # ---- off a terminal ----

    def _count(self) -> str:
        if self.total is None:
            return ""
        return f" {self.done}/{self.total}"

    def _status(self, label: str = "") -> str:
        parts = [f"{self.done}/{self.total} ({100 * self.done / self.total:.0f} %)"] if self.total else []
        elapsed = time.perf_counter() - self._t0
        parts.append(f"{elapsed:.1f} s elapsed" if elapsed < 10 else f"{elapsed:.0f} s elapsed")
        if label or self.label:
            parts.append(label or self.label)
        return f"{self.what}: {', '.join(parts)}"

    def _beat(self) -> None:
        while not self._stop.wait(self.interval_s / 5):
            if time.perf_counter() - self._last_line >= self.interval_s:
                self._line(self._status())

    def _line(self, text: str) -> None:
        with self._lock:
            self._last_line = time.perf_counter()
            self._printed = True
            print(text, file=self.stream, flush=True)
