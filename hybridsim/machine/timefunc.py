"""``function`` sources: a safe expression of problem time compiled into the kernels.

The expression is parsed and whitelisted by :func:`hybridsim.expressions.parse` (the one
parser of the project, names limited to ``t``), then lowered here into a postfix program
— a list of ``(op, argument)`` — from which both the straight-line code (numba or C, one
infix expression with every operation in the same order) and the table-driven kernel's
op codes are written.  Nothing is ``eval``-ed and no Python is called from a kernel; the
numbers of the expression are compiled in (changing the expression is re-wiring), while
``scale`` and the table's values are data in ``p``.

Functions: ``sin cos tan exp log sqrt atan atan2 abs sign min max limit``, polynomials
(``**`` with an integer exponent is a product), comparisons, ``step ramp pulse pulses``
(see :mod:`hybridsim.expressions`) and ``table(u)``: the element's own table, linear or
cubic (piecewise cubic Hermite, slopes of the parabola through each point and its
neighbours: third-order accurate), constant beyond its ends.
"""
from __future__ import annotations

import ast
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ExpressionError, PatchError
from ..expressions import parse

if TYPE_CHECKING:
    from .patchboard import Component

#: Op codes of the postfix program (the table kernel's interpreter uses the same numbers).
OPS = {name: i for i, name in enumerate([
    "const", "t", "neg", "add", "sub", "mul", "div", "pow", "powi", "sin", "cos", "tan", "exp",
    "log", "sqrt", "atan", "atan2", "abs", "sign", "min", "max", "limit", "gt", "ge", "lt", "le",
    "step", "ramp", "pulse3", "pulse", "pulses", "table"])}
_UNARY = {"sin", "cos", "tan", "exp", "log", "sqrt", "atan", "abs", "sign"}
_CALLS = _UNARY | {"atan2", "min", "max", "limit", "step", "ramp", "pulse", "pulses", "table"}
_BINOP = {ast.Add: "add", ast.Sub: "sub", ast.Mult: "mul", ast.Div: "div", ast.Pow: "pow"}
_CMP = {ast.Gt: "gt", ast.GtE: "ge", ast.Lt: "lt", ast.LtE: "le"}
#: Largest integer exponent written as a product.
MAX_POWI = 16

Program = list[tuple[str, float]]


def compile_function(comp: "Component", file: str | None = None, place: str | None = None) -> Program:
    """The postfix program of a ``function`` component's expression (raises on bad input)."""
    text = comp.spec.get("expr", "table(t)")
    has_table = "time" in comp.tables

    def own(u):  # only for validation and the Python evaluation; the kernels read p
        return np.interp(u, comp.tables["time"], comp.tables["values"])

    try:
        expr = parse(text, known={"t"}, own_table=own if has_table else None, file=file,
                     place=place, what=f"'expr' of function '{comp.id}'")
    except ExpressionError as exc:
        raise PatchError(exc.message if hasattr(exc, "message") else str(exc), file=file, place=place,
                         expected="an expression of t: numbers, + - * / **, and "
                         + ", ".join(sorted(_CALLS))) from None
    prog: Program = []

    def fail(msg: str) -> PatchError:
        return PatchError(f"'expr' of function '{comp.id}': {msg}", file=file, place=place,
                          expected="an expression of t with " + ", ".join(sorted(_CALLS - {"table"}))
                          + (", table(u)" if has_table else ""))

    def walk(n: ast.AST) -> None:
        if isinstance(n, ast.Constant):
            prog.append(("const", float(n.value)))
        elif isinstance(n, ast.Name):
            prog.append(("t", 0.0))
        elif isinstance(n, ast.UnaryOp):
            walk(n.operand)
            if isinstance(n.op, ast.USub):
                prog.append(("neg", 0.0))
        elif isinstance(n, ast.BinOp):
            walk(n.left)
            e = n.right
            if (isinstance(n.op, ast.Pow) and isinstance(e, ast.Constant) and float(e.value).is_integer()
                    and 0 <= e.value <= MAX_POWI):
                prog.append(("powi", float(e.value)))
                return
            walk(e)
            prog.append((_BINOP[type(n.op)], 0.0))
        elif isinstance(n, ast.Compare):
            walk(n.left)
            walk(n.comparators[0])
            prog.append((_CMP[type(n.ops[0])], 0.0))
        elif isinstance(n, ast.Call):
            name = n.func.id
            if name not in _CALLS:
                raise fail(f"{name}() has memory or modes and is not available in a function source")
            for a in n.args:
                walk(a)
            if name == "pulse" and len(n.args) == 3:
                name = "pulse3"
            prog.append((name, 0.0))
        else:  # pragma: no cover - parse() admits nothing else
            raise fail(f"'{ast.unparse(n)}' is not allowed")

    walk(expr.node)
    return prog


def encode(prog: Program) -> tuple[np.ndarray, np.ndarray]:
    """Op codes and constants of ``prog`` for the table-driven kernel."""
    return (np.array([OPS[op] for op, _ in prog], dtype=np.int64),
            np.array([a for _, a in prog], dtype=float))


class _Spell:
    """How one language writes the calls (Python for numba, or C)."""

    def __init__(self, c: bool) -> None:
        self.c = c

    def fn(self, name: str, args: list[str]) -> str:
        if name in ("sin", "cos", "tan", "exp", "log", "sqrt", "atan", "atan2"):
            return f"{'' if self.c else 'math.'}{name}({', '.join(args)})"
        if name == "abs":
            return f"{'fabs' if self.c else 'abs'}({args[0]})"
        if name in ("min", "max"):
            return f"{'py_' if self.c else ''}{name}({args[0]}, {args[1]})"
        if name == "limit":
            mn, mx = ("py_min", "py_max") if self.c else ("min", "max")
            return f"{mn}({mx}({args[0]}, {args[1]}), {args[2]})"
        return f"f{name}({', '.join(args)})"  # fsign fstep framp fpulse3 fpulse fpulses


def infix(prog: Program, c: bool, time: str, p_table: str) -> str:
    """One expression for ``prog`` in Python (numba) or C (``c``); ``time`` is how problem
    time is read, ``p_table`` the arguments that locate the table in ``p`` (``"p, 12"``)."""
    sp = _Spell(c)
    stack: list[str] = []
    sym = {"add": "+", "sub": "-", "mul": "*", "div": "/"}
    cmp = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
    arity = {"atan2": 2, "min": 2, "max": 2, "limit": 3, "step": 2, "ramp": 2, "pulse3": 3,
             "pulse": 4, "pulses": 4}
    for op, a in prog:
        if op == "const":
            stack.append(repr(a))
        elif op == "t":
            stack.append(time)
        elif op == "neg":
            stack.append(f"(-{stack.pop()})")
        elif op in sym:
            b = stack.pop()
            stack.append(f"({stack.pop()} {sym[op]} {b})")
        elif op == "pow":
            b = stack.pop()
            x = stack.pop()
            stack.append(f"pow({x}, {b})" if c else f"({x} ** {b})")
        elif op == "powi":
            stack.append(f"ipow({stack.pop()}, {int(a)})")
        elif op in cmp:
            b = stack.pop()
            x = stack.pop()
            stack.append(f"(({x} {cmp[op]} {b}) ? 1.0 : 0.0)" if c else f"(1.0 if {x} {cmp[op]} {b} else 0.0)")
        elif op == "table":
            stack.append(f"ftable({stack.pop()}, {p_table})")
        else:
            n = arity.get(op, 1)
            args = stack[-n:]
            del stack[-n:]
            stack.append(sp.fn(op, args))
    assert len(stack) == 1
    return stack[0]


def table_block(comp: "Component") -> np.ndarray:
    """The table's slots in ``p``: mode (0 linear, 1 cubic), n, times, values, slopes."""
    ts = np.asarray(comp.tables["time"], dtype=float)
    ys = np.asarray(comp.tables["values"], dtype=float)
    return np.concatenate(([1.0 if comp.spec.get("interpolation") == "cubic" else 0.0, len(ts)],
                           ts, ys, hermite_slopes(ts, ys)))


def hermite_slopes(ts: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Slope at each point of the parabola through it and its neighbours (one-sided at the
    ends): the cubic Hermite interpolant through them is third-order accurate."""
    n = len(ts)
    h = np.diff(ts)
    d = np.diff(ys) / h
    if n == 2:
        return np.array([d[0], d[0]])
    s = np.empty(n)
    s[1:-1] = (h[:-1] * d[1:] + h[1:] * d[:-1]) / (h[:-1] + h[1:])
    s[0] = ((2 * h[0] + h[1]) * d[0] - h[0] * d[1]) / (h[0] + h[1])
    s[-1] = ((2 * h[-1] + h[-2]) * d[-1] - h[-1] * d[-2]) / (h[-1] + h[-2])
    return s


def table_size(comp: "Component") -> int:
    return 2 + 3 * len(comp.tables["time"]) if "time" in comp.tables else 0
