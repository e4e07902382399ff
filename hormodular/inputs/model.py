"""Plain data in, a typed model out: the pydantic base model, field types and the one adapter.

Every input format is an :class:`InputModel` (unknown keys refused) whose fields use the
types below, so a boolean never passes for a number and NaN/infinity never pass at all.
:func:`validate` runs the model and turns every :class:`pydantic.ValidationError` of a
file into one error of the caller's class, naming each bad field by its dotted path
(``tabs.width_mm``, ``horns[1].arm_length_mm``) and suggesting the closest known key
for a misspelt one.
"""

from __future__ import annotations

import difflib
import functools
import types
import typing
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, TypeVar

from pydantic import (
    AllowInfNan,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    StringConstraints,
    TypeAdapter,
    ValidationError,
)
from pydantic import Strict as _Strict

from hormodular.errors import HormodularError

M = TypeVar("M")

#: A finite number (an integer is accepted; a boolean, a string, NaN or infinity is not).
Number = Annotated[float, _Strict(), AllowInfNan(False)]
#: A number > 0.
Positive = Annotated[float, _Strict(), AllowInfNan(False), Field(gt=0)]
#: A number >= 0.
NonNegative = Annotated[float, _Strict(), AllowInfNan(False), Field(ge=0)]
#: A whole number (a boolean or 2.0 is not one).
Integer = Annotated[int, _Strict()]
#: True or false, written as such.
Flag = Annotated[bool, _Strict()]
#: A non-empty string, stripped of surrounding white space.
Text = Annotated[str, _Strict(), StringConstraints(strip_whitespace=True, min_length=1)]


def _scalar_text(value: Any) -> Any:
    """A number or date written unquoted in YAML, as text; other values unchanged."""
    if isinstance(value, bool) or value is None or isinstance(value, dict | list):
        return value
    return str(value)


#: A non-empty string; an unquoted YAML number or date is taken as its text (``year: 2014``).
ScalarText = Annotated[str, BeforeValidator(_scalar_text), StringConstraints(min_length=1)]
#: Like :data:`ScalarText`, but may be empty.
FreeText = Annotated[str, BeforeValidator(_scalar_text)]


def _number_text(value: Any) -> Any:
    """Text that holds a number (``" 90 "``) as that number; anything else unchanged."""
    if not isinstance(value, str):
        return value
    try:
        number = float(value.strip())
    except ValueError:
        raise ValueError(f"expected a number, got {_short(value)}") from None
    return int(number) if number.is_integer() and abs(number) < 2**53 else number


#: Put last in ``Annotated[Number, Field(...), FromText]``: the number may also be written
#: as text (XML element text, a table header, a form field). Last, so the constraints
#: before it stay in the JSON Schema.
FromText = BeforeValidator(_number_text)


class InputModel(BaseModel):
    """Base of every input format: frozen, unknown keys refused."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


def _short(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _dotted(loc: Sequence[int | str]) -> str:
    """``("horns", 1, "arm_length_mm")`` -> ``horns[1].arm_length_mm``."""
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


def _unwrap(annotation: Any) -> Any:
    """The type inside ``Annotated[...]`` and ``X | None``."""
    while True:
        origin = typing.get_origin(annotation)
        if origin is Annotated:
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            members = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(members) != 1:
                return annotation
            annotation = members[0]
        else:
            return annotation


def _model_at(model: type[BaseModel], loc: Sequence[int | str]) -> type[BaseModel] | None:
    """The model class that validates the value at ``loc`` (None when it is not a model)."""
    current: Any = model
    for part in loc:
        current = _unwrap(current)
        if isinstance(current, type) and issubclass(current, BaseModel):
            field = _field_by_key(current, part)
            if field is None:
                return None
            current = field.annotation
            continue
        origin = typing.get_origin(current)
        args = typing.get_args(current)
        if origin in (list, tuple, Sequence) and args:
            current = args[0]
        elif origin in (dict, Mapping) and len(args) == 2:
            current = args[1]
        else:
            return None
    current = _unwrap(current)
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def _field_by_key(model: type[BaseModel], key: int | str) -> Any:
    for name, field in model.model_fields.items():
        if key in (name, field.alias):
            return field
    return None


def _keys(model: type[BaseModel]) -> list[str]:
    return sorted(field.alias or name for name, field in model.model_fields.items())


def _context(error: Any, key: str) -> Any:
    return (error.get("ctx") or {}).get(key)


def _field_at(model: type, loc: Sequence[int | str]) -> Any:
    """The pydantic field that validates the value at ``loc`` (None if not a model field)."""
    parent = _model_at(model, loc[:-1]) if loc else None
    return _field_by_key(parent, loc[-1]) if parent is not None else None


def _is_integer_field(field: Any) -> bool:
    """True when ``field`` (a pydantic field or None) holds an ``int``."""
    return field is not None and _unwrap(field.annotation) is int


def _range_of(field: Any) -> tuple[Any, Any] | None:
    """``(low, high)`` of a field bounded inclusively on both sides (``ge``, ``le``)."""
    if field is None:
        return None
    low = next((m.ge for m in field.metadata if getattr(m, "ge", None) is not None), None)
    high = next((m.le for m in field.metadata if getattr(m, "le", None) is not None), None)
    return None if low is None or high is None else (low, high)


def _number(value: Any) -> Any:
    """A float bound that is whole as an ``int`` (``4.0`` reads "4")."""
    return int(value) if isinstance(value, float) and value.is_integer() else value


def _problem(error: Any, *, integer: bool = False, bounded: tuple[Any, Any] | None = None) -> str:
    """Our wording of one pydantic error (pydantic's own for the rare others).

    Args:
        integer: the field holds an integer (a bound then reads "an integer ≥ 4").
        bounded: ``(low, high)`` of a field bounded on both sides: a bound error then
            names the whole range ("must be between 0 and 1").
    """
    kind = error["type"]
    value = error.get("input")
    got = f", got {_short(value)}"
    words = {
        "missing": "missing field",
        "float_type": f"must be a number{got}",
        "float_parsing": f"must be a number{got}",
        "finite_number": f"must be finite{got}",
        "int_type": f"must be a whole number{got}",
        "int_parsing": f"must be a whole number{got}",
        "int_from_float": f"must be a whole number{got}",
        "bool_type": f"must be true or false{got}",
        "bool_parsing": f"must be true or false{got}",
        "string_type": f"must be a string{got}",
        "string_too_short": f"must be a non-empty string{got}",
        "model_type": "must be a mapping of fields",
        "model_attributes_type": "must be a mapping of fields",
        "dict_type": f"must be a mapping{got}",
        "list_type": f"must be a list{got}",
        "tuple_type": f"must be a list{got}",
        "date_type": f"must be an ISO date (YYYY-MM-DD){got}",
        "date_from_datetime_parsing": f"must be an ISO date (YYYY-MM-DD){got}",
        "date_parsing": f"must be an ISO date (YYYY-MM-DD){got}",
    }
    if kind in words:
        return words[kind]
    bounds = {"greater_than": ("gt", ">"), "greater_than_equal": ("ge", "≥")}
    bounds |= {"less_than": ("lt", "<"), "less_than_equal": ("le", "≤")}
    if kind in ("greater_than_equal", "less_than_equal") and bounded is not None:
        low, high = (_number(v) for v in bounded)
        return f"must be {'an integer ' if integer else ''}between {low} and {high}{got}"
    if kind in bounds:
        key, phrase = bounds[kind]
        limit = _number(_context(error, key))
        if limit == 0 and key in ("gt", "ge"):
            return f"must be {'positive' if key == 'gt' else 'zero or positive'}{got}"
        return f"must be {'an integer ' if integer else ''}{phrase} {limit}{got}"
    if kind == "too_short":
        least = _context(error, "min_length")
        return "must not be empty" if least == 1 else f"needs at least {least} entries"
    if kind == "too_long":
        return f"at most {_context(error, 'max_length')} entries{got}"
    if kind == "literal_error":
        return f"must be one of {_context(error, 'expected')}{got}"
    if kind == "enum":
        return f"must be one of {_context(error, 'expected')}{got}"
    if kind in ("value_error", "assertion_error"):
        cause = _context(error, "error")
        return str(cause) if cause is not None else error["msg"]
    return f"{error['msg'][:1].lower()}{error['msg'][1:]}{got}"


def problems_of(exc: ValidationError, model: type) -> list[tuple[str, str]]:
    """``(dotted field, problem)`` of every error, unknown keys with a did-you-mean.

    A misspelt key (``widht_mm``) and the required field it was meant to be
    (``width_mm``, reported missing) become one problem naming both.
    """
    errors = exc.errors(include_url=False)
    missing = {tuple(e["loc"]) for e in errors if e["type"] == "missing"}
    merged: set[tuple[int | str, ...]] = set()
    found: list[tuple[str, str]] = []
    for error in errors:
        loc = tuple(error["loc"])
        if error["type"] != "extra_forbidden":
            continue
        parent = _model_at(model, loc[:-1])
        known = _keys(parent) if parent is not None else []
        guess = difflib.get_close_matches(str(loc[-1]), known, n=1, cutoff=0.6)
        if not guess:
            hint = f" (known: {', '.join(known)})" if known else ""
            found.append((_dotted(loc), f"unknown field{hint}"))
        elif (*loc[:-1], guess[0]) in missing:
            merged.add((*loc[:-1], guess[0]))
            found.append((_dotted(loc), f"unknown field; did you mean {guess[0]}? (it is missing)"))
        else:
            found.append((_dotted(loc), f"unknown field; did you mean {guess[0]}?"))
    for error in errors:
        loc = tuple(error["loc"])
        if error["type"] == "extra_forbidden" or loc in merged:
            continue
        field = _field_at(model, loc)
        problem = _problem(error, integer=_is_integer_field(field), bounded=_range_of(field))
        found.append((_dotted(loc), problem))
    order = {field: index for index, field in enumerate(_dotted(tuple(e["loc"])) for e in errors)}
    return sorted(found, key=lambda item: order.get(item[0], 0))


def raise_problems(
    problems: Sequence[tuple[str, str]], *, source: str | None, error: type[HormodularError]
) -> None:
    """Raise every problem of a file at once (one field: that field); nothing when empty."""
    if not problems:
        return
    if len(problems) == 1:
        field, problem = problems[0]
        raise error(problem, source=source, field=field or None)
    listed = "; ".join(f"{field}: {problem}" if field else problem for field, problem in problems)
    raise error(f"{len(problems)} problems: {listed}", source=source)


@functools.lru_cache(maxsize=64)
def _adapter(model: Any) -> TypeAdapter[Any]:
    return TypeAdapter(model)


def validate(
    model: type[M],
    data: Any,
    *,
    source: str,
    error: type[HormodularError],
    context: dict[str, Any] | None = None,
) -> M:
    """``data`` validated as ``model`` (an :class:`InputModel`, or a dataclass whose fields
    declare their constraints with ``Annotated``).

    Raises:
        error: every bad field of ``data`` at once (see :func:`problems_of`); a top level
            that is not a mapping is named as such.
    """
    if not isinstance(data, Mapping):
        what = "an empty file" if data is None else f"a {type(data).__name__}"
        raise error(f"the file must hold a mapping of fields, got {what}", source=source)
    try:
        if issubclass(model, BaseModel):
            return model.model_validate(data, context=context)
        cls: type = model  # the cache key: the class itself
        validated: M = _adapter(cls).validate_python(data, context=context)
        return validated
    except ValidationError as exc:
        raise_problems(problems_of(exc, model), source=source, error=error)
        raise  # unreachable: a ValidationError always has at least one error
