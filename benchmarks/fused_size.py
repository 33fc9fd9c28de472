"""Which patches should get the fused one-function loop: fused against chunked, by size.

    python benchmarks/fused_size.py                       # the saturating tapes, sling load, rings, LTV
    python benchmarks/fused_size.py --patches ring:198 runtapes/reentry/built/reentry_saturating.yaml+located

A patch above ``kernel.CHUNK`` components is emitted in chunks of ``CHUNK`` and stepped by
the generic loop (one call per chunk and stage); up to it, by the fused loop (the whole step
in ``run_schedule`` over scalar locals).  For each patch this compiles the straight-line
kernel both ways (``--chunks``: the first value gives the chunked kernel, the second — above
any patch's size — the fused one) cold, each compile in a fresh process with its own empty
kernel cache (so numba's own helpers are compiled too, as in ``hybridsim bench``'s *JIT
cold*), ``--compiles`` times in alternating order, and reports the median wall and CPU
seconds of ``warm_up`` (CPU time is the figure to read on a loaded machine: the wall time of
a compile is stretched by every other job).  Then one process loads both kernels from those
caches and times them in turns (``--rounds``, RK4, h = 1 ms, each round enough steps for
≈0.25 s and from the ICs again every 50 000 steps): median wall and CPU ns/step, and whether
the two end in the same state bit for bit (they must).

Patches: a run tape path (its patch, pots, ICs and parameters; DACs at their tape values),
``ring:N`` or ``ltv:N`` (the generators of ``benchmarks/growth.py``); ``+located`` makes every
relay and comparator of a tape locate its switching instant (``locate: true``), or adds a
located relay every fifth ring stage.  Writes a Markdown section (default
``benchmarks/out/FUSED_SIZE.md``) and, with ``--json``, every figure.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from hybridsim.argtypes import whole

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DEFAULT_PATCHES = ["runtapes/reentry/built/reentry_saturating.yaml",
                   "runtapes/reentry/built/reentry_saturating.yaml+located",
                   "runtapes/sling_load/built/sling_load_analog.yaml",
                   "ring:132", "ring:198", "ring:264+located", "ring:396", "ltv:150", "ltv:250"]


def make_console(spec: str, chunk: int):
    """The analog console of patch ``spec`` with ``kernel.CHUNK = chunk`` (its kernel not yet compiled)."""
    from hybridsim.machine import kernel as kmod
    from hybridsim.machine.console import AnalogConsole
    from hybridsim.machine.patchboard import load_patchboard
    kmod.CHUNK = chunk
    kmod.FUSED_UP_TO = chunk          # the fused loop exactly up to CHUNK components
    src, _, located = spec.partition("+")
    if src.endswith(".yaml"):
        from hybridsim.digital.console import analog_from_tape
        from hybridsim.tape.runtape import load_tape
        tape = load_tape(src)
        if located:
            for c in tape.patch.components.values():
                if c.type.name in ("relay", "comparator"):
                    c.spec["locate"] = True
        return analog_from_tape(tape, record=[])
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import growth
    family, n = src.split(":")
    text = growth.FAMILIES[family](int(n))
    if located:       # a located relay every fifth ring stage, into that stage's v through a pot
        stages = int(n) // 6
        extra = []
        for i in range(0, stages, 5):
            text = text.replace(f"inputs: [kx{i}, kc{i}, kn{i}]", f"inputs: [kx{i}, kc{i}, kn{i}, kr{i}]")
            extra += [f"  - {{id: rl{i}, type: relay, input: x{i}, levels: 2, hysteresis: 0.1, "
                      f"magnitude: 0.2, locate: true}}",
                      f"  - {{id: kr{i}, type: pot, setting: 0.05, input: rl{i}}}"]
        text += "\n".join(extra) + "\n"
    with tempfile.TemporaryDirectory(prefix="hybridsim-fused-size-") as tmp:
        pb = Path(tmp) / "patch.yaml"
        pb.write_text(text, encoding="utf-8")
        patch = load_patchboard(pb)
    return AnalogConsole(patch, step=1e-3, method="rk4", kernel="straight", record=[])


def worker_compile(spec: str, chunk: int) -> dict:
    con = make_console(spec, chunk)
    t0, c0 = time.perf_counter(), time.process_time()
    con.warm_up()
    src = Path(con.kernel.source_path).read_text(encoding="utf-8")
    return {"components": len(con.patch.components), "chunked": "def _eval_0(" in src or "def _start_0(" in src,
            "compile_wall_s": time.perf_counter() - t0, "compile_cpu_s": time.process_time() - c0,
            "load": os.getloadavg()[0]}


def worker_time(spec: str, chunks: list[int], rounds: int) -> dict:
    import numpy as np
    cons = {}
    for c in chunks:
        cons[c] = make_console(spec, c)
        cons[c].warm_up()
    first = cons[chunks[0]]
    first.reset()
    t0 = time.perf_counter()
    first.operate(2000)
    steps = int(max(2000, 0.25 / ((time.perf_counter() - t0) / 2000)))
    wall = {c: [] for c in chunks}
    cpu = {c: [] for c in chunks}
    for r in range(rounds):
        for c in (chunks if r % 2 == 0 else chunks[::-1]):
            w = q = 0.0
            for a in range(0, steps, 50_000):
                cons[c].reset()
                t1, q1 = time.perf_counter(), time.process_time()
                cons[c].operate(min(50_000, steps - a))
                w += time.perf_counter() - t1
                q += time.process_time() - q1
            wall[c].append(1e9 * w / steps)
            cpu[c].append(1e9 * q / steps)
    same = all(np.array_equal(cons[chunks[0]].x, cons[c].x) and np.array_equal(cons[chunks[0]].v, cons[c].v)
               for c in chunks)
    return {"steps": steps, "rounds": rounds, "load": os.getloadavg()[0], "same_state": bool(same),
            "ns_wall": {str(c): statistics.median(wall[c]) for c in chunks},
            "ns_cpu": {str(c): statistics.median(cpu[c]) for c in chunks}}


def _run(args: list[str], cache: str) -> dict:
    env = {**os.environ, "HYBRIDSIM_CACHE": cache}
    r = subprocess.run([sys.executable, __file__, "--worker", *args], capture_output=True, text=True,
                       env=env, cwd=str(ROOT))
    if r.returncode != 0:
        return {"error": (r.stderr.strip().splitlines() or ["failed"])[-1][:200]}
    return json.loads(r.stdout.strip().splitlines()[-1])


def measure(spec: str, chunks: list[int], compiles: int, rounds: int) -> dict:
    """Cold compiles of each kernel in alternating fresh processes, then both timed in one."""
    row: dict = {"patch": spec, "compiles": {str(c): [] for c in chunks}}
    caches: dict[int, str] = {}
    try:
        for rep in range(compiles):
            for c in (chunks if rep % 2 == 0 else chunks[::-1]):
                cache = tempfile.mkdtemp(prefix="hybridsim-fused-size-cache-")
                got = _run(["compile", spec, str(c)], cache)
                if "error" in got:
                    row["error"] = got["error"]
                    return row
                row["components"] = got.pop("components")
                row["compiles"][str(c)].append(got)
                if c in caches:
                    shutil.rmtree(caches[c], ignore_errors=True)
                caches[c] = cache
        both = tempfile.mkdtemp(prefix="hybridsim-fused-size-cache-")
        caches[-1] = both
        for c in chunks:           # the two kernels' cache entries side by side (distinct names)
            shutil.copytree(caches[c], both, dirs_exist_ok=True)
        got = _run(["time", spec, ",".join(map(str, chunks)), str(rounds)], both)
        if "error" in got:
            row["error"] = got["error"]
            return row
        row.update(got)
    finally:
        for d in caches.values():
            shutil.rmtree(d, ignore_errors=True)
    for c in chunks:
        runs = row["compiles"][str(c)]
        row.setdefault("compile_cpu_s", {})[str(c)] = statistics.median(r["compile_cpu_s"] for r in runs)
        row.setdefault("compile_wall_s", {})[str(c)] = statistics.median(r["compile_wall_s"] for r in runs)
        row.setdefault("chunked", {})[str(c)] = runs[0]["chunked"]
    return row


def markdown(rows: list[dict], chunks: list[int], command: str) -> str:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    a, b = (str(c) for c in chunks)
    L = ["## Fused loop or chunks: cold compile and step cost by patch", "",
         f"Measured by `{command}`, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {load} "
         f"at the end.  *Chunked*: `CHUNK = {a}`; *fused*: `CHUNK = {b}`.  Compile: median of the cold "
         "compiles (fresh process, empty cache), CPU seconds (wall in brackets); ns/step: median of the "
         "rounds, the two kernels in turns in one process, CPU (wall in brackets).", "",
         "| patch | components | chunked compile s | fused compile s | chunked ns/step | fused ns/step "
         "| fused speed-up | same state |", "|---|--:|--:|--:|--:|--:|--:|:-:|"]
    for r in rows:
        if "error" in r:
            L.append(f"| {r['patch']} | | {r['error']} | | | | | |")
            continue
        cc, cw, nc, nw = r["compile_cpu_s"], r["compile_wall_s"], r["ns_cpu"], r["ns_wall"]
        L.append(f"| {r['patch']} | {r['components']} | {cc[a]:.1f} ({cw[a]:.1f}) | {cc[b]:.1f} ({cw[b]:.1f}) | "
                 f"{nc[a]:,.0f} ({nw[a]:,.0f}) | {nc[b]:,.0f} ({nw[b]:,.0f}) | {nc[a] / nc[b]:.2f}× | "
                 f"{'yes' if r['same_state'] else '**no**'} |")
    return "\n".join(L) + "\n"



def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--worker"]:
        what, spec, rest = argv[1], argv[2], argv[3:]
        out = (worker_compile(spec, int(rest[0])) if what == "compile"
               else worker_time(spec, [int(c) for c in rest[0].split(",")], int(rest[1])))
        print(json.dumps(out))
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--patches", nargs="*", default=DEFAULT_PATCHES)
    ap.add_argument("--chunks", type=whole(minimum=1), nargs=2, default=[128, 100_000],
                    help="CHUNK for the chunked kernel and for the fused one (above every patch's size)")
    ap.add_argument("--compiles", type=whole(minimum=1), default=2, help="cold compiles of each kernel, alternating")
    ap.add_argument("--rounds", type=whole(minimum=1), default=9, help="timed rounds of each kernel, in turns")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "FUSED_SIZE.md"))
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    from rich.console import Console
    from rich.progress import Progress

    from hybridsim.bench.render import publish_section, reproduce_command
    rows = []
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task("fused or chunked", total=len(args.patches))
        for spec in args.patches:
            bar.update(task, description=f"{spec}: {2 * args.compiles} cold compiles, then timing")
            rows.append(measure(spec, args.chunks, args.compiles, args.rounds))
            bar.advance(task)
    md = markdown(rows, args.chunks, reproduce_command("benchmarks/fused_size.py", argv))
    print(md)
    publish_section(md, args.md, args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
