"""Fresh-process paced runs: does the first interrupt of a new ``hybridsim run`` overrun?

    python benchmarks/first_interrupt.py                       # every paced tape, 20 processes each
    python benchmarks/first_interrupt.py runtapes/paced_mathieu.yaml --processes 5
    python benchmarks/first_interrupt.py runtapes/reentry_ref.yaml --time-scale 10000 --realtime

Each process is a new ``hybridsim run TAPE --quiet`` (warm kernel cache, as a user's second
run of the day; the first run of a new tape also compiles, before the clock starts) at the
tape's own time scale (or ``--time-scale``; ``--kernel``, ``--realtime`` are passed on).  From each process's ``*_interrupts.npz`` it takes the overruns and
the digital cycle times (sample → tasks → DAC transfer → integrate) of the first 10
interrupts and of the rest, and reports p50/p99/max of each over all processes.  Writes a
Markdown section (default ``benchmarks/out/FIRST_INTERRUPT.md``; ``--md`` to publish
elsewhere) and, with ``--json``, every figure.
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rich.console import Console  # noqa: E402
from rich.progress import Progress  # noqa: E402

from hybridsim.bench.render import publish_section, reproduce_command  # noqa: E402

FIRST = 10


def paced_tapes() -> list[Path]:
    """The example tapes whose ``pace:`` section asks for a paced run."""
    return sorted(p for p in (ROOT / "runtapes").glob("*.yaml") if "mode: paced" in p.read_text())


def hybridsim_command() -> list[str]:
    exe = Path(sys.executable).with_name("hybridsim")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "hybridsim.cli"]


def one_process(tape: Path, out: Path, extra: list[str]) -> dict:
    """One fresh ``hybridsim run`` of ``tape``; its per-interrupt log."""
    proc = subprocess.run([*hybridsim_command(), "run", str(tape), "--quiet", "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=300)
    log_file = out / f"{tape.stem}_interrupts.npz"
    if not log_file.exists():      # the run failed before it paced: say why, once
        raise SystemExit(f"{tape}: hybridsim run exited {proc.returncode} without an interrupt log\n"
                         + (proc.stderr.strip() or proc.stdout.strip()))
    log = np.load(log_file)
    return {"exit": proc.returncode, "cycle": log["cycle_s"], "budget": log["budget_s"],
            "overrun": log["overrun"].astype(bool)}


def stats_us(x: np.ndarray) -> dict:
    return {"p50": float(np.percentile(x, 50) * 1e6), "p99": float(np.percentile(x, 99) * 1e6),
            "max": float(np.max(x) * 1e6)} if x.size else {"p50": None, "p99": None, "max": None}


def measure(tape: Path, processes: int, progress, task, extra: list[str]) -> dict:
    first, rest, overruns, first_overruns, exits = [], [], 0, 0, []
    for _ in range(processes):
        with tempfile.TemporaryDirectory(prefix="hybridsim-first-") as tmp:
            r = one_process(tape, Path(tmp), extra)
        exits.append(r["exit"])
        first.append(r["cycle"][:FIRST])
        rest.append(r["cycle"][FIRST:])
        overruns += int(r["overrun"].sum())
        first_overruns += int(r["overrun"][:1].sum())
        progress.advance(task)
    return {"tape": str(tape.resolve().relative_to(ROOT)) if tape.resolve().is_relative_to(ROOT) else str(tape),
            "processes": processes, "budget_us": float(r["budget"][0] * 1e6),
            "interrupts": int(r["cycle"].size), "overruns": overruns,
            "processes_overrunning_at_interrupt_0": first_overruns,
            "exit_codes": sorted(set(exits)),
            "first10_us": stats_us(np.concatenate(first)), "rest_us": stats_us(np.concatenate(rest))}


def markdown(rows: list[dict], command: str) -> str:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    lines = [
        "## Paced runs from a fresh process: the first interrupt",
        "",
        f"Measured by `{command}` on {platform.machine()} with {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
        f"load average {load}.  Each process is a new `hybridsim run TAPE --quiet` at the tape's "
        "own time scale unless the command says otherwise (warm kernel cache); "
        "cycle = sample → tasks → DAC transfer → integrate, "
        f"over all processes, for the first {FIRST} interrupts and for the rest.",
        "",
        "| tape | processes | budget | overruns (at interrupt 0) | first 10: p50 / p99 / max | "
        "rest: p50 / p99 / max |",
        "|---|--:|--:|--:|--:|--:|",
    ]
    for r in rows:
        f, s = r["first10_us"], r["rest_us"]
        lines.append(f"| `{Path(r['tape']).name}` | {r['processes']} | {r['budget_us']:.0f} µs "
                     f"| {r['overruns']} ({r['processes_overrunning_at_interrupt_0']}) "
                     f"| {f['p50']:.1f} / {f['p99']:.1f} / {f['max']:.1f} µs "
                     f"| {s['p50']:.1f} / {s['p99']:.1f} / {s['max']:.1f} µs |")
    lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tapes", nargs="*", help="run tapes (default: every paced tape in runtapes/)")
    ap.add_argument("--processes", type=int, default=20, help="fresh processes per tape")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "FIRST_INTERRUPT.md"))
    ap.add_argument("--json", help="also write every figure to this JSON file")
    ap.add_argument("--time-scale", type=float, help="run paced at this time scale (default: the tape's)")
    ap.add_argument("--kernel", help="kernel kind (default: the tape's)")
    ap.add_argument("--realtime", action="store_true", help="real-time scheduling of the frame loop")
    args = ap.parse_args(argv)
    if args.processes < 1:
        ap.error("--processes must be at least 1")
    extra = (["--paced", "--time-scale", f"{args.time_scale:g}"] if args.time_scale else []) \
        + (["--kernel", args.kernel] if args.kernel else []) + (["--realtime"] if args.realtime else [])
    tapes = [Path(t) for t in args.tapes] or paced_tapes()
    missing = [str(t) for t in tapes if not t.is_file()]
    if missing:
        ap.error(f"run tape not found: {', '.join(missing)}")
    con = Console()
    rows = []
    with Progress(console=con, transient=True) as progress:
        for tape in tapes:
            task = progress.add_task(tape.name, total=args.processes)
            rows.append(measure(tape, args.processes, progress, task, extra))
    md = markdown(rows, reproduce_command("benchmarks/first_interrupt.py", argv))
    con.print(md, highlight=False, markup=False)
    publish_section(md, args.md, args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
