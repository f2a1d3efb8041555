"""The core's defaults of every optional capture-scenario key (a leaf module: the planner, the
figures and the report read it without importing each other)."""

from __future__ import annotations

import functools
import json
from typing import Any

from freefloat import _core


@functools.cache
def _defaults_json() -> str:
    return _core.capture_defaults()


def capture_defaults() -> dict[str, Any]:
    """Every optional key of a capture scenario at the value the core uses when it is left out
    (the core's own defaults, not a copy; docs/capture-pipeline.md's table is tested against
    them). ``tracking.corner_radius_m`` maps each ``optimization.policy`` to its default."""
    return json.loads(_defaults_json())
