"""Expression → signal graph: the problem's equations as sums of coefficient × product
terms over shared signals, each signal one element of the console.

Every equation (and every ``define``) is expanded into a *linear combination*: a map
from a monomial (a sorted tuple of signal keys; ``()`` is the constant 1) to a
coefficient (:class:`~.coefficients.Coef`: constants go on pots, functions of time on
multiplying DACs).  Products of signals distribute over sums (``x·(ρ − z)`` →
``ρ·x − x·z``), so multipliers only ever multiply single signals and a shared product
(``x·y`` in two equations) is one multiplier.  Nonlinear functions of signals become
signals of their own:

=======================  ==============================================================
expression               element
=======================  ==============================================================
``a*b`` (signals)        multiplier (one per distinct product, sub-products shared)
``a/b``                  divider
``sqrt(a)``, ``a**0.5``  square root
``sin cos tan exp log``  DFG (diode function generator) of the argument; an affine
``atan table a**p``      argument ``c·x + d`` is folded into the breakpoints
``abs(a)``, ``sign(a)``  the abs and sign elements
``limit(a, lo, hi)``     limiter
``max(a, b)``            ``b + max(a − b, 0)``: a limiter at 0 (``min`` likewise)
``deadband(a, d)``       dead-band
``relay relay2``         relay (three-level, two-level)
``delay(a, T)``          transport delay (T a constant, problem seconds)
``a > b`` …              comparator (logic 0/1)
``switch(c, a, b)``      comparator on ``c`` driving an electronic switch
sum needed as one wire   summer (``sin(x + y)``, ``relay(θ + k·q, …)``)
function of time         ``function`` source (see :meth:`Graph.time_functions`); a
                         coefficient table stays on a multiplying DAC
=======================  ==============================================================

Nothing here knows about polarity, scales or element ids: see :mod:`.signs` and
:mod:`.allocate`.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Any

from ...errors import AutopatchError
from ..problem import Problem
from .coefficients import Coef, call

Mono = tuple  # tuple[str, ...]: sorted signal keys
LinComb = dict  # dict[Mono, Coef]

#: smooth functions of one signal that a DFG realises
DFG_FUNCTIONS = ("sin", "cos", "tan", "exp", "log", "atan")


@dataclass
class SigNode:
    """One signal of the patch: what element makes it and from which inputs.

    ``inputs``: the signal keys it is made from (in port order); ``lin``: a summer's (or
    comparator's) linear combination; ``template``: a DFG's function of ``__u`` (the
    input's value, problem units) as expression text; ``params``: constant parameters
    in problem units (limits, dead-band, relay levels …); ``sign``: for ``max0``, the
    sign of the input inside ``max(sign·a, 0)``.
    """

    key: str
    kind: str
    text: str
    name: str
    inputs: tuple = ()
    lin: LinComb | None = None
    params: dict[str, Any] = field(default_factory=dict)
    template: str = ""
    kinks: tuple = ()
    sign: int = 1
    where: str = ""
    forced_scale: float | None = None

    @property
    def junction(self) -> bool:
        """Integrators and summers: inverting summing junctions whose output sign we choose."""
        return self.kind in ("state", "sum")


@dataclass
class Junction:
    """A summing junction to wire: an integrator (a state) or a summer (a sum node)."""

    key: str                 # the signal it makes
    terms: list[tuple[str, Coef]]   # (source signal key, coefficient), one per monomial


class Graph:
    """The signal graph of a problem (nodes in creation order = evaluation order)."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.nodes: dict[str, SigNode] = {}
        self.junctions: dict[str, Junction] = {}
        self._sum_cache: dict[str, str] = {}
        self._mono_cache: dict[Mono, str] = {}
        self._define_lin: dict[str, LinComb] = {}
        self._shared_defines: set[str] = set()
        self._where = ""
        self._place: str | None = None
        self._uses: dict[str, int] = {}
        self.named: dict[str, str] = {}     # define with a given scale → its summer
        self.add(SigNode("1", "one", "1", "ref"))
        for s in problem.states:
            self.add(SigNode(s, "state", s, s))

    # ------------------------------------------------------------------ building
    def add(self, node: SigNode) -> str:
        self.nodes[node.key] = node
        return node.key

    def build(self) -> "Graph":
        p = self.problem
        exprs = list(p.defines.values()) + list(p.equations.values())
        for e in exprs:
            for n in ast.walk(e.node):
                if isinstance(n, ast.Name) and n.id in p.defines:
                    self._uses[n.id] = self._uses.get(n.id, 0) + 1
        for s in p.states:
            self._where = f"equation d{s}/dt = {p.equations[s].text}"
            self._place = _place(p, "equations", s)
            lin = self.lin(p.equations[s].node)
            terms = self._terms(lin)
            if not terms:
                raise self.error(f"the equation of '{s}' is identically zero: an integrator needs an input",
                                 "a derivative with at least one term (or make it a constant)")
            self.junctions[s] = Junction(s, terms)
        return self

    def _terms(self, lin: LinComb) -> list[tuple[str, Coef]]:
        out = []
        for mono, coef in lin.items():
            if coef.is_number and float(coef.text) == 0.0:
                continue
            out.append((self.mono_node(mono), coef))
        return out

    def error(self, message: str, expected: str, term: ast.AST | None = None) -> AutopatchError:
        p = self.problem
        place = self._place
        text = f"{self._where}: " + (f"term '{ast.unparse(term)}': " if term is not None else "") + message
        return AutopatchError(text, file=p.file, place=place, expected=expected)

    # ------------------------------------------------------------------ expressions
    def lin(self, n: ast.AST) -> LinComb:
        """The linear combination an expression node expands to."""
        p = self.problem
        if isinstance(n, ast.Constant):
            return {(): Coef.number(float(n.value))}
        if isinstance(n, ast.Name):
            name = n.id
            if name in p.states:
                return {(name,): Coef.number(1.0)}
            if name in p.constants or name == "pi":
                return {(): Coef(name)}
            if name == "t" or name in p.coefficients or name in p.inputs:
                return {(): Coef(name, varies=True)}
            if name in p.defines:
                return self._define(name)
            raise self.error(f"unknown name '{name}'", "a name the problem defines", n)  # pragma: no cover
        if isinstance(n, ast.UnaryOp):
            inner = self.lin(n.operand)
            return inner if isinstance(n.op, ast.UAdd) else {m: -c for m, c in inner.items()}
        if isinstance(n, ast.BinOp):
            if isinstance(n.op, ast.Add):
                return add(self.lin(n.left), self.lin(n.right))
            if isinstance(n.op, ast.Sub):
                return add(self.lin(n.left), {m: -c for m, c in self.lin(n.right).items()})
            if isinstance(n.op, ast.Mult):
                return self.mul(self.lin(n.left), self.lin(n.right))
            if isinstance(n.op, ast.Div):
                return self.div(self.lin(n.left), self.lin(n.right), n)
            if isinstance(n.op, ast.Pow):
                return self.power(n)
        if isinstance(n, ast.Compare):
            a, b = self.lin(n.left), self.lin(n.comparators[0])
            diff = add(a, neg(b)) if isinstance(n.ops[0], (ast.Gt, ast.GtE)) else add(b, neg(a))
            if is_coef(diff):
                op = {ast.Gt: ">", ast.GtE: ">=", ast.Lt: "<", ast.LtE: "<="}[type(n.ops[0])]
                return {(): Coef(f"({coef_of(a).text} {op} {coef_of(b).text})", coef_of(diff).varies)}
            return {(self.comparator(diff, n),): Coef.number(1.0)}
        if isinstance(n, ast.Call):
            return self.call(n)
        raise self.error("not an expression automatic patching knows", "numbers, names, + - * / **, calls",
                         n)  # pragma: no cover

    def _define(self, name: str) -> LinComb:
        p = self.problem
        if name not in self._define_lin:
            saved = self._where, self._place
            self._where = f"define '{name}' = {p.defines[name].text}"
            self._place = _place(p, "define", name)
            lin = self.lin(p.defines[name].node)
            self._where, self._place = saved
            self._define_lin[name] = lin
            if is_coef(lin):
                pass
            elif name in p.define_max:
                # a named signal with a given full scale: its own summer, named after it
                key = self.sum_node(lin, text=name, name=name, forced_scale=p.define_max[name])
                self.named[name] = key
                self._define_lin[name] = {(key,): Coef.number(1.0)}
            elif len(lin) == 1 and next(iter(lin.values())).text in ("1", "-1") and next(iter(lin)):
                # the define is ±(one signal): that element carries the define's name
                (mono, c), = lin.items()
                key = self.mono_node(mono)
                node = self.nodes[key]
                if node.kind not in ("state", "one"):
                    node.text = name if c.text == "1" else f"-{name}"
                    node.name = name if c.text == "1" else f"neg{name}"
            elif len(lin) > 1 and self._uses.get(name, 0) > 1:
                # used more than once: one summer computes it, every use takes its output
                key = self.sum_node(lin, text=name, name=name)
                self._shared_defines.add(name)
                self._define_lin[name] = {(key,): Coef.number(1.0)}
        return self._define_lin[name]

    def mul(self, a: LinComb, b: LinComb) -> LinComb:
        out: LinComb = {}
        for ma, ca in a.items():
            for mb, cb in b.items():
                m = tuple(sorted(ma + mb))
                c = ca * cb
                out[m] = out[m] + c if m in out else c
        return out

    def div(self, a: LinComb, b: LinComb, n: ast.AST) -> LinComb:
        if is_coef(b):
            cb = coef_of(b)
            return {m: c / cb for m, c in a.items()}
        den, dsign = self.signal(b, n)
        if is_coef(a):
            num, factor = "1", coef_of(a)
        elif len(a) == 1 and not next(iter(a.values())).varies:
            mono, factor = next(iter(a.items()))
            num = self.mono_node(mono)
        else:
            num, factor = self.sum_node(a), Coef.number(1.0)
        if dsign < 0:
            factor = -factor
        key = f"div({num},{den})"
        if key not in self.nodes:
            nn, dn = self.nodes[num], self.nodes[den]
            self.add(SigNode(key, "div", f"{_wrap(nn.text)}/{_wrap(dn.text)}", f"d_{nn.name}_{dn.name}",
                             (num, den), where=self._where))
        return {(key,): factor}

    def power(self, n: ast.BinOp) -> LinComb:
        expo = self.lin(n.right)
        if not is_coef(expo) or coef_of(expo).varies:
            raise self.error("a power with an exponent that is not a constant has no element",
                             "a constant exponent (x**2, x**0.5)", n)
        e = self.value(coef_of(expo))
        base = self.lin(n.left)
        if is_coef(base):
            return {(): coef_of(base).power(e)}
        if e == int(e) and 0 <= e <= 16:
            out: LinComb = {(): Coef.number(1.0)}
            for _ in range(int(e)):
                out = self.mul(out, base)
            return out
        if e == int(e) and e < 0:
            pos = {(): Coef.number(1.0)}
            for _ in range(int(-e)):
                pos = self.mul(pos, base)
            return self.div({(): Coef.number(1.0)}, pos, n)
        if e == 0.5:
            return self.sqrt(base, n)
        return self.dfg("pow", base, n, expo=e)

    def call(self, n: ast.Call) -> LinComb:
        fname = n.func.id  # type: ignore[attr-defined]
        if fname == "table":
            tname = n.args[0].id  # type: ignore[attr-defined]
            arg = self.lin(n.args[1])
            if is_coef(arg):
                return {(): Coef(f"table({tname}, {coef_of(arg).text})", coef_of(arg).varies)}
            return self.dfg("table", arg, n, table=tname)
        args = [self.lin(a) for a in n.args]
        if all(is_coef(a) for a in args):
            return {(): call(fname, [coef_of(a) for a in args])}
        if fname in DFG_FUNCTIONS:
            return self.dfg(fname, args[0], n)
        if fname == "abs":
            return self.absval(args[0], n)
        if fname == "sqrt":
            return self.sqrt(args[0], n)
        if fname in ("min", "max"):
            a, b = args
            if is_coef(a):
                a, b = b, a
            # max(a, b) = b + max(a − b, 0);  min(a, b) = a − max(a − b, 0)
            key, scale = self.max0(add(a, neg(b)), n)
            lim = {(key,): scale}
            return add(b, lim) if fname == "max" else add(a, neg(lim))
        if fname == "sign":
            x, sign = self.signal(args[0], n)
            key = f"sign({x})"
            if key not in self.nodes:
                xn = self.nodes[x]
                self.add(SigNode(key, "sign", f"sign({xn.text})", f"sgn_{xn.name}", (x,), where=self._where))
            return {(key,): Coef.number(float(sign))}
        if fname in ("limit", "deadband", "relay", "relay2"):
            consts, texts = [], []
            for a, raw in zip(args[1:], n.args[1:]):
                if not is_coef(a) or coef_of(a).varies:
                    raise self.error(f"{fname}() needs constant limits and levels to be patched",
                                     f"constant numbers for the parameters of {fname}()", raw)
                consts.append(self.value(coef_of(a)))
                texts.append(coef_of(a).text)
            return self.nonlinear(fname, args[0], consts, n, texts)
        if fname == "switch":
            ctrl = args[0]
            (mono, c), = ctrl.items() if len(ctrl) == 1 else ((None, None),)
            if mono and len(mono) == 1 and c.text == "1" and self.nodes[mono[0]].kind == "cmp":
                cmp = mono[0]
            else:
                cmp = self.comparator(ctrl, n)
            a, _ = self.branch(args[1], n)
            b, _ = self.branch(args[2], n)
            key = f"switch({cmp},{a},{b})"
            if key not in self.nodes:
                tx = [self.nodes[k].text for k in (cmp, a, b)]
                self.add(SigNode(key, "switch", f"switch({tx[0]}, {tx[1]}, {tx[2]})",
                                 f"sw_{self.nodes[a].name}", (cmp, a, b), where=self._where))
            return {(key,): Coef.number(1.0)}
        if fname == "delay":
            return self.delay(args[0], args[1], n)
        raise self.error(f"{fname}() of a signal has no element on the machine",
                         "functions of one signal (sin cos tan exp log atan abs sqrt table), products, "
                         "quotients, limit, deadband, relay, delay, min, max, switch", n)

    # ------------------------------------------------------------------ signals
    def value(self, c: Coef) -> float:
        from ..expressions import parse
        p = self.problem
        e = parse(c.text, known=p.known_names(), tables=p.functions, what="coefficient")
        return float(e(p.time_env(0.0)))

    def mono_node(self, mono: Mono) -> str:
        """The signal of a product of signals (multipliers, sub-products shared)."""
        if not mono:
            return "1"
        if len(mono) == 1:
            return mono[0]
        if mono in self._mono_cache:
            return self._mono_cache[mono]
        # split off one factor, preferring a rest that already exists
        split = None
        for i in range(len(mono) - 1, -1, -1):
            rest = mono[:i] + mono[i + 1:]
            if rest in self._mono_cache or len(rest) == 1:
                split = (rest, mono[i])
                break
        if split is None:
            split = (mono[:-1], mono[-1])
        a, b = self.mono_node(split[0]), split[1]
        na, nb = self.nodes[a], self.nodes[b]
        key = f"mul({a},{b})"
        label = "_".join(x.name[2:] if x.kind == "mul" else x.name for x in (na, nb))
        self.add(SigNode(key, "mul", f"{_wrap(na.text)}*{_wrap(nb.text)}", f"m_{label}", (a, b),
                         where=self._where))
        self._mono_cache[mono] = key
        return key

    def sum_node(self, lin: LinComb, text: str | None = None, name: str | None = None,
                 forced_scale: float | None = None) -> str:
        """A summer making ``lin`` as one signal (shared by every use of the same sum)."""
        canon = canonical(lin) + (f"@{forced_scale!r}" if forced_scale else "")
        if canon in self._sum_cache:
            return self._sum_cache[canon]
        key = f"sum{len(self._sum_cache) + 1}"
        terms = self._terms(lin)
        body = lin_text(lin, self.nodes)
        self.add(SigNode(key, "sum", text or body, name or f"s{len(self._sum_cache) + 1}", tuple(k for k, _ in terms),
                         lin=lin, where=self._where, forced_scale=forced_scale))
        self.junctions[key] = Junction(key, terms)
        self._sum_cache[canon] = key
        return key

    def signal(self, lin: LinComb, n: ast.AST) -> tuple[str, int]:
        """``lin`` as one signal with a sign: ``±x`` as it is, anything else through a summer."""
        if len(lin) == 1:
            mono, c = next(iter(lin.items()))
            if mono and c.is_number and abs(float(c.text)) == 1.0:
                return self.mono_node(mono), int(float(c.text))
        return self.sum_node(lin), 1

    def branch(self, lin: LinComb, n: ast.AST) -> tuple[str, int]:
        """A switch input: a signal at sign +1 (constants come from the reference)."""
        if is_coef(lin) and coef_of(lin).is_number and float(coef_of(lin).text) == 0.0:
            if "0" not in self.nodes:
                self.add(SigNode("0", "zero", "0", "zero"))
            return "0", 1
        if len(lin) == 1 and next(iter(lin.values())).text == "1":
            return self.mono_node(next(iter(lin))), 1
        return self.sum_node(lin), 1

    def affine(self, lin: LinComb) -> tuple[str, Coef, Coef] | None:
        """``lin = c·x + d`` with x one signal and c, d constant: (x, c, d), else None."""
        monos = [m for m in lin if m]
        if len(monos) != 1 or any(c.varies for c in lin.values()):
            return None
        return self.mono_node(monos[0]), lin[monos[0]], lin.get((), Coef.number(0.0))

    def dfg(self, fname: str, arg: LinComb, n: ast.AST, table: str | None = None,
            expo: float | None = None) -> LinComb:
        aff = self.affine(arg)
        if aff is None:
            x, c, d = self.sum_node(arg), Coef.number(1.0), Coef.number(0.0)
        else:
            x, c, d = aff
        inner = (c * Coef("__u", prec=3) + d).text
        kinks: list[float] = []
        if fname == "table":
            template = f"table({table}, {inner})"
            cv, dv = self.value(c), self.value(d)
            kinks = [(xk - dv) / cv for xk in self.problem.functions[table][0]]
        elif fname == "pow":
            template = f"({inner})**{expo!r}"
        else:
            template = f"{fname}({inner})"
            if fname == "abs":
                kinks = [-self.value(d) / self.value(c)]
        key = f"dfg({template},{x})"
        if key not in self.nodes:
            xn = self.nodes[x]
            text = template.replace("__u", _wrap(xn.text))
            label = table if fname == "table" else fname
            self.add(SigNode(key, "dfg", text, f"f{label}_{xn.name}", (x,), template=template,
                             kinks=tuple(kinks), where=self._where))
        return {(key,): Coef.number(1.0)}

    def absval(self, arg: LinComb, n: ast.AST) -> LinComb:
        """|arg|: the abs element; a constant factor comes out (|c·x| = |c|·|x|)."""
        factor = Coef.number(1.0)
        aff = self.affine(arg)
        if aff is not None and aff[2].is_number and float(aff[2].text) == 0 and self.value(aff[1]) != 0:
            x, c, _ = aff
            factor = c if self.value(c) > 0 else -c
        else:
            x, _ = self.signal(arg, n)
        key = f"abs({x})"
        if key not in self.nodes:
            xn = self.nodes[x]
            self.add(SigNode(key, "abs", f"abs({xn.text})", f"abs_{xn.name}", (x,), where=self._where))
        return {(key,): factor}

    def time_functions(self) -> None:
        """Time-varying coefficients that are expressions of t become ``function`` sources
        (a term ``c(t)·x`` a multiplier of the source and x); tables stay on DACs."""
        import numpy as np

        from ..expressions import parse
        from .timefunctions import function_source
        p = self.problem
        tgrid = np.linspace(0.0, float(p.run["length"]), 2001)
        made: list[tuple[str, np.ndarray]] = []
        for jk, j in self.junctions.items():
            terms = []
            for src, c in j.terms:
                fs = function_source(p, c.text) if c.varies else None
                if fs is None:
                    terms.append((src, c))
                    continue
                e = parse(c.text, known=p.known_names(), tables=p.functions, what="coefficient")
                vals = np.broadcast_to(np.asarray(e(p.time_env(tgrid)), dtype=float), tgrid.shape)
                # one source per function of time: c(t) = r·f(t) for a source f already made
                key, ratio = None, 1.0
                for k2, v2 in made:
                    den = float(v2 @ v2)
                    r = float(vals @ v2) / den if den > 0 else 0.0
                    if r != 0.0 and np.max(np.abs(vals - r * v2)) <= 1e-12 * max(1.0, np.max(np.abs(vals))):
                        key, ratio = k2, float(f"{r:.12g}")
                        break
                if key is None:
                    key = f"fn({c.text})"
                    label = f"fn_{c.text}" if c.text.isidentifier() else "fn"
                    self.add(SigNode(key, "function", c.text, label, params={"expr": fs[0], "table": fs[1]},
                                     where=self._where))
                    made.append((key, vals))
                coef = Coef.number(ratio)
                if src == "1":
                    terms.append((key, coef))
                else:
                    terms.append((self.mono_node(tuple(sorted((key, src)))), coef))
            j.terms = terms
        self.reorder()

    def reorder(self) -> None:
        """Nodes in evaluation order: every node after what it is made from (states first;
        a summer after the sources of its terms)."""
        done: dict[str, SigNode] = {}
        for k, n in self.nodes.items():
            if n.kind in ("one", "state"):
                done[k] = n

        def visit(k: str, stack: tuple = ()) -> None:
            if k in done:
                return
            n = self.nodes[k]
            deps = list(n.inputs)
            if n.kind == "sum":
                deps = [s for s, _ in self.junctions[k].terms]
            for d in deps:
                if d not in stack:
                    visit(d, stack + (k,))
            done[k] = n
        for k in list(self.nodes):
            visit(k)
        self.nodes.clear()
        self.nodes.update(done)

    def sqrt(self, arg: LinComb, n: ast.AST) -> LinComb:
        x, sign = self.signal(arg, n)
        if sign < 0:
            x = self.sum_node(arg)
        key = f"sqrt({x})"
        if key not in self.nodes:
            xn = self.nodes[x]
            self.add(SigNode(key, "sqrt", f"sqrt({xn.text})", f"sqrt_{xn.name}", (x,), where=self._where))
        return {(key,): Coef.number(1.0)}

    def max0(self, arg: LinComb, n: ast.AST) -> tuple[str, Coef]:
        """max(arg, 0) as (signal, factor): a limiter at zero on ±x, or on a summer."""
        factor = Coef.number(1.0)
        aff = self.affine(arg)
        if aff is not None and aff[2].is_number and float(aff[2].text) == 0 and self.value(aff[1]) != 0:
            x, c, _ = aff
            sign = 1 if self.value(c) > 0 else -1
            factor = c if sign > 0 else -c
        else:
            x, sign = self.sum_node(arg), 1
        key = f"max0({x},{sign})"
        if key not in self.nodes:
            xn = self.nodes[x]
            inner = xn.text if sign > 0 else f"-{_wrap(xn.text)}"
            self.add(SigNode(key, "max0", f"max({inner}, 0)", f"max0_{'' if sign > 0 else 'neg'}{xn.name}",
                             (x,), sign=sign, where=self._where))
        return key, factor

    def nonlinear(self, fname: str, arg: LinComb, consts: list[float], n: ast.AST,
                  texts: list[str]) -> LinComb:
        x, sign = self.signal(arg, n)
        xn = self.nodes[x]
        if fname == "sign":
            fname, consts, texts = "relay", [0.0, 0.0, 1.0], ["0", "0", "1"]
        # parameter texts as the problem wrote them (defaults as numbers)
        defaults = {"limit": [], "deadband": [], "relay": ["0", "0", "1"], "relay2": ["0", "1"]}[fname]
        tx = texts + defaults[len(texts):]
        out_sign = 1
        if sign < 0:   # all these are odd functions: f(−x) = −f(x)
            out_sign = -1
        if fname == "limit":
            lo, hi = consts
            tlo, thi = tx
            if sign < 0:
                lo, hi = -hi, -lo
                tlo, thi = (-Coef(thi, prec=1)).text, (-Coef(tlo, prec=1)).text
            params = {"low": lo, "high": hi}
            text = f"limit({xn.text}, {tlo}, {thi})"
            kind, label = "limit", "lim"
        elif fname == "deadband":
            params = {"width": consts[0]}
            text = f"deadband({xn.text}, {tx[0]})"
            kind, label = "deadband", "db"
        else:
            if fname == "relay":
                d, h, m = (consts + [0.0, 0.0, 1.0][len(consts):])[:3]
                params = {"deadband": d, "hysteresis": h, "magnitude": m, "levels": 3}
                text = f"relay({xn.text}, {tx[0]}, {tx[1]}, {tx[2]})"
            else:
                h, m = (consts + [0.0, 1.0][len(consts):])[:2]
                params = {"deadband": 0.0, "hysteresis": h, "magnitude": m, "levels": 2}
                text = f"relay2({xn.text}, {tx[0]}, {tx[1]})"
            kind, label = "relay", "relay"
        key = f"{kind}({x},{sorted(params.items())})"
        if key not in self.nodes:
            self.add(SigNode(key, kind, text, f"{label}_{xn.name}", (x,), params=params, where=self._where))
        return {(key,): Coef.number(float(out_sign))}

    def delay(self, arg: LinComb, time: LinComb, n: ast.AST) -> LinComb:
        """``delay(arg, T)``: a transport-delay element on ``±arg`` (a summer first when
        ``arg`` is a sum); linear, so ``delay(c·x, T) = c·delay(x, T)`` and the constant
        factor stays on the consumer's pot."""
        if not is_coef(time) or coef_of(time).varies:
            raise self.error("delay() needs a constant delay time to be patched",
                             "a constant number of problem seconds", n)
        T = self.value(coef_of(time))
        factor = Coef.number(1.0)
        aff = self.affine(arg)
        if aff is not None and aff[2].is_number and float(aff[2].text) == 0 and self.value(aff[1]) != 0:
            x, factor, _ = aff
        else:
            x, sign = self.signal(arg, n)
            factor = Coef.number(float(sign))
        key = f"delay({x},{T!r})"
        if key not in self.nodes:
            xn = self.nodes[x]
            self.add(SigNode(key, "delay", f"delay({xn.text}, {coef_of(time).text})", f"del_{xn.name}", (x,),
                             params={"time": T}, where=self._where))
        return {(key,): factor}

    def comparator(self, diff: LinComb, n: ast.AST) -> str:
        x, sign = self.signal(diff, n)
        if sign < 0:
            x = self.sum_node(diff)
        key = f"cmp({x})"
        if key not in self.nodes:
            xn = self.nodes[x]
            self.add(SigNode(key, "cmp", f"{_wrap(xn.text)} > 0", f"cmp_{xn.name}", (x,), where=self._where))
        return key


# ---------------------------------------------------------------------- helpers
def _place(problem: Problem, section: str, key: str) -> str | None:
    node = problem.raw.get(section) if problem.raw is not None else None
    return node.where(key) if hasattr(node, "where") else None


def add(a: LinComb, b: LinComb) -> LinComb:
    out = dict(a)
    for m, c in b.items():
        out[m] = out[m] + c if m in out else c
    return out


def neg(a: LinComb) -> LinComb:
    return {m: -c for m, c in a.items()}


def is_coef(lin: LinComb) -> bool:
    """Free of signals: a constant or a function of time."""
    return all(m == () for m in lin) or not lin


def coef_of(lin: LinComb) -> Coef:
    return lin.get((), Coef.number(0.0))


def canonical(lin: LinComb) -> str:
    return ";".join(f"{'*'.join(m)}:{c.text}" for m, c in sorted(lin.items(), key=lambda kv: kv[0]))


def _wrap(text: str) -> str:
    import re
    if re.match(r"^[A-Za-z_][A-Za-z0-9_]*$|^[0-9.]+$", text) or (
            re.match(r"^[A-Za-z_][A-Za-z0-9_]*\(.*\)$", text) and _balanced_call(text)):
        return text
    return f"({text})"


def _balanced_call(text: str) -> bool:
    depth = 0
    start = text.index("(")
    for i, ch in enumerate(text[start:], start):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and i != len(text) - 1:
            return False
    return True


def lin_text(lin: LinComb, nodes: dict[str, SigNode]) -> str:
    """A linear combination as expression text over the problem's names."""
    out = ""
    for mono, c in lin.items():
        if c.is_number and float(c.text) == 0.0:
            continue
        sig = "*".join(_wrap(nodes[k].text) for k in mono)
        if not sig:
            term = c
        else:
            term = c * Coef(sig, prec=3 if len(mono) == 1 and _wrap(nodes[mono[0]].text) == nodes[mono[0]].text
                            else 2)
        t = term.text
        if not out:
            out = t
        elif t.startswith("-"):
            out += " - " + (-term).wrapped(2)
        else:
            out += " + " + t
    return out or "0"
