"""Evaluation order of a patch, and algebraic-loop detection.

Within one evaluation every element whose output depends on its inputs *now*
(``feedthrough``) must come after the elements that feed it.  Integrators,
delays and sources break such chains: their outputs are known from the state
alone.  A cycle of feedthrough elements is an algebraic loop — a real machine
would oscillate or latch up — and is reported with the loop's components in
wiring order.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import AlgebraicLoopError

if TYPE_CHECKING:
    from .patchboard import Patch


def evaluation_order(patch: "Patch") -> list[str]:
    """Component ids in an order where every feedthrough element follows its sources.

    Ties keep file order, so the order (and the generated code) is deterministic.
    """
    comps = patch.components
    ids = list(comps)
    pos = {cid: i for i, cid in enumerate(ids)}
    deps: dict[str, set[str]] = {cid: set() for cid in ids}
    users: dict[str, set[str]] = {cid: set() for cid in ids}
    for cid, c in comps.items():
        if not c.type.feedthrough:
            continue
        for w in c.sources():
            deps[cid].add(w.source)
            users[w.source].add(cid)
    import heapq
    ready = [pos[c] for c in ids if not deps[c]]
    heapq.heapify(ready)
    order: list[str] = []
    remaining = {c: len(d) for c, d in deps.items()}
    while ready:
        cid = ids[heapq.heappop(ready)]
        order.append(cid)
        for u in users[cid]:
            remaining[u] -= 1
            if remaining[u] == 0:
                heapq.heappush(ready, pos[u])
    if len(order) < len(ids):
        loop = _find_loop({c for c in ids if remaining[c] > 0}, deps, pos)
        first = comps[loop[0]]
        raise AlgebraicLoopError(
            "algebraic loop: " + " -> ".join(loop + [loop[0]])
            + " (no integrator or delay in the loop)",
            file=patch.file, place=f"line {first.line}, component '{first.id}'",
            expected="an integrator, delay or track-and-hold in hold in every closed loop")
    return order


def _find_loop(stuck: set[str], deps: dict[str, set[str]], pos: dict[str, int]) -> list[str]:
    """One cycle among the components that could not be ordered, in signal-flow order."""
    start = min(stuck, key=pos.get)
    # walk backwards along dependencies until a node repeats
    path: list[str] = []
    seen: dict[str, int] = {}
    node = start
    while node not in seen:
        seen[node] = len(path)
        path.append(node)
        nxt = sorted((d for d in deps[node] if d in stuck), key=pos.get)
        node = nxt[0]
    cycle = path[seen[node]:]
    cycle.reverse()  # signal flow: source first
    k = cycle.index(min(cycle, key=pos.get))
    return cycle[k:] + cycle[:k]
