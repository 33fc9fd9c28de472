"""The hybrid optimiser between fast-time runs, as a study (``hybridsim optimize TAPE``).

Constant parameters: grid search over the whole box, then conjugate-gradient
search from the grid minimum; every candidate is scored by whole fast-time runs
under every adverse condition (minimax).  Gain schedules: the look-ahead
piecewise-linear optimisation of :mod:`hybridsim.optimize.schedule`.

Writes a JSON report, a contour plot of J over the grid (or J against the
parameter), the optimised run's strip chart, and an optimised run tape that
``hybridsim run`` takes as it is.  The study reports on the console it is given
(tables, progress bars; ``quiet``: the one-line result only).
"""
from __future__ import annotations

from rich.console import Console

import os
import time
from pathlib import Path

import numpy as np
import yaml
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from ..report.terminal import cell, description_column, styled


AFTER_SEARCH = "drawing the plots, rebuilding and checking the tape at the optimum"


def _after_search(con: Console, quiet: bool, doing: str = AFTER_SEARCH):
    """A status line while the plots are drawn and the optimum is rebuilt and checked (a few
    seconds with nothing else to show); nothing with ``quiet`` or off a terminal."""
    from contextlib import nullcontext
    if quiet or not con.is_terminal:
        return nullcontext()
    return con.status(doing, spinner="dots")


def _bar(con: Console, quiet: bool) -> Progress:
    return Progress(description_column(), BarColumn(),
                    TextColumn("{task.completed}/{task.total}"), TextColumn("{task.fields[info]}"),
                    TimeElapsedColumn(), console=con, transient=True, disable=quiet)


# ---------------------------------------------------------------------- constants
def optimise_constants(tape, spec, outdir: Path, con: Console, quiet: bool, pool=None) -> int:
    """Grid search, then gradient search (or the spec's sequential passes), minimax over
    the conditions; writes the report, plots and the optimised tape.  Returns 130 when
    Ctrl-C ended the search (the best candidate so far is written), else 0.

    ``pool``: a task pool (:class:`hybridsim.sweeps.cluster.TaskPool`) scoring each batch of
    candidates on its workers, bit-identical with the batch run here."""
    from ..report.files import write_json
    from ..report.plots import contour_plot, strip_chart, xy_plot
    from .evaluate import CandidateEvaluator
    from .search import grid_search, gradient_search, interruption
    from .spec import describe_search
    try:
        ev = CandidateEvaluator(tape, spec, pool=pool)      # compiles (or loads) the kernel
    except KeyboardInterrupt:
        from .interrupted import write_unstarted_report
        path = write_unstarted_report(tape, outdir)
        con.print(f"interrupted (Ctrl-C) before the search started: no candidate scored; report {path}",
                  highlight=False)
        return 130
    params = spec.parameters

    def announce() -> None:         # one line as the search begins (in the grid: Ctrl-C held)
        if not quiet:
            con.print(f"optimize {tape.name}: {describe_search(spec)}", highlight=False)
            con.file.flush()
    if spec.passes or not spec.grid:
        announce()
    t0 = time.perf_counter()
    grid = None
    pres = None
    with _bar(con, quiet) as bar:
        if spec.passes:
            from .passes import run_passes, start_point
            u0 = start_point(params, tape_values(tape, params))
            tasks = {ps.name: bar.add_task(f"pass {ps.name}", total=2, info="") for ps in spec.passes}
            pres = run_passes(ev, params, spec.passes, u0, grid=spec.grid, gradient=spec.gradient,
                              counter=lambda: ev.evaluations,
                              progress=lambda name, done, total, j: bar.update(
                                  tasks[name], completed=done, info=f"J = {j:.6g}"))
            u, J = pres.u, pres.J
            grid_u = u0
            gres = None
        elif spec.grid:
            n = int(np.prod([p.grid for p in params]))
            task = bar.add_task("grid search", total=n, info="")
            grid = grid_search(ev, [p.grid for p in params], begin=announce,
                               progress=lambda done, total, j: bar.update(task, completed=done,
                                                                          info=f"J = {j:.6g}"))
            u, J = grid.points[grid.best], float(grid.J[grid.best])
        else:
            u = np.full(len(params), 0.5)
            J = float(ev(u[None])[0])
        if pres is None:
            grid_u = u.copy()
            gres = None
        if pres is None and not interruption(grid) and spec.gradient is not None and spec.gradient.max_iter > 0:
            g = spec.gradient
            task = bar.add_task("gradient search", total=g.max_iter, info="")
            gres = gradient_search(ev, u, J, max_iter=g.max_iter, tol=g.tol, fd_step=g.step,
                                   resolution=np.array([p.dial_step for p in params]),
                                   progress=lambda it, j: bar.update(task, completed=it, info=f"J = {j:.6g}"))
            u, J = gres.u, gres.J
    wall = time.perf_counter() - t0
    values = ev.values(params, u[None])[0]
    final = ev.evaluate(u[None])
    names = [p.label for p in params]
    # the dialled optimum: what the tape sets (pots at their resolution, DACs at their LSB)
    dialled = np.array([p.dialled(v) for p, v in zip(params, values)])
    u_dialled = (dialled - np.array([p.low for p in params])) / np.array([p.high - p.low for p in params])
    final_dialled = ev.evaluate(u_dialled[None])
    bounds = {p.label: p.on_bound(v) for p, v in zip(params, values)}
    # ---- report
    t = Table(title=f"Optimum of {tape.name}", title_justify="left")
    for col in ("parameter", "low", "high", "start" if pres else "grid best", "optimum", "dialled",
                "dial step", "on a bound"):
        t.add_column(col, justify="left" if col in ("parameter", "on a bound") else "right",
                     no_wrap=col not in ("parameter", "on a bound"))
    gvals = ev.values(params, grid_u[None])[0]
    for p, gv, v, dv in zip(params, gvals, values, dialled):
        t.add_row(p.label, f"{p.low:g}", f"{p.high:g}", f"{gv:.5g}", f"{v:.8g}", f"{dv:.8g}",
                  f"{p.resolution:.3g}" if p.resolution else "–",
                  {"low": cell(f"low ({p.low:g})", "yellow"), "high": cell(f"high ({p.high:g})", "yellow")}.get(
                      bounds[p.label], ""))
    c = Table(title="Performance index J per condition (minimax: the worst counts)", title_justify="left")
    c.add_column("condition")
    c.add_column("J", justify="right")
    for cond, j in zip(spec.conditions, final.per_condition[0]):
        c.add_row(cond.name + (" (worst)" if j == final.J[0] and len(spec.conditions) > 1 else ""),
                  f"{j:.6g}")
    trace = ev.run_single(spec.conditions[0], values)
    terms = _terms(ev, trace)
    report = {
        "tape": tape.file, "mode": "constants", "parameters": names,
        "low": [p.low for p in params], "high": [p.high for p in params],
        "grid": None if grid is None else {
            "values": [ev.values(params, grid.points)[:, i].tolist() for i in range(len(params))],
            "J": grid.J.tolist(), "best": ev.values(params, grid.points[grid.best][None])[0].tolist(),
            "best_J": float(grid.J[grid.best]), "scored": grid.scored,
            "history": [{"J": h["J"], "values": ev.values(params, np.array(h["u"])[None])[0].tolist()}
                        for h in grid.history()]},
        "gradient": None if gres is None else {
            "iterations": gres.iterations, "evaluations": gres.evaluations, "stop": gres.stop,
            "history": [{"J": j, "values": ev.values(params, hu[None])[0].tolist()} for j, hu in gres.history]},
        "optimum": dict(zip(names, values.tolist())), "J": float(final.J[0]),
        "optimum_dialled": dict(zip(names, dialled.tolist())), "J_dialled": float(final_dialled.J[0]),
        "dial_step": {p.label: p.resolution for p in params},
        "on_bound": bounds,
        "line_search_bracket_dial_steps": None if gres is None else gres.bracket_dial_steps,
        "J_per_condition": dict(zip([cd.name for cd in spec.conditions], final.per_condition[0].tolist())),
        "runs": ev.evaluations, "wall_s": wall, "runs_per_s": ev.evaluations / wall if wall > 0 else None,
        "engine": "local" if pool is None else "dask", "where": "this process" if pool is None else pool.where,
        "J_terms": terms,
    }
    if pres is not None:
        start_values = ev.values(params, grid_u[None])[0]
        start_trace = ev.run_single(spec.conditions[0], start_values)
        report["start"] = {"values": dict(zip(names, start_values.tolist())),
                           "J": float(ev.evaluate(grid_u[None]).J[0]), "J_terms": _terms(ev, start_trace)}
        report["passes"] = [{"name": r.name, "parameters": [names[i] for i in r.members],
                             "J_before": r.J_before, "J_grid": r.J_grid, "J_after": r.J_after, "runs": r.runs,
                             "values_after": dict(zip(names, ev.values(params, r.u_after[None])[0].tolist()))}
                            for r in pres.passes]
    # after the search: plots, the optimised tape and its rebuild and checks (seconds) — said
    with _after_search(con, quiet):
        files = {}
        stem = Path(tape.file).stem
        where = interruption(grid, gres, pres)
        if grid is not None and not grid.interrupted and len(params) >= 2 and params[0].grid > 1 and params[1].grid > 1:
            vals = ev.values(params, grid.points)
            best = grid.points[grid.best]
            mask = np.all(np.isclose(grid.points[:, 2:], best[2:]), axis=1)
            xs = ev.values(params, np.array([[a, 0.5] + [0.5] * (len(params) - 2) for a in grid.axes[0]]))[:, 0]
            ys = ev.values(params, np.array([[0.5, b] + [0.5] * (len(params) - 2) for b in grid.axes[1]]))[:, 1]
            Z = grid.J[mask].reshape(len(xs), len(ys))
            path = None if gres is None else ev.values(params, np.array([h[1] for h in gres.history]))[:, :2]
            files["contour"] = contour_plot(outdir / f"{stem}_contour.png", xs, ys, Z,
                                            title=f"J over the grid — {tape.name}", xlabel=names[0],
                                            ylabel=names[1], path_xy=path,
                                            marks={"grid minimum": tuple(vals[grid.best, :2]),
                                                   "optimum": tuple(values[:2])})
        elif grid is not None and len(params) == 1:
            xs = ev.values(params, grid.points)[:, 0]
            side = bounds[params[0].label]
            files["index_plot"] = xy_plot(outdir / f"{stem}_index.png",
                                          {"J over the grid": (xs, grid.J),
                                           f"optimum {names[0]} = {values[0]:.6g}, J = {final.J[0]:.6g}"
                                           + (f" (on its {side} bound)" if side else ""):
                                           (np.array([values[0]]), np.array([final.J[0]]))},
                                          title=f"J against {names[0]} — {tape.name}", xlabel=names[0],
                                          ylabel="J", styles={"J over the grid": "o-"},
                                          marker_series=True)
        trace = ev.run_single(spec.conditions[0], values)
        if trace.t.shape[0] > 1:
            files["strip_chart"] = strip_chart(outdir / f"{stem}_optimum_strip.png", trace.t, trace.as_dict(),
                                               title=f"{tape.name} — optimum ({spec.conditions[0].name})")
        overrides: dict[str, dict[str, float]] = {}
        for p, v in zip(params, dialled):
            overrides.setdefault(p.id, {})[p.name] = float(v)
        interrupted = bool(where)
        if interrupted:   # Ctrl-C in the search: the best candidate so far, marked as such
            report["interrupted"] = True
            report["status"] = (f"interrupted by the operator (Ctrl-C) in {where}: the optimum "
                                "is the best candidate so far")
            files["tape"] = write_optimised_tape(tape, outdir, overrides, {}, interrupted=True)
        else:
            ver = _verify(tape, outdir, {p.id: float(v) for p, v in zip(params, dialled)},
                          [p.label for p in params if p.kind != "pot"])
            files["tape"] = ver.tape or write_optimised_tape(tape, outdir, overrides, {})
            report["verification"] = ver.as_dict()
    report["files"] = {k: str(v) for k, v in files.items()}
    files["report"] = write_json(outdir / f"{stem}_optimize.json", report)
    if not quiet:
        con.print(t)
        con.print(c)
        if pres is not None:
            pt = Table(title="Sequential passes (each group optimised with the others held)",
                       title_justify="left")
            for col in ("pass", "parameters", "J before", "J after", "runs"):
                pt.add_column(col, justify="left" if col in ("pass", "parameters") else "right")
            for r in report["passes"]:
                pt.add_row(r["name"], ", ".join(r["parameters"]), f"{r['J_before']:.6g}",
                           f"{r['J_after']:.6g}", str(r["runs"]))
            con.print(pt)
        tt = Table(title="Index terms" + (" (start → optimum)" if pres is not None else ""), title_justify="left")
        tt.add_column("term")
        if pres is not None:
            tt.add_column("start", justify="right")
        tt.add_column("optimum", justify="right")
        for k, v in terms.items():
            row = [k] + ([f"{report['start']['J_terms'][k]:.6g}"] if pres is not None else []) + [f"{v:.6g}"]
            tt.add_row(*row)
        con.print(tt)
        for p in params:
            if bounds[p.label]:
                side = bounds[p.label]
                con.print(styled(("note:", "yellow"), f" the optimum of {p.label} lies on its {side} bound "
                                 f"{p.low if side == 'low' else p.high:g}: the true optimum may lie outside "
                                 "the range searched"))
    if not quiet and not interrupted:
        con.print(_verification_line(ver), highlight=False)
    con.print(("interrupted (Ctrl-C): best candidate so far, " if interrupted else "") +
              f"optimum J = {final.J[0]:.6g} (continuous), {final_dialled.J[0]:.6g} as dialled, after "
              f"{ev.evaluations} fast-time runs in {wall:.2f} s" + ("" if pool is None else f" on {pool.where}") +
              f"; optimised tape {files['tape']}", highlight=False)
    return 130 if interrupted else 0


def _terms(ev, trace) -> dict[str, float]:
    """Each index term's weighted contribution for one run's trace (nominal condition)."""
    series = {k: np.asarray(v)[None] for k, v in trace.as_dict().items()}
    return dict(ev.index.breakdown(trace.t, series))


def tape_values(tape, params) -> list[float]:
    """The parameters' present values on the tape: pot settings, component parameters
    (the tape's, else the patch's), constant DAC values (0 without one)."""
    out = []
    for p in params:
        c = tape.patch[p.id]
        if p.kind == "pot":
            out.append(float(tape.pots.get(p.id, c.params.get("setting", 0.0))))
        elif p.kind == "param":
            out.append(float(tape.params.get(p.id, {}).get(p.name, c.params[p.name])))
        else:
            out.append(float(c.params.get("value", 0.0)))
    return out


# ---------------------------------------------------------------------- schedules
def optimise_schedules(tape, spec, outdir: Path, con: Console, quiet: bool) -> int:
    """Look-ahead optimisation of the spec's gain schedules; writes the report, plots,
    the schedule CSV and the optimised tape.  Returns 0, or 130 after a Ctrl-C (the
    schedule so far, marked interrupted)."""
    from ..report.files import write_csv, write_json
    from ..report.plots import strip_chart, xy_plot
    from .schedule import ScheduleOptimizer
    from ..report.files import deferred_interrupt
    opt = ScheduleOptimizer(tape, spec)
    t0 = time.perf_counter()
    # from the line below on, a Ctrl-C is held and ends the optimisation at the next update
    # (within an update's grid: after the batch running), keeping what is done
    with deferred_interrupt() as latch:
        if not quiet:
            con.print(f"optimize {tape.name}: look-ahead optimisation of {len(spec.schedules)} gain "
                      f"schedule(s), an update every {spec.update:g} s", highlight=False)
            con.file.flush()
        with _bar(con, quiet) as bar:
            task = bar.add_task("look-ahead optimisation", total=tape.run.n_intervals, info="")
            res = opt.run(progress=lambda done, total, j: bar.update(task, completed=done,
                                                                     info=f"J(T) = {j:.5g}"),
                          latch=latch)
    wall = time.perf_counter() - t0
    # the whole runs of the starting design, the plots and the verification take seconds
    with _after_search(con, quiet, "running the starting design; " + AFTER_SEARCH):
        stem = Path(tape.file).stem
        # the design the optimiser started from, run whole under every condition, for comparison
        base_J, base_traces = opt.whole_runs(opt.baseline())
        index = opt.ev.index
        units = np.array([s.table_scale if s.units == "coefficient" else 1.0 for s in spec.schedules])

        def terms(tr):
            series = {nm: tr.values[:, j][None, :] for j, nm in enumerate(tr.names)}
            return index.breakdown(tr.t, series)
        cmp_rows = []
        for ci, cond in enumerate(spec.conditions):
            tb, to = terms(base_traces[ci]), terms(res.traces[ci])
            cmp_rows.append({"condition": cond.name, "J_baseline": base_J[ci], "J_optimum": res.final_J[ci],
                             "terms": [{"term": a[0], "baseline": a[1], "optimum": b[1]} for a, b in zip(tb, to)]})
        t = Table(title=f"Gain schedule break points — {tape.name}", title_justify="left")
        t.add_column("t [s]", justify="right")
        for n in res.names:
            t.add_column(n, justify="right")
        t.add_column("slopes (MU/s)", justify="right")
        t.add_column("J over look-ahead", justify="right")
        for i, tb in enumerate(res.times):
            slopes = "" if i >= len(res.updates) else ", ".join(f"{s:+.4g}" for s in res.updates[i].slopes)
            jv = "" if i >= len(res.updates) else f"{res.updates[i].J:.5g}"
            t.add_row(f"{tb:g}", *[f"{v:.4f}" for v in res.values[i] / units], slopes, jv)
        interrupt = tape.run.interrupt or tape.run.length
        t_int = np.arange(tape.run.n_intervals + 1) * interrupt
        files = {}
        series = {}
        for j, n in enumerate(res.names):
            series[f"{n} polygon"] = (res.times, res.values[:, j])
            series[f"{n} DAC"] = (t_int, np.append(res.dac_values[:, j], res.dac_values[-1, j]))
        files["schedule_plot"] = xy_plot(outdir / f"{stem}_schedule.png", series,
                                         title=f"Optimised gain schedules — {tape.name}",
                                         xlabel="problem time [s]", ylabel="MU",
                                         styles={k: ("o-" if "polygon" in k else "-") for k in series},
                                         stairs=[k for k in series if k.endswith(" DAC")])
        csv_path = outdir / f"{stem}_schedule.csv"
        files["schedule_csv"] = write_csv(csv_path, ["t"] + res.names,
                                          [t_int[:-1]] + [res.dac_values[:, j] for j in range(len(res.names))])
        tr = res.traces[0]
        if tr.t.shape[0] > 1:
            files["strip_chart"] = strip_chart(outdir / f"{stem}_optimum_strip.png", tr.t, tr.as_dict(),
                                               title=f"{tape.name} — optimised schedule")
            for ci, cond in enumerate(spec.conditions):
                bt, ot = base_traces[ci], res.traces[ci]
                slug = "".join(ch if ch.isalnum() else "_" for ch in cond.name.lower())
                files[f"compare_{slug}"] = strip_chart(
                    outdir / f"{stem}_compare_{slug}.png", ot.t, ot.as_dict(),
                    overlay={n: (bt.t, bt.values[:, j]) for j, n in enumerate(bt.names)},
                    pens=("optimum", "baseline"), title=f"{tape.name} — {cond.name}: optimum vs baseline")
        dacs = {n: {"csv": csv_path.name, "column": n} for n in res.names}
        if res.interrupted:   # Ctrl-C: the schedule so far (gains held after it), not verified
            ver = None
            files["tape"] = write_optimised_tape(tape, outdir, {}, dacs, interrupted=True)
        else:
            ver = _verify(tape, outdir, {}, [], {n: (t_int[:-1], res.dac_values[:, j])
                                                 for j, n in enumerate(res.names)},
                          {sc.dac: sc.table_scale for sc in spec.schedules})
            files["tape"] = ver.tape or write_optimised_tape(tape, outdir, {}, dacs)
        report = {
            "tape": tape.file, "mode": "schedules", "gains": res.names,
            "update_s": spec.update, "lookahead_s": spec.lookahead,
            "break_points": {"t": res.times.tolist(),
                             **{n: res.values[:, j].tolist() for j, n in enumerate(res.names)}},
            "updates": [{"t": u.t, "slopes": u.slopes.tolist(), "J_lookahead": u.J, "J_grid": u.grid_J,
                         "runs": u.evaluations} for u in res.updates],
            "J_whole_run": dict(zip([c.name for c in spec.conditions], res.final_J)),
            "J_baseline": dict(zip([c.name for c in spec.conditions], base_J)),
            "comparison": cmp_rows,
            "units_per_mu": {n: 1.0 / u for n, u in zip(res.names, units)},
            "break_points_units": {n: (res.values[:, j] / units[j]).tolist() for j, n in enumerate(res.names)},
            "runs": opt.ev.evaluations, "wall_s": wall,
            "verification": None if ver is None else ver.as_dict(),
            "files": {k: str(v) for k, v in files.items()},
        }
        if res.interrupted:
            report["interrupted"] = True
            report["status"] = (f"interrupted by the operator (Ctrl-C) in {res.interrupted}: the updates "
                                "before it are optimised, that one is the best candidate scored, and the "
                                "gains are held from its end; not verified")
        files["report"] = write_json(outdir / f"{stem}_optimize.json", report)
    c = Table(title="Whole-run J: the starting design (baseline) and the optimum, per condition and term",
              title_justify="left")
    for col in ("condition", "term", "baseline", "optimum", "change"):
        c.add_column(col, justify="left" if col in ("condition", "term") else "right")
    for row in cmp_rows:
        for tm in row["terms"]:
            c.add_row(row["condition"], tm["term"], f"{tm['baseline']:.5g}",
                      f"{tm['optimum']:.5g}", f"{tm['optimum'] - tm['baseline']:+.4g}")
        c.add_row(row["condition"], cell("J", "bold"), f"{row['J_baseline']:.5g}", f"{row['J_optimum']:.5g}",
                  f"{row['J_optimum'] - row['J_baseline']:+.4g}")
    if not quiet:
        con.print(t)
        con.print(c)
        if ver is not None:
            con.print(_verification_line(ver), highlight=False)
    con.print(f"baseline J = {max(base_J):.6g} (worst condition); optimum J = {max(res.final_J):.6g} "
              f"(worst condition); reduction {max(base_J) - max(res.final_J):.6g}", highlight=False)
    con.print(("interrupted (Ctrl-C): schedule so far, " if res.interrupted else "") +
              f"whole-run J = {max(res.final_J):.6g} (worst condition) after {opt.ev.evaluations} fast-time "
              f"runs in {wall:.2f} s; optimised tape {files['tape']}", highlight=False)
    return 130 if res.interrupted else 0


# ---------------------------------------------------------------------- output tape
def _verify(tape, outdir: Path, pots: dict[str, float], others: list[str], schedules=None, table_scales=None):
    """The optimised tape rebuilt from the tape's problem at the optimum (checks valid there),
    or a :class:`~hybridsim.optimize.verify.Verification` saying why it cannot be."""
    from .verify import Verification, verified_tape
    if others:
        return Verification(why_not=f"{', '.join(others)} {'is' if len(others) == 1 else 'are'} not a pot: "
                                    f"only pot settings map back to the problem's constants")
    from ..errors import HybridsimError
    Path(outdir).mkdir(parents=True, exist_ok=True)
    try:
        return verified_tape(tape, Path(outdir) / f"{Path(tape.file).stem}_optimised.yaml", pots, schedules,
                             table_scales)
    except HybridsimError as exc:   # the optimum stands; only its checks could not be rebuilt
        return Verification(why_not=f"rebuilding from the problem failed: {exc}")


def _verification_line(ver):
    if ver.tape is not None:
        return (f"optimised tape rebuilt from the problem at the optimum (checks valid there): "
                f"hybridsim check {ver.tape}")
    return styled(("note:", "yellow"), f" the optimised tape carries no checks: {ver.why_not}")


def _plain(node):
    if isinstance(node, dict):
        return {k: _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


def write_optimised_tape(tape, outdir: Path, overrides: dict[str, dict[str, float]],
                         dacs: dict[str, dict], interrupted: bool = False) -> Path:
    """The tape with the optimum set: pots/ICs/parameters, constant or scheduled DACs.

    Paths are rewritten relative to ``outdir``; the ``optimize:`` section is dropped
    (the result is a tape to run and check, not to optimise again)."""
    from ..report.files import output_directory, write_text
    outdir = output_directory(outdir)
    data = _plain(tape.raw)
    data.pop("optimize", None)
    data.pop("output", None)
    if interrupted:
        data["description"] = ("INTERRUPTED optimisation (Ctrl-C): the settings are the best candidate "
                               "found so far, not an optimum. " + str(data.get("description", "")))
    # check values computed for the old settings would fail (or point at a reference that is not
    # here): a tape that could not be rebuilt at the optimum carries no checks (see _verify)
    for key in ("static_check", "dynamic_check", "pot_listing"):
        data.pop(key, None)
    rel = lambda p: os.path.relpath(Path(p).resolve(), outdir.resolve())  # noqa: E731
    data["patchboard"] = rel(tape.patch.file)
    if data.get("problem"):
        data["problem"] = rel(tape.directory / data["problem"])
    for did, spec in list((data.get("dacs") or {}).items()):
        if isinstance(spec, dict) and "csv" in spec:
            spec["csv"] = rel(tape.directory / spec["csv"])
    patch = tape.patch
    for cid, vals in overrides.items():
        kind = patch[cid].kind
        for name, v in vals.items():
            if kind == "pot" and name == "setting":
                data.setdefault("pots", {})[cid] = float(v)     # the dialled value
            elif kind == "integrator" and name == "ic":
                data.setdefault("ics", {})[cid] = float(v)
            elif kind == "dac" and name == "value":
                dacs[cid] = {"time": [0.0, float(tape.run.length)], "values": [float(v), float(v)]}
            else:
                data.setdefault("params", {}).setdefault(cid, {})[name] = float(v)
    if dacs:
        data.setdefault("dacs", {}).update(dacs)
    data["name"] = f"{tape.name} (optimised)"
    text = "# Written by hybridsim optimize from " + str(tape.file) + "\n" + yaml.safe_dump(
        data, sort_keys=False, allow_unicode=True)
    return write_text(outdir / f"{Path(tape.file).stem}_optimised.yaml", text)
