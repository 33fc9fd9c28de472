"""Where each component lives in the kernel's arrays.

The kernel sees only flat arrays:

``x``  integrator states (MU), one per integrator;
``v``  every component's output at the last step start (MU or logic);
``p``  parameters — pot settings, DAC registers, ICs, rate/β factors, limits,
       breakpoints, relay settings, delay geometry (all *data*);
``m``  memory of sampled elements — comparator and relay states, relay switch
       counts, held values, noise samples, delay ring buffers.

:class:`Layout` assigns the indices (from the wiring only) and builds ``p`` and
``m`` for given parameter values, step and time scale.  The generated code, the
table-driven kernel and the reference evaluator all read the same layout.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import PatchError
from .patchboard import Component, Patch

#: Slot names of each kind's parameter block in ``p``, in order.
PARAM_SLOTS: dict[str, tuple[str, ...]] = {
    "integrator": ("ic", "rf"),
    "pot": ("k",),
    "dac": ("value",),
    "limiter": ("low", "high"),
    "deadband": ("width",),
    "comparator": ("hysteresis",),
    "relay": ("deadband", "hysteresis", "magnitude", "levels"),
    "delay": ("steps", "initial", "buflen", "bufbase", "h"),
    "reference": ("value",),
    "function": ("scale",),   # then the table block (timefunc.table_block), if any
    "monostable": ("width",),
    "edge": ("rising",),
    "noise": ("amplitude", "interval", "seed"),
}
#: Memory slots of each sampled kind in ``m``.
MEM_SLOTS: dict[str, tuple[str, ...]] = {
    "comparator": ("state",),
    "relay": ("state", "switches"),
    "track_hold": ("held",),
    "noise": ("sample",),
    "and": ("state",),
    "or": ("state",),
    "not": ("state",),
    "flipflop": ("state",),
    "monostable": ("prev", "cur", "tlast", "tfire", "out"),
    "edge": ("prev", "cur", "tlast", "out"),
}
#: Slots of a linear-hold DAC (a stairstep DAC has ``value`` only).
DAC_RAMP_SLOTS = ("value", "slope", "t0")
#: Memory of an integrator with a ``load`` port (edge detection, time of the last load).
LOAD_SLOTS = ("prev", "cur", "tlast", "tload")
#: Extra samples a delay line keeps beyond its length (the 4-point stencil and the write).
DELAY_MARGIN = 5


def param_slots(c: Component) -> tuple[str, ...]:
    """Named slots of ``c``'s block in ``p`` (tables follow them)."""
    if c.kind == "dac" and c.linear_hold:
        return DAC_RAMP_SLOTS
    return PARAM_SLOTS.get(c.kind, ())


def mem_slots(c: Component) -> tuple[str, ...]:
    if c.kind == "integrator":
        return LOAD_SLOTS if "load" in c.ports else ()
    if c.kind == "function":   # the table kernel's evaluation stack for its expression
        from .timefunc import compile_function
        return tuple(f"stack{i}" for i in range(len(compile_function(c))))
    return MEM_SLOTS.get(c.kind, ())


#: "Long ago": the time of an edge or load that never happened.
NEVER = -1e300


def quantise_pot(setting: float, resolution: float) -> float:
    """The setting a servo-set pot actually reaches (nearest step of its resolution)."""
    if resolution <= 0:
        return float(setting)
    return float(np.round(setting / resolution) * resolution)


def quantise_dac(value: float | np.ndarray, bits: float) -> np.ndarray | float:
    """A DAC register value rounded to ``bits`` (two's complement over −1…+1) and clipped."""
    q = 2.0 ** (bits - 1)
    # floor(x + 1/2): the same rounding the kernel applies when it loads a DAC table row
    return np.clip(np.floor(np.asarray(value, dtype=float) * q + 0.5) / q, -1.0, 1.0)


@dataclass
class Layout:
    """Index maps of one patch (wiring only: parameters are filled by :meth:`build_p`)."""

    patch: Patch
    signal: dict[str, int] = field(default_factory=dict)   # id -> index in v
    state: dict[str, int] = field(default_factory=dict)    # integrator id -> index in x
    poff: dict[str, int] = field(default_factory=dict)     # id -> offset of its block in p
    moff: dict[str, int] = field(default_factory=dict)     # id -> offset of its block in m
    n_params: int = 0
    n_fixed_mem: int = 0

    def __post_init__(self) -> None:
        comps = self.patch.components
        for i, cid in enumerate(self.patch.order):
            self.signal[cid] = i
        for cid in self.patch.order:
            if comps[cid].kind == "integrator":
                self.state[cid] = len(self.state)
        off = 0
        for cid in self.patch.order:
            c = comps[cid]
            self.poff[cid] = off
            off += self._param_size(c)
        self.n_params = off
        moff = 0
        for cid in self.patch.order:
            c = comps[cid]
            self.moff[cid] = moff
            moff += len(mem_slots(c))
        self.n_fixed_mem = moff

    @staticmethod
    def _param_size(c: Component) -> int:
        if c.kind == "dfg":
            return 1 + 2 * len(c.tables["x"])
        if c.kind == "function":
            from .timefunc import table_size
            return 1 + table_size(c)
        return len(param_slots(c))

    @property
    def n_signals(self) -> int:
        return len(self.signal)

    @property
    def n_states(self) -> int:
        return len(self.state)

    def slot(self, cid: str, name: str) -> int:
        """Index in ``p`` of parameter ``name`` of component ``cid``."""
        return self.poff[cid] + param_slots(self.patch.components[cid]).index(name)

    def mslot(self, cid: str, name: str) -> int:
        return self.moff[cid] + mem_slots(self.patch.components[cid]).index(name)

    # ------------------------------------------------------------------ arrays
    def delay_steps(self, c: Component, step: float) -> float:
        steps = c.params["time"] / step
        if steps < 1.0 - 1e-9:
            raise PatchError(f"delay '{c.id}' of {c.params['time']:g} s is shorter than the step "
                             f"{step:g} s", file=self.patch.file, place=self.patch.place(c.id),
                             expected="a delay of at least one integration step")
        return steps

    def delay_hermite(self, c: Component) -> bool:
        """A delay fed by an integrator keeps the integrator's derivative with each sample and
        is read by cubic Hermite interpolation (else by 4-point Lagrange)."""
        return self.patch.components[c.ports["input"].source].kind == "integrator"

    def delay_buffer(self, c: Component, step: float) -> tuple[int, int]:
        """(samples kept, slots used): a Hermite delay keeps the derivatives after the values."""
        n = int(math.ceil(self.delay_steps(c, step))) + DELAY_MARGIN
        return n, 2 * n if self.delay_hermite(c) else n

    def n_mem(self, step: float) -> int:
        """Size of ``m``: fixed slots plus every delay's ring buffer."""
        return self.n_fixed_mem + sum(self.delay_buffer(c, step)[1] for c in self.patch.of_kind("delay"))

    def build_p(self, step: float, time_scale: float = 1.0,
                overrides: dict[str, dict[str, float]] | None = None) -> np.ndarray:
        """The parameter array for the patch's own values, with per-component ``overrides``.

        Pots are quantised to their resolution and DAC registers to their bits here,
        once, so the kernel reads effective values.
        """
        overrides = overrides or {}
        p = np.zeros(max(self.n_params, 1))
        bufbase = self.n_fixed_mem
        for cid in self.patch.order:
            c = self.patch.components[cid]
            prm = dict(c.params)
            prm.update(overrides.get(cid, {}))
            o = self.poff[cid]
            kind = c.kind
            if kind == "integrator":
                p[o] = prm["ic"]
                p[o + 1] = prm["rate"] / time_scale
            elif kind == "pot":
                p[o] = quantise_pot(prm["setting"], prm["resolution"])
            elif kind == "dac":
                p[o] = quantise_dac(prm["value"], prm["bits"])   # a ramp's slope and t0 stay 0
            elif kind == "function":
                from .timefunc import table_block
                p[o] = prm["scale"]
                if "time" in c.tables:
                    blk = table_block(c)
                    p[o + 1:o + 1 + len(blk)] = blk
            elif kind == "dfg":
                xs, ys = c.tables["x"], c.tables["y"]
                n = len(xs)
                p[o] = n
                p[o + 1:o + 1 + n] = xs
                p[o + 1 + n:o + 1 + 2 * n] = ys
            elif kind == "delay":
                buflen, used = self.delay_buffer(c, step)
                p[o:o + 5] = (self.delay_steps(c, step), prm["initial"], buflen, bufbase, step)
                bufbase += used
            elif kind in PARAM_SLOTS:
                for j, name in enumerate(PARAM_SLOTS[kind]):
                    p[o + j] = prm[name]
        return p

    def build_m(self, step: float) -> np.ndarray:
        """Fresh memory: relays off, comparators undecided (−1), flip-flops at their ``ic``,
        edge detectors low and never sampled, buffers at their initial value."""
        m = np.zeros(max(self.n_mem(step), 1))
        for c in self.patch.of_kind("comparator"):
            m[self.moff[c.id]] = -1.0
        for c in self.patch.of_kind("flipflop"):
            m[self.moff[c.id]] = c.params["ic"]
        for c in self.patch.components.values():
            if "tlast" in mem_slots(c):
                m[self.mslot(c.id, "tlast")] = NEVER
            for name in ("tfire", "tload"):
                if name in mem_slots(c):
                    m[self.mslot(c.id, name)] = NEVER
        base = self.n_fixed_mem
        for c in self.patch.of_kind("delay"):
            buflen, used = self.delay_buffer(c, step)
            m[base:base + buflen] = c.params["initial"]   # a Hermite delay's derivatives stay 0
            base += used
        return m

    def build_x(self, p: np.ndarray) -> np.ndarray:
        """States at their ICs (mode IC)."""
        x = np.zeros(max(self.n_states, 1))
        for cid, j in self.state.items():
            x[j] = p[self.poff[cid]]
        return x

    def watched(self) -> np.ndarray:
        """Signal indices of the amplifiers watched for overload."""
        return np.array([self.signal[cid] for cid in self.patch.order
                         if self.patch.components[cid].type.watched], dtype=np.int64)
