"""Running a sweep: chunks of runs, each one compiled batch
(:meth:`~hybridsim.machine.console.AnalogConsole.run_batch`, parallel inside), on this
process or on Dask distributed.

Every chunk is computed by :func:`run_chunk` from the tape and its rows of sample
values alone, so a chunk gives the same numbers wherever it runs and however the
runs are cut into chunks (the runs of a batch are independent): a sweep on a cluster
is bit-identical with the same sweep run locally in one batch.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..errors import InputError, MissingDependency
from ..tape.runtape import RunTape
from .spec import SweepSpec

#: Consoles built in this process, by tape file (a worker builds each tape's once).
_CONSOLES: dict[tuple, Any] = {}


def _console(tape: RunTape, record: list[str]):
    from ..digital.console import analog_from_tape
    key = (tape.file, tuple(record))
    con = _CONSOLES.get(key)
    if con is None or (con[0] is not tape and con[0].raw != tape.raw):
        con = (tape, analog_from_tape(tape, record=record))
        _CONSOLES[key] = con
    return con[1]


def record_list(tape: RunTape, spec: SweepSpec) -> list[str]:
    """Signals a sweep records: the tape's, the kept traces, and what the index reads."""
    base = list(tape.run.record or [c.id for c in tape.patch.integrators])
    extra = list(spec.traces)
    if spec.index:
        from ..optimize.index import PerformanceIndex
        extra += PerformanceIndex.build(spec.index, list(tape.patch.components), tape.file).names
    return list(dict.fromkeys(base + extra))


def run_chunk(tape: RunTape, spec: SweepSpec, values: np.ndarray, threads: int | None = None) -> dict:
    """Run the rows ``values`` (runs × axes) as one batch; returns the per-run scalars
    (``columns`` → arrays), kept traces (runs × samples × traces) and their times."""
    if threads:
        import numba
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    record = record_list(tape, spec)
    con = _console(tape, record)
    L = con.layout
    base = con.overrides
    dac_ids, dac_table, dac_scale = tape.dac_arrays()
    rows, xs, tables = [], [], []
    for v in values:
        ov = {cid: dict(d) for cid, d in base.items()}
        factors = np.ones(len(dac_ids))
        for a, x in zip(spec.axes, v):
            if a.kind == "dac":
                factors[dac_ids.index(a.id)] = x
            else:
                ov.setdefault(a.id, {})[a.name] = float(x)
        p = L.build_p(con.step, con.time_scale, ov)
        rows.append(p)
        xs.append(L.build_x(p))
        tables.append(dac_table * factors[None, :])
    run = tape.run
    res = con.run_batch(np.array(rows), run.n_intervals, run.steps_per_interval, x_rows=np.array(xs),
                        dac_ids=dac_ids, dac_tables=np.array(tables) if dac_ids else None,
                        dac_scale=dac_scale)
    n = len(values)
    cols: dict[str, np.ndarray] = {"status": res.status.copy()}
    counts = res.cnt[:, 0]
    names = con.record_ids
    for j, nm in enumerate(names):
        for kind in spec.results:
            out = np.full(n, np.nan)
            for r in range(n):
                c = int(counts[r])
                if c:
                    y = res.rec_v[r, :c, j]
                    out[r] = (y[-1] if kind == "final" else np.max(np.abs(y)) if kind == "peak"
                              else y.min() if kind == "min" else y.max())
            cols[f"{kind}.{nm}"] = out
    for c in tape.patch.of_kind("relay"):
        cols[f"switches.{c.id}"] = np.array([res.relay_switches(r)[c.id] for r in range(n)])
    cols["overloads"] = np.array([int(np.sum(~np.isnan(res.ovl_t[r]))) for r in range(n)])
    if spec.index:
        from ..optimize.index import PerformanceIndex
        idx = PerformanceIndex.build(spec.index, list(tape.patch.components), tape.file)
        J = np.full(n, np.nan)
        for c in np.unique(counts):
            sel = np.flatnonzero((counts == c) & (res.status != 2))
            if len(sel) and c:
                t = res.rec_t[sel[0], :c]
                J[sel] = idx.evaluate(t, {nm: res.rec_v[sel, :c, j] for j, nm in enumerate(names)})
        cols["J"] = J
    out = {"columns": cols}
    if spec.traces:
        jj = [names.index(t) for t in spec.traces]
        c = int(counts.max()) if n else 0
        out["t"] = res.rec_t[int(np.argmax(counts)), :c].copy() if n else np.zeros(0)
        tr = np.full((n, c, len(jj)), np.nan)
        for r in range(n):
            tr[r, :int(counts[r])] = res.rec_v[r, :int(counts[r])][:, jj]
        out["traces"] = tr
    return out


@dataclass
class SweepResult:
    """What a sweep gave: the samples (runs × axes), the per-run scalars, kept traces."""

    tape: RunTape
    spec: SweepSpec
    values: np.ndarray
    columns: dict[str, np.ndarray]
    done: np.ndarray                      # (runs,) bool: the run finished
    t: np.ndarray | None = None
    traces: np.ndarray | None = None      # (runs, samples, traces)
    status: str = "completed"             # or "interrupted"
    engine: str = "local"
    wall_s: float = 0.0
    chunks: int = 0
    startup_s: float = 0.0                # starting/connecting the cluster (in wall_s)
    files: dict = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        return [a.label for a in self.spec.axes]

    @property
    def runs_per_s(self) -> float:
        """Finished runs per second of wall time, the cluster's start not counted."""
        busy = self.wall_s - self.startup_s
        return float(self.done.sum()) / busy if busy > 0 else float("nan")

    def table(self) -> dict[str, np.ndarray]:
        """Run index, swept values and scalar results of the finished runs, as columns."""
        keep = np.flatnonzero(self.done)
        out = {"run": keep}
        for j, lab in enumerate(self.labels):
            out[lab] = self.values[keep, j]
        for k, v in self.columns.items():
            out[k] = v[keep]
        return out

    def to_pandas(self):
        try:
            import pandas as pd
        except ImportError:
            raise MissingDependency("SweepResult.to_pandas() needs pandas, which is not installed",
                                    expected="pip install pandas") from None
        return pd.DataFrame(self.table()).set_index("run")


def _chunks(n: int, chunk: int) -> list[tuple[int, int]]:
    return [(i, min(n, i + chunk)) for i in range(0, n, chunk)]


def run_sweep(tape: RunTape, spec: SweepSpec, *, engine: str = "local", workers: int | None = None,
              scheduler: str | None = None, chunk: int | None = None,
              progress: Callable[[int, int], None] | None = None) -> SweepResult:
    """Run every chunk of the sweep; ``engine`` ``"local"`` (this process, all cores per
    batch) or ``"dask"`` (``scheduler`` address, else a LocalCluster of ``workers``
    single-threaded processes).  Ctrl-C cancels what is left and returns what finished
    (``status == "interrupted"``)."""
    if tape.sections.get("digital"):
        raise InputError("a sweep runs fast-time batches, and this tape has a digital program",
                         file=tape.file, place="'digital' section",
                         expected="a tape without a digital program (DAC tables are fine)")
    values = spec.samples()
    n = values.shape[0]
    size = chunk or spec.chunk or max(1, min(200, -(-n // (4 * max(1, workers or os.cpu_count() or 1)))))
    parts = _chunks(n, size)
    results: dict[int, dict] = {}
    status = "completed"
    startup = [0.0]
    t0 = time.perf_counter()
    done_runs = 0
    if engine == "local":
        try:
            for i, (a, b) in enumerate(parts):
                results[i] = run_chunk(tape, spec, values[a:b])
                done_runs += b - a
                if progress:
                    progress(done_runs, n)
        except KeyboardInterrupt:
            status = "interrupted"
    elif engine == "dask":
        status = _run_dask(tape, spec, values, parts, results, workers, scheduler, progress, startup)
    else:
        raise InputError(f"sweep engine {engine!r}", expected="local or dask")
    wall = time.perf_counter() - t0
    res = _assemble(tape, spec, values, parts, results, status, engine, wall)
    res.startup_s = startup[0]
    return res


def _run_dask(tape, spec, values, parts, results, workers, scheduler, progress, startup) -> str:
    from .cluster import TaskPool
    n = values.shape[0]
    done_runs = [0]

    def keep(i: int, r: dict) -> None:
        results[i] = r
        a, b = parts[i]
        done_runs[0] += b - a
        if progress:
            progress(done_runs[0], n)
    with TaskPool(workers, scheduler) as pool:
        t0 = time.perf_counter()
        pool.shared(tape), pool.shared(spec)
        startup[0] = pool.startup_s + time.perf_counter() - t0
        try:
            pool.run(run_chunk, (tape, spec), [(values[a:b], 1) for a, b in parts], keep)
        except KeyboardInterrupt:
            return "interrupted"
    return "completed"


def _assemble(tape, spec, values, parts, results, status, engine, wall) -> SweepResult:
    n = values.shape[0]
    done = np.zeros(n, dtype=bool)
    cols: dict[str, np.ndarray] = {}
    t = traces = None
    for i, (a, b) in enumerate(parts):
        r = results.get(i)
        if r is None:
            continue
        done[a:b] = True
        for k, v in r["columns"].items():
            if k not in cols:
                cols[k] = np.full(n, np.nan) if v.dtype.kind == "f" else np.zeros(n, dtype=v.dtype)
            cols[k][a:b] = v
        if "traces" in r:
            tr = r["traces"]
            if traces is None:
                traces = np.full((n, tr.shape[1], tr.shape[2]), np.nan)
                t = r["t"]
            m = min(tr.shape[1], traces.shape[1])
            traces[a:b, :m] = tr[:, :m]
    return SweepResult(tape, spec, values, cols, done, t, traces, status, engine, wall, len(parts))
