import pytest

from hybridsim.checks.setup import setup_machine
from hybridsim.cli import main
from hybridsim.digital.console import analog_from_tape
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape

from conftest_problems import PROBLEMS, write_osc


@pytest.mark.parametrize("name", ["harmonic", "damped", "vanderpol", "lorenz", "bouncing_ball", "mathieu"])
def test_classics_build_and_pass_static_and_dynamic_checks(name, tmp_path):
    res = build_tape(PROBLEMS / f"{name}.yaml", tmp_path / f"{name}.yaml")
    tape = load_tape(res.tape_path)
    rep = setup_machine(tape, analog_from_tape(tape), None, out_dir=tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed, rep.dynamic.errors
    assert max(rep.dynamic.errors.values()) <= 0.1
    assert all(p["setting"] <= 1.0 for p in rep.pots if p["kind"] == "pot")


def test_cli_build_then_check(tmp_path):
    out = tmp_path / "h.yaml"
    assert main(["tape", "build", str(PROBLEMS / "harmonic.yaml"), "-o", str(out), "--quiet"]) == 0
    assert main(["check", str(out), "--out", str(tmp_path / "o")]) == 0


def _bad(tmp_path, old, new, extra_files=None):
    p = write_osc(tmp_path)
    text = p.read_text()
    assert old in text
    p.write_text(text.replace(old, new))
    for name, content in (extra_files or {}).items():
        (tmp_path / name).write_text(content)
    return p


@pytest.mark.parametrize("old, new, files, words", [
    ('v: "-w2*x - c*v"', 'v: "-w2*x - cc*v"', None, ["line 10", "unknown name 'cc'", "did you mean 'c'"]),
    ('v: "-w2*x - c*v"', 'v: "-w2*x - c*v +"', None, ["line 10", "does not parse"]),
    ("constants: {w2: 1.0, c: 0.2}", "constants: {w2: 1.0, c: 0.2}\ncoefficients: {q: {csv: q.csv, column: qq}}",
     {"q.csv": "t,q\n0,1\n10,1\n"}, ["q.csv", "column 'qq'", "missing"]),
    ("constants: {w2: 1.0, c: 0.2}", "constants: {w2: 1.0, c: 0.2}\ncoefficients: {q: {time: [0, 2], values: [1, 2]}}",
     None, ["covers t = 0…2 s", "0…6 s"]),
    ("states:", "states: [", None, ["not valid YAML"]),
    ("equations:", "equatons:", None, ["unknown key 'equatons'"]),
])
def test_malformed_problems_give_one_clear_error_exit_2(tmp_path, capsys, old, new, files, words):
    p = _bad(tmp_path, old, new, files)
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


@pytest.mark.parametrize("section, words", [
    ("pace: fast", ["problem.yaml", "'pace' is 'fast'", "a mapping"]),
    ("pace: {mode: warp}", ["problem.yaml", "line 16", "pace mode 'warp'", "paced or unpaced"]),
    ("pace: {time_scale: .nan}", ["problem.yaml", "line 16", "pace time_scale", "a positive number"]),
    ("pace: {time_scale: -1000}", ["problem.yaml", "line 16", "pace time_scale", "a positive number"]),
    ("pace: {speed: 1000}", ["problem.yaml", "unknown key 'speed'"]),
    ("optimize: {parameters: [{pot: nope, low: 0, high: 1}], index: [{final: x}]}",
     ["t.yaml", "'nope' is not a pot of the patch"]),
    ("optimize: {parameters: [{pot: kv, low: 0, high: 1}]}", ["t.yaml", "missing key 'index'"]),
    ("optimize: [1, 2]", ["t.yaml", "'optimize' is not a mapping"]),
])
def test_bad_pace_and_optimize_sections_of_a_problem(tmp_path, capsys, section, words):
    p = _bad(tmp_path, "dynamic_check: {tolerance: 0.1}", "dynamic_check: {tolerance: 0.1}\n" + section)
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


def test_pace_and_optimize_of_a_problem_go_into_the_built_tape(tmp_path):
    p = _bad(tmp_path, "dynamic_check: {tolerance: 0.1}",
             "dynamic_check: {tolerance: 0.1}\npace: {mode: paced, time_scale: 50}\n"
             "optimize: {parameters: [{pot: kv, low: 0.05, high: 0.5, grid: 3}], index: [{integral: \"x**2\"}]}")
    out = tmp_path / "t.yaml"
    assert main(["tape", "build", str(p), "-o", str(out), "--quiet"]) == 0
    tape = load_tape(out)
    assert dict(tape.sections["pace"]) == {"mode": "paced", "time_scale": 50}
    from hybridsim.digital.pacing import pace_settings
    from hybridsim.optimize.spec import load_spec
    s = pace_settings(tape)
    assert (s.mode, s.time_scale) == ("paced", 50.0)
    spec = load_spec(tape)
    assert [(q.id, q.low, q.high) for q in spec.parameters] == [("kv", 0.05, 0.5)]


def test_every_digital_simulation_reports_its_progress_to_the_end():
    """What the progress bar of `tape build` shows: t rises after every segment and ends at
    the simulated length; outside the block nobody is told."""
    from hybridsim.tape.digital_sim import reporting_progress, simulate
    from hybridsim.tape.problem import load_problem
    root = __import__("pathlib").Path(__file__).resolve().parent.parent
    problem = load_problem(root / "runtapes" / "problems" / "bouncing_ball.yaml")
    seen = []
    with reporting_progress(lambda name, t, length: seen.append((name, t, length))):
        simulate(problem, 3.0)
    assert len(seen) > 3 and all(n == problem.name and L == 3.0 for n, _, L in seen)
    ts = [t for _, t, _ in seen]
    assert ts == sorted(ts) and abs(ts[-1] - 3.0) < 1e-9
    n = len(seen)
    simulate(problem, 1.0)
    assert len(seen) == n


def test_tape_build_json_prints_the_json_alone(tmp_path, capsys):
    import json
    from hybridsim.cli import main
    root = __import__("pathlib").Path(__file__).resolve().parent.parent
    assert main(["tape", "build", str(root / "runtapes" / "problems" / "damped.yaml"),
                 "-o", str(tmp_path / "d.yaml"), "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)) >= {"pot_listing", "scaling", "pots"}
