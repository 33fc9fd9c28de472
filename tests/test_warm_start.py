"""What a warm-cache ``hybridsim run`` process does: it compiles nothing and loads its kernel
from the disk cache without numba's registry refresh (so none of numba's lowering registries,
nor scipy.linalg, is imported), it starts the chart's helper before it imports rich, its
program exit skips the garbage search (and a call of ``main`` from Python does not), and its
trace CSV reads back to the same doubles.  Checked by counts, module lists and file contents,
never by a clock."""
from __future__ import annotations

import csv
import io
import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np

from conftest import RUNTAPES

#: Runs ``hybridsim run TAPE --quiet --out OUT`` in this process (as the command line does)
#: and says what was compiled and imported.
WARM_PROBE = """
import json, sys
from numba.core import event
from hybridsim.cli import main
with event.install_recorder("numba:compile") as rec:
    rc = main(["run", sys.argv[1], "--quiet", "--out", sys.argv[2]])
kernels = [m for n, m in sys.modules.items() if n.startswith("hybridsim_kernel_")]
disp = [d for m in kernels for d in vars(m).values() if hasattr(d, "stats") and hasattr(d, "overloads")]
print(json.dumps({
    "rc": rc,
    "compiles": sum(1 for _, ev in rec.buffer if ev.is_start),
    "hits": sum(sum(d.stats.cache_hits.values()) for d in disp),
    "misses": sum(sum(d.stats.cache_misses.values()) for d in disp),
    "registries": "numba.np.arraymath" in sys.modules,
    "scipy_linalg": "scipy.linalg" in sys.modules,
}))
"""


def _probe(tape: Path, out: Path) -> dict:
    r = subprocess.run([sys.executable, "-c", WARM_PROBE, str(tape), str(out)], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_a_warm_run_compiles_nothing_and_loads_its_kernel_without_numbas_registries(tmp_path):
    tape = RUNTAPES / "mathieu.yaml"
    first = _probe(tape, tmp_path / "first")      # compiles if the suite's cache is cold
    warm = _probe(tape, tmp_path / "warm")
    assert first["rc"] == 0 and warm["rc"] == 0
    assert warm["compiles"] == 0 and warm["misses"] == 0, warm
    assert warm["hits"] >= 2, warm     # the schedule entry and the DAC transfer, from the disk
    # numba's refresh before a cache load imports every lowering registry (and scipy.linalg)
    assert warm["registries"] is False and warm["scipy_linalg"] is False, warm
    # the loaded kernel runs as the compiled one did: the same trace, the same chart
    for name in ("mathieu_trace.csv", "mathieu_strip.png"):
        assert (tmp_path / "warm" / name).read_bytes() == (tmp_path / "first" / name).read_bytes(), name
    summary = json.loads((tmp_path / "warm" / "mathieu_summary.json").read_text())
    assert summary["status"] == "completed" and summary["steps"] == 20000
    png = (tmp_path / "warm" / "mathieu_strip.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[-8:-4] == b"IEND"    # whole, not cut short


MODULE = '''
from numba import njit

@njit(cache=True)
def cube(x):
    return x * x * x

@njit
def not_cached(x):
    return x + 1
'''

LOADER = """
import importlib.util, json, sys
from hybridsim.machine.cache import load_without_refresh
spec = importlib.util.spec_from_file_location("warm_probe_mod", sys.argv[1])
mod = importlib.util.module_from_spec(spec)
sys.modules["warm_probe_mod"] = mod      # as a kernel module is (numba's loader looks it up)
spec.loader.exec_module(mod)
patched = load_without_refresh(mod)
again = load_without_refresh(mod)
value = mod.cube(3.0)
print(json.dumps({"patched": patched, "again": again, "value": value,
                  "hits": sum(mod.cube.stats.cache_hits.values()),
                  "misses": sum(mod.cube.stats.cache_misses.values()),
                  "registries": "numba.np.arraymath" in sys.modules}))
"""


def test_a_cached_function_loads_from_disk_without_the_refresh_and_compiles_on_a_miss(tmp_path):
    """``load_without_refresh``: only cached dispatchers are changed, once; a miss compiles
    (numba's compiler refreshes itself) and the next process loads what it wrote."""
    src = tmp_path / "warm_probe_mod.py"
    src.write_text(MODULE)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))

    def load() -> dict:
        r = subprocess.run([sys.executable, "-c", LOADER, str(src)], capture_output=True, text=True,
                           env=env, timeout=300)
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout.strip().splitlines()[-1])

    cold, warm = load(), load()
    assert cold["patched"] == 1 and cold["again"] == 0         # not the uncached one, and once
    assert cold["value"] == warm["value"] == 27.0
    assert cold["misses"] == 1 and cold["hits"] == 0 and cold["registries"] is True
    assert warm["hits"] == 1 and warm["misses"] == 0 and warm["registries"] is False
    assert list((tmp_path / "numba").rglob("*.nbi"))


EXIT_PROBE = """
import atexit, gc, sys
atexit.register(lambda: print("frozen", gc.get_freeze_count()))
sys.argv = ["hybridsim", "patch", sys.argv[1]]
from hybridsim.cli import main
rc = main()
print("rc", rc)
"""


def test_the_program_readies_its_exit_and_a_call_from_python_does_not(tmp_path, capsys):
    import gc

    from hybridsim.cli import main
    before = gc.get_freeze_count()
    assert main(["patch", str(RUNTAPES.parent / "patchboards" / "damped.yaml")]) == 0
    capsys.readouterr()
    assert gc.get_freeze_count() == before       # a test or script calling main keeps its heap
    r = subprocess.run([sys.executable, "-c", EXIT_PROBE, str(RUNTAPES.parent / "patchboards" / "damped.yaml")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[-2] == "rc 0"
    frozen = int(lines[-1].split()[1])
    assert frozen > 1000, lines       # the process's objects are left to the end of the process


def test_the_run_command_starts_its_chart_helper_before_importing_rich():
    probe = "import json, sys; import hybridsim.cli.run; print(json.dumps('rich' in sys.modules))"
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60,
                       check=True)
    assert json.loads(r.stdout.strip().splitlines()[-1]) is False


def _csv_cell_by_cell(header: list[str], columns: list[np.ndarray]) -> str:
    """The trace CSV as the csv module writes it, one ``repr(float)`` cell at a time."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in zip(*columns):
        w.writerow([repr(float(v)) for v in row])
    return buf.getvalue()


def test_the_trace_csv_reads_back_every_double_exactly(tmp_path):
    from hybridsim.report.files import write_csv
    rng = np.random.default_rng(7)
    special = np.array([-0.0, 0.0, math.nan, math.inf, -math.inf, 5e-324, -2.2250738585072014e-308,
                        1.7976931348623157e308, 0.1 + 0.2, 1.0 / 3.0])
    n = special.size * 30
    cols = [np.linspace(0.0, 2.0, n), np.tile(special, 30), rng.normal(size=n) * 1e-3,
            np.arange(n, dtype=np.int64)]
    header = ["t", "x", "noise", "k"]
    path = write_csv(tmp_path / "trace.csv", header, cols)
    text = path.read_text(encoding="utf-8")
    assert text == _csv_cell_by_cell(header, cols)
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == header and len(rows) == n + 1
    back = np.array([[float(v) for v in r] for r in rows[1:]])
    for j, c in enumerate(cols):
        want = np.asarray(c, dtype=float)
        # bit for bit, the sign of zero and NaN included
        assert np.array_equal(back[:, j].view(np.int64), want.view(np.int64)), header[j]
    # no temporary left beside it, and an empty trace is its header alone
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trace.csv"]
    assert write_csv(tmp_path / "empty.csv", ["t"], []).read_text() == "t\n"


def test_the_warm_run_benchmark_marks_every_step_in_order(tmp_path):
    """benchmarks/warm_run.py on one process of each kind: the whole processes measured, and
    one process's marks in the order a run reaches them, the helper's chart written before
    the parent's wait for it ends (both marks on the wall clock of one machine)."""
    root = RUNTAPES.parent
    md, js = tmp_path / "WARM.md", tmp_path / "warm.json"
    r = subprocess.run([sys.executable, str(root / "benchmarks" / "warm_run.py"), str(RUNTAPES / "harmonic.yaml"),
                        "--processes", "1", "--md", str(md), "--json", str(js)], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr
    doc = json.loads(js.read_text())
    for mode in ("default", "quiet"):
        w = doc["whole"][mode]
        assert w["wall_s"] > 0 and w["cpu_s"] > 0 and w["peak_rss_mb"] > 10
    at = doc["marks_s"]
    order = ["script", "helper_spawned", "imports", "tape", "setup", "kernel", "run", "trace", "chart",
             "files", "main", "end"]
    assert all(at[a] <= at[b] for a, b in zip(order, order[1:])), at
    assert at["helper_spawned"] <= at["h_start"] <= at["h_ready"] <= at["h_drawn"] <= at["chart"], at
    text = md.read_text()
    assert "harmonic.yaml --quiet" in text and "helper: matplotlib imported" in text


def test_the_warm_run_benchmark_refuses_a_missing_tape_with_one_error(tmp_path):
    missing = tmp_path / "no_such_tape.yaml"
    r = subprocess.run([sys.executable, str(RUNTAPES.parent / "benchmarks" / "warm_run.py"), str(missing),
                        "--md", str(tmp_path / "out.md")], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2
    assert "run tape not found" in r.stderr and str(missing) in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out.md").exists()
