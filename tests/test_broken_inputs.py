"""Issue 11: nothing breaks, nothing is lost, nothing escapes.

The generated corpus of broken inputs (tests/broken_corpus.py) runs in-process through
``hybridsim.cli.main``: every case ends in one clear line and exit 2 (or, for a mutant that
is a valid input, its normal outcome), never a traceback, a hang or accepted garbage.
"""
from __future__ import annotations

import collections
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import broken_corpus as bc
from hybridsim.cli import main
from hybridsim.errors import HybridsimError, InputError
from hybridsim.report.files import OutputError, write_json, write_text
from hybridsim.yamlio import load_yaml, parse_yaml

#: One xdist worker runs the whole module: its fixture runs every example once (most of a cold
#: run's compiles), and would run once per worker.
pytestmark = pytest.mark.xdist_group("broken_inputs")

CASES = bc.suite_cases()
OUTCOMES: collections.Counter = collections.Counter()


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    """The example trees (runs shortened), each example run once so kernels are compiled
    before the 10 s limit applies to a case."""
    root = bc.make_base(tmp_path_factory.mktemp("base"))
    warm = tmp_path_factory.mktemp("warm")
    bc.prepare(bc.Case("warm-up", "", [], lambda r: None), warm, root)
    for argv in bc.example_files().values():
        a = [x.replace("{root}", str(warm)) for x in argv]
        cwd = os.getcwd()
        os.chdir(warm)
        try:
            with bc.quick_figures():
                main(a)
        except SystemExit:
            pass
        finally:
            os.chdir(cwd)
    return root


def test_corpus_is_large_enough():
    assert len(bc.all_cases()) >= 300
    assert len(CASES) >= 300
    kinds = {c.argv[0] for c in CASES}
    assert {"run", "check", "patch", "tape", "optimize", "synth"} <= kinds


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name[:120])
def test_broken_input(case, base, tmp_path):
    bc.prepare(case, tmp_path, base)
    out = bc.run_case(case, tmp_path)
    OUTCOMES[out.cls] += 1
    assert out.cls in ("good", "valid"), f"{out.cls}: exit {out.code}: {out.line}\n{out.detail[-3000:]}"
    assert out.seconds < bc.CASE_SECONDS


# ------------------------------------------------------------------ loaders, by hypothesis
yaml_text = st.text(st.characters(blacklist_categories=("Cs",)), max_size=400)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=yaml_text)
def test_parse_yaml_raises_only_input_errors(text):
    try:
        parse_yaml(text, "f.yaml")
    except InputError as exc:
        assert "f.yaml" in str(exc)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(max_size=300))
def test_load_yaml_of_any_bytes(tmp_path, data):
    f = tmp_path / "x.yaml"
    f.write_bytes(data)
    try:
        load_yaml(f)
    except InputError as exc:
        assert str(f) in str(exc)


scalars = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=True),
                    st.text(max_size=20))
trees = st.recursive(scalars, lambda c: st.one_of(st.lists(c, max_size=4),
                                                  st.dictionaries(st.text(min_size=1, max_size=8), c,
                                                                  max_size=4)), max_leaves=20)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(run=trees, pots=trees)
def test_tape_loader_on_random_sections(tmp_path_factory, run, pots):
    import yaml
    d = tmp_path_factory.mktemp("h")
    (d / "p.yaml").write_text((bc.ROOT / "patchboards/damped.yaml").read_text())
    tape = {"runtape": 1, "patchboard": "p.yaml", "pots": pots, "run": run}
    (d / "t.yaml").write_text(yaml.safe_dump(tape))
    from hybridsim.tape.runtape import load_tape
    try:
        load_tape(d / "t.yaml")
    except HybridsimError as exc:
        assert "t.yaml" in str(exc)


# ------------------------------------------------------------------ outputs
def test_output_over_a_fifo_is_refused(tmp_path):
    fifo = tmp_path / "summary.json"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="FIFO"):
        write_json(fifo, {"a": 1})
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_output_over_a_symlink_or_directory_is_refused(tmp_path):
    target = tmp_path / "elsewhere.txt"
    target.write_text("keep")
    link = tmp_path / "out.txt"
    link.symlink_to(target)
    with pytest.raises(OutputError, match="symbolic link"):
        write_text(link, "new")
    assert target.read_text() == "keep" and link.is_symlink()
    (tmp_path / "d.txt").mkdir()
    with pytest.raises(OutputError, match="directory"):
        write_text(tmp_path / "d.txt", "x")
    assert not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]


def test_run_whose_output_is_a_fifo_exits_2(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "damped_summary.json")
    tape = tmp_path / "damped.yaml"
    tape.write_text((bc.ROOT / "runtapes/damped.yaml").read_text()
                    .replace("../patchboards", str(bc.ROOT / "patchboards")))
    assert main(["run", str(tape), "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "damped_summary.json" in err and "FIFO" in err and "Traceback" not in err


def test_files_honour_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        p = write_text(tmp_path / "a.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(p).st_mode) == 0o644


def test_json_is_strict(tmp_path):
    p = write_json(tmp_path / "s.json", {"peak": float("inf"), "err": [1.0, float("nan")], "ok": 2.0})
    text = p.read_text()
    assert "NaN" not in text and "Infinity" not in text
    data = json.loads(text)
    assert data["peak"] is None and data["peak_nonfinite"] == "inf"
    assert data["err"] == [1.0, None] and data["err_nonfinite"] == {"1": "nan"}
    assert data["ok"] == 2.0


def test_stale_temporary_of_a_dead_writer_is_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".s.json.tmp-{dead}-abc.json"
    stale.write_text("half")
    write_json(tmp_path / "s.json", {})
    assert not stale.exists()


# ------------------------------------------------------------------ messages are not rewritten
def test_message_text_is_not_rewritten(tmp_path):
    tape = tmp_path / "t.yaml"
    tape.write_text("runtape: 1\npatchboard: p.yaml\nrun: {length: 1, step: 0.1}\nbogus:id: [x]\n")
    (tmp_path / "p.yaml").write_text((bc.ROOT / "patchboards/damped.yaml").read_text())
    r = subprocess.run([sys.executable, "-m", "hybridsim.cli", "run", str(tape)], capture_output=True,
                       text=True, env=dict(os.environ, COLUMNS="300"))
    assert r.returncode == 2
    assert "bogus:id" in r.stderr and "🆔" not in r.stderr


# ------------------------------------------------------------------ the cache
def _run(tmp_path, cache, *extra):
    """Run the bouncing ball (its comparator calls a compiled helper of the package)."""
    tape = tmp_path / "bouncing_ball.yaml"
    if not tape.exists():
        tape.write_text((bc.ROOT / "runtapes/bouncing_ball.yaml").read_text()
                        .replace("../patchboards", str(bc.ROOT / "patchboards")))
    env = dict(os.environ, HYBRIDSIM_CACHE=str(cache))
    env.pop("NUMBA_CACHE_DIR", None)
    return subprocess.run([sys.executable, "-m", "hybridsim.cli", "run", str(tape), "--quiet",
                           "--out", str(tmp_path / "out"), *extra], capture_output=True, text=True,
                          env=env, timeout=600)


def _compiled_files(d: Path) -> set[Path]:
    return {p for p in d.rglob("*") if p.suffix in (".nbi", ".nbc")}


def test_cache_heals_and_package_is_never_written(tmp_path):
    import hybridsim
    package = Path(hybridsim.__file__).parent
    before = _compiled_files(package)
    cache = tmp_path / "cache"
    r = _run(tmp_path, cache)
    assert r.returncode == 0, r.stderr
    assert _compiled_files(package) == before          # nothing new in the package directory
    entries = sorted(_compiled_files(cache / "numba"))
    # the package's own helper (support.comparator_next) is cached there, not in the package
    assert any(p.name.startswith("support.comparator_next") for p in entries), entries
    # damage every kind of entry: garbage index, emptied data, truncated generated source
    index = [p for p in entries if p.suffix == ".nbi"]
    data = [p for p in entries if p.suffix == ".nbc"]
    index[0].write_bytes(b"garbage")
    data[0].write_bytes(b"")
    src = next((cache / "kernels").glob("*.py"))
    src.write_text(src.read_text()[:50])
    r = _run(tmp_path, cache)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    warnings = [ln for ln in r.stderr.splitlines() if ln.startswith("warning:")]
    assert len(warnings) == 1, r.stderr          # one line per run, however many entries healed
    r = _run(tmp_path, cache)      # healed: the next run is clean
    assert r.returncode == 0 and "warning" not in r.stderr, r.stderr


def test_cache_naming_a_file_is_a_clear_error(tmp_path):
    f = tmp_path / "cachefile"
    f.write_text("")
    r = _run(tmp_path, f)
    assert r.returncode == 2
    assert "HYBRIDSIM_CACHE" in r.stderr and "Traceback" not in r.stderr


def test_outcome_classes_are_reported():
    """Prints the corpus's outcome classes (run last in this module)."""
    if OUTCOMES:
        print("\ncorpus outcomes:", dict(OUTCOMES))
    assert OUTCOMES.get("traceback", 0) == OUTCOMES.get("hang", 0) == OUTCOMES.get("exit 0", 0) == 0


# ------------------------------------------------------------------ signals
def _tape(tmp_path: Path) -> Path:
    tape = tmp_path / "damped.yaml"
    tape.write_text((bc.ROOT / "runtapes/damped.yaml").read_text()
                    .replace("../patchboards", str(bc.ROOT / "patchboards")))
    return tape


def test_ctrl_c_while_the_files_are_written_is_said_in_the_summary(tmp_path, monkeypatch, capsys):
    """SIGINT delivered while the outputs are written (here: from inside the pace-file
    writer): the files are finished, the summary says what happened, exit 130."""
    import signal as sig
    from hybridsim.digital import report as dc      # the pace-file writer the run's file writer calls
    real = dc.write_pace_outputs

    def interrupted_writer(*a, **kw):
        os.kill(os.getpid(), sig.SIGINT)
        return real(*a, **kw)
    monkeypatch.setattr(dc, "write_pace_outputs", interrupted_writer)
    out = tmp_path / "out"
    with bc.quick_figures():
        rc = main(["run", str(_tape(tmp_path)), "--quiet", "--out", str(out)])
    assert rc == 130
    summary = json.loads((out / "damped_summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert "after the run" in summary["reason"] and "whole" in summary["reason"]
    assert (out / "damped_trace.npz").exists()


def test_ctrl_c_during_integration_and_sigkill(tmp_path):
    import signal as sig
    import time
    tape = _tape(tmp_path)
    out = tmp_path / "out"
    env = dict(os.environ, COLUMNS="200")
    cmd = [sys.executable, "-m", "hybridsim.cli", "run", str(tape), "--out", str(out), "--paced",
           "--time-scale", "5"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    for line in p.stdout:              # the run has started (30 s problem time at 5x: 6 s wall)
        if line.startswith("run "):
            break
    time.sleep(1.0)
    p.send_signal(sig.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    summary = json.loads((out / "damped_summary.json").read_text())
    assert summary["status"] == "interrupted" and "Ctrl-C" in summary["reason"]
    # SIGKILL in the middle of a run: the next run leaves no temporaries and a consistent pair
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    for line in p.stdout:
        if line.startswith("run "):
            break
    time.sleep(0.5)
    p.kill()
    p.wait(timeout=60)
    r = subprocess.run([sys.executable, "-m", "hybridsim.cli", "run", str(tape), "--quiet",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert not [f for f in out.iterdir() if ".tmp-" in f.name]
    summary = json.loads((out / "damped_summary.json").read_text())
    assert summary["status"] == "completed"
    assert os.path.getmtime(out / "damped_summary.json") >= os.path.getmtime(out / "damped_trace.npz")


def test_optimize_interrupted_writes_the_best_so_far(tmp_path, monkeypatch):
    """Ctrl-C in the gradient search (here raised by the second gradient evaluation): the best
    candidate so far, its J, the history and a tape marked interrupted are written; exit 130."""
    import yaml
    from hybridsim.optimize import search
    real, calls = search._gradient, []

    def gradient(*a, **kw):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a, **kw)
    monkeypatch.setattr(search, "_gradient", gradient)
    tape = tmp_path / "opt.yaml"
    tape.write_text((bc.ROOT / "runtapes/optimize_damping.yaml").read_text()
                    .replace("../patchboards", str(bc.ROOT / "patchboards")))
    out = tmp_path / "out"
    with bc.quick_figures():
        rc = main(["optimize", str(tape), "--quiet", "--out", str(out)])
    assert rc == 130
    report = json.loads(next(out.glob("*_optimize.json")).read_text())
    assert report["interrupted"] is True
    hist = report["gradient"]["history"]
    assert len(hist) == 2                     # the start and the one accepted step
    assert report["J"] == pytest.approx(hist[-1]["J"], rel=1e-12)
    assert hist[-1]["J"] < hist[0]["J"]
    written = yaml.safe_load(next(out.glob("*_optimised.yaml")).read_text())
    assert written["description"].startswith("INTERRUPTED")
    (dialled,) = report["optimum_dialled"].values()
    assert written["pots"]["kc"] == pytest.approx(dialled, abs=1e-12)


def _lines_until(p: subprocess.Popen, prefix: str) -> None:
    """Read the child's stdout until a line starts with ``prefix`` (the known point)."""
    for line in p.stdout:
        if line.startswith(prefix):
            return
    raise AssertionError(f"no line starting {prefix!r}; stderr: {p.stderr.read()}")


def _optimize_interrupted(tmp_path: Path, example: str, edits: dict[str, str], name: str) -> Path:
    """Write ``runtapes/<example>`` with ``edits`` (each must apply) as ``<name>.yaml``, run
    ``hybridsim optimize`` on it, send SIGINT once its ``optimize …`` line is printed (the
    search has begun), expect exit 130 without a traceback; returns the output directory."""
    import signal as sig
    text = (bc.ROOT / "runtapes" / example).read_text()
    for a, b in edits.items():
        assert a in text
        text = text.replace(a, b)
    tape = tmp_path / f"{name}.yaml"
    tape.write_text(text)
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "hybridsim.cli", "optimize", str(tape), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, COLUMNS="200"))
    _lines_until(p, "optimize ")
    p.send_signal(sig.SIGINT)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 130, err
    assert "Traceback" not in err
    return out


def test_optimize_ctrl_c_in_the_grid_writes_the_best_so_far(tmp_path):
    """SIGINT once the grid search has begun (the 'optimize …' line is printed just before
    it): the batch running is finished, the grid stops, and the best grid point so far, its
    J, the points scored and a tape marked INTERRUPTED are written; exit 130."""
    import yaml
    # a grid of 1000 runs of 400 000 steps: seconds, in 8 batches
    out = _optimize_interrupted(tmp_path, "optimize_damping.yaml", {
        "../patchboards": str(bc.ROOT / "patchboards"), "    grid: 9\n": "    grid: 1000\n",
        "  length: 40.0\n": "  length: 400.0\n", "  step: 0.01\n": "  step: 0.001\n",
        "  record_every: 2\n": "  record_every: 200\n"}, "opt")
    report = json.loads((out / "opt_optimize.json").read_text())
    assert report["interrupted"] is True and "grid search" in report["status"]
    grid = report["grid"]
    assert 1 <= grid["scored"] < 1000                     # stopped after whole batches of 125
    assert grid["scored"] % 125 == 0
    assert len(grid["history"]) == grid["scored"]
    best = min(h["J"] for h in grid["history"])
    assert report["J"] == pytest.approx(best, rel=1e-9)     # the best candidate so far, re-scored
    # J = x0²(1/(2c) + c/(2k)) with x0 = 0.8, k = 0.5 is least at c = √k: no candidate beats it
    c = report["optimum"]["kc"]
    assert report["J"] >= 0.64 * (1 / (2 * 0.5 ** 0.5) + 0.5 ** 0.5) * (1 - 1e-3)
    assert report["J"] == pytest.approx(0.64 * (1 / (2 * c) + c), rel=2e-2)
    assert report["gradient"] is None                     # no gradient search after the Ctrl-C
    written = yaml.safe_load((out / "opt_optimised.yaml").read_text())
    assert written["description"].startswith("INTERRUPTED")
    assert written["pots"]["kc"] == pytest.approx(report["optimum_dialled"]["kc"], abs=1e-12)


def test_optimize_ctrl_c_in_a_schedule_grid_keeps_the_schedule_so_far(tmp_path):
    """SIGINT in the grid search of a gain schedule's first update: that update takes the
    best candidate scored, the gains are held from its end, and the report, the schedule
    and a tape marked INTERRUPTED are written; exit 130."""
    import yaml
    # 1000 candidates of 300 000 steps for the first update: seconds
    out = _optimize_interrupted(tmp_path, "optimize_schedule.yaml", {
        "../patchboards": str(bc.ROOT / "patchboards"),
        "problem: problems/": f"problem: {bc.ROOT / 'runtapes/problems'}/",
        "    grid: 5\n": "    grid: 1000\n", "  step: 0.01\n": "  step: 0.0001\n",
        "  record_every: 5\n": "  record_every: 500\n"}, "sched")
    report = json.loads((out / "sched_optimize.json").read_text())
    assert report["interrupted"] is True and "update at t = 0 s" in report["status"]
    assert report["verification"] is None
    rows = np.loadtxt(out / "sched_schedule.csv", delimiter=",", skiprows=1)
    assert rows.shape[0] == 240                           # the whole run's DAC values
    # the Ctrl-C came in the first update's grid (it ends with the best candidate scored) or,
    # on a slow machine, just before it (nothing optimised, the gain held from the start)
    if report["updates"]:
        assert len(report["updates"]) == 1 and "grid search" in report["status"]
        (slope,) = report["updates"][0]["slopes"]
        assert -0.08 <= slope <= 0.08
        held = rows[20:, 1]                               # from the end of the 5 s update on
        # the first update's ramp, then held: 0.3 + slope x 5 s (within the gain's limits 0..1)
        assert held[0] == pytest.approx(min(max(0.3 + slope * 5.0, 0.0), 1.0), abs=1e-12)
    else:
        held = rows[:, 1]
        assert held[0] == pytest.approx(0.3, abs=1e-12)
    assert np.all(held == held[0])
    assert all(np.isfinite(v) for v in report["J_whole_run"].values())
    written = yaml.safe_load((out / "sched_optimised.yaml").read_text())
    assert written["description"].startswith("INTERRUPTED")


def test_run_ctrl_c_before_it_started_says_so(tmp_path):
    """SIGINT while the kernel is compiled (a fresh cache: the known point is the generated
    kernel source appearing in it): exit 130, and a summary that says the run was interrupted
    before it started and that there is no trace; no trace file."""
    import signal as sig
    import time
    cache = tmp_path / "cache"
    out = tmp_path / "out"
    env = dict(os.environ, HYBRIDSIM_CACHE=str(cache))
    env.pop("NUMBA_CACHE_DIR", None)
    out.mkdir()
    (out / "damped_trace.npz").write_bytes(b"an earlier run's trace")
    p = subprocess.Popen([sys.executable, "-m", "hybridsim.cli", "run", str(_tape(tmp_path)), "--quiet",
                          "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=env)
    deadline = time.monotonic() + 300
    while not list((cache / "kernels").glob("*.py")) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    assert p.poll() is None, "the run ended before its kernel was compiled"
    p.send_signal(sig.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert "Traceback" not in err and "before the run started" in err
    summary = json.loads((out / "damped_summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["started"] is False
    assert "before the run started" in summary["reason"] and "no trace" in summary["reason"]
    assert not (out / "damped_trace.npz").exists() and not (out / "damped_trace.csv").exists()
