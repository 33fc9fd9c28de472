"""Growth: step cost and cold compile time against patch size, for each kernel kind.

    python benchmarks/growth.py                              # 10, 100, 1 000, 10 000 components
    python benchmarks/growth.py --sizes 10 100 --kinds table

Generated patches, two families:

* ``ring`` — a ring of damped second-order stages (two integrators, three pots, an
  inverter: 6 components a stage), every stage nudged by its neighbour, so the state
  stays bounded and every element is live;
* ``ltv`` — a random sparse linear system (rng 7): n/4 integrators, each fed through
  pots from 3 random others and from one multiplying DAC, with inverters where a sign is
  needed.

Each (family, size, kind) is measured in a fresh process with an empty kernel cache
(``HYBRIDSIM_CACHE`` in a temporary folder): *cold compile* = the kernel's own numba
compile (``Kernel.compile_seconds``); *set-up* = the whole console set-up in that process,
code generation and the first compile of the shared helpers included; *ns/step* = the best of 3 runs of
enough RK4 steps for ≈0.2 s, and *ns/step/component*.  A measurement whose compile exceeds
``--compile-limit`` seconds is stopped and reported as such.  Writes a Markdown section
(default ``benchmarks/out/GROWTH.md``) and, with ``--json``, every figure.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

WORKER = r"""
import json, sys, time
import numpy as np
sys.path.insert(0, {root!r})
from hybridsim.machine.patchboard import load_patchboard
from hybridsim.machine.console import AnalogConsole
patch = load_patchboard({pb!r})
t0 = time.perf_counter()
con = AnalogConsole(patch, step=1e-3, method="rk4", kernel={kind!r}, record=[])
con.warm_up()
con.operate(1)
setup_s = time.perf_counter() - t0
compile_s = float(sum(con.kernel.compile_seconds.values()))
n = len(patch.components)
steps = int(max(200, min(2_000_000, 0.2 / max(n * 3e-9, 1e-9))))
best = float("inf")
for _ in range(3):
    con.reset()
    t1 = time.perf_counter()
    con.operate(steps)
    best = min(best, time.perf_counter() - t1)
peak = float(np.max(np.abs(con.x))) if con.x.size else 0.0
print(json.dumps({{"components": n, "kind": con.kernel.kind, "compile_s": compile_s, "setup_s": setup_s, "steps": steps,
                  "ns_per_step": 1e9 * best / steps, "max_state_mu": peak}}))
"""


def ring_patch(n_components: int) -> str:
    """A ring of damped oscillators, 6 components a stage, each stage nudged by its neighbour."""
    stages = max(1, n_components // 6)
    lines = ["patchboard: growth ring", "components:"]
    for i in range(stages):
        j = (i - 1) % stages
        lines += [
            f"  - {{id: v{i}, type: integrator, ic: 0.0, inputs: [kx{i}, kc{i}, kn{i}]}}",
            f"  - {{id: x{i}, type: integrator, ic: {0.5 if i == 0 else 0.0}, inputs: [n{i}]}}",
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


def measure(family: str, size: int, kind: str, limit: float) -> dict:
    with tempfile.TemporaryDirectory(prefix="hybridsim-growth-") as tmp:
        pb = Path(tmp) / f"{family}_{size}.yaml"
        pb.write_text(FAMILIES[family](size), encoding="utf-8")
        env = {**os.environ, "HYBRIDSIM_CACHE": str(Path(tmp) / "cache")}
        t0 = time.perf_counter()
        try:
            r = subprocess.run([sys.executable, "-c", WORKER.format(root=str(ROOT), pb=str(pb), kind=kind)],
                               capture_output=True, text=True, timeout=limit + 120, env=env)
        except subprocess.TimeoutExpired:
            return {"family": family, "size": size, "kind": kind, "status": f"over {limit + 120:.0f} s"}
        if r.returncode != 0:
            return {"family": family, "size": size, "kind": kind,
                    "status": "failed: " + (r.stderr.strip().splitlines() or ["?"])[-1][:120]}
        out = json.loads(r.stdout.strip().splitlines()[-1])
        out.update(family=family, size=size, status="measured", process_s=time.perf_counter() - t0)
        out["ns_per_step_per_component"] = out["ns_per_step"] / out["components"]
        return out


def markdown(rows: list[dict], command: str) -> str:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    L = ["## Growth: step cost and compile time against patch size", "",
         f"Measured by `{command}` on {platform.machine()} with {os.cpu_count()} cores, Python "
         f"{platform.python_version()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
         f"{load} (a shared VM: ratios within one run are what to read).  Each row is a fresh process "
         "with an empty kernel cache; RK4, best of 3.", "",
         "| family | components | kernel | cold compile [s] | set-up [s] | ns/step | ns/step/component | table ÷ straight |",
         "|---|--:|---|--:|--:|--:|--:|--:|"]
    by = {(r["family"], r["size"], r.get("kind")): r for r in rows}
    for r in rows:
        if r["status"] != "measured":
            L.append(f"| {r['family']} | ~{r['size']} | {r['kind']} | {r['status']} | | | | |")
            continue
        other = by.get((r["family"], r["size"], "straight"))
        ratio = (f"{r['ns_per_step'] / other['ns_per_step']:.1f}×" if r["kind"] == "table" and other
                 and other.get("status") == "measured" else "")
        L.append(f"| {r['family']} | {r['components']} | {r['kind']} | {r['compile_s']:.2f} | {r['setup_s']:.2f} | "
                 f"{r['ns_per_step']:,.0f} | {r['ns_per_step_per_component']:.2f} | {ratio} |")
    return "\n".join(L) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[10, 100, 1000, 10000])
    ap.add_argument("--kinds", nargs="*", default=["straight", "table"], choices=["straight", "table"])
    ap.add_argument("--families", nargs="*", default=["ring", "ltv"], choices=list(FAMILIES))
    ap.add_argument("--compile-limit", type=float, default=600.0, help="seconds before a measurement is stopped")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "GROWTH.md"))
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    from rich.console import Console
    from rich.progress import Progress

    from hybridsim.report.files import write_json, write_text
    con = Console(stderr=True)
    rows = []
    jobs = [(f, s, k) for f in args.families for s in args.sizes for k in args.kinds]
    with Progress(console=con, transient=True) as bar:
        task = bar.add_task("growth", total=len(jobs))
        for f, s, k in jobs:
            bar.update(task, description=f"{f} {s} {k}")
            rows.append(measure(f, s, k, args.compile_limit))
            bar.advance(task)
    cmd = "python benchmarks/growth.py" + "".join(f" {a}" for a in (argv if argv is not None else sys.argv[1:]))
    md = markdown(rows, cmd.strip())
    print(md)
    write_text(args.md, md)
    if args.json:
        write_json(args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
