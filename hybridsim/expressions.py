"""Safe expressions over problem variables: parse with :mod:`ast` into a small
whitelisted tree, evaluate with our own evaluator — never ``eval``.

Grammar: numbers, names, ``+ - * / **``, unary minus, comparisons
(``<  <=  >  >=``, giving 1.0 or 0.0), and calls of the functions in
:data:`FUNCTIONS`::

    sin cos tan exp log sqrt atan atan2 abs sign min max
    limit(x, lo, hi)          saturation
    deadband(x, d)            x−d above d, x+d below −d, else 0
    relay(x, d, h, M)         three-level relay, dead-band d, hysteresis h, output ±M or 0
    relay2(x, h, M)           two-level (bang-bang) relay with hysteresis h
    switch(c, a, b)           a when c > 0, else b
    table(NAME, x)            straight-line lookup in the problem's function table NAME
    table(x)                  the element's own table (a ``function`` source with ``table:``)
    step(t, t0)               1 from t0 on, else 0
    ramp(t, t0)               t − t0 from t0 on, else 0
    pulse(t, start, width[, period])   1 for ``width`` from ``start`` (every ``period``), else 0
    pulses(t, start, width, period)    the alternating train: +1, −1, +1 … for ``width`` every ``period``
    delay(x, T)               x(t - T), T a constant >= 0 (0 before T has elapsed, as the
                              machine's delay at reset); for piecewise-constant x (jet commands)

``delay`` without a context (scaling, static check) is ``x`` itself (a history at rest);
the digital simulation keeps its history (:class:`Context`): it samples ``x`` at the start
of every integration segment, where a relay or table may have changed it, and ends a
segment where a sampled change comes out of the delay - exact for the piecewise-constant
signals a patch's transport delay carries (valve delays of reaction jets).

Discontinuous functions (``abs sign min max limit deadband relay relay2 switch``
and comparisons) are *sites*: each call has a mode (which branch is active) that an
evaluation context can decide or freeze.  The digital simulation freezes the modes
during an integration segment (so the right-hand side is smooth) and ends the
segment at an event where a site changes mode; relays keep their hysteresis state
there.  Without a context every site decides its mode from its arguments, relays
starting from "off" (as the machine's relays do at reset).

Expressions evaluate on scalars and on numpy arrays (element-wise).
"""
from __future__ import annotations

import ast
import difflib
import math
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable

import numpy as np

from .errors import ExpressionError

#: Smooth functions: name -> (number of arguments (min, max), numpy implementation).
SMOOTH: dict[str, tuple[tuple[int, int], Callable]] = {
    "sin": ((1, 1), np.sin), "cos": ((1, 1), np.cos), "tan": ((1, 1), np.tan),
    "exp": ((1, 1), np.exp), "log": ((1, 1), np.log), "sqrt": ((1, 1), np.sqrt),
    "atan": ((1, 1), np.arctan), "atan2": ((2, 2), np.arctan2),
}
#: Discontinuous functions (sites): name -> (min args, max args).
SITES: dict[str, tuple[int, int]] = {
    "abs": (1, 1), "sign": (1, 1), "min": (2, 2), "max": (2, 2), "limit": (3, 3),
    "deadband": (2, 2), "relay": (1, 4), "relay2": (1, 3), "switch": (3, 3),
    "gt": (2, 2), "ge": (2, 2), "lt": (2, 2), "le": (2, 2),
}
#: Functions of time (forcing functions): name -> (min args, max args).  Evaluated as they
#: are (no site modes): their breaks are in time, not in the state.
TIME_FUNCTIONS: dict[str, tuple[int, int]] = {"step": (2, 2), "ramp": (2, 2), "pulse": (3, 4),
                                              "pulses": (4, 4)}
FUNCTIONS = sorted(set(SMOOTH) | set(SITES) - {"gt", "ge", "lt", "le"} | {"table", "delay"} | set(TIME_FUNCTIONS))


def time_function(name: str, a):
    """Value of a function of time (vectorised); the compiled kernels use the same formulas."""
    t = np.asarray(a[0], dtype=float)
    if name == "step":
        return np.where(t >= a[1], 1.0, 0.0)
    if name == "ramp":
        return np.where(t >= a[1], t - a[1], 0.0)
    u = t - a[1]
    if name == "pulse" and len(a) == 3:
        return np.where((u >= 0.0) & (u < a[2]), 1.0, 0.0)
    n = np.floor(u / a[3])
    r = u - n * a[3]
    on = (u >= 0.0) & (r < a[2])
    if name == "pulse":
        return np.where(on, 1.0, 0.0)
    return np.where(on, np.where(np.mod(n, 2.0) == 0.0, 1.0, -1.0), 0.0)
#: Longest expression text and deepest syntax tree accepted.
MAX_LENGTH = 10_000
MAX_DEPTH = 60
_CMP = {ast.Gt: "gt", ast.GtE: "ge", ast.Lt: "lt", ast.LtE: "le"}
_BIN = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}


# ---------------------------------------------------------------------------- sites
# Each site kind: decide(args, prior) -> mode; value(args, mode); breaks(args) -> list of
# switching functions; exits(mode, args) -> [(break index, direction, new mode)].

def _relay_next(e, s, d, hy):
    """Three-level relay state transition (same specification as the machine's relay)."""
    if s == 0.0:
        return 1.0 if e > d else (-1.0 if e < -d else 0.0)
    if s > 0.0:
        return -1.0 if e < -d else (0.0 if e < d - hy else 1.0)
    return 1.0 if e > d else (0.0 if e > -(d - hy) else -1.0)


def _relay2_next(e, s, hy):
    if e > hy:
        return 1.0
    if e < -hy:
        return -1.0
    if s == 0.0:
        return 1.0 if e >= 0.0 else -1.0
    return s


def _relay_args(a):
    x = a[0]
    d = a[1] if len(a) > 1 else 0.0
    h = a[2] if len(a) > 2 else 0.0
    m = a[3] if len(a) > 3 else 1.0
    return x, d, h, m


def _relay2_args(a):
    return a[0], (a[1] if len(a) > 1 else 0.0), (a[2] if len(a) > 2 else 1.0)


def _fresh(kind: str, a):
    """Mode-free evaluation (vectorised): every site decides from its arguments now."""
    if kind == "abs":
        return np.abs(a[0])
    if kind == "sign":
        return np.sign(a[0])
    if kind == "min":
        return np.minimum(a[0], a[1])
    if kind == "max":
        return np.maximum(a[0], a[1])
    if kind == "limit":
        return np.minimum(np.maximum(a[0], a[1]), a[2])
    if kind == "deadband":
        x, d = a
        return np.where(x > d, x - d, np.where(x < -d, x + d, 0.0))
    if kind == "relay":
        x, d, h, m = _relay_args(a)
        return m * np.where(x > d, 1.0, np.where(x < -d, -1.0, 0.0))
    if kind == "relay2":
        x, h, m = _relay2_args(a)
        return m * np.where(x >= 0.0, 1.0, -1.0)
    if kind == "switch":
        return np.where(a[0] > 0.0, a[1], a[2])
    if kind == "gt":
        return np.where(a[0] > a[1], 1.0, 0.0)
    if kind == "ge":
        return np.where(a[0] >= a[1], 1.0, 0.0)
    if kind == "lt":
        return np.where(a[0] < a[1], 1.0, 0.0)
    if kind == "le":
        return np.where(a[0] <= a[1], 1.0, 0.0)
    raise AssertionError(kind)


def _decide(kind: str, a, prior):
    """Mode of a site at scalar arguments ``a`` (``prior``: the mode before, for relays)."""
    if kind in ("abs", "sign"):
        return 1.0 if a[0] > 0 else (-1.0 if a[0] < 0 else 0.0)
    if kind in ("min", "max"):
        return 0.0 if a[0] <= a[1] else 1.0
    if kind == "limit":
        return -1.0 if a[0] < a[1] else (1.0 if a[0] > a[2] else 0.0)
    if kind == "deadband":
        return 1.0 if a[0] > a[1] else (-1.0 if a[0] < -a[1] else 0.0)
    if kind == "relay":
        x, d, h, _ = _relay_args(a)
        return _relay_next(x, prior or 0.0, d, h)
    if kind == "relay2":
        x, h, _ = _relay2_args(a)
        return _relay2_next(x, prior or 0.0, h)
    if kind == "switch":
        return 1.0 if a[0] > 0 else 0.0
    if kind == "gt":
        return 1.0 if a[0] > a[1] else 0.0
    if kind == "ge":
        return 1.0 if a[0] >= a[1] else 0.0
    if kind == "lt":
        return 1.0 if a[0] < a[1] else 0.0
    if kind == "le":
        return 1.0 if a[0] <= a[1] else 0.0
    raise AssertionError(kind)


def _moded(kind: str, a, mode):
    """Value of a site in a frozen mode (a smooth function of the arguments)."""
    if kind == "abs":
        return (1.0 if mode >= 0 else -1.0) * a[0]
    if kind == "sign":
        return mode
    if kind == "min":
        return a[0] if mode == 0 else a[1]
    if kind == "max":
        return a[1] if mode == 0 else a[0]
    if kind == "limit":
        return a[1] if mode < 0 else (a[2] if mode > 0 else a[0])
    if kind == "deadband":
        return a[0] - a[1] if mode > 0 else (a[0] + a[1] if mode < 0 else 0.0 * a[0])
    if kind == "relay":
        return _relay_args(a)[3] * mode
    if kind == "relay2":
        return _relay2_args(a)[2] * mode
    if kind == "switch":
        return a[1] if mode > 0 else a[2]
    return mode  # comparisons


def _breaks(kind: str, a) -> list[float]:
    if kind in ("abs", "sign", "switch"):
        return [a[0]]
    if kind in ("min", "max", "gt", "ge", "lt", "le"):
        return [a[0] - a[1]]
    if kind == "limit":
        return [a[0] - a[1], a[0] - a[2]]
    if kind == "deadband":
        return [a[0] - a[1], a[0] + a[1]]
    if kind == "relay":
        x, d, h, _ = _relay_args(a)
        return [x - d, x + d, x - (d - h), x + (d - h)]
    if kind == "relay2":
        x, h, _ = _relay2_args(a)
        return [x - h, x + h]
    raise AssertionError(kind)


def _exits(kind: str, mode: float, a) -> list[tuple[int, int, float]]:
    """Events that leave ``mode``: (break index, crossing direction, new mode)."""
    if kind in ("abs", "sign"):
        if mode > 0:
            return [(0, -1, -1.0)]
        if mode < 0:
            return [(0, 1, 1.0)]
        return [(0, -1, -1.0), (0, 1, 1.0)]
    if kind == "switch":
        return [(0, -1, 0.0)] if mode > 0 else [(0, 1, 1.0)]
    if kind in ("gt", "ge"):
        return [(0, -1, 0.0)] if mode > 0 else [(0, 1, 1.0)]
    if kind in ("lt", "le"):
        return [(0, 1, 0.0)] if mode > 0 else [(0, -1, 1.0)]
    if kind in ("min", "max"):
        return [(0, 1, 1.0)] if mode == 0 else [(0, -1, 0.0)]
    if kind == "limit":
        if mode < 0:
            return [(0, 1, 0.0)]
        if mode > 0:
            return [(1, -1, 0.0)]
        return [(0, -1, -1.0), (1, 1, 1.0)]
    if kind == "deadband":
        if mode > 0:
            return [(0, -1, 0.0)]
        if mode < 0:
            return [(1, 1, 0.0)]
        return [(0, 1, 1.0), (1, -1, -1.0)]
    if kind == "relay":
        _, d, h, _ = _relay_args(a)
        if mode == 0:
            return [(0, 1, 1.0), (1, -1, -1.0)]
        if mode > 0:
            return [(2, -1, 0.0 if d - h > -d else -1.0), (1, -1, -1.0)]
        return [(3, 1, 0.0 if -(d - h) < d else 1.0), (0, 1, 1.0)]
    if kind == "relay2":
        return [(1, -1, -1.0)] if mode > 0 else [(0, 1, 1.0)]
    raise AssertionError(kind)


@dataclass
class Context:
    """Modes of the discontinuity sites of a set of expressions.

    ``phase``: ``"fresh"`` (decide from the arguments, relays from off; vectorised),
    ``"decide"`` (decide and store, relays from their stored state) or ``"frozen"``
    (use the stored modes).  ``args`` keeps each site's last scalar arguments.
    """

    phase: str = "fresh"
    modes: dict[int, float] = field(default_factory=dict)
    args: dict[int, tuple] = field(default_factory=dict)
    kinds: dict[int, str] = field(default_factory=dict)
    #: delay() histories: id -> [(time, value), ...] (a change per entry), delay times, and the
    #: delayed value held over the present segment; ``record_time`` set: sample the inputs now.
    delay_history: dict[int, list] = field(default_factory=dict)
    delay_time: dict[int, float] = field(default_factory=dict)
    delay_held: dict[int, float] = field(default_factory=dict)
    record_time: float | None = None

    def delayed(self, did: int, t: float) -> float:
        """The delayed input's value at ``t`` from its history (0 before the first sample)."""
        value = 0.0
        for tk, v in self.delay_history.get(did, ()):
            if tk <= t + 1e-9 * max(1.0, abs(t)):
                value = v
            else:
                break
        return value

    def next_delay_change(self, t0: float) -> float:
        """The first time after ``t0`` at which a sampled change comes out of a delay."""
        out = math.inf
        for did, hist in self.delay_history.items():
            T = self.delay_time[did]
            for tk, _ in hist:
                if tk + T > t0 + 1e-9 * max(1.0, abs(t0)):
                    out = min(out, tk + T)
                    break
        return out


# ---------------------------------------------------------------------------- tree
class Expr:
    """A parsed expression.  Call ``expr(env, ctx=None)``; ``env`` maps names to values."""

    def __init__(self, text: str, fn: Callable, names: set[str], sites: list[tuple[int, str]],
                 node: ast.AST, tables: set[str]) -> None:
        self.text = text
        self._fn = fn
        self.names = names
        self.sites = sites
        self.node = node
        self.tables = tables

    file: str | None = None
    place: str | None = None

    def __call__(self, env: dict, ctx: Context | None = None):
        try:
            return self._fn(env, ctx)
        except (ArithmeticError, ValueError) as exc:   # 1/x at x = 0, overflow, log(-1) …
            if isinstance(exc, ExpressionError):
                raise
            raise ExpressionError(f"'{self.text}' cannot be evaluated: {exc}", file=self.file,
                                  place=self.place, expected="an expression defined where it "
                                  "is evaluated") from None

    def __repr__(self) -> str:
        return f"Expr({self.text!r})"

    @property
    def is_number(self) -> bool:
        return not self.names and not self.sites


class _Counter:
    def __init__(self, start: int = 0) -> None:
        self.n = start


_SITE_COUNTER = _Counter()


def parse(text: Any, *, known: Iterable[str] | None = None, tables: dict | None = None,
          file: str | None = None, place: str | None = None, what: str = "expression",
          own_table: Callable | None = None) -> Expr:
    """Parse ``text``; names must be in ``known`` (if given), ``table()`` names in ``tables``.

    ``own_table`` (a function of one argument) allows the one-argument form ``table(x)``."""
    if isinstance(text, bool):
        raise ExpressionError(f"{what} is {text!r}", file=file, place=place,
                              expected="a number or an expression")
    if isinstance(text, (int, float)):
        text = repr(float(text))
    if not isinstance(text, str) or not text.strip():
        raise ExpressionError(f"{what} is {text!r}", file=file, place=place,
                              expected="a number or an expression")
    src = text.strip()
    if len(src) > MAX_LENGTH:
        raise ExpressionError(f"{what} of {len(src):,} characters", file=file, place=place,
                              expected=f"at most {MAX_LENGTH:,} characters")
    try:
        tree = ast.parse(src, mode="eval")
        if _depth(tree) > MAX_DEPTH:
            raise RecursionError
    except (RecursionError, MemoryError):
        raise ExpressionError(f"{what} '{src[:40]}…' nests deeper than {MAX_DEPTH} levels", file=file,
                              place=place, expected="a flatter expression (use intermediate names)") from None
    except SyntaxError as exc:
        raise ExpressionError(f"{what} '{src}' does not parse: {exc.msg} at column {exc.offset}",
                              file=file, place=place,
                              expected="numbers, names, + - * / **, and function calls") from None
    names: set[str] = set()
    used_tables: set[str] = set()
    sites: list[tuple[int, str]] = []
    known_set = None if known is None else set(known)
    tables = tables or {}

    shown = src if len(src) <= 80 else src[:77] + "…"

    def fail(msg: str, expected: str) -> ExpressionError:
        return ExpressionError(f"{what} '{shown}': {msg}", file=file, place=place, expected=expected)

    def build_node(n: ast.AST) -> Callable:
        if isinstance(n, ast.Constant):
            if isinstance(n.value, bool) or not isinstance(n.value, (int, float)):
                raise fail(f"{n.value!r} is not a number", "numbers and names only")
            v = float(n.value)
            return lambda env, ctx: v
        if isinstance(n, ast.Name):
            name = n.id
            if known_set is not None and name not in known_set:
                close = difflib.get_close_matches(name, sorted(known_set), n=1)
                raise fail(f"unknown name '{name}'" + (f" (did you mean '{close[0]}'?)" if close else ""),
                           "one of " + ", ".join(sorted(known_set)))
            names.add(name)
            return lambda env, ctx: env[name]
        if isinstance(n, ast.UnaryOp) and isinstance(n.op, (ast.USub, ast.UAdd)):
            f = build(n.operand)
            if isinstance(n.op, ast.UAdd):
                return f
            return lambda env, ctx: -f(env, ctx)
        if isinstance(n, ast.BinOp) and type(n.op) in _BIN:
            a, b = build(n.left), build(n.right)
            op = _BIN[type(n.op)]
            if op == "+":
                return lambda env, ctx: a(env, ctx) + b(env, ctx)
            if op == "-":
                return lambda env, ctx: a(env, ctx) - b(env, ctx)
            if op == "*":
                return lambda env, ctx: a(env, ctx) * b(env, ctx)
            if op == "/":
                return lambda env, ctx: a(env, ctx) / b(env, ctx)
            return lambda env, ctx: a(env, ctx) ** b(env, ctx)
        if isinstance(n, ast.Compare):
            if len(n.ops) != 1 or type(n.ops[0]) not in _CMP:
                raise fail("only one comparison < <= > >= at a time", "a < b")
            return site(_CMP[type(n.ops[0])], [build(n.left), build(n.comparators[0])])
        if isinstance(n, ast.Call):
            if not isinstance(n.func, ast.Name) or n.keywords:
                raise fail("only plain function calls are allowed", "f(a, b)")
            fname = n.func.id
            if fname == "table" and len(n.args) == 1 and own_table is not None:
                used_tables.add("")
                arg = build(n.args[0])
                return lambda env, ctx: own_table(arg(env, ctx))
            if fname == "table":
                if len(n.args) != 2 or not isinstance(n.args[0], ast.Name):
                    raise fail("table() takes a table name and an argument", "table(NAME, x)")
                tname = n.args[0].id
                if tname not in tables:
                    close = difflib.get_close_matches(tname, sorted(tables), n=1)
                    raise fail(f"unknown function table '{tname}'"
                               + (f" (did you mean '{close[0]}'?)" if close else ""),
                               "a table defined under 'functions:'" if not tables else
                               "one of " + ", ".join(sorted(tables)))
                used_tables.add(tname)
                xs, ys = (np.asarray(v, dtype=float) for v in tables[tname])
                arg = build(n.args[1])
                return lambda env, ctx: np.interp(arg(env, ctx), xs, ys)
            nargs = len(n.args)
            if fname == "delay":
                if nargs != 2:
                    raise fail(f"delay() takes 2 arguments, not {nargs}", "delay(x, T)")
                if not isinstance(n.args[1], ast.Constant):
                    raise fail("the delay time must be a number", "delay(x, T) with T a number")
                T_value = float(build(n.args[1])({}, None))
                if not (math.isfinite(T_value) and T_value >= 0):
                    raise fail(f"delay time {T_value:g}", "a delay time >= 0")
                return delay_node(build(n.args[0]), T_value)
            if fname in TIME_FUNCTIONS:
                lo, hi = TIME_FUNCTIONS[fname]
                if not lo <= nargs <= hi:
                    raise fail(f"{fname}() takes {lo}" + (f"..{hi}" if hi != lo else "")
                               + f" arguments, not {nargs}", f"{fname}(...) as documented")
                targs = [build(a) for a in n.args]
                return lambda env, ctx: time_function(fname, [a(env, ctx) for a in targs])
            if fname in SMOOTH:
                (lo, hi), f = SMOOTH[fname]
                if not lo <= nargs <= hi:
                    raise fail(f"{fname}() takes {lo} argument(s), not {nargs}", f"{fname}(x)")
                args = [build(a) for a in n.args]
                if nargs == 1:
                    a0 = args[0]
                    return lambda env, ctx: f(a0(env, ctx))
                return lambda env, ctx: f(*(a(env, ctx) for a in args))
            if fname in SITES and fname not in ("gt", "ge", "lt", "le"):
                lo, hi = SITES[fname]
                if not lo <= nargs <= hi:
                    raise fail(f"{fname}() takes {lo}" + (f"..{hi}" if hi != lo else "")
                               + f" arguments, not {nargs}", f"{fname}(...) as documented")
                return site(fname, [build(a) for a in n.args])
            close = difflib.get_close_matches(fname, FUNCTIONS, n=1)
            raise fail(f"unknown function '{fname}'" + (f" (did you mean '{close[0]}'?)" if close else ""),
                       "one of " + ", ".join(FUNCTIONS))
        raise fail(f"'{ast.unparse(n)}' is not allowed", "numbers, names, + - * / **, comparisons, "
                   "calls of " + ", ".join(FUNCTIONS))

    def delay_node(x: Callable, T: float) -> Callable:
        did = _SITE_COUNTER.n
        _SITE_COUNTER.n += 1

        def fn(env, ctx):
            xv = x(env, ctx)
            if ctx is None or ctx.phase == "fresh":
                return xv
            ctx.delay_time[did] = T
            if ctx.record_time is not None:
                hist = ctx.delay_history.setdefault(did, [])
                v = float(xv)
                if (hist and hist[-1][1] != v) or (not hist and v != 0.0):
                    hist.append((ctx.record_time, v))
                ctx.delay_held[did] = ctx.delayed(did, ctx.record_time - T)
            elif did not in ctx.delay_held:
                ctx.delay_held[did] = ctx.delayed(did, float(env["t"]) - T)
            return ctx.delay_held[did]
        return fn

    def site(kind: str, args: list[Callable]) -> Callable:
        sid = _SITE_COUNTER.n
        _SITE_COUNTER.n += 1
        sites.append((sid, kind))

        def fn(env, ctx):
            a = tuple(f(env, ctx) for f in args)
            if ctx is None or ctx.phase == "fresh":
                return _fresh(kind, a)
            ctx.args[sid] = a
            ctx.kinds[sid] = kind
            if ctx.phase == "decide":
                ctx.modes[sid] = _decide(kind, a, ctx.modes.get(sid))
            elif sid not in ctx.modes:
                ctx.modes[sid] = _decide(kind, a, None)
            return _moded(kind, a, ctx.modes[sid])
        return fn

    def folded(n: ast.AST) -> Callable:
        """``build_node(n)``; a part without names is evaluated now (constant folding), so that
        ``1/0`` or ``10**400`` is an error at parse time, not in the middle of a run."""
        f = build_node(n)
        if isinstance(n, ast.Constant) or not _constant(n):
            return f
        try:
            with np.errstate(all="raise"):
                v = float(f({}, None))
        except (ArithmeticError, ValueError, FloatingPointError) as exc:
            raise fail(f"'{ast.unparse(n)}' cannot be evaluated ({exc})",
                       "a constant part that is a finite number") from None
        if not math.isfinite(v):
            raise fail(f"'{ast.unparse(n)}' is {v}", "a constant part that is a finite number")
        return lambda env, ctx: v

    build = folded
    try:
        fn = build(tree.body)
    except RecursionError:
        raise ExpressionError(f"{what} nests too deeply", file=file, place=place,
                              expected="a flatter expression (use intermediate names)") from None
    expr = Expr(src, fn, names, sites, tree.body, used_tables)
    expr.file, expr.place = file, place
    return expr


def _constant(n: ast.AST) -> bool:
    """True when ``n`` names no variable and calls only smooth functions (it can be folded)."""
    funcs = {id(m.func) for m in ast.walk(n) if isinstance(m, ast.Call)}
    for m in ast.walk(n):
        if isinstance(m, ast.Call) and getattr(m.func, "id", None) not in SMOOTH:
            return False
        if isinstance(m, ast.Name) and id(m) not in funcs:
            return False
    return True


def _depth(tree: ast.AST) -> int:
    """The nesting depth of an expression's syntax tree (without recursion)."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        stack.extend((c, d + 1) for c in ast.iter_child_nodes(node))
    return deepest


def breaks(kind: str, args: tuple) -> list[float]:
    return _breaks(kind, args)


def exits(kind: str, mode: float, args: tuple) -> list[tuple[int, int, float]]:
    return _exits(kind, mode, args)


def linear_coefficients(expr: Expr, variables: list[str], env: dict) -> tuple[dict[str, float], float]:
    """Coefficients of ``expr`` in ``variables`` (and the constant), assuming it is affine."""
    base = {**env, **{v: 0.0 for v in variables}}
    c0 = float(expr(base))
    out = {}
    for v in variables:
        e = dict(base)
        e[v] = 1.0
        out[v] = float(expr(e)) - c0
    return out, c0


def is_number(text: Any) -> bool:
    return isinstance(text, (int, float)) and not isinstance(text, bool)


def fmt(x: float, digits: int = 6) -> str:
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    return f"{x:.{digits}g}"
