"""The one-page HTML run report: written beside the PNGs by ``hybridsim run``, with its
tables, and — rendered in headless Chromium where it is installed (``.ci/run`` installs
it from the OS packages) — every plot loads; a missing plot is said on the page."""
from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from hybridsim.cli import main

ROOT = Path(__file__).resolve().parent.parent
BUILT = ROOT / "runtapes" / "problems" / "built" / "damped.yaml"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _run(tmp_path: Path) -> Path:
    assert main(["run", str(BUILT), "--out", str(tmp_path), "--quiet"]) == 0
    page = tmp_path / "damped_report.html"
    assert page.is_file()
    return page


def _dom(page: Path) -> str:
    with tempfile.TemporaryDirectory() as profile:
        r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                            "--no-first-run", "--disable-background-networking", "--disable-component-update",
                            "--disable-sync", f"--user-data-dir={profile}", "--virtual-time-budget=5000",
                            "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120)
    return r.stdout


def test_the_page_holds_every_section_and_links_the_plots_beside_it(tmp_path):
    text = _run(tmp_path).read_text(encoding="utf-8")
    for tid in ("summary", "overloads", "pots", "static_check", "dynamic_check"):
        assert f'id="{tid}"' in text, tid
    imgs = re.findall(r'<img src="([^"]+)"', text)
    assert imgs == ["damped_strip.png", "dynamic_check.png"]
    assert all((tmp_path / i).is_file() for i in imgs)
    assert "<td>kc</td>" in text and "poorly scaled" in text        # the pot listing's flag
    assert "/../" not in text                                       # paths normalised


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")
def test_in_a_browser_every_plot_loads_and_a_missing_one_is_said(tmp_path):
    page = _run(tmp_path)
    dom = _dom(page)
    assert 'data-images="2/2"' in dom
    assert dom.count("<table") >= 5
    (tmp_path / "dynamic_check.png").unlink()
    dom = _dom(page)
    assert 'data-images="1/2"' in dom and "1 of 2 plots could not be loaded" in dom
