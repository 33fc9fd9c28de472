"""The ascent load-relief study of seed 000 §6.1 on the built tape: the look-ahead
optimisation of the elevon blending ratio ke(t) for each look-ahead T, the payload
penalties of the baseline (ke = 0) and of the optimum under both headwinds, the peak
gimbal angles, and figures like the seed's Figs. 6.1-1 and 6.1-2.

    python runtapes/ascent/study.py                       # T = 5, 10, 15, 20 s
    python runtapes/ascent/study.py --lookahead 15 20 --figures runtapes/ascent/figures

Needs the built tape (``hybridsim tape build runtapes/ascent/ascent.yaml``).  Writes
``lookahead.md`` (the table the README quotes) and ``lookahead.json`` to ``--out``
(default ``out/ascent``), and the figures of the tape's own look-ahead (15 s) to
``--figures`` when given.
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
RAD = 180.0 / np.pi


def _scales(tape) -> dict[str, float]:
    return {k: float(v["scale"]) for k, v in (tape.sections["scaling"]["signals"] or {}).items()}


def summarise(opt, index, traces, scales) -> list[dict]:
    """Per condition: J, each term, the peak aft load and the peak total gimbal angle."""
    out = []
    for cond, tr in zip(opt.spec.conditions, traces):
        d = tr.as_dict()
        terms = index.breakdown(tr.t, {k: v[None, :] for k, v in d.items()})
        out.append({"condition": cond.name, "J": float(sum(v for _, v in terms)),
                    "load_penalty_kg": float(terms[0][1]), "gimbal_penalty_kg": float(terms[1][1]),
                    "deviation_penalty_kg": float(terms[2][1]), "rate_term_kg": float(terms[3][1]),
                    "Rr_peak_N": float(np.max(d["rr"]) * scales["rr"]),
                    "t_Rr_peak_s": float(tr.t[int(np.argmax(d["rr"]))]),
                    "gimbal_peak_deg": float(np.max(np.abs(d["dgt"])) * scales["dgt"] * RAD)})
    return out


def run(tape_path: Path, lookaheads: list[float], figures: Path | None, out: Path, con: Console) -> dict:
    from hybridsim.optimize.schedule import ScheduleOptimizer
    from hybridsim.optimize.spec import load_spec
    from hybridsim.tape.runtape import load_tape
    tape = load_tape(tape_path)
    scales = _scales(tape)
    results = []
    baseline = None
    keep = None
    with Progress(console=con, transient=True) as bar:
        task = bar.add_task("look-ahead optimisations", total=len(lookaheads))
        for T in lookaheads:
            spec = load_spec(tape)
            spec.lookahead = float(T)
            opt = ScheduleOptimizer(tape, spec)
            if baseline is None:
                bJ, btr = opt.whole_runs(opt.baseline())
                baseline = summarise(opt, opt.ev.index, btr, scales)
                base_traces = btr
            res = opt.run()
            unit = spec.schedules[0].table_scale
            results.append({"lookahead_s": float(T), "update_s": spec.update,
                            "conditions": summarise(opt, opt.ev.index, res.traces, scales),
                            "ke_break_points": {"t": res.times.tolist(),
                                                "ke": (res.values[:, 0] / unit).tolist()},
                            "runs": opt.ev.evaluations})
            if keep is None or abs(T - load_spec(tape).lookahead) < 1e-9:
                keep = (T, res, unit)
            bar.advance(task)
    doc = {"tape": str(tape_path), "baseline": baseline, "optimised": results}
    lines = ["| look-ahead T | wind | load penalty baseline → optimum (kg) | reduction (kg) | "
             "peak R_r baseline → optimum (N) | peak gimbal baseline → optimum (°) | J baseline → optimum | "
             "runs |", "|---|---|---|---|---|---|---|---|"]
    for r in results:
        for b, o in zip(baseline, r["conditions"]):
            lines.append(f"| {r['lookahead_s']:g} s | {o['condition']} | {b['load_penalty_kg']:.0f} → "
                         f"{o['load_penalty_kg']:.0f} | {b['load_penalty_kg'] - o['load_penalty_kg']:.0f} | "
                         f"{b['Rr_peak_N']:.3g} → {o['Rr_peak_N']:.3g} | {b['gimbal_peak_deg']:.2f} → "
                         f"{o['gimbal_peak_deg']:.2f} | {b['J']:.0f} → {o['J']:.0f} | {r['runs']} |")
        worst_b = max(b["J"] for b in baseline)
        worst_o = max(o["J"] for o in r["conditions"])
        lines.append(f"| {r['lookahead_s']:g} s | **worst (minimax)** | | | | | **{worst_b:.0f} → {worst_o:.0f}** "
                     f"(−{worst_b - worst_o:.0f}) | |")
    table = "\n".join(lines) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    from hybridsim.report.files import write_json, write_text
    write_text(out / "lookahead.md", table)
    write_json(out / "lookahead.json", doc)
    con.print(table, markup=False, highlight=False)
    if figures is not None and keep is not None:
        T, res, unit = keep
        for ci, cond in enumerate(load_spec(tape).conditions):
            name = "fig_6_1_1_wind_A.png" if ci == 0 else "fig_6_1_2_wind_B.png" if ci == 1 else f"fig_{ci}.png"
            figure(figures / name, cond.name, T, res, unit, base_traces[ci], res.traces[ci], scales,
                   tape.run.interrupt)
        con.print(f"figures written to {figures}")
    return doc


def figure(path: Path, cond: str, T: float, res, unit: float, base, best, scales: dict, interrupt: float):
    """Seed Figs. 6.1-1/6.1-2: ke(t), the aft interface load, the gimbal angle, alpha, theta, the
    elevon: baseline (constant gains, ke = 0) against the optimised blending."""
    from hybridsim.report.plots import pyplot, save_figure
    plt = pyplot()
    b, o = base.as_dict(), best.as_dict()
    fig, axes = plt.subplots(6, 1, sharex=True, figsize=(8.5, 11))
    t_int = np.arange(len(res.dac_values) + 1) * interrupt
    ke = res.dac_values[:, 0] / unit
    axes[0].step(t_int, np.append(ke, ke[-1]), where="post", color="tab:blue", lw=1.0, label="optimum (DAC)")
    axes[0].plot(res.times, res.values[:, 0] / unit, "o", color="tab:blue", ms=3, label="break points")
    axes[0].axhline(0.0, color="tab:red", ls="--", lw=1.0, label="baseline ke = 0")
    axes[0].set_ylabel("ke")
    pens = [("R_r [MN]", lambda d: d["rr"] * scales["rr"] / 1e6, [0.4]),
            ("gimbal δT [°]", lambda d: -d["dgt"] * scales["dgt"] * RAD, [-7.0, 7.0]),
            ("α [°]", lambda d: -d["nal"] * scales["nal"] * RAD, []),
            ("θ [°]", lambda d: d["th"] * scales["th"] * RAD, []),
            ("elevon δe [°]", lambda d: d["dei"] * scales["dei"] * RAD, [])]
    for ax, (label, f, lines) in zip(axes[1:], pens):
        ax.plot(base.t, f(b), color="tab:red", ls="--", lw=1.0, label="baseline")
        ax.plot(best.t, f(o), color="tab:blue", lw=1.0, label="optimum")
        for y in lines:
            ax.axhline(y, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel(label, fontsize=8)
    for ax in axes:
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7, loc="upper left")
    axes[1].legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("flight time [s]")
    fig.suptitle(f"Ascent pitch plane, {cond} (stand-in data): constant-gain TVC (a0 = 1.5, a1 = 0.5 s, ke = 0)\n"
                 f"vs optimised elevon blending ke(t) (Δt = 5 s, T = {T:g} s, minimax over both winds)",
                 fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tape", default=str(HERE / "built" / "ascent.yaml"))
    p.add_argument("--lookahead", type=float, nargs="+", default=[5.0, 10.0, 15.0, 20.0])
    p.add_argument("--figures", help="write the Fig. 6.1-1/6.1-2 plots here")
    p.add_argument("--out", default="out/ascent")
    a = p.parse_args(argv)
    from hybridsim.report.terminal import console
    con = console()     # text as written: no markup or emoji in messages
    from hybridsim.errors import HybridsimError
    try:
        run(Path(a.tape), a.lookahead, Path(a.figures) if a.figures else None, Path(a.out), con)
    except HybridsimError as e:
        con.print(f"error: {e}", highlight=False)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
