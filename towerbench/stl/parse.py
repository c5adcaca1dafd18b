"""The mission language: text in scenario configs to a formula tree, and back (``str(formula)``).

Grammar (whitespace is free; ``&`` binds tighter than ``|``; ``U`` tighter than ``&``)::

    formula  := conj ('|' conj)*
    conj     := until ('&' until)*
    until    := unary ('U' interval unary)?
    unary    := '!' unary | ('G' | 'F') interval '(' formula ')' | atom | '(' formula ')'
    atom     := ('in' | 'out') '(' REGION [',' DRONE] ')'
              | 'safe' '(' DRONE ')'                      # in(workspace) & out(every obstacle)
              | 'dist' '(' DRONE ',' DRONE ')' '>=' number
    interval := '[' number ',' number ']'                  # seconds
    number   := arithmetic (+ - * / and parentheses) of NUMBER and the scenario's names
                T, Ts, delta_min, dwell_s                  # e.g. F[2*T/3, T], dist(d1, d2) >= delta_min
    DRONE    := 'd1' | 'd2' | ...                          # 1-based

``in(tr1)`` without a drone means the drone the region belongs to (a target's cluster drone,
a home's drone). Errors carry ``line:column`` and the reason, e.g. ``1:18: expected ')'``,
``1:4: unknown region 'tr9'``, ``1:2: interval [5, 0] is reversed``.
"""

from __future__ import annotations

import contextlib
import math
import re
from dataclasses import dataclass, field
from typing import Callable

from towerbench.stl.formula import Formula, Not, Until, conjunction, inside, outside, separated
from towerbench.stl.formula import And, Or, G, F

_TOKEN = re.compile(r"\s*(?:(?P<num>\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>>=|[()\[\],&|!+*/-]))")


MAX_DEPTH = 100  # nesting of (), !, G and F: every semantics walks the tree recursively


class MissionSyntaxError(ValueError):
    """A mission text that does not parse; the message starts with line:column."""


@dataclass
class Tok:
    kind: str
    text: str
    pos: int


@dataclass
class Names:
    """What names in a mission resolve to: regions (name -> (A, b, owner drone or None)), drones, obstacles."""

    regions: dict
    n_drones: int
    obstacles: list
    workspace: str = "workspace"
    Ts: float | None = None  # when given, intervals must lie on this grid ...
    T: float | None = None  # ... and end inside this horizon
    # names a number may be written with, in intervals and distances: T, Ts, delta_min, dwell_s
    constants: dict = field(default_factory=dict)


def _tokens(text: str) -> list[Tok]:
    out, i = [], 0
    while i < len(text):
        if text[i:].strip() == "":
            break
        m = _TOKEN.match(text, i)
        if not m or m.end() == i:
            j = i + len(text[i:]) - len(text[i:].lstrip())
            raise MissionSyntaxError(f"{_where(text, j)}: unexpected character {text[j]!r}")
        kind = m.lastgroup
        start = m.start(kind)
        out.append(Tok(kind, m.group(kind), start))
        i = m.end()
    out.append(Tok("end", "", len(text)))
    return out


def _where(text: str, pos: int) -> str:
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return f"{line}:{col}"


class _Parser:
    def __init__(self, text: str, names: Names):
        self.text, self.names = text, names
        self.toks = _tokens(text)
        self.i = 0
        self.depth = 0

    # helpers ---------------------------------------------------------------------------------
    @property
    def tok(self) -> Tok:
        return self.toks[self.i]

    def err(self, msg: str, tok: Tok | None = None):
        t = tok or self.tok
        raise MissionSyntaxError(f"{_where(self.text, t.pos)}: {msg}")

    def expect(self, text: str) -> Tok:
        if self.tok.text != text:
            got = "end of text" if self.tok.kind == "end" else repr(self.tok.text)
            self.err(f"expected {text!r}, got {got}")
        t = self.tok
        self.i += 1
        return t

    def number(self) -> float:
        """expr := term (('+' | '-') term)*; term := factor (('*' | '/') factor)*;
        factor := NUMBER | T | Ts | delta_min | dwell_s | '(' expr ')' | '-' factor."""
        at = self.tok
        v = self._term()
        while self.tok.text in ("+", "-"):
            op = self.tok.text
            self.i += 1
            w = self._term()
            v = v + w if op == "+" else v - w
        if not math.isfinite(v):
            self.err(f"number is not finite ({v})", at)
        return v

    def _term(self) -> float:
        v = self._factor()
        while self.tok.text in ("*", "/"):
            op = self.tok.text
            self.i += 1
            at = self.tok
            w = self._factor()
            if op == "/" and w == 0:
                self.err("division by zero", at)
            v = v * w if op == "*" else v / w
        return v

    def _factor(self) -> float:
        t = self.tok
        if t.kind == "num":
            self.i += 1
            return float(t.text)
        if t.kind == "name" and t.text in self.names.constants:
            self.i += 1
            return float(self.names.constants[t.text])
        if t.text == "-":
            self.i += 1
            return -self._factor()
        if t.text == "(":
            with self._nested():
                self.i += 1
                v = self.number()
                self.expect(")")
                return v
        names = ", ".join(sorted(self.names.constants))
        self.err(f"expected a number{' or ' + names if names else ''}, got "
                 f"{'end of text' if t.kind == 'end' else repr(t.text)}")

    # grammar ---------------------------------------------------------------------------------
    def parse(self) -> Formula:
        if self.tok.kind == "end":
            self.err("empty mission")
        f = self.formula()
        if self.tok.kind != "end":
            self.err(f"unexpected {self.tok.text!r} after a complete formula")
        return f

    def formula(self) -> Formula:
        parts = [self.conj()]
        while self.tok.text == "|":
            self.i += 1
            parts.append(self.conj())
        return parts[0] if len(parts) == 1 else Or(*parts)

    def conj(self) -> Formula:
        parts = [self.until()]
        while self.tok.text == "&":
            self.i += 1
            parts.append(self.until())
        return parts[0] if len(parts) == 1 else And(*parts)

    def until(self) -> Formula:
        left = self.unary()
        if self.tok.text == "U":
            at = self.tok
            self.i += 1
            a, b = self.interval(at)
            return Until(left, self.unary(), a, b)
        return left

    def interval(self, at: Tok) -> tuple[float, float]:
        self.expect("[")
        a = self.number()
        self.expect(",")
        b = self.number()
        self.expect("]")
        if a < 0:
            self.err(f"interval [{a:g}, {b:g}] starts before 0", at)
        if a > b:
            self.err(f"interval [{a:g}, {b:g}] is reversed", at)
        T, Ts = self.names.T, self.names.Ts
        if T is not None and b > T + 1e-9:
            self.err(f"interval [{a:g}, {b:g}] goes past the horizon T = {T:g} s", at)
        if Ts is not None:
            for v in (a, b):
                if abs(round(v / Ts) * Ts - v) > 1e-6 * max(1.0, abs(v)):
                    self.err(f"interval [{a:g}, {b:g}] is off the Ts = {Ts:g} s grid", at)
        return a, b

    @contextlib.contextmanager
    def _nested(self):
        """One level deeper: ``()``, ``!``, ``G`` and ``F`` in formulas, ``()`` in numbers."""
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                self.err(f"formula nested deeper than {MAX_DEPTH} levels")
            yield
        finally:
            self.depth -= 1

    def unary(self) -> Formula:
        with self._nested():
            return self._unary()

    def _unary(self) -> Formula:
        t = self.tok
        if t.text == "!":
            self.i += 1
            return Not(self.unary())
        if t.text in ("G", "F") and self.toks[self.i + 1].text == "[":
            self.i += 1
            a, b = self.interval(t)
            self.expect("(")
            body = self.formula()
            self.expect(")")
            return (G if t.text == "G" else F)(body, a, b)
        if t.text == "(":
            self.i += 1
            f = self.formula()
            self.expect(")")
            return f
        if t.kind == "name":
            return self.atom()
        self.err("expected a formula" if t.kind != "end" else "expected a formula, got end of text")

    def drone(self) -> int:
        t = self.tok
        m = re.fullmatch(r"d([0-9]+)", t.text) if t.kind == "name" else None
        if not m:
            self.err(f"expected a drone (d1, d2, ...), got {t.text!r}")
        k = int(m.group(1))
        if not 1 <= k <= self.names.n_drones:
            self.err(f"unknown drone {t.text!r} (the scenario has d1..d{self.names.n_drones})")
        self.i += 1
        return k - 1

    def atom(self) -> Formula:
        t = self.tok
        self.i += 1
        if t.text in ("in", "out"):
            self.expect("(")
            rt = self.tok
            if rt.kind != "name":
                self.err(f"expected a region name, got {rt.text!r}")
            if rt.text not in self.names.regions:
                self.err(f"unknown region {rt.text!r}", rt)
            self.i += 1
            A, b, owner = self.names.regions[rt.text]
            if self.tok.text == ",":
                self.i += 1
                d = self.drone()
            elif owner is None:
                self.err(f"{t.text}({rt.text}) needs a drone: write {t.text}({rt.text}, d1)", rt)
            else:
                d = owner - 1
            self.expect(")")
            return (inside if t.text == "in" else outside)(rt.text, A, b, d)
        if t.text == "safe":
            self.expect("(")
            d = self.drone()
            self.expect(")")
            ws = self.names.regions[self.names.workspace]
            parts = [inside(self.names.workspace, ws[0], ws[1], d)]
            parts += [outside(o, *self.names.regions[o][:2], d) for o in self.names.obstacles]
            return conjunction(parts)
        if t.text == "dist":
            self.expect("(")
            i = self.drone()
            self.expect(",")
            j = self.drone()
            self.expect(")")
            self.expect(">=")
            at = self.tok
            dmin = self.number()
            if i == j:
                self.err(f"dist needs two different drones (got d{i + 1} twice)", at)
            if dmin <= 0:
                self.err(f"distance must be > 0 (got {dmin:g})", at)
            return separated(i, j, dmin)
        self.err(f"unknown name {t.text!r} (expected in, out, safe, dist, G, F, !, or '(')", t)


def parse_mission(text: str, names: Names) -> Formula:
    """Parse mission text; raises MissionSyntaxError with line:column and the reason."""
    if not isinstance(text, str):
        raise MissionSyntaxError(f"1:1: mission must be text (got {type(text).__name__})")
    return _Parser(text, names).parse()


def parse_parts(parts: dict, names: Names, on_error: Callable[[str, str], Exception]) -> list[Formula]:
    """Parse named conjuncts {name: text}; errors are re-raised through ``on_error(name, message)``."""
    out = []
    for name, text in parts.items():
        try:
            out.append(parse_mission(text, names).named(str(name)))
        except MissionSyntaxError as e:
            raise on_error(str(name), str(e)) from None
    return out
