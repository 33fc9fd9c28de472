"""The static check (seed 5.3/5.4): at the check ICs, every amplifier output and
every integrator input (its derivative) measured on the emulated patch — with pot
resolution and DAC bits — against the values the tape builder computed from the
equations under the same scaling.  Differences beyond tolerance are flagged; so
are overloads.

Faults can be injected (``hybridsim check --fault …``) to see them caught:

``gain:ID:N=G``    input N (1-based) of summing element ID gets gain G
``sign:ID:N``      input N of ID is fed through an extra inverter (a sign error)
``wire:ID:N=SRC``  input N (or port name) of ID is wired from SRC instead
``pot:ID=K``       pot ID is set to K instead of its tape setting
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from ..machine.patchboard import patch_from_mapping
from ..yamlio import as_number, load_yaml, read_number
from ..report.terminal import cell


@dataclass
class StaticRow:
    id: str
    kind: str
    quantity: str          # output | derivative
    expected: float
    measured: float
    limit: float
    flag: str = "ok"       # ok | FAULT | overload

    @property
    def difference(self) -> float:
        return self.measured - self.expected


@dataclass
class StaticReport:
    rows: list[StaticRow] = field(default_factory=list)
    overloads: list[str] = field(default_factory=list)
    tolerance: float = 1e-3

    @property
    def failures(self) -> list[StaticRow]:
        return [r for r in self.rows if r.flag == "FAULT"]

    @property
    def failed_ids(self) -> list[str]:
        out = []
        for r in self.failures:
            if r.id not in out:
                out.append(r.id)
        return out

    @property
    def passed(self) -> bool:
        return not self.failures

    def as_dict(self) -> dict:
        return {"passed": self.passed, "tolerance": self.tolerance, "failed": self.failed_ids,
                "overloads": self.overloads,
                "rows": [{"id": r.id, "kind": r.kind, "quantity": r.quantity, "expected": r.expected,
                          "measured": r.measured, "difference": r.difference, "limit": r.limit,
                          "flag": r.flag} for r in self.rows]}


def _section(tape, name: str) -> dict:
    sec = tape.sections.get(name)
    if not sec:
        raise InputError(f"the tape has no '{name}' section", file=tape.file,
                         expected="a tape written by 'hybridsim tape build'")
    if not isinstance(sec, dict):
        raise InputError(f"'{name}' is {sec!r}", file=tape.file,
                         expected="a mapping (rebuild the tape with 'hybridsim tape build')")
    return sec


def _mapping(node, key: str, file: str) -> dict:
    """``node[key]`` as a mapping ({} when absent); anything else there is an error."""
    v = node.get(key, {}) if isinstance(node, dict) else {}
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise InputError(f"'{key}' is {v!r}", file=file,
                         place=node.where(key) if hasattr(node, "where") else None,
                         expected="a mapping (rebuild the tape with 'hybridsim tape build')")
    return v


def static_check(tape, console) -> StaticReport:
    """Run the static check on ``console`` (set up from ``tape``); leaves it reset at the tape ICs."""
    sec = _section(tape, "static_check")
    tol = read_number(sec, "tolerance", 1e-3, file=tape.file, positive=True)
    expected = _mapping(sec, "expected", tape.file)
    for iid in (ics := _mapping(sec, "ics", tape.file)):
        console.set_ic(iid, read_number(ics, iid, file=tape.file, what="static-check IC"))
    console.reset()
    for did in (dacs := _mapping(sec, "dacs", tape.file)):
        console.set_dac(did, read_number(dacs, did, file=tape.file, what="static-check DAC"))
    for sname in (states := _mapping(sec, "states", tape.file)):   # the problem's state at the check
        read_number(states, sname, file=tape.file, what="static-check state value")
    out, saved = _evaluate_at_rest(console)
    der = console.derivatives()
    for (cid, i), v in saved.items():      # the delays' reset values back
        console.p[i] = v
    rep = StaticReport(tolerance=tol)
    patch = console.patch
    for cid, row in expected.items():
        if cid not in patch.components:
            continue
        c = patch[cid]
        m = out[cid]
        row = _mapping(expected, cid, tape.file)
        r = StaticRow(cid, c.kind, "output", read_number(row, "output", file=tape.file), float(m), tol)
        if abs(r.difference) > tol:
            r.flag = "FAULT"
        rep.rows.append(r)
        if "derivative" in row and cid in der:
            d_lim = tol * console.p[console.layout.slot(cid, "rf")] * sum(w.gain for w in c.inputs)
            d = StaticRow(cid, c.kind, "derivative", read_number(row, "derivative", file=tape.file),
                          float(der[cid]), d_lim)
            if abs(d.difference) > d_lim:
                d.flag = "FAULT"
            rep.rows.append(d)
    for cid in patch.order:
        c = patch[cid]
        if c.type.watched and abs(out[cid]) > console.threshold:
            rep.overloads.append(cid)
            if cid not in expected:
                rep.rows.append(StaticRow(cid, c.kind, "output", float("nan"), float(out[cid]), tol,
                                          "overload"))
    for iid, v in tape.ics.items():
        console.set_ic(iid, v)
    console.reset()
    return rep


def _evaluate_at_rest(console) -> tuple[dict[str, float], dict[tuple[str, int], float]]:
    """Every output at the check ICs, with each transport delay *at rest* — its line full of
    its input's present value, as the equations' ``delay()`` has it without a history — rather
    than at its reset value: a delay's wiring is checked like any element's.  Returns the
    outputs and the delays' reset values (parameter slot → value) to restore."""
    delays = console.patch.of_kind("delay")
    out = console.evaluate()
    slots = {c.id: console.layout.slot(c.id, "initial") for c in delays}
    saved = {(cid, i): float(console.p[i]) for cid, i in slots.items()}
    for _ in range(len(delays)):          # a delay of a delay settles in as many passes
        for c in delays:
            console.p[slots[c.id]] = out[c.ports["input"].source]
        out = console.evaluate()
    return out, saved


# ------------------------------------------------------------------------ faults
def parse_fault(spec: str) -> tuple[str, str, str | None, str | None]:
    """``kind:ID[:N][=VALUE]`` → (kind, id, n, value)."""
    kind, _, rest = spec.partition(":")
    if kind not in ("gain", "sign", "wire", "pot") or not rest:
        raise InputError(f"fault '{spec}'", place="--fault",
                         expected="gain:ID:N=G, sign:ID:N, wire:ID:N=SRC or pot:ID=K")
    rest, _, value = rest.partition("=")
    cid, _, n = rest.partition(":")
    if kind in ("gain", "pot") and value:
        _fault_number(spec, value, kind)
    return kind, cid, n or None, value or None


def _fault_number(spec: str, value: str, kind: str) -> float:
    """The number after '=' of a gain or pot fault: finite, and a pot's within 0..1."""
    v = as_number(value)
    if v is None or not math.isfinite(v) or (kind == "pot" and not 0.0 <= v <= 1.0):
        raise InputError(f"fault '{spec}': '{value}' is not a usable {kind} value", place="--fault",
                         expected="a pot setting 0..1 (pot:ID=K)" if kind == "pot"
                         else "a finite gain (gain:ID:N=G)")
    return v


def apply_faults(tape, specs: list[str]) -> list[str]:
    """Change the tape's patch or pot settings as the fault specs say; returns descriptions."""
    if not specs:
        return []
    data = load_yaml(tape.patch.file, "patchboard")
    data = copy.deepcopy(data)
    comps = {c.get("id"): c for c in data.get("components") or [] if isinstance(c, dict)}
    done = []
    changed_patch = False
    for spec in specs:
        kind, cid, n, value = parse_fault(spec)
        if cid not in comps:
            raise InputError(f"fault '{spec}': no component '{cid}'", place="--fault",
                             expected="an id of the patch")
        comp = comps[cid]
        if kind == "pot":
            if value is None:
                raise InputError(f"fault '{spec}' needs =K", place="--fault", expected="pot:ID=K")
            tape.pots[cid] = _fault_number(spec, value, kind)
            done.append(f"pot '{cid}' set to {tape.pots[cid]:g}")
            continue
        if n is None:
            raise InputError(f"fault '{spec}' needs the input number", place="--fault",
                             expected=f"{kind}:ID:N")
        changed_patch = True
        if n.isdigit():
            inputs = comp.get("inputs")
            if isinstance(inputs, (str, dict)):
                inputs = [inputs]
            inputs = [w if isinstance(w, dict) else {"from": w, "gain": 1} for w in (inputs or [])]
            i = int(n) - 1
            if not 0 <= i < len(inputs):
                raise InputError(f"fault '{spec}': '{cid}' has {len(inputs)} inputs", place="--fault")
            wire = dict(inputs[i])
            if kind == "gain":
                wire["gain"] = _fault_number(spec, value, kind) if value else 10.0
            elif kind == "wire":
                wire["from"] = value
            else:
                inv = f"fault_inv_{cid}_{n}"
                data["components"].append({"id": inv, "type": "inverter", "inputs": [wire["from"]]})
                wire["from"] = inv
            inputs[i] = wire
            comp["inputs"] = inputs
        else:
            if n not in comp:
                raise InputError(f"fault '{spec}': '{cid}' has no port '{n}'", place="--fault")
            if kind == "wire":
                comp[n] = value
            elif kind == "sign":
                inv = f"fault_inv_{cid}_{n}"
                data["components"].append({"id": inv, "type": "inverter", "inputs": [comp[n]]})
                comp[n] = inv
            else:
                raise InputError(f"fault '{spec}': a port has no gain", place="--fault")
        done.append(f"{kind} fault on '{cid}' input {n}" + (f" = {value}" if value else ""))
    if changed_patch:
        try:
            tape.patch = patch_from_mapping(_plain(data), tape.patch.file)
        except InputError as exc:   # the patch was wired before the faults: name them, not 'line 0'
            raise InputError(f"the faulted patch cannot be wired: {exc.message}", file="the command line",
                             place="--fault " + ", --fault ".join(specs), expected=exc.expected) from None
    tape.sections["faults_injected"] = list(tape.sections.get("faults_injected", [])) + done
    return done


def _plain(x):
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_plain(v) for v in x]
    return x


def static_table(rep: StaticReport, title: str = "static check"):
    from rich.table import Table
    tab = Table(title=title, title_justify="left")
    for col in ("id", "kind", "quantity", "expected", "measured", "difference", "limit", "flag"):
        tab.add_column(col, justify="left" if col in ("id", "kind", "quantity", "flag") else "right")
    for r in rep.rows:
        style = "" if r.flag == "ok" else "bold red"
        tab.add_row(r.id, r.kind, r.quantity, f"{r.expected:+.5f}", f"{r.measured:+.5f}",
                    f"{r.difference:+.2e}", f"{r.limit:.1e}", cell(r.flag, style))
    return tab


def tape_path_of(tape) -> Path:
    return Path(tape.file)
