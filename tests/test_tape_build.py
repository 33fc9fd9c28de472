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


# ------------------------------------------------------------------ files that stay put
def _snapshot(directory):
    return {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in sorted(directory.iterdir()) if p.is_file()}


def _changed(before, after):
    return sorted(n for n in after if n not in before or before[n] != after[n])


def test_rebuilding_an_unchanged_problem_touches_no_file(tmp_path):
    """The tape, its DAC tables (1000 update points: a CSV) and its check reference: a second
    build finds the same bytes and writes nothing (mtime and bytes); a change of the IC
    rewrites the tape and the reference, never the DAC tables it does not change."""
    import shutil
    src = (PROBLEMS / "mathieu.yaml").read_text(encoding="utf-8")
    (tmp_path / "p").mkdir()
    shutil.copy(PROBLEMS / "mathieu_c.csv", tmp_path / "p" / "mathieu_c.csv")
    text = (src.replace("../../patchboards/", str(PROBLEMS.parent.parent / "patchboards") + "/")
            .replace("length: 10.0", "length: 1.0").replace("output: ../../out/mathieu_problem\n", ""))
    problem = tmp_path / "p" / "m.yaml"
    problem.write_text(text, encoding="utf-8")
    built = tmp_path / "p" / "built"
    first = build_tape(problem)
    assert {f.name for f in first.files} == {"mathieu.yaml", "mathieu_tables.csv", "mathieu_check.csv"}
    assert sorted(f.name for f in first.changed) == sorted(f.name for f in first.files)
    before = _snapshot(built)
    again = build_tape(problem)
    assert again.changed == []
    assert _snapshot(built) == before
    problem.write_text(text.replace("x: {unit: \"-\", ic: 0.5", "x: {unit: \"-\", ic: 0.4"), encoding="utf-8")
    third = build_tape(problem)
    after = _snapshot(built)
    assert _changed(before, after) == ["mathieu.yaml", "mathieu_check.csv"]
    assert sorted(f.name for f in third.changed) == ["mathieu.yaml", "mathieu_check.csv"]


def test_a_one_pot_change_rewrites_the_tape_and_its_reference_only(tmp_path):
    p = write_osc(tmp_path, w2=1.0)
    build_tape(p)
    kx = load_tape(tmp_path / "problem_tape.yaml").pots["kx"]
    before = _snapshot(tmp_path)
    p.write_text(p.read_text().replace("tolerance: 0.001", "tolerance: 0.002"))   # no number of the run
    res = build_tape(p)
    mid = _snapshot(tmp_path)
    assert [f.name for f in res.changed] == ["problem_tape.yaml"]
    assert _changed(before, mid) == ["problem.yaml", "problem_tape.yaml"]
    write_osc(tmp_path, w2=0.81)                     # the pot kx realises w2
    res = build_tape(p)
    assert sorted(f.name for f in res.changed) == ["problem_tape.yaml", "problem_tape_check.csv"]
    new = load_tape(tmp_path / "problem_tape.yaml").pots
    assert new["kx"] / kx == pytest.approx(0.81, rel=1e-9)      # the same scaling: the pot moves with w2


def test_generated_tables_are_the_same_bytes_under_rounding_noise(tmp_path):
    """Another machine's last-bit differences (and noise around zero) write the same bytes;
    a real change (1e-9) rewrites the file."""
    import numpy as np
    from hybridsim.report.files import table_csv_text, write_table_csv
    rng = np.random.default_rng(7)
    t = np.arange(201) * 0.05
    x = np.cos(t) * 0.8
    x[10] = 0.0
    f = tmp_path / "r.csv"
    assert write_table_csv(f, ["t", "x"], [t, x]) is True
    stamp = f.stat().st_mtime_ns, f.read_bytes()
    noisy = x * (1 + rng.uniform(-4e-16, 4e-16, x.size))
    noisy[10] = -3e-18
    assert write_table_csv(f, ["t", "x"], [t + 1e-15, noisy]) is False
    assert (f.stat().st_mtime_ns, f.read_bytes()) == stamp
    assert table_csv_text(["t", "x"], [t, x]) == table_csv_text(["t", "x"], [t, noisy])
    assert table_csv_text(["x"], [np.array([1.2e-17, -3e-18, 0.25])]) == "x\n0\n0\n0.25\n"
    x2 = x.copy()
    x2[100] += 1e-9
    assert write_table_csv(f, ["t", "x"], [t, x2]) is True
    assert f.read_bytes() != stamp[1]
    back = np.loadtxt(f, delimiter=",", skiprows=1)
    assert np.max(np.abs(back[:, 1] - x2)) <= 0.8e-11 * 0.5 + 1e-17   # 12 digits at the column's scale
