"""Functions of time as ``function`` sources: a coefficient that depends on ``t`` only
through expressions (the problem's ``inputs:``, expression coefficients, time-only
defines) is rewritten as an expression of ``t`` alone (constants as numbers), which the
``function`` element evaluates at every integration stage: continuous, with no DAC
stairstep.  Coefficient *tables* — and anything else the element cannot compute (a
relay of time, a function table) — stay on multiplying DACs written by the digital side
at the interrupts, as the seed's hybrid programs do.
"""
from __future__ import annotations

import ast
import math

from ..problem import Problem, TimeTable

#: calls the function element's compiler accepts (besides ``table(u)``)
ALLOWED = {"sin", "cos", "tan", "exp", "log", "sqrt", "atan", "atan2", "abs", "sign", "min", "max", "limit",
           "step", "ramp", "pulse", "pulses"}


class _NotExpressible(Exception):
    pass


def function_source(problem: Problem, text: str) -> tuple[str, None] | None:
    """``(expr of t, None)`` realising the coefficient ``text``, or None (use a DAC)."""

    def sub(n: ast.AST) -> ast.AST:
        if isinstance(n, ast.Name):
            name = n.id
            if name == "t":
                return n
            if name == "pi":
                return ast.Constant(math.pi)
            if name in problem.constants:
                return ast.Constant(float(problem.constants[name]))
            if name in problem.inputs:
                return sub(problem.inputs[name].node)
            if name in problem.defines and name in problem.state_free_defines():
                return sub(problem.defines[name].node)
            c = problem.coefficients.get(name)
            if c is not None and not isinstance(c, TimeTable):
                return sub(c.node)
            raise _NotExpressible
        if isinstance(n, ast.Call):
            fname = getattr(n.func, "id", None)
            if fname not in ALLOWED:
                raise _NotExpressible
            return ast.Call(n.func, [sub(a) for a in n.args], [])
        if isinstance(n, (ast.BinOp,)):
            return ast.BinOp(sub(n.left), n.op, sub(n.right))
        if isinstance(n, ast.UnaryOp):
            return ast.UnaryOp(n.op, sub(n.operand))
        if isinstance(n, ast.Compare):
            return ast.Compare(sub(n.left), n.ops, [sub(c) for c in n.comparators])
        if isinstance(n, ast.Constant):
            return n
        raise _NotExpressible

    try:
        tree = sub(ast.parse(text, mode="eval").body)
    except (_NotExpressible, SyntaxError):
        return None
    return ast.unparse(ast.fix_missing_locations(tree)), None
