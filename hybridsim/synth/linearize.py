"""Linearisation about an operating point: A, B, C, D by numerical Jacobians.

Every column is a central difference refined by one Richardson step,

    D(h) = (f(x + h e) - f(x - h e)) / 2h,     J = (4 D(h/2) - D(h)) / 3,

with ``h = 1e-4 · max(|x_j|, typical_j)`` (a state's typical size is its
``max`` in the problem).  The step is controlled: when ``|D(h) - D(h/2)|`` is
large against the column (a kink inside the step, rounding) the step shrinks
by 10 and the column is redone, up to four times.  The result is *checked*
against plain central differences at a step ten times smaller; the largest
discrepancy (relative to the matrix norm) is reported.  Partitions follow seed
001 Eqs. 8-11 (helicopter, load, rod blocks; ``D = 0``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping

import numpy as np

from ..errors import InputError
from ..report.files import write_json, write_npz
from .operating_point import OperatingPoint
from .trim import TrimResult


@dataclass
class LinearModel:
    """``x' = A x + B u``, ``y = C x + D u`` about a trimmed point, with the names of everything."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    partition: dict[str, list[str]] = field(default_factory=dict)
    point: dict[str, float] = field(default_factory=dict)
    check: float = 0.0
    title: str = ""

    def block(self, matrix: str, rows: str, cols: str | None = None) -> np.ndarray:
        """A partition block, e.g. ``block('A', 'load', 'helicopter')`` = A_{H->L} (seed Eq. 8)."""
        M = getattr(self, matrix)
        ri = [self.states.index(s) for s in self.partition[rows]]
        if cols is None:
            return M[ri]
        ci = [self.states.index(s) for s in self.partition[cols]]
        return M[np.ix_(ri, ci)]

    def document(self) -> dict:
        return {"kind": "linear_model", "title": self.title, "states": self.states,
                "inputs": self.inputs, "outputs": self.outputs, "A": self.A.tolist(),
                "B": self.B.tolist(), "C": self.C.tolist(), "D": self.D.tolist(),
                "partition": self.partition, "point": self.point,
                "jacobian_check": self.check}

    def write(self, stem: Path) -> list[Path]:
        """``stem.json`` (names and matrices) and ``stem.npz`` (the matrices), each written whole."""
        stem = Path(stem)
        j = write_json(stem.with_suffix(".json"), self.document())
        n = write_npz(stem.with_suffix(".npz"), {"A": self.A, "B": self.B, "C": self.C, "D": self.D,
                                                  "states": np.array(self.states),
                                                  "inputs": np.array(self.inputs),
                                                  "outputs": np.array(self.outputs)})
        return [j, n]

    def state_space(self):
        """A ``control.StateSpace`` (python-control, optional); ``None`` when it is not installed."""
        try:
            import control
        except ImportError:
            return None
        return control.ss(self.A, self.B, self.C, self.D, states=self.states, inputs=self.inputs,
                          outputs=self.outputs)

    def frequency_response(self, inp: str, out: str, omega: np.ndarray) -> np.ndarray:
        """``G(jω)`` from input ``inp`` to output ``out`` (an output, else a state)."""
        if inp not in self.inputs:
            raise InputError(f"'{inp}' is not an input of the linear model",
                             expected="one of " + (", ".join(self.inputs) or "none (the model has no inputs)"))
        b = self.B[:, self.inputs.index(inp)]
        if out in self.outputs:
            c, d = self.C[self.outputs.index(out)], self.D[self.outputs.index(out), self.inputs.index(inp)]
        elif out in self.states:
            c, d = np.eye(len(self.states))[self.states.index(out)], 0.0
        else:
            raise InputError(f"'{out}' is neither an output nor a state of the linear model",
                             expected="one of " + ", ".join(self.outputs + self.states))
        n = len(self.states)
        return np.array([c @ np.linalg.solve(1j * w * np.eye(n) - self.A, b) + d for w in omega])


def load_linear_model(path: str | Path) -> LinearModel:
    """Read a linear model written by :meth:`LinearModel.write` (``.json`` or ``.npz``)."""
    import io
    import json

    from ..yamlio import read_input_bytes
    path = Path(path)
    # the shared reader: a regular file (a FIFO never blocks) of at most 32 MiB
    data = read_input_bytes(path, "linear model")
    try:
        if path.suffix == ".npz":
            with np.load(io.BytesIO(data)) as z:
                doc = {k: z[k] for k in z.files}
            doc = {k: (v.tolist() if v.dtype.kind in "US" else v) for k, v in doc.items()}
        else:
            doc = json.loads(data.decode("utf-8"))
        A, B = np.atleast_2d(np.asarray(doc["A"], float)), np.asarray(doc["B"], float)
        states, inputs = list(doc["states"]), list(doc["inputs"])
        C = np.asarray(doc.get("C", np.eye(len(states))), float)
        outputs = list(doc.get("outputs", states))
        D = np.asarray(doc.get("D", np.zeros((len(outputs), len(inputs)))), float)
    except (OSError, ValueError, KeyError, TypeError, IndexError, RecursionError) as exc:
        raise InputError(f"cannot read a linear model: {type(exc).__name__}: {exc}", file=str(path),
                         expected="a .json or .npz written by 'hybridsim linearize'") from None
    n = len(states)
    for name, M in (("A", A), ("B", B), ("C", C), ("D", D)):
        if not np.all(np.isfinite(M)):
            raise InputError(f"matrix {name} has an entry that is not finite", file=str(path),
                             expected="finite numbers")
    for what, names in (("state", states), ("input", inputs), ("output", outputs)):
        twice = sorted({str(x) for x in names if names.count(x) > 1})
        if twice:
            raise InputError(f"{what} '{twice[0]}' is listed twice", file=str(path),
                             expected=f"each {what} once")
    if A.shape != (n, n) or B.shape[0] != n or C.shape[1] != n:
        raise InputError(f"matrix shapes A {A.shape}, B {B.shape}, C {C.shape} for {n} states",
                         file=str(path), expected="A n x n, B n x m, C p x n")
    return LinearModel(A, B.reshape(n, -1), C, D, states, inputs, outputs,
                       dict(doc.get("partition", {})) if isinstance(doc.get("partition"), dict) else {},
                       title=str(doc.get("title", path.stem)))


def jacobian(fun: Callable[[np.ndarray], np.ndarray], z0: np.ndarray, typical: np.ndarray,
             rel_step: float = 1e-4) -> tuple[np.ndarray, np.ndarray]:
    """Richardson-refined central-difference Jacobian with step control, and a check.

    Returns ``(J, J_check)``: ``J_check`` is plain central differences at a step
    ten times smaller (an independent estimate to compare with).
    """
    z0 = np.asarray(z0, float)
    f0 = fun(z0)
    J = np.empty((f0.size, z0.size))
    Jc = np.empty_like(J)

    def central(j: int, h: float) -> np.ndarray:
        zp, zm = z0.copy(), z0.copy()
        zp[j] += h
        zm[j] -= h
        return (fun(zp) - fun(zm)) / (2 * h)

    for j in range(z0.size):
        h = rel_step * max(abs(z0[j]), typical[j])
        for _ in range(4):
            d1, d2 = central(j, h), central(j, h / 2)
            err = np.max(np.abs(d1 - d2))
            if err <= 1e-3 * max(np.max(np.abs(d2)), 1e-8):
                break
            h /= 10
        J[:, j] = (4 * d2 - d1) / 3
        Jc[:, j] = central(j, h / 10)
    return J, Jc


def linearize(point: OperatingPoint, trimmed: TrimResult | None = None) -> LinearModel:
    """A, B, C, D of the point's ``linearize`` section about the trimmed state."""
    model = point.model
    spec = point.linearize
    x_full = trimmed.x if trimmed is not None else point.x
    values = dict(trimmed.values if trimmed is not None else point.values)
    keep = [model.index(s) for s in spec.states]
    inputs = list(spec.inputs)
    env0 = model.env(x_full, values)
    u0 = np.array([float(env0[spec.inputs[k]]) for k in inputs])
    n, m = len(keep), len(inputs)

    def split(z: np.ndarray) -> tuple[np.ndarray, dict]:
        x = x_full.copy()
        x[keep] = z[:n]
        v = dict(values)
        v.update({spec.inputs[k]: float(z[n + i]) for i, k in enumerate(inputs)})
        return x, v

    def f(z: np.ndarray) -> np.ndarray:
        x, v = split(z)
        rhs = model.rhs(x, v)[keep]
        if not spec.outputs:
            return rhs
        env = model.env(x, v)
        return np.concatenate([rhs, [float(e(env)) for e in spec.outputs.values()]])

    z0 = np.concatenate([x_full[keep], u0])
    typical = np.concatenate([model.scale()[keep], np.maximum(1.0, np.abs(u0))])
    J, Jc = jacobian(f, z0, typical)
    A, B = J[:n, :n], J[:n, n:]
    if spec.outputs:
        C, D = J[n:, :n], J[n:, n:]
        outputs = list(spec.outputs)
    else:
        C, D = np.eye(n), np.zeros((n, m))
        outputs = list(spec.states)
    check = float(np.max(np.abs(J - Jc)) / max(np.max(np.abs(J)), 1e-300))
    partition = {g: [s for s in members if s in spec.states] for g, members in spec.partition.items()}
    point_doc = {s: float(x_full[model.index(s)]) for s in model.names}
    point_doc.update({k: float(v) for k, v in values.items()})
    point_doc.update({k: float(v) for k, v in point.settings.items()})
    return LinearModel(A, B, C, D, list(spec.states), inputs, outputs, partition, point_doc, check,
                       point.title)


def step_response_check(point: OperatingPoint, trimmed: TrimResult, lin: LinearModel, inp: str,
                        amplitude: float, length: float, samples: int = 401
                        ) -> dict[str, object]:
    """The nonlinear run (digital simulation) against the linear model for a small input step.

    Both start at the trim; input ``inp`` steps by ``amplitude`` at t = 0.  The
    mismatch of every state's deviation is measured against the largest
    deviation the linear model predicts for that state ("% of the input's
    effect"); states the input hardly moves (below 1e-6 of its typical size) are
    not scored.
    """
    import scipy.linalg

    from ..tape.digital_sim import simulate
    from ..tape.expressions import parse
    if inp not in lin.inputs:
        raise InputError(f"unknown input '{inp}'", expected="one of " + ", ".join(lin.inputs))
    model = point.model
    prob = model.problem
    target = point.linearize.inputs[inp]
    base = model.env(trimmed.x, trimmed.values)[target]
    consts = {**prob.constants, **{k: v for k, v in trimmed.values.items() if k in prob.constants}}
    from dataclasses import replace as dc_replace
    states = {s: dc_replace(st, ic=float(trimmed.x[model.index(s)])) for s, st in prob.states.items()}
    inputs = dict(prob.inputs)
    if target in inputs:
        inputs[target] = parse(repr(float(base + amplitude)), what="step input")
    else:
        consts[target] = float(base + amplitude)
    nl = dc_replace(prob, constants=consts, states=states, inputs=inputs)
    ref = simulate(nl, length, rtol=1e-11)
    t = np.linspace(0.0, length, samples)
    sol = ref.states_at(t)
    # linear: exact discretisation of a step input
    n = lin.A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = lin.A
    M[:n, n] = lin.B[:, lin.inputs.index(inp)] * amplitude
    Phi = scipy.linalg.expm(M * (t[1] - t[0]))
    X = np.zeros((samples, n))
    z = np.zeros(n + 1)
    z[n] = 1.0
    for k in range(1, samples):
        z = Phi @ z
        X[k] = z[:n]
    scale = model.scale()
    per_state = {}
    for i, s in enumerate(lin.states):
        dev = sol[s] - trimmed.x[model.index(s)]
        effect = float(np.max(np.abs(X[:, i])))
        if effect < 1e-6 * scale[model.index(s)]:
            continue
        per_state[s] = float(np.max(np.abs(dev - X[:, i])) / effect)
    if not per_state:
        raise InputError(f"a step of {amplitude:g} on '{inp}' moves no state measurably in {length:g} s",
                         expected="a larger amplitude, or a longer --check-length")
    worst = max(per_state, key=per_state.get)
    return {"input": inp, "amplitude": amplitude, "length": length, "per_state": per_state,
            "worst_state": worst, "worst": per_state[worst], "t": t,
            "nonlinear": {s: sol[s] - trimmed.x[model.index(s)] for s in lin.states},
            "linear": {s: X[:, i] for i, s in enumerate(lin.states)}}


def trim_and_linearize(point: OperatingPoint) -> tuple[TrimResult, LinearModel]:
    """The point trimmed (Newton), and A, B, C, D about the trim."""
    from .trim import trim
    res = trim(point)
    return res, linearize(point, res)


def linear_model_of_file(path: str | Path, constants: Mapping[str, float] | None = None
                         ) -> tuple[LinearModel, dict, OperatingPoint | None]:
    """The linear model a file names, its mode classes, and its operating point (if any).

    The file is a linear model written by ``hybridsim linearize`` (.json/.npz), an
    operating-point file (trimmed and linearised, ``constants`` set), a ``synth``
    output-feedback file (its plant) or a problem file (linearised at its ICs)."""
    from ..yamlio import load_yaml
    from .operating_point import Model, load_operating_point, problem_with_constants
    path = Path(path)
    constants = dict(constants or {})
    if path.suffix in (".json", ".npz"):
        lin = load_linear_model(path)
        return lin, dict(lin.partition), None
    doc = load_yaml(path, "file")
    if doc.get("kind") == "operating_point":
        point = load_operating_point(path, constants)
        lin = trim_and_linearize(point)[1]
        return lin, point.classes or lin.partition, point
    if doc.get("kind") == "output_feedback":
        from .inputs import load_output_feedback_problem
        ofp = load_output_feedback_problem(path)
        return (LinearModel(ofp.plant.A, ofp.plant.B, ofp.plant.C, np.zeros((len(ofp.outputs), len(ofp.inputs))),
                            ofp.states, ofp.inputs, ofp.outputs, title=path.stem), {}, None)
    if "problem" in doc:
        prob = problem_with_constants(path, constants)
        model = Model(prob)
        A, _ = jacobian(lambda x: model.rhs(x), model.x0(), model.scale())
        return LinearModel(A, np.zeros((len(model.names), 0)), np.eye(len(model.names)),
                           np.zeros((len(model.names), 0)), model.names, [], model.names,
                           title=prob.name), {}, None
    raise InputError("not a file 'modes' can read", file=str(path),
                     expected="a linear model (.json/.npz), kind: operating_point, kind: output_feedback, "
                              "or a problem file (problem: 1)")

