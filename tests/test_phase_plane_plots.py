"""Phase-plane plots hide no trace under another (coinciding traces are found, dashed over
each other and named in the legend) and keep the legend outside the data."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hybridsim.report import plots as rp
from hybridsim.report.plots import coinciding_traces, draw_traces, pyplot
from hybridsim.synth import plots as sp
from hybridsim.synth.phase_plane import PhasePlaneDesign, simulate
from hybridsim.synth.phase_plane_axes import inertia_matrix, simulate_axes


def _circle(t0: float = 0.0, n: int = 400, r: float = 1.0, arc: float = 2 * np.pi):
    s = t0 + np.linspace(0.0, arc, n)
    return r * np.cos(s), r * np.sin(s)


def test_coinciding_is_geometric_and_names_the_first_of_the_group():
    series = {
        "a": _circle(),
        "same": _circle(),                                   # equal sample by sample
        "shifted": _circle(0.3),                              # the same path, reached later
        "part": _circle(arc=np.pi, n=200),                    # half of it
        "bigger": _circle(r=1.05),                            # 2.5 % of the extent away: visible
    }
    got = coinciding_traces(series)
    assert got == {"same": ("a", True), "shifted": ("a", False), "part": ("a", False)}
    # the threshold is a fraction of the extent shown: the same 2.5 % gap hides on a panel 20x wider
    assert "bigger" in coinciding_traces(series, extent=(40.0, 40.0))


def test_a_trace_off_by_more_than_the_tolerance_is_not_merged():
    x = np.linspace(0, 1, 300)
    base = {"a": (x, x ** 2)}
    near = {**base, "b": (x, x ** 2 + 0.5 * rp.SAME_TRACE)}
    far = {**base, "b": (x, x ** 2 + 3 * rp.SAME_TRACE)}
    assert coinciding_traces(near) == {"b": ("a", False)}
    assert coinciding_traces(far) == {}


def test_draw_traces_dashes_the_later_trace_and_says_so():
    plt = pyplot()
    fig, ax = plt.subplots()
    series = {"no delay": _circle(), "compensated": _circle(0.2), "uncompensated": _circle(r=1.3),
              "at rest": (np.zeros(50), np.zeros(50))}
    got = draw_traces(ax, series, {"no delay": "r", "compensated": "g", "uncompensated": "b", "at rest": "k"})
    assert list(got) == list(series)
    labels = {n: lab for n, (_, lab) in got.items()}
    assert labels["no delay"] == "no delay" and labels["uncompensated"] == "uncompensated"
    assert labels["compensated"] == "compensated (≈ no delay: dashed over it)"
    assert labels["at rest"].startswith("at rest (stays at 0, 0)")
    assert got["no delay"][0].get_linestyle() == "-"
    assert got["compensated"][0].get_linestyle() == "--"          # a dash pattern
    assert got["uncompensated"][0].get_linestyle() == "-"
    assert got["at rest"][0].get_marker() == "o"
    plt.close(fig)


@pytest.fixture
def captured(monkeypatch):
    """The figures the synth plots save (drawn, so that extents are known)."""
    figs = []
    real = sp.save_figure

    def keep(fig, path):
        fig.canvas.draw()
        figs.append(fig)
        return real(fig, path)
    monkeypatch.setattr(sp, "save_figure", keep)
    return figs


def _legend_outside_every_panel(fig) -> list[str]:
    assert len(fig.legends) == 1
    leg = fig.legends[0]
    box = leg.get_window_extent()
    for ax in fig.axes:
        assert not box.overlaps(ax.get_window_extent()), "the legend sits on a panel"
    assert not any(ax.get_legend() for ax in fig.axes)
    return [t.get_text() for t in leg.get_texts()]


def test_one_axis_plot_dashes_the_compensated_run_over_the_run_without_delay(tmp_path, captured):
    design = PhasePlaneDesign(levels=(0.005,), dead_band=0.0087, hysteresis=0.0017, rate_dead_band=1e-4,
                              delay=0.14, compensate=True)
    runs = {"no delay": replace(design, delay=0.0, compensate=False),
            "delay 0.14 s, uncompensated": replace(design, compensate=False),
            "delay 0.14 s, compensated": design}
    results = {n: simulate(d, 0.17453, 0.0, 45.0, 0.01) for n, d in runs.items()}
    # the compensated path lies on the undelayed one (the runs differ sample by sample: it fires
    # a delay earlier), the uncompensated one overshoots the curve
    assert not np.allclose(results["no delay"].e2, results["delay 0.14 s, compensated"].e2)
    sp.phase_plane_plot(tmp_path / "pp.png", design, results, 0.05, title="pitch")
    assert (tmp_path / "pp.png").stat().st_size > 10_000
    fig = captured[0]
    texts = _legend_outside_every_panel(fig)
    assert "delay 0.14 s, compensated (≈ no delay: dashed over it)" in texts
    assert "no delay" in texts and "delay 0.14 s, uncompensated" in texts
    assert "switching curve s = 0" in texts
    assert [a.get_title() for a in fig.axes] == ["phase plane", "dead band (zoom)", "jet commands"]


def test_three_axis_plot_has_a_panel_per_axis_and_names_what_coincides(tmp_path, captured):
    I = inertia_matrix(2.007e6, 1.41e7, 1.33e7, 2.0e5)
    base = {a: PhasePlaneDesign(levels=(lv,), dead_band=0.0087, hysteresis=0.0017, rate_dead_band=1e-4,
                                delay=0.14, compensate=True)
            for a, lv in {"x": 0.006, "y": 0.0053, "z": 0.0056}.items()}
    e0 = {"x": 0.1, "y": 0.0, "z": 0.05}             # pitch starts (and stays) at rest
    cases = {"no delay": {a: replace(d, delay=0.0, compensate=False) for a, d in base.items()},
             "uncompensated": {a: replace(d, compensate=False) for a, d in base.items()},
             "compensated": base}
    runs = {n: simulate_axes(ds, I, e0, t_end=20.0, dt=0.01) for n, ds in cases.items()}
    sp.phase_plane_axes_plot(tmp_path / "axes.png", base, runs, names={"x": "roll", "y": "pitch", "z": "yaw"})
    fig = captured[0]
    texts = _legend_outside_every_panel(fig)
    assert {"no delay", "uncompensated", "compensated"} <= set(texts)
    assert [a.get_title() for a in fig.axes] == ["roll", "pitch", "yaw"]
    pitch = fig.axes[1]
    notes = " ".join(t.get_text() for t in pitch.texts)
    # three runs at rest in pitch: one marker, the other two on it, and the panel says so
    assert "uncompensated (= no delay: dashed over it)" in notes
    assert "compensated (= no delay: dashed over it)" in notes
