"""Typed config values: every option is checked against its dataclass field's annotation.

``check_fields(STLPlanner, {"lazy": "false"}, "method")`` raises ``method.lazy must be true or
false (got 'false')``: a string where a bool belongs, a float where an int belongs, or an
unknown key is an error naming the key, before anything runs. Ints are accepted for floats.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing


def _describe(tp) -> str:
    if tp is bool:
        return "true or false"
    if tp is int:
        return "an integer"
    if tp is float:
        return "a number"
    if tp is str:
        return "a string"
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        parts = [_describe(a) for a in args if a is not type(None)]
        return " or ".join(parts) + (" or null" if type(None) in args else "")
    if origin in (tuple, list):
        return "a list"
    if origin is typing.Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp))
    return getattr(tp, "__name__", str(tp))


def _fits(tp, v) -> bool:
    if tp is typing.Any:
        return True
    if tp is type(None):
        return v is None
    if tp is bool:
        return isinstance(v, bool)
    if tp is int:
        return isinstance(v, int) and not isinstance(v, bool)
    if tp is float:
        return isinstance(v, (int, float)) and not isinstance(v, bool)
    if tp is str:
        return isinstance(v, str)
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return any(_fits(a, v) for a in typing.get_args(tp))
    if origin in (tuple, list):
        return isinstance(v, (tuple, list))
    if origin is typing.Literal:
        return v in typing.get_args(tp)
    return True  # a type this module does not know: the class checks it itself


def check_fields(cls, spec: dict, prefix: str, error=ValueError) -> dict:
    """Check ``spec``'s keys and value types against dataclass ``cls``; returns ``spec`` (ints as floats)."""
    hints = typing.get_type_hints(cls)
    fields = {f.name for f in dataclasses.fields(cls) if f.init}
    out = {}
    for key, v in spec.items():
        if key not in fields:
            raise error(f"{prefix}.{key} is not an option of {cls.__name__} (got {v!r}; options: "
                        f"{', '.join(sorted(fields))})")
        tp = hints.get(key, typing.Any)
        if not _fits(tp, v):
            raise error(f"{prefix}.{key} must be {_describe(tp)} (got {v!r})")
        if tp is float and isinstance(v, int) and not isinstance(v, bool):
            if abs(v) > 2 ** 53:
                raise error(f"{prefix}.{key} must be a number of reasonable size (got {v!r})")
            v = float(v)
        if isinstance(v, float) and tp in (float, typing.Optional[float]) and math.isnan(v):
            raise error(f"{prefix}.{key} must be a number, not NaN")
        out[key] = v
    return out
