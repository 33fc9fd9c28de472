"""Coefficients of a patched term: expressions over constants, coefficient tables,
inputs and ``t`` (never a state), kept as text a patch's ``realises`` can carry.

A coefficient is *constant* (a pot realises it) or *time-varying* (``varies``: a
multiplying DAC realises it, its table written at every data update point).  Values
come from evaluating the text with the problem's expression evaluator.  Arithmetic keeps the text readable: numbers fold, ``1·c`` is ``c``,
parentheses only where precedence needs them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: precedence of a coefficient's text: 3 atom (name, number, call), 2 product, 1 sum
ATOM, PRODUCT, SUM = 3, 2, 1


def number_text(v: float) -> str:
    """The shortest text that reads back as ``v`` (``2.0`` → ``2``)."""
    if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


@dataclass(frozen=True)
class Coef:
    text: str
    varies: bool = False         # depends on t (a table, an input, a function of time)
    prec: int = ATOM

    @staticmethod
    def number(v: float) -> "Coef":
        v = float(v)
        return Coef(number_text(v), False, ATOM if v >= 0 else PRODUCT)

    @property
    def is_number(self) -> bool:
        try:
            float(self.text)
        except ValueError:
            return False
        return True

    def wrapped(self, prec: int) -> str:
        return self.text if self.prec >= prec else f"({self.text})"

    def __neg__(self) -> "Coef":
        if self.is_number:
            return Coef.number(-float(self.text))
        if self.text.startswith("-") and self.prec == PRODUCT and _balanced(self.text[1:]):
            rest = self.text[1:]
            return Coef(rest, self.varies, ATOM if _is_atom(rest) else PRODUCT)
        return Coef("-" + self.wrapped(PRODUCT), self.varies, PRODUCT)

    def __add__(self, other: "Coef") -> "Coef":
        if self.is_number and other.is_number:
            return Coef.number(float(self.text) + float(other.text))
        if self.is_number and float(self.text) == 0:
            return other
        if other.is_number and float(other.text) == 0:
            return self
        value = self.varies or other.varies
        if other.text.startswith("-"):
            return Coef(f"{self.text} - {(-other).wrapped(PRODUCT)}", value, SUM)
        return Coef(f"{self.text} + {other.text}", value, SUM)

    def __sub__(self, other: "Coef") -> "Coef":
        return self + (-other)

    def __mul__(self, other: "Coef") -> "Coef":
        if other.is_number and not self.is_number:
            return other * self
        if self.is_number and other.is_number:
            return Coef.number(float(self.text) * float(other.text))
        for a, b in ((self, other), (other, self)):
            if a.is_number:
                v = float(a.text)
                if v == 1:
                    return b
                if v == -1:
                    return -b
                if v == 0:
                    return Coef.number(0.0)
        value = self.varies or other.varies
        if self.text.startswith("-") and not self.is_number:
            return -((-self) * other)
        if other.text.startswith("-") and not other.is_number:
            return -(self * (-other))
        return Coef(f"{self.wrapped(PRODUCT)}*{other.wrapped(PRODUCT)}", value, PRODUCT)

    def __truediv__(self, other: "Coef") -> "Coef":
        if other.is_number and float(other.text) != 0:
            return self * Coef.number(1.0 / float(other.text)) if self.is_number else \
                Coef(f"{self.wrapped(PRODUCT)}/{other.wrapped(ATOM)}", self.varies, PRODUCT)
        value = self.varies or other.varies
        return Coef(f"{self.wrapped(PRODUCT)}/{other.wrapped(ATOM)}", value, PRODUCT)

    def power(self, n: float) -> "Coef":
        if self.is_number and float(self.text) >= 0:
            return Coef.number(float(self.text) ** n)
        return Coef(f"{self.wrapped(ATOM)}**{number_text(n) if n >= 0 else f'({number_text(n)})'}",
                    self.varies, ATOM)


def call(fname: str, args: list[Coef]) -> Coef:
    """``fname(args)`` of time-only arguments (a time-varying or constant coefficient)."""
    text = f"{fname}({', '.join(a.text for a in args)})"
    return Coef(text, any(a.varies for a in args), ATOM)


def _balanced(text: str) -> bool:
    depth = 0
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if depth < 0:
            return False
    return depth == 0


def _is_atom(text: str) -> bool:
    import re
    return bool(re.match(r"^[A-Za-z_][A-Za-z0-9_]*$|^[0-9.]+(e[-+]?[0-9]+)?$", text)) or (
        text.startswith("(") and text.endswith(")") and _balanced(text[1:-1]))
