"""Optimise, then verify (seed 000 §5.5, Fig. 5.5-1): the optimised run tape of a tape
built from a problem is *rebuilt from the problem at the optimum*, so that it carries
static-check expectations and a dynamic-check reference (the digital simulation of the
unscaled equations) valid there, and ``hybridsim check`` can verify the final design.

Each optimised pot must ``realise`` one constant of the problem (``realises: "c"``): the
setting is proportional to it, so the constant at the optimum is the old one times
dialled/old setting.  A scheduled DAC must realise a time-varying coefficient: the
schedule (MU at every interrupt, over the DAC's scale) becomes that coefficient's table,
and the dynamic check compares against a stairstep reference, as the DAC delivers it.
The scaling is held — the same maxima, signal scales, integrator rates and time scale β
as the tape — so the machine program is the one the optimiser ran, only its coefficients
move; a rebuilt pot setting that does not come out at the optimum's is refused.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..machine.patchboard import load_patchboard
from ..tape.problem import TimeTable, load_problem


@dataclass
class Verification:
    """The optimised tape rebuilt at the optimum, or why it could not be."""

    tape: Path | None = None
    files: list[Path] = field(default_factory=list)
    constants: dict[str, float] = field(default_factory=dict)      # problem constants at the optimum
    coefficients: list[str] = field(default_factory=list)          # coefficients replaced by schedules
    why_not: str = ""

    def as_dict(self) -> dict:
        return {"rebuilt": self.tape is not None, "tape": str(self.tape) if self.tape else None,
                "constants_at_optimum": self.constants, "scheduled_coefficients": self.coefficients,
                "why_not": self.why_not or None}


def verified_tape(tape, out: Path, pots: dict[str, float], schedules: dict[str, tuple[np.ndarray, np.ndarray]]
                  | None = None, table_scales: dict[str, float] | None = None) -> Verification:
    """Rebuild ``tape`` from its problem with the optimised ``pots`` (dialled settings) and
    ``schedules`` (DAC id → (update points, MU values)) and write it to ``out``."""
    from ..tape.build import build_problem_tape
    ver = Verification()
    rel = tape.sections.get("problem")
    if not rel:
        ver.why_not = "the tape was not built from a problem file: there are no equations to verify against"
        return ver
    problem = load_problem(tape.directory / rel)
    # the tape's own time scale (a tape built with --time-scale differs from its problem file's):
    # the held integrator rates are those of that β, and so must the rebuilt settings be
    problem.time_scale = float(tape.time_scale)
    if problem.patch_mode == "auto":   # the patch the tape was built with, as generated then
        problem.patchboard = Path(tape.patch.file)
    patch = load_patchboard(problem.patchboard)
    scaling = tape.sections.get("scaling") or {}
    # hold the tape's scaling: maxima, signal scales, integrator rates
    for s, info in (scaling.get("maxima") or {}).items():
        if s in problem.states:
            problem.states[s].max = float(info["max"])
    for sid, info in (scaling.get("signals") or {}).items():
        if sid in patch.components:
            patch.components[sid].notes["scale"] = float(info["scale"])
    for cid, rate in (scaling.get("rates") or {}).items():
        if cid in patch.components:
            patch.components[cid].params["rate"] = float(rate)
    problem.scaling = copy.copy(problem.scaling)
    problem.scaling["rates"] = "patch"
    for pid, dialled in pots.items():
        name = str(patch.components[pid].notes.get("realises", "")).strip()
        if name not in problem.constants:
            ver.why_not = (f"pot '{pid}' realises {name or 'nothing'!r}, not one constant of the problem: the "
                           f"optimum cannot be mapped back to the equations")
            return ver
        old = tape.pots.get(pid, tape.patch[pid].params["setting"])
        if not old:
            ver.why_not = f"pot '{pid}' was set to 0 on the tape: its constant cannot be scaled to the optimum"
            return ver
        problem.constants[name] = problem.constants[name] * float(dialled) / float(old)
        ver.constants[name] = problem.constants[name]
    interrupt = tape.run.interrupt or tape.run.length
    for did, (t, mu) in (schedules or {}).items():
        name = str(patch.components[did].notes.get("realises", "")).strip()
        if name not in problem.coefficients:
            ver.why_not = (f"DAC '{did}' realises {name or 'nothing'!r}, not a coefficient of the problem: the "
                           f"schedule cannot be mapped back to the equations")
            return ver
        scale = (table_scales or {}).get(did, 1.0)
        tt = np.append(np.asarray(t, float), tape.run.length)
        yy = np.append(np.asarray(mu, float), mu[-1]) / scale
        problem.coefficients[name] = TimeTable(name, tt, yy, "the optimised schedule")
        ver.coefficients.append(name)
    # the optimum is checked as the tape is: its value and time tolerances (the problem's, unless
    # the tape was edited since) go into the rebuilt tape's dynamic check
    problem.dynamic_check = copy.copy(problem.dynamic_check)
    tape_dyn = tape.sections.get("dynamic_check")
    for key in ("tolerance", "time_tolerance"):
        if isinstance(tape_dyn, dict) and key in tape_dyn:
            problem.dynamic_check[key] = tape_dyn[key]
    if schedules:
        # the DAC holds each value over its interval: so does the reference
        problem.dynamic_check["coefficients"] = "stairstep"
    problem.run = dict(problem.run, interrupt=interrupt)
    out = Path(out)

    def edit(t: dict) -> None:
        t["name"] = f"{tape.name} (optimised)"
        t["description"] = (f"the optimum of {Path(tape.file).name}, rebuilt from "
                            f"{Path(problem.file).name} with the scaling held: " +
                            ", ".join([f"{k} = {v:.10g}" for k, v in ver.constants.items()]
                                      + [f"{c}(t) = the optimised schedule" for c in ver.coefficients]))
        t.pop("optimize", None)
        t.pop("output", None)
        for pid, dialled in pots.items():
            t["pots"][pid] = float(dialled)
    res = build_problem_tape(problem, out, patch=patch, edit=edit,
                             header=f"# Written by hybridsim optimize from {tape.file}: the optimum, rebuilt "
                                    f"from the problem (checks valid at the optimum).\n")
    for pid, dialled in pots.items():
        got = res.scaling.settings[pid].setting
        if abs(got - dialled) > 1e-9 * max(1.0, abs(dialled)):
            for f in res.files:
                f.unlink(missing_ok=True)
            ver.why_not = (f"rebuilt pot '{pid}' comes out at {got:.10g}, not the optimum's {dialled:.10g} "
                           f"(the scaling moved)")
            return ver
    ver.tape, ver.files = res.tape_path, res.files
    return ver
