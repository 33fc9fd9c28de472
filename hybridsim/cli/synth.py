"""``hybridsim synth gains | outfb | outfb-grid | phaseplane``: the design tools on the command line.

Each sub-command reads one YAML input file, runs the tool through the package
API, prints a rich report and writes its files whole (``--out DIR``, else the
file's ``output:`` section, else ``./out/<input name>/``).
"""
from __future__ import annotations


import argparse
from pathlib import Path

import numpy as np
from rich.table import Table

from ..errors import SynthesisError, numerical_failures_as
from ..report.files import write_json
from ..synth.flight_test import flights_document, hold_document
from ..synth.gain_schedule import schedule_document, synthesize_schedule, write_schedule
from ..synth.inputs import (as_plain, load_gain_problem, load_output_feedback_problem,
                     load_phase_plane_problem)
from ..synth.output_feedback import optimise_output_feedback, result_document
from ..synth.phase_plane import delay_cases, minimum_time, patch_settings, run_document, simulate
from ..synth.weight_grid import absolute_error_criterion, grid_document, weight_grid
from ..progress import stage
from ..report.terminal import cell, console, live_status, styled
from .design_args import design_console, file_arguments, g, output_file


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Add ``synth`` and its sub-commands to the ``hybridsim`` parser."""
    p = sub.add_parser("synth", help="design tools: gain schedules, LQ output feedback, phase plane",
                       description="Controller design tools of the seeds: gain-schedule synthesis "
                                   "(Lockheed §4.3), LQ optimal output feedback (DLR), phase-plane "
                                   "switching design (Lockheed §4.2).")
    tools = p.add_subparsers(dest="synth_command", metavar="TOOL")
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])

    g = tools.add_parser("gains", help="gain schedules for requested closed-loop roots",
                         description="At every coefficient-table point compute the gains that give "
                                     "the requested short-period / Dutch-roll, spiral and roll roots, "
                                     "verify them by the closed-loop eigenvalues and write the "
                                     "schedule as DAC coefficient tables (YAML + CSV).")
    file_arguments(g, "gain-synthesis file (kind: gain_synthesis)")
    g.set_defaults(func=cmd_gains)

    o = tools.add_parser("outfb", help="LQ optimal output feedback (steepest descent, Armijo)",
                         description="Minimise trace(P)/n over K_y for x' = (A - B K_y C) x from a "
                                     "stabilising start gain (DLR Eqs. 29-46).")
    file_arguments(o, "output-feedback file (kind: output_feedback)")
    o.set_defaults(func=cmd_outfb)

    og = tools.add_parser("outfb-grid", help="grid over weights, each controller scored by Eq. 56",
                          description="For every combination of the grid's weights optimise K_y and "
                                      "score the closed loop by the integrated absolute errors of a "
                                      "positioning run (DLR Section 5, Eq. 56).")
    file_arguments(og, "output-feedback file with a 'grid' section")
    og.add_argument("--without", metavar="OUT1,OUT2",
                    help="with a flight test: fly the best controller also with the gains of these "
                         "outputs zeroed (e.g. the pendulum angles: damping off) and compare")
    og.add_argument("--turbulence", action="store_true",
                    help="with a flight test that has a turbulence section: the best controller's "
                         "position hold in each turbulence level (RMS, peak)")
    og.set_defaults(func=cmd_outfb_grid)

    pp = tools.add_parser("phaseplane", help="reaction-jet switching curves, delay compensation",
                          description="Minimum-time switching curves with dead band and hysteresis "
                                      "for a single-axis rigid body with jets; runs with and without "
                                      "delay compensation; relay/DFG settings and a phase-plane plot.")
    file_arguments(pp, "phase-plane file (kind: phase_plane)")
    pp.set_defaults(func=cmd_phaseplane)

    tr = tools.add_parser("trim-history", help="trim unknowns along a trajectory from the trim equations",
                          description="Solve the trim equations simultaneously at every point of a "
                                      "trajectory table (seed 000 Fig. 3.3-3: trim gimbal angle and "
                                      "angle of attack) and write the trim histories as a CSV.")
    file_arguments(tr, "trim file (kind: trim)")
    tr.set_defaults(func=cmd_trim_history)


def _grid_target(args: argparse.Namespace, files: dict[str, Path], stem: str) -> Path:
    """Where ``outfb-grid`` writes: ``files.grid_result``, else beside ``files.result`` with
    ``_grid`` added to its name — never over the file ``synth outfb`` writes."""
    if not args.out and "grid_result" not in files and "result" in files:
        res = Path(files["result"])
        return res.with_name(f"{res.stem}_grid{res.suffix}")
    return output_file(args, files, "grid_result", f"{stem}_grid.json")


# ------------------------------------------------------------------ gains

@numerical_failures_as(SynthesisError, "the gain schedule", "file")
def cmd_gains(args: argparse.Namespace) -> int:
    from ..synth.plots import schedule_plot
    con = design_console(args)
    problem = load_gain_problem(args.file)
    schedule = synthesize_schedule(problem.time, problem.longitudinal, problem.lateral)
    stem = Path(args.file).stem
    tape = output_file(args, problem.outputs, "tape", f"{stem}_gains.yaml")
    csv = output_file(args, problem.outputs, "csv", f"{stem}_gains.csv")
    plot = output_file(args, problem.outputs, "plot", f"{stem}_gains.png")
    write_schedule(schedule, tape, csv)
    schedule_plot(plot, schedule, title=f"gain schedule: {stem}")

    time = schedule.time
    mid = time.size // 2
    table = Table(title=f"gain schedule ({time.size} table points, {g(time[0])} to "
                        f"{g(time[-1])} s; every point in the CSV)")
    for col in ("gain", f"t = {g(time[0])}", f"t = {g(time[mid])}", f"t = {g(time[-1])}",
                "min", "max"):
        table.add_column(str(col), justify="left" if col == "gain" else "right")
    for name, col in schedule.columns.items():
        if np.all(col == col[0]) and col[0] == 0.0:
            continue                                   # a side condition's fixed zero gain
        table.add_row(name, g(col[0]), g(col[mid]), g(col[-1]), g(col.min()), g(col.max()))
    con.print(table)
    check = Table(title="closed-loop eigenvalue check (requested vs achieved)")
    for col in ("axis / effectors", "points", "max |λ - λ_req|", "real roots (min-max)"):
        check.add_column(str(col), justify="right" if col != "axis / effectors" else "left")
    for key, err in schedule.eigen_error.items():
        nc = schedule.candidates[key]
        check.add_row(key, str(err.size), f"{np.max(err):.2e}", f"{nc.min()}-{nc.max()}")
    con.print(check)
    con.print(str(f"requested: {schedule_document(schedule)['requested']}"))
    con.print(str(f"wrote {tape}, {csv}, {plot}"))
    if args.quiet:
        print(f"synth gains: {len(schedule.columns)} gain columns at {len(schedule.time)} points, "
              f"max eigenvalue error {schedule.max_eigen_error:.2e}")
    return 0


# ------------------------------------------------------------------ output feedback

def _gain_table(title: str, K: np.ndarray, inputs: list[str], outputs: list[str]) -> Table:
    t = Table(title=title)
    t.add_column("input \\ output")
    for o in outputs:
        t.add_column(o, justify="right")
    for i, name in enumerate(inputs):
        t.add_row(name, *(g(v) for v in K[i]))
    return t


@numerical_failures_as(SynthesisError, "the output feedback", "file")
def cmd_outfb(args: argparse.Namespace) -> int:
    from ..report.plots import xy_plot
    con = design_console(args)
    problem = load_output_feedback_problem(args.file)
    result = optimise_output_feedback(problem.plant, problem.K_y0, problem.settings)
    stem = Path(args.file).stem
    out_json = output_file(args, problem.files, "result", f"{stem}_outfb.json")
    out_png = output_file(args, problem.files, "plot", f"{stem}_outfb_J.png")
    write_json(out_json, as_plain(result_document(result, problem.plant, problem.inputs, problem.outputs,
                                                  problem.weights_note)))
    J = result.J_history()
    xy_plot(out_png, {"J = trace(P)/n": (np.arange(J.size), J)}, title=f"{stem}: J per accepted step",
            xlabel="accepted step", ylabel="J")
    con.print(_gain_table("start gain K_y0", problem.K_y0, problem.inputs, problem.outputs))
    con.print(_gain_table("optimal output feedback K_y", result.K_y, problem.inputs, problem.outputs))
    summary = Table(title="steepest descent with Armijo steps, then a Newton polish on dJ/dK_y = 0")
    summary.add_column("quantity")
    summary.add_column("value", justify="right")
    eig = np.linalg.eigvals(problem.plant.closed_loop(result.K_y))
    for name, value in (("J(K_y0)", g(J[0])), ("J(K_y)", g(result.J)),
                        ("|dJ/dK_y|", f"{result.gradient_norm:.3e}"),
                        ("eps", f"{problem.settings.eps:.3e}"),
                        ("iterations (accepted)", f"{result.iterations} ({J.size - 1})"),
                        ("Newton polish steps", str(len(result.newton_steps))),
                        ("stopped because", result.reason),
                        ("slowest closed-loop root", g(float(np.max(eig.real)))),
                        ("weights", problem.weights_note)):
        summary.add_row(name, value)
    con.print(summary)
    con.print(str(f"wrote {out_json}, {out_png}"))
    if args.quiet:
        print(f"synth outfb: J {J[0]:.6g} -> {result.J:.6g}, |grad| {result.gradient_norm:.2e}, "
              f"{result.reason}")
    return 0 if result.converged else 1


@numerical_failures_as(SynthesisError, "the weight grid", "file")
def cmd_outfb_grid(args: argparse.Namespace) -> int:
    from rich.progress import Progress

    from ..errors import InputError
    con = design_console(args)
    problem = load_output_feedback_problem(args.file)
    if problem.grid_run is None and problem.flight_test is None:
        raise InputError("no 'grid' section", file=args.file,
                         expected="grid: {axes: [...], run: {x0, score, t_end, dt}} or "
                                  "grid: {axes: [...], flight_test: {...}}")
    ft = problem.flight_test
    total = int(np.prod([len(a.values) for a in problem.grid_axes]))
    with Progress(transient=True, disable=bool(args.quiet)) as bar:
        task = bar.add_task("weight grid" + (" (nonlinear flight tests)" if ft else ""), total=total)
        grid = weight_grid(problem.plant, problem.K_y0, problem.grid_axes, problem.grid_run,
                           problem.settings, flight_test=ft, progress=lambda: bar.advance(task))
    stem = Path(args.file).stem
    out_json = _grid_target(args, problem.files, stem)
    with live_status(f"synth outfb-grid {stem}", quiet=bool(args.quiet)):
        stage("scoring the start gain" + (" (a nonlinear flight test)" if ft is not None else ""))
        if ft is not None:
            start = ft.fly(problem.K_y0)
            start_score = start.raw_score
        else:
            start_score = absolute_error_criterion(problem.plant.closed_loop(problem.K_y0), problem.grid_run)
    best = grid.best_feasible
    doc = grid_document(grid, problem.grid_axes, problem.inputs, start_score, ft)
    crit = doc["criterion"]
    peak_name = (lambda k: k if isinstance(k, str) else problem.inputs[k])
    table = Table(title=f"weight grid: each controller scored by {crit}" +
                  (", flown in the nonlinear problem" if ft else ""))
    for name in grid.names:
        table.add_column(str(name), justify="right")
    for col in ("J = tr(P)/n", "J* (Eq. 56)", "peak asked", "authority"):
        table.add_column(col, justify="right")
    for i, p in enumerate(grid.points):
        style = "bold green" if best is not None and p is best else None
        raw = p.flight.raw_score if p.flight is not None else p.score
        table.add_row(*(g(p.weights[n]) for n in grid.names), g(p.result.J),
                      g(raw) if p.feasible else f"({g(raw)})" if np.isfinite(raw) else "-",
                      ", ".join(f"{peak_name(k)} {v:.3g}" for k, v in p.peaks.items()),
                      "ok" if p.feasible else cell("rejected", "red"), style=style)
    con.print(table)
    rejected = [p for p in grid.points if not p.feasible]
    con.print(f"{len(rejected)} of {len(grid.points)} controllers rejected: they reach an "
              "actuator's authority or rate limit (score in parentheses, not used)")
    if best is None:
        write_json(out_json, as_plain(doc))
        con.print(styled(("no controller of the grid stays within the actuator limits", "red")))
        if args.quiet:
            print(f"synth outfb-grid: {len(grid.points)} points, none within the actuator limits")
        return 1
    con.print(_gain_table(f"best controller (J* = {best.score:.6g}; start gain J* = "
                          f"{start_score:.6g})", best.result.K_y, problem.inputs, problem.outputs))
    con.print(str(f"best at {best.weights}: " +
                     ("interior to the grid" if doc["best"]["interior"] else "ON THE GRID'S EDGE")))
    if len(problem.grid_axes) == 2 and min(len(a.values) for a in problem.grid_axes) >= 2:
        from ..report.plots import contour_plot
        a0, a1 = problem.grid_axes
        Z = np.array([p.score for p in grid.points], float).reshape(len(a0.values), len(a1.values))
        png = out_json.with_name(f"{stem}_grid_J.png")
        with live_status(f"synth outfb-grid {stem}", quiet=bool(args.quiet)):
            stage("drawing the contour plot of J* over the weights")
            contour_plot(png, np.array(a0.values), np.array(a1.values), Z,
                         title=f"{stem}: J* (Eq. 56) over the weights; rejected points blank",
                         xlabel=a0.name, ylabel=a1.name,
                         marks={"grid minimum": (best.weights[a0.name], best.weights[a1.name])})
        con.print(str(f"wrote {png}"))
        doc["plot"] = str(png)
    if ft is not None and ft.turbulence is not None and args.turbulence:
        doc["turbulence"] = _turbulence_hold(con, ft, best.result.K_y,
                                             out_json.with_name(f"{stem}_turbulence.png"))
    if ft is not None and args.without:
        doc["comparison"] = _fly_comparison(con, ft, best.result.K_y, problem, args.without,
                                            out_json.with_name(f"{stem}_best_flight.png"))
    write_json(out_json, as_plain(doc))
    con.print(str(f"wrote {out_json}"))
    if args.quiet:
        print(f"synth outfb-grid: {len(grid.points)} points, {len(rejected)} rejected, best "
              f"{best.weights} J* {best.score:.6g}")
    return 0


def _fly_comparison(con, ft, K_y: np.ndarray, problem, without: str, png: Path) -> dict:
    """Fly the best controller as it is and with the gains of the outputs ``without`` set to
    zero (seed Fig. 12: integrated pendulum damping on and off); plot both."""
    from ..errors import InputError
    from ..synth.plots import overlay_chart
    names = [n.strip() for n in without.split(",") if n.strip()]
    bad = [n for n in names if n not in problem.outputs]
    if bad:
        raise InputError(f"--without names '{bad[0]}'", place="--without",
                         expected="outputs of the file: " + ", ".join(problem.outputs))
    runs = ft.fly_without(K_y, problem.outputs, names)
    overlay_chart(png, next(iter(runs.values())).t, ft.compared_channels(runs))
    table = Table(title="best controller flown nonlinearly (seed Fig. 12)")
    table.add_column("score expression")
    for label in runs:
        table.add_column(str(f"∫|·|dt {label}"), justify="right")
    for name in next(iter(runs.values())).scores:
        table.add_row(str(name), *(g(r.scores[name]) for r in runs.values()))
    for lim in ft.limits:
        table.add_row(str(f"max |{lim.state}| (authority {lim.authority:g})"),
                      *(g(r.peaks[lim.state]) for r in runs.values()))
    con.print(table)
    con.print(str(f"wrote {png}"))
    return flights_document(runs)


def _turbulence_hold(con, ft, K_y: np.ndarray, png: Path) -> dict:
    """Seed Fig. 13: position hold of the best controller in each turbulence level."""
    from ..synth.plots import position_hold_plot
    res = ft.hold(K_y)
    (nx, _), (ny, _) = ft.turbulence.position
    table = Table(title="position hold in turbulence (seed Fig. 13): load position error")
    for c in ("level", "σ gust [m/s]", "RMS north", "peak north", "RMS east", "peak east", "max |actuators|"):
        table.add_column(str(c), justify="left" if c == "level" else "right")
    for level, r in res.items():
        table.add_row(level, g(r["sigma"]), f"{r[nx]['rms']:.3g}", f"{r[nx]['peak']:.3g}",
                      f"{r[ny]['rms']:.3g}", f"{r[ny]['peak']:.3g}",
                      ", ".join(f"{k} {v:.3g}" for k, v in r["peaks"].items()))
    con.print(table)
    position_hold_plot(png, res, (nx, ny))
    con.print(str(f"wrote {png}"))
    return hold_document(res, (nx, ny))


# ------------------------------------------------------------------ phase plane

@numerical_failures_as(SynthesisError, "the phase-plane design", "file")
@numerical_failures_as(SynthesisError, "the phase-plane design", "file")
def cmd_phaseplane(args: argparse.Namespace) -> int:
    from ..synth.plots import phase_plane_plot
    if _file_kind(args.file) == "phase_plane_axes":
        return _phaseplane_axes(args)
    con = design_console(args)
    problem = load_phase_plane_problem(args.file)
    design = problem.design
    runs = {name: ds[""] for name, ds in delay_cases({"": design}).items()}
    results = {name: simulate(d, problem.e1_0, problem.e2_0, problem.t_end, problem.dt)
               for name, d in runs.items()}
    settings = patch_settings(design, problem.error_max, problem.rate_max, problem.dfg_segments)
    t_min = minimum_time(problem.e1_0, problem.e2_0, design.levels[-1])
    stem = Path(args.file).stem
    out_json = output_file(args, problem.files, "settings", f"{stem}_phaseplane.json")
    out_png = output_file(args, problem.files, "plot", f"{stem}_phaseplane.png")
    doc = {"title": problem.title, "patch_settings": settings,
           "minimum_time_s": t_min,
           "runs": {name: run_document(r, problem.inertia) for name, r in results.items()}}
    write_json(out_json, as_plain(doc))
    phase_plane_plot(out_png, design, results, problem.rate_max, title=problem.title)

    table = Table(title=f"{problem.title}: runs from e1 = {problem.e1_0:g} rad, e2 = "
                        f"{problem.e2_0:g} rad/s ({problem.t_end:g} s)")
    for col in ("run", "∫|u| dt [rad/s]", "pulses", f"pulses in last {results[next(iter(results))].settle_window:g} s",
                "limit cycle", "final e1 [rad]"):
        table.add_column(str(col), justify="right" if col != "run" else "left")
    for name, r in results.items():
        table.add_row(name, g(r.impulse), str(r.pulses), str(r.late_pulses),
                      cell("yes", "red") if r.limit_cycle else "no", f"{r.final_error[0]:.3e}")
    con.print(table)
    relay = settings["relay"]
    st = Table(title="relay / DFG settings (machine units)")
    st.add_column("setting")
    st.add_column("value", justify="right")
    st.add_row("analytic minimum time (largest level)", f"{t_min:.4g} s")
    st.add_row("dead band E_d", g(relay["dead_band_MU"]))
    st.add_row("hysteresis E_h", g(relay["hysteresis_MU"]))
    st.add_row("levels", ", ".join(g(v) for v in relay["levels_MU"]))
    if "dfg" in settings:
        st.add_row("DFG breakpoints", str(len(settings["dfg"]["x_MU"])))
        st.add_row("DFG max error", f"{settings['dfg']['max_error_MU']:.2e} MU")
    if "switching_line" in settings:
        st.add_row("switching line slope pot", g(settings["switching_line"]["pot"]))
    if "delay_compensation" in settings:
        st.add_row("delay compensated", str(settings["delay_compensation"]["enabled"]))
        st.add_row("lead pot on e2", g(settings["delay_compensation"]["lead_pot_e2"]))
    con.print(st)
    con.print(str(f"wrote {out_json}, {out_png}"))
    if args.quiet:
        print("synth phaseplane: " + "; ".join(
            f"{n}: impulse {r.impulse:.4g}, limit cycle {'yes' if r.limit_cycle else 'no'}"
            for n, r in results.items()))
    return 0


def _file_kind(path: str) -> str | None:
    from ..yamlio import Node, load_yaml
    doc = load_yaml(path, "phase-plane file")
    return doc.get("kind") if isinstance(doc, Node) else None


def _phaseplane_axes(args: argparse.Namespace) -> int:
    """Three coupled axes (``kind: phase_plane_axes``): no delay, the delay uncompensated
    and compensated; pulses, impulse and propellant per axis."""
    from ..synth.inputs import load_phase_plane_axes_problem
    from ..synth.plots import phase_plane_axes_plot
    from ..synth.phase_plane_axes import AXES, AXIS_NAMES, axes_run_document, simulate_axes
    con = design_console(args)
    pr = load_phase_plane_axes_problem(args.file)
    cases = delay_cases(pr.designs)
    runs = {name: simulate_axes(ds, pr.inertia, pr.e1_0, arms=pr.arms, isp=pr.isp, t_end=pr.t_end, dt=pr.dt)
            for name, ds in cases.items()}
    names = AXIS_NAMES
    doc = {"title": pr.title, "inertia": pr.inertia, "isp_s": pr.isp,
           "initial_error_rad": pr.e1_0, "levels_rad_s2": {a: pr.designs[a].levels[0] for a in AXES},
           "runs": {name: axes_run_document(r) for name, r in runs.items()}}
    stem = Path(args.file).stem
    out_json = output_file(args, pr.files, "settings", f"{stem}_phaseplane.json")
    out_png = output_file(args, pr.files, "plot", f"{stem}_phaseplane.png")
    write_json(out_json, as_plain(doc))
    phase_plane_axes_plot(out_png, {a: pr.designs[a] for a in AXES}, runs, names=names,
                          title=f"{pr.title}: three coupled axes (I_xz)")
    table = Table(title=f"{pr.title}: three coupled axes, {pr.t_end:g} s")
    for col in ("run", "axis", "pulses", f"pulses in last {next(iter(runs.values())).settle_window:g} s",
                "limit cycle", "impulse [torque·s]", "propellant", "in dead band at [s]"):
        table.add_column(col, justify="left" if col in ("run", "axis") else "right")
    for name, r in runs.items():
        for a in AXES:
            ax = r.axes[a]
            table.add_row(name if a == "x" else "", names[a], str(ax.pulses), str(ax.late_pulses),
                          cell("yes", "red") if ax.limit_cycle else "no", g(ax.impulse), g(ax.propellant),
                          "–" if ax.arrival_time is None else f"{ax.arrival_time:.2f}")
        table.add_row("", "total", "", "", "", "", g(r.propellant), "")
    con.print(table)
    con.print(f"wrote {out_json}, {out_png}")
    if args.quiet:
        print("synth phaseplane: " + "; ".join(
            f"{n}: propellant {r.propellant:.4g}, limit cycle "
            f"{'yes' if any(ax.limit_cycle for ax in r.axes.values()) else 'no'}" for n, r in runs.items()))
    return 0


# ------------------------------------------------------------------ trim

def cmd_trim_history(args: argparse.Namespace) -> int:
    from ..synth.trim_history import load_trim_problem, solve_trim, write_trim
    con = design_console(args)
    problem = load_trim_problem(args.file)
    result = solve_trim(problem)
    stem = Path(args.file).stem
    path = output_file(args, {} if problem.output is None else {"csv": problem.output}, "csv", f"{stem}.csv")
    write_trim(result, problem, path)
    time = result.time
    table = Table(title=f"trim: {str(problem.name)} ({time.size} points, {g(time[0])} to "
                        f"{g(time[-1])} s)")
    for col in ("unknown", "min", "max", f"t = {g(time[0])}", f"t = {g(time[time.size // 2])}",
                f"t = {g(time[-1])}"):
        table.add_column(str(col), justify="left" if col == "unknown" else "right")
    for name in result.names:
        v = result.values[name]
        table.add_row(name, g(v.min()), g(v.max()), g(v[0]), g(v[time.size // 2]), g(v[-1]))
    con.print(table)
    res = Table(title="trim residuals at the solution")
    for col in ("equation", "max |residual|", "max relative"):
        res.add_column(col, justify="left" if col == "equation" else "right")
    for name, r in result.residuals.items():
        res.add_row(name, f"{np.max(np.abs(r)):.3e}", f"{np.max(np.abs(r) / result.scales[name]):.3e}")
    con.print(res)
    console().print(f"trim solved at {time.size} points in {result.iterations} Newton steps, "
                                   f"largest relative residual {result.worst_relative:.2e}; wrote {path}")
    return 0
