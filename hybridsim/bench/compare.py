"""The comparisons: the same model or patch as straight-line C (the patch's own C, two flag
sets), the generated code run by the Python interpreter, a hand-written plain Python loop,
scipy ``solve_ivp``, and the RK4/Euler check figures of the reference workload."""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from .workload import (A_ENTRIES, B_ENTRIES, DEG, LIMIT, LIMITER_GAINS, REFERENCE_TAPE, RELAYS,
                       SPEC_BOUND, SPEC_LIMITER_SATURATED, SPEC_SWITCHES, STATE_NAMES, UMAX, X0,
                       XMAX, coefficient_scales, coefficient_tables)


def _median(xs):
    xs = [x for x in xs if x == x]
    return float(np.median(xs)) if xs else float("nan")

def _model_rows():
    """Per state row: A terms (coefficient index, column) then B terms (index, input)."""
    rows = [[] for _ in range(10)]
    for j, (r, c, _, _) in enumerate(A_ENTRIES):
        rows[r].append((j, c, False))
    for j, (r, c, _, _) in enumerate(B_ENTRIES):
        rows[r].append((len(A_ENTRIES) + j, c, True))
    return rows

def _relay_next(e: float, s: float, d: float, hy: float) -> float:
    if s == 0.0:
        return 1.0 if e > d else (-1.0 if e < -d else 0.0)
    if s > 0.0:
        return -1.0 if e < -d else (0.0 if e < d - hy else 1.0)
    return 1.0 if e > d else (0.0 if e > -(d - hy) else -1.0)

def python_reference_loop(n_intervals: int, spi: int = 1000, h: float = 1e-3):
    """The reference workload as a plain Python loop (floats and lists, RK4, the spec's order).

    Returns (switch counts, states at the interval ends)."""
    _, table = coefficient_tables()
    scale = coefficient_scales()
    rows = _model_rows()
    att = [r[1] for r in RELAYS]
    rate = [r[2] for r in RELAYS]
    kk = [r[3] * XMAX[r[2]] / XMAX[r[1]] for r in RELAYS]
    dd = [r[4] * DEG / XMAX[r[1]] for r in RELAYS]
    hh = [r[5] * DEG / XMAX[r[1]] for r in RELAYS]
    lim = LIMIT / UMAX[3]
    ga, gq = LIMITER_GAINS[0] * XMAX[1] / UMAX[3], LIMITER_GAINS[1] * XMAX[2] / UMAX[3]
    x = [float(v) for v in X0 / XMAX]
    s = [0.0, 0.0, 0.0]
    sw = [0, 0, 0]
    u = [0.0, 0.0, 0.0, 0.0, 1.0]
    out = [list(x)]

    def deriv(xv, c):
        y = ga * xv[1] + gq * xv[2]
        u[3] = lim if y > lim else (-lim if y < -lim else y)
        res = []
        for row in rows:
            acc = 0.0
            for j, col, is_b in row:
                acc += c[j] * (u[col] if is_b else xv[col])
            res.append(acc)
        return res

    for i in range(n_intervals):
        c = [float(table[i, j] * scale[j]) for j in range(table.shape[1])]
        for _ in range(spi):
            for r in range(3):
                e = x[att[r]] + kk[r] * x[rate[r]]
                ns = _relay_next(e, s[r], dd[r], hh[r])
                if ns != s[r]:
                    sw[r] += 1
                    s[r] = ns
                u[r] = -s[r]
            k1 = deriv(x, c)
            k2 = deriv([x[q] + 0.5 * h * k1[q] for q in range(10)], c)
            k3 = deriv([x[q] + 0.5 * h * k2[q] for q in range(10)], c)
            k4 = deriv([x[q] + h * k3[q] for q in range(10)], c)
            x = [x[q] + (h / 6.0) * (((k1[q] + 2.0 * k2[q]) + 2.0 * k3[q]) + k4[q]) for q in range(10)]
        out.append(list(x))
    return sw, np.array(out)

def scipy_reference(n_intervals: int, rtol: float = 1e-6, atol: float = 1e-9):
    """The reference workload as a user would write it with scipy: ``solve_ivp`` (RK45) over
    each update interval with that interval's coefficients, the relays and the limiter inside
    the right-hand side (the relays' hysteresis memory updated at every call, as is usual).

    Returns (switch counts, states at the interval ends in MU, function evaluations)."""
    from scipy.integrate import solve_ivp
    _, table = coefficient_tables()
    scale = coefficient_scales()
    A = np.zeros((10, 10))
    B = np.zeros((10, 5))
    att = np.array([r[1] for r in RELAYS])
    rate = np.array([r[2] for r in RELAYS])
    kk = np.array([r[3] * XMAX[r[2]] / XMAX[r[1]] for r in RELAYS])
    dd = np.array([r[4] * DEG / XMAX[r[1]] for r in RELAYS])
    hh = np.array([r[5] * DEG / XMAX[r[1]] for r in RELAYS])
    lim = LIMIT / UMAX[3]
    ga, gq = LIMITER_GAINS[0] * XMAX[1] / UMAX[3], LIMITER_GAINS[1] * XMAX[2] / UMAX[3]
    state = {"s": np.zeros(3), "sw": np.zeros(3, dtype=int)}
    u = np.zeros(5)
    u[4] = 1.0

    def rhs(t, x):
        e = x[att] + kk * x[rate]
        s = state["s"]
        for r in range(3):
            ns = _relay_next(float(e[r]), float(s[r]), float(dd[r]), float(hh[r]))
            if ns != s[r]:
                state["sw"][r] += 1
                s[r] = ns
        u[:3] = -s
        u[3] = min(max(ga * x[1] + gq * x[2], -lim), lim)
        return A @ x + B @ u

    x = X0 / XMAX
    out = [x.copy()]
    nfev = 0
    na = len(A_ENTRIES)
    for i in range(n_intervals):
        c = table[i] * scale
        for j, (r, col, _, _) in enumerate(A_ENTRIES):
            A[r, col] = c[j]
        for j, (r, col, _, _) in enumerate(B_ENTRIES):
            B[r, col] = c[na + j]
        sol = solve_ivp(rhs, (float(i), float(i + 1)), x, method="RK45", rtol=rtol, atol=atol)
        x = sol.y[:, -1].copy()
        nfev += sol.nfev
        out.append(x.copy())
    return tuple(int(v) for v in state["sw"]), np.array(out), nfev

def interpreted_kernel(patch, layout):
    """The patch's generated kernel source executed by the Python interpreter (no JIT):
    the 'plain Python loop' baseline for every tape.  Returns ``run_steps(x, p, m, v, w,
    prog, k0, nsteps, final, h, method, rec_idx, rec_every, rec_t, rec_v, cnt, watch, thr,
    ovl_t, ovl_peak, stop_on_overload)``: one interval without DACs of the kernel's
    ``run_schedule``, the entry every kernel has."""
    from ..machine import codegen, support
    src = codegen.straight_line_source(patch, layout, None)
    body = src.split("_JIT = dict(", 1)[1].split("\n", 1)[1]

    def njit(*a, **k):
        if a and callable(a[0]):
            return a[0]
        return lambda f: f

    ns = {"math": math, "np": np, "njit": njit, "prange": range, "_JIT": {}}
    for name in dir(support):      # every compiled helper the kernels may call
        fn = getattr(support, name)
        if hasattr(fn, "py_func"):
            ns[name] = fn.py_func
    exec(compile(body, f"<interpreted {patch.name}>", "exec"), ns)
    run_schedule = ns["run_schedule"]
    no_slot, no_val, no_row = np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((1, 0))

    def run_steps(x, p, m, v, w, prog, k0, nsteps, final, h, method, rec_idx, rec_every,
                  rec_t, rec_v, cnt, watch, thr, ovl_t, ovl_peak, stop_on_overload):
        return run_schedule(x, p, m, v, w, prog, k0, 0, 1, 0 if final else -1, nsteps, h, method,
                            no_slot, no_val, no_val, no_slot, no_row, rec_idx, rec_every, rec_t,
                            rec_v, cnt, watch, thr, ovl_t, ovl_peak, stop_on_overload,
                            np.zeros(1, dtype=np.int64))
    return run_steps

# ---------------------------------------------------------------- one tape


def time_tape(b, path: Path, n_intervals: int | None = None) -> dict:
    """Unpaced numba kernel, straight-line C (two flag sets) and the interpreted kernel."""
    from ..digital.console import analog_from_tape
    from ..machine import c_emitter
    from ..machine.kernel import METHODS
    from ..tape.runtape import load_tape
    tape = load_tape(path)
    run = tape.run
    n_int = min(run.n_intervals, n_intervals) if n_intervals else run.n_intervals
    spi = run.steps_per_interval
    steps = n_int * spi
    a = analog_from_tape(tape)
    compile_s = a.warm_up()
    ids, table, scale = tape.dac_arrays()
    res: dict = {"tape": str(path.relative_to(b.root)) if path.is_relative_to(b.root) else str(path),
                 "name": tape.name, "kernel": a.kernel.kind, "method": run.method,
                 "components": len(tape.patch.components), "steps": steps, "step_s": run.step,
                 "problem_s": steps * run.step, "in_process_first_call_s": compile_s}
    cc = c_emitter.find_compiler()
    cks = {}
    if cc:
        try:
            cks = {"c": c_emitter.CKernel(tape.patch, c_emitter.FLAGS_NATIVE),
                   "c_nofma": c_emitter.CKernel(tape.patch, c_emitter.FLAGS_NO_FMA)}
        except RuntimeError as exc:
            b.notes.append(f"{tape.name}: C compile failed: {exc}")
    times: dict[str, list[float]] = {"numba": [], "c": [], "c_nofma": []}
    c_runs = {}
    limits = _equations_limits(b, cc) if path.name == REFERENCE_TAPE else {}
    times.update({name: [] for name in limits})
    fast = None
    if limits and a.kernel.kind == "straight":   # the same patch on the fast kernel, beside
        fast = analog_from_tape(tape, "fast")
        fast.warm_up()
        times["fast"] = []
    # warm-up round, then interleaved repetitions (ratios within one run)
    for rep in range(b.reps + 1):
        a.reset()
        t0 = time.perf_counter()
        a.run_schedule(n_int, spi, ids, table, scale)
        wall = time.perf_counter() - t0
        if rep:
            times["numba"].append(wall)
        for name, ck in cks.items():
            r = ck.run_schedule(a, n_int, spi, ids, table, scale)
            c_runs[name] = r
            if rep:
                times[name].append(r.wall_seconds)
        if fast is not None:
            fast.reset()
            t0 = time.perf_counter()
            fast.run_schedule(n_int, spi, ids, table, scale)
            if rep:
                times["fast"].append(time.perf_counter() - t0)
        for name, limit_run in limits.items():
            r = limit_run(n_int)
            c_runs[name] = r
            if rep:
                times[name].append(r.wall_seconds)
    ours = _median(times["numba"])
    res["wall_s"] = ours
    res["ns_per_step"] = 1e9 * ours / steps
    res["time_scale"] = steps * run.step / ours
    res["relay_switches"] = a.relay_switches()
    if cks:
        res["c_ns_per_step"] = 1e9 * _median(times["c"]) / steps
        res["c_nofma_ns_per_step"] = 1e9 * _median(times["c_nofma"]) / steps
        ratios = [x / y for x, y in zip(times["numba"], times["c"])]
        res["ratio_to_c"] = _median(ratios)
        res["ratio_to_c_nofma"] = _median([x / y for x, y in zip(times["numba"], times["c_nofma"])])
        tr = a.trace()
        res["bit_identical_to_c_nofma"] = bool(np.array_equal(tr.values, c_runs["c_nofma"].values))
        res["max_diff_to_c_fma"] = float(np.max(np.abs(tr.values - c_runs["c"].values))) \
            if tr.values.size else 0.0
        res["c_compile_s"] = cks["c"].compile_seconds
    if limits:
        res["equations_limit"] = _limit_figures(times, c_runs, a, steps, fast)
        res["equations_limit"]["paired"] = _paired_limit(b, a, fast, limits, n_int, spi, ids, table, scale)
    # the same generated code, interpreted
    res.update(_interpreted(b, a, tape, min(steps, 2000 if b.quick else 20000)))
    if res.get("python_ns_per_step"):
        res["speedup_vs_python"] = res["python_ns_per_step"] / res["ns_per_step"]
    _ = METHODS
    return res

def _equations_limits(b, cc) -> dict:
    """The reference workload's equations written by hand (:mod:`.limit`), as runners
    ``n_intervals → LimitRun``: C at -O3 -march=native, C without FMA, numba."""
    from ..machine import c_emitter
    from . import limit
    out = {}
    if cc:
        try:
            out = {"eq_c": limit.EquationsC(c_emitter.FLAGS_NATIVE).run,
                   "eq_c_nofma": limit.EquationsC(c_emitter.FLAGS_NO_FMA).run}
        except RuntimeError as exc:
            b.notes.append(f"equations limit: C compile failed: {exc}")
    out["eq_numba"] = limit.equations_rk4
    limit.equations_rk4(1)   # compiled (or loaded) before the clock
    return out


def _paired_limit(b, a, fast, limits: dict, n_int: int, spi: int, ids, table, scale) -> dict:
    """Ours ÷ the hand-written C in short alternating rounds (:mod:`.paired`): the exact kernel
    against the C with and without FMA, the ``fast`` kernel against the C with FMA; each
    kernel timed around its compiled call, the C inside C."""
    from .paired import paired_rounds

    def kernel_runner(con):
        def run(i0: int, i1: int) -> float:
            if i0 == 0:
                con.reset()
            con.run_schedule(n_int, spi, ids, table, scale, first_interval=i0, end_interval=i1)
            return con.last_call_seconds
        return run
    runners = {"exact": kernel_runner(a)}
    if fast is not None:
        runners["fast"] = kernel_runner(fast)
    for name in ("eq_c", "eq_c_nofma"):
        if name in limits:
            runners[name] = limits[name].__self__.segments(n_int, spi).run
    pairs = [(x, y) for x, y in (("exact", "eq_c"), ("exact", "eq_c_nofma"), ("fast", "eq_c"))
             if x in runners and y in runners]
    if not pairs:
        return {}
    # stretches of 10 intervals (a short run: a tenth of it, so that there are pairs enough)
    return paired_rounds(runners, pairs, n_int, spi, round_intervals=min(10, max(1, n_int // 10)),
                         passes=2 if b.quick else 6)


def _limit_figures(times: dict, runs: dict, a, steps: int, fast=None) -> dict:
    """ns/step of each hand-written version, ours ÷ it repetition by repetition, and the
    check that it integrates the same model (switch counts, largest state difference); the
    same for the ``fast`` kernel when it ran beside."""
    tr = a.trace()
    states = np.array([tr[n] for n in STATE_NAMES]).T
    sw = a.relay_switches()
    ours_sw = (sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"])
    out: dict = {"source": "hybridsim/bench/limit.py (written by hand from the spec)"}
    for name in ("eq_c", "eq_c_nofma", "eq_numba"):
        if name not in runs:
            continue
        r = runs[name]
        n = min(len(states), len(r.samples))
        out[name] = {"ns_per_step": 1e9 * _median(times[name]) / steps,
                     "ratio": _median([x / y for x, y in zip(times["numba"], times[name])]),
                     "switches": list(r.switches), "same_switches": tuple(r.switches) == ours_sw,
                     "max_abs_state_diff_mu": float(np.max(np.abs(r.samples[:n] - states[:n])))}
    if fast is not None and "eq_c" in times:
        ft = fast.trace()
        out["fast"] = {"ns_per_step": 1e9 * _median(times["fast"]) / steps,
                       "ratio": _median([x / y for x, y in zip(times["fast"], times["eq_c"])]),
                       "ratio_to_exact": _median([x / y for x, y in zip(times["fast"], times["numba"])]),
                       "same_switches": fast.relay_switches() == sw,
                       "max_abs_diff_to_exact_mu": float(np.max(np.abs(ft.values - tr.values)))}
    if "eq_c_nofma" in runs:
        out["c_nofma_bit_identical_to_numba"] = bool(np.array_equal(runs["eq_c_nofma"].samples,
                                                                    runs["eq_numba"].samples))
    return out


def _interpreted(b, a, tape, max_steps: int) -> dict:
    try:
        run_steps = interpreted_kernel(tape.patch, a.layout)
    except Exception as exc:  # noqa: BLE001 - a baseline failing is reported, not fatal
        return {"python_error": str(exc)}
    from ..machine.kernel import METHODS
    a.reset()
    ids, table, scale = tape.dac_arrays()
    if ids:  # the first row of the DACs, as at interrupt 0
        for j, d in enumerate(ids):
            a.set_dac(d, float(table[0, j] * scale[j]))
    rec_t = np.zeros(max_steps + 2)
    rec_v = np.zeros((max_steps + 2, len(a._rec_idx)))
    cnt = np.zeros(2, dtype=np.int64)
    budget = 0.3 if b.quick else 1.5
    n, wall = 50, 0.0
    while True:
        x, m, v = a.x.copy(), a.m.copy(), a.v.copy()
        cnt[:] = 0
        t0 = time.perf_counter()
        run_steps(x, a.p.copy(), m, v, a._w.copy(), a.kernel.prog, 0, n, False, a.step,
                  METHODS[a.method], a._rec_idx, a.record_every, rec_t, rec_v, cnt, a._watch,
                  a.threshold, a.ovl_t.copy(), a.ovl_peak.copy(), False)
        wall = time.perf_counter() - t0
        if wall > budget / 4 or n >= max_steps:
            break
        n = min(max_steps, n * 4)
    return {"python_ns_per_step": 1e9 * wall / n, "python_steps_timed": n}

# ---------------------------------------------------------------- reference extras


def reference(b, path: Path, n_int: int) -> dict:
    from ..digital.console import analog_from_tape
    from ..tape.runtape import load_tape
    tape = load_tape(path)
    out: dict = {"intervals": n_int}
    # the spec's check figures (full length only)
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    a.warm_up()
    walls = []
    for _ in range(b.reps):
        a.reset()
        t0 = time.perf_counter()
        a.run_schedule(n_int, tape.run.steps_per_interval, ids, table, scale)
        walls.append(time.perf_counter() - t0)
    ours = _median(walls)
    out["our_wall_s"] = ours
    tr = a.trace()
    states = np.array([tr[n] for n in STATE_NAMES]).T
    sw = a.relay_switches()
    out["rk4"] = {"switches": [sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"]],
                  "max_abs_state_mu": float(np.abs(states).max()),
                  "limiter_saturated_samples": int(np.sum(np.abs(tr["flap"]) >= LIMIT / UMAX[3] * (1 - 1e-12)))}
    if n_int == tape.run.n_intervals:
        out["rk4"]["spec"] = {"switches": list(SPEC_SWITCHES["rk4"]), "bound": SPEC_BOUND,
                              "limiter_saturated_samples": SPEC_LIMITER_SATURATED}
        out["rk4"]["matches_spec"] = (tuple(out["rk4"]["switches"]) == SPEC_SWITCHES["rk4"]
                                      and out["rk4"]["max_abs_state_mu"] <= SPEC_BOUND
                                      and out["rk4"]["limiter_saturated_samples"] == SPEC_LIMITER_SATURATED)
    # scipy
    b.log("reference: scipy solve_ivp …")
    sc_n = n_int if not b.quick else min(n_int, 10)
    reps = 1 if b.quick else 3
    walls = []
    for _ in range(reps):
        t0 = time.perf_counter()
        sc_sw, sc_x, nfev = scipy_reference(sc_n)
        walls.append(time.perf_counter() - t0)
    sc_wall = _median(walls)
    ours_same = ours * sc_n / n_int
    err = float(np.max(np.abs(sc_x - states[:sc_n + 1])))
    out["scipy"] = {"intervals": sc_n, "wall_s": sc_wall, "nfev": nfev, "switches": list(sc_sw),
                    "max_abs_error_mu": err, "error_percent_full_scale": 100 * err,
                    "method": "RK45 rtol 1e-6, relays in the RHS, one solve_ivp per interval",
                    "our_wall_s_same_span": ours_same, "speedup": sc_wall / ours_same}
    # plain Python loop, hand-written
    b.log("reference: plain Python loop …")
    py_n = 1 if b.quick else 3
    t0 = time.perf_counter()
    py_sw, py_x = python_reference_loop(py_n)
    py_wall = time.perf_counter() - t0
    ns = 1e9 * py_wall / (py_n * tape.run.steps_per_interval)
    out["python_loop"] = {"intervals": py_n, "wall_s": py_wall, "ns_per_step": ns,
                          "speedup": ns / (1e9 * ours / (n_int * tape.run.steps_per_interval)),
                          "matches_kernel": bool(np.allclose(py_x, states[:py_n + 1], atol=1e-7))}
    return out

def euler_reference(b, path: Path) -> dict:
    from ..digital.console import analog_from_tape
    from ..tape.runtape import load_tape
    tape = load_tape(path)
    tape.run.method, tape.run.step, tape.run.record_every = "euler", 1e-4, 10000
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    a.warm_up()
    a.reset()
    t0 = time.perf_counter()
    a.run_schedule(tape.run.n_intervals, tape.run.steps_per_interval, ids, table, scale)
    wall = time.perf_counter() - t0
    sw = a.relay_switches()
    tr = a.trace()
    states = np.array([tr[n] for n in STATE_NAMES]).T
    got = [sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"]]
    return {"switches": got, "spec": list(SPEC_SWITCHES["euler"]),
            "matches_spec": tuple(got) == SPEC_SWITCHES["euler"],
            "max_abs_state_mu": float(np.abs(states).max()),
            "steps": tape.run.total_steps, "wall_s": wall,
            "ns_per_step": 1e9 * wall / tape.run.total_steps}
