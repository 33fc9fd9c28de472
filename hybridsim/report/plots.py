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


def figure(**kw):
    """A figure on its own Agg canvas, without pyplot: no figure registry, no backend
    selection, and pyplot's import (a third of a small ``hybridsim run``'s plotting time)
    not paid.  The same pixels as ``pyplot.figure(**kw)`` on Agg."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(**kw)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig, path: str | Path) -> Path:
    """Write ``fig`` as PNG, whole or not at all, and close it (a pyplot figure)."""
    def _w(p: Path) -> None:
        fig.savefig(p, format="png", dpi=100)
    try:
        return write_atomic(path, _w)
    finally:
        if getattr(fig.canvas, "manager", None) is not None:   # made by pyplot: unregister it
            pyplot().close(fig)


#: How each kind of event is drawn on a strip chart: (colour, line style, legend text).
EVENT_STYLES = {
    "overrun": ("tab:orange", "-", "interrupt overrun (analog in HOLD)"),
    "time_scale_drop": ("tab:purple", "--", "time scale dropped"),
    "overload": ("tab:red", ":", "overload lamp lit"),
}


def strip_chart(path: str | Path, t: np.ndarray, channels: Mapping[str, np.ndarray], *,
                title: str = "", overlay: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None,
                xlabel: str = "problem time [s]", ylabel: str = "MU",
                limits: tuple[float, float] | None = (-1.0, 1.0),
                events: Sequence[tuple[float, str]] = (),
                engineering: Mapping[str, tuple[float, str]] | None = None,
                pens: tuple[str, str] = ("hybrid", "digital"),
                bands: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None,
                band_label: str = "tube") -> Path:
    """One pen per channel, stacked like a strip-chart recorder.

    ``overlay`` maps a channel name to ``(t_ref, y_ref)`` drawn dashed on the same
    pen (dynamic check: digital simulation over hybrid run).  ``limits`` draws the
    ±1 MU overload lines, labelled.  ``events`` marks times: ``(t, "overrun")``,
    ``(t, "time_scale_drop")``, or ``(t, ID)`` for an overload lamp of amplifier ``ID``
    (a red marker on that pen where it lit, a dotted line on the others); a legend says
    which is which.  ``engineering`` maps a channel to ``(scale, label)``: a right-hand
    axis in engineering units (value = MU × scale), for tapes built from a problem.
    ``pens`` name the pen and the overlay in the legend (optimum over baseline:
    ``("optimum", "baseline")``).  ``bands`` maps a channel to ``(lower, upper)`` at ``t``,
    shaded behind its pen (the dynamic check's tube in time and value), named ``band_label``.
    """
    names = list(channels)
    n = max(1, len(names))
    fig = figure(figsize=(9, min(1.6 * n + 1.4, 30)), layout="constrained")
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)
    used: dict[str, object] = {}
    for ax, name in zip(axes[:, 0], names):
        y = np.asarray(channels[name])
        if bands and name in bands:
            lo, hi = bands[name]
            ax.fill_between(t, lo, hi, color="tab:orange", alpha=0.3, lw=0, label=band_label)
        ax.plot(t, y, lw=1.0, color="tab:blue", label=pens[0] if overlay else None)
        if overlay and name in overlay:
            tr, yr = overlay[name]
            ax.plot(tr, yr, lw=1.0, ls="--", color="tab:red", label=pens[1])
        if limits is not None:
            for lim in limits:
                ax.axhline(lim, color="0.6", lw=0.6, ls=":")
                ax.annotate(f"{lim:+g} MU (overload)", xy=(0.005, lim), xycoords=("axes fraction", "data"),
                            fontsize=6, color="0.4", va="top" if lim > 0 else "bottom")
        for te, label in events:
            kind = label if label in EVENT_STYLES else "overload"
            colour, ls, text = EVENT_STYLES[kind]
            used[kind] = ax.axvline(te, color=colour, lw=0.7, ls=ls)
            if kind == "overload" and label == name and y.size:
                k = int(np.clip(np.searchsorted(t, te), 0, y.size - 1))
                used["overload_mark"] = ax.plot([t[k]], [y[k]], "v", color="tab:red", ms=6)[0]
        unit = ylabel
        ax.set_ylabel(f"{name}\n[{unit}]", rotation=0, ha="right", va="center", fontsize=8)
        if engineering and name in engineering:
            scale, elabel = engineering[name]
            if scale and np.isfinite(scale):
                sec = ax.secondary_yaxis("right", functions=(lambda v, s=scale: v * s,
                                                             lambda v, s=scale: v / s))
                sec.set_ylabel(elabel, fontsize=7, rotation=0, ha="left", va="center")
                sec.tick_params(labelsize=6)
        ax.grid(True, lw=0.3)
        ax.tick_params(labelsize=7)
    handles, labels = [], []
    if overlay:
        axes[0, 0].legend(loc="upper right", fontsize=7)
    for kind in ("overrun", "time_scale_drop", "overload"):
        if kind in used:
            handles.append(used[kind])
            labels.append(EVENT_STYLES[kind][2])
    if "overload_mark" in used:
        handles.append(used["overload_mark"])
        labels.append("where the lamp lit")
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), fontsize=7)
    axes[-1, 0].set_xlabel(xlabel)
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)


def xy_plot(path: str | Path, series: Mapping[str, tuple[np.ndarray, np.ndarray]], *,
            title: str = "", xlabel: str = "", ylabel: str = "", styles: Mapping[str, str] | None = None,
            step: bool = False, stairs: Sequence[str] = (), marker_series: bool = False) -> Path:
    """Several y(x) curves on one axes (cycle time vs budget, phase planes, J histories).

    ``step`` draws every curve as a stairstep (value held from each x); ``stairs`` names
    only some (DAC outputs beside the polygon they approximate); with ``marker_series`` a
    one-point series without a style is drawn as a large star (an optimum), never clipped."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, (x, y) in series.items():
        style = (styles or {}).get(name, "-")
        if marker_series and len(x) == 1 and name not in (styles or {}):   # a marked point (an optimum)
            ax.plot(x, y, "*", ms=14, mec="k", color="tab:orange", label=name, zorder=5, clip_on=False)
            continue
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
                 path_xy: np.ndarray | None = None, zlabel: str = "J") -> Path:
    """Lines of constant J over a grid (``Z[i, j]`` at ``x[i]``, ``y[j]``), with marked points
    (grid minimum, gradient minimum) and the search path — seed 000 Fig. 2.4-1.

    A coarse grid is drawn through a smooth interpolant (cubic where the grid allows, on
    200 × 200 points; the grid points themselves are shown), filled, with a colour bar;
    marks and the path are never clipped, so an optimum on a border stays visible."""
    plt = pyplot()
    x, y, Z = np.asarray(x, float), np.asarray(y, float), np.asarray(Z, float)
    fig, ax = plt.subplots(figsize=(7.5, 5.5), layout="constrained")
    Zf = np.where(np.isfinite(Z), Z, np.nan)
    xs, ys, Zs = x, y, Zf
    if np.all(np.isfinite(Zf)) and len(x) >= 2 and len(y) >= 2:
        from scipy.interpolate import RectBivariateSpline
        kx, ky = min(3, len(x) - 1), min(3, len(y) - 1)
        spline = RectBivariateSpline(x, y, Zf, kx=kx, ky=ky)
        xs, ys = np.linspace(x[0], x[-1], 200), np.linspace(y[0], y[-1], 200)
        Zs = spline(xs, ys)
        lo, hi = np.nanmin(Zf), np.nanmax(Zf)
        Zs = np.clip(Zs, lo - 0.05 * (hi - lo), hi)     # no spline overshoot below the data
    # levels at quantiles of J: as many lines near the optimum as on the steep flanks
    finite = Zs[np.isfinite(Zs)]
    levels = np.unique(np.quantile(finite, np.linspace(0.0, 1.0, 21))) if finite.size else 20
    if not np.isscalar(levels) and len(levels) < 3:
        levels = 20
    filled = ax.contourf(xs, ys, Zs.T, levels=levels, cmap="viridis", alpha=0.85)
    cs = ax.contour(xs, ys, Zs.T, levels=filled.levels[::2], colors="k", linewidths=0.5)
    ax.clabel(cs, fontsize=6, fmt="%.3g")
    fig.colorbar(filled, ax=ax, label=zlabel)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    ax.plot(gx.ravel(), gy.ravel(), ".", color="white", mec="0.3", ms=4, label="grid points", clip_on=False)
    if path_xy is not None and len(path_xy) > 1:
        ax.plot(path_xy[:, 0], path_xy[:, 1], "-o", color="tab:red", lw=1.2, ms=3, label="gradient search",
                clip_on=False)
    for (name, (mx, my)), style in zip((marks or {}).items(), ("o", "*", "D", "s")):
        ax.plot([mx], [my], "o" if "grid" in name else style, ms=10, mec="k", label=name, clip_on=False,
                zorder=5)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10, pad=12)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=4, frameon=False)
    return save_figure(fig, path)


# ---------------------------------------------------------------------- traces that coincide

#: Two traces closer than this fraction of the panel's extent (in x and in y, at every
#: sample) are drawn on the same pixels: the later one would hide the earlier.
SAME_TRACE = 4e-3


def _drawn_path(x: np.ndarray, y: np.ndarray, scale: np.ndarray, spacing: float,
                step: bool) -> np.ndarray:
    """The points of the line as drawn (a stairstep with ``step``), in units of ``scale``,
    no two consecutive ones further apart than ``spacing`` (NaN samples are gaps)."""
    if step and x.size > 1:
        x = np.repeat(x, 2)[1:]
        y = np.repeat(y, 2)[:-1]
    with np.errstate(over="ignore", invalid="ignore"):     # a runaway trace: its overflow is a gap
        p = np.column_stack([x, y]) / scale
        good = np.all(np.isfinite(p), axis=1)
        if p.shape[0] < 2:
            return p[good]
        a, b = p[:-1], p[1:]
        seg = good[:-1] & good[1:]
        length = np.where(seg, np.hypot(*(b - a).T), 0.0)
        seg &= np.isfinite(length)
        n = np.where(seg, np.ceil(np.where(seg, length, 0.0) / spacing), 0).astype(np.int64)
    n = np.minimum(n, 10_000)
    parts = [p[good]]
    for k in np.flatnonzero(n > 1):
        f = np.arange(1, n[k])[:, None] / n[k]
        parts.append(a[k] + f * (b[k] - a[k]))
    return np.concatenate(parts)


def coinciding_traces(series: Mapping[str, tuple[np.ndarray, np.ndarray]], *,
                      extent: tuple[float, float] | None = None,
                      tolerance: float = SAME_TRACE, step: bool = False) -> dict[str, tuple[str, bool]]:
    """The traces that lie on an earlier one's pixels: ``name -> (earlier, exactly)``.

    Coinciding is geometric, as the eye sees it, not sample by sample: every point of one
    trace lies within ``tolerance`` × the panel's extent of a point of the other (a path run
    0.14 s earlier along the same curve coincides), along the lines as drawn (``step``: as
    stairsteps).  ``extent``: the ``(x, y)`` spans shown (default: the spans of all the
    data); NaN samples are gaps.  ``exactly`` says the two
    traces are equal sample by sample.  Each trace is matched to the first of its group."""
    from scipy.spatial import cKDTree
    data = {}
    for n, (x, y) in series.items():
        x, y = np.broadcast_arrays(np.asarray(x, float).ravel(), np.asarray(y, float).ravel())
        data[n] = (x, y)
    pts = {n: np.column_stack([x, y])[np.isfinite(x) & np.isfinite(y)] for n, (x, y) in data.items()}
    if extent is None:
        every = np.concatenate([p for p in pts.values()] or [np.zeros((0, 2))])
        extent = (float(np.ptp(every[:, 0])), float(np.ptp(every[:, 1]))) if len(every) else (0.0, 0.0)
    scale = np.array([max(float(e), 1e-300) for e in extent])
    grid = tolerance / 4.0
    cloud = {n: np.unique(np.round(_drawn_path(x, y, scale, grid, step) / grid), axis=0) * grid
             for n, (x, y) in data.items()}
    trees: dict[str, object] = {}
    roots: list[str] = []
    out: dict[str, tuple[str, bool]] = {}
    for name in data:
        c = cloud[name]
        for root in roots:
            rx, ry = data[root]
            if rx.shape == data[name][0].shape and np.array_equal(rx, data[name][0], equal_nan=True) \
                    and np.array_equal(ry, data[name][1], equal_nan=True):
                out[name] = (root, True)
                break
            r = cloud[root]
            if not len(c) or not len(r):
                continue
            if root not in trees:
                trees[root] = cKDTree(r)
            near = trees[root].query(c, distance_upper_bound=tolerance)[0]
            if np.all(np.isfinite(near)):
                out[name] = (root, False)
                break
            back = cKDTree(c).query(r, distance_upper_bound=tolerance)[0]
            if np.all(np.isfinite(back)):
                out[name] = (root, False)
                break
        else:
            roots.append(name)
    return out


def draw_traces(ax, series: Mapping[str, tuple[np.ndarray, np.ndarray]], colours: Mapping[str, str], *,
                step: bool = False, lw: float = 1.0, extent: tuple[float, float] | None = None,
                tolerance: float = SAME_TRACE) -> dict[str, tuple[object, str]]:
    """Draw each trace so that none hides under another (see :func:`coinciding_traces`): the
    first of a group solid, each later one dashed over it in its own colour, with dash gaps
    that let the others show; a trace that stays within the tolerance of one point is drawn
    as a marker.  Returns ``name -> (legend handle, legend label)``; the label of a dashed
    trace says which trace it lies on (``=`` equal, ``≈`` within the tolerance)."""
    same = coinciding_traces(series, extent=extent, tolerance=tolerance, step=step)
    groups: dict[str, list[str]] = {}
    for name in series:
        groups.setdefault(same[name][0] if name in same else name, []).append(name)
    spans = extent
    if spans is None:
        allx = np.concatenate([np.asarray(x, float).ravel() for x, _ in series.values()] or [np.zeros(1)])
        ally = np.concatenate([np.asarray(y, float).ravel() for _, y in series.values()] or [np.zeros(1)])
        spans = (float(np.nanmax(allx) - np.nanmin(allx)), float(np.nanmax(ally) - np.nanmin(ally)))
    markers = ("o", "x", "+", "^", "s")
    out: dict[str, tuple[object, str]] = {}
    for root, members in groups.items():
        m = len(members)
        for k, name in enumerate(members):
            x, y = (np.asarray(v, float).ravel() for v in series[name])
            colour = colours.get(name)
            label = name
            if k:
                root_of, exact = same[name]
                label = f"{name} ({'=' if exact else '≈'} {root_of}: dashed over it)"
            ok = np.isfinite(x) & np.isfinite(y)
            if not ok.any():
                out[name] = (ax.plot([], [], color=colour, lw=lw)[0], f"{name} (not in this panel)")
                continue
            x0, y0 = x[ok][0], y[ok][0]
            point = np.max(np.abs(x[ok] - x0)) <= tolerance * max(spans[0], 1e-300) and \
                np.max(np.abs(y[ok] - y0)) <= tolerance * max(spans[1], 1e-300)
            if point:
                h = ax.plot([x0], [y0], markers[k % len(markers)], color=colour, ms=8 - 1.5 * min(k, 3),
                            mfc="none" if k == 0 else colour, clip_on=False, zorder=4)[0]
                if not k:
                    label = f"{name} (stays at {x0:.3g}, {y0:.3g})"
            else:
                # the dashed members share the pattern's period, each in its own slot, and the
                # solid first trace shows in the last slot
                style = "-" if k == 0 else ((6.0 * m - 6.0 * (k - 1)) % (6.0 * m), (6.0, 6.0 * (m - 1)))
                draw = ax.step if step else ax.plot
                kw = {"where": "post"} if step else {}
                h = draw(x, y, color=colour, lw=lw if k == 0 else lw + 0.4, ls=style, zorder=2 + k, **kw)[0]
            out[name] = (h, label)
    return {name: out[name] for name in series}
