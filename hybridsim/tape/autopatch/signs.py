"""Sign bookkeeping: which sign of every signal the patch makes, and where an
inverter is needed.

Summers and integrators invert, pots cannot change sign, so a pot term ``c·x`` into a
junction whose output is ``π·Q`` needs ``x`` at the sign ``−π·sign(c)``.  Multiplying
DACs carry signed values, so they take either sign; DFGs and relays make either sign
by their breakpoints and magnitude; limiters, dead-bands and delays pass the sign of
their input through; a multiplier makes the product of its inputs' signs; references come
as +1 and −1.  A signal needed at the sign its element does not make gets an
inverter.

The output sign ``π`` of every junction is chosen by local search (start from +1 for
every integrator and summer; flip one at a time while the number of inverters falls),
the signs of the other elements greedily from their consumers back to their inputs.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .graph import Graph

PASS_THROUGH = ("limit", "deadband", "max0", "sign", "delay")
FREE = ("dfg", "relay")
REFERENCE = ("one", "zero")


@dataclass
class Polarity:
    """The signs chosen: ``pi`` junction output signs, ``nat`` the sign each element
    makes, ``need`` the signs each signal is used at, ``ports`` the sign each element
    input is taken at (None: either, the source's own), ``terms`` the same for
    junction terms (keyed by junction and term index)."""

    pi: dict[str, int]
    nat: dict[str, int] = field(default_factory=dict)
    need: dict[str, set] = field(default_factory=dict)
    ports: dict[tuple[str, int], int | None] = field(default_factory=dict)
    terms: dict[tuple[str, int], int | None] = field(default_factory=dict)
    cost: int = 0

    def inverted(self, key: str) -> bool:
        """Does ``key`` need an inverter (used at the sign its element does not make)?"""
        return -self.nat.get(key, 1) in self.need.get(key, set())


def assign_signs(graph: Graph, term_kinds: dict[tuple[str, int], tuple[str, int]],
                 sweeps: int = 6, fixed: tuple[str, ...] = ()) -> Polarity:
    """Choose every sign.  ``term_kinds[(junction, i)] = ("pot" | "wire", sign of c) | ("dac", 0)``;
    the junctions in ``fixed`` keep the + sign."""
    junctions = [k for k, n in graph.nodes.items() if n.junction and k not in fixed]
    pi = {k: 1 for k, n in graph.nodes.items() if n.junction}
    best = _evaluate(graph, pi, term_kinds)
    for _ in range(sweeps):
        improved = False
        for j in junctions:
            pi[j] = -pi[j]
            trial = _evaluate(graph, pi, term_kinds)
            if trial.cost < best.cost:
                best, improved = trial, True
            else:
                pi[j] = -pi[j]
        if not improved:
            break
    return best


def _evaluate(graph: Graph, pi: dict[str, int], term_kinds) -> Polarity:
    nodes = graph.nodes
    pol = Polarity(dict(pi))
    need: dict[str, set] = {k: set() for k in nodes}
    either: set[str] = set()
    for jk, junction in graph.junctions.items():
        for i, (src, _) in enumerate(junction.terms):
            kind, sgn = term_kinds[(jk, i)]
            if kind == "dac":
                either.add(src)
                pol.terms[(jk, i)] = None
            else:
                p = -pi[jk] * sgn
                need[src].add(p)
                pol.terms[(jk, i)] = p

    def cost(x: str, p: int) -> int:
        nx = nodes[x]
        if nx.kind in REFERENCE or p in need[x]:
            return 0
        if nx.junction:
            return 0 if p == pi[x] else 1
        return 1 if need[x] else 0

    for k in reversed(list(nodes)):
        n = nodes[k]
        d = need[k]
        kind = n.kind
        both = [1, -1]
        cands = sorted(d, reverse=True) if len(d) == 1 else both
        if n.junction:
            nat = pi[k]
        elif kind in REFERENCE:
            nat = 1 if (1 in d or not d) else -1
        elif kind == "function":
            nat = cands[0]
        elif kind in FREE:
            nat = cands[0]
            either.add(n.inputs[0])
            pol.ports[(k, 0)] = None
        elif kind == "abs":
            nat = 1
            either.add(n.inputs[0])
            pol.ports[(k, 0)] = None
        elif kind in PASS_THROUGH:
            s = n.sign if kind == "max0" else 1
            x = n.inputs[0]
            nat = min(cands, key=lambda p: (cost(x, p * s), -p))
            need[x].add(nat * s)
            pol.ports[(k, 0)] = nat * s
        elif kind in ("mul", "div"):
            a, b = n.inputs
            opts = [(pa, p * pa) for p in cands for pa in (1, -1)]
            pa, pb = min(opts, key=lambda o: (cost(a, o[0]) + cost(b, o[1]) +
                                             (o[0] != o[1] and a == b), -o[0], -o[1]))
            nat = pa * pb
            need[a].add(pa)
            need[b].add(pb)
            pol.ports[(k, 0)], pol.ports[(k, 1)] = pa, pb
        elif kind in ("sqrt", "cmp"):
            nat = 1
            need[n.inputs[0]].add(1)
            pol.ports[(k, 0)] = 1
        elif kind == "switch":
            c, a, b = n.inputs
            nat = min(cands, key=lambda p: (cost(a, p) + cost(b, p), -p))
            need[c].add(1)
            need[a].add(nat)
            need[b].add(nat)
            pol.ports[(k, 0)], pol.ports[(k, 1)], pol.ports[(k, 2)] = 1, nat, nat
        else:  # pragma: no cover - every kind the graph makes is listed above
            raise AssertionError(kind)
        if k in either and not d:
            d.add(nat)
        pol.nat[k] = nat
    pol.need = need
    pol.cost = sum(1 for k, n in nodes.items() if n.kind not in REFERENCE and -pol.nat[k] in need[k])
    return pol
