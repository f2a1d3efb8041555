"""Strict JSON for every file freefloat writes (docs/errors.md, "JSON outputs").

Python's ``json`` writes ``NaN`` and ``Infinity`` by default, which no strict JSON parser reads.
Every JSON output goes through :func:`strict_json`: a non-finite number (no obstacle in reach,
no solution yet, an undefined ratio) becomes ``null``, numpy scalars and arrays become numbers
and lists, and ``allow_nan=False`` guarantees nothing else slips through.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def to_strict(value: Any) -> Any:
    """``value`` with non-finite floats replaced by ``None`` and numpy types made plain."""
    if isinstance(value, dict):
        return {str(k): to_strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_strict(v) for v in value]
    if isinstance(value, np.ndarray):
        return [to_strict(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        return f if math.isfinite(f) else None
    return value


def strict_json(value: Any, indent: int | None = 2) -> str:
    """Strict JSON text of ``value`` (see the module doc), ending with a newline."""
    import json

    return json.dumps(to_strict(value), indent=indent, allow_nan=False) + "\n"
