"""The console's complement (how many elements of each type it has) and the options of
automatic patching; counting a patch against them.

The default complement is that of a large 1970s hybrid installation (chosen, plausible
for a two-console EAI 8800 / AD-4 class machine, not any one machine's inventory):

=============  =====  ===========================================
pool           count  element types
=============  =====  ===========================================
integrators    100    integrator
summers        150    summer, inverter
pots           300    pot
multipliers     40    multiplier, divider, sqrt (quarter-square units)
dfgs            24    dfg
dacs            64    dac (multiplying DACs, written by the digital side)
limiters        40    limiter, deadband, abs, sign, min, max (diode networks)
comparators     32    comparator
relays          32    relay, switch (logic-driven switches)
references       4    reference (±1 MU supplies)
functions       24    function (sources of a function of time)
delays           8    delay (transport delays: the valve dead times)
=============  =====  ===========================================

A problem's ``machine:`` section overrides any of these counts.  Options
(``autopatch:``): ``dfg_accuracy`` (MU, default 1e-4), ``dac_bits`` (default the
machine's 16), ``pot_resolution`` (default the servo-set pots' 1e-4; 0 for exact pots),
``margin`` (headroom on estimated scales, default the scaling's 1.2), ``locate`` (true:
relays and comparators locate their switching instant inside the step instead of
switching on the step boundary; default false, the machine's sampled logic),
``positive`` (states and scaled defines whose element must make them at + sign — the
signals a recorder or a performance index reads by name — even where the other sign
would save an inverter), ``adjustable`` (constants whose pots stay pots: a term over
one is patched even where the constant is 0, and never replaced by a plain wire where
its setting is exactly 1 — selectors and what-ifs that change a setting, not the wiring).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ...errors import AutopatchError
from ...yamlio import as_number
from ..problem import Problem

DEFAULT_MACHINE: dict[str, int] = {
    "integrators": 100, "summers": 150, "pots": 300, "multipliers": 40, "dfgs": 24, "dacs": 64,
    "limiters": 40, "comparators": 32, "relays": 32, "references": 4, "functions": 24, "delays": 8,
}
POOL_OF: dict[str, str] = {
    "integrator": "integrators", "summer": "summers", "inverter": "summers", "pot": "pots",
    "multiplier": "multipliers", "divider": "multipliers", "sqrt": "multipliers", "dfg": "dfgs",
    "dac": "dacs", "limiter": "limiters", "deadband": "limiters", "comparator": "comparators",
    "relay": "relays", "switch": "relays", "reference": "references", "abs": "limiters", "sign": "limiters",
    "min": "limiters", "max": "limiters", "function": "functions", "delay": "delays",
}
MAX_COUNT = 100000


@dataclass
class Options:
    dfg_accuracy: float = 1e-4
    locate: bool = False
    dac_bits: int | None = None
    pot_resolution: float | None = None
    margin: float = 1.2
    positive: tuple[str, ...] = ()
    adjustable: tuple[str, ...] = ()


def machine_of(problem: Problem) -> dict[str, int]:
    """The complement: the defaults with the problem's ``machine:`` counts."""
    node = problem.machine
    out = dict(DEFAULT_MACHINE)
    for key, v in node.items():
        if key not in DEFAULT_MACHINE:
            raise node.error(key, f"unknown element pool '{key}' in 'machine'",
                             "one of " + ", ".join(DEFAULT_MACHINE), AutopatchError)
        x = as_number(v)
        if x is None or not math.isfinite(x) or x != int(x) or not 0 <= x <= MAX_COUNT:
            raise node.error(key, f"machine count '{key}' is {v!r}",
                             f"a whole number from 0 to {MAX_COUNT}", AutopatchError)
        out[key] = int(x)
    return out


def options_of(problem: Problem) -> Options:
    node = problem.autopatch
    allowed = {"dfg_accuracy", "dac_bits", "pot_resolution", "margin", "locate", "positive", "adjustable"}
    node.unknown_keys(allowed, "the 'autopatch' section")
    opt = Options(margin=_number(problem.scaling, "margin", 1.2, 1.0, 100.0, "a number ≥ 1"))
    opt.dfg_accuracy = _number(node, "dfg_accuracy", opt.dfg_accuracy, 1e-9, 0.1,
                               "an accuracy in MU from 1e-9 to 0.1")
    if "dac_bits" in node:
        opt.dac_bits = int(_number(node, "dac_bits", 16, 2, 32, "a whole number of bits from 2 to 32",
                                   whole=True))
    if "locate" in node:
        if not isinstance(node["locate"], bool):
            raise node.error("locate", f"'locate' is {node['locate']!r}", "true or false", AutopatchError)
        opt.locate = node["locate"]
    if "positive" in node:
        names = node["positive"]
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise node.error("positive", f"'positive' is {names!r}",
                             "a list of state names and scaled defines", AutopatchError)
        for x in names:
            if x not in problem.states and x not in problem.define_max:
                raise node.error("positive", f"'{x}' in 'positive' is not a state or a define with a 'max'",
                                 "names of states, or of defines written {expr: ..., max: ...}", AutopatchError)
        opt.positive = tuple(names)
    if "adjustable" in node:
        names = node["adjustable"]
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise node.error("adjustable", f"'adjustable' is {names!r}", "a list of constant names",
                             AutopatchError)
        for x in names:
            if x not in problem.constants:
                raise node.error("adjustable", f"'{x}' in 'adjustable' is not a constant of the problem",
                                 "names of constants", AutopatchError)
        opt.adjustable = tuple(names)
    if "pot_resolution" in node:
        opt.pot_resolution = _number(node, "pot_resolution", 1e-4, 0.0, 0.1, "a pot step from 0 to 0.1")
    return opt


def _number(node, key: str, default: float, lo: float, hi: float, expected: str, whole: bool = False) -> float:
    if key not in node:
        return default
    v = node[key]
    x = as_number(v)
    if x is None or not math.isfinite(x) or not lo <= x <= hi or (whole and x != int(x)):
        raise node.error(key, f"'{key}' is {v!r}", expected, AutopatchError)
    return float(x)


def count_components(components: list[dict[str, Any]]) -> dict[str, int]:
    """Elements of each type in a patch (as component mappings)."""
    out: dict[str, int] = {}
    for c in components:
        out[c["type"]] = out.get(c["type"], 0) + 1
    return out


def check_fits(counts: dict[str, int], machine: dict[str, int], problem: Problem) -> None:
    """Raise naming every pool that ran out, and by how much."""
    used: dict[str, int] = {}
    for kind, n in counts.items():
        pool = POOL_OF[kind]
        used[pool] = used.get(pool, 0) + n
    short = [(pool, n, machine[pool]) for pool, n in used.items() if n > machine[pool]]
    if short:
        parts = [f"{pool}: needs {n}, the machine has {have} ({n - have} short)" for pool, n, have in short]
        raise AutopatchError("the patch does not fit the machine: " + "; ".join(parts), file=problem.file,
                             place=problem.machine.where() if problem.machine and hasattr(problem.machine, "where")
                             and problem.machine.line else None,
                             expected="a larger 'machine:' complement or a smaller problem")
