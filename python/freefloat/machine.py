"""The machine a run was timed on (CPU model, cores, load), recorded beside every timing so
that a time can be read for what it is (docs/benchmarks.md: the load changes wall times)."""

from __future__ import annotations

import os
import platform
from pathlib import Path
from typing import Any


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def machine_info() -> dict[str, Any]:
    """``cpu``, ``cores`` (logical, usable by this process), ``load_1m/5m/15m`` (the 1, 5 and 15
    minute load averages; None where the OS has none), ``system`` and ``python``."""
    try:
        load: tuple[float | None, ...] = os.getloadavg()
    except (OSError, AttributeError):
        load = (None, None, None)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {"cpu": _cpu_model(), "cores": cores, "load_1m": load[0], "load_5m": load[1], "load_15m": load[2],
            "system": f"{platform.system()} {platform.release()}", "python": platform.python_version()}


def describe(info: dict[str, Any]) -> str:
    """One line: ``<cpu>, <n> cores, load 1.2 / 0.8 / 0.5 (1, 5, 15 min), Linux 6.1, Python 3.11``."""
    load = "/".join("–" if x is None else f"{x:.2f}" for x in (info.get("load_1m"), info.get("load_5m"), info.get("load_15m")))
    return (f"{info.get('cpu')}, {info.get('cores')} cores, load {load} (1, 5, 15 min average), "
            f"{info.get('system')}, Python {info.get('python')}")
