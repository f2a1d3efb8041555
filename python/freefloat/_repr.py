"""Short reprs for the result dataclasses: arrays as their shape, long collections as their
length, so that a result typed at the REPL prints one line, not its whole tree."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

#: Collections longer than this are shown by their length.
MAX_ITEMS = 4


def brief(value: Any) -> str:
    """One value, shortened: arrays by shape and dtype, dataclasses by :func:`compact`."""
    if isinstance(value, np.ndarray):
        return f"array{value.shape}" if value.dtype == np.float64 else f"array{value.shape} {value.dtype}"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return compact(value)
    if isinstance(value, dict):
        return repr(value) if len(value) <= MAX_ITEMS and all(np.isscalar(v) or v is None for v in value.values()) else f"{{{len(value)} keys}}"
    if isinstance(value, (list, tuple)):
        return repr(value) if len(value) <= MAX_ITEMS and all(np.isscalar(v) for v in value) else f"[{len(value)} items]"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def compact(obj: Any) -> str:
    """``Name(field=value, ...)`` with every value :func:`brief`."""
    fields = ", ".join(f"{f.name}={brief(getattr(obj, f.name))}" for f in dataclasses.fields(obj) if f.repr)
    return f"{type(obj).__name__}({fields})"
