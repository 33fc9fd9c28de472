"""The suite keeps out of the user's files: a pytest run under the suite's conftest, with HOME
and the working directory pointed at empty temporary directories, compiles a kernel (in
process and in a subprocess), draws a figure and runs a hypothesis test — and afterwards
HOME and the working directory are still empty, and the compiled code is in the run's own
base temporary directory."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import ROOT

CHILD_TEST = '''
import os, subprocess, sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from hypothesis import given, strategies as st

from conftest import console_for


def test_compile_plot_and_subprocess(tmp_path):
    cache = Path(os.environ["HYBRIDSIM_CACHE"])
    assert cache.is_relative_to(tmp_path.parent), (cache, tmp_path)
    c = console_for({"id": "x", "type": "integrator", "ic": 1.0, "inputs": ["k"]},
                    {"id": "k", "type": "pot", "setting": 0.5, "input": "x"}, step=0.01)
    c.operate(10)
    r = subprocess.run([sys.executable, "-c",
                        "from hybridsim.machine.cache import cache_root; print(cache_root())"],
                       capture_output=True, text=True, check=True)
    assert Path(r.stdout.strip()) == cache
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    fig.savefig(tmp_path / "f.png")


@given(st.integers(0, 10))
def test_hypothesis(n):
    assert n >= 0
'''


def test_a_suite_run_writes_nothing_outside_its_temporary_directory(tmp_path):
    suite, home, work, base = (tmp_path / d for d in ("suite", "home", "work", "base"))
    for d in (suite, home, work):
        d.mkdir()
    shutil.copy(ROOT / "tests" / "conftest.py", suite / "conftest.py")
    (suite / "test_child.py").write_text(CHILD_TEST)
    env = {k: v for k, v in os.environ.items()
           if k not in ("HYBRIDSIM_TEST_CACHE", "HYBRIDSIM_CACHE", "NUMBA_CACHE_DIR", "MPLCONFIGDIR",
                        "XDG_CACHE_HOME", "XDG_CONFIG_HOME", "PYTEST_ADDOPTS")
           and not k.startswith("PYTEST_XDIST")}
    env["HOME"] = str(home)
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                        f"--rootdir={suite}", f"--basetemp={base}", str(suite)],
                       cwd=work, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 passed" in r.stdout, r.stdout
    assert sorted(p.relative_to(home) for p in home.rglob("*")) == []
    assert sorted(p.relative_to(work) for p in work.rglob("*")) == []
    cache = base / "hybridsim-cache"
    assert list((cache / "kernels").glob("hybridsim_kernel_*.py"))
    assert list((cache / "numba").rglob("*.nbi"))
