"""Every bad patchboard or tape gets one clear error (file, place, what was expected) and
exit code 2 — never a traceback."""
from __future__ import annotations

from pathlib import Path

import pytest

from conftest import GOOD_PATCH as GOOD, cli_error
from hybridsim.errors import AlgebraicLoopError, PatchError, PotRangeError
from hybridsim.machine import load_patchboard

CASES = {
    "unknown type": (GOOD.replace("type: inverter", "type: invertor"), "unknown type 'invertor'", 5,
                     "did you mean 'inverter'"),
    "unknown source": (GOOD.replace("input: x}", "input: xx}"), "unknown source 'xx'", 6, "did you mean 'x'"),
    "bad gain": (GOOD.replace("inputs: [k]", "inputs: [{from: k, gain: 5}]"), "gain 5", 4, "1 or 10"),
    "pot above one": (GOOD.replace("setting: 0.5", "setting: 1.5"), "outside 0..1", 6, "gain 10"),
    "negative pot": (GOOD.replace("setting: 0.5", "setting: -0.1"), "outside 0..1", 6, "0 ≤ setting ≤ 1"),
    "duplicate id": (GOOD + "  - {id: k, type: pot, setting: 0.1, input: v}\n", "duplicate id 'k'", 7,
                     "unique"),
    "unconnected input": (GOOD.replace(", input: x}", "}"), "'input' input unconnected", 6, "input: ID"),
    "no summing inputs": (GOOD.replace("inputs: [k]", "inputs: []"), "no inputs", 4, "at least 1"),
    "unknown key": (GOOD.replace("ic: 0.5,", "ic: 0.5, icc: 1,"), "unknown key 'icc'", 3, "one of"),
    "yaml syntax": (GOOD.replace("{id: v,", "{id: v"), "not valid YAML", None, "well-formed YAML"),
    "rate not on machine": (GOOD.replace("ic: 0.5,", "ic: 0.5, rate: 3,"), "rate 3", 3, "1, 10, 100, 1000"),
}


def _write(tmp_path: Path, text: str, name: str = "p.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_patchboard_gives_one_clear_error(case, tmp_path, capsys):
    text, message, line, expected = CASES[case]
    f = _write(tmp_path, text)
    flat = cli_error(["patch", str(f)], capsys)
    assert message in flat, flat
    assert expected in flat, flat
    assert f.name in flat
    if line:
        assert f"line {line}" in flat, flat


def test_algebraic_loop_is_named(tmp_path):
    text = GOOD + ("  - {id: s1, type: summer, inputs: [x, s3]}\n"
                   "  - {id: s2, type: summer, inputs: [s1]}\n"
                   "  - {id: s3, type: pot, setting: 0.5, input: s2}\n")
    with pytest.raises(AlgebraicLoopError) as e:
        load_patchboard(_write(tmp_path, text))
    msg = str(e.value)
    assert "s1 -> s2 -> s3 -> s1" in msg
    assert "line 7" in msg


def test_loop_through_integrator_is_fine(tmp_path):
    patch = load_patchboard(_write(tmp_path, GOOD))
    assert patch.order.index("v") < patch.order.index("nv")
    assert patch.order.index("x") < patch.order.index("k")


def test_errors_subclass_builtins():
    assert issubclass(PatchError, ValueError)
    assert issubclass(PotRangeError, ValueError)


TAPE = """\
runtape: 1
patchboard: p.yaml
run: {length: 1.0, step: 0.01, interrupt: 0.1}
"""

TAPE_CASES = {
    "missing patchboard": (TAPE.replace("p.yaml", "nope.yaml"), "patchboard 'nope.yaml' not found"),
    "interrupt not whole steps": (TAPE.replace("interrupt: 0.1", "interrupt: 0.015"), "not a whole number of steps"),
    "length not whole intervals": (TAPE.replace("length: 1.0", "length: 1.05"), "not a whole number of update intervals"),
    "unknown section": (TAPE + "pots: {k: 0.5}\nfoo: 1\n", "unknown section 'foo'"),
    "pot not in patch": (TAPE + "pots: {kk: 0.5}\n", "'kk' in 'pots' is not a pot"),
    "pot in tape above one": (TAPE + "pots: {k: 2.5}\n", "use input gain 10"),
    "unknown method": (TAPE.replace("interrupt: 0.1", "interrupt: 0.1, method: rk5"), "unknown method 'rk5'"),
    "record unknown": (TAPE.replace("interrupt: 0.1", "interrupt: 0.1, record: [q]"), "unknown component 'q'"),
    "dac table short": (TAPE + "dacs: {k: {time: [0], values: [1]}}\n", "is not a DAC of the patch"),
    "missing run": ("runtape: 1\npatchboard: p.yaml\n", "missing key 'run'"),
    "step not number": (TAPE.replace("step: 0.01", "step: fast"), "'step' is 'fast'"),
}


@pytest.mark.parametrize("case", sorted(TAPE_CASES))
def test_bad_tape_gives_one_clear_error(case, tmp_path, capsys):
    _write(tmp_path, GOOD)
    text, message = TAPE_CASES[case]
    tape = _write(tmp_path, text, "tape.yaml")
    err = cli_error(["run", str(tape), "--out", str(tmp_path / "out")], capsys)
    assert message in err, err
    assert "tape.yaml" in err or "p.yaml" in err


DAC_PATCH = """\
patchboard: d
components:
  - {id: d, type: dac}
  - {id: x, type: integrator, inputs: [d]}
"""


@pytest.mark.parametrize("table,message", [
    ("{time: [0, 0.5], values: [0.1, 0.2]}", "covers t = 0…0.5 s but the run needs 0…0.9 s"),
    ("{time: [0, 0.5, 0.4], values: [0.1, 0.2, 0.3]}", "not increasing"),
    ("{time: [0, 1], values: [0.1]}", "has 2 times but 1 values"),
    ("{csv: t.csv, column: c}", "column 'c' (table of 'd') missing"),
    ("{csv: missing.csv, column: c}", "'missing.csv' not found"),
    ("{csv: gap.csv, column: c}", "'' in column 'c' is not a number"),
])
def test_bad_dac_tables(tmp_path, capsys, table, message):
    _write(tmp_path, DAC_PATCH)
    (tmp_path / "t.csv").write_text("t,b\n0,1\n1,2\n")
    (tmp_path / "gap.csv").write_text("t,c\n0,1\n0.5,\n1,2\n")
    tape = _write(tmp_path, TAPE + f"dacs:\n  d: {table}\n", "tape.yaml")
    err = cli_error(["run", str(tape), "--out", str(tmp_path / "out")], capsys)
    assert message in err, err


def test_numbers_yaml_leaves_as_strings_are_numbers(tmp_path):
    """YAML 1.1 reads '1e-3' (no dot) as a string; a tape may still write it."""
    from hybridsim.tape import load_tape
    _write(tmp_path, GOOD)
    tape = load_tape(_write(tmp_path, TAPE.replace("step: 0.01", "step: 1e-2"), "tape.yaml"))
    assert tape.run.step == 0.01


def test_check_of_a_tape_without_checks_says_so(capsys):
    from conftest import RUNTAPES
    err = cli_error(["check", str(RUNTAPES / "harmonic.yaml")], capsys)
    assert "no static-check values" in err and "hybridsim tape build" in err


def test_pot_listing_flags_a_dac_table_beyond_full_scale(tmp_path):
    from hybridsim.digital.console import analog_from_tape
    from hybridsim.tape.pot_listing import pot_listing
    from hybridsim.tape import load_tape
    _write(tmp_path, DAC_PATCH)
    tape = load_tape(_write(tmp_path, TAPE + "dacs:\n  d: {time: [0, 1], values: [0.5, 3.0], scale: 0.5}\n",
                            "tape.yaml"))
    row = next(r for r in pot_listing(tape, analog_from_tape(tape)) if r["id"] == "d")
    assert row["flag"] == "clips" and "use input gain 10" in row["advice"]
    assert row["feeds"] == "x" and row["gain"] == 1.0
