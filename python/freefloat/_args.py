"""Strict checks of keyword arguments: numbers are numbers, booleans are booleans.

``float("7")`` and ``bool("off")`` would silently turn a string into a number or ``True``; the
API never coerces. Python numbers and numpy scalars (``np.float32(2)``, ``np.int64(3)``,
``np.bool_(True)``) are accepted wherever a number (boolean) is; a ``bool`` is not a number and a
number is not a ``bool``. Errors are :class:`freefloat.OptionTypeError` /
:class:`freefloat.InvalidParameterError` naming the argument, the value and what is allowed.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from freefloat.errors import InvalidParameterError, OptionTypeError


def _type_error(name: str, value: Any, allowed: str) -> OptionTypeError:
    return OptionTypeError(f"invalid type for `{name}`: {value!r} ({type(value).__name__}); allowed: {allowed}")


def real(name: str, value: Any, *, finite: bool = True) -> float:
    """``value`` as a float: a Python or numpy real number (not a bool, not a string)."""
    # Fast path for a plain float: the ABC checks below cost microseconds, a sizeable part of
    # a fast plan's call (issue 16, docs/benchmarks.md "Python call overhead").
    if type(value) is float:
        if finite and not math.isfinite(value):
            raise InvalidParameterError(f"invalid value for `{name}`: {value}; allowed: a finite number")
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise _type_error(name, value, "a number")
    x = float(value)
    if finite and not math.isfinite(x):
        raise InvalidParameterError(f"invalid value for `{name}`: {x}; allowed: a finite number")
    return x


def integer(name: str, value: Any, minimum: int, maximum: int) -> int:
    """``value`` as an int in ``[minimum, maximum]``: a Python or numpy integer (not a bool)."""
    if type(value) is int and minimum <= value <= maximum:  # fast path (see `real`)
        return value
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise _type_error(name, value, f"an integer from {minimum} to {maximum}")
    n = int(value)
    if not minimum <= n <= maximum:
        raise InvalidParameterError(f"invalid value for `{name}`: {n}; allowed: an integer from {minimum} to {maximum}")
    return n


def boolean(name: str, value: Any) -> bool:
    """``value`` as a bool: ``True``/``False`` or a numpy bool (not 0/1, not "yes")."""
    if not isinstance(value, (bool, np.bool_)):
        raise _type_error(name, value, "true or false")
    return bool(value)


def option(name: str, value: Any) -> bool | int | float | str:
    """A planner option value with numpy scalars made plain (the core checks the rest)."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def real_array(name: str, value: Any) -> np.ndarray:
    """``value`` as a float64 array: only numbers (Python or numpy; no strings, no booleans)."""
    a = np.asarray(value)
    if a.dtype.kind not in "iuf":
        if a.dtype.kind == "O" and a.size and all(
                isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_)) for x in a.ravel()):
            return np.asarray(a, dtype=np.float64)
        raise OptionTypeError(f"invalid type for `{name}`: {value!r}; allowed: numbers (an array of floats)")
    return np.asarray(a, dtype=np.float64)
