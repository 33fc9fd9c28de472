"""Strip charts and other plots, as PNG files (matplotlib, Agg backend)."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .files import write_atomic


def pyplot():
    """matplotlib's pyplot on the Agg backend (files only, no screen needed)."""
    import matplotlib
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG, whole or not at all, and close it."""
    plt = pyplot()

    def _w(p: Path) -> None:
        fig.savefig(p, format="png", dpi=100)
    try:
        return write_atomic(path, _w)
    finally:
        plt.close(fig)


def strip_chart(path: str | Path, t: np.ndarray, channels: Mapping[str, np.ndarray], *,
                title: str = "", overlay: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None,
                xlabel: str = "problem time [s]", ylabel: str = "MU",
                limits: tuple[float, float] | None = (-1.0, 1.0),
                events: Sequence[tuple[float, str]] = (),
                labels: tuple[str, str] = ("hybrid", "digital")) -> Path:
    """One pen per channel, stacked like a strip-chart recorder.

    ``overlay`` maps a channel name to ``(t_ref, y_ref)`` drawn dashed on the same
    pen (dynamic check: digital simulation over hybrid run).  ``limits`` draws the
    ±1 MU overload lines; ``events`` marks times (overloads, overruns); ``labels`` name
    the pen and the overlay in the legend (optimum over baseline: ``("optimum", "baseline")``).
    """
    plt = pyplot()
    names = list(channels)
    n = max(1, len(names))
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(9, min(1.6 * n + 1.2, 30)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(t, channels[name], lw=1.0, color="tab:blue", label=labels[0] if overlay else None)
        if overlay and name in overlay:
            tr, yr = overlay[name]
            ax.plot(tr, yr, lw=1.0, ls="--", color="tab:red", label=labels[1])
        if limits is not None:
            for lim in limits:
                ax.axhline(lim, color="0.7", lw=0.6, ls=":")
        for te, _label in events:
            ax.axvline(te, color="tab:orange", lw=0.6)
        ax.set_ylabel(name, rotation=0, ha="right", va="center", fontsize=8)
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
    if overlay:
        axes[0, 0].legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel(xlabel)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def xy_plot(path: str | Path, series: Mapping[str, tuple[np.ndarray, np.ndarray]], *,
            title: str = "", xlabel: str = "", ylabel: str = "", styles: Mapping[str, str] | None = None,
            step: bool = False, stairs: Sequence[str] = ()) -> Path:
    """Several y(x) curves on one axes (cycle time vs budget, phase planes, J histories).

    ``step`` draws every curve as a stairstep (value held from each x); ``stairs`` names
    only some (DAC outputs beside the polygon they approximate)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, (x, y) in series.items():
        style = (styles or {}).get(name, "-")
        if step or name in stairs:
            ax.step(x, y, style, where="post", lw=1.0, label=name)
        else:
            ax.plot(x, y, style, lw=1.0, label=name)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, lw=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    if len(series) > 1:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def contour_plot(path: str | Path, x: np.ndarray, y: np.ndarray, Z: np.ndarray, *, title: str = "",
                 xlabel: str = "", ylabel: str = "", marks: Mapping[str, tuple[float, float]] | None = None,
                 path_xy: np.ndarray | None = None) -> Path:
    """Lines of constant J over a grid (``Z[i, j]`` at ``x[i]``, ``y[j]``), with marked points
    (grid minimum, gradient minimum) and the search path — seed 000 Fig. 2.4-1."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 5.5))
    Zf = np.where(np.isfinite(Z), Z, np.nan)
    cs = ax.contour(x, y, Zf.T, levels=14, linewidths=0.8, cmap="viridis")
    ax.clabel(cs, fontsize=7, fmt="%.3g")
    gx, gy = np.meshgrid(x, y, indexing="ij")
    ax.plot(gx.ravel(), gy.ravel(), ".", color="0.6", ms=3, label="grid points")
    if path_xy is not None and len(path_xy) > 1:
        ax.plot(path_xy[:, 0], path_xy[:, 1], "-", color="tab:red", lw=1.0, label="gradient search")
    for name, (mx, my) in (marks or {}).items():
        ax.plot([mx], [my], "o" if "grid" in name else "*", ms=9, label=name)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    return save_figure(fig, path)
