"""The strip chart's helper process (hybridsim.report.chart_process) and what a ``hybridsim
run`` imports before its machine is set up: the helper's chart is the in-process chart byte
for byte, a dead helper or a failing chart falls back to (or fails as) the in-process one,
and importing the run command pulls in none of numba, scipy, matplotlib.  Checked by file
contents and by what a fresh interpreter has imported, never by a clock."""
from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

from hybridsim.errors import HybridsimError
from hybridsim.report.chart_process import ChartProcess
from hybridsim.report.plots import strip_chart


def _trace():
    t = np.linspace(0.0, 4.0, 801)
    return t, {"x": 0.8 * np.sin(2.0 * t), "v": np.cos(3.0 * t) * np.exp(-0.2 * t)}


KW = dict(title="helper chart — completed", events=[(1.5, "x"), (2.0, "overrun")],
          engineering={"x": (2.5, "x [m]")})


def test_the_helpers_chart_is_the_in_process_chart_byte_for_byte(tmp_path):
    t, ch = _trace()
    here = strip_chart(tmp_path / "here.png", t, ch, **KW)
    with ChartProcess.spawn() as charts:
        there = charts.strip_chart(tmp_path / "there.png", t, ch, **KW)
        again = charts.strip_chart(tmp_path / "again.png", t, {"x": ch["x"]}, title="one pen")
        assert charts.drawn == 2           # both drawn by the helper, none fell back
    assert there == tmp_path / "there.png"
    assert there.read_bytes() == here.read_bytes()
    assert there.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert again.read_bytes() == strip_chart(tmp_path / "again_here.png", t, {"x": ch["x"]},
                                             title="one pen").read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["again.png", "again_here.png", "here.png",
                                                          "there.png"]   # no temporaries left


def test_a_dead_helper_means_the_chart_is_drawn_here(tmp_path):
    t, ch = _trace()
    charts = ChartProcess.spawn()
    charts._proc.kill()
    charts._proc.wait()
    path = charts.strip_chart(tmp_path / "chart.png", t, ch, **KW)
    charts.close()
    assert charts.drawn == 0
    assert path.read_bytes() == strip_chart(tmp_path / "ref.png", t, ch, **KW).read_bytes()


def test_a_chart_that_fails_in_the_helper_fails_here_as_it_would_have(tmp_path):
    t, ch = _trace()
    (tmp_path / "file").write_text("not a directory")
    with pytest.raises(HybridsimError) as here:
        strip_chart(tmp_path / "file" / "chart.png", t, ch)
    with ChartProcess.spawn() as charts:
        with pytest.raises(HybridsimError) as there:
            charts.strip_chart(tmp_path / "file" / "chart.png", t, ch)
        assert charts.drawn == 0
        # the helper lives on after a failed chart and draws the next one
        assert charts.strip_chart(tmp_path / "ok.png", t, ch).is_file() and charts.drawn == 1
    assert type(there.value) is type(here.value) and str(there.value) == str(here.value)


def test_close_ends_a_helper_that_was_never_given_a_chart():
    charts = ChartProcess.spawn()
    charts.close()              # at once: killed, not waited for while it imports matplotlib
    assert charts._proc.returncode is not None
    assert charts.wait_ready() is False


def test_a_paced_run_waits_for_the_helpers_import_before_its_clock_starts(tmp_path):
    with ChartProcess.spawn() as charts:
        assert charts.wait_ready() is True and charts.wait_ready() is True   # said once, kept
        assert charts._proc.poll() is None       # idle, waiting for a chart
        t, ch = _trace()
        assert charts.strip_chart(tmp_path / "c.png", t, ch).is_file() and charts.drawn == 1


def test_no_helper_once_this_process_has_matplotlib():
    import matplotlib.figure  # noqa: F401 - the condition under test
    assert ChartProcess.start() is None


PROBE = """
import json, sys
import hybridsim.cli.run
print(json.dumps(sorted(m for m in ("numpy", "numba", "scipy", "matplotlib", "llvmlite")
                        if m in sys.modules)))
"""


def test_the_run_command_imports_no_numba_scipy_or_matplotlib_before_it_runs():
    """So that ``hybridsim run`` starts the chart's helper before the seconds of numba's
    import and kernel load, which the helper's matplotlib import then overlaps."""
    r = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=60,
                       check=True)
    assert json.loads(r.stdout.strip().splitlines()[-1]) == []


def test_hybridsim_run_writes_the_chart_the_api_draws_in_process(tmp_path):
    """The command line (helper drawn) and the API without a helper leave the same files."""
    from pathlib import Path
    import hybridsim.api as api
    tape = Path(__file__).resolve().parent.parent / "runtapes" / "harmonic.yaml"
    r = subprocess.run([sys.executable, "-m", "hybridsim.cli", "run", str(tape), "--quiet",
                        "--out", str(tmp_path / "cli")], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        api.run(tape, out=tmp_path / "api")
    for name in ("harmonic_strip.png", "harmonic_trace.csv"):
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "api" / name).read_bytes(), name
