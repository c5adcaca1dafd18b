"""Options with their type and range stated once, where they are declared, and one checker for all of them.

A dataclass field states its range in its metadata::

    knot_dt: float = option(1.0, gt=0)          # method.knot_dt must be a finite number > 0 (got -1)
    lazy_rounds: int = option(5, ge=1)          # ... must be an integer >= 1 (got 0)
    c: float | None = option(None, gt=0)        # ... must be a finite number > 0 or null (got 0.0)
    mu_strategy: Literal["adaptive", "monotone"] = "adaptive"

``check_fields(cls, spec, prefix)`` checks a config mapping before the class is built (unknown
keys, types, ranges; ints become floats where a float belongs); ``check_instance(obj, prefix)``
checks a built instance (its ``__post_init__`` calls it, so the Python API gets the same
messages as the CLI). Every message names the key, what it must be, and the value given. A
float is always finite; a string is never a bool; an int is accepted for a float.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    """Bounds of a number: ``lo``/``hi`` (None: unbounded), each included unless ``*_open``."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False

    def holds(self, v: float) -> bool:
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        return not (self.hi is not None and (v >= self.hi if self.hi_open else v > self.hi))

    def text(self) -> str:
        if self.lo is not None and self.hi is not None:
            return f" in {'(' if self.lo_open else '['}{_num(self.lo)}, {_num(self.hi)}{')' if self.hi_open else ']'}"
        if self.lo is not None:
            return f" {'>' if self.lo_open else '>='} {_num(self.lo)}"
        if self.hi is not None:
            return f" {'<' if self.hi_open else '<='} {_num(self.hi)}"
        return ""


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e16 else f"{x:g}"


def option(default=dataclasses.MISSING, *, gt=None, ge=None, lt=None, le=None, default_factory=dataclasses.MISSING,
           **field_kw):
    """A dataclass field whose number must lie in the range given (``gt``/``ge`` below, ``lt``/``le`` above)."""
    if gt is not None and ge is not None or lt is not None and le is not None:
        raise TypeError("option: give one lower bound (gt or ge) and one upper bound (lt or le)")
    rng = Range(gt if gt is not None else ge, lt if lt is not None else le, gt is not None, lt is not None)
    return dataclasses.field(default=default, default_factory=default_factory,
                             metadata={"range": rng}, **field_kw)


def range_of(f: dataclasses.Field) -> Range:
    return f.metadata.get("range", Range())


def describe(tp, rng: Range = Range()) -> str:
    """What a value of type ``tp`` within ``rng`` is, in words: "a finite number > 0 or null"."""
    if tp is bool:
        return "true or false"
    if tp is int:
        return "an integer" + rng.text()
    if tp is float:
        return "a finite number" + rng.text()
    if tp is str:
        return "a string"
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        parts = [describe(a, rng) for a in args if a is not type(None)]
        return " or ".join(parts) + (" or null" if type(None) in args else "")
    if origin in (tuple, list):
        return "a list"
    if origin is typing.Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp))
    return getattr(tp, "__name__", str(tp))


def fits(tp, v, rng: Range = Range()) -> bool:
    """Whether ``v`` is a value of type ``tp`` within ``rng``."""
    if tp is typing.Any:
        return True
    if tp is type(None):
        return v is None
    if tp is bool:
        return isinstance(v, bool)
    if tp is int:
        return isinstance(v, int) and not isinstance(v, bool) and rng.holds(v)
    if tp is float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            return False
        return (isinstance(v, int) or math.isfinite(v)) and rng.holds(v)
    if tp is str:
        return isinstance(v, str)
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return any(fits(a, v, rng) for a in typing.get_args(tp))
    if origin in (tuple, list):
        return isinstance(v, (tuple, list))
    if origin is typing.Literal:
        return any(v == a and type(v) is type(a) for a in typing.get_args(tp))
    return True  # a type this module does not know: the class checks it itself


def check_value(key: str, tp, v, rng: Range = Range(), error=ValueError):
    """``v`` when it fits ``tp`` and ``rng`` (an int where a float belongs becomes a float), else ``error``."""
    if not fits(tp, v, rng):
        raise error(f"{key} must be {describe(tp, rng)} (got {v!r})")
    if isinstance(v, int) and not isinstance(v, bool) and _wants_float(tp):
        if abs(v) > 2**53:
            raise error(f"{key} must be a number of reasonable size (got {v!r})")
        v = float(v)
    return v


def _as_float(tp, v):
    """A config's int where a float belongs, as the float it stands for (so a message shows 0.0 for 0)."""
    if isinstance(v, int) and not isinstance(v, bool) and _wants_float(tp) and abs(v) <= 2**53:
        return float(v)
    return v


def _wants_float(tp) -> bool:
    if tp is float:
        return True
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args == [float]
    return False


def _key(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _fields(cls) -> dict[str, tuple[typing.Any, Range]]:
    hints = typing.get_type_hints(cls)
    return {f.name: (hints.get(f.name, typing.Any), range_of(f)) for f in dataclasses.fields(cls) if f.init}


def check_fields(cls, spec: dict, prefix: str, error=ValueError) -> dict:
    """Check ``spec``'s keys, types and ranges against dataclass ``cls``; returns ``spec`` (ints as floats)."""
    fields = _fields(cls)
    out = {}
    for key, v in spec.items():
        if key not in fields:
            raise error(f"{_key(prefix, key)} is not an option of {cls.__name__} (got {v!r}; options: "
                        f"{', '.join(sorted(fields))})")
        tp, rng = fields[key]
        out[key] = check_value(_key(prefix, key), tp, _as_float(tp, v), rng, error)
    return out


def check_instance(obj, prefix: str, error=ValueError) -> None:
    """Check every field of the dataclass instance ``obj`` against its type and range."""
    for key, (tp, rng) in _fields(type(obj)).items():
        check_value(_key(prefix, key), tp, getattr(obj, key), rng, error)
