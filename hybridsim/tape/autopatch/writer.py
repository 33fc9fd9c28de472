"""The generated patch as an ordinary patchboard file: one component per line, grouped
by element type, readable and editable (the hand patches' style), written whole and
only when its text changed (a rebuild with nothing changed leaves it byte-identical)."""
from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from ...report.files import write_if_changed

_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")
_RESERVED = {"y", "n", "yes", "no", "true", "false", "on", "off", "null"}
GROUP_TITLES = {
    "integrator": "integrators (one per state)", "summer": "summers (sums needed as one signal)",
    "inverter": "inverters (where a sign is missing)", "multiplier": "multipliers", "divider": "dividers",
    "sqrt": "square roots", "dfg": "function generators (DFG)", "limiter": "limiters", "deadband": "dead-bands",
    "abs": "absolute values", "sign": "signs", "function": "functions of time",
    "relay": "relays", "delay": "transport delays", "comparator": "comparators", "switch": "switches", "reference": "references",
    "pot": "pots (settings come from the run tape)", "dac": "multiplying DACs (tables come from the run tape)",
}


def scalar(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        r = repr(v)
        mant, e, exp = r.partition("e")
        # YAML 1.1 (PyYAML) reads '1e-06' as a string: the mantissa needs a point
        return f"{mant}.0e{exp}" if e and "." not in mant else r
    if isinstance(v, str):
        return v if _PLAIN.match(v) and v.lower() not in _RESERVED else json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(scalar(e) for e in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {scalar(e)}" for k, e in v.items()) + "}"
    raise TypeError(type(v))  # pragma: no cover


def patch_text(name: str, header: list[str], components: list[dict[str, Any]]) -> str:
    lines = [f"# {h}" if h else "#" for h in header]
    lines.append(f"patchboard: {scalar(name)}")
    lines.append("components:")
    kind = None
    for c in components:
        if c["type"] != kind:
            kind = c["type"]
            lines.append(f"  # {GROUP_TITLES.get(kind, kind)}")
        lines.append(f"  - {scalar(c)}")
    return "\n".join(lines) + "\n"


def write_patch(path: Path, text: str) -> bool:
    """Write ``text`` to ``path`` whole; leave the file alone when it already says that.
    Returns True when the file was (re)written."""
    return write_if_changed(path, text)
