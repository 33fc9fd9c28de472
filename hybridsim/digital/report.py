"""The digital console's part of the run report: interrupts, cycle time against
budget, overruns and time-scale drops, time-scale history, DAC/ADC quantisation
and the digital tasks' results — on screen (rich), in the JSON summary (the
``pace``/``events``/``digital``/``quantisation`` blocks of
:func:`hybridsim.report.run_report.summary`), and as files: the per-interrupt
log (``_interrupts.csv``/``.npz``), the tasks' logs (``_digital.npz``) and a
plot of cycle time against budget over the run (``_cycle.png``)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from rich.table import Table

from ..report.files import write_csv, write_npz
from ..report.plots import pyplot, save_figure
from ..report.terminal import styled, cell

if TYPE_CHECKING:
    from .console import RunResult


def _us(x: float) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:,.1f} µs" if x < 10_000 else f"{x / 1e3:,.3f} ms"


def pace_table(result: "RunResult") -> Table:
    p = result.extra.get("pace", {})
    t = Table(title="Interrupts and pacing", title_justify="left", show_header=False)
    t.add_column("", style="bold")
    t.add_column("")
    mode = p.get("mode", "unpaced")
    t.add_row("mode", f"{mode} — {p.get('design', '')}")
    t.add_row("interrupts", f"{p.get('interrupts', 0)} × {result.tape.run.interrupt:g} s")
    if p.get("time_scale_requested"):
        t.add_row("time scale", f"{p['time_scale_requested']:,.6g}× requested, "
                                f"{p.get('time_scale_final', p['time_scale_requested']):,.6g}× at the end")
    ach = result.achieved_time_scale
    t.add_row("achieved time scale", "∞" if math.isinf(ach) else f"{ach:,.0f}× real time "
              f"({result.problem_time:g} s in {result.wall_seconds:.4f} s wall)")
    if "budget_us" in p:
        b = p["budget_us"]
        t.add_row("wall budget", f"{_us(b['first'])} per interrupt"
                  + (f" (down to … {_us(b['last'])} after drops)" if b["last"] != b["first"] else ""))
    if "cycle_us" in p:
        c = p["cycle_us"]
        bud = p.get("budget_us", {}).get("min", float("nan"))
        fits = "" if mode != "paced" else (
            ("within budget", "green") if c["max"] <= bud else ("over budget", "red"))
        t.add_row("cycle time", styled(f"min {_us(c['min'])}  median {_us(c['median'])}  p99 {_us(c['p99'])}  "
                                       f"max {_us(c['max'])}", *((" ", fits) if fits else ())))
        if "digital_us" in p and "analog_us" in p:
            t.add_row("  digital / analog", f"median {_us(p['digital_us']['median'])} / "
                                            f"{_us(p['analog_us']['median'])}")
    if mode == "paced":
        n = p.get("overruns", 0)
        t.add_row("overruns", cell("none", "green") if n == 0 else
                  styled((str(n), "red"), f" (analog in HOLD {p.get('hold_s', 0) * 1e3:.3f} ms in all)"))
        t.add_row("time-scale drops", str(p.get("time_scale_drops", 0)))
        if "lateness_us" in p:
            t.add_row("wake-up lateness", f"median {_us(p['lateness_us']['median'])}, "
                                          f"max {_us(p['lateness_us']['max'])}")
    return t


def events_table(result: "RunResult") -> Table | None:
    if not result.events:
        return None
    t = Table(title="Event log", title_justify="left")
    for col in ("t [s]", "interrupt", "event", "cycle", "budget", "time scale"):
        t.add_column(col, justify="right" if col != "event" else "left")
    for e in result.events:
        ts = (f"{e.time_scale_from:,.6g}× → {e.time_scale_to:,.6g}×" if e.kind == "time_scale_drop"
              else "")
        t.add_row(f"{e.t:g}", str(e.interrupt), e.kind if e.kind != "interrupted" else e.text,
                  _us(e.cycle * 1e6), _us(e.budget * 1e6), ts)
    return t


def history_table(result: "RunResult") -> Table | None:
    hist = result.extra.get("pace", {}).get("time_scale_history")
    if not hist or len(hist) < 2:
        return None
    t = Table(title="Time-scale history", title_justify="left")
    t.add_column("from t [s]", justify="right")
    t.add_column("interrupt", justify="right")
    t.add_column("time scale", justify="right")
    for h in hist:
        t.add_row(f"{h['t']:g}", str(h["interrupt"]), f"{h['time_scale']:,.6g}×")
    return t


def quantisation_table(result: "RunResult") -> Table | None:
    qd = result.extra.get("quantisation")
    if not qd or not (qd["dacs"] or qd["adcs"]):
        return None
    t = Table(title="DAC/ADC quantisation in force", title_justify="left")
    for col in ("converter", "id", "bits", "LSB [MU]", "driven by"):
        t.add_column(col, justify="right" if col in ("bits", "LSB [MU]") else "left")
    for d in qd["dacs"]:
        t.add_row("DAC", d["id"], str(d["bits"]), f"{d['lsb_mu']:.3g}", d["driven_by"])
    for d in qd["adcs"]:
        t.add_row("ADC", d["id"], str(d["bits"]), f"{d['lsb_mu']:.3g}", "sampled at interrupts")
    return t


def tasks_table(result: "RunResult") -> Table | None:
    dg = result.extra.get("digital")
    if not dg:
        return None
    t = Table(title="Digital tasks", title_justify="left")
    t.add_column("task")
    t.add_column("program")
    t.add_column("result")
    for label, info in dg.items():
        rest = ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                         for k, v in info.items() if k != "program")
        t.add_row(label, info["program"], rest)
    return t


def print_pace(result: "RunResult", con) -> None:
    for table in (pace_table(result), events_table(result), history_table(result),
                  tasks_table(result), quantisation_table(result)):
        if table is not None:
            con.print(table)


def cycle_plot(path: str | Path, result: "RunResult") -> Path | None:
    """Cycle time (and its digital part) against the wall budget over the run, log scale."""
    log = result.interrupts
    if log is None or log.count == 0:
        return None
    a = log.arrays()
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    t = a["t"]
    ax.plot(t, a["cycle_s"] * 1e6, ".", ms=2.5, color="tab:blue", label="cycle time")
    ax.plot(t, a["digital_s"] * 1e6, ".", ms=1.5, color="tab:green", alpha=0.6, label="digital part")
    ax.step(t, a["budget_s"] * 1e6, where="post", color="tab:red", lw=1.2,
            label="wall budget (interrupt / β)")
    ov = a["overrun"].astype(bool)
    if ov.any():
        ax.plot(t[ov], a["cycle_s"][ov] * 1e6, "x", color="tab:red", ms=7, label="overrun")
    ax.set_yscale("log")
    ax.set_xlabel("problem time [s]")
    ax.set_ylabel("wall time per interrupt [µs]")
    p = result.extra.get("pace", {})
    ax.set_title(f"{result.tape.name} — {p.get('mode', '')}, {p.get('overruns', 0)} overrun(s)", fontsize=10)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return save_figure(fig, path)


def write_pace_outputs(result: "RunResult", outdir: str | Path) -> dict[str, Path]:
    """Per-interrupt log (CSV, NPZ), task logs (NPZ) and the cycle-time plot."""
    outdir = Path(outdir)
    stem = Path(result.tape.file).stem
    files: dict[str, Path] = {}
    log = result.interrupts
    if log is not None and log.count:
        a = log.arrays()
        files["interrupts_npz"] = write_npz(outdir / f"{stem}_interrupts.npz", a)
        files["interrupts_csv"] = write_csv(outdir / f"{stem}_interrupts.csv", list(a),
                                            [np.asarray(v, dtype=float) for v in a.values()])
        files["cycle_plot"] = cycle_plot(outdir / f"{stem}_cycle.png", result)
    if result.task_arrays:
        files["digital_npz"] = write_npz(outdir / f"{stem}_digital.npz", result.task_arrays)
    return {k: v for k, v in files.items() if v is not None}
