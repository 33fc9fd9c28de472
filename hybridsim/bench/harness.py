"""The harness: one run of every measurement, the targets, ``results.json``/``RESULTS.md``.

Nothing here asserts a time: targets are reported as met or missed."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import compare, paced
from .compare import _median
from .render import render_markdown, render_readme_section
from .workload import REFERENCE_TAPE, batch_factors, reference_pot_settings

#: targets (benchmarks, not tests): key -> (description, comparison, threshold)
TARGETS = {
    "c_ratio": ("ns/step within 1.2x of straight-line C (-O3 -march=native), side by side", "<=", 1.2),
    "limit_ratio": ("reference workload within 1.2x of the equations limit (hand-written C, -O3 "
                    "-march=native), median of paired short rounds", "<=", 1.2),
    "limit_ratio_nofma": ("the same against the hand-written C without FMA (the bit-exact comparison: "
                          "the rest of the ratio above is FMA)", "<=", 1.2),
    "limit_ratio_fast": ("the same on the `fast` kernel (folded coefficients, FMA; not bit-identical)",
                         "<=", 1.2),
    "ref_time_scale": ("reference workload tape unpaced >= 15 000x real time", ">=", 15000.0),
    "scipy_speedup": (">= 100x faster than scipy solve_ivp", ">=", 100.0),
    "paced_1000_overruns": ("paced 1000x: zero overruns", "<=", 0),
    "paced_highest": ("highest sustained paced time scale >= 10 000x", ">=", 10000.0),
    "paced_highest_realtime": ("highest sustained paced time scale >= 10 000x, real-time scheduling",
                               ">=", 10000.0),
    "paced_highest_fast": ("highest sustained paced time scale >= 10 000x on the `fast` kernel", ">=", 10000.0),
    "paced_highest_fast_realtime": ("highest sustained paced time scale >= 10 000x on the `fast` kernel, "
                                    "real-time scheduling", ">=", 10000.0),
    "interrupt_overhead_us": ("per-interrupt overhead < 20 us", "<", 20.0),
    "batch_scaling": ("batch scales >= 1.7x on 2 cores", ">=", 1.7),
    "jit_cold_s": ("JIT compile of one tape's kernel cold <= 5 s", "<=", 5.0),
    "warm_run_s": ("warm-cache `hybridsim run` of a small tape <= 1.5 s process time", "<=", 1.5),
}
SMALL_TAPE = "mathieu.yaml"   # the README quick start's tape

def machine_info() -> dict:
    import os
    import platform

    import numba
    import scipy

    from ..machine.c_emitter import compiler_version
    cpu = platform.processor() or ""
    try:
        for line in open("/proc/cpuinfo", encoding="utf-8"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in open("/proc/meminfo", encoding="utf-8"):
            if line.startswith("MemTotal"):
                mem = round(int(line.split()[1]) / 1024 / 1024, 1)
    except OSError:
        pass
    import datetime
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gb": mem, "platform": platform.platform(),
            "python": platform.python_version(), "numpy": np.__version__, "numba": numba.__version__,
            "scipy": scipy.__version__, "c_compiler": compiler_version(),
            "numba_threads": numba.config.NUMBA_NUM_THREADS,
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None}

def _peak_rss_mb() -> float:
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

class _Bench:
    """Holds the settings and the progress display of one harness run."""

    def __init__(self, root: Path, out: Path, quick: bool, console, progress) -> None:
        self.root = root
        self.out = out
        self.quick = quick
        self.reps = 3 if quick else 7
        self.con = console
        self.progress = progress
        self.notes: list[str] = []

    def log(self, text: str) -> None:
        self.con.log(text)

    def batch(self, path: Path, n_int: int) -> dict:
        import numba

        from ..digital.console import analog_from_tape
        from ..tape.runtape import load_tape
        tape = load_tape(path)
        a = analog_from_tape(tape)
        ids, table, scale = tape.dac_arrays()
        n_runs = 8 if self.quick else 64
        f = batch_factors(64)[:n_runs]
        rows = []
        for r in range(n_runs):
            for pid, val in reference_pot_settings(f[r]).items():
                a.set_pot(pid, val)
            rows.append(a.p.copy())
        for pid, val in reference_pot_settings().items():
            a.set_pot(pid, val)
        P = np.array(rows)
        spi = tape.run.steps_per_interval
        t0 = time.perf_counter()
        a.run_batch(P[:2], 1, 1, dac_ids=ids, dac_tables=table, dac_scale=scale)
        first = time.perf_counter() - t0
        out = {"runs": n_runs, "intervals": n_int, "first_call_s": first}
        nmax = numba.config.NUMBA_NUM_THREADS
        walls: dict[int, list[float]] = {1: [], nmax: []}
        reps = 2 if self.quick else 5
        res = None
        for _ in range(reps):
            for nt in walls:
                numba.set_num_threads(nt)
                t0 = time.perf_counter()
                res = a.run_batch(P, n_int, spi, dac_ids=ids, dac_tables=table, dac_scale=scale)
                walls[nt].append(time.perf_counter() - t0)
        numba.set_num_threads(nmax)
        w1, wn = _median(walls[1]), _median(walls[nmax])
        out.update({"threads": nmax, "wall_1_s": w1, f"wall_{nmax}_s": wn,
                    "runs_per_s_1": n_runs / w1, "runs_per_s_all": n_runs / wn,
                    "speedup": w1 / wn, "parallel_efficiency": w1 / wn / nmax,
                    "speedup_best_of": min(walls[1]) / min(walls[nmax]), "repetitions": reps})
        if res is not None:
            sw0 = res.relay_switches(0)
            out["run0_switches"] = [sw0["jet_pitch"], sw0["jet_roll"], sw0["jet_yaw"]]
            out["switch_range"] = {
                k: [min(res.relay_switches(r)[k] for r in range(n_runs)),
                    max(res.relay_switches(r)[k] for r in range(n_runs))]
                for k in ("jet_pitch", "jet_roll", "jet_yaw")}
        return out

    def cold_compile(self, path: Path) -> dict:
        """Kernel compile in a fresh process with an empty cache, then again with it warm."""
        import subprocess
        import sys
        import tempfile
        code = ("import time, sys; t0 = time.perf_counter()\n"
                "from hybridsim.tape.runtape import load_tape\n"
                "from hybridsim.digital.console import analog_from_tape\n"
                "t1 = time.perf_counter(); tape = load_tape(sys.argv[1]); a = analog_from_tape(tape)\n"
                "t2 = time.perf_counter(); a.warm_up(); t3 = time.perf_counter()\n"
                "print(t1 - t0, t2 - t1, t3 - t2)\n")
        out = {}
        with tempfile.TemporaryDirectory(prefix="hybridsim-bench-cache-") as cache:
            env = dict(__import__("os").environ, HYBRIDSIM_CACHE=cache)
            for label in ("cold", "cached"):
                r = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True,
                                   text=True, env=env, cwd=str(self.root))
                if r.returncode != 0:
                    return {"error": r.stderr.strip().splitlines()[-1] if r.stderr else "failed"}
                imp, setup, comp = (float(v) for v in r.stdout.split())
                out[label] = {"import_s": imp, "setup_s": setup, "kernel_s": comp, "total_s": imp + setup + comp}
        return out

    def warm_run(self, path: Path) -> dict:
        """Process time of a whole ``hybridsim run TAPE`` with the kernel cache warm."""
        import sys
        import tempfile
        from .process import installed_env, time_process

        def timed(cmd: list[str]) -> tuple[float, float, float]:
            rc, wall, cpu, rss = time_process(cmd, self.root, env)
            if rc != 0:
                raise RuntimeError(f"{' '.join(cmd[2:4])} exited {rc}")
            return wall, cpu, rss
        reps = 2 if self.quick else 4
        with tempfile.TemporaryDirectory(prefix="hybridsim-bench-run-") as outdir:
            env = installed_env(outdir)
            cmd = [sys.executable, "-m", "hybridsim.cli", "run", str(path), "--quiet", "--out", outdir]
            try:
                rows = [timed(cmd) for _ in range(reps)]     # the first warms the cache
                # the part of it that is Python importing the command line (before any kernel)
                imports = [timed([sys.executable, "-c", "import hybridsim.cli.run"]) for _ in range(reps - 1)]
            except RuntimeError as exc:
                return {"error": str(exc)}
        warm = rows[1:]
        return {"tape": path.name, "bytecode_cached": True, "wall_s": _median([w for w, _, _ in warm]),
                "cpu_s": _median([c for _, c, _ in warm]), "peak_rss_mb": max(m for _, _, m in warm),
                "first_wall_s": rows[0][0], "import_wall_s": _median([w for w, _, _ in imports])}

def _met(key: str, value) -> bool | None:
    if value is None or (isinstance(value, float) and value != value):
        return None
    _, op, thr = TARGETS[key]
    return {"<=": value <= thr, ">=": value >= thr, "<": value < thr}[op]

def example_tapes(root: Path) -> list[Path]:
    """Every run tape under ``runtapes/`` (files that start a ``runtape:`` document)."""
    out = []
    for p in sorted((Path(root) / "runtapes").rglob("*.yaml")):
        if "out" in p.relative_to(root).parts:
            continue
        try:
            head = p.read_text(encoding="utf-8", errors="replace")[:4000]
        except OSError:
            continue
        if any(line.startswith("runtape:") for line in head.splitlines()):
            out.append(p)
    return out

def run_harness(root: str | Path = ".", out: str | Path | None = None, quick: bool = False,
                tapes: list[str] | None = None, reference: bool = True, subprocesses: bool = True,
                console=None) -> dict:
    """Run every measurement and write ``results.json`` and ``RESULTS.md`` into ``out``."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..report.files import write_json, write_text
    from ..report.terminal import console as make_console, description_column
    root = Path(root).resolve()
    out = Path(out) if out else root / "benchmarks"
    con = console or make_console(stderr=True)
    if tapes:
        paths = [Path(t).resolve() for t in tapes]
        for t in paths:
            if not t.exists():
                raise InputError("run tape not found", file=str(t), expected="an existing run tape")
    else:
        paths = example_tapes(root)
    if not paths:
        raise InputError("no run tapes to time", file=str(root / "runtapes"),
                         expected="the project root (with runtapes/*.yaml) as --root, or tapes after --tapes")
    ref_path = root / "runtapes" / REFERENCE_TAPE
    if reference and ref_path not in paths and ref_path.exists():
        paths.append(ref_path)
    results: dict = {"machine": machine_info(), "quick": quick, "tapes": [], "notes": []}
    t_start = time.perf_counter()
    with Progress(description_column(), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                  TimeElapsedColumn(), console=con, transient=False) as bar:
        b = _Bench(root, out, quick, con, bar)
        task = bar.add_task("tapes (numba / C / Python)", total=len(paths))
        for p in paths:
            bar.update(task, description=f"tape {p.name}")
            try:
                n_int = 20 if (quick and p.name == REFERENCE_TAPE) else None
                results["tapes"].append(compare.time_tape(b, p, n_int))
            except Exception as exc:  # noqa: BLE001 - one broken tape must not end the harness
                results["tapes"].append({"tape": str(p.relative_to(root)) if p.is_relative_to(root) else str(p),
                                         "error": f"{type(exc).__name__}: {exc}"})
            bar.advance(task)
        if reference and ref_path.exists():
            steps = ["reference checks + scipy + Python", "Euler check", "batch", "paced"]
            t2 = bar.add_task("reference workload", total=len(steps))
            n_ref = 20 if quick else None
            from ..tape.runtape import load_tape
            full = load_tape(ref_path).run.n_intervals
            ref = {}
            for name in steps:
                bar.update(t2, description=f"reference: {name}")
                try:
                    if name.startswith("reference"):
                        ref.update(compare.reference(b, ref_path, n_ref or full))
                    elif name == "Euler check" and not quick:
                        ref["euler"] = compare.euler_reference(b, ref_path)
                    elif name == "batch":
                        ref["batch"] = b.batch(ref_path, 5 if quick else full)
                    elif name == "paced":
                        ref["paced"] = paced.paced(b, ref_path, 20 if quick else None)
                except Exception as exc:  # noqa: BLE001
                    ref[name + "_error"] = f"{type(exc).__name__}: {exc}"
                bar.advance(t2)
            results["reference"] = ref
        if subprocesses:
            cold_paths = [p for p in paths if not quick or p.name in (SMALL_TAPE, paths[0].name)]
            t3 = bar.add_task("JIT cold / cached (subprocess)", total=len(cold_paths) + 1)
            for p in cold_paths:
                bar.update(t3, description=f"cold compile {p.name}")
                rel = str(p.relative_to(root)) if p.is_relative_to(root) else str(p)
                row = next((r for r in results["tapes"] if r.get("tape") == rel), None)
                try:
                    cc = b.cold_compile(p)
                except Exception as exc:  # noqa: BLE001
                    cc = {"error": str(exc)}
                if row is not None:
                    row["jit"] = cc
                bar.advance(t3)
            small = root / "runtapes" / SMALL_TAPE
            small = small if small.exists() else paths[0]
            bar.update(t3, description=f"hybridsim run {small.name} (warm cache)")
            try:
                results["warm_run"] = b.warm_run(small)
            except Exception as exc:  # noqa: BLE001
                results["warm_run"] = {"error": str(exc)}
            bar.advance(t3)
        try:
            results["autopatch_build"] = autopatch_build_time(100, reps=1 if quick else 3)
        except Exception as exc:  # noqa: BLE001
            results["autopatch_build"] = {"error": f"{type(exc).__name__}: {exc}"}
    results["notes"] = b.notes
    import os
    results["load_average_at_end"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    results["harness_peak_rss_mb"] = _peak_rss_mb()
    results["harness_wall_s"] = time.perf_counter() - t_start
    results["targets"] = evaluate_targets(results)
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "results.json", results)
    write_text(out / "RESULTS.md", render_markdown(results))
    write_text(out / "README_SECTION.md", render_readme_section(results))
    return results

def autopatch_build_time(n_states: int = 100, reps: int = 3) -> dict:
    """Wall and CPU time of ``tape build --patch auto`` of a synthetic ``n_states`` problem
    (:mod:`hybridsim.tape.autopatch.synthetic`), best of ``reps``, in a temporary folder."""
    import tempfile

    from ..tape.autopatch.synthetic import chain_problem
    from ..tape.build import build_tape
    best = None
    with tempfile.TemporaryDirectory() as d:
        path = chain_problem(d, n_states)
        for _ in range(reps):
            w0, c0 = time.perf_counter(), time.process_time()
            res = build_tape(path)
            w, c = time.perf_counter() - w0, time.process_time() - c0
            if best is None or w < best[0]:
                best = (w, c)
    return {"states": n_states, "components": res.autopatch.total, "inverters": res.autopatch.inverters,
            "wall_s": best[0], "cpu_s": best[1], "reps": reps}

def evaluate_targets(results: dict) -> list[dict]:
    ref_row = next((r for r in results["tapes"] if r.get("tape") == "runtapes/" + REFERENCE_TAPE
                    and "error" not in r), None)
    ref = results.get("reference", {})
    paced = ref.get("paced", {})
    measured: dict = {}
    if ref_row:
        measured["c_ratio"] = ref_row.get("ratio_to_c")
        lim = ref_row.get("equations_limit") or {}
        paired = (lim.get("paired") or {}).get("ratios", {})
        # the paired short rounds (one VM speed state per pair) where measured, else whole runs
        for key, pair, whole in (("limit_ratio", "exact/eq_c", lim.get("eq_c", {})),
                                 ("limit_ratio_nofma", "exact/eq_c_nofma", lim.get("eq_c_nofma", {})),
                                 ("limit_ratio_fast", "fast/eq_c", lim.get("fast", {}))):
            measured[key] = paired.get(pair, {}).get("median", whole.get("ratio"))
        measured["ref_time_scale"] = ref_row.get("time_scale")
        measured["jit_cold_s"] = (ref_row.get("jit") or {}).get("cold", {}).get("kernel_s")
    measured["scipy_speedup"] = ref.get("scipy", {}).get("speedup")
    if paced.get("status") == "measured":
        o = paced.get("overruns_at_1000") or [None]
        measured["paced_1000_overruns"] = max(o) if None not in o else None
        measured["paced_highest"] = paced.get("highest_clean_time_scale")
        measured["paced_highest_realtime"] = paced.get("highest_clean_time_scale_realtime")
        measured["interrupt_overhead_us"] = paced.get("overhead_us")
        measured["paced_highest_fast"] = (paced.get("fast") or {}).get("highest_clean_time_scale")
        measured["paced_highest_fast_realtime"] = (paced.get("fast") or {}).get("highest_clean_time_scale_realtime")
    measured["batch_scaling"] = ref.get("batch", {}).get("speedup")
    measured["warm_run_s"] = results.get("warm_run", {}).get("wall_s")
    rows = []
    for key, (desc, op, thr) in TARGETS.items():
        v = measured.get(key)
        rows.append({"key": key, "target": desc, "measured": v, "met": _met(key, v)})
    return rows
