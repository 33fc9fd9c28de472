"""Bad input to the new elements: one clear error naming the file, the line and what was
expected (exit 2, no traceback) — missing keys, wrong types, NaN, huge numbers."""
from __future__ import annotations

from pathlib import Path

import pytest

from conftest import GOOD_PATCH as GOOD, cli_error


def _fn(extra: str) -> str:
    return GOOD + "  - {id: f, type: function, " + extra + "}\n"


CASES = {
    "function without expr or table": (_fn("scale: 1"), "neither 'expr' nor 'table'", "expr:"),
    "expr not text": (_fn("expr: [1, 2]"), "'expr' of function 'f' is [1, 2]", "an expression of t"),
    "expr unknown name": (_fn("expr: \"sin(x)\""), "unknown name 'x'", "an expression of t"),
    "expr does not parse": (_fn("expr: \"sin(t\""), "does not parse", "an expression of t"),
    "expr with memory": (_fn("expr: \"relay(t, 0.1)\""), "not available in a function source", "step"),
    "expr table without table": (_fn("expr: \"table(t)\""), "table() takes a table name", "an expression of t"),
    "scale zero": (_fn("expr: t, scale: 0"), "'scale' of 'f' is 0", "a positive number"),
    "scale nan": (_fn("expr: t, scale: .nan"), "'scale' of 'f' is nan", "a finite number"),
    "scale huge": (_fn("expr: t, scale: 1.0e+400"), "'scale' of 'f' is inf", "a finite number"),
    "scale text": (_fn("expr: t, scale: big"), "'scale' of 'f' is 'big'", "a finite number"),
    "table not a mapping": (_fn("table: [1, 2]"), "'table' of function 'f' is [1, 2]", "{time: [...]"),
    "table mixed": (_fn("table: {time: [0, 1], values: [0, 1], csv: a.csv}"), "has key 'csv'",
                    "either time: and values:"),
    "table lengths": (_fn("table: {time: [0, 1, 2], values: [0, 1]}"), "3 times and 2 values",
                      "as many values as times"),
    "table values not numbers": (_fn("table: {time: [0, 1], values: [0, a]}"), "table 'values' of function",
                                 "a list of numbers"),
    "table nan": (_fn("table: {time: [0, 1], values: [0, .nan]}"), "non-finite entry", "finite numbers"),
    "table huge": (_fn("table: {time: [0, 1], values: [0, 1.0e+400]}"), "non-finite entry", "finite numbers"),
    "table times not increasing": (_fn("table: {time: [0, 0], values: [0, 1]}"), "not increasing",
                                   "strictly increasing times"),
    "table csv missing": (_fn("table: {csv: nope.csv, column: u, time_column: t}"), "not found: nope.csv",
                          "an existing CSV file"),
    "table csv no column name": (_fn("table: {csv: nope.csv, time_column: t}"), "needs 'column'",
                                 "column name"),
    "interpolation unknown": (_fn("table: {time: [0, 1], values: [0, 1]}, interpolation: spline"),
                              "'interpolation' of function 'f' is 'spline'", "linear or cubic"),
    "interpolation without table": (_fn("expr: t, interpolation: cubic"), "has 'interpolation' but no 'table'",
                                    "a table"),
    "dac hold unknown": (GOOD + "  - {id: d, type: dac, hold: ramp}\n", "'hold' of DAC 'd' is 'ramp'",
                         "stair (zero-order hold) or linear"),
    "locate not boolean": (GOOD + "  - {id: c, type: comparator, inputs: [x], locate: 1}\n",
                           "'locate' of 'c' is 1", "true or false"),
    "locate on a summer": (GOOD + "  - {id: s, type: summer, inputs: [x], locate: true}\n",
                           "unknown key 'locate'", "one of"),
    "load without load_value": (GOOD.replace("inputs: [k]}", "inputs: [k], load: x}"),
                                "has 'load' but no 'load_value'", "load_value: ID"),
    "load_value without load": (GOOD.replace("inputs: [k]}", "inputs: [k], load_value: x}"),
                                "has 'load_value' but no 'load'", "load: ID"),
    "reset from unknown": (GOOD.replace("inputs: [k]}", "inputs: [k], reset: cmpp}"),
                           "unknown source 'cmpp'", "the id of a patched component"),
    "monostable without width": (GOOD + "  - {id: m, type: monostable, input: x}\n", "needs 'width'",
                                 "width: a number"),
    "monostable width zero": (GOOD + "  - {id: m, type: monostable, input: x, width: 0}\n",
                              "width must be positive", "width > 0"),
    "monostable width nan": (GOOD + "  - {id: m, type: monostable, input: x, width: .nan}\n",
                             "'width' of 'm' is nan", "a finite number"),
    "flipflop ic": (GOOD + "  - {id: q, type: flipflop, set: x, reset: v, ic: 0.5}\n", "flipflop 'q' ic 0.5",
                    "0 or 1"),
    "flipflop unconnected": (GOOD + "  - {id: q, type: flipflop, set: x}\n", "'reset' input unconnected",
                             "reset: ID"),
    "edge rising": (GOOD + "  - {id: e, type: edge, input: x, rising: 2}\n", "edge 'e' rising 2", "0 or 1"),
    "and unconnected": (GOOD + "  - {id: a, type: and, a: x}\n", "'b' input unconnected", "b: ID"),
    "abs gain": (GOOD + "  - {id: a, type: abs, input: {from: x, gain: 10}}\n", "has no gain setting",
                 "no 'gain'"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_new_element_gives_one_clear_error(case, tmp_path: Path, capsys):
    text, message, expected = CASES[case]
    f = tmp_path / "p.yaml"
    f.write_text(text, encoding="utf-8")
    flat = cli_error(["patch", str(f)], capsys)
    assert message in flat, flat
    assert expected in flat, flat
    assert "p.yaml" in flat
    line = 4 if "load" in case or "reset" in case else 7
    assert f"line {line}" in flat, flat


@pytest.mark.parametrize("csv, message, where", [
    ("time,u\n0,0\n1,0.5\n", "has no column 'w'", "line 1"),
    ("time,w\n0,0\n1,x\n", "row 3 is not numeric", "data row 3"),
    ("time,w\n0,0\n", "1 times and 1 values", "the table's columns"),
])
def test_bad_function_csv(tmp_path: Path, capsys, csv, message, where):
    (tmp_path / "tab.csv").write_text(csv, encoding="utf-8")
    f = tmp_path / "p.yaml"
    f.write_text(_fn("table: {csv: tab.csv, column: w, time_column: time}"), encoding="utf-8")
    flat = cli_error(["patch", str(f)], capsys)
    assert message in flat and "tab.csv" in flat and where in flat, flat


def test_linear_hold_dac_written_by_a_task_is_refused(tmp_path: Path, capsys):
    root = Path(__file__).resolve().parent.parent
    pb = (root / "patchboards" / "digital_attitude.yaml").read_text(encoding="utf-8")
    pb = pb.replace("  - id: djet\n    type: dac\n", "  - id: djet\n    type: dac\n    hold: linear\n")
    assert "hold: linear" in pb
    (tmp_path / "pb.yaml").write_text(pb, encoding="utf-8")
    tape = tmp_path / "t.yaml"
    tape.write_text("""\
runtape: 1
name: t
patchboard: pb.yaml
digital:
  tasks:
    - {program: pd_control, label: law, measure: adc_th, rate: adc_w, kp: 0.1, kd: 0.7, output: djet}
run: {length: 1.0, step: 0.01, interrupt: 0.1}
""", encoding="utf-8")
    flat = cli_error(["run", str(tape), "--out", str(tmp_path / "o"), "--quiet"], capsys)
    assert "hold: linear but is written by a digital task" in flat and "t.yaml" in flat, flat
