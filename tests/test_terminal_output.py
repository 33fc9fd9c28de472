"""Output that is not a terminal keeps every table whole (no cell cut to a terminal's width,
no ellipsis), in plain ASCII, and shows paths normalised."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from hybridsim.cli import main
from hybridsim.report.terminal import console, normalise_paths, shown_path

#: ids far longer than a terminal's 80 columns allow a table row
LONG = {name: name + "_" + "x" * 70 for name in ("position", "velocity", "minus_velocity", "spring_pot")}

PATCH = f"""\
patchboard: a patch whose component ids are long enough to overflow any terminal
components:
  - {{id: {LONG['position']}, type: integrator, ic: 0.5, inputs: [{LONG['minus_velocity']}]}}
  - {{id: {LONG['velocity']}, type: integrator, inputs: [{LONG['spring_pot']}]}}
  - {{id: {LONG['minus_velocity']}, type: inverter, inputs: [{LONG['velocity']}]}}
  - {{id: {LONG['spring_pot']}, type: pot, setting: 0.5, input: {LONG['position']}}}
"""

TAPE = f"""\
runtape: 1
name: a tape with long pot names
patchboard: p.yaml
pots: {{{LONG['spring_pot']}: 0.25}}
run: {{length: 1.0, step: 0.01, interrupt: 0.1}}
"""


@pytest.fixture(autouse=True)
def _no_forced_terminal(monkeypatch):
    for var in ("FORCE_COLOR", "TTY_COMPATIBLE", "COLUMNS"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("COLUMNS", "80")     # what a terminal (or CI) would say: it must not cut


def _rows_with(out: str, word: str) -> list[str]:
    return [ln for ln in out.splitlines() if word in ln]


def _assert_whole(out: str) -> None:
    assert "…" not in out and "..." not in out, out
    for name, long in LONG.items():
        rows = _rows_with(out, long)
        assert rows, f"{name}: {long} is not printed whole:\n{out}"


def test_patch_listing_piped_keeps_every_id_whole(tmp_path, capsys):
    (tmp_path / "p.yaml").write_text(PATCH, encoding="utf-8")
    assert main(["patch", str(tmp_path / "p.yaml")]) == 0
    out = capsys.readouterr().out
    _assert_whole(out)
    # one row per component: the id, its type and its first input on one line
    row = _rows_with(out, "| " + LONG["velocity"])[0]
    assert "integrator" in row and LONG["spring_pot"] in row
    assert len(row) > 200          # wider than PIPE_WIDTH: the table is not narrowed to the console
    # plain ASCII rules, no box-drawing characters
    assert not any(ch in out for ch in "─│┃━┏┓└┘")
    assert any(set(ln.replace("|", "")) == {"-"} for ln in out.splitlines()), out


def test_pot_listing_piped_keeps_every_cell(tmp_path, capsys):
    (tmp_path / "p.yaml").write_text(PATCH, encoding="utf-8")
    (tmp_path / "t.yaml").write_text(TAPE, encoding="utf-8")
    assert main(["pots", str(tmp_path / "t.yaml")]) == 0
    out = capsys.readouterr().out
    row = _rows_with(out, LONG["spring_pot"] + " ")[0]
    cells = [c.strip() for c in row.split("|")]
    assert cells[0] == LONG["spring_pot"] and cells[1] == "pot" and cells[2] == LONG["velocity"]
    assert "0.2500" in row      # the dialled setting, on the same line as the long id


def test_piped_subprocess_output_is_whole(tmp_path):
    """A real pipe (another process, stdout a pipe, no COLUMNS): same result."""
    (tmp_path / "p.yaml").write_text(PATCH, encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "TTY_COMPATIBLE", "COLUMNS")}
    r = subprocess.run([sys.executable, "-c", "import sys; from hybridsim.cli import main; sys.exit(main(sys.argv[1:]))",
                        "patch", str(tmp_path / "p.yaml")],
                       capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    _assert_whole(r.stdout)


def test_a_long_line_is_not_wrapped_when_piped(capsys):
    words = " ".join(f"word{i}" for i in range(120))       # ~900 characters
    console().print(words)
    assert capsys.readouterr().out == words + "\n"


def test_a_terminal_still_gets_boxes_and_its_width():
    import io
    buf = io.StringIO()
    con = console(file=buf, force_terminal=True, width=60, color_system=None)
    from rich.table import Table
    t = Table("id", "kind")
    t.add_row(LONG["position"], "integrator")
    con.print(t)
    out = buf.getvalue()
    assert max(len(ln) for ln in out.splitlines()) <= 60
    assert LONG["position"] not in out          # folded or cut to the terminal, as rich does


def test_shown_path_normalises_and_prefers_the_shorter(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert shown_path("./a/../b/c.yaml") == os.path.join("b", "c.yaml")
    assert shown_path(tmp_path / "out" / "x.json") == os.path.join("out", "x.json")
    far = Path("/") / "opt" / "elsewhere" / "x.json"      # relative would be longer: stays absolute
    assert shown_path(far) == str(far)
    assert shown_path(str(tmp_path / "a" / ".." / "b")) == "b"


def test_paths_in_printed_text_are_normalised(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = (f"wrote {tmp_path}/out/./r.json, {tmp_path}/out/x/../p.png. "
            "Equations x/X + rad/s, url http://host/a/b stay; ./c/../d.csv: line 3")
    assert normalise_paths(text) == ("wrote out/r.json, out/p.png. "
                                     "Equations x/X + rad/s, url http://host/a/b stay; d.csv: line 3")


def test_tape_build_prints_the_normalised_tape_path(tmp_path, monkeypatch, capsys, root):
    import shutil
    for d in ("runtapes/problems", "patchboards/scaled"):
        shutil.copytree(root / d, tmp_path / d)
    monkeypatch.chdir(tmp_path)
    out_arg = str(tmp_path / "runtapes" / "problems" / "built" / ".." / "x" / "." / "damped.yaml")
    assert main(["tape", "build", "runtapes/problems/damped.yaml", "-o", out_arg, "--quiet"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "run tape written: " + os.path.join("runtapes", "problems", "x", "damped.yaml") + " " in out, out
    # built again from the same problem: nothing is written, and it says so
    assert main(["tape", "build", "runtapes/problems/damped.yaml", "-o", out_arg, "--quiet"]) == 0
    again = " ".join(capsys.readouterr().out.split())
    assert again == "run tape unchanged: " + os.path.join("runtapes", "problems", "x", "damped.yaml"), again
