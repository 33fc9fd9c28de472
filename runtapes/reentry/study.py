"""The APS optimisation of the reentry study (seed 000 §6.2, Table 6.2-1, Figs. 6.2-4 to 6.2-8)
from the run outputs: the optimisation at β = 1000 (the built tape) and at β = 100 (the same
problem built at that time scale), paced runs of the starting and the optimised tapes at both
time scales (J scored on their traces), the optimum's setup checks (§5.5: the optimised tape is
rebuilt from the problem and passes its static and dynamic check before its run), the
triangular-wave rate-command test with the starting and the optimised gains, and the figures.

    hybridsim tape build runtapes/reentry/reentry.yaml             # the beta = 1000 tape
    hybridsim tape build runtapes/reentry/reentry_triangle.yaml    # the Fig. 6.2-8 tape
    python runtapes/reentry/study.py --figures runtapes/reentry/figures

Writes ``table.md`` (the table the README quotes) and ``study.json`` to ``--out`` (default
``out/reentry_study``), the optimiser's reports under ``OUT/beta1000`` and ``OUT/beta100``, and
``fig_6_2_4_moments.png`` … ``fig_6_2_8_triangle.png`` to ``--figures`` when given.
``--reuse`` takes the optimisation reports already in ``--out`` (figures and tables only).

``--saturating`` instead runs the blending study (Eq. 4.2-24, Fig. 4.2-7, §7.2): the saturating
commands of ``reentry_saturating.yaml`` with the single-control-system and with the mixed logic
(the two built tapes, one patch), checked and paced at 1000×; writes ``saturating.md`` and
``saturating.json`` to ``--out`` and ``fig_blending_saturating.png`` to ``--figures``::

    hybridsim tape build runtapes/reentry/reentry_saturating.yaml
    hybridsim tape build runtapes/reentry/reentry_saturating.yaml --set mixed=1 \
        -o runtapes/reentry/built/reentry_saturating_mixed.yaml
    python runtapes/reentry/study.py --saturating --figures runtapes/reentry/figures

``--hydraulic TAPE ...`` instead scores J_hyd (the hydraulic-weight term of §4.4.3–4.4.4 over
340–395 s, weight b as propellant) and its three parts on one unpaced run of each built tape -
the auto-patched main tape (its named surface rates dedot, drdot) or the hand patch's - and
writes ``hydraulic.json`` to ``--out``::

    python runtapes/reentry/study.py --hydraulic runtapes/reentry/built/reentry.yaml \
        runtapes/reentry/built/reentry_hand.yaml
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import Progress

HERE = Path(__file__).resolve().parent
HAND_PATCH = HERE.parents[1] / "patchboards" / "reentry" / "reentry.yaml"
sys.path.insert(0, str(HERE))


# the surface signals J_hyd reads, by tape: the automatic patch's named rates (the defines
# dedot, drdot of reentry.yaml), else the hand patch's rate limiters
SURFACE_SIGNALS = {"elevon_rate": ("dedot", "lde"), "rudder_rate": ("drdot", "ldr"),
                   "elevon": ("de",), "rudder": ("dr",)}


def surface_signals(tape) -> dict[str, str]:
    """``{quantity: "scale*id"}``, the surface rates and deflections of a built tape in deg/s and
    deg (its scaling's full scales); a tape without them is an error that names what is missing."""
    sc = scales(tape)
    out = {}
    for quantity, ids in SURFACE_SIGNALS.items():
        found = [i for i in ids if i in tape.patch.components and i in sc]
        if not found:
            from hybridsim.errors import InputError
            raise InputError(f"{tape.file}: no {quantity.replace('_', ' ')} signal (one of {', '.join(ids)})",
                             expected="a reentry tape whose patch names its surface rates")
        out[quantity] = f"{sc[found[0]]:.12g}*{found[0]}"
    return out


def hydraulic_terms(tape, b: float = 395.0 / 4413.0):
    """J_hyd of seed 4.4.3-4.4.4 over 340..395 s, in seconds (weight b, as propellant): elevon rate,
    elevon deflection and rudder rate of a built reentry tape (``surface_signals``: deg/s, deg),
    dW/dx = c0 + c1*Hm (Eqs. 4.4-15 to 4.4-17: c0 as printed; c1 exponents of the elevon terms
    chosen, 1e-5, the OCR drops them; 2.5e-4 as printed), Hm = hinge moment per degree from
    hinge_moments.csv (make_hinge_moments.py) times |deflection|, design 0."""
    from hybridsim.optimize.spec import IndexTerm
    from hybridsim.tape.tables import read_csv_columns
    from hybridsim.yamlio import Node
    node = Node()
    node.file, node.line, node.key_lines = str(HERE / "hinge_moments.csv"), 1, {}
    cols = read_csv_columns(HERE / "hinge_moments.csv", node, "csv")
    He, Hr = (cols["t"], cols["Hm_e_per_deg"]), (cols["t"], cols["Hm_r_per_deg"])
    s = surface_signals(tape)
    w = (340.0, 395.0)
    return [IndexTerm("hydraulic", s["elevon_rate"], b, window=w, tables={"He": He}, design=0.0,
                      sensitivity=(100.0, 7.8e-5), hinge_moment=f"He*abs({s['elevon']})"),
            IndexTerm("hydraulic", s["elevon"], b, window=w, tables={"He": He}, design=0.0,
                      sensitivity=(-10.0, 1.7e-5), hinge_moment=f"He*abs({s['elevon']})"),
            IndexTerm("hydraulic", s["rudder_rate"], b, window=w, tables={"Hr": Hr}, design=0.0,
                      sensitivity=(20.0, 2.5e-4), hinge_moment=f"Hr*abs({s['rudder']})")]


def j_hyd(tape, trace) -> dict[str, float]:
    """J_hyd and its three parts [s] on one run's trace of ``tape`` (every signal recorded)."""
    from hybridsim.optimize.index import PerformanceIndex
    idx = PerformanceIndex.build(hydraulic_terms(tape), list(tape.patch.components), tape.file)
    d = {k: np.asarray(x)[None] for k, x in trace.as_dict().items()}
    parts = [v for _, v in idx.breakdown(trace.t, d)]
    return {"J_hyd": float(sum(parts)), "elevon_rate": parts[0], "elevon": parts[1], "rudder_rate": parts[2]}
# the jets of vehicle.yaml: thrust [N] x lever arm [m] per firing axis
JET_MOMENT = {"pitch": 3000.0 * 25.0, "roll": 2000.0 * 6.0, "yaw": 3000.0 * 25.0}
JETS = {"pitch": "jyd", "roll": "jxd", "yaw": "jzd"}
PROPELLANT = {"pitch": "wy", "roll": "wx", "yaw": "wz"}


def scales(tape) -> dict[str, float]:
    """Problem units per MU of every signal of a built tape."""
    return {k: float(v["scale"]) for k, v in (tape.sections["scaling"]["signals"] or {}).items()}


def components(index, trace) -> dict:
    """J and its components from one run's trace: J_error (alpha, phi), J_fuel, propellant [N]."""
    d = trace.as_dict()
    terms = [v for _, v in index.breakdown(trace.t, {k: np.asarray(x)[None] for k, x in d.items()})]
    by = {t.expression: v for t, v in zip(index.terms, terms)}
    out = {"J": float(sum(terms)), "J_error_alpha": by["ea**2"], "J_error_phi": by["ephi**2"]}
    out["J_error"] = out["J_error_alpha"] + out["J_error_phi"]
    out["J_fuel"] = by["wy"] + by["wx"] + by["wz"]
    return out


def propellant(trace, sc: dict) -> dict[str, float]:
    d = trace.as_dict()
    return {axis: float(np.asarray(d[w])[-1] * sc[w]) for axis, w in PROPELLANT.items()}


def peaks(trace, sc: dict) -> dict[str, float]:
    """Largest attitude errors [deg] and surface rates [deg/s] of a run."""
    d = trace.as_dict()
    return {"e_alpha_deg": float(np.max(np.abs(d["ea"])) * sc["ea"]),
            "e_phi_deg": float(np.max(np.abs(d["ephi"])) * sc["ephi"]),
            "psi_deg": float(np.max(np.abs(d["psi"])) * sc["psi"])}


def run_paced(api, tape_path: Path, beta: float, out: Path, set_: dict | None = None, checks: bool = True):
    """The setup checks of a tape that carries them (static, and dynamic against the digital
    simulation), then one paced run at time scale beta whatever they said (the files to
    ``out``).  Returns (run result, check summary or None)."""
    tape = api.load_tape(tape_path)
    check = None
    if checks and (tape.sections.get("static_check") or tape.sections.get("dynamic_check")):
        rep = api.check(tape, out=out / "check")
        dyn = rep.dynamic
        check = {"passed": bool(rep.passed), "static": bool(rep.static.passed) if rep.static else None,
                 "dynamic": bool(dyn.passed) if dyn else None,
                 "dynamic_worst_percent_fs": max(dyn.errors.values()) if dyn else None,
                 "dynamic_worst": max(dyn.errors, key=dyn.errors.get) if dyn else None,
                 "dynamic_at_s": dyn.at_time[max(dyn.errors, key=dyn.errors.get)] if dyn else None,
                 "dynamic_length_s": dyn.length if dyn else None,
                 "time_tolerance_s": dyn.time_tolerance if dyn else None}
        if dyn and dyn.time_tolerance > 0:   # the tube in time and value, and the relays' switchings
            worst = max(dyn.tube_errors, key=dyn.tube_errors.get)
            shift = max(dyn.switchings, key=lambda k: dyn.switchings[k].largest_shift)
            check.update(tube_worst=worst, tube_worst_percent_fs=dyn.tube_errors[worst],
                         tube_at_s=dyn.tube_at_time[worst], switchings_matched=all(
                             s.passed for s in dyn.switchings.values()),
                         largest_shift_element=shift, largest_shift_s=dyn.switchings[shift].largest_shift,
                         largest_shift_at_s=dyn.switchings[shift].at_time)
    tape = api.load_tape(tape_path, set=set_)
    tape.run.record = list(tape.patch.components)     # every signal: the index and the figures read them
    res = api.run(tape, paced=True, time_scale=beta, out=out, checks=False)
    return res, check


def study(out: Path, figures: Path | None, reuse: bool, con: Console) -> dict:
    import hybridsim.api as api
    from engineering_laws import LAWS, gains
    from hybridsim.optimize.index import PerformanceIndex
    from hybridsim.optimize.spec import load_spec
    tape1000 = HERE / "built" / "reentry_hand.yaml"     # the hand patch: its signals have names
    triangle = HERE / "built" / "reentry_triangle.yaml"
    for p in (tape1000, triangle):
        if not p.exists():
            raise SystemExit(f"{p} is missing: hybridsim tape build runtapes/reentry/{p.name}")
    out.mkdir(parents=True, exist_ok=True)
    tape100 = out / "beta100" / "reentry.yaml"
    doc: dict = {"cases": {}}
    with Progress(console=con, transient=True) as bar:
        task = bar.add_task("reentry study", total=9)
        if not (reuse and tape100.exists()):
            api.build(HERE / "reentry.yaml", tape100, time_scale=100.0, patch=str(HAND_PATCH))
        bar.advance(task)
        reports = {}
        for beta, tp in ((1000, tape1000), (100, tape100)):
            rdir = out / f"beta{beta}"
            rpath = rdir / f"{tp.stem}_optimize.json"
            if not (reuse and rpath.exists()):
                api.optimize(tp, rdir)
            reports[beta] = json.loads(rpath.read_text(encoding="utf-8"))
            bar.advance(task)
        base = api.load_tape(tape1000)
        spec = load_spec(base)
        index = PerformanceIndex.build(spec.index, list(base.patch.components), base.file)
        sc = scales(base)
        # paced runs: the starting tape and the optimised tape at both time scales
        traces = {}
        for beta, tp in ((1000, tape1000), (100, tape100)):
            rep = reports[beta]
            opt = Path(rep["files"]["tape"])
            start, chk_s = run_paced(api, tp, beta, out / f"run_start_{beta}")
            best, chk_o = run_paced(api, opt, beta, out / f"run_optimum_{beta}")
            for name, res, tpath, chk in (("start", start, tp, chk_s), ("optimum", best, opt, chk_o)):
                tsc = scales(api.load_tape(tpath)) if tpath != tape1000 else sc
                case = components(index, res.trace) if tsc == sc else None
                if case is None:       # another scaling (beta = 100 rebuild): score with its own spec
                    t2 = api.load_tape(tp)
                    idx2 = PerformanceIndex.build(load_spec(t2).index, list(t2.patch.components), t2.file)
                    case = components(idx2, res.trace)
                case["J_hyd"] = j_hyd(base, res.trace)["J_hyd"]
                case.update(propellant_N=propellant(res.trace, tsc), peaks=peaks(res.trace, tsc),
                            overruns=len(res.overruns), wall_s=res.wall_seconds,
                            achieved_time_scale=res.achieved_time_scale,
                            setup_checks=chk,
                            J_optimiser=rep["start"]["J"] if name == "start" else rep["J_dialled"])
                doc["cases"][f"{name} beta={beta}"] = case
                traces[(name, beta)] = res.trace
            bar.advance(task)
        rep = reports[1000]
        doc["verification"] = rep.get("verification")
        # the engineering laws (deg, deg/s)
        laws = {}
        for title, values in (("start", rep["start"]["values"]), ("optimum", rep["optimum_dialled"])):
            laws[title] = {law: list(kk) for law, kk in gains(tape1000, values).items()}
        doc["laws"] = laws
        doc["optimum_pots"] = {b: reports[b]["optimum_dialled"] for b in reports}
        doc["on_bound"] = rep["on_bound"]
        doc["passes"] = rep["passes"]
        doc["runs"] = {b: reports[b]["runs"] for b in reports}
        # the triangular-wave test, starting and optimised gains (the optimum as what-if pots)
        tri_start, tri_chk = run_paced(api, triangle, 1000, out / "run_triangle_start")
        bar.advance(task)
        tri_best, _ = run_paced(api, triangle, 1000, out / "run_triangle_optimum",
                                set_={k: v for k, v in rep["optimum_dialled"].items()}, checks=False)
        bar.advance(task)
        tsc = scales(api.load_tape(triangle))
        doc["triangle"] = {}
        for name, res in (("start", tri_start), ("optimum", tri_best)):
            d = res.trace.as_dict()
            doc["triangle"][name] = {
                "propellant_N": propellant(res.trace, tsc),
                "setup_checks": tri_chk if name == "start" else None,
                "rms_e_alpha_deg": float(np.sqrt(np.mean((np.asarray(d["ea"]) * tsc["ea"]) ** 2))),
                "rms_e_phi_deg": float(np.sqrt(np.mean((np.asarray(d["ephi"]) * tsc["ephi"]) ** 2))),
                "overruns": len(res.overruns)}
        traces["tri_start"], traces["tri_best"] = tri_start.trace, tri_best.trace
        bar.advance(task)
    c = doc["cases"]
    j1, j100 = c["optimum beta=1000"]["J"], c["optimum beta=100"]["J"]
    doc["beta_difference"] = abs(j1 - j100) / j1
    table = _table(doc, LAWS)
    from hybridsim.report.files import write_json, write_text
    write_text(out / "table.md", table)
    write_json(out / "study.json", doc)
    con.print(table, markup=False, highlight=False)
    if figures is not None:
        figures.mkdir(parents=True, exist_ok=True)
        _figures(figures, traces, sc, tsc, doc)
        con.print(f"figures written to {figures}")
    return doc


def _table(doc: dict, LAWS: dict) -> str:
    c = doc["cases"]
    lines = ["| gains | β (paced) | J | J_error: α + φ | J_fuel | J_hyd | propellant pitch / roll / yaw = total [N] | "
             "peak e_α / e_φ / ψ [°] | overruns | setup checks |", "|---|---|---|---|---|---|---|---|---|---|"]
    for key in ("start beta=1000", "optimum beta=1000", "start beta=100", "optimum beta=100"):
        x = c[key]
        w = x["propellant_N"]
        pk = x["peaks"]
        lines.append(f"| {key.split()[0]} | {key.split('=')[1]} | {x['J']:.2f} | {x['J_error_alpha']:.2f} + "
                     f"{x['J_error_phi']:.2f} = {x['J_error']:.2f} | {x['J_fuel']:.2f} | {x['J_hyd']:.2f} | {w['pitch']:.0f} / "
                     f"{w['roll']:.0f} / {w['yaw']:.0f} = {sum(w.values()):.0f} | {pk['e_alpha_deg']:.2f} / "
                     f"{pk['e_phi_deg']:.2f} / {pk['psi_deg']:.2f} | {x['overruns']} | "
                     f"{_checks(x['setup_checks'])} |")
    lines.append("")
    lines.append(f"β = 100 against β = 1000: optimum J differs by {100 * doc['beta_difference']:.3g} %.")
    lines.append("")
    for title in ("start", "optimum"):
        lines.append(f"{title}: " + "; ".join(
            f"{law.split()[0]} = {kp:.3g} {LAWS[law][3]} + {kr:.3g} {LAWS[law][4]}"
            for law, (kp, kr) in doc["laws"][title].items()))
        lines.append("")
    bounds = [k for k, v in doc["on_bound"].items() if v]
    lines.append("on a bound: " + (", ".join(f"{k} ({doc['on_bound'][k]})" for k in bounds) if bounds else "none"))
    return "\n".join(lines) + "\n"


def _checks(c: dict | None) -> str:
    if c is None:
        return "none on the tape"
    dyn = (f"dynamic {'passed' if c['dynamic'] else 'FAILED'} (worst {c['dynamic_worst']} "
           f"{c['dynamic_worst_percent_fs']:.2f} % FS at {c['dynamic_at_s']:g} s, 0-{c['dynamic_length_s']:g} s")
    if c.get("tube_worst") is not None:
        dyn += (f"; tube ±{c['time_tolerance_s']:g} s: worst {c['tube_worst']} {c['tube_worst_percent_fs']:.2f} % FS, "
                f"largest switching shift {c['largest_shift_s']:.3f} s ({c['largest_shift_element']} at "
                f"{c['largest_shift_at_s']:g} s)")
    dyn += ")"
    return f"static {'passed' if c['static'] else 'FAILED'}, {dyn}"


def _figures(fig_dir: Path, traces: dict, sc: dict, tsc: dict, doc: dict) -> None:
    from hybridsim.report.plots import pyplot, save_figure
    plt = pyplot()
    s, o = traces[("start", 1000)], traces[("optimum", 1000)]
    ds, do = s.as_dict(), o.as_dict()
    cs, co = doc["cases"]["start beta=1000"], doc["cases"]["optimum beta=1000"]
    legend = (f"non-optimised (J = {cs['J']:.1f})", f"optimised (J = {co['J']:.1f})")

    def pair(ax, f, label):
        ax.plot(s.t, f(ds), color="tab:red", lw=0.8, ls="--", label=legend[0])
        ax.plot(o.t, f(do), color="tab:blue", lw=0.8, label=legend[1])
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)

    def finish(fig, axes, title, path):
        axes[0].legend(fontsize=7, loc="upper right")
        axes[-1].set_xlabel("time after separation [s]")
        fig.suptitle(title, fontsize=9)
        fig.tight_layout()
        save_figure(fig, fig_dir / path)

    # Fig. 6.2-4: APS control moment per body axis
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.5, 7))
    for ax, axis in zip(axes, ("pitch", "roll", "yaw")):
        j, m = JETS[axis], JET_MOMENT[axis]
        pair(ax, lambda d, j=j, m=m: np.asarray(d[j]) * sc[j] * m / 1e3, f"{axis} APS moment [kN·m]")
        ax.set_xlim(0, 250)
    finish(fig, axes, "Fig. 6.2-4 (stand-in): APS control moment per body axis, non-optimised vs optimised "
           "gains\n(jet command after the 0.14 s valve delay x thrust x lever arm; APS off at 240 s)",
           "fig_6_2_4_moments.png")
    # Fig. 6.2-5: attitude errors
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.5, 7))
    pair(axes[0], lambda d: -np.asarray(d["ea"]) * sc["ea"], "e_α = α − α_c [°]")
    pair(axes[1], lambda d: -np.asarray(d["ephi"]) * sc["ephi"], "e_φ = φ − φ_c [°]")
    pair(axes[2], lambda d: np.asarray(d["psi"]) * sc["psi"], "ψ (ψ_c = 0) [°]")
    finish(fig, axes, f"Fig. 6.2-5 (stand-in): attitude errors; J_error {cs['J_error']:.1f} → {co['J_error']:.1f}, "
           f"J_fuel {cs['J_fuel']:.1f} → {co['J_fuel']:.1f} (J in s, weights of reentry.yaml)",
           "fig_6_2_5_errors.png")
    # Fig. 6.2-6: the optimised response
    fig, axes = plt.subplots(5, 1, sharex=True, figsize=(8.5, 10))
    for ax, (sig, cmd, label) in zip(axes[:2], (("a", "nac", "α [°]"), ("phi", "nphic", "φ [°]"))):
        ax.plot(o.t, np.asarray(do[sig]) * sc[sig], color="tab:blue", lw=0.8, label="response")
        ax.plot(o.t, -np.asarray(do[cmd]) * sc[cmd], color="0.3", lw=0.8, ls=":", label="command")
        ax.set_ylabel(label, fontsize=8)
        ax.legend(fontsize=7, loc="upper right")
    for ax, (sig, label) in zip(axes[2:], (("de", "δe [°]"), ("da", "δa [°]"), ("dr", "δr [°]"))):
        ax.plot(o.t, np.asarray(do[sig]) * sc[sig], color="tab:blue", lw=0.8)
        ax.set_ylabel(label, fontsize=8)
    for ax in axes:
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
        for x in (220, 240):
            ax.axvline(x, color="0.6", lw=0.6, ls="--")
    axes[-1].set_xlabel("time after separation [s]")
    fig.suptitle("Fig. 6.2-6 (stand-in): alternating 1° pitch and bank pulses with the optimised APS gains\n"
                 "(elevons throughout, rudder and aileron on at 220 s, APS off at 240 s)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, fig_dir / "fig_6_2_6_optimised_response.png")
    # Fig. 6.2-7: jet firings and propellant
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.5, 7))
    for ax, axis in zip(axes, ("pitch", "roll", "yaw")):
        w = PROPELLANT[axis]
        pair(ax, lambda d, w=w: np.asarray(d[w]) * sc[w], f"{axis} propellant [N]")
        ax.set_xlim(0, 250)
    finish(fig, axes, "Fig. 6.2-7 (stand-in): APS propellant used per axis, non-optimised vs optimised gains "
           f"(total {sum(cs['propellant_N'].values()):.0f} → {sum(co['propellant_N'].values()):.0f} N)",
           "fig_6_2_7_propellant.png")
    # Fig. 6.2-8: the triangular-wave rate-command test
    ts, tb = traces["tri_start"], traces["tri_best"]
    a, b = ts.as_dict(), tb.as_dict()
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.5, 8.5))
    for ax, (sig, cmd, label) in zip(axes[:2], (("a", "nac", "α [°]"), ("phi", "nphic", "φ [°]"))):
        ax.plot(ts.t, -np.asarray(a[cmd]) * tsc[cmd], color="0.3", lw=0.8, ls=":", label="command")
        ax.plot(ts.t, np.asarray(a[sig]) * tsc[sig], color="tab:red", lw=0.8, ls="--", label="non-optimised")
        ax.plot(tb.t, np.asarray(b[sig]) * tsc[sig], color="tab:blue", lw=0.8, label="optimised")
        ax.set_ylabel(label, fontsize=8)
    for ax, axis in zip(axes[2:], ("pitch", "roll")):
        j, m = JETS[axis], JET_MOMENT[axis]
        ax.plot(ts.t, np.asarray(a[j]) * tsc[j] * m / 1e3, color="tab:red", lw=0.8, ls="--")
        ax.plot(tb.t, np.asarray(b[j]) * tsc[j] * m / 1e3, color="tab:blue", lw=0.8)
        ax.set_ylabel(f"{axis} APS [kN·m]", fontsize=8)
    for ax in axes:
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time after separation [s]")
    t0, t1 = doc["triangle"]["start"], doc["triangle"]["optimum"]
    fig.suptitle("Fig. 6.2-8 (stand-in): triangular-wave rate commands (0.04°/s pulses, 50 s wide); propellant "
                 f"{sum(t0['propellant_N'].values()):.0f} → {sum(t1['propellant_N'].values()):.0f} N", fontsize=9)
    fig.tight_layout()
    save_figure(fig, fig_dir / "fig_6_2_8_triangle.png")


# ---------------------------------------------------------------- the blending study (saturating commands)
SATURATING = {"single": HERE / "built" / "reentry_saturating.yaml",
              "mixed": HERE / "built" / "reentry_saturating_mixed.yaml"}
# per axis: (attitude error signal [command - attitude], propellant integrator, jet, surface);
# the yaw error psi_c - psi is worked out from psi and the command table (attitude_error)
AXES = {"pitch": ("ea", "wy", "jy", "de"), "roll": ("ephi", "wx", "jx", "da"), "yaw": ("psi", "wz", "jz", "dr")}
# where each axis's saturating commands act while the APS is on (commands.csv *_sat, APS off at
# 240 s): the attitude errors are measured there
WINDOWS = {"pitch": ((20.0, 40.0), (225.0, 240.0)), "roll": ((221.0, 240.0),), "yaw": ((232.0, 240.0),)}


def attitude_error(axis: str, t: np.ndarray, d: dict, sc: dict) -> np.ndarray:
    """Command minus attitude [deg] of one axis on a saturating run: the error signals of the
    patch for pitch and roll; for yaw psi_c (commands.csv psi_c_sat, the table the tape's
    DAC steps through every 1 s) minus psi."""
    e = AXES[axis][0]
    if axis != "yaw":
        return np.asarray(d[e]) * sc[e]
    from hybridsim.synth.inputs import read_table_csv
    cols = read_table_csv(HERE / "commands.csv")
    psi_c = cols["psi_c_sat"][np.clip(np.searchsorted(cols["t"], t + 1e-9, side="right") - 1, 0, None)]
    return psi_c - np.asarray(d[e]) * sc[e]


def blending_case(tape, trace) -> dict:
    """Per axis of one saturating run: propellant [N], jet-on time [s], the rms attitude error
    over the axis's command windows (WINDOWS) and the error at 240 s (the APS goes off) [deg],
    the largest surface deflection [deg]; and J with its components (the tape's index)."""
    from hybridsim.optimize.index import PerformanceIndex
    from hybridsim.optimize.spec import load_spec
    sc = scales(tape)
    d = trace.as_dict()
    t = np.asarray(trace.t)
    out: dict = {"axes": {}}
    for axis, (e, w, j, srf) in AXES.items():
        err = attitude_error(axis, t, d, sc)
        jet = np.abs(np.asarray(d[j]) * sc[j])
        sq = sum(float(np.trapezoid(err[(t >= a) & (t <= b)] ** 2, t[(t >= a) & (t <= b)])) for a, b in WINDOWS[axis])
        span = sum(b - a for a, b in WINDOWS[axis])
        out["axes"][axis] = {"propellant_N": float(np.asarray(d[w])[-1] * sc[w]),
                             "jet_on_s": float(np.trapezoid(jet, t)),
                             "rms_error_deg": float(np.sqrt(sq / span)),
                             "error_240_deg": float(np.interp(240.0, t, err)),
                             "peak_surface_deg": float(np.max(np.abs(np.asarray(d[srf]) * sc[srf])))}
    index = PerformanceIndex.build(load_spec(tape).index, list(tape.patch.components), tape.file)
    out.update(components(index, trace))
    return out


def saturating_study(out: Path, figures: Path | None, con: Console) -> dict:
    """Single-control-system against mixed logic on the saturating commands (seed §7.2: mixed
    operation uses less propellant): the two built tapes checked and paced at 1000x."""
    import hybridsim.api as api
    for logic, p in SATURATING.items():
        if not p.exists():
            extra = "" if logic == "single" else " --set mixed=1 -o runtapes/reentry/built/" + p.name
            raise SystemExit(f"{p} is missing: hybridsim tape build runtapes/reentry/reentry_saturating.yaml{extra}")
    out.mkdir(parents=True, exist_ok=True)
    doc: dict = {"cases": {}}
    traces, tapes = {}, {}
    with Progress(console=con, transient=True) as bar:
        task = bar.add_task("blending study", total=len(SATURATING))
        for logic, p in SATURATING.items():
            res, chk = run_paced(api, p, 1000, out / f"run_saturating_{logic}")
            tape = api.load_tape(p)
            case = blending_case(tape, res.trace)
            case.update(setup_checks=chk, overruns=len(res.overruns), wall_s=res.wall_seconds,
                        achieved_time_scale=res.achieved_time_scale, tape=str(p))
            doc["cases"][logic] = case
            traces[logic], tapes[logic] = res.trace, tape
            bar.advance(task)
    table = _saturating_table(doc)
    from hybridsim.report.files import write_json, write_text
    write_text(out / "saturating.md", table)
    write_json(out / "saturating.json", doc)
    con.print(table, markup=False, highlight=False)
    if figures is not None:
        figures.mkdir(parents=True, exist_ok=True)
        _saturating_figure(figures / "fig_blending_saturating.png", traces, tapes, doc)
        con.print(f"figure written to {figures / 'fig_blending_saturating.png'}")
    return doc


def _saturating_table(doc: dict) -> str:
    c = doc["cases"]
    lines = ["| axis | logic | propellant [N] | jet-on time [s] | rms error in the command windows [°] | "
             "error at 240 s [°] | largest deflection [°] |", "|---|---|--:|--:|--:|--:|--:|"]
    for axis in AXES:
        for logic in ("single", "mixed"):
            a = c[logic]["axes"][axis]
            lines.append(f"| {axis} | {logic} | {a['propellant_N']:.1f} | {a['jet_on_s']:.2f} | "
                         f"{a['rms_error_deg']:.2f} | {a['error_240_deg']:.2f} | {a['peak_surface_deg']:.1f} |")
        s, m = c["single"]["axes"][axis]["propellant_N"], c["mixed"]["axes"][axis]["propellant_N"]
        lines.append(f"| {axis} | mixed / single | {m / s:.3f} | | | | |" if s > 0 else f"| {axis} | mixed / single | - | | | | |")
    lines.append("")
    lines.append("| logic | total propellant [N] | J | J_error: α + φ | J_fuel | overruns | setup checks |")
    lines.append("|---|--:|--:|---|--:|--:|---|")
    for logic in ("single", "mixed"):
        x = c[logic]
        tot = sum(a["propellant_N"] for a in x["axes"].values())
        lines.append(f"| {logic} | {tot:.1f} | {x['J']:.2f} | {x['J_error_alpha']:.2f} + {x['J_error_phi']:.2f} = "
                     f"{x['J_error']:.2f} | {x['J_fuel']:.2f} | {x['overruns']} | {_checks(x['setup_checks'])} |")
    return "\n".join(lines) + "\n"


def _saturating_figure(path: Path, traces: dict, tapes: dict, doc: dict) -> None:
    """Per axis, single against mixed: the attitude error and the propellant used."""
    from hybridsim.report.plots import pyplot, save_figure
    plt = pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5))
    style = {"single": dict(color="tab:red", lw=0.8, ls="--"), "mixed": dict(color="tab:blue", lw=0.8)}
    windows = {"pitch": (0, 260), "roll": (215, 250), "yaw": (215, 250)}
    for row, (axis, (e, w, _, _)) in enumerate(AXES.items()):
        for logic, tr in traces.items():
            sc, d = scales(tapes[logic]), tr.as_dict()
            a = doc["cases"][logic]["axes"][axis]
            axes[row, 0].plot(tr.t, attitude_error(axis, np.asarray(tr.t), d, sc), label=f"{logic} (rms {a['rms_error_deg']:.2f}° in the command windows)", **style[logic])
            axes[row, 1].plot(tr.t, np.asarray(d[w]) * sc[w], label=f"{logic} ({a['propellant_N']:.1f} N)", **style[logic])
        axes[row, 0].set_ylabel(f"{axis} error (command − attitude) [°]", fontsize=8)
        axes[row, 1].set_ylabel(f"{axis} propellant [N]", fontsize=8)
        for ax in axes[row]:
            ax.set_xlim(*windows[axis])
            ax.grid(True, lw=0.3)
            ax.tick_params(labelsize=7)
            ax.legend(fontsize=7, loc="upper left")
    for ax in axes[-1]:
        ax.set_xlabel("time after separation [s]")
    fig.suptitle("Blending logic on saturating commands (stand-in): single-control-system (surface, or jets alone "
                 "beyond the limit) vs mixed (surface at its limit + jets)\npitch ±20° at 20 s and 225 s, bank 30° at "
                 "221 s, yaw rate 3°/s at 232 s; aileron/rudder on at 220 s, APS off at 240 s", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def hydraulic_study(tapes: list[Path], out: Path, con: Console) -> dict:
    """J_hyd and its parts [s] on one unpaced run of each tape (every signal recorded)."""
    import hybridsim.api as api
    doc = {}
    for p in tapes:
        tape = api.load_tape(p)
        tape.run.record = list(tape.patch.components)
        res = api.run(tape, unpaced=True, checks=False)
        doc[str(p)] = {**j_hyd(tape, res.trace), "signals": surface_signals(tape)}
    lines = ["| tape | J_hyd [s] | elevon rate | elevon deflection | rudder rate | signals (deg/s, deg) |",
             "|---|--:|--:|--:|--:|---|"]
    for p, x in doc.items():
        sig = ", ".join(x["signals"][k] for k in ("elevon_rate", "elevon", "rudder_rate"))
        lines.append(f"| {Path(p).name} | {x['J_hyd']:.3f} | {x['elevon_rate']:.3f} | {x['elevon']:.4f} | "
                     f"{x['rudder_rate']:.5f} | {sig} |")
    from hybridsim.report.files import write_json
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "hydraulic.json", doc)
    con.print("\n".join(lines), markup=False, highlight=False)
    return doc


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/reentry_study")
    p.add_argument("--figures", help="write the Fig. 6.2-4 to 6.2-8 plots here")
    p.add_argument("--reuse", action="store_true", help="take the optimisation reports already in --out")
    p.add_argument("--hydraulic", nargs="+", metavar="TAPE",
                   help="score J_hyd (seed 4.4.3-4.4.4) on one run of each built tape instead")
    p.add_argument("--saturating", action="store_true",
                   help="the blending study instead: single vs mixed logic on reentry_saturating.yaml's commands")
    a = p.parse_args(argv)
    from hybridsim.report.terminal import console
    con = console()     # text as written: no markup or emoji in messages
    from hybridsim.errors import HybridsimError
    try:
        if a.hydraulic:
            hydraulic_study([Path(x) for x in a.hydraulic], Path(a.out), con)
        elif a.saturating:
            saturating_study(Path(a.out), Path(a.figures) if a.figures else None, con)
        else:
            study(Path(a.out), Path(a.figures) if a.figures else None, a.reuse, con)
    except HybridsimError as e:
        con.print(f"error: {e}", highlight=False)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
