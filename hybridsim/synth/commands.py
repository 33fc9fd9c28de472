"""``hybridsim synth gains | outfb | outfb-grid | phaseplane``: the design tools on the command line.

Each sub-command reads one YAML input file, runs the tool through the package
API, prints a rich report and writes its files whole (``--out DIR``, else the
file's ``output:`` section, else ``./out/<input name>/``).
"""
from __future__ import annotations

from rich.console import Console

import argparse
from pathlib import Path

import numpy as np
from rich.markup import escape
from rich.table import Table

from ..errors import SynthesisError, numerical_failures_as
from ..report.files import write_json
from .gain_schedule import schedule_document, synthesize_schedule, write_schedule
from .inputs import (as_plain, load_gain_problem, load_output_feedback_problem,
                     load_phase_plane_problem)
from .output_feedback import OutputFeedbackResult, optimise_output_feedback
from .phase_plane import minimum_time, patch_settings, simulate
from .weight_grid import absolute_error_criterion, weight_grid
from ..report.terminal import console, cell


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
    _common(g, "gain-synthesis file (kind: gain_synthesis)")
    g.set_defaults(func=cmd_gains)

    o = tools.add_parser("outfb", help="LQ optimal output feedback (steepest descent, Armijo)",
                         description="Minimise trace(P)/n over K_y for x' = (A - B K_y C) x from a "
                                     "stabilising start gain (DLR Eqs. 29-46).")
    _common(o, "output-feedback file (kind: output_feedback)")
    o.set_defaults(func=cmd_outfb)

    og = tools.add_parser("outfb-grid", help="grid over weights, each controller scored by Eq. 56",
                          description="For every combination of the grid's weights optimise K_y and "
                                      "score the closed loop by the integrated absolute errors of a "
                                      "positioning run (DLR Section 5, Eq. 56).")
    _common(og, "output-feedback file with a 'grid' section")
    og.set_defaults(func=cmd_outfb_grid)

    pp = tools.add_parser("phaseplane", help="reaction-jet switching curves, delay compensation",
                          description="Minimum-time switching curves with dead band and hysteresis "
                                      "for a single-axis rigid body with jets; runs with and without "
                                      "delay compensation; relay/DFG settings and a phase-plane plot.")
    _common(pp, "phase-plane file (kind: phase_plane)")
    pp.set_defaults(func=cmd_phaseplane)


def _common(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument("file", help=what)
    p.add_argument("--out", help="output directory (default: the file's 'output' section, "
                                 "else ./out/NAME)")
    p.add_argument("--quiet", action="store_true", help="no tables, only the one-line result")


def _target(args: argparse.Namespace, files: dict[str, Path], key: str, name: str) -> Path:
    if args.out:
        return Path(args.out) / name
    if key in files:
        return files[key]
    return Path("out") / Path(args.file).stem / name


def _grid_target(args: argparse.Namespace, files: dict[str, Path], stem: str) -> Path:
    """Where ``outfb-grid`` writes: ``files.grid_result``, else beside ``files.result`` with
    ``_grid`` added to its name — never over the file ``synth outfb`` writes."""
    if not args.out and "grid_result" not in files and "result" in files:
        res = Path(files["result"])
        return res.with_name(f"{res.stem}_grid{res.suffix}")
    return _target(args, files, "grid_result", f"{stem}_grid.json")


def _console(args: argparse.Namespace) -> Console:
    return console(quiet=bool(args.quiet))


def _g(x: float) -> str:
    return f"{x:.6g}"


# ------------------------------------------------------------------ gains

@numerical_failures_as(SynthesisError, "the gain schedule", "file")
def cmd_gains(args: argparse.Namespace) -> int:
    from .plots import schedule_plot
    con = _console(args)
    problem = load_gain_problem(args.file)
    schedule = synthesize_schedule(problem.time, problem.longitudinal, problem.lateral)
    stem = Path(args.file).stem
    tape = _target(args, problem.outputs, "tape", f"{stem}_gains.yaml")
    csv = _target(args, problem.outputs, "csv", f"{stem}_gains.csv")
    plot = _target(args, problem.outputs, "plot", f"{stem}_gains.png")
    write_schedule(schedule, tape, csv)
    schedule_plot(plot, schedule, title=f"gain schedule: {stem}")

    time = schedule.time
    mid = time.size // 2
    table = Table(title=f"gain schedule ({time.size} table points, {_g(time[0])} to "
                        f"{_g(time[-1])} s; every point in the CSV)")
    for col in ("gain", f"t = {_g(time[0])}", f"t = {_g(time[mid])}", f"t = {_g(time[-1])}",
                "min", "max"):
        table.add_column(escape(col), justify="left" if col == "gain" else "right")
    for name, col in schedule.columns.items():
        if np.all(col == col[0]) and col[0] == 0.0:
            continue                                   # a side condition's fixed zero gain
        table.add_row(name, _g(col[0]), _g(col[mid]), _g(col[-1]), _g(col.min()), _g(col.max()))
    con.print(table)
    check = Table(title="closed-loop eigenvalue check (requested vs achieved)")
    for col in ("axis / effectors", "points", "max |λ - λ_req|", "real roots (min-max)"):
        check.add_column(escape(col), justify="right" if col != "axis / effectors" else "left")
    for key, err in schedule.eigen_error.items():
        nc = schedule.candidates[key]
        check.add_row(key, str(err.size), f"{np.max(err):.2e}", f"{nc.min()}-{nc.max()}")
    con.print(check)
    con.print(escape(f"requested: {schedule_document(schedule)['requested']}"))
    con.print(escape(f"wrote {tape}, {csv}, {plot}"))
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
        t.add_row(name, *(_g(v) for v in K[i]))
    return t


def _result_doc(result: OutputFeedbackResult, problem) -> dict:
    A_cl = problem.plant.closed_loop(result.K_y)
    eig = np.linalg.eigvals(A_cl)
    return {"K_y": result.K_y, "J": result.J, "gradient_norm": result.gradient_norm,
            "converged": result.converged, "reason": result.reason,
            "iterations": result.iterations,
            "accepted_steps": int(sum(h.accepted for h in result.history if h.kind == "armijo")) - 1,
            "newton_steps": len(result.newton_steps),
            "gradient_norm_history": [h.gradient_norm for h in result.history if h.accepted],
            "closed_loop_eigenvalues": {"real": eig.real, "imag": eig.imag},
            "Q_y": problem.plant.Q_y, "R": problem.plant.R, "weights": problem.weights_note,
            "inputs": problem.inputs, "outputs": problem.outputs,
            "J_history": result.J_history(),
            "step_history": [h.step for h in result.history[1:]]}


@numerical_failures_as(SynthesisError, "the output feedback", "file")
def cmd_outfb(args: argparse.Namespace) -> int:
    from ..report.plots import xy_plot
    con = _console(args)
    problem = load_output_feedback_problem(args.file)
    result = optimise_output_feedback(problem.plant, problem.K_y0, problem.settings)
    stem = Path(args.file).stem
    out_json = _target(args, problem.files, "result", f"{stem}_outfb.json")
    out_png = _target(args, problem.files, "plot", f"{stem}_outfb_J.png")
    write_json(out_json, as_plain(_result_doc(result, problem)))
    J = result.J_history()
    xy_plot(out_png, {"J = trace(P)/n": (np.arange(J.size), J)}, title=f"{stem}: J per accepted step",
            xlabel="accepted step", ylabel="J")
    con.print(_gain_table("start gain K_y0", problem.K_y0, problem.inputs, problem.outputs))
    con.print(_gain_table("optimal output feedback K_y", result.K_y, problem.inputs, problem.outputs))
    summary = Table(title="steepest descent with Armijo steps, then a Newton polish on dJ/dK_y = 0")
    summary.add_column("quantity")
    summary.add_column("value", justify="right")
    eig = np.linalg.eigvals(problem.plant.closed_loop(result.K_y))
    for name, value in (("J(K_y0)", _g(J[0])), ("J(K_y)", _g(result.J)),
                        ("|dJ/dK_y|", f"{result.gradient_norm:.3e}"),
                        ("eps", f"{problem.settings.eps:.3e}"),
                        ("iterations (accepted)", f"{result.iterations} ({J.size - 1})"),
                        ("Newton polish steps", str(len(result.newton_steps))),
                        ("stopped because", result.reason),
                        ("slowest closed-loop root", _g(float(np.max(eig.real)))),
                        ("weights", problem.weights_note)):
        summary.add_row(name, value)
    con.print(summary)
    con.print(escape(f"wrote {out_json}, {out_png}"))
    if args.quiet:
        print(f"synth outfb: J {J[0]:.6g} -> {result.J:.6g}, |grad| {result.gradient_norm:.2e}, "
              f"{result.reason}")
    return 0 if result.converged else 1


@numerical_failures_as(SynthesisError, "the weight grid", "file")
def cmd_outfb_grid(args: argparse.Namespace) -> int:
    from ..errors import InputError
    con = _console(args)
    problem = load_output_feedback_problem(args.file)
    if problem.grid_run is None:
        raise InputError("no 'grid' section", file=args.file,
                         expected="grid: {axes: [...], run: {x0, score, t_end, dt}}")
    grid = weight_grid(problem.plant, problem.K_y0, problem.grid_axes, problem.grid_run,
                       problem.settings)
    stem = Path(args.file).stem
    out_json = _grid_target(args, problem.files, stem)
    start_score = absolute_error_criterion(problem.plant.closed_loop(problem.K_y0), problem.grid_run)
    best = grid.best
    doc = {"axes": [{"name": a.name, "matrix": a.matrix, "index": a.index, "values": a.values}
                    for a in problem.grid_axes],
           "points": [{"weights": p.weights, "J": p.result.J, "score_eq56": p.score,
                       "converged": p.result.converged, "K_y": p.result.K_y} for p in grid.points],
           "best": {"weights": best.weights, "score_eq56": best.score, "K_y": best.result.K_y},
           "start_gain_score_eq56": start_score}
    write_json(out_json, as_plain(doc))
    table = Table(title="weight grid: each controller scored by Eq. 56 (∫ Σ|Δ| dt)")
    for name in grid.names:
        table.add_column(escape(name), justify="right")
    for col in ("J = tr(P)/n", "J* (Eq. 56)", "converged"):
        table.add_column(col, justify="right")
    for i, p in enumerate(grid.points):
        style = "bold green" if i == grid.best_index else None
        table.add_row(*(_g(p.weights[n]) for n in grid.names), _g(p.result.J), _g(p.score),
                      "yes" if p.result.converged else "no", style=style)
    con.print(table)
    con.print(_gain_table(f"best controller (J* = {best.score:.6g}; start gain J* = "
                          f"{start_score:.6g})", best.result.K_y, problem.inputs, problem.outputs))
    con.print(escape(f"wrote {out_json}"))
    if args.quiet:
        print(f"synth outfb-grid: {len(grid.points)} points, best {best.weights} J* {best.score:.6g}")
    return 0


# ------------------------------------------------------------------ phase plane

@numerical_failures_as(SynthesisError, "the phase-plane design", "file")
def cmd_phaseplane(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from .plots import phase_plane_plot
    con = _console(args)
    problem = load_phase_plane_problem(args.file)
    design = problem.design
    runs = {}
    if design.delay > 0:
        runs["no delay"] = replace(design, delay=0.0, compensate=False)
        runs[f"delay {design.delay:g} s, uncompensated"] = replace(design, compensate=False)
        if design.compensate:
            runs[f"delay {design.delay:g} s, compensated"] = design
    else:
        runs["design"] = design
    results = {name: simulate(d, problem.e1_0, problem.e2_0, problem.t_end, problem.dt)
               for name, d in runs.items()}
    settings = patch_settings(design, problem.error_max, problem.rate_max, problem.dfg_segments)
    t_min = minimum_time(problem.e1_0, problem.e2_0, design.levels[-1])
    stem = Path(args.file).stem
    out_json = _target(args, problem.files, "settings", f"{stem}_phaseplane.json")
    out_png = _target(args, problem.files, "plot", f"{stem}_phaseplane.png")
    doc = {"title": problem.title, "patch_settings": settings,
           "minimum_time_s": t_min,
           "runs": {name: {"impulse_rad_s": r.impulse,
                           "propellant_torque_seconds": (r.impulse * problem.inertia
                                                         if problem.inertia else None),
                           "pulses": r.pulses, "late_pulses": r.late_pulses,
                           "limit_cycle": r.limit_cycle, "arrival_time_s": r.arrival_time,
                           "final_error_rad": r.final_error[0], "final_rate_rad_s": r.final_error[1],
                           "notes": r.notes}
                    for name, r in results.items()}}
    write_json(out_json, as_plain(doc))
    phase_plane_plot(out_png, design, results, problem.rate_max, title=problem.title)

    table = Table(title=f"{problem.title}: runs from e1 = {problem.e1_0:g} rad, e2 = "
                        f"{problem.e2_0:g} rad/s ({problem.t_end:g} s)")
    for col in ("run", "∫|u| dt [rad/s]", "pulses", f"pulses in last {results[next(iter(results))].settle_window:g} s",
                "limit cycle", "final e1 [rad]"):
        table.add_column(escape(col), justify="right" if col != "run" else "left")
    for name, r in results.items():
        table.add_row(name, _g(r.impulse), str(r.pulses), str(r.late_pulses),
                      cell("yes", "red") if r.limit_cycle else "no", f"{r.final_error[0]:.3e}")
    con.print(table)
    relay = settings["relay"]
    st = Table(title="relay / DFG settings (machine units)")
    st.add_column("setting")
    st.add_column("value", justify="right")
    st.add_row("analytic minimum time (largest level)", f"{t_min:.4g} s")
    st.add_row("dead band E_d", _g(relay["dead_band_MU"]))
    st.add_row("hysteresis E_h", _g(relay["hysteresis_MU"]))
    st.add_row("levels", ", ".join(_g(v) for v in relay["levels_MU"]))
    if "dfg" in settings:
        st.add_row("DFG breakpoints", str(len(settings["dfg"]["x_MU"])))
        st.add_row("DFG max error", f"{settings['dfg']['max_error_MU']:.2e} MU")
    if "switching_line" in settings:
        st.add_row("switching line slope pot", _g(settings["switching_line"]["pot"]))
    if "delay_compensation" in settings:
        st.add_row("delay compensated", str(settings["delay_compensation"]["enabled"]))
        st.add_row("lead pot on e2", _g(settings["delay_compensation"]["lead_pot_e2"]))
    con.print(st)
    con.print(escape(f"wrote {out_json}, {out_png}"))
    if args.quiet:
        print("synth phaseplane: " + "; ".join(
            f"{n}: impulse {r.impulse:.4g}, limit cycle {'yes' if r.limit_cycle else 'no'}"
            for n, r in results.items()))
    return 0
