"""Plots of the design tools: phase-plane trajectories with switching curves, gain schedules."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from ..report.plots import draw_traces, pyplot, save_figure
from .gain_schedule import GainSchedule
from .phase_plane import PhasePlaneDesign, PhasePlaneRun


RUN_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown")


def _curves(ax, design: PhasePlaneDesign, e2: np.ndarray, *, scale: float = 1.0, lw: float = 1.2) -> list:
    """The switching curve and the dead-band curves of ``design`` over the rates ``e2``
    (``scale``: plot units per radian); returns the legend handles."""
    curve = design.switching_curve(e2)
    handles = ax.plot(curve * scale, e2 * scale, "k-", lw=lw, label="switching curve s = 0")
    if design.dead_band > 0:
        for sign in (-1, 1):
            h = ax.plot((curve + sign * design.dead_band) * scale, e2 * scale, "k:", lw=0.7 * lw,
                        label="dead band s = ±E_d")
        handles += h
    return handles


def _legend_below(fig, entries: dict[str, tuple[object, str]], extra: list | None = None) -> None:
    """One legend for the figure, outside every panel (below them)."""
    handles = list(extra or []) + [h for h, _ in entries.values()]
    labels = [h.get_label() for h in (extra or [])] + [lab for _, lab in entries.values()]
    fig.legend(handles, labels, loc="outside lower center", ncol=2 if len(handles) > 3 else len(handles),
               fontsize=7, frameon=False)


def phase_plane_plot(path: str | Path, design: PhasePlaneDesign,
                     runs: Mapping[str, PhasePlaneRun], rate_max: float, *,
                     title: str = "") -> Path:
    """``e2`` over ``e1`` for each run with the switching and dead-band curves, a zoom on the
    dead band (where a limit cycle lives) and the jet commands over time — three panels
    side by side, the legend below them, outside the data.  A run that would lie on
    another's pixels (the compensated run on the run without delay) is dashed over it and
    the legend says so (:func:`~hybridsim.report.plots.draw_traces`)."""
    plt = pyplot()
    zoomed = design.dead_band > 0
    fig, axes = plt.subplots(1, 3 if zoomed else 2, figsize=(15 if zoomed else 12, 5.6), layout="constrained",
                             gridspec_kw={"width_ratios": [3, 2, 2] if zoomed else [3, 2]})
    ax, ax_u = axes[0], axes[-1]
    colours = {name: RUN_COLOURS[i % len(RUN_COLOURS)] for i, name in enumerate(runs)}
    curves = _curves(ax, design, np.linspace(-rate_max, rate_max, 801))
    entries = draw_traces(ax, {n: (r.e1, r.e2) for n, r in runs.items()}, colours)
    ax.axhline(0, color="0.6", lw=0.5)
    ax.axvline(0, color="0.6", lw=0.5)
    ax.set_xlabel("error e1 [rad]")
    ax.set_ylabel("error rate e2 [rad/s]")
    ax.set_title("phase plane", fontsize=9)
    ax.grid(True, lw=0.3)
    if zoomed:
        zoom = axes[1]
        box = 2.5 * design.dead_band
        e2z = np.linspace(-box, box, 401) * np.sqrt(2 * design.levels[0] / box) / 2.5
        _curves(zoom, design, e2z, lw=0.8)
        extent = (2 * box, float(e2z[-1] - e2z[0]))
        inside = {}
        for n, r in runs.items():      # the part of each run in the box, on a common sample set
            keep = (np.abs(r.e1) <= box) & (np.abs(r.e2) <= e2z[-1])
            inside[n] = (np.where(keep, r.e1, np.nan), np.where(keep, r.e2, np.nan))
        zoom_entries = draw_traces(zoom, inside, colours, lw=0.8, extent=extent)
        zoom.set_xlim(-box, box)
        zoom.set_ylim(e2z[0], e2z[-1])
        zoom.set_xlabel("error e1 [rad]")
        zoom.set_title("dead band (zoom)", fontsize=9)
        zoom.grid(True, lw=0.3)
        _note_panel(zoom, zoom_entries, entries)
    u_entries = draw_traces(ax_u, {n: (r.t, r.u) for n, r in runs.items()}, colours, step=True, lw=0.8)
    _note_panel(ax_u, u_entries, entries)
    ax_u.set_xlabel("time [s]")
    ax_u.set_ylabel("jet acceleration u [rad/s²]")
    ax_u.set_title("jet commands", fontsize=9)
    ax_u.grid(True, lw=0.3)
    _legend_below(fig, entries, curves[:2])
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)


def _note_panel(ax, here: dict[str, tuple[object, str]], main: dict[str, tuple[object, str]]) -> None:
    """A panel whose coinciding traces differ from the main panel's says which, under it."""
    notes = [lab for name, (_, lab) in here.items() if lab != name and lab != main[name][1]
             and "dashed over" in lab]
    if notes:
        ax.text(0.0, -0.13, "\n".join(notes), transform=ax.transAxes, fontsize=6, va="top", color="0.25")


def phase_plane_axes_plot(path: str | Path, designs: Mapping[str, PhasePlaneDesign],
                          runs: Mapping[str, object], *, names: Mapping[str, str] | None = None,
                          title: str = "") -> Path:
    """The three coupled axes (:class:`~hybridsim.synth.phase_plane_axes.AxesRun` per case): one
    phase-plane panel per axis (rate over attitude error, degrees) with that axis's switching
    and dead-band curves, the cases in one colour each; the legend below the panels.  A case
    that lies on another's pixels on an axis is dashed over it and the panel says so."""
    plt = pyplot()
    axes_ids = list(designs)
    names = names or {a: a for a in axes_ids}
    fig, axs = plt.subplots(1, len(axes_ids), figsize=(5 * len(axes_ids), 5.2), layout="constrained",
                            squeeze=False)
    colours = {name: RUN_COLOURS[i % len(RUN_COLOURS)] for i, name in enumerate(runs)}
    deg = float(np.degrees(1.0))
    curves: list = []
    for ax, a in zip(axs[0], axes_ids):
        series = {n: (r.axes[a].e1 * deg, r.axes[a].e2 * deg) for n, r in runs.items()}
        rate = max(float(np.nanmax(np.abs(s[1]))) for s in series.values()) / deg
        curves = _curves(ax, designs[a], np.linspace(-1.1 * rate, 1.1 * rate, 401) if rate > 0
                         else np.zeros(2), scale=deg, lw=0.9) or curves
        entries = draw_traces(ax, series, colours)
        ax.relim()
        xs = np.concatenate([s[0] for s in series.values()])
        ys = np.concatenate([s[1] for s in series.values()])
        pad_x, pad_y = 0.08 * max(np.ptp(xs), 1e-6), 0.08 * max(np.ptp(ys), 1e-6)
        ax.set_xlim(np.nanmin(xs) - pad_x, np.nanmax(xs) + pad_x)
        ax.set_ylim(np.nanmin(ys) - pad_y, np.nanmax(ys) + pad_y)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.axvline(0, color="0.6", lw=0.5)
        ax.set_title(names[a], fontsize=9)
        ax.set_xlabel("attitude error [deg]")
        ax.grid(True, lw=0.3)
        notes = [lab for n, (_, lab) in entries.items() if lab != n]
        if notes:
            ax.text(0.0, -0.12, "\n".join(notes), transform=ax.transAxes, fontsize=6, va="top", color="0.25")
    from matplotlib.lines import Line2D
    axs[0, 0].set_ylabel("rate [deg/s]")
    _legend_below(fig, {n: (Line2D([], [], color=colours[n], lw=1.2), n) for n in runs}, curves[:2])
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)


def schedule_plot(path: str | Path, schedule: GainSchedule, *, title: str = "") -> Path:
    """One panel per gain column over table time (straight lines between table points)."""
    plt = pyplot()
    names = [n for n, col in schedule.columns.items() if np.any(col != 0.0)]
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 1.3 * len(names) + 1),
                             squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(schedule.time, schedule.columns[name], "o-", ms=2.5, lw=1.0)
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("table time [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def pole_map(path: str | Path, poles: Mapping[str, np.ndarray], *, title: str = "") -> Path:
    """Open-loop poles per case in the s-plane: a close-up (|s| < 5) and the far field
    (seed 001 Figs. 4-5), with lines of constant damping."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    cmap = plt.get_cmap("viridis")
    for ax, lim in zip(axes, (5.0, None)):
        for i, (name, p) in enumerate(poles.items()):
            p = np.asarray(p)
            sel = p if lim is None else p[np.abs(p) <= lim]
            ax.plot(sel.real, sel.imag, "x", color=cmap(i / max(1, len(poles) - 1)), ms=6, label=name)
        ymax = lim if lim is not None else max(1.0, max(float(np.max(np.abs(np.asarray(p).imag)))
                                                        for p in poles.values()) * 1.1)
        for zeta in (0.05, 0.2, 0.5, 0.7, 0.9):
            r = np.linspace(0, ymax / np.sqrt(1 - zeta ** 2), 50)
            ax.plot(-zeta * r, r * np.sqrt(1 - zeta ** 2), ":", color="0.7", lw=0.6)
        ax.axvline(0, color="0.5", lw=0.5)
        ax.set_ylim(-0.05 * ymax, ymax)
        if lim is not None:
            ax.set_xlim(-lim, 0.5)
        ax.set_xlabel("Re s [1/s]")
        ax.set_ylabel("Im s [rad/s]")
        ax.grid(True, lw=0.3)
        ax.set_title("close-up range" if lim is not None else "far-field range", fontsize=9)
    axes[0].legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def bode_plot(path: str | Path, omega: np.ndarray, curves: Mapping[str, np.ndarray], *,
              title: str = "") -> Path:
    """Amplitude [dB] and phase [deg] over frequency for each curve (seed 001 Fig. 6)."""
    plt = pyplot()
    fig, (ax_a, ax_p) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, G in curves.items():
        G = np.asarray(G)
        ax_a.semilogx(omega, 20 * np.log10(np.abs(G)), lw=1.0, label=name)
        ax_p.semilogx(omega, np.degrees(np.unwrap(np.angle(G))), lw=1.0, label=name)
    ax_a.set_ylabel("amplitude [dB]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("ω [rad/s]")
    for ax in (ax_a, ax_p):
        ax.grid(True, which="both", lw=0.3)
    ax_a.legend(fontsize=8)
    if title:
        ax_a.set_title(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def overlay_chart(path: str | Path, t: np.ndarray, channels: Mapping[str, Mapping[str, np.ndarray]]) -> Path:
    """One panel per channel, the labelled curves of each overlaid (flights compared)."""
    plt = pyplot()
    fig, axes = plt.subplots(len(channels), 1, figsize=(9, 1.8 * len(channels)), sharex=True,
                             squeeze=False)
    for ax, (name, curves) in zip(axes[:, 0], channels.items()):
        for label, y in curves.items():
            ax.plot(t, y, lw=1.0, label=label)
        ax.set_ylabel(name, fontsize=7)
        ax.grid(True, lw=0.3)
    axes[0, 0].legend(fontsize=7)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return save_figure(fig, path)


def position_hold_plot(path: str | Path, hold: Mapping[str, dict], position: tuple[str, str]) -> Path:
    """Seed Fig. 13: the load's position (east, north) in position hold, one curve per
    turbulence level."""
    nx, ny = position
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 6))
    for level, r in hold.items():
        ax.plot(r[ny]["trace"], r[nx]["trace"], lw=0.7, label=f"{level} (σ {r['sigma']:g} m/s)")
    ax.set_xlabel(f"east: {ny}")
    ax.set_ylabel(f"north: {nx}")
    ax.set_aspect("equal", "datalim")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
    ax.set_title("load position in position hold, turbulence levels", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)
