"""What-if overrides from the command line: ``hybridsim run TAPE --set kx=0.4``.

Each ``--set`` is applied to the tape's YAML mapping *before* the tape is checked,
so an override meets exactly the validation the tape itself does (a pot above 1, an
unknown component, a step that does not divide the interrupt …), and an error names
the ``--set`` it came from::

    --set kx=0.4             pot kx (a bare id is a pot; also pot.kx=0.4)
    --set ic.x=0.3           the IC of integrator x
    --set x.rate=10          a component parameter (the tape's params: section)
    --set run.step=5e-4      a key of the run: section (length, step, interrupt …)
    --set pace.time_scale=500, pace.mode=paced
    --set time_scale=100     a top-level setting of the tape

Values are read as YAML scalars (``0.4``, ``5e-4``, ``true``, ``rk4``).

``hybridsim tape build PROBLEM --set NAME=VALUE`` sets a *constant of the problem* instead
(:func:`apply_constant_sets`): the tape is built at that value, its checks with it.
"""
from __future__ import annotations

import math
from typing import Any, Iterable

from ..errors import InputError
from ..yamlio import Node, as_number, parse_yaml

#: First word of a dotted key → the tape section it addresses.
SECTIONS = {"ic": "ics", "ics": "ics", "pot": "pots", "pots": "pots", "run": "run", "pace": "pace",
            "params": "params"}
TOP_LEVEL = {"time_scale", "name", "output"}
SYNTAX = ("POT=VALUE, pot.ID=VALUE, ic.ID=VALUE, ID.PARAM=VALUE, run.KEY=VALUE, pace.KEY=VALUE "
          "or time_scale=VALUE")


def set_value(raw: str, text: str) -> Any:
    """The value of ``--set KEY=RAW`` read as YAML by the files' own reader (its limits: an
    integer no float holds, nesting beyond 100 levels, a value of 100 000 characters are an
    error naming the ``--set``); text that is not YAML (``a: b: c``) is that text."""
    try:
        return parse_yaml(raw, "the command line")
    except InputError as exc:
        if exc.message.startswith("not valid YAML"):
            return raw.strip()
        exc.place = f"--set {text}"
        raise


def parse_set(text: str) -> tuple[list[str], Any]:
    """``"ic.x=0.3"`` → (``["ics", "x"]``, 0.3): the path in the tape's mapping and the value."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    parts = key.split(".")
    if not sep or not raw.strip() or not all(p.strip() for p in parts):
        raise InputError(f"--set {text!r} is not an override", file="the command line",
                         place=f"--set {text}", expected=SYNTAX)
    value = set_value(raw, text)
    num = as_number(value)
    if num is not None and not isinstance(value, (bool, int)):   # 1 stays a whole number
        value = num
    if len(parts) == 1:
        return ([parts[0]] if parts[0] in TOP_LEVEL else ["pots", parts[0]]), value
    head = parts[0]
    if head in SECTIONS:
        path = [SECTIONS[head], *parts[1:]]
    elif len(parts) == 2:
        path = ["params", parts[0], parts[1]]
    else:
        raise InputError(f"--set {text!r}: '{key}' names no setting", file="the command line",
                         place=f"--set {text}", expected=SYNTAX)
    if path[0] in ("ics", "pots") and len(path) != 2 or path[0] in ("run", "pace") and len(path) != 2:
        raise InputError(f"--set {text!r}: '{key}' names no setting", file="the command line",
                         place=f"--set {text}", expected=SYNTAX)
    return path, value


def apply_overrides(data: Node, sets: Iterable[str]) -> list[str]:
    """Apply every ``--set`` to ``data`` in order (later ones win); returns them as applied.

    A key added or replaced by an override is marked so that an error about it names
    the override (``--set kx=4``) instead of a line of the file."""
    done = []
    for text in sets:
        path, value = parse_set(text)
        node = data
        for part in path[:-1]:
            child = node.get(part)
            if not isinstance(child, dict):
                child = Node()
                child.file, child.line, child.key_lines = node.file, node.line_of(part), {}
                node[part] = child
                node.set_by = {**getattr(node, "set_by", {}), part: f"--set {text}"}
            node = child
        node[path[-1]] = value
        node.set_by = {**getattr(node, "set_by", {}), path[-1]: f"--set {text}"}
        done.append(text)
    return done


def apply_constant_sets(data: Node, sets: Iterable[str]) -> list[str]:
    """``tape build PROBLEM --set NAME=VALUE``: replace constants of a problem file's
    mapping before it is read, so the tape is built (and its checks computed) at the new
    value.  Only existing constants, only finite numbers; an error names the ``--set``."""
    done = []
    consts = data.get("constants")
    for text in sets:
        key, sep, raw = text.partition("=")
        key = key.strip()
        if not sep or not key or not raw.strip():
            raise InputError(f"--set {text!r} is not a constant override", file="the command line",
                             place=f"--set {text}", expected="NAME=VALUE, NAME a constant of the problem")
        if not isinstance(consts, dict) or key not in consts:
            names = ", ".join(consts) if isinstance(consts, dict) else "none"
            raise InputError(f"--set {text!r}: '{key}' is not a constant of the problem", file="the command line",
                             place=f"--set {text}", expected=f"one of its constants ({names})")
        value = set_value(raw, text)
        num = as_number(value)
        if num is None or isinstance(value, bool) or not math.isfinite(num):
            raise InputError(f"--set {text!r}: {raw.strip()!r} is not a finite number", file="the command line",
                             place=f"--set {text}", expected="a finite number")
        consts[key] = float(num)
        consts.set_by = {**getattr(consts, "set_by", {}), key: f"--set {text}"}
        done.append(text)
    return done
