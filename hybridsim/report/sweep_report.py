"""What a sweep leaves: the per-run table (CSV), a JSON summary (spec, engine, timing,
per-result statistics, every finished run), the kept traces (NPZ) and a PNG of each
scalar result against the first swept quantity — each written whole."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .files import write_csv, write_json, write_npz
from .plots import pyplot, save_figure

if TYPE_CHECKING:  # pragma: no cover
    from ..sweeps.engine import SweepResult


def sweep_summary(res: "SweepResult") -> dict:
    table = res.table()
    stats = {}
    for k, v in res.columns.items():
        x = v[res.done].astype(float)
        x = x[np.isfinite(x)]
        stats[k] = ({"min": float(x.min()), "mean": float(x.mean()), "max": float(x.max()),
                     "sd": float(x.std())} if x.size else None)
    return {
        "tape": res.tape.file, "name": res.tape.name, "status": res.status, "engine": res.engine,
        "mode": res.spec.mode, "seed": res.spec.seed if res.spec.mode == "monte_carlo" else None,
        "runs": int(res.values.shape[0]), "runs_done": int(res.done.sum()), "chunks": res.chunks,
        "wall_s": res.wall_s, "cluster_start_s": res.startup_s, "runs_per_s": res.runs_per_s,
        "varied": [{"label": a.label, "kind": a.kind, "id": a.id, "name": a.name} for a in res.spec.axes],
        "statistics": stats,
        "table": {k: v.tolist() for k, v in table.items()},
    }


def write_sweep_outputs(res: "SweepResult", outdir: str | Path) -> dict[str, Path]:
    outdir = Path(outdir)
    stem = Path(res.tape.file).stem
    table = res.table()
    files = {"csv": write_csv(outdir / f"{stem}_sweep.csv", list(table), list(table.values()))}
    if res.traces is not None:
        keep = np.flatnonzero(res.done)
        files["traces_npz"] = write_npz(outdir / f"{stem}_sweep_traces.npz",
                                        {"t": res.t, "run": keep, **{
                                            name: res.traces[keep, :, j] for j, name in enumerate(res.spec.traces)}})
    scalars = sorted((k for k in res.columns if k not in ("status", "overloads")), key=lambda k: k != "J")
    if scalars and res.done.any():
        plt = pyplot()
        k = min(len(scalars), 6)
        fig, axes = plt.subplots(k, 1, figsize=(7, 1.9 * k + 0.6), sharex=True, squeeze=False,
                                 layout="constrained")
        x = res.values[res.done, 0]
        for ax, name in zip(axes[:, 0], scalars[:k]):
            ax.plot(x, res.columns[name][res.done], ".", ms=3)
            ax.set_ylabel(name, fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel(res.labels[0])
        fig.suptitle(f"{res.tape.name} — sweep of {res.done.sum()} runs ({res.spec.mode})")
        files["plot"] = save_figure(fig, outdir / f"{stem}_sweep.png")
    data = sweep_summary(res)
    data["files"] = {k: str(v) for k, v in files.items()}
    files["summary"] = write_json(outdir / f"{stem}_sweep.json", data)
    return files
