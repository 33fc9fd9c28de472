"""Long work reports its stages (what the live status line of `hybridsim check` shows): the
kernel compile, the static check, the dynamic check's run; nobody is told outside the block,
and a terminal-less stderr gets no status line at all."""
from __future__ import annotations

import pytest

from hybridsim.checks.setup import setup_machine
from hybridsim.digital.console import analog_from_tape
from hybridsim.progress import reporting_stages, stage
from hybridsim.tape.runtape import load_tape

from conftest import RUNTAPES


def test_the_check_reports_its_stages_in_order(tmp_path):
    seen: list[str] = []
    tape = load_tape(RUNTAPES / "problems" / "built" / "damped.yaml")
    with reporting_stages(lambda text, done, total: seen.append(text)):
        rep = setup_machine(tape, analog_from_tape(tape), None, out_dir=tmp_path)
    assert rep.passed

    def at(prefix: str) -> int:
        hits = [i for i, s in enumerate(seen) if s.startswith(prefix)]
        assert hits, (prefix, seen)
        return hits[0]
    # every new kernel says when it compiles (or loads) each entry point, before it is used
    order = [at("setting the pots"), at("static check"), at("compiling the kernel: start (straight, 6 components"),
             at("dynamic check: setting up"), at("dynamic check: hybrid run of 100 interval(s), 10 s"),
             at("compiling the kernel: run_schedule"), at("dynamic check: comparing"),
             at("dynamic check: drawing"), at("writing the setup report")]
    assert order == sorted(order)
    n = len(seen)
    setup_machine(tape, analog_from_tape(tape), None)            # nobody listens: nothing recorded
    assert len(seen) == n


def test_stage_counts_reach_the_listener_and_blocks_nest():
    outer, inner = [], []
    with reporting_stages(lambda *a: outer.append(a)):
        stage("a")
        with reporting_stages(lambda *a: inner.append(a)):
            stage("b", 3, 10)
        stage("c", 1, 2)
    stage("d")
    assert outer == [("a", None, None), ("c", 1, 2)] and inner == [("b", 3, 10)]


def test_check_without_a_terminal_prints_no_status_line(tmp_path, capsys):
    from hybridsim.cli import main
    assert main(["check", str(RUNTAPES / "problems" / "built" / "damped.yaml"), "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "compiling" not in err and "\r" not in err and "\x1b" not in err


@pytest.mark.parametrize("tape, words", [
    ("optimize_damping.yaml", "rebuilding and checking the tape at the optimum"),
    ("optimize_schedule.yaml", "running the starting design; drawing the plots, rebuilding"),
])
def test_optimize_says_what_it_does_after_the_search_on_a_terminal_only(tmp_path, tape, words):
    """The plots and the rebuild and checks of the optimum take seconds after the bars (a
    gain schedule's starting design is run whole first): a terminal gets a status line for
    them, a plain (non-terminal) console nothing."""
    import io

    import hybridsim as hs
    from hybridsim.report.terminal import console
    shown = io.StringIO()
    hs.optimize(RUNTAPES / tape, out=tmp_path / "tty",
                report_to=console(file=shown, force_terminal=True, width=120), quiet=False)
    assert words in shown.getvalue()
    plain = io.StringIO()
    hs.optimize(RUNTAPES / tape, out=tmp_path / "plain", report_to=console(file=plain), quiet=False)
    assert words not in plain.getvalue() and "\x1b" not in plain.getvalue()
