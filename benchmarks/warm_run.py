"""Where a warm ``hybridsim run``'s time goes: the whole process, and each part of it.

    python benchmarks/warm_run.py                              # runtapes/mathieu.yaml, 15 processes a mode
    python benchmarks/warm_run.py runtapes/harmonic.yaml --processes 9 --cold 3

**Whole**: fresh processes of ``hybridsim run TAPE`` (default options) and ``hybridsim run
TAPE --quiet``, alternating, with the kernel cache warm (one unmeasured run first): medians of
the wall time, of the CPU time (the process and its strip chart's helper) and the peak RSS,
with the load average before and after.  **Parts**: as many fresh ``--quiet`` processes
again, each marking the time since its start at every step — the chart's helper started,
numpy/numba/the machine imported, the tape read, the machine set up, the kernel loaded from
the cache, the run, the trace files, the chart (the wait for the helper), the summary and
HTML report, the exit — and the helper its own (Python started, matplotlib imported, chart
drawn): medians of each mark.  The longest path of a warm run is the helper's (its
matplotlib import and the drawing), beside the parent's set-up.  ``--cold N``: N more
processes, each with an empty kernel cache of its own (the JIT-cold run).

Writes a Markdown section (default ``benchmarks/out/WARM_RUN.md``; ``--md`` to publish
elsewhere) and, with ``--json``, every figure.  Timings on a shared machine are noisy:
compare the medians, and read the load average beside them.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

#: The parent's marks, in the order a run reaches them, with what the step between the
#: previous mark and this one is.
PARENT_MARKS = [
    ("script", "interpreter start-up (to the command's first line)"),
    ("helper_spawned", "command line parsed, the chart's helper started"),
    ("imports", "rich, numpy, numba, the machine imported"),
    ("tape", "tape read and checked (YAML, patchboard)"),
    ("setup", "machine set up (layout, kernel source)"),
    ("kernel", "kernel loaded from the disk cache (numba)"),
    ("run", "the run"),
    ("trace", "trace files (.npz, .csv)"),
    ("chart", "strip chart: waiting for the helper"),
    ("files", "summary JSON, HTML report"),
    ("main", "terminal output, helper closed"),
    ("end", "process exit"),
]
HELPER_MARKS = [
    ("h_start", "helper: Python started"),
    ("h_ready", "helper: matplotlib imported"),
    ("h_drawn", "helper: chart drawn and written"),
]

#: The child's instrumentation, run as ``python -c CHILD LOG ARGS...`` (see :func:`_child`).
CHILD_ARG = "--child"


def hybridsim_command() -> list[str]:
    return [sys.executable, "-m", "hybridsim.cli"]


def _process_start() -> float:
    """This process's start (wall clock), from /proc where there is one."""
    try:
        with open("/proc/self/stat") as f:
            ticks = int(f.read().rsplit(")", 1)[1].split()[19])
        with open("/proc/uptime") as f:
            up = float(f.read().split()[0])
        return time.time() - (up - ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return time.time()


def _child(log: str, argv: list[str]) -> int:
    """One instrumented ``hybridsim run``: marks appended to ``log`` as ``NAME TIME`` lines
    (wall clock), the functions wrapped as their modules are imported (so the imports happen
    where the command makes them)."""
    import importlib.abc
    import importlib.util

    def mark(name: str) -> None:
        with open(log, "a") as f:
            f.write(f"{name} {time.time():.6f}\n")

    with open(log, "w") as f:
        f.write(f"start {_process_start():.6f}\n")
    mark("script")

    def after(fn, name):
        def wrapped(*a, **k):
            out = fn(*a, **k)
            mark(name)
            return out
        return wrapped

    def patch(mod) -> None:
        # the helper marks before it writes: once the parent has its chart it kills the helper
        n = mod.__name__
        if n == "hybridsim.report.chart_process":
            mod.CHILD = (f"import sys, time\nL = {log!r}\n"
                         "def mark(n):\n    open(L, 'a').write(f'{n} {time.time():.6f}\\n')\n"
                         "mark('h_start')\nout = sys.stdout.buffer\nnames = iter(('h_ready', 'h_drawn'))\n"
                         "class Out:\n    def write(self, b):\n        mark(next(names, 'h_more'))\n"
                         "        return out.write(b)\n"
                         "    def flush(self):\n        out.flush()\n"
                         "from hybridsim.report.chart_process import serve\nserve(out=Out())\n")
            spawn = mod.ChartProcess.spawn.__func__
            mod.ChartProcess.spawn = classmethod(lambda cls: after(spawn, "helper_spawned")(cls))
            mod.ChartProcess.strip_chart = after(mod.ChartProcess.strip_chart, "chart")
        elif n == "hybridsim.tape.runtape":
            mark("imports")
        elif n == "hybridsim.api":
            mod.load_tape = after(mod.load_tape, "tape")
            mod.write_run_files = after(mod.write_run_files, "files")
        elif n == "hybridsim.digital.console":
            c = mod.DigitalConsole
            c.__init__ = after(c.__init__, "setup")
            c.prepare = after(c.prepare, "kernel")
            c.run = after(c.run, "run")
        elif n == "hybridsim.report.run_report":
            mod.write_csv = after(mod.write_csv, "trace")

    wanted = {"hybridsim.report.chart_process", "hybridsim.tape.runtape", "hybridsim.api",
              "hybridsim.digital.console", "hybridsim.report.run_report"}

    class Hook(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name not in wanted:
                return None
            sys.meta_path.remove(self)
            try:
                spec = importlib.util.find_spec(name)
            finally:
                sys.meta_path.insert(0, self)
            loader = spec.loader
            run_module = loader.exec_module

            def exec_module(module):
                run_module(module)
                patch(module)
            loader.exec_module = exec_module
            return spec

    sys.meta_path.insert(0, Hook())
    sys.argv = ["hybridsim", *argv]
    from hybridsim.cli import main
    rc = main()          # as the program: its exit readied as the command line's is
    mark("main")
    return rc


def _timed(cmd: list[str], env: dict | None = None) -> tuple[float, float, float, int]:
    """(wall s, CPU s of the process and its children, peak RSS MB, exit code) of one process."""
    from hybridsim.bench.process import time_process   # not at the top: the child imports this file
    rc, wall, cpu, rss = time_process(cmd, ROOT, env)
    return wall, cpu, rss, rc


def _parts(tape: Path, out: Path, env: dict[str, str]) -> dict[str, float]:
    """One instrumented fresh --quiet process: each mark in seconds since its start."""
    log = out / "marks.txt"
    r = subprocess.run([sys.executable, str(Path(__file__).resolve()), CHILD_ARG, str(log), "run",
                        str(tape), "--quiet", "--out", str(out / "run")], capture_output=True, text=True,
                       cwd=str(ROOT), timeout=900, env=env)
    end = time.time()
    if r.returncode != 0:
        raise SystemExit(f"{tape}: hybridsim run exited {r.returncode}\n{r.stderr.strip()}")
    marks = {}
    for line in log.read_text().splitlines():
        name, t = line.split()
        marks.setdefault(name, float(t))
    marks["end"] = end
    t0 = marks.pop("start")
    return {k: v - t0 for k, v in marks.items()}


def _median(xs: list[float]) -> float | None:
    return statistics.median(xs) if xs else None


def measure(tape: Path, processes: int, cold: int) -> dict:
    from rich.progress import Progress
    modes = {"default": [], "quiet": ["--quiet"]}
    whole = {m: [] for m in modes}
    parts: list[dict] = []
    colds: list[float] = []
    load0 = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="hybridsim-warm-") as tmp, Progress(transient=True) as bar:
        task = bar.add_task(f"warm runs of {tape.name}", total=processes * 3 + cold + 1)
        base = [*hybridsim_command(), "run", str(tape), "--out", f"{tmp}/out"]
        from hybridsim.bench.process import installed_env
        renv = installed_env(tmp)
        _timed(base + ["--quiet"], env=renv)   # the kernel and bytecode caches warm, the font cache built
        bar.advance(task)
        for i in range(processes):
            order = list(modes) if i % 2 == 0 else list(reversed(list(modes)))
            for m in order:
                wall, cpu, rss, rc = _timed(base + modes[m], env=renv)
                if rc != 0:
                    raise SystemExit(f"{tape}: hybridsim run {' '.join(modes[m])} exited {rc}")
                whole[m].append((wall, cpu, rss))
                bar.advance(task)
            d = Path(tmp) / f"parts{i}"
            d.mkdir()
            parts.append(_parts(tape, d, renv))
            bar.advance(task)
        for _ in range(cold):
            with tempfile.TemporaryDirectory(prefix="hybridsim-cold-") as cache:
                env = dict(renv, HYBRIDSIM_CACHE=cache)
                env.pop("NUMBA_CACHE_DIR", None)
                wall, cpu, rss, rc = _timed(base + ["--quiet"], env=env)
                if rc != 0:
                    raise SystemExit(f"{tape}: the JIT-cold hybridsim run exited {rc}")
                colds.append(wall)
            bar.advance(task)
    names = [k for k, _ in PARENT_MARKS] + [k for k, _ in HELPER_MARKS]
    at = {k: _median([p[k] for p in parts if k in p]) for k in names}
    return {
        "tape": str(tape.resolve().relative_to(ROOT)) if tape.resolve().is_relative_to(ROOT) else str(tape),
        "processes": processes, "load_before": list(load0), "load_after": list(os.getloadavg()),
        "bytecode_cached": True,
        "whole": {m: {"wall_s": _median([w for w, _, _ in v]), "cpu_s": _median([c for _, c, _ in v]),
                      "peak_rss_mb": max(r for _, _, r in v), "walls": [w for w, _, _ in v]}
                  for m, v in whole.items()},
        "marks_s": at, "cold_walls_s": colds, "cold_wall_s": _median(colds),
    }


def render(res: dict, command: str) -> str:
    w = res["whole"]
    lb, la = res["load_before"], res["load_after"]
    L = ["## Where a warm `hybridsim run`'s time goes", "",
         f"`{command}` — {res['processes']} fresh processes of each kind, alternating, kernel cache warm; "
         f"{platform.python_implementation()} {platform.python_version()}, {os.cpu_count()} cores; load average "
         f"{lb[0]:.2f}/{lb[1]:.2f}/{lb[2]:.2f} before, {la[0]:.2f}/{la[1]:.2f}/{la[2]:.2f} after"
         + ("" if res["bytecode_cached"] else "; PYTHONDONTWRITEBYTECODE is set, so every process compiles "
            "hybridsim's own modules") + ".", "",
         "| process | wall (median) | CPU, with the chart's helper | peak RSS |", "|---|---:|---:|---:|"]
    for m, label in (("default", f"`hybridsim run {Path(res['tape']).name}`"),
                     ("quiet", f"`hybridsim run {Path(res['tape']).name} --quiet`")):
        L.append(f"| {label} | {w[m]['wall_s']:.2f} s | {w[m]['cpu_s']:.2f} s | {w[m]['peak_rss_mb']:.0f} MB |")
    if res.get("cold_wall_s") is not None:
        L.append(f"| the same, JIT-cold (empty cache; {len(res['cold_walls_s'])} processes) | "
                 f"{res['cold_wall_s']:.2f} s | | |")
    at = res["marks_s"]
    L += ["", "Each step of a `--quiet` run (median time since the process started at each mark, "
              "and the step before it):", "",
          "| step | at | takes |", "|---|---:|---:|"]
    prev = 0.0
    for k, label in PARENT_MARKS:
        if at.get(k) is None:
            continue
        L.append(f"| {label} | {at[k]:.3f} s | {at[k] - prev:.3f} s |")
        prev = at[k]
    prev = at.get("helper_spawned") or 0.0
    for k, label in HELPER_MARKS:
        if at.get(k) is None:
            continue
        L.append(f"| {label} | {at[k]:.3f} s | {at[k] - prev:.3f} s |")
        prev = at[k]
    if all(at.get(k) is not None for k in ("trace", "chart", "h_ready", "h_drawn")):
        waited = max(0.0, at["h_ready"] - at["trace"])
        L += ["", f"The parent asks for the chart at {at['trace']:.2f} s; the helper has matplotlib at "
                  f"{at['h_ready']:.2f} s and the chart drawn at {at['h_drawn']:.2f} s: the parent waits "
                  f"{at['chart'] - at['trace']:.2f} s for it, {waited:.2f} s of that for the helper's import."]
    return "\n".join(L) + "\n"


def main(argv: list[str] | None = None) -> int:
    args_in = sys.argv[1:] if argv is None else list(argv)
    if args_in[:1] == [CHILD_ARG]:
        return _child(args_in[1], args_in[2:])
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tape", nargs="?", default=str(ROOT / "runtapes" / "mathieu.yaml"))
    ap.add_argument("--processes", type=int, default=15, help="fresh processes of each kind (default 15)")
    ap.add_argument("--cold", type=int, default=0, help="JIT-cold processes (empty cache each)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "WARM_RUN.md"))
    ap.add_argument("--json", help="every figure as JSON here")
    args = ap.parse_args(args_in)
    tape = Path(args.tape)
    if not tape.is_file():
        ap.error(f"run tape not found: {tape}")
    if args.processes < 1 or args.cold < 0:
        ap.error("--processes must be at least 1 and --cold at least 0")
    from hybridsim.bench.render import publish_section, reproduce_command
    res = measure(tape, args.processes, args.cold)
    md = render(res, reproduce_command("benchmarks/warm_run.py", args_in))
    path = publish_section(md, args.md, args.json, res)
    print(md)
    print(f"written: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
