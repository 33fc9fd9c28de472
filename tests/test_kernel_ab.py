"""benchmarks/kernel_ab.py, without timing: ``--dump`` writes the code generator's kernel
source, two equal sources pass the whole-run identity check (exit 0), and a source that
loses the lamps' peaks fails it (exit 1)."""
from __future__ import annotations

import importlib.util
import re

from conftest import ROOT

TAPE = str(ROOT / "runtapes" / "harmonic.yaml")


def _kernel_ab():
    spec = importlib.util.spec_from_file_location("kernel_ab", ROOT / "benchmarks" / "kernel_ab.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_dump_and_identity_check(tmp_path, capsys):
    from hybridsim.machine import codegen
    from hybridsim.machine.layout import Layout
    from hybridsim.tape.runtape import load_tape
    ab = _kernel_ab()
    src = tmp_path / "new.py"
    assert ab.main(["--tape", TAPE, "--dump", str(src)]) == 0
    patch = load_tape(TAPE).patch
    assert src.read_text() == codegen.straight_line_source(patch, Layout(patch))
    # the lazy intervals' peaks dropped: the lamps' peaks stay 0, so the run is not the same
    text, n = re.subn(r"^( +)pk(\d+) = pk\2 if pk\2 > abs\(s\2\) else abs\(s\2\)$", r"\1pass",
                      src.read_text(), flags=re.M)
    assert n > 0
    bad = tmp_path / "nopeaks.py"
    bad.write_text(text)
    assert ab.main([str(src), str(src), str(bad), "--tape", TAPE, "--passes", "1"]) == 1
    out = capsys.readouterr().out
    assert "1:new.py: the whole run bit for bit as 0:new.py: yes" in out
    assert "2:nopeaks.py: the whole run bit for bit as 0:new.py: NO" in out
    assert "1:new.py/0:new.py: median" in out
