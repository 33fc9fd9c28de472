"""Fast-time evaluation of candidates: each candidate under each adverse condition
is one run of a batch (one compiled call, parallel over the cores), and its
score is the worst over the conditions (minimax, seed 000 §2.5).

With a task pool (:class:`hybridsim.sweeps.cluster.TaskPool`, given by the API) the
candidates of a call are cut into one batch per worker, each a task that
:func:`score_candidates` runs on its worker, gathered in order: the runs of a batch are
independent, so the scores are bit-identical with the one local batch.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..digital.console import analog_from_tape
from ..machine.console import AnalogConsole
from ..tape.runtape import RunTape
from .index import PerformanceIndex
from .spec import Condition, OptimizeSpec, Parameter


def condition_overrides(base: dict[str, dict[str, float]], cond: Condition) -> dict[str, dict[str, float]]:
    """The console's parameter overrides with a condition's pots, ICs and parameters on top."""
    out = {cid: dict(v) for cid, v in base.items()}
    for pid, k in cond.pots.items():
        out.setdefault(pid, {})["setting"] = k
    for iid, ic in cond.ics.items():
        out.setdefault(iid, {})["ic"] = ic
    for cid, vals in cond.params.items():
        out.setdefault(cid, {}).update(vals)
    return out


@dataclass
class Evaluation:
    J: np.ndarray              # (candidates,) worst over conditions
    per_condition: np.ndarray  # (candidates, conditions)
    worst: np.ndarray          # (candidates,) index of the worst condition


class CandidateEvaluator:
    """Scores constant-parameter candidates by whole fast-time runs of the tape."""

    def __init__(self, tape: RunTape, spec: OptimizeSpec, index_builder=PerformanceIndex.build,
                 pool=None) -> None:
        self.tape = tape
        self.spec = spec
        #: a task pool (``map(fn, shared, items)``, ``workers``) scoring the candidates' batches
        #: on its workers; ``None``: one batch in this process
        self.pool = pool
        self.index = index_builder(spec.index, list(tape.patch.components), tape.file)
        record = list(dict.fromkeys((tape.run.record or []) + self.index.names)) or None
        self.console: AnalogConsole = analog_from_tape(tape, record=record)
        self.base_overrides = self.console.overrides
        self.dac_ids, self.dac_table, self.dac_scale = tape.dac_arrays()
        self.evaluations = 0

    # ------------------------------------------------------------------ mapping
    def values(self, params: list[Parameter], U: np.ndarray) -> np.ndarray:
        lo = np.array([p.low for p in params])
        hi = np.array([p.high for p in params])
        return lo + np.asarray(U, dtype=float) * (hi - lo)

    def p_row(self, cond: Condition, params: list[Parameter], values: np.ndarray) -> np.ndarray:
        ov = condition_overrides(self.base_overrides, cond)
        for prm, v in zip(params, values):
            ov.setdefault(prm.id, {})[prm.name] = float(v)
        return self.console.layout.build_p(self.console.step, self.console.time_scale, ov)

    def dac_table_for(self, cond: Condition) -> np.ndarray:
        table = self.dac_table.copy()
        for j, d in enumerate(self.dac_ids):
            if d in cond.dacs:
                table[:, j] = cond.dacs[d]
            table[:, j] *= cond.dac_scale.get(d, 1.0)
        return table

    # ------------------------------------------------------------------ scoring
    def __call__(self, U: np.ndarray) -> np.ndarray:
        return self.evaluate(U).J

    def evaluate(self, U: np.ndarray) -> Evaluation:
        """Score every row of normalised parameters ``U`` under every condition."""
        U = np.atleast_2d(np.asarray(U, dtype=float))
        if self.pool is None:
            per = self.per_condition(U)
        else:
            k = max(1, min(len(U), int(getattr(self.pool, "workers", None) or 2)))
            cuts = np.linspace(0, len(U), k + 1).round().astype(int)
            parts = [U[a:b] for a, b in zip(cuts[:-1], cuts[1:]) if b > a]
            per = np.vstack(self.pool.map(score_candidates, (self.tape, self.spec), [(u, 1) for u in parts]))
            self.evaluations += per.size
        return Evaluation(per.max(axis=1), per, per.argmax(axis=1))

    def per_condition(self, U: np.ndarray) -> np.ndarray:
        """J of every row of ``U`` under every condition (candidates × conditions), as one
        batch in this process."""
        params = self.spec.parameters
        vals = self.values(params, np.atleast_2d(U))
        conds = self.spec.conditions
        L = self.console.layout
        rows, xs, tables = [], [], []
        for v in vals:
            for cond in conds:
                p = self.p_row(cond, params, v)
                rows.append(p)
                xs.append(L.build_x(p))
                tables.append(self.dac_table_for(cond))
        run = self.tape.run
        res = self.console.run_batch(np.array(rows), run.n_intervals, run.steps_per_interval,
                                     x_rows=np.array(xs), dac_ids=self.dac_ids,
                                     dac_tables=np.array(tables), dac_scale=self.dac_scale)
        self.evaluations += len(rows)
        J = self._score(res, len(rows))
        return J.reshape(len(vals), len(conds))

    def _score(self, res, n: int, t_from: float | None = None) -> np.ndarray:
        """J of the first ``n`` runs of a batch, all runs of one length scored in one call
        (a run stopped early by an overload policy has fewer samples; a non-finite one is ∞)."""
        names = self.console.record_ids
        J = np.full(n, np.inf)
        counts = res.cnt[:n, 0]
        for c in np.unique(counts):
            rows = np.flatnonzero((counts == c) & (res.status[:n] != 2))
            if not len(rows):
                continue
            t = res.rec_t[rows[0], :c]
            sel = slice(None) if t_from is None else t >= t_from - 1e-12
            series = {nm: res.rec_v[rows, :c, j][:, sel] for j, nm in enumerate(names)}
            J[rows] = self.index.evaluate(t[sel], series)
        return J

    def run_single(self, cond: Condition, values: np.ndarray):
        """One full run of the tape with these parameter values (for reports and checks)."""
        params = self.spec.parameters
        c = self.console
        c.p[:] = self.p_row(cond, params, values)
        c.reset()
        c.run_schedule(self.tape.run.n_intervals, self.tape.run.steps_per_interval, self.dac_ids,
                       self.dac_table_for(cond), self.dac_scale)
        return c.trace()


#: Evaluators built in this process (a worker builds one per tape and spec it is sent).
_EVALUATORS: dict[str, CandidateEvaluator] = {}


def score_candidates(tape: RunTape, spec: OptimizeSpec, U: np.ndarray, threads: int | None = None) -> np.ndarray:
    """J of the candidates ``U`` under every condition (candidates × conditions), one batch:
    the task a pool's worker runs (``threads``: its numba threads)."""
    if threads:
        import numba
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    ev = _EVALUATORS.get(tape.file)
    if ev is None or ev.tape is not tape or ev.spec is not spec:
        ev = _EVALUATORS[tape.file] = CandidateEvaluator(tape, spec)
    return ev.per_condition(U)

