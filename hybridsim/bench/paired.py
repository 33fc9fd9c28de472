"""Ratios against the equations limit that hold whatever the VM's speed state.

The shared VM runs in one of two speed states, switching over about a second; in the slow
one large code (the patch kernel's fused loop) slows by about a third, small code by a few
per cent (``benchmarks/paced_gap.py``).  A ratio of two whole-run medians taken seconds apart
can mix the states.  Here every runner integrates the same run in short stretches
(``round_intervals`` intervals, a millisecond or two), the runners taking turns on each
stretch (their order rotated from stretch to stretch), so the two sides of a ratio are a few
milliseconds apart and almost always in one state.  Reported per (runner, baseline): the
median of the paired ratios with p25/p75, and the pairs split by the baseline's ns/step into
the two states when two are seen (:func:`split_states`; pairs whose ratio lies far outside the
rest, one side taken off the core by another process, left out of the split).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

#: Two groups of baseline ns/step whose centres differ by less than this are one state.
STATE_GAP = 1.10
#: The smaller group must hold this share of the pairs to be a state: a state lasts about a
#: second (many stretches), where another process taking the core spoils single pairs.
STATE_SHARE = 0.15


def split_states(ns: np.ndarray) -> np.ndarray | None:
    """Which pairs ran in the slower state (True), from the baseline's ns/step per pair: the
    two-means split of log ns/step, or None when the two groups' centres are within
    :data:`STATE_GAP` or the smaller group holds under :data:`STATE_SHARE` of the pairs (one
    state, and a few pairs another process disturbed)."""
    v = np.log(np.asarray(ns, dtype=float))
    if v.size < 6:
        return None
    cut = float(np.median(v))
    for _ in range(50):                      # 1-D two-means (Lloyd) from the median
        lo, hi = v[v <= cut], v[v > cut]
        if not lo.size or not hi.size:
            return None
        new = 0.5 * (lo.mean() + hi.mean())
        if new == cut:
            break
        cut = new
    slow = v > cut
    least = max(3, STATE_SHARE * v.size)
    if slow.sum() < least or (~slow).sum() < least or np.exp(v[slow].mean() - v[~slow].mean()) < STATE_GAP:
        return None
    return slow


def _stats(r: np.ndarray) -> dict:
    return {"median": float(np.median(r)), "p25": float(np.percentile(r, 25)),
            "p75": float(np.percentile(r, 75)), "pairs": int(r.size)}


def paired_rounds(runners: dict[str, Callable[[int, int], float]], pairs: list[tuple[str, str]],
                  n_intervals: int, steps_per_interval: int, round_intervals: int = 10,
                  passes: int = 3) -> dict:
    """Time ``runners`` (name → ``run(i0, i1)`` integrating intervals i0 … i1-1 of one run,
    restarting it at i0 = 0, returning the seconds) on the same stretches in turns, ``passes``
    times through the ``n_intervals`` run, and report each ``(runner, baseline)`` of ``pairs``.

    Returns ``{"round_intervals", "passes", "ns_per_step": {name: median}, "ratios":
    {"runner/baseline": {median, p25, p75, pairs, baseline_ns_per_step, states}}}`` where
    ``states`` is None (one state seen) or, for the faster and the slower state, the pairs,
    the baseline's median ns/step and the ratio's median."""
    names = list(runners)
    edges = list(range(0, n_intervals, round_intervals)) + [n_intervals]
    stretches = list(zip(edges[:-1], edges[1:]))
    times: dict[str, list[float]] = {n: [] for n in names}
    steps: list[int] = []
    turn = 0
    for _ in range(passes):
        for i0, i1 in stretches:
            order = names[turn % len(names):] + names[:turn % len(names)]
            turn += 1
            got = {n: runners[n](i0, i1) for n in order}
            for n in names:
                times[n].append(got[n])
            steps.append((i1 - i0) * steps_per_interval)
    st = np.array(steps, dtype=float)
    ns = {n: 1e9 * np.array(times[n]) / st for n in names}
    out: dict = {"round_intervals": round_intervals, "passes": passes, "stretches": len(stretches),
                 "ns_per_step": {n: float(np.median(ns[n])) for n in names}, "ratios": {}}
    for a, b in pairs:
        r = ns[a] / ns[b]
        row = _stats(r)
        row["baseline_ns_per_step"] = float(np.median(ns[b]))
        # a pair whose ratio is far outside the rest (Tukey's fences, 3 IQR) had one side taken
        # off the core: not a speed state, which moves both sides
        q1, q3 = np.percentile(r, [25, 75])
        calm = (r >= q1 - 3 * (q3 - q1)) & (r <= q3 + 3 * (q3 - q1))
        row["disturbed_pairs"] = int((~calm).sum())
        slow = split_states(ns[b][calm])
        row["states"] = None if slow is None else {
            label: {"pairs": int(sel.sum()), "baseline_ns_per_step": float(np.median(ns[b][calm][sel])),
                    "ratio": float(np.median(r[calm][sel]))}
            for label, sel in (("faster", ~slow), ("slower", slow))}
        out["ratios"][f"{a}/{b}"] = row
    return out
