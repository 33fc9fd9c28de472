"""Growth: step cost and cold compile time against patch size, for each kernel kind.

    python benchmarks/growth.py                              # 10, 100, 1 000, 10 000 components
    python benchmarks/growth.py --sizes 10 100 --kinds table

Generated patches, two families:

* ``ring`` — a ring of damped second-order stages (two integrators, three pots, an
  inverter: 6 components a stage), every stage nudged by its neighbour and started from
  its own initial condition (0.5·cos i), so the state stays bounded, every element is live
  and no value decays into the subnormal range (where one multiplication costs ~100 times
  as much, which would measure the arithmetic unit, not the kernel; every timed run restarts
  from the ICs each 50 000 steps for the same reason: the LTV states decay);
* ``ltv`` — a random sparse linear system (rng 7): n/5 integrators, each fed through
  pots from 3 random others, a self-damping pot and one multiplying DAC.

One fresh process per patch, all sharing one kernel cache that starts empty: the first
process compiles the table-driven kernel (the *table kernel* row: its one compile, for
every patch); in every patch's process the table kernel is loaded from the cache, and the
straight-line kernel — generated from this patch's wiring, so never seen before — is
compiled cold (only the shared helpers of ``support.py`` are cached after the first row).
*Kernel compile* = the kernel's own numba compile (``Kernel.compile_seconds``: for a table
row, loading the cached kernel); *set-up* = the whole console set-up (code generation or the
op table included); *ns/step* = the best of 5 (``--rounds``) runs of enough RK4 steps for
≈0.2 s, the two kernels taking turns in the same process (the same load for both; the ratio of
the medians beside that of the best), and
*ns/step/component*.  A process still compiling after ``--compile-limit`` seconds is
stopped: its rows say so (the table row of that patch is timed before the straight-line
compile starts, so it survives).  Writes a Markdown section (default
``benchmarks/out/GROWTH.md``) and, with ``--json``, every figure.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from hybridsim.argtypes import whole

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

WORKER = r"""
import json, sys, time
import numpy as np
sys.path.insert(0, {root!r})
from hybridsim.machine.patchboard import load_patchboard
from hybridsim.machine.console import AnalogConsole
patch = load_patchboard({pb!r})
n = len(patch.components)
steps = int(max(200, min(2_000_000, 0.2 / max(n * 3e-9, 1e-9))))
CHUNK = 50_000
cons, rows = {{}}, {{}}

def time_runs(kinds, rounds):
    # `rounds` runs of `steps` steps, the kinds taking turns (the same load for each): the best
    # and the median; from the ICs again every CHUNK steps (50 s of problem time, untimed
    # reset), so that a decaying state never reaches the subnormal range
    walls = {{k: [] for k in kinds}}
    for _ in range(rounds):
        for k in kinds:
            wall = 0.0
            for a in range(0, steps, CHUNK):
                cons[k].reset()
                t1 = time.perf_counter()
                cons[k].operate(min(CHUNK, steps - a))
                wall += time.perf_counter() - t1
            walls[k].append(wall)
    for k in kinds:
        rows[k]["ns_per_step"] = 1e9 * min(walls[k]) / steps
        rows[k]["ns_per_step_median"] = 1e9 * float(np.median(walls[k])) / steps
        rows[k]["rounds"] = rounds
        rows[k]["max_state_mu"] = float(np.max(np.abs(cons[k].x))) if cons[k].x.size else 0.0
        print(json.dumps(rows[k]), flush=True)

for kind in {kinds!r}:      # the table kernel first: timed alone too, in case the straight compile is stopped
    t0 = time.perf_counter()
    con = AnalogConsole(patch, step=1e-3, method="rk4", kernel=kind, record=[])
    con.warm_up()
    con.operate(1)
    cons[kind] = con
    rows[kind] = {{"components": n, "kind": kind, "steps": steps, "setup_s": time.perf_counter() - t0,
                   "compile_s": float(sum(con.kernel.compile_seconds.values()))}}
    if len(cons) == 1:
        time_runs([kind], 3)
if len(cons) > 1:
    time_runs(list(cons), {rounds})
"""


def ring_patch(n_components: int) -> str:
    """A ring of damped oscillators, 6 components a stage, each stage nudged by its neighbour."""
    stages = max(1, n_components // 6)
    lines = ["patchboard: growth ring", "components:"]
    for i in range(stages):
        j = (i - 1) % stages
        lines += [
            f"  - {{id: v{i}, type: integrator, ic: 0.0, inputs: [kx{i}, kc{i}, kn{i}]}}",
            f"  - {{id: x{i}, type: integrator, ic: {0.5 * math.cos(i):.4f}, inputs: [n{i}]}}",
            f"  - {{id: n{i}, type: inverter, inputs: [v{i}]}}",
            f"  - {{id: kx{i}, type: pot, setting: 0.9, input: x{i}}}",
            f"  - {{id: kc{i}, type: pot, setting: 0.2, input: v{i}}}",
            f"  - {{id: kn{i}, type: pot, setting: 0.05, input: x{j}}}",
        ]
    return "\n".join(lines) + "\n"


def ltv_patch(n_components: int, seed: int = 7) -> str:
    """A random sparse linear time-varying system of about ``n_components`` elements."""
    import numpy as np
    rng = np.random.default_rng(seed)
    n = max(2, n_components // 5)       # per state: integrator, 3 pots, 1 DAC (+ shared inverters)
    lines = ["patchboard: growth ltv", "components:"]
    for i in range(n):
        srcs = rng.choice([k for k in range(n) if k != i], size=min(3, n - 1), replace=False)
        ins = [f"a{i}_{k}" for k in srcs] + [f"d{i}", f"s{i}"]
        lines.append(f"  - {{id: x{i}, type: integrator, ic: {0.1 * ((i % 7) - 3):.2f}, inputs: [{', '.join(ins)}]}}")
        for k in srcs:
            lines.append(f"  - {{id: a{i}_{k}, type: pot, setting: {rng.uniform(0.02, 0.2):.4f}, input: x{k}}}")
        lines.append(f"  - {{id: d{i}, type: dac, value: {rng.uniform(-0.2, 0.2):.4f}, input: x{(i + 1) % n}}}")
        lines.append(f"  - {{id: s{i}, type: pot, setting: 0.5, input: x{i}}}")   # self-damping
    return "\n".join(lines) + "\n"


FAMILIES = {"ring": ring_patch, "ltv": ltv_patch}


def measure(family: str, size: int, kinds: list[str], limit: float, cache: str, rounds: int = 5) -> list[dict]:
    """The rows of one patch, measured in one fresh process with kernel cache ``cache``."""
    with tempfile.TemporaryDirectory(prefix="hybridsim-growth-") as tmp:
        pb = Path(tmp) / f"{family}_{size}.yaml"
        pb.write_text(FAMILIES[family](size), encoding="utf-8")
        env = {**os.environ, "HYBRIDSIM_CACHE": cache}
        t0 = time.perf_counter()
        status = "measured"
        try:
            r = subprocess.run([sys.executable, "-c", WORKER.format(root=str(ROOT), pb=str(pb), kinds=kinds, rounds=rounds)],
                               capture_output=True, text=True, timeout=limit, env=env)
            out, err = r.stdout, r.stderr
            if r.returncode != 0:
                status = "failed: " + (err.strip().splitlines() or ["?"])[-1][:120]
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            status = f"stopped after {limit:.0f} s (compiling)"
    got: dict[str, dict] = {}
    for line in out.strip().splitlines():
        if line.startswith("{"):
            row = json.loads(line)
            got[row["kind"]] = row
    rows = []
    for kind in kinds:
        row = got.get(kind)
        if row is None:
            rows.append({"family": family, "size": size, "kind": kind, "status": status})
            continue
        row.update(family=family, size=size, status="measured", process_s=time.perf_counter() - t0)
        row["ns_per_step_per_component"] = row["ns_per_step"] / row["components"]
        rows.append(row)
    return rows


def markdown(rows: list[dict], command: str, rounds: int = 5) -> str:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    L = ["## Growth: step cost and compile time against patch size", "",
         f"Measured by `{command}` on {platform.machine()} with {os.cpu_count()} cores, Python "
         f"{platform.python_version()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
         f"{load} at the end (a shared VM on which other jobs ran: absolute times are inflated and "
         "noisy, ratios within one run are what to read).  One fresh process per patch, both kernels timed "
         f"in turns in it (RK4, {rounds} rounds: the best, in brackets the ratio of the medians); the "
         "straight-line kernel compiled cold for the patch, the table "
         "kernel loaded from the cache after its one compile (the *table kernel* row).", "",
         "| family | components | kernel | kernel compile [s] | set-up [s] | ns/step | ns/step/component | table ÷ straight |",
         "|---|--:|---|--:|--:|--:|--:|--:|"]
    by = {(r["family"], r["size"], r.get("kind")): r for r in rows}
    for r in rows:
        if r["status"] != "measured":
            L.append(f"| {r['family']} | ~{r['size']} | {r['kind']} | {r['status']} | | | | |")
            continue
        other = by.get((r["family"], r["size"], "straight"))
        ratio = ""
        if r["kind"] == "table" and other and other.get("status") == "measured":
            ratio = f"{r['ns_per_step'] / other['ns_per_step']:.1f}×"
            if "ns_per_step_median" in r and "ns_per_step_median" in other:
                ratio += f" ({r['ns_per_step_median'] / other['ns_per_step_median']:.1f}×)"
        L.append(f"| {r['family']} | {r['components']} | {r['kind']} | {r['compile_s']:.2f} | {r['setup_s']:.2f} | "
                 f"{r['ns_per_step']:,.0f} | {r['ns_per_step_per_component']:.2f} | {ratio} |")
    return "\n".join(L) + "\n"



def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[10, 100, 1000, 10000])
    ap.add_argument("--kinds", nargs="*", default=["straight", "table"], choices=["straight", "table"])
    ap.add_argument("--families", nargs="*", default=["ring", "ltv"], choices=list(FAMILIES))
    ap.add_argument("--compile-limit", type=float, default=900.0, help="seconds before a measurement is stopped")
    ap.add_argument("--cache", help="a kernel cache to use as it is (the table kernel already compiled "
                                    "there: no 'table kernel' row); default: a new, empty one")
    ap.add_argument("--rounds", type=whole(minimum=1), default=5, help="timed runs of each kernel, in turns (the best "
                                                              "and the median are reported)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "GROWTH.md"))
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    from rich.console import Console
    from rich.progress import Progress

    from hybridsim.bench.render import publish_section, reproduce_command
    con = Console(stderr=True)
    rows = []
    kinds = sorted(args.kinds, key=lambda k: k != "table")     # the table kernel first in each process
    jobs = [(f, s) for f in args.families for s in args.sizes]
    with tempfile.TemporaryDirectory(prefix="hybridsim-growth-cache-") as tmp_cache, \
            Progress(console=con, transient=True) as bar:
        cache = args.cache or tmp_cache
        task = bar.add_task("growth", total=len(jobs) + ("table" in kinds))
        if "table" in kinds and not args.cache:      # its one compile, cold, on the smallest patch
            bar.update(task, description="table kernel: its one compile")
            row = measure(args.families[0], min(args.sizes), ["table"], args.compile_limit, cache)[0]
            row["kind"] = "table kernel"
            rows.append(row)
            bar.advance(task)
        for f, s in jobs:
            bar.update(task, description=f"{f} {s}: {', '.join(kinds)}")
            rows += measure(f, s, kinds, args.compile_limit, cache, args.rounds)
            bar.advance(task)
    md = markdown(rows, reproduce_command("benchmarks/growth.py", argv), args.rounds)
    print(md)
    publish_section(md, args.md, args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
