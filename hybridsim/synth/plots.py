"""Plots of the design tools: phase-plane trajectories with switching curves, gain schedules."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from ..report.plots import pyplot, save_figure
from .gain_schedule import GainSchedule
from .phase_plane import PhasePlaneDesign, PhasePlaneRun


def phase_plane_plot(path: str | Path, design: PhasePlaneDesign,
                     runs: Mapping[str, PhasePlaneRun], rate_max: float, *,
                     title: str = "") -> Path:
    """``e2`` over ``e1`` for each run, with the switching curve and the dead-band curves.

    A second panel shows the jet commands over time, where a limit cycle shows
    as firing that never stops.
    """
    plt = pyplot()
    fig, (ax, ax_u) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [3, 2]})
    e2 = np.linspace(-rate_max, rate_max, 801)
    curve = design.switching_curve(e2)
    ax.plot(curve, e2, "k-", lw=1.2, label="switching curve s = 0")
    if design.dead_band > 0:
        for sign in (-1, 1):
            ax.plot(curve + sign * design.dead_band, e2, "k:", lw=0.8,
                    label="dead band s = ±E_d" if sign > 0 else None)
    for (name, run), color in zip(runs.items(), ("tab:red", "tab:blue", "tab:green", "tab:purple")):
        ax.plot(run.e1, run.e2, color=color, lw=1.0, label=name)
        ax_u.step(run.t, run.u, where="post", color=color, lw=0.8, label=name)
    ax.axhline(0, color="0.6", lw=0.5)
    ax.axvline(0, color="0.6", lw=0.5)
    if design.dead_band > 0:
        # zoom on the dead band, where a limit cycle lives
        zoom = ax.inset_axes([0.06, 0.06, 0.36, 0.36])
        box = 2.5 * design.dead_band
        e2z = np.linspace(-box, box, 401) * np.sqrt(2 * design.levels[0] / box) / 2.5
        cz = design.switching_curve(e2z)
        zoom.plot(cz, e2z, "k-", lw=0.8)
        for sign in (-1, 1):
            zoom.plot(cz + sign * design.dead_band, e2z, "k:", lw=0.6)
        for (name, run), color in zip(runs.items(), ("tab:red", "tab:blue", "tab:green",
                                                     "tab:purple")):
            zoom.plot(run.e1, run.e2, color=color, lw=0.7)
        zoom.set_xlim(-box, box)
        zoom.set_ylim(e2z[0], e2z[-1])
        zoom.tick_params(labelsize=6)
        zoom.set_title("dead band", fontsize=7)
        zoom.grid(True, lw=0.3)
    ax.set_xlabel("error e1 [rad]")
    ax.set_ylabel("error rate e2 [rad/s]")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax_u.set_xlabel("time [s]")
    ax_u.set_ylabel("jet acceleration u [rad/s²]")
    ax_u.grid(True, lw=0.3)
    ax_u.legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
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
