"""Loading TOML files into pydantic v2 models, with errors that name the file, key path and value.

Every file format of freefloat (scenarios, robots) is a pydantic model with ``extra="forbid"``;
:func:`load_model` reads the file and turns the first validation problem into a
:class:`freefloat.ScenarioError`, so a misspelled key or a bad value is reported as
``file: `obstacles[2].radius` = -1.0: Input should be greater than 0``.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Any, TypeVar

import pydantic

from freefloat.errors import ScenarioError

M = TypeVar("M", bound=pydantic.BaseModel)


def _finite(v: float) -> float:
    if not math.isfinite(v):
        raise ValueError("must be a finite number")
    return v


# Strict scalars: a string is never turned into a number or a boolean ("14", "yes", "off" are
# errors), a boolean is not a number, a number is not a boolean; an integer is a valid float.
# Containers stay lax so that TOML arrays (lists) fill tuple fields.
#: A float (or integer) field.
Float = Annotated[float, pydantic.Strict()]
#: An integer field (not a bool, not a float, not a string).
Int = Annotated[int, pydantic.Strict()]
#: A boolean field (``true``/``false`` only).
Bool = Annotated[bool, pydantic.Strict()]
#: A string field (not a number).
Str = Annotated[str, pydantic.Strict()]

#: A float field that rejects NaN and ±inf (TOML spells them ``nan`` and ``inf``).
Finite = Annotated[float, pydantic.Strict(), pydantic.AfterValidator(_finite)]


class _ModelMeta(type(pydantic.BaseModel)):  # type: ignore[misc]
    """Built from Python (``ff.Rect(min=..., max=...)``), a bad value is a freefloat error naming
    the class and the key, like a bad value in a file. Only direct calls go through here;
    pydantic's own validation of nested models does not (a custom ``__init__`` would)."""

    def __call__(cls, *args: Any, **kwargs: Any) -> Any:
        try:
            return super().__call__(*args, **kwargs)
        except pydantic.ValidationError as err:
            raise _scenario_error(cls, kwargs, err, cls.__name__) from None


class StrictModel(pydantic.BaseModel, metaclass=_ModelMeta):
    """Base of every file model: unknown keys are errors; fields use the strict scalars above
    (:data:`Float`, :data:`Int`, :data:`Bool`, :data:`Str`, :data:`Finite`), so values are not
    coerced from strings."""

    model_config = pydantic.ConfigDict(extra="forbid", strict=False, frozen=True)


def key_path(loc: tuple[int | str, ...]) -> str:
    """Formats a pydantic error location as a TOML key path: ``obstacles[2].radius``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "<root>"


def _value_at(data: Any, loc: tuple[int | str, ...]) -> Any:
    """The raw value at ``loc`` in the parsed document, or ``<missing>`` when absent."""
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return "<missing>"
    return data


def validate(model: type[M], data: dict[str, Any], file: str) -> M:
    """Validates an already parsed document; ``file`` is used in the error message only."""
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as err:
        raise _scenario_error(model, data, err, file) from None


def _scenario_error(model: type[pydantic.BaseModel], data: Any, err: pydantic.ValidationError, file: str) -> ScenarioError:
    """The first problem of ``err`` as a :class:`ScenarioError` naming ``file``, the key path and the value."""
    # A misspelled key shows up twice (extra key + missing field): report the spelling first.
    errors = sorted(err.errors(), key=lambda e: e["type"] != "extra_forbidden")
    first = errors[0]
    # pydantic appends the union member / tag name to the location; drop non-key parts.
    loc = tuple(p for p in first["loc"] if isinstance(p, int) or p in _keys_along(data, first["loc"]))
    problem = first["msg"]
    if first["type"] == "extra_forbidden":
        allowed = ", ".join(sorted(_fields_at(model, loc[:-1])))
        problem = f"unknown key; allowed keys here: {allowed}"
    return ScenarioError(file, key_path(loc), _value_at(data, loc), problem)


def _fields_at(model: type[pydantic.BaseModel], loc: tuple[int | str, ...]) -> list[str]:
    """Field names of the (sub)model reached by following ``loc`` from ``model``."""
    current: Any = model
    for part in loc:
        if isinstance(part, int):
            continue
        field = current.model_fields.get(part) if hasattr(current, "model_fields") else None
        if field is None:
            return []
        current = _model_in(field.annotation)
    return list(current.model_fields) if hasattr(current, "model_fields") else []


def _model_in(annotation: Any) -> Any:
    """The pydantic model inside ``list[Model]``, ``Model | None``, ... (first one found)."""
    if isinstance(annotation, type) and issubclass(annotation, pydantic.BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


def _keys_along(data: Any, loc: tuple[int | str, ...]) -> set[str]:
    """The string keys that really exist (or are being reported missing) along ``loc``."""
    keys: set[str] = set()
    for i, part in enumerate(loc):
        if isinstance(part, int):
            if isinstance(data, list) and 0 <= part < len(data):
                data = data[part]
            continue
        if isinstance(data, dict):
            # A discriminated union puts the tag ("circle") into the location: it is not a key
            # of the document, so skip it and stay at the same table. The last part may be a
            # key reported missing.
            if part in data:
                keys.add(part)
                data = data[part]
            elif i == len(loc) - 1:
                keys.add(part)
    return keys


def load_model(model: type[M], path: str | Path) -> M:
    """Reads the TOML file at ``path`` and validates it against ``model``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise ScenarioError(str(path), "<file>", str(path), f"cannot be read: {err.strerror}") from None
    except UnicodeDecodeError as err:
        raise ScenarioError(str(path), "<file>", str(path),
                            f"is not UTF-8 text (byte {err.object[err.start]:#04x} at offset {err.start}); TOML files are UTF-8") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(str(path), "<file>", str(path), f"is not valid TOML: {err}") from None
    return validate(model, data, str(path))
