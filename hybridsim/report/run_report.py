"""What a run shows: pot listing, overload list, run summary (rich), and the files it
leaves: trace (.npz and .csv), JSON summary, strip-chart PNG — each written whole."""
from __future__ import annotations

from rich.console import Console

import math
from pathlib import Path
from typing import TYPE_CHECKING

from rich.table import Table

from .files import check_output_path, output_directory, write_csv, write_json, write_npz
from .plots import strip_chart
from .pot_listing import pot_table
from .terminal import console as make_console

if TYPE_CHECKING:
    from ..digital.console import RunResult
    from .chart_process import ChartProcess


def overload_table(result: "RunResult") -> Table:
    t = Table(title="Overloads", title_justify="left")
    t.add_column("amplifier")
    t.add_column("first at [s]", justify="right")
    t.add_column("peak [MU]", justify="right")
    for o in result.overloads:
        t.add_row(o.id, f"{o.first_time:.6g}", f"{o.peak:.4g}")
    if not result.overloads:
        t.add_row("none", "", "")
    return t


def summary(result: "RunResult") -> dict:
    """The JSON run summary (:attr:`RunResult.summary <hybridsim.digital.console.RunResult.summary>`)."""
    return result.summary


def summary_table(result: "RunResult") -> Table:
    t = Table(title="Run summary", title_justify="left", show_header=False)
    t.add_column("", style="bold")
    t.add_column("")
    ts = result.achieved_time_scale
    rows = [
        ("status", result.status + (" — " + result.reason if result.reason else "")),
        ("steps", f"{result.steps} × {result.tape.run.step:g} s ({result.tape.run.method})"),
        ("problem time", f"{result.problem_time:g} s"),
        ("wall time", f"{result.wall_seconds * 1e3:.3f} ms"),
        ("achieved time scale", "∞" if math.isinf(ts) else f"{ts:,.0f}× real time"),
        ("ns per step", f"{result.ns_per_step:.1f}"),
        ("kernel", f"{result.kernel_kind} (compile/load {sum(result.compile_seconds.values()):.2f} s)"),
    ]
    if result.relay_switches:
        rows.append(("relay switches", ", ".join(f"{k}: {v}" for k, v in result.relay_switches.items())))
    for k, v in rows:
        t.add_row(k, v)
    return t


def engineering_units(tape) -> dict[str, tuple[float, str]]:
    """Channel → (scale, label) for the strip chart's engineering axis, from the scaling a
    built tape records (``scaling.signals``: what each output represents, its full scale;
    ``scaling.maxima``: the states' units).  Hand-patched tapes have none: MU only."""
    sc = tape.sections.get("scaling")
    if not isinstance(sc, dict) or not isinstance(sc.get("signals"), dict):
        return {}
    maxima = sc.get("maxima") if isinstance(sc.get("maxima"), dict) else {}
    out = {}
    for sid, sig in sc["signals"].items():
        if not isinstance(sig, dict):
            continue
        scale, rep = sig.get("scale"), str(sig.get("represents", sid))
        if not isinstance(scale, (int, float)) or isinstance(scale, bool) or not math.isfinite(scale):
            continue
        bare = rep.strip().lstrip("-").strip().strip("()").strip()
        info = maxima.get(bare) if isinstance(maxima, dict) else None
        unit = info.get("unit", "") if isinstance(info, dict) else ""
        out[str(sid)] = (float(scale), f"{rep} [{unit}]" if unit else rep)
    return out


def write_run_outputs(result: "RunResult", outdir: str | Path, interrupted=None,
                      charts: "ChartProcess | None" = None) -> dict[str, Path]:
    """Trace (.npz, .csv), summary JSON and strip chart into ``outdir``; returns the paths.

    The old summary goes first and the new one last, so a trace is never left beside a
    summary of another run (a process killed in between leaves a trace and no summary).
    ``interrupted``: a latch of :func:`~hybridsim.report.files.deferred_interrupt`; a Ctrl-C
    that came after the run (while its files were written) is said in the summary.
    ``charts``: the helper process that draws the strip chart (:mod:`.chart_process`)."""
    outdir = output_directory(outdir)
    tr = result.trace
    stem = Path(result.tape.file).stem
    summary_path = outdir / f"{stem}_summary.json"
    check_output_path(summary_path)
    if summary_path.exists():
        summary_path.unlink()
    files = {
        "trace_npz": write_npz(outdir / f"{stem}_trace.npz",
                               {"t": tr.t, **{n: tr.values[:, j] for j, n in enumerate(tr.names)}}),
        "trace_csv": write_csv(outdir / f"{stem}_trace.csv", ["t"] + tr.names,
                               [tr.t] + [tr.values[:, j] for j in range(len(tr.names))]),
    }
    if tr.t.shape[0] > 1:
        draw = charts.strip_chart if charts is not None else strip_chart
        files["strip_chart"] = draw(
            outdir / f"{stem}_strip.png", tr.t, tr.as_dict(),
            title=f"{result.tape.name} — {result.status}",
            engineering=engineering_units(result.tape),
            events=[(o.first_time, o.id) for o in result.overloads]
            + list(getattr(result, "chart_events", [])))  # overruns, time-scale drops
    for _ in range(2):   # once more if Ctrl-C came while the summary itself was written
        seen = len(interrupted or ())
        if seen and result.status != "interrupted":
            result.reason = (f"{result.status}: {result.reason}; then interrupted by the operator "
                             "(Ctrl-C) after the run, while its files were written (they are whole)")
            result.status = "interrupted"
        data = summary(result)
        data["files"] = {k: str(v) for k, v in files.items()}
        files["summary"] = write_json(summary_path, data)
        if len(interrupted or ()) == seen:
            break
    return files


UNSTARTED = ("interrupted by the operator (Ctrl-C) before the run started (while the machine was "
             "set up: kernel compiled, setup checks): nothing ran, so there is no trace")


def write_unstarted_summary(tape, outdir: str | Path) -> Path:
    """The summary of a run interrupted before it started: status ``interrupted``, no trace.
    The files of an earlier run of the tape in ``outdir`` (trace, strip chart) are removed
    first, so that the summary never stands beside a trace that is not its run's."""
    outdir = output_directory(outdir)
    stem = Path(tape.file).stem
    for suffix in ("_summary.json", "_trace.npz", "_trace.csv", "_strip.png"):
        old = outdir / f"{stem}{suffix}"
        check_output_path(old)
        if old.exists():
            old.unlink()
    return write_json(outdir / f"{stem}_summary.json",
                      {"tape": str(tape.file), "name": tape.name, "status": "interrupted",
                       "reason": UNSTARTED, "started": False, "steps": 0, "problem_time": 0.0,
                       "files": {}})


def print_run(result: "RunResult", console: Console | None = None, pots: list[dict] | None = None) -> None:
    con = console or make_console()
    if pots:
        con.print(pot_table(pots, "Pot listing"))
    con.print(overload_table(result))
    con.print(summary_table(result))
