"""An operating point of a problem: the file that says where to trim and linearise.

An operating-point file (YAML)::

    kind: operating_point
    problem: sling_load.yaml             # a problem file (relative to this file)
    set: {V_kt: 60, m_L: 3000}           # constants; constants derived from them are re-derived
    states: {u_H: V, dz: l_S}            # state values (numbers or expressions over constants);
                                         # other states start at their problem ICs
    time: 0                              # problem time of the operating point
    trim:                                # optional: Newton on the equations of motion
      free: {th_H: 0, dc_trim: 60}       # unknowns (states or constants) with first guesses
      residuals: [u_H, w_H]              # states whose derivatives must vanish (as many as free)
      tolerance: 1.0e-8                  # max |residual| accepted
      max_iter: 50
    linearize:
      states: [x_H, u_H, ...]            # order / subset of the states (default: all)
      inputs: {dc: dc_u, db: db_u}       # input name -> the problem input or constant perturbed
      outputs: {x: "x_H - X_trgt"}       # output expressions (default: every state)
      partition: {helicopter: [...], load: [...]}   # state groups (seed Eq. 8)
    modes:
      classes: {pendulum: [dx, dy], rigid-body: [u_H]}   # mode classes by state groups
      expected: {pendulum: "sqrt(g/l_S*(1 + m_L/m_H))"}  # natural frequency a class should have
    output: ../../out/sling_load          # where the commands write (default ./out/NAME)

:class:`Model` evaluates the problem's right-hand side as a function of a state
vector and of overridden constants and inputs; trim and linearisation work on it.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import InputError
from ..tape.expressions import Expr, parse
from ..tape.problem import BUILTINS, Problem, load_problem, problem_from_mapping
from ..yamlio import Node, Seq, as_number, load_yaml

SPEC_KEYS = {"kind", "title", "problem", "set", "states", "time", "trim", "linearize", "modes",
             "output", "source"}


class Model:
    """The problem's equations as ``f(x, values)``: a state vector and overridden names."""

    def __init__(self, problem: Problem, time: float = 0.0) -> None:
        self.problem = problem
        self.names = problem.state_names
        self.time = float(time)
        self._eqs = [problem.equations[s] for s in self.names]

    def env(self, x: np.ndarray, values: Mapping[str, float] | None = None) -> dict:
        """The evaluation environment: constants, coefficients, inputs (overridden by
        ``values``), then the states ``x``."""
        values = values or {}
        p = self.problem
        consts = {k: v for k, v in values.items() if k in p.constants}
        prob = replace(p, constants={**p.constants, **consts}) if consts else p
        env: dict = {"pi": math.pi, "t": self.time, **prob.constants}
        for name, c in prob.coefficients.items():
            env[name] = values[name] if name in values else (
                c(self.time) if not isinstance(c, Expr) else c(env))
        for name, e in prob.inputs.items():
            env[name] = values[name] if name in values else e(env)
        env.update(zip(self.names, (float(v) for v in x)))
        for name, e in prob.defines.items():          # intermediate variables, in order
            if name not in env:
                env[name] = e(env)
        return env

    def rhs(self, x: np.ndarray, values: Mapping[str, float] | None = None) -> np.ndarray:
        env = self.env(x, values)
        return np.array([float(e(env)) for e in self._eqs])

    def x0(self) -> np.ndarray:
        return np.array([self.problem.states[s].ic for s in self.names], float)

    def scale(self) -> np.ndarray:
        """A typical magnitude of each state (its max, else 1), for difference steps."""
        return np.array([self.problem.states[s].max or 1.0 for s in self.names], float)

    def index(self, name: str) -> int:
        return self.names.index(name)


@dataclass
class TrimSpec:
    free: dict[str, float]
    residuals: list[str]
    tolerance: float = 1e-8
    max_iter: int = 50


@dataclass
class LinearizeSpec:
    states: list[str]
    inputs: dict[str, str]
    outputs: dict[str, Expr]
    partition: dict[str, list[str]]


@dataclass
class OperatingPoint:
    """A parsed operating-point file: the model, the point, what to trim and linearise."""

    file: str
    title: str
    model: Model
    x: np.ndarray
    values: dict[str, float]
    trim: TrimSpec | None
    linearize: LinearizeSpec
    classes: dict[str, list[str]] = field(default_factory=dict)
    expected: dict[str, Expr] = field(default_factory=dict)
    output: Path | None = None
    settings: dict[str, float] = field(default_factory=dict)

    @property
    def problem(self) -> Problem:
        return self.model.problem

    def expected_values(self) -> dict[str, float]:
        env = self.model.env(self.x, self.values)
        return {k: float(e(env)) for k, e in self.expected.items()}


def parse_assignments(items: list[str] | None, what: str = "--set") -> dict[str, float]:
    """``["m_L=3000", "l_S=7"]`` -> ``{"m_L": 3000.0, "l_S": 7.0}`` (one clear error if malformed)."""
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        number = as_number(value.strip()) if sep else None
        if not sep or not name.strip() or number is None or not np.isfinite(number):
            raise InputError(f"{what} '{item}' is not NAME=NUMBER", place=what,
                             expected="NAME=NUMBER with a finite number")
        out[name.strip()] = float(number)
    return out


def load_operating_point(path: str | Path, overrides: Mapping[str, float] | None = None
                         ) -> OperatingPoint:
    """Read an operating-point file; ``overrides`` are applied as if they were in ``set:``."""
    path = Path(path)
    doc = load_yaml(path, "operating-point file")
    file = str(path)
    doc.unknown_keys(SPEC_KEYS, "an operating-point file")
    kind = doc.get_typed("kind", str, "a string")
    if kind != "operating_point":
        raise doc.error("kind", f"kind is {kind!r}", "kind: operating_point")
    base = path.resolve().parent
    prob_name = doc.need("problem", str, "the path of a problem file")
    prob_path = Path(prob_name) if Path(prob_name).is_absolute() else base / prob_name
    if not prob_path.exists():
        raise doc.error("problem", f"problem file '{prob_name}' not found", "a path relative to this file")
    setn = doc.get_typed("set", dict, "a mapping constant: number", Node())
    sets: dict[str, float] = {}
    for k in setn:
        sets[k] = setn.number(k)
    sets.update(overrides or {})
    problem = problem_with_constants(prob_path, sets, file, doc.where("set"))
    time = doc.number("time", 0.0)
    model = Model(problem, time)
    x = model.x0()
    known = set(problem.constants) | set(BUILTINS)
    cenv = {**BUILTINS, **problem.constants}
    snode = doc.get_typed("states", dict, "a mapping state: value", Node())
    for k, v in snode.items():
        if k not in problem.states:
            raise snode.error(k, f"'{k}' is not a state of {prob_path.name}", "one of " + ", ".join(model.names))
        x[model.index(k)] = _value(v, known, cenv, file, snode.where(k), f"state '{k}'")
    values: dict[str, float] = {}
    trim = None
    tnode = doc.get_typed("trim", dict, "a mapping free, residuals, tolerance", None)
    if tnode is not None:
        tnode.unknown_keys({"free", "residuals", "tolerance", "max_iter"}, "the trim section")
        fnode = tnode.need("free", dict, "a mapping of unknown: first guess")
        free: dict[str, float] = {}
        for k, v in fnode.items():
            if k not in problem.states and k not in problem.constants:
                raise fnode.error(k, f"trim unknown '{k}' is neither a state nor a constant",
                                  "a state or a constant of the problem")
            free[k] = _value(v, known, cenv, file, fnode.where(k), f"first guess of '{k}'")
        res = tnode.need("residuals", list, "a list of states")
        residuals = [str(r) for r in res]
        for i, r in enumerate(residuals):
            if r not in problem.states:
                raise InputError(f"residual '{r}' is not a state", file=file,
                                 place=f"line {res.line_of(i) if isinstance(res, Seq) else tnode.line}",
                                 expected="a state whose derivative must vanish")
        if len(residuals) != len(free) or not free:
            raise tnode.error("residuals", f"{len(free)} unknowns and {len(residuals)} residuals",
                              "as many residual states as free unknowns (at least one)")
        tol = tnode.number("tolerance", 1e-8, positive=True)
        max_iter = tnode.get_typed("max_iter", int, "an integer", 50)
        if not 1 <= max_iter <= 10000:
            raise tnode.error("max_iter", f"max_iter is {max_iter}", "1 to 10000")
        trim = TrimSpec(free, residuals, tol, max_iter)
        for k, v in free.items():
            if k in problem.states:
                x[model.index(k)] = v
            else:
                values[k] = v
    lin = _linearize_section(doc, problem, model, file)
    classes: dict[str, list[str]] = {}
    expected: dict[str, Expr] = {}
    mnode = doc.get_typed("modes", dict, "a mapping classes, expected", None)
    if mnode is not None:
        mnode.unknown_keys({"classes", "expected"}, "the modes section")
        cnode = mnode.get_typed("classes", dict, "a mapping class: [states]", Node())
        for k, v in cnode.items():
            classes[str(k)] = _state_list(cnode, k, v, model.names)
        enode = mnode.get_typed("expected", dict, "a mapping class: expression", Node())
        for k, v in enode.items():
            if k not in classes:
                raise enode.error(k, f"expected frequency for unknown class '{k}'", "a class in modes.classes")
            expected[str(k)] = parse(v, known=known, file=file, place=enode.where(k),
                                     what=f"expected frequency of '{k}'")
    out = doc.get_typed("output", str, "a directory", None)
    return OperatingPoint(file=file, title=str(doc.get("title") or path.stem), model=model, x=x,
                          values=values, trim=trim, linearize=lin, classes=classes, expected=expected,
                          output=(base / out) if out else None, settings=sets)


def problem_with_constants(path: Path, constants: Mapping[str, float], file: str | None = None,
                           place: str | None = None) -> Problem:
    """Load a problem with some constants replaced; constants defined from them follow."""
    if not constants:
        return load_problem(path)
    data = load_yaml(path, "problem file")
    cnode = data.get("constants")
    if not isinstance(cnode, dict):
        raise InputError("the problem has no constants to set", file=file, place=place,
                         expected="names of constants of the problem")
    new = copy.copy(cnode)
    for k, v in constants.items():
        if k not in cnode:
            raise InputError(f"'{k}' is not a constant of {Path(path).name}", file=file, place=place,
                             expected="one of " + ", ".join(cnode))
        new[k] = float(v)
    data["constants"] = new
    return problem_from_mapping(data, str(path))


def _value(v: Any, known: set[str], env: dict, file: str, place: str, what: str) -> float:
    e = parse(v, known=known, file=file, place=place, what=what)
    value = float(e(env))
    if not np.isfinite(value):
        raise InputError(f"{what} is {value}", file=file, place=place, expected="a finite value")
    return value


def _state_list(node: Node, key: str, value: Any, states: list[str]) -> list[str]:
    if not isinstance(value, list) or not value:
        raise node.error(key, f"'{key}' is {value!r}", "a non-empty list of states")
    for s in value:
        if s not in states:
            raise node.error(key, f"'{s}' in '{key}' is not a state", "states of the problem")
    return [str(s) for s in value]


def _linearize_section(doc: Node, problem: Problem, model: Model, file: str) -> LinearizeSpec:
    lnode = doc.get_typed("linearize", dict, "a mapping states, inputs, outputs, partition", Node())
    lnode.unknown_keys({"states", "inputs", "outputs", "partition"}, "the linearize section")
    states = _state_list(lnode, "states", lnode["states"], model.names) if "states" in lnode \
        else list(model.names)
    inode = lnode.get_typed("inputs", dict, "a mapping input name: problem input or constant", Node())
    inputs: dict[str, str] = {}
    for k, v in inode.items():
        if not isinstance(v, str) or (v not in problem.inputs and v not in problem.constants):
            raise inode.error(k, f"input '{k}' perturbs {v!r}", "an input or constant of the problem")
        inputs[str(k)] = v
    known = problem.known_names()
    onode = lnode.get_typed("outputs", dict, "a mapping output name: expression", Node())
    outputs = {str(k): parse(v, known=known, tables=problem.functions, file=file, place=onode.where(k),
                             what=f"output '{k}'") for k, v in onode.items()}
    pnode = lnode.get_typed("partition", dict, "a mapping group: [states]", Node())
    partition = {str(k): _state_list(pnode, k, v, model.names) for k, v in pnode.items()}
    return LinearizeSpec(states, inputs, outputs, partition)

