"""Bad input found by mutating the example inputs the README names from the command line
(sweep specs, operating points, phase-plane and trim files, --set / --vary / --check-step /
--bode / --scheduler values): each was a traceback, a run of infinities or an error naming
the wrong place, and is now one error naming the file or option, the place and what was
expected, exit 2."""
from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import ROOT, RUNTAPES, cli_error
from hybridsim.errors import InputError
from hybridsim.yamlio import parse_yaml

BIG = "9" * 400           # an integer no float holds
HUGE = "9" * 5000         # beyond Python's 4300-digit conversion limit


def _copy(tmp_path, rel: str, replace: dict[str, str] | None = None, name: str | None = None):
    """``runtapes/<rel>`` copied into tmp_path with ``replace`` applied (each must apply) and
    the relative paths to the examples made absolute."""
    text = (RUNTAPES / rel).read_text(encoding="utf-8")
    for a, b in (replace or {}).items():
        assert a in text, a
        text = text.replace(a, b)
    text = text.replace("../patchboards", str(ROOT / "patchboards"))
    f = tmp_path / (name or rel.replace("/", "_"))
    f.write_text(text, encoding="utf-8")
    return f


# ------------------------------------------------------------------ integers no float holds
@pytest.mark.parametrize("digits", [BIG, HUGE, "-" + BIG, "0x" + "f" * 5000])
def test_yaml_integer_beyond_the_floats_is_refused_at_its_line(digits):
    with pytest.raises(InputError) as e:
        parse_yaml(f"a: 1\nb: {digits}\n", "f.yaml")
    msg = str(e.value)
    assert msg.startswith("f.yaml, line 2: an integer too large to be a number")
    assert f"{len(digits):,} characters" in msg and "1.8e+308" in msg


@settings(max_examples=60, deadline=None, derandomize=True)
@given(n=st.one_of(st.integers(), st.integers(min_value=10 ** 300, max_value=10 ** 330),
                   st.integers(min_value=-10 ** 330, max_value=-10 ** 300)))
def test_yaml_integers_are_exact_or_refused(n):
    """Every integer a float holds is read exactly; every other is an error at its line."""
    text = f"x: {n}\n"
    if abs(n) <= sys.float_info.max:
        assert parse_yaml(text, "f.yaml")["x"] == n
    else:
        with pytest.raises(InputError, match=r"f\.yaml, line 1: an integer too large"):
            parse_yaml(text, "f.yaml")


def test_tape_with_an_integer_beyond_the_floats(tmp_path, capsys):
    tape = _copy(tmp_path, "damped.yaml", {"length: 30.0": f"length: {BIG}"})
    err = cli_error(["run", str(tape), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{tape.name}, line 7: an integer too large to be a number (400 characters)" in err


@pytest.mark.parametrize("value", [BIG, HUGE, "[" * 300])
def test_set_values_meet_the_files_limits(tmp_path, capsys, value):
    tape = _copy(tmp_path, "damped.yaml")
    err = cli_error(["run", str(tape), "--quiet", "--out", str(tmp_path / "o"), "--set", f"kx={value}"],
                    capsys)
    assert "the command line, --set kx=" in err
    assert ("integer too large" in err) if value[0] == "9" else ("nesting deeper than 100" in err)


def test_tape_build_set_of_an_integer_beyond_the_floats(tmp_path, capsys):
    err = cli_error(["tape", "build", str(RUNTAPES / "problems/damped.yaml"), "--quiet",
                     "-o", str(tmp_path / "t.yaml"), "--set", f"omega={HUGE}"], capsys)
    assert "--set omega=" in err and "integer too large" in err
    assert not (tmp_path / "t.yaml").exists()


# ------------------------------------------------------------------ a tape's params: section
@pytest.mark.parametrize("tape,override,message", [
    ("delay_equation.yaml", "xd.time=0", "delay 'xd' time must be positive (expected time > 0)"),
    ("delay_equation.yaml", "xd.time=-1", "delay 'xd' time must be positive"),
    ("delay_equation.yaml", "x.rate=3", "integrator 'x' rate 3 is not a machine setting "
                                        "(expected one of 1, 10, 100, 1000)"),
    ("delay_equation.yaml", "x.rate=0", "integrator 'x' rate 0 is not a machine setting"),
    ("bouncing_ball.yaml", "pen.low=2", "limiter 'pen' low 2 is above high (expected low ≤ high)"),
    ("bouncing_ball.yaml", "pen.high=-1", "limiter 'pen' high -1 is below low"),
])
def test_tape_params_meet_the_patchboards_rules(tmp_path, capsys, tape, override, message):
    """A parameter the patchboard refuses (a delay of 0 s, a rate the integrator has not) was
    accepted from the tape's params: section and --set ID.PARAM, and run."""
    f = _copy(tmp_path, tape)
    err = cli_error(["run", str(f), "--quiet", "--out", str(tmp_path / "o"), "--set", override], capsys)
    assert f"{f.name}, --set {override}: {message}" in err
    assert not (tmp_path / "o").exists()


def test_tape_params_section_names_its_line(tmp_path, capsys):
    f = _copy(tmp_path, "delay_equation.yaml")
    f.write_text(f.read_text() + "params:\n  x:\n    rate: 5\n")
    line = f.read_text().splitlines().index("    rate: 5") + 1
    err = cli_error(["run", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f.name}, line {line}: integrator 'x' rate 5 is not a machine setting" in err


# ------------------------------------------------------------------ sweeps: the flag is named
@pytest.mark.parametrize("flags,place,message", [
    (["--vary", "kx=nan"], "the command line, --vary kx=nan", "values = [nan]"),
    (["--vary", "kx=0:inf"], "the command line, --vary kx=0:inf", "high = inf"),
    (["--vary", "kx=1:0"], "the command line, --vary kx=1:0", "low 1.0 and high 0.0"),
    (["--vary", "nosuch=0:1"], "the command line, --vary nosuch=0:1", "no pot 'nosuch' on this patch"),
])
def test_sweep_vary_errors_name_the_flag(tmp_path, capsys, flags, place, message):
    """They named the tape at 'line None'."""
    tape = _copy(tmp_path, "damped.yaml")
    err = cli_error(["sweep", str(tape), "--local", "--quiet", "--out", str(tmp_path / "o"), *flags], capsys)
    assert f"{place}: sweep axis" in err or f"{place}: no pot" in err, err
    assert message in err and "line None" not in err


@pytest.mark.parametrize("flags,place", [(["--seed", "-1"], "--seed -1"),
                                         (["--trace", "nosuch"], "--trace nosuch")])
def test_sweep_flags_errors_name_the_flag(tmp_path, capsys, flags, place):
    spec = tmp_path / "sweep_damped.yaml"
    spec.write_text((ROOT / "examples/sweep_damped.yaml").read_text()
                    .replace("../patchboards", str(ROOT / "patchboards")))
    err = cli_error(["sweep", str(spec), "--local", "--quiet", "--out", str(tmp_path / "o"), *flags], capsys)
    assert f"sweep_damped.yaml, {place}: " in err and "line None" not in err


@pytest.mark.parametrize("command", ["sweep", "optimize"])
def test_unusable_scheduler_address(tmp_path, capsys, command):
    tape = _copy(tmp_path, "damped.yaml" if command == "sweep" else "optimize_damping.yaml")
    argv = [command, str(tape), "--quiet", "--out", str(tmp_path / "o"), "--scheduler", "bogus"]
    if command == "sweep":
        argv += ["--vary", "kx=0:1"]
    err = cli_error(argv, capsys)
    assert "--scheduler: cannot use the Dask scheduler 'bogus'" in err and "tcp://HOST:8786" in err


# ------------------------------------------------------------------ design tools
@pytest.mark.parametrize("rel,replace", [
    ("reentry/phaseplane_5deg.yaml", {"z: 75000.0}": "z: 1.0e+308}"}),
    ("reentry/phaseplane_5deg.yaml", {"initial: {x: 0.08727": "initial: {x: 1.0e+308"}),
    ("synth/pitch_jets_phaseplane.yaml", {"[70500.0]": "[1.0e+308]"}),
    ("synth/pitch_jets_phaseplane.yaml", {"rate: 0.0}": "rate: 1.0e+200}"}),
])
def test_phase_plane_run_that_runs_away_is_refused(tmp_path, capsys, rel, replace):
    """A torque or initial error of 1e308 gave a matplotlib traceback, an impulse of inf
    (exit 0) or 10 s of CPU; the run stops at the step its error or rate passes 1e150."""
    f = _copy(tmp_path, rel, replace)
    err = cli_error(["synth", "phaseplane", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f.name}: the phase-plane run's error or rate exceeds 1e+150 at t = " in err
    t = float(err.split("at t = ")[1].split(" s")[0])
    # the initial error is beyond the bound at once; a 1e308 torque after its first step
    assert t == (0.0 if "initial" in str(replace) or "rate:" in str(replace) else 0.01)
    assert not list(tmp_path.glob("o/*"))


def test_trim_history_name_must_be_text(tmp_path, capsys):
    (tmp_path / "trajectory.csv").write_text((RUNTAPES / "ascent/trajectory.csv").read_text())
    f = _copy(tmp_path, "ascent/trim.yaml", {"name: mated ascent trim along the zero-lift trajectory "
                                             "(seed 000 Fig. 3.3-3)": "name: [a, b]"})
    err = cli_error(["synth", "trim-history", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f.name}, line 2: 'name' is ['a', 'b'] (expected a string)" in err


def _hover(tmp_path, drop: str | None = None):
    """The sling-load hover point (its problem beside it), optionally without linearize.<drop>."""
    import yaml
    d = tmp_path / "sl"
    d.mkdir()
    for name in ("hover.yaml", "sling_load.yaml"):
        (d / name).write_text((RUNTAPES / "sling_load" / name).read_text())
    if drop:
        doc = yaml.safe_load((d / "hover.yaml").read_text())
        del doc["linearize"][drop]
        (d / "hover.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return d / "hover.yaml"


def test_linearize_without_inputs(tmp_path, capsys):
    """A point without linearize.inputs (modes needs none) was a traceback in the block table;
    its A is the A of the model with inputs, and B is 21 x 0."""
    from hybridsim.cli import main
    from hybridsim.synth.linearize import load_linear_model, trim_and_linearize
    from hybridsim.synth.operating_point import load_operating_point
    f = _hover(tmp_path, drop="inputs")
    assert main(["linearize", str(f), "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "13 x 0" in out and "8 x 0" in out          # B[helicopter] and D, shown empty
    lin = load_linear_model(tmp_path / "o" / "hover_linear.json")
    assert lin.B.shape == (21, 0) and lin.inputs == []
    _, full = trim_and_linearize(load_operating_point(RUNTAPES / "sling_load/hover.yaml"))
    assert full.B.shape == (21, 4)
    np.testing.assert_allclose(lin.A, full.A, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("flags,place,message", [
    (["--check-step", "db=0"], "--check-step db=0", "a step of 0 on 'db' moves no state measurably in 10 s"),
    (["--bode", "nosuch:dydot_H"], "--bode nosuch:dydot_H",
     "'nosuch' is not an input of the linear model (expected one of dc, db, da, dp)"),
    (["--bode", ":"], "--bode :", "'' is not an input of the linear model"),
])
def test_linearize_options_that_cannot_be_served(tmp_path, capsys, flags, place, message):
    f = _hover(tmp_path)
    err = cli_error(["linearize", str(f), "--quiet", "--out", str(tmp_path / "o"), *flags], capsys)
    assert f"hover.yaml, {place}: {message}" in err


@pytest.mark.parametrize("value", ["nan", "inf", "-1", "0", "1e9"])
def test_linearize_check_length_is_a_plausible_time(tmp_path, capsys, value):
    """NaN or inf gave 'step check nan %' (exit 0), 0 a traceback."""
    from hybridsim.cli import main
    with pytest.raises(SystemExit) as e:
        main(["linearize", str(RUNTAPES / "sling_load/hover.yaml"), "--out", str(tmp_path / "o"),
              "--check-step", "db=0.01", "--check-length", value])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "argument --check-length" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_a_set_is_named_once(tmp_path, capsys):
    """The place text of a --set moved from the reader into the override: it is named once."""
    tape = _copy(tmp_path, "damped.yaml")
    err = cli_error(["run", str(tape), "--quiet", "--out", str(tmp_path / "o"), "--set", "kx=1.5"], capsys)
    assert f"{tape.name}, --set kx=1.5: " in err and err.count("--set") == 1
    assert "outside 0..1" in err


@pytest.mark.parametrize("vary,message", [
    ("xd.time=0,-1", "sweep axis 'xd.time': delay 'xd' time must be positive (expected time > 0)"),
    ("xd.time=0:1", "sweep axis 'xd.time': delay 'xd' time must be positive"),
    ("x.rate=0,-5", "sweep axis 'x.rate': integrator rate 0 (expected a rate > 0)"),
    ("x.rate=N(-1,0.1)", "sweep axis 'x.rate': integrator rate -1 (expected a rate > 0)"),
])
def test_sweep_parameter_axes_meet_the_patchboards_rules(tmp_path, capsys, vary, message):
    """A delay of 0 s or -1 s and a rate of 0 were swept (100 runs, exit 0)."""
    tape = _copy(tmp_path, "delay_equation.yaml")
    err = cli_error(["sweep", str(tape), "--local", "--quiet", "--out", str(tmp_path / "o"), "--vary", vary],
                    capsys)
    assert f"the command line, --vary {vary}: {message}" in err
    assert not (tmp_path / "o").exists()


def test_sweep_parameter_axis_in_the_file_names_its_line(tmp_path, capsys):
    tape = _copy(tmp_path, "delay_equation.yaml")
    text = tape.read_text() + "sweep:\n  mode: grid\n  vary:\n    - {param: xd.time, values: [0.5, -0.5]}\n"
    tape.write_text(text)
    line = text.splitlines().index("    - {param: xd.time, values: [0.5, -0.5]}") + 1
    err = cli_error(["sweep", str(tape), "--local", "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{tape.name}, line {line}: sweep axis 'xd.time': delay 'xd' time must be positive" in err


@pytest.mark.parametrize("fault,message", [
    ("gain:v:1=1e308", "gain 1e+308 on the wire into 'v' is not on the machine"),
    ("wire:v:1=nosuch", "component 'v' is fed from unknown source 'nosuch'"),
])
def test_a_fault_that_cannot_be_wired_names_the_fault(tmp_path, capsys, fault, message):
    """It named the scaled patchboard at 'line 0' (a place that does not exist)."""
    err = cli_error(["check", str(RUNTAPES / "problems/built/damped.yaml"), "--quiet",
                     "--out", str(tmp_path / "o"), "--fault", fault], capsys)
    assert f"the command line, --fault {fault}: the faulted patch cannot be wired: {message}" in err
    assert "line 0" not in err


# ------------------------------------------------------------------ Ctrl-C while numba compiles
def test_ctrl_c_while_a_kernel_compiles_waits_for_the_call():
    """A SIGINT inside numba's compiler left the kernel half registered: a cold 'hybridsim
    sweep' interrupted 6-8 s in crashed (SIGSEGV), hung or raised 'RuntimeError: no compiled
    object yet for <Library run_batch>'.  A kernel's first call (compile or cache load) now holds
    the press and delivers it when the call returns: the call completes, then the
    KeyboardInterrupt comes."""
    import os
    import signal
    import time
    from types import SimpleNamespace

    from hybridsim.machine.kernel import Kernel
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    done = []

    def compiling(x):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)          # the handler would run here, inside the 'compiler'
        done.append(x)
        return 2 * x

    stub = SimpleNamespace(compile_seconds={}, kind="straight", patch=SimpleNamespace(components={}))
    try:
        with pytest.raises(KeyboardInterrupt):
            Kernel._timed(stub, "run_batch", compiling, 21)
            time.sleep(0.05)
        assert done == [21]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        # later calls are not held (the hot path is the call alone)
        stub.compile_seconds["run_batch"] = 1.0
        with pytest.raises(KeyboardInterrupt):
            Kernel._timed(stub, "run_batch", compiling, 1)
        assert done == [21]
    finally:
        signal.signal(signal.SIGINT, old)


def test_interrupt_held_without_a_press_changes_nothing():
    import signal
    from hybridsim.machine.cache import interrupt_held
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with interrupt_held():
            x = sum(range(10))
        assert x == 45 and signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, old)


def test_bench_with_an_unusable_out_says_so_before_it_starts(tmp_path, capsys):
    """It ran the whole benchmark, then ended in a NotADirectoryError traceback."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    err = cli_error(["bench", "--quick", "--out", str(blocker / "o"), "--tapes", str(RUNTAPES / "damped.yaml"),
                     "--no-reference", "--no-subprocess"], capsys)
    assert f"{blocker / 'o'}: cannot make the output directory: Not a directory" in err


@pytest.mark.parametrize("rel,line,says", [
    ("sling_load/hover.yaml", 7, "this is an operating point (operating_point), not a run tape "
                                 "(expected a run tape ('hybridsim trim|linearize|modes"),
    ("reentry/vehicle.yaml", 8, "this is vehicle data (vehicle_data), not a run tape "
                                "(expected a run tape ('hybridsim preprocess"),
    # a trim file has equations too: it was called a problem file for 'tape build'
    ("ascent/trim.yaml", 1, "this is an input of the design tools (trim), not a run tape "
                            "(expected a run tape ('hybridsim synth trim-history"),
    ("reentry/phaseplane_5deg.yaml", 9, "this is an input of the design tools (phase_plane_axes), not a "
                                        "run tape (expected a run tape ('hybridsim synth phaseplane"),
])
def test_run_of_a_design_input_says_which_command_reads_it(tmp_path, capsys, rel, line, says):
    f = RUNTAPES / rel
    err = cli_error(["run", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f}, line {line}: {says}" in err


SET_KEYS = ["kx", "pot.kc", "ic.x", "x.rate", "run.step", "run.length", "run.interrupt", "run.method",
            "run.record", "run.record_every", "pace.time_scale", "pace.mode", "time_scale", "name", "output"]


@settings(max_examples=120, deadline=None, derandomize=True)
@given(key=st.sampled_from(SET_KEYS),
       value=st.one_of(st.text(max_size=30), st.integers().map(str), st.floats().map(repr),
                       st.sampled_from([BIG, "-" + BIG, "[" * 120, "{a: [1, {b: 2}]}", "&a [*a]", "!!binary AA==",
                                        "1e400", "-0.0", "0x10", "1_000", "~", "[]", "{}", "ü"])))
def test_set_values_give_a_tape_or_one_clear_error(key, value):
    """Any --set value of any key: the tape loads, or one HybridsimError names the file and the
    --set (never another exception)."""
    from hybridsim.errors import HybridsimError
    from hybridsim.tape.runtape import load_tape
    try:
        tape = load_tape(RUNTAPES / "damped.yaml", [f"{key}={value}"])
    except HybridsimError as exc:
        text = str(exc)
        assert "damped.yaml" in text or "the command line" in text, text
        assert f"--set {key}=" in text or "--set" not in text, text
    else:
        assert tape.run.n_intervals >= 1


@pytest.mark.parametrize("interrupt", ["30000000", "60"])
def test_an_interrupt_longer_than_the_run(tmp_path, capsys, interrupt):
    """30 s in update intervals of 3e7 s passed the whole-number test (zero interrupts: a run
    of nothing); 60 s was blamed on the length's line."""
    tape = _copy(tmp_path, "damped.yaml")
    err = cli_error(["run", str(tape), "--quiet", "--out", str(tmp_path / "o"), "--set", f"run.interrupt={interrupt}"],
                    capsys)
    assert f"{tape.name}, --set run.interrupt={interrupt}: interrupt {float(interrupt):g} s is longer than " \
           "the run (30 s)" in err


@settings(max_examples=120, deadline=None, derandomize=True)
@given(key=st.sampled_from(["kx", "pot.kc", "ic.x", "x.rate", "v.ic", "dac.d", "nosuch", "ic."]),
       value=st.one_of(st.text(max_size=25),
                       st.tuples(st.floats(), st.floats()).map(lambda t: f"{t[0]!r}:{t[1]!r}"),
                       st.tuples(st.floats(), st.floats(), st.integers()).map(lambda t: f"{t[0]!r}:{t[1]!r}:{t[2]}"),
                       st.tuples(st.floats(), st.floats()).map(lambda t: f"N({t[0]!r},{t[1]!r})"),
                       st.lists(st.floats(), max_size=4).map(lambda v: ",".join(map(repr, v)))),
       mode=st.sampled_from([None, "grid", "monte_carlo"]))
def test_sweep_vary_gives_a_spec_or_one_clear_error(key, value, mode):
    """Any --vary of any quantity: a sweep spec, or one InputError naming the --vary (or the
    tape for the sweep as a whole), never another exception."""
    from hybridsim.sweeps.spec import load_sweep_spec, section_with_flags
    from hybridsim.tape.runtape import load_tape
    tape = load_tape(RUNTAPES / "damped.yaml")
    flags = {"mode": (mode, f"--mode {mode}")} if mode else {}
    try:
        spec = load_sweep_spec(tape, section_with_flags(tape, [f"{key}={value}"], flags))
    except InputError as exc:
        text = str(exc)
        assert f"--vary {key}={value}" in text or "damped.yaml" in text, text
        assert "line None" not in text
    else:
        vals = spec.samples()
        assert vals.shape == (spec.n_runs, 1) and np.all(np.isfinite(vals))


# ------------------------------------------------------------------ files the design tools read
def _linear_model(tmp_path, **change):
    """A small linear model file as 'hybridsim linearize' writes it, with ``change`` applied."""
    doc = {"title": "two states", "states": ["x", "v"], "inputs": ["u"], "outputs": ["x"],
           "A": [[0.0, 1.0], [-4.0, -0.4]], "B": [[0.0], [1.0]], "C": [[1.0, 0.0]], "D": [[0.0]]}
    doc.update(change)
    f = tmp_path / "model_linear.json"
    f.write_text(json.dumps(doc))
    return f


def test_modes_of_a_linear_model_file(tmp_path, capsys):
    """The file as written: x'' + 0.4 x' + 4 x = 0 has ω_n = 2 rad/s and ζ = 0.1."""
    from hybridsim.cli import main
    assert main(["modes", str(_linear_model(tmp_path)), "--out", str(tmp_path / "o")]) == 0
    doc = json.loads((tmp_path / "o" / "model_linear_modes.json").read_text())
    (mode,) = doc["modes"]
    assert mode["natural_frequency"] == pytest.approx(2.0, rel=1e-12)
    assert mode["damping"] == pytest.approx(0.1, rel=1e-12)


@pytest.mark.parametrize("change,message", [
    ({"A": [[float("nan"), 1.0], [-4.0, -0.4]]}, "matrix A has an entry that is not finite"),
    ({"states": ["x", "x"]}, "state 'x' is listed twice (expected each state once)"),
    ({"A": "x"}, "cannot read a linear model: ValueError"),
])
def test_modes_of_a_broken_linear_model(tmp_path, capsys, change, message):
    """NaN in A was a ValueError traceback from the eigenvalues; repeated state names read."""
    f = _linear_model(tmp_path, **change)
    err = cli_error(["modes", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f.name}: {message}" in err


def test_modes_of_a_fifo_linear_model_does_not_block(tmp_path, capsys):
    import os
    f = tmp_path / "model_linear.json"
    os.mkfifo(f)
    err = cli_error(["modes", str(f), "--quiet", "--out", str(tmp_path / "o")], capsys)
    assert f"{f.name}: the linear model is a FIFO (expected a regular file)" in err


def test_preprocess_of_a_binary_trajectory(tmp_path, capsys):
    """A binary trajectory CSV was a UnicodeDecodeError traceback."""
    vehicle = tmp_path / "vehicle.yaml"
    vehicle.write_text((RUNTAPES / "reentry/vehicle.yaml").read_text())
    (tmp_path / "trajectory.csv").write_bytes(bytes(range(256)) * 4)
    err = cli_error(["preprocess", str(vehicle), "--quiet", "-o", str(tmp_path / "k.csv")], capsys)
    assert "trajectory.csv, line 2: the trajectory file is not UTF-8 text: byte 0x80" in err


@pytest.mark.parametrize("kind", ["binary", "fifo", "nul", "directory"])
def test_function_table_csv_through_the_shared_reader(tmp_path, capsys, kind):
    """A function-of-time table's CSV was opened directly: a FIFO blocked 'hybridsim patch' for
    ever, a binary file was a UnicodeDecodeError traceback, a NUL a csv.Error traceback."""
    import os
    from conftest import GOOD_PATCH
    board = tmp_path / "p.yaml"
    board.write_text(GOOD_PATCH + "  - {id: f, type: function, table: {csv: tab.csv, column: u, "
                                  "time_column: t}}\n")
    tab = tmp_path / "tab.csv"
    if kind == "binary":
        tab.write_bytes(b"t,u\n0,1\n" + bytes(range(128, 256)))
    elif kind == "fifo":
        os.mkfifo(tab)
    elif kind == "nul":
        tab.write_text("t,u\n0,1\n1,\0\n")
    else:
        tab.mkdir()
    err = cli_error(["patch", str(board)], capsys)
    expected = {"binary": "tab.csv, line 3: the table CSV is not UTF-8 text: byte 0x80",
                "fifo": "tab.csv: the table CSV is a FIFO (expected a regular file)",
                "nul": "tab.csv, line 3: the table CSV holds a NUL character",
                "directory": "tab.csv: the table CSV is a directory (expected a regular file)"}[kind]
    assert expected in err
