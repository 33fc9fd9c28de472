"""Scaling and table setup (seed Section 5.3): from a problem and its annotated
patch to pot settings, integrator rates, ICs, DAC tables and static-check values.

How a patch says what it realises
---------------------------------
* every amplifier output may carry ``represents: "<expression>"`` — the problem
  quantity whose value divided by the output's *scale* is the output in MU
  (``represents: "-v"`` on an integrator whose output is −v/V MU).  Inverters,
  limiters, dead-bands, ADCs and multipliers derive it from their inputs when not
  given; ``scale:`` gives the full-scale value, else it is the state's maximum
  (for ±c·state), derived (inverter: its input's; multiplier: the product), or
  estimated from the digital simulation (largest magnitude × margin, rounded up
  to two significant digits);
* a pot or DAC may carry ``realises: "<coefficient expression>"`` (``"k/m"``,
  ``"c"`` for a time-varying ``c``); without it the coefficient is found from the
  equation.  A DAC with no input is a forcing function: ``represents: "u"``.

For each summing junction the program finds, by exact least squares on random
points of the state space, the coefficient ``a`` the equation puts on every
input ``r·e`` (realised coefficient × represented input) and computes::

    integrator:  setting = −a·r · X_in·β / (X_out·rate·gain)
    summer:      setting = −a·r · X_in / (X_out·gain)

(the minus is the inverting junction).  A negative setting is a sign error in
the wiring, a direct wire must come out at exactly 1, a pot above 1 is
impossible (the listing says which input gain fixes it), a pot below the
tolerance is poorly scaled, a DAC table beyond ±1 clips.  Integrator rates
are chosen (``rates: auto``) as the lowest machine setting that keeps every
pot on the integrator at or below 1.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ExpressionError, ScalingError
from ..machine.components import MACHINE_GAINS, RATE_SETTINGS
from ..machine.layout import quantise_pot
from ..machine.patchboard import Patch, load_patchboard
from .expressions import Expr, fmt, linear_coefficients, parse
from .problem import Problem
from .runtape import default_interrupt

SUMMING = ("integrator", "summer", "inverter")


def nice_ceil(x: float, digits: int = 2) -> float:
    """Round up to ``digits`` significant digits (1.37 → 1.4, 0.0123 → 0.013)."""
    if x <= 0 or not math.isfinite(x):
        return 1.0
    e = math.floor(math.log10(x)) - digits + 1
    q = 10.0 ** e
    v = math.ceil(x / q - 1e-9) * q
    return float(f"{v:.{digits}g}")


#: The mantissas a programmer rounds a scale factor up to (1, 2, 2.5, 5 × 10ⁿ).
ROUND_MANTISSAS = (1.0, 2.0, 2.5, 5.0, 10.0)
#: Relative rounding error of a dialled pot (or of a DAC's LSB against its signal) that is
#: flagged, unless the problem's ``scaling: {pot_tolerance}`` says otherwise.
POT_TOLERANCE = 1e-3
#: Pot settings (and DAC peaks) below this are poorly scaled (``scaling: {low_setting}``).
LOW_SETTING = 0.05


def round_scale(x: float) -> float:
    """Round a scale factor up to 1, 2, 2.5 or 5 × 10ⁿ, as a programmer would (1.37 → 2,
    0.0123 → 0.02, 96 → 100, 2.6 → 5): with round maxima, a coefficient that is a round
    number gives a pot that is exactly settable at four digits."""
    if x <= 0 or not math.isfinite(x):
        return 1.0
    e = math.floor(math.log10(x))
    for m in ROUND_MANTISSAS:
        v = float(f"{m * 10.0 ** e:.12g}")
        if v >= x * (1 - 1e-12):
            return v
    return float(f"{10.0 ** (e + 1):.12g}")


def settable(setting: float, resolution: float) -> tuple[float, float]:
    """``(dialled, relative error)`` of a pot asked for ``setting`` at ``resolution``
    (resolution 0: exact)."""
    dialled = quantise_pot(setting, resolution)
    if resolution <= 0 or setting == 0:
        return dialled, 0.0
    err = abs(dialled - setting) / abs(setting)
    return dialled, (0.0 if err < 1e-12 else err)     # a multiple of the step, up to rounding


def dac_lsb(bits: float, peak_mu: float) -> tuple[float, float]:
    """``(LSB in MU, LSB relative to the signal's peak)`` of a DAC of ``bits`` carrying a
    signal of largest magnitude ``peak_mu`` (two's complement over −1…+1: LSB = 2^(1−bits))."""
    lsb = 2.0 ** (1.0 - bits)
    return lsb, (lsb / peak_mu if peak_mu > 0 else math.inf)


@dataclass
class Signal:
    id: str
    kind: str
    expr: Expr | None
    scale: float = 1.0
    scale_from: str = ""


@dataclass
class Term:
    """One input of a summing junction: gain · [pot|dac] · source."""

    target: str
    index: int
    gain: float
    via: str | None           # pot or DAC id, or None for a direct wire
    source: str               # the represented signal feeding it
    realises: Expr | None
    a: float = 0.0            # coefficient the equation puts on r·e_source
    factor: float = 1.0       # X_src·β/(X_out·rate·gain) (integrator) or X_src/(X_out·gain)


@dataclass
class Setting:
    """One line of the pot listing."""

    id: str
    kind: str                 # pot | dac
    target: str
    expression: str
    value: float              # the coefficient (constant, or its largest magnitude)
    setting: float            # pot setting, or the largest |DAC value| in MU
    gain: float
    flag: str = "ok"          # ok | >1 | low | sign | clip | mismatch | rounding | coarse
    advice: str = ""
    dialled: float | None = None      # pot: the setting the servo reaches (its resolution)
    error: float = 0.0                # pot: |dialled − setting|/setting; DAC: LSB / peak
    resolution: float = 0.0           # pot: setting step; DAC: LSB in MU
    table: np.ndarray | None = None   # DAC: coefficient values at the update points
    dac_scale: float = 1.0            # DAC: MU per coefficient unit


@dataclass
class Scaling:
    problem: Problem
    patch: Patch
    signals: dict[str, Signal]
    maxima: dict[str, float]
    maxima_from: dict[str, str]
    rates: dict[str, float] = field(default_factory=dict)
    terms: list[Term] = field(default_factory=list)
    settings: dict[str, Setting] = field(default_factory=dict)
    ics: dict[str, float] = field(default_factory=dict)
    update_points: np.ndarray | None = None
    faults: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    reference: Any = None
    pot_tolerance: float = POT_TOLERANCE

    @property
    def beta(self) -> float:
        return self.problem.time_scale

    # --------------------------------------------------------- values from the equations
    def expected(self, states: dict[str, float], t: float = 0.0) -> dict[str, dict[str, float]]:
        """Every output (MU) and integrator derivative (MU per problem s) from the equations."""
        p = self.problem
        env = p.env(t, states)
        f = p.rhs(env)
        out: dict[str, dict[str, float]] = {}
        for sid, sig in self.signals.items():
            if sig.expr is None:
                continue
            row = {"output": float(sig.expr(env)) / sig.scale}
            if sig.kind == "integrator":
                coeffs, _ = linear_coefficients(sig.expr, p.state_names, env)
                row["derivative"] = sum(c * float(f[s]) for s, c in coeffs.items()) / sig.scale
            out[sid] = row
        for st in self.settings.values():
            term = next((tm for tm in self.terms if tm.via == st.id), None)
            if term is None:      # a forcing DAC (no input): the signal it represents
                sig = self.signals[st.id]
                out[st.id] = {"output": float(sig.expr(env)) / sig.scale}
                continue
            src = self.signals[term.source]
            r = 1.0 if term.realises is None else float(term.realises(env))
            k = -term.a * r * term.factor
            out[st.id] = {"output": k * float(src.expr(env)) / src.scale}
        return out

    def test_states(self) -> dict[str, float]:
        """Non-zero test values (fractions of each maximum) so that every path carries signal."""
        fr = [0.5, -0.4, 0.3, -0.6, 0.45, -0.35, 0.55, -0.25]
        return {s: fr[i % len(fr)] * self.maxima[s] for i, s in enumerate(self.problem.states)}


def _margin(problem: Problem) -> float:
    m = problem.scaling.get("margin", 1.2)
    if isinstance(m, bool) or not isinstance(m, (int, float)) or not 1.0 <= m <= 100.0:
        raise problem.scaling.error("margin", f"margin {m!r}", "a number from 1 to 100 (1.2 = 20 % headroom)")
    return float(m)


def estimate_length(problem: Problem) -> float:
    """Problem seconds of the digital simulation that estimates scales (``scaling:
    estimate_length``, default the whole run): a long problem's scales from its first part."""
    length = float(problem.run["length"])
    v = problem.scaling.get("estimate_length", length)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not 0 < v <= length:
        raise problem.scaling.error("estimate_length", f"estimate_length {v!r}",
                                    f"problem seconds, more than 0 and at most the run length {length:g}")
    return float(v)


def coefficient_grid(problem: Problem, reference) -> np.ndarray:
    """Times at which coefficients are scanned for their largest magnitude: the whole run
    (and the digital simulation's own points), whatever span the simulation covered."""
    return np.union1d(reference.grid(), np.linspace(0.0, float(problem.run["length"]), 4001))


def state_maxima(problem: Problem, reference) -> tuple[dict[str, float], dict[str, str]]:
    """Every state's full scale: given, or the digital simulation's peak × margin (rounded up)."""
    margin = _margin(problem)
    est = reference.maxima()
    maxima, maxima_from = {}, {}
    for s, st in problem.states.items():
        if st.max is not None:
            maxima[s], maxima_from[s] = st.max, "given"
        else:
            maxima[s] = round_scale(max(est[s], 1e-12) * margin)
            maxima_from[s] = f"estimated: peak {fmt(est[s], 4)} × margin {margin:g}"
    return maxima, maxima_from


def _fraction(problem: Problem, key: str, default: float) -> float:
    v = problem.scaling.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 < v < 1.0:
        raise problem.scaling.error(key, f"{key} {v!r}", "a number between 0 and 1 (exclusive)")
    return float(v)


def _exact_count(sc: Scaling) -> int:
    return sum(1 for st in sc.settings.values() if st.kind == "pot" and st.dialled is not None and st.error == 0.0)


def ladder_up(x: float, steps: int) -> float:
    """``steps`` rungs up the 1, 2, 2.5, 5 × 10ⁿ ladder from the round number ``x``."""
    for _ in range(steps):
        x = round_scale(x * (1 + 1e-9))
    return x


def scale_problem(problem: Problem, patch: Patch | None = None, reference=None) -> Scaling:
    """Compute scales, rates, pot settings, DAC tables and ICs (raises on impossible wiring).

    Where pots come out not exactly settable and some maxima were estimated (not given), the
    next one or two round numbers up the ladder are tried for those maxima (at most a factor
    2.5 more headroom), as a programmer would, and the choice that makes the most pots exact
    is kept (``scaling: {exact_pots: false}`` keeps the first round numbers)."""
    patch = patch or load_patchboard(problem.patchboard)
    sc = _scale(problem, patch, reference)
    prefer = problem.scaling.get("exact_pots", True)
    if not isinstance(prefer, bool):
        raise problem.scaling.error("exact_pots", f"exact_pots {prefer!r}", "true or false")
    pots = [st for st in sc.settings.values() if st.kind == "pot"]
    free = [s for s in problem.states if sc.maxima_from[s] != "given"][:4]
    if not prefer or not free or sc.faults or _exact_count(sc) == len(pots):
        return sc
    import itertools
    best, best_key = sc, (_exact_count(sc), 0)
    saved = {s: problem.states[s].max for s in free}
    try:
        for steps in itertools.product(range(3), repeat=len(free)):
            if not any(steps):
                continue
            for s, k in zip(free, steps):
                problem.states[s].max = ladder_up(sc.maxima[s], k)
            try:
                alt = _scale(problem, patch, sc.reference)
            except ScalingError:
                continue
            key = (_exact_count(alt), -sum(steps))
            if not alt.faults and key > best_key:
                best, best_key = alt, key
    finally:
        for s, v in saved.items():
            problem.states[s].max = v
    if best is sc:
        return sc
    raised = []
    for s in free:
        if best.maxima[s] != sc.maxima[s]:
            best.maxima_from[s] = f"{sc.maxima_from[s]}, rounded up to {sc.maxima[s]:g} then raised to " \
                                  f"{best.maxima[s]:g} so that pots come out exact"
            raised.append(f"{s} {sc.maxima[s]:g} → {best.maxima[s]:g}")
        else:
            best.maxima_from[s] = sc.maxima_from[s]
    best.notes.insert(0, f"estimated maxima raised for exactly settable pots: {', '.join(raised)} "
                         f"({_exact_count(sc)} → {_exact_count(best)} of {len(pots)} pots exact)")
    return best


def _scale(problem: Problem, patch: Patch, reference=None) -> Scaling:
    """One scaling with the maxima as they stand (given, else estimated and rounded up)."""
    from .digital_sim import simulate
    pfile = patch.file
    known = problem.known_names()
    tables = problem.functions
    margin = _margin(problem)
    tol = _fraction(problem, "low_setting", LOW_SETTING)
    pot_tol = _fraction(problem, "pot_tolerance", POT_TOLERANCE)
    rates_mode = problem.scaling.get("rates", "auto")
    if rates_mode not in ("auto", "patch"):
        raise problem.scaling.error("rates", f"rates {rates_mode!r}", "auto or patch")
    # annotations
    exprs: dict[str, Expr] = {}
    realises: dict[str, Expr] = {}
    for c in patch.components.values():
        for key, store in (("represents", exprs), ("realises", realises)):
            if key in c.notes:
                try:
                    store[c.id] = parse(c.notes[key], known=known, tables=tables, file=pfile,
                                        place=patch.place(c.id), what=f"'{key}' of '{c.id}'")
                except ExpressionError:
                    raise
    if reference is None:
        reference = simulate(problem, estimate_length(problem))
    maxima, maxima_from = state_maxima(problem, reference)
    sc = Scaling(problem, patch, {}, maxima, maxima_from, reference=reference, pot_tolerance=pot_tol)
    length = float(problem.run["length"])
    interrupt = float(problem.run.get("interrupt") or default_interrupt(length, float(problem.run["step"])))
    sc.update_points = np.arange(int(round(length / interrupt))) * interrupt
    tgrid = coefficient_grid(problem, reference)
    # signals: represented expressions and their scales, in evaluation order
    for cid in patch.order:
        c = patch[cid]
        e = exprs.get(cid)
        scale = c.notes.get("scale")
        src = None
        if e is None:
            if c.kind == "inverter" and c.inputs and c.inputs[0].gain == 1.0:
                src = sc.signals.get(c.inputs[0].source)
                if src and src.expr is not None:
                    e = parse(f"-({src.expr.text})", known=known, tables=tables, what=f"'{cid}'")
            elif c.kind == "function" and "time" not in c.tables:
                # a function of problem time represents its own expression, at its scale
                e = parse(c.spec["expr"], known=known, tables=tables, what=f"'expr' of '{cid}'")
                if scale is None:
                    scale = c.params["scale"]
            elif c.kind in ("abs", "sign", "min", "max"):
                ports = {k: sc.signals.get(w.source) for k, w in c.ports.items()}
                if all(s is not None and s.expr is not None for s in ports.values()):
                    if c.kind in ("abs", "sign"):
                        e = parse(f"{c.kind}({ports['input'].expr.text})", known=known, tables=tables,
                                  what=f"'{cid}'")
                        if c.kind == "sign" and scale is None:
                            scale = 1.0
                    elif ports["a"].scale == ports["b"].scale:   # min/max of MU = of the quantities
                        e = parse(f"{c.kind}({ports['a'].expr.text}, {ports['b'].expr.text})",
                                  known=known, tables=tables, what=f"'{cid}'")
            elif c.kind in ("limiter", "deadband", "adc", "multiplier"):
                ports = {k: sc.signals.get(w.source) for k, w in c.ports.items()}
                if all(s is not None and s.expr is not None for s in ports.values()):
                    if c.kind == "multiplier":
                        e = parse(f"({ports['x'].expr.text})*({ports['y'].expr.text})", known=known,
                                  tables=tables, what=f"'{cid}'")
                    else:
                        s0 = ports["input"]
                        X = s0.scale
                        text = {"limiter": f"limit({s0.expr.text}, {c.params.get('low', -1) * X!r}, "
                                           f"{c.params.get('high', 1) * X!r})",
                                "deadband": f"deadband({s0.expr.text}, {c.params.get('width', 0) * X!r})",
                                "adc": s0.expr.text}[c.kind]
                        e = parse(text, known=known, tables=tables, what=f"'{cid}'")
        if e is None:
            if c.kind in SUMMING or c.kind == "multiplier":
                raise ScalingError(f"{c.kind} '{cid}' does not say what it represents", file=pfile,
                                   place=patch.place(cid),
                                   expected="represents: \"<expression over problem variables>\"")
            sc.signals[cid] = Signal(cid, c.kind, None)
            continue
        how = ""
        if scale is not None:
            if isinstance(scale, bool) or not isinstance(scale, (int, float)) or scale <= 0:
                raise ScalingError(f"scale of '{cid}' is {scale!r}", file=pfile, place=patch.place(cid),
                                   expected="a positive number")
            X, how = float(scale), "given"
        else:
            lin = _single_state(e, problem)
            if lin is not None:
                X, how = abs(lin[1]) * maxima[lin[0]], f"max of {lin[0]}"
            elif c.kind in ("inverter", "limiter", "deadband", "adc", "abs", "min", "max") and (src or c.ports):
                s0 = src or sc.signals[next(iter(c.ports.values())).source]
                X, how = s0.scale, f"as '{s0.id}'"
            elif c.kind == "multiplier":
                X = sc.signals[c.ports["x"].source].scale * sc.signals[c.ports["y"].source].scale
                how = "product of the inputs' scales"
            elif c.kind == "reference" and e.is_number:
                X, how = abs(float(e({})) / c.params["value"]) if c.params["value"] else 1.0, "reference value"
            elif c.kind == "comparator":
                X, how = 1.0, "logic level"
            elif c.kind == "switch" and sc.signals.get(c.ports["a"].source) and \
                    sc.signals[c.ports["a"].source].expr is not None:
                X, how = sc.signals[c.ports["a"].source].scale, f"as '{c.ports['a'].source}'"
            elif c.kind == "dac" and "input" not in c.ports:
                vals = np.abs(np.broadcast_to(e(problem.time_env(tgrid)), tgrid.shape))
                X, how = round_scale(float(vals.max())), "largest magnitude over the run"
            else:
                peak = reference.maxima({cid: e})[cid]
                X = round_scale(max(peak, 1e-12) * margin)
                how = f"estimated: peak {fmt(peak, 4)} × margin {margin:g}"
        sc.signals[cid] = Signal(cid, c.kind, e, X, how)
        if c.kind == "integrator" and _single_state(e, problem) is None:
            try:
                linear_coefficients(e, problem.state_names, problem.time_env(0.0))
            except Exception:  # pragma: no cover - defensive
                pass
    # summing junctions: terms and their coefficients
    rng = np.random.default_rng(12345)
    npts = 64
    tpts = rng.uniform(0.0, length, npts)
    spts = {s: rng.uniform(-1.0, 1.0, npts) * maxima[s] for s in problem.states}
    # a coefficient realised by a DAC that is zero at every sample (a schedule's baseline, such as
    # a blending ratio that starts at 0) carries no information about the wiring: identify the
    # junctions with it at 1 (its settings still follow from its own table)
    tenv = problem.time_env(tpts)
    idle = {n: np.ones(npts) for cid, e in realises.items() if patch[cid].kind == "dac"
            for n in e.names if n in problem.coefficients
            and not np.any(np.broadcast_to(np.asarray(tenv[n], dtype=float), tpts.shape))}
    env = problem.env(tpts, spts, override=idle)
    rhs = problem.rhs(env)
    # a term that is zero at all 64 points (a limit detector's relay that only fires near a
    # surface limit) is looked for again at many more points before its sign is guessed
    wide: list = []

    def wide_sample():
        if not wide:
            rng2 = np.random.default_rng(54321)
            n2 = 4096
            t2 = rng2.uniform(0.0, length, n2)
            s2 = {s: rng2.uniform(-1.0, 1.0, n2) * maxima[s] for s in problem.states}
            e2 = problem.env(t2, s2, override={n: np.ones(n2) for n in idle})
            wide.extend([t2, e2, problem.rhs(e2)])
        return wide
    for cid in patch.order:
        c = patch[cid]
        sig = sc.signals[cid]
        if c.kind not in SUMMING or sig.expr is None:
            continue
        terms = []
        for i, w in enumerate(c.inputs):
            s = patch[w.source]
            via, srcid = None, w.source
            if s.kind in ("pot", "dac") and "input" in s.ports:
                via, srcid = s.id, s.ports["input"].source
                if patch[srcid].kind in ("pot", "dac") and "input" in patch[srcid].ports:
                    raise ScalingError(f"'{via}' is fed from another pot/DAC '{srcid}'", file=pfile,
                                       place=patch.place(via), expected="one pot or DAC per input")
            elif s.kind == "pot":
                raise ScalingError(f"pot '{s.id}' has no input", file=pfile, place=patch.place(s.id))
            if sc.signals[srcid].expr is None:
                raise ScalingError(f"'{srcid}' (feeding '{cid}') does not say what it represents",
                                   file=pfile, place=patch.place(srcid),
                                   expected="represents: \"<expression>\" on it")
            terms.append(Term(cid, i + 1, w.gain, via, srcid, realises.get(via) if via else None))
        def columns(pts, env, rhs):
            if c.kind == "integrator":
                coeffs, _ = linear_coefficients(sig.expr, problem.state_names, problem.time_env(0.0))
                target = sum(cf * rhs[s] for s, cf in coeffs.items() if cf != 0.0)
            else:
                target = sig.expr(env)
            target = np.broadcast_to(np.asarray(target, dtype=float), pts.shape)
            cols = []
            for tm in terms:
                r = 1.0 if tm.realises is None else tm.realises(env)
                cols.append(np.broadcast_to(np.asarray(r * sc.signals[tm.source].expr(env), dtype=float),
                                            pts.shape))
            return target, np.column_stack(cols)
        target, A = columns(tpts, env, rhs)
        # a term whose signal is identically zero over the check points (an input that is 0,
        # a gust switched off) cannot be told from the others: it is not counted for the rank
        live = np.any(A != 0.0, axis=0)
        fit_env = env
        if not np.all(live):
            t2, e2, r2 = wide_sample()
            target2, A2 = columns(t2, e2, r2)
            live2 = np.any(A2 != 0.0, axis=0)
            if live2.sum() > live.sum():
                target, A, live, fit_env = target2, A2, live2, e2
        # a dead term keeps the coefficient its wiring gives: unit size, the sign an inverting
        # amplifier needs for a positive setting (it cannot be checked, only accepted)
        a = np.array([-1.0 if tm.realises is None else
                      -float(np.sign(np.atleast_1d(tm.realises(fit_env))[0]) or 1.0) for tm in terms])
        if np.any(live):
            a[live] = np.linalg.lstsq(A[:, live], target, rcond=None)[0]
        resid = float(np.linalg.norm(A @ a - target))
        norm = float(np.linalg.norm(target)) + 1e-300
        what = f"d({sig.expr.text})/dt" if c.kind == "integrator" else sig.expr.text
        if np.linalg.matrix_rank(A[:, live]) < int(live.sum()):
            raise ScalingError(f"the inputs of '{cid}' are not independent (two inputs carry the same "
                               f"signal)", file=pfile, place=patch.place(cid),
                               expected="one input per term of the equation")
        if resid > 1e-7 * norm and norm > 1e-12:
            raise ScalingError(f"the inputs of '{cid}' cannot make {what} from the equations (relative "
                               f"residual {resid / norm:.2g}): an input is missing or miswired",
                               file=pfile, place=patch.place(cid),
                               expected="one input for every term of " + what)
        for tm, av in zip(terms, a):
            tm.a = 0.0 if abs(av) < 1e-9 * max(1.0, float(np.max(np.abs(a)))) else float(av)
        sc.terms.extend(terms)
    # integrator rates, then the settings
    pots_by_target: dict[str, list[Term]] = {}
    for tm in sc.terms:
        pots_by_target.setdefault(tm.target, []).append(tm)
    beta = problem.time_scale
    for cid, terms in pots_by_target.items():
        c = patch[cid]
        X = sc.signals[cid].scale
        if c.kind == "integrator":
            need = 0.0
            for tm in terms:
                r = _coef_peak(tm, problem, tgrid)
                need = max(need, abs(tm.a) * r * sc.signals[tm.source].scale * beta / (X * tm.gain))
            if rates_mode == "auto" and need > 0:
                rate = next((R for R in RATE_SETTINGS if need / R <= 1.0 + 1e-12), RATE_SETTINGS[-1])
            else:
                rate = c.params["rate"]
            sc.rates[cid] = rate
            for tm in terms:
                tm.factor = sc.signals[tm.source].scale * beta / (X * rate * tm.gain)
        else:
            for tm in terms:
                tm.factor = sc.signals[tm.source].scale / (X * tm.gain)
        for tm in terms:
            _setting(sc, tm, tol, tgrid)
    _settability(sc)
    # ICs in MU
    env0 = problem.env(0.0, {s: st.ic for s, st in problem.states.items()})
    for c in patch.integrators:
        sig = sc.signals[c.id]
        sc.ics[c.id] = float(sig.expr(env0)) / sig.scale
        if abs(sc.ics[c.id]) > 1.0:
            sc.faults.append(f"IC of '{c.id}' is {sc.ics[c.id]:.4g} MU, beyond full scale: raise the "
                             f"maximum of its variable")
    for c in patch.of_kind("dac"):
        if "input" not in c.ports and c.id in sc.signals and sc.signals[c.id].expr is not None:
            sig = sc.signals[c.id]
            vals = np.asarray(np.broadcast_to(sig.expr(problem.time_env(sc.update_points)),
                                              sc.update_points.shape), dtype=float)
            sc.settings[c.id] = Setting(c.id, "dac", "", sig.expr.text, float(np.max(np.abs(vals))),
                                        float(np.max(np.abs(vals))) / sig.scale, 1.0, table=vals,
                                        dac_scale=1.0 / sig.scale)
    return sc


def _settability(sc: Scaling) -> None:
    """Dialled value and rounding error of every pot; flag those beyond the tolerance and say
    which pots the round scale factors could not make exactly settable (and why)."""
    inexact = []
    for st in sc.settings.values():
        if st.kind != "pot" or st.flag not in ("ok", "low"):
            continue
        res = float(sc.patch[st.id].params["resolution"])
        st.resolution = res
        st.dialled, st.error = settable(st.setting, res)
        if st.error > 0.0:
            inexact.append(st)
            if st.error > sc.pot_tolerance and st.flag == "ok":
                st.flag = "rounding"
                st.advice = (f"dialled {st.dialled:.4f} is {st.error:.2g} off {st.setting:.6g} (relative), "
                             f"beyond pot_tolerance {sc.pot_tolerance:g}: raise the setting (a lower "
                             f"input gain or rate, a smaller scale on '{st.target}')")
                sc.warnings.append(f"pot '{st.id}': {st.advice}")
    for st in sc.settings.values():
        if st.kind == "dac" and st.flag in ("ok", "low"):
            bits = float(sc.patch[st.id].params["bits"])
            st.resolution, st.error = dac_lsb(bits, st.setting)
            if st.error > sc.pot_tolerance and st.flag == "ok":
                st.flag = "coarse"
                st.advice = (f"LSB {st.resolution:.3g} MU is {st.error:.2g} of the signal's peak "
                             f"{st.setting:.4g} MU, beyond pot_tolerance {sc.pot_tolerance:g}: a DAC with more "
                             f"bits, or a larger scale on it")
                sc.warnings.append(f"DAC '{st.id}': {st.advice}")
    pots = [st for st in sc.settings.values() if st.kind == "pot"]
    if not pots:
        return
    if not inexact:
        sc.notes.append(f"every pot is exactly settable at its resolution ({len(pots)} of {len(pots)})")
        return
    given = [s for s in sc.problem.states if sc.maxima_from[s] == "given"]
    why = ("the coefficients themselves are not round numbers" if not given else
           "the coefficients or the given maxima (" + ", ".join(f"{s} = {sc.maxima[s]:g}" for s in given)
           + ") are not round numbers")
    sc.notes.append(f"{len(pots) - len(inexact)} of {len(pots)} pots exactly settable with round scale "
                    f"factors; cannot for " + ", ".join(f"'{st.id}' ({st.setting:.6g} → {st.dialled:.4f}, "
                                                       f"{st.error:.2g} relative)" for st in inexact)
                    + f": {why}")


def _single_state(e: Expr, problem: Problem) -> tuple[str, float] | None:
    """``(state, c)`` when ``e`` is exactly c·state."""
    if e.names & (set(problem.coefficients) | set(problem.inputs) | set(problem.defines) | {"t"}) or e.sites:
        return None
    states = [s for s in e.names if s in problem.states]
    if len(states) != 1:
        return None
    env = problem.time_env(0.0)
    coeffs, c0 = linear_coefficients(e, states, env)
    s = states[0]
    c = coeffs[s]
    for v in (2.0, -3.0):   # check linearity
        if abs(float(e({**env, s: v})) - c * v) > 1e-9 * max(1.0, abs(c * v)):
            return None
    if abs(c0) > 1e-12 or c == 0:
        return None
    return s, c


def _coef_peak(tm: Term, problem: Problem, tgrid: np.ndarray) -> float:
    if tm.realises is None:
        return 1.0
    vals = np.broadcast_to(np.asarray(tm.realises(problem.time_env(tgrid)), dtype=float), tgrid.shape)
    return float(np.max(np.abs(vals)))


def _setting(sc: Scaling, tm: Term, tol: float, tgrid: np.ndarray) -> None:
    patch, problem = sc.patch, sc.problem
    pfile = patch.file
    tgt = patch[tm.target]
    rate_txt = f" at rate ×{sc.rates[tm.target]:g}" if tgt.kind == "integrator" else ""
    gains_up = [g for g in MACHINE_GAINS if g > tm.gain]
    if tm.via is None:
        k = -tm.a * tm.factor
        if tm.a == 0.0:
            sc.faults.append(f"'{tm.target}' input {tm.index} (from '{tm.source}') is not in its equation")
        elif k < 0:
            sc.faults.append(f"sign error: '{tm.target}' input {tm.index} (from '{tm.source}') enters with the "
                             f"wrong sign; wire it through an inverter")
        elif abs(k - 1.0) > 1e-6:
            sc.faults.append(f"'{tm.target}' input {tm.index} is a direct wire from '{tm.source}' but the "
                             f"equation needs a coefficient of {fmt(k, 5)} there{rate_txt}: put a pot on it")
        return
    comp = patch[tm.via]
    expr_text = tm.realises.text if tm.realises is not None else fmt(-tm.a, 6)
    if comp.kind == "pot":
        if tm.realises is not None and (tm.realises.names & ({"t"} | set(problem.coefficients) |
                                                              set(problem.inputs) | set(problem.states))):
            raise ScalingError(f"pot '{tm.via}' realises '{tm.realises.text}', which is not constant",
                               file=pfile, place=patch.place(tm.via), expected="a DAC for a time-varying "
                               "coefficient")
        r = 1.0 if tm.realises is None else float(tm.realises(problem.time_env(0.0)))
        value = abs(tm.a * r)
        k = -tm.a * r * tm.factor
        st = Setting(tm.via, "pot", tm.target, expr_text, value, abs(k), tm.gain)
        if tm.realises is not None and tm.a != 0 and abs(abs(tm.a) - 1.0) > 1e-6:
            st.flag = "mismatch"
            st.advice = (f"realises {tm.realises.text} = {fmt(r)} but the equation of '{tm.target}' needs "
                         f"{fmt(abs(tm.a * r))} on '{tm.source}'")
            sc.faults.append(f"pot '{tm.via}': {st.advice}")
        elif tm.a == 0.0:
            st.flag, st.advice = "unused", f"'{tm.source}' is not in the equation of '{tm.target}'"
            sc.faults.append(f"pot '{tm.via}': {st.advice}")
        elif k < 0:
            st.flag = "sign"
            st.advice = (f"the wiring gives the opposite sign to the equation for '{tm.source}' into "
                         f"'{tm.target}': take the input from an inverted signal")
            sc.faults.append(f"pot '{tm.via}': {st.advice}")
        elif abs(k) > 1.0 + 1e-12:
            st.flag = ">1"
            fix = next((g for g in gains_up if abs(k) * tm.gain / g <= 1.0), None)
            if fix is not None:
                st.advice = (f"setting {abs(k):.4f} > 1 is impossible: use gain {fix:g} on input {tm.index} "
                             f"of '{tm.target}' and the pot becomes {abs(k) * tm.gain / fix:.4f}")
            else:
                st.advice = (f"setting {abs(k):.4f} > 1 is impossible even with the largest input gain: "
                             f"lower the time scale or change the scales")
            sc.faults.append(f"pot '{tm.via}': {st.advice}")
        elif abs(k) < tol:
            st.flag = "low"
            st.advice = f"poorly scaled (setting below {tol:g})" + (
                f": use gain {MACHINE_GAINS[0]:g} instead of {tm.gain:g}" if tm.gain > MACHINE_GAINS[0]
                and abs(k) * tm.gain / MACHINE_GAINS[0] <= 1 else "")
            sc.warnings.append(f"pot '{tm.via}': {st.advice}")
        sc.settings[tm.via] = st
        return
    # multiplying DAC: a time-varying coefficient
    if tm.realises is None:
        r_pts = np.ones(len(sc.update_points))
        r_peak = 1.0
    else:
        r_pts = np.asarray(np.broadcast_to(tm.realises(problem.time_env(sc.update_points)),
                                           sc.update_points.shape), dtype=float)
        r_peak = _coef_peak(tm, problem, tgrid)
    dscale = -tm.a * tm.factor
    peak = abs(dscale) * r_peak
    st = Setting(tm.via, "dac", tm.target, expr_text, abs(tm.a) * r_peak, peak, tm.gain,
                 table=r_pts, dac_scale=dscale)
    if tm.realises is not None and tm.a != 0 and abs(abs(tm.a) - 1.0) > 1e-6:
        st.flag = "mismatch"
        st.advice = (f"realises {tm.realises.text} but the equation of '{tm.target}' needs {fmt(abs(tm.a))}"
                     f" × that on '{tm.source}'")
        sc.faults.append(f"DAC '{tm.via}': {st.advice}")
    elif peak > 1.0 + 1e-12:
        st.flag = "clip"
        fix = next((g for g in gains_up if peak * tm.gain / g <= 1.0), None)
        st.advice = (f"table reaches {peak:.4f} MU and clips at full scale" +
                     (f": use gain {fix:g} on input {tm.index} of '{tm.target}' (peak "
                      f"{peak * tm.gain / fix:.4f})" if fix else ": lower the time scale or change the scales"))
        sc.faults.append(f"DAC '{tm.via}': {st.advice}")
    elif peak < tol:
        st.flag, st.advice = "low", f"poorly scaled (largest value {peak:.4f} MU below {tol:g})"
        sc.warnings.append(f"DAC '{tm.via}': {st.advice}")
    sc.settings[tm.via] = st


def scaled_equations(sc: Scaling) -> list[str]:
    """The equations as patched, in machine units, with every number (the seed's printout)."""
    lines = []
    beta = sc.beta
    for cid in sc.patch.order:
        c = sc.patch[cid]
        sig = sc.signals.get(cid)
        if c.kind not in SUMMING or sig is None or sig.expr is None:
            continue
        parts = []
        for tm in (t for t in sc.terms if t.target == cid):
            src = sc.signals[tm.source]
            name = f"[{src.expr.text}]/{fmt(src.scale, 4)}"
            g = "" if tm.gain == 1 else f"{tm.gain:g}·"
            if tm.via is None:
                parts.append(f"{g}{name}")
            elif sc.patch[tm.via].kind == "pot":
                parts.append(f"{g}{sc.settings[tm.via].setting:.4f}·{name}")
            else:
                parts.append(f"{g}{tm.via}(t)·{name}")
        body = " + ".join(parts) or "0"
        left = f"[{sig.expr.text}]/{fmt(sig.scale, 4)}"
        if c.kind == "integrator":
            rate = sc.rates.get(cid, c.params["rate"])
            lines.append(f"d{left}/dt = -({rate:g}/{beta:g})·({body})      {cid}")
        else:
            lines.append(f"{left} = -({body})      {cid}")
    return lines
