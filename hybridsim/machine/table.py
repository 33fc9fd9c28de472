"""The table-driven kernel: one compiled program for every patch, driven by op tables.

No compile per patch: :data:`TABLE_SOURCE` (and :data:`TABLE_LOCATE_SOURCE`, for patches
with located elements) is compiled once and cached on disk; a patch becomes arrays
(:func:`table_program`).  The evaluation is not an interpreter with a branch per
component: the components are put in *levels* (a level reads only outputs of lower levels:
integrators, delays and sources are level 0), and within a level grouped by operation, so
that one pass is a short list of *segments*, each a tight compiled loop of one operation
over its rows (pots, summers of one/two/three/many inputs, multipliers, DACs, limiters …);
the integrator derivatives are grouped by number of inputs the same way.  In an RK stage a
pot or multiplying DAC read only by sums has no row at all: each reader computes
``setting·input`` inside its sum (``gp``/``srs``: the same product, so the same rounding),
and the loop writes the stage states straight into ``w``.  A patch pays only for what it
has: the rarer elements (relays, comparators, logic, functions, delays …) share one
per-row dispatch (``_generic``, a call per segment), delay writes and located elements have
their own row lists, integrator modes run only when an integrator has a ``reset`` or
``load`` port.  The pass is written out (as text, :data:`PASS_BODY`) in the run loop, at
the step start and at the stage, so that no call — and, in numba, no array reference
counting — happens per stage.  What a row reads is laid out for that loop: the hot tables
(``hot``, ``ihot``, ``src``, ``srs``, ``isig``, the segment bounds) hold unsigned 32-bit
indices (:data:`IDX`; numba tests every signed index for < 0 and, a 2-D row, multiplies by
its stride), ``hot``/``ihot`` flat with three entries a row, and the integrator
coefficients (−rate) and the folded settings are read from ``p`` once a call (``ik``, ``gp``).
No call site passes ``_generic`` a literal (numba would compile it once per literal value).

Every element computes the same expression, with the same floating-point operations in the
same order, as in the straight-line kernel (:mod:`hybridsim.machine.codegen`), so both give
bit-identical traces (a plain summing term is read as ``gain·(1.0·u)``: exact); any
topological order gives the same values, because an element reads only its inputs and
writes only its own output and memory.

``prog`` = ``(seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, seg_s, srs, pk, isig,
iseg, ihot)``:

* ``seg`` rows ``[op, r0, r1]``: rows ``r0 … r1-1`` run operation ``op`` (:data:`SEG`);
  ``seg_s``: the same without integrator copies and folded rows (a stage's);
* ``hot``, three entries a row ``[out, a, b]``: a row's output signal and up to two operands
  (signal indices, a parameter offset, or the start and length of a span of ``src``/``gain``),
  per operation;
* ``ops`` rows (the generic form, for the per-row dispatch): ``[kind, signal, state, poff,
  moff, in_start, in_count, port0, port1, port2]`` (a DAC's ``state`` column is 1 for a
  linear hold, a located element's its event number; a function's ``in_start``/``in_count``
  locate its postfix program: op codes in ``src``, constants in ``gain``);
* ``src``/``gain``: summing inputs (signal index, gain), spans referenced by rows; ``srs``/``pk``:
  a stage's source of each term and the p slot of its folded pot or DAC (−1: none);
* ``integ`` rows ``[signal, state, poff, in_start, in_count, hold, reset, load, load_value,
  moff]`` (signals, −1 none), in ``iseg`` segments ``[number of inputs, r0, r1]``; ``ictl``:
  the rows of ``integ`` with ``hold`` or ``reset``; ``isig``: each state's signal; ``ihot``,
  three entries an ``integ`` row: its span start, its state and the p slot of its rate;
* ``lrows``: the ``ops`` rows of the located elements, by event number; ``drows``: the ``ops``
  rows of the delays; ``meta`` = ``[any integrator reset/load, number located]``.
"""
from __future__ import annotations

import re

import numpy as np

from .codegen import CHECK_SOURCE, HEADER, RUN_STEPS_LOCATE_SOURCE, SCHEDULE_SOURCE, has_modes, located
from .layout import Layout
from .patchboard import Patch
from .timefunc import compile_function, encode
from .wallclock import PACED_SOURCE

#: Element kind codes of the generic ``ops`` rows.
KIND_CODES = {name: i for i, name in enumerate([
    "integrator", "summer", "inverter", "pot", "dac", "adc", "multiplier", "divider", "sqrt",
    "dfg", "limiter", "deadband", "comparator", "switch", "relay", "track_hold", "delay",
    "reference", "noise", "function", "abs", "sign", "min", "max", "and", "or", "not",
    "flipflop", "monostable", "edge"])}
#: Port order of each kind in the op table.
PORTS = {"pot": ("input",), "dac": ("input",), "adc": ("input",), "multiplier": ("x", "y"),
         "divider": ("x", "y"), "sqrt": ("input",), "dfg": ("input",), "limiter": ("input",),
         "deadband": ("input",), "switch": ("control", "a", "b"), "relay": ("input",),
         "track_hold": ("input", "control"), "delay": ("input",), "abs": ("input",),
         "sign": ("input",), "min": ("a", "b"), "max": ("a", "b"), "and": ("a", "b"),
         "or": ("a", "b"), "not": ("input",), "flipflop": ("set", "reset"),
         "monostable": ("input",), "edge": ("input",)}
#: The index type of the hot-path tables (``hot``, ``src``, ``srs``, ``isig``, ``ihot``): unsigned,
#: so that numba reads ``v[i]`` without the negative-index wraparound test, and half the bytes.
IDX = np.uint32
#: Integrator control ports in the integ table (columns 5…8).
INTEG_PORTS = ("hold", "reset", "load", "load_value")
#: Segment operations, in the order they run within a level.  ``generic``: the per-row
#: dispatch on the ``ops`` row's kind (every element the others do not cover).
SEG = {name: i for i, name in enumerate([
    "generic", "copy", "pot", "sum1", "sum2", "sum3", "sum", "dac", "dac_const", "multiplier",
    "adc", "limiter", "fold"])}

#: The body of one evaluation pass (segments, then the integrator derivatives), written
#: into ``_pass`` and, with the run loop's own arrays, into every stage of the plain loop.
PASS_BODY = """\
{i}    for s in range({seg}.shape[0]):
{i}        op = {seg}[s, 0]
{i}        r0 = {seg}[s, 1]
{i}        r1 = {seg}[s, 2]
{i}        if op == 2 or op == 12:      # pot (folded into its readers in a stage)
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = p[hot[3 * ro + 1]] * {sig}[hot[3 * ro + 2]]
{i}        elif op == 1:    # integrator output
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = {x}[hot[3 * ro + 1]]
{i}        elif op == 3:    # inverter, or a summer of one input
{i}            for ro in range(r0, r1):
{i}                a = hot[3 * ro + 1]
{i}                {sig}[hot[3 * ro]] = -(TERM(a))
{i}        elif op == 4:    # summer of two inputs
{i}            for ro in range(r0, r1):
{i}                a = hot[3 * ro + 1]
{i}                {sig}[hot[3 * ro]] = -(TERM(a) + TERM(a + 1))
{i}        elif op == 5:    # summer of three inputs
{i}            for ro in range(r0, r1):
{i}                a = hot[3 * ro + 1]
{i}                {sig}[hot[3 * ro]] = -((TERM(a) + TERM(a + 1))
{i}                                   + TERM(a + 2))
{i}        elif op == 6:    # summer of more inputs
{i}            for ro in range(r0, r1):
{i}                a = hot[3 * ro + 1]
{i}                acc = TERM(a)
{i}                for qs in range(a + 1, a + hot[3 * ro + 2]):
{i}                    acc += TERM(qs)
{i}                {sig}[hot[3 * ro]] = -acc
{i}        elif op == 7:    # multiplying DAC (stairstep)
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = p[hot[3 * ro + 1]] * {sig}[hot[3 * ro + 2]]
{i}        elif op == 8:    # DAC without input, reference
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = p[hot[3 * ro + 1]]
{i}        elif op == 9:    # multiplier
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = {sig}[hot[3 * ro + 1]] * {sig}[hot[3 * ro + 2]]
{i}        elif op == 10:   # ADC trunk
{i}            for ro in range(r0, r1):
{i}                {sig}[hot[3 * ro]] = {sig}[hot[3 * ro + 1]]
{i}        elif op == 11:   # limiter
{i}            for ro in range(r0, r1):
{i}                o = hot[3 * ro + 1]
{i}                {sig}[hot[3 * ro]] = min(max({sig}[hot[3 * ro + 2]], p[o]), p[o + 1])
{i}        else:            # generic
{i}            _generic(r0, r1, hot, ops, {x}, p, m, {sig}, {k}, {h}, {t}, {start}, {jev}, src, gain)
{i}    for s in range(iseg.shape[0]):     # the integrators' derivatives, by number of inputs
{i}        nt = iseg[s, 0]
{i}        r0 = iseg[s, 1]
{i}        r1 = iseg[s, 2]
{i}        if nt == 1:
{i}            for ro in range(r0, r1):
{i}                a = ihot[3 * ro]
{i}                {dx}ihot[3 * ro + 1]] = {ik} * TERM(a)
{i}        elif nt == 2:
{i}            for ro in range(r0, r1):
{i}                a = ihot[3 * ro]
{i}                {dx}ihot[3 * ro + 1]] = {ik} * (TERM(a) + TERM(a + 1))
{i}        elif nt == 3:
{i}            for ro in range(r0, r1):
{i}                a = ihot[3 * ro]
{i}                {dx}ihot[3 * ro + 1]] = {ik} * ((TERM(a) + TERM(a + 1)) + TERM(a + 2))
{i}        else:
{i}            for ro in range(r0, r1):
{i}                a = ihot[3 * ro]
{i}                acc = TERM(a)
{i}                for qs in range(a + 1, a + nt):
{i}                    acc += TERM(qs)
{i}                {dx}ihot[3 * ro + 1]] = {ik} * acc
{i}    for q in range(ictl.shape[0]):
{i}        r = ictl[q]
{i}        if integ[r, 5] >= 0 and {sig}[integ[r, 5]] > 0.5:
{i}            {dx}integ[r, 1]] = 0.0
{i}        if integ[r, 6] >= 0 and {sig}[integ[r, 6]] > 0.5:
{i}            {dx}integ[r, 1]] = 0.0
"""


I1, I2 = " " * 4, " " * 8   # the pass body is indented 4 more: the loop body, a stage branch


def _body(folded: bool, **names: str) -> str:
    """PASS_BODY with its names; ``folded``: a stage's pass, over the stage segments (no
    integrator copies, no folded pots) with every summing term read through ``gp``/``srs``: one
    product ``gp·input`` where ``gp`` = gain × folded setting has at most one factor other than
    1 (:func:`foldable`), so it is ``gain·(setting·input)`` exactly."""
    # parenthesised: ``ik * TERM`` must be ``−rate·(gain·input)``, the straight-line order, not
    # ``(−rate·gain)·input`` (a one-input integrator of gain 10 or on a folded pot rounds otherwise)
    term = (r"(gp[\1] * {sig}[srs[\1]])" if folded else r"(gain[\1] * {sig}[src[\1]])").format(**names)
    seg = "seg_s" if folded else "seg"
    return re.sub(r"TERM\(([^()]+)\)", term, PASS_BODY.format(seg=seg, **names))


def _pass_at(indent: str, x: str, sig: str, dx: str, t: str, start: str, folded: bool = False) -> str:
    """The pass body over the run loop's own arrays (textual: no call, no array refcounts);
    ``dx`` opens the subscript of a derivative (``"sl[0, "``), ``start`` names the loop's
    ``yes``/``no``.  The generic call's flags are the loop's non-literal ``yes``/``no``/``k``/
    ``kz``/``nev`` (a literal argument would compile ``_generic`` once per literal value), the
    integrator coefficients its ``ik`` (−rate, read from ``p`` once a call)."""
    stage = start == "no"
    return _body(folded, i=indent, x=x, sig=sig, dx=dx, k="kz" if stage else "k",
                 h="0.0" if stage else "h", t=t, start=start, jev="nev", ik="ik[ro]")


def _pass_src(dx: str) -> str:
    return _body(False, i="", x="x", sig="sig", dx=dx, k="k", h="h", t="t", start="start", jev="jev",
                 ik="(-p[ihot[3 * ro + 2]])")


_COMMON = HEADER + """
_INL = dict(_JIT, inline="always")   # inlined at numba IR level: no call, no array refcounts

@njit(**_INL)
def _sum(sig, src, gain, a, n):
    acc = gain[a] * sig[src[a]]
    for q in range(a + 1, a + n):
        acc += gain[q] * sig[src[q]]
    return acc


@njit(**_JIT)
def _feval(fcode, fconst, a, n, t, p, o, st, base):
    # the postfix program of a function source (timefunc.OPS), as timefunc.infix spells it;
    # its stack is the element's scratch memory st[base …] (no allocation in the kernel)
    sp = base
    for q in range(a, a + n):
        op = fcode[q]
        if op == 0:
            st[sp] = fconst[q]
            sp += 1
        elif op == 1:
            st[sp] = t
            sp += 1
        elif op == 2:
            st[sp - 1] = -st[sp - 1]
        elif op <= 7:
            b = st[sp - 1]
            u = st[sp - 2]
            sp -= 1
            if op == 3:
                st[sp - 1] = u + b
            elif op == 4:
                st[sp - 1] = u - b
            elif op == 5:
                st[sp - 1] = u * b
            elif op == 6:
                st[sp - 1] = u / b
            else:
                st[sp - 1] = u ** b
        elif op == 8:
            st[sp - 1] = ipow(st[sp - 1], int(fconst[q]))
        elif op <= 15 or op == 17 or op == 18:
            u = st[sp - 1]
            if op == 9:
                y = math.sin(u)
            elif op == 10:
                y = math.cos(u)
            elif op == 11:
                y = math.tan(u)
            elif op == 12:
                y = math.exp(u)
            elif op == 13:
                y = math.log(u)
            elif op == 14:
                y = math.sqrt(u)
            elif op == 15:
                y = math.atan(u)
            elif op == 17:
                y = abs(u)
            else:
                y = fsign(u)
            st[sp - 1] = y
        elif op == 21:
            st[sp - 3] = min(max(st[sp - 3], st[sp - 2]), st[sp - 1])
            sp -= 2
        elif op == 28:
            st[sp - 3] = fpulse3(st[sp - 3], st[sp - 2], st[sp - 1])
            sp -= 2
        elif op == 29 or op == 30:
            if op == 29:
                st[sp - 4] = fpulse(st[sp - 4], st[sp - 3], st[sp - 2], st[sp - 1])
            else:
                st[sp - 4] = fpulses(st[sp - 4], st[sp - 3], st[sp - 2], st[sp - 1])
            sp -= 3
        elif op == 31:
            st[sp - 1] = ftable(st[sp - 1], p, o + 1)
        else:
            b = st[sp - 1]
            u = st[sp - 2]
            sp -= 1
            if op == 16:
                y = math.atan2(u, b)
            elif op == 19:
                y = min(u, b)
            elif op == 20:
                y = max(u, b)
            elif op == 22:
                y = 1.0 if u > b else 0.0
            elif op == 23:
                y = 1.0 if u >= b else 0.0
            elif op == 24:
                y = 1.0 if u < b else 0.0
            elif op == 25:
                y = 1.0 if u <= b else 0.0
            elif op == 26:
                y = fstep(u, b)
            else:
                y = framp(u, b)
            st[sp - 1] = y
    return st[base] / p[o]


@njit(**_INL)
def _elem(r, ops, x, p, m, sig, k, h, t, start, jev, src, gain):
    # one element of a generic segment, dispatched on its kind (the elements without a
    # segment operation of their own)
    kind = ops[r, 0]
    o = ops[r, 3]
    mo = ops[r, 4]
    u = sig[ops[r, 7]] if ops[r, 7] >= 0 else 0.0
    if kind == 14:
        if start:
            if jev >= 0 and ops[r, 2] == jev:
                rn = relay_event(u, m[mo], p[o], p[o + 1], p[o + 3], True)
            else:
                rn = relay_next(u, m[mo], p[o], p[o + 1], p[o + 3])
            if rn != m[mo]:
                m[mo + 1] += 1.0
                m[mo] = rn
        y = p[o + 2] * m[mo]
    elif kind == 12:
        if start:
            e = _sum(sig, src, gain, ops[r, 5], ops[r, 6])
            if jev >= 0 and ops[r, 2] == jev:
                m[mo] = comparator_event(e, m[mo], p[o], True)
            else:
                m[mo] = comparator_next(e, m[mo], p[o])
        y = m[mo]
    elif kind == 4:
        c0 = (p[o] + p[o + 1] * (t - p[o + 2])) if ops[r, 2] == 1 else p[o]
        y = c0 * u if ops[r, 7] >= 0 else c0
    elif kind == 7:
        y = u / sig[ops[r, 8]]
    elif kind == 8:
        y = math.sqrt(u) if u > 0.0 else 0.0
    elif kind == 9:
        y = pwl(u, p, o)
    elif kind == 11:
        y = (u - p[o]) if u > p[o] else ((u + p[o]) if u < -p[o] else 0.0)
    elif kind == 13:
        y = sig[ops[r, 8]] if u > 0.5 else sig[ops[r, 9]]
    elif kind == 15:
        if start:
            if sig[ops[r, 8]] > 0.5:
                m[mo] = u
            y = m[mo]
        else:
            y = u if sig[ops[r, 8]] > 0.5 else m[mo]
    elif kind == 16:
        y = delay_hermite(m, p, o, t) if ops[r, 2] == 1 else delay_at(m, p, o, t)
    elif kind == 18:
        if start:
            m[mo] = p[o] * gauss(p[o + 2], noise_index(k, h, p[o + 1]))
        y = m[mo]
    elif kind == 19:
        y = _feval(src, gain, ops[r, 5], ops[r, 6], t, p, o, m, mo)
    elif kind == 20:
        y = abs(u)
    elif kind == 21:
        y = fsign(u)
    elif kind == 22:
        y = min(u, sig[ops[r, 8]])
    elif kind == 23:
        y = max(u, sig[ops[r, 8]])
    elif kind >= 24 and kind <= 27:
        if start:
            if kind == 24:
                m[mo] = logic_and(u, sig[ops[r, 8]])
            elif kind == 25:
                m[mo] = logic_or(u, sig[ops[r, 8]])
            elif kind == 26:
                m[mo] = logic_not(u)
            else:
                m[mo] = flipflop_next(u, sig[ops[r, 8]], m[mo])
        y = m[mo]
    elif kind == 28:
        if start:
            mono_out(m, mo, u, t, p[o])
        y = m[mo + 4]
    elif kind == 29:
        if start:
            edge_out(m, mo, u, t, p[o])
        y = m[mo + 3]
    elif kind == 0:
        y = x[ops[r, 2]]
    elif kind == 1 or kind == 2:
        y = -_sum(sig, src, gain, ops[r, 5], ops[r, 6])
    elif kind == 3:
        y = p[o] * u
    elif kind == 5:
        y = u
    elif kind == 6:
        y = u * sig[ops[r, 8]]
    elif kind == 10:
        y = min(max(u, p[o]), p[o + 1])
    else:
        y = p[o]
    return y


@njit(**_JIT)
def _generic(r0, r1, hot, ops, x, p, m, sig, k, h, t, start, jev, src, gain):
    for r in range(r0, r1):
        sig[hot[3 * r]] = _elem(r, ops, x, p, m, sig, k, h, t, start, jev, src, gain)
    return 0


@njit(**_JIT)
def _pass(x, p, m, sig, dx, k, h, t, start, jev, seg, hot, ops, src, gain, integ, ictl, iseg, ihot):
""" + _pass_src("dx[") + """    return 0


@njit(**_JIT)
def _start_rest(x, p, m, sig, dx, k, h, t, writes, prog):
    # a step start after its pass: integrator reset/load (and a second pass when a state
    # changed), the delay lines' writes
    seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, _s, _r, _k, _i, iseg, ihot = prog
    if meta[0] != 0:
        chg = 0.0
        for r in range(integ.shape[0]):
            j = integ[r, 1]
            o = integ[r, 2]
            if integ[r, 6] >= 0 and sig[integ[r, 6]] > 0.5:
                if x[j] != p[o]:
                    x[j] = p[o]
                    chg = 1.0
            if integ[r, 7] >= 0:
                if load_fire(m, integ[r, 9], sig[integ[r, 7]], t) > 0.5:
                    x[j] = sig[integ[r, 8]]
                    chg = 1.0
        if chg > 0.5:
            _pass(x, p, m, sig, dx, k, h, t, np.bool_(False), np.int64(-1), seg, hot, ops, src, gain, integ,
                  ictl, iseg, ihot)
    if writes:
        for q in range(drows.shape[0]):
            r = drows[q]
            if ops[r, 2] == 1:
                delay_write2(m, p, ops[r, 3], k, sig[ops[r, 7]], dx[ops[r, 8]])
            else:
                delay_write(m, p, ops[r, 3], k, sig[ops[r, 7]])
    return 0


@njit(**_JIT)
def _eval(x, p, m, sig, dx, k, h, t, start, jev, writes, prog):
    seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, _s, _r, _k, _i, iseg, ihot = prog
    _pass(x, p, m, sig, dx, k, h, t, start, jev, seg, hot, ops, src, gain, integ, ictl, iseg, ihot)
    if start and (meta[0] != 0 or (writes and drows.shape[0] > 0)):
        _start_rest(x, p, m, sig, dx, k, h, t, writes, prog)
    return 0


@njit(**_JIT)
def start(x, p, m, v, dx, k, h, w, prog):
    return _eval(x, p, m, v, dx, k, h, k * h, np.bool_(True), np.int64(-1), np.bool_(True), prog)


@njit(**_JIT)
def stage(x, p, m, dx, t, w, prog):
    seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, _s, _r, _k, _i, iseg, ihot = prog
    return _pass(x, p, m, w, dx, np.int64(0), 0.0, t, np.bool_(False), np.int64(-1), seg, hot, ops, src, gain,
                 integ, ictl, iseg, ihot)


# the same, inlined into the plain run loop (no call per stage)
@njit(**_JIT)
def probe(x, p, m, dx, t, g, w, prog):
    seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, _s, _r, _k, _i, iseg, ihot = prog
    _pass(x, p, m, w, dx, np.int64(0), 0.0, t, np.bool_(False), np.int64(-1), seg, hot, ops, src, gain, integ,
          ictl, iseg, ihot)
    for j in range(lrows.shape[0]):
        r = lrows[j]
        o = ops[r, 3]
        if ops[r, 0] == 12:
            g[j] = comparator_margin(_sum(w, src, gain, ops[r, 5], ops[r, 6]), m[ops[r, 4]], p[o])
        else:
            g[j] = relay_margin(w[ops[r, 7]], m[ops[r, 4]], p[o], p[o + 1], p[o + 3])
    return 0


@njit(**_JIT)
def event(x, p, m, v, dx, k, h, t, jev, w, prog):
    return _eval(x, p, m, v, dx, k, h, t, np.bool_(True), jev, np.bool_(False), prog)


@njit(**_JIT)
def n_located(prog):
    return prog[9][1]


@njit(**_INNER)
def borrow_prog(prog):
    # the op program as it is (codegen's generic located loop borrows the other arrays)
    return prog
""" + CHECK_SOURCE

#: The plain run loop (a patch without located elements).
PLAIN_LOOP_SOURCE = """
@njit(**_JIT)
def run_steps(x, p, m, v, w, prog, k0, nsteps, final, h, method, rec_idx, rec_every,
              rec_t, rec_v, cnt, watch, thr, ovl_t, ovl_peak, stop_on_overload):
    # codegen.RUN_STEPS_SOURCE with the start and the stages written out over the pass body:
    # the same operations in the same order (so the same trace), no call per stage
    seg, hot, ops, src, gain, integ, ictl, lrows, drows, meta, seg_s, srs, pk, isig, iseg, ihot = prog
    rest = meta[0] != 0 or drows.shape[0] > 0
    # p is constant within a call (DAC rows load between calls): each summing term's gain times
    # its folded pot or DAC setting, read once (gain·(setting·u) = (gain·setting)·u exactly,
    # the gain of a folded term being 1.0), the gain alone for a plain term
    gp = gain.copy()
    for q in range(src.shape[0]):
        if pk[q] >= 0:
            gp[q] = gain[q] * p[pk[q]]     # exact: a folded term's gain is 1.0 (foldable)
    ik = np.empty(integ.shape[0])    # each integrator's coefficient −rate, read once (negation: exact)
    for r in range(integ.shape[0]):
        ik[r] = -p[ihot[3 * r + 2]]
    # the generic call's arguments, not literals (one compile of _generic for every call site)
    yes = np.bool_(True)
    no = np.bool_(False)
    kz = np.int64(0)
    nev = np.int64(-1)
    nx = x.shape[0]
    sl = np.zeros((4, nx))     # slopes: the step start's (k1), then each stage's
    dx = np.zeros(nx)          # k1 again, as a vector, for the reset/load pass and delay writes
    nrec = rec_t.shape[0]
    nst = 0 if method == 0 else (1 if method == 1 else 3)
    krem = k0 % rec_every       # k % rec_every, kept by counting (no division per step)
    nw = watch.shape[0]
    lim = np.empty(v.shape[0])
    _limits(lim, watch, thr, ovl_t)
    for n in range(nsteps + 1):
        k = k0 + n
        t = k * h
        q = 0
""" + _pass_at(I1, "x", "v", "sl[0, ", "t", "yes") + """        if rest:
            for i in range(nx):
                dx[i] = sl[0, i]
            _start_rest(x, p, m, v, dx, k, h, t, yes, prog)
            for i in range(nx):
                sl[0, i] = dx[i]
        # the lamps inline: while each watched |v| is within lim (the threshold while its lamp
        # is off, 1e300 once lit) only its peak rises, as _check would raise it; at the first
        # that is not, _check takes over from there (on exactly the state it would have seen)
        st = 0
        for j in range(nw):
            i = watch[j]
            a = abs(v[i])
            if a <= lim[i]:
                if a > ovl_peak[i]:
                    ovl_peak[i] = a
            else:
                st = _check(v, k, h, watch[j:], thr, ovl_t, ovl_peak)
                _limits(lim, watch, thr, ovl_t)
                break
        if not (n == nsteps and not final):
            if krem == 0 and cnt[0] < nrec:
                r = cnt[0]
                rec_t[r] = k * h
                for j in range(rec_idx.shape[0]):
                    rec_v[r, j] = v[rec_idx[j]]
                cnt[0] = r + 1
        if st == 2 or (st == 1 and stop_on_overload):
            return st
        if n == nsteps:
            return 0
        for q in range(nst):     # Heun: x + h·k1 at t + h; RK4: x + h/2·k1, x + h/2·k2 at t + h/2, x + h·k3 at t + h
            c = h * 0.5 if (method == 2 and q < 2) else h
            ts = t + 0.5 * h if (method == 2 and q < 2) else t + h
            for i in range(isig.shape[0]):   # the integrator outputs, straight into w (x may
                w[isig[i]] = x[i] + c * sl[q, i]   # have a dummy state when there is none)
            qq = q + 1
""" + _pass_at(I2, "x", "w", "sl[qq, ", "ts", "no", folded=True) + """        if method == 0:
            for i in range(nx):
                x[i] = x[i] + h * sl[0, i]
        elif method == 1:
            for i in range(nx):
                x[i] = x[i] + (h * 0.5) * (sl[0, i] + sl[1, i])
        else:
            for i in range(nx):
                x[i] = x[i] + (h / 6.0) * (((sl[0, i] + 2.0 * sl[1, i]) + 2.0 * sl[2, i]) + sl[3, i])
        cnt[1] += 1
        krem += 1
        if krem == rec_every:
            krem = 0
    return 0

"""

#: Two modules, each compiled once for every patch: without and with located elements
#: (the second has the run loop that splits a step at a switching instant).
TABLE_SOURCE = _COMMON + PLAIN_LOOP_SOURCE + SCHEDULE_SOURCE + PACED_SOURCE
TABLE_LOCATE_SOURCE = _COMMON + RUN_STEPS_LOCATE_SOURCE + SCHEDULE_SOURCE + PACED_SOURCE


def levels(patch: Patch) -> dict[str, int]:
    """Each component's level: 0 for an element whose output is known from the state alone
    (integrators, delays, sources), else one more than its highest source."""
    lev: dict[str, int] = {}
    for cid in patch.order:   # an evaluation order: every source of a feedthrough element first
        c = patch.components[cid]
        srcs = c.sources() if c.type.feedthrough else []
        lev[cid] = 1 + max((lev[w.source] for w in srcs), default=-1) if srcs else 0
    return lev


#: Elements whose summing inputs a stage reads through ``gp``/``srs`` (a comparator sums only at
#: a step start, so it never reads a folded output in a stage).
SUMMING = ("summer", "inverter", "integrator", "comparator")


def foldable(patch: Patch) -> set[str]:
    """Pots and stairstep multiplying DACs read only as summing inputs of gain 1: in a stage
    their ``setting·input`` is computed inside each reader's sum (the same product, so the same
    rounding) instead of in a row of its own."""
    ported = {w.source for c in patch.components.values() for w in c.ports.values()}
    summed_by_other = {w.source for c in patch.components.values() if c.kind not in SUMMING
                       for w in c.inputs}
    # a term of gain other than 1 keeps its pot in a row: gain·(setting·input) is two roundings,
    # so a stage's term is one product gain × setting (exact) only while one of them is 1
    scaled = {w.source for c in patch.components.values() for w in c.inputs if w.gain != 1.0}
    return {c.id for c in patch.components.values()
            if (c.kind == "pot" or (c.kind == "dac" and not c.linear_hold and "input" in c.ports))
            and c.id not in ported and c.id not in summed_by_other and c.id not in scaled}


def _seg_op(c, layout: Layout, fold: set[str] = frozenset()) -> str:
    """The segment operation that computes ``c``."""
    if c.id in fold:
        return "fold"
    kind = c.kind
    if kind == "integrator":
        return "copy"
    if kind in ("summer", "inverter"):
        n = len(c.inputs)
        return {1: "sum1", 2: "sum2", 3: "sum3"}.get(n, "sum")
    if kind == "dac" and not c.linear_hold:
        return "dac" if "input" in c.ports else "dac_const"
    if kind == "reference":
        return "dac_const"
    if kind in ("pot", "multiplier", "adc", "limiter"):
        return kind
    return "generic"


def table_program(patch: Patch, layout: Layout) -> tuple:
    """The arrays the table-driven kernel runs for ``patch`` (see :data:`TABLE_SOURCE`)."""
    lev = levels(patch)
    pos = {cid: i for i, cid in enumerate(patch.order)}
    fold = foldable(patch)
    opname = {cid: _seg_op(patch.components[cid], layout, fold) for cid in patch.order}
    rows = sorted(patch.order, key=lambda cid: (lev[cid], SEG[opname[cid]], pos[cid]))
    n = len(rows)
    ops = np.full((n, 10), -1, dtype=np.int64)
    hot = np.full((n, 4), -1, dtype=np.int64)
    loc = {c.id: j for j, c in enumerate(located(patch))}
    src: list[int] = []
    gain: list[float] = []
    seg: list[list[int]] = []
    lrows = np.zeros(len(loc), dtype=np.int64)
    drows: list[int] = []

    def span(c) -> int:
        a = len(src)
        for w in c.inputs:
            src.append(layout.signal[w.source])
            gain.append(w.gain)
        return a

    for r, cid in enumerate(rows):
        c = patch.components[cid]
        op = SEG[opname[cid]]
        if seg and seg[-1][0] == op and seg[-1][3] == lev[cid]:
            seg[-1][2] = r + 1
        else:
            seg.append([op, r, r + 1, lev[cid]])
        ops[r, 0] = KIND_CODES[c.kind]
        ops[r, 1] = layout.signal[cid]
        ops[r, 2] = layout.state.get(cid, 1 if c.linear_hold else loc.get(cid, -1))
        if c.kind == "delay" and layout.delay_hermite(c):
            ops[r, 2] = 1   # read by Hermite; port1 column: the input integrator's state
        ops[r, 3] = layout.poff[cid]
        ops[r, 4] = layout.moff[cid]
        ops[r, 5] = len(src)
        ops[r, 6] = 0
        if c.kind == "function":
            codes, consts = encode(compile_function(c))   # op codes and constants side by side
            ops[r, 5], ops[r, 6] = len(src), len(codes)
            src += codes.tolist()
            gain += consts.tolist()
        elif c.kind != "integrator":
            ops[r, 5] = span(c)
            ops[r, 6] = len(c.inputs)
        for q, port in enumerate(PORTS.get(c.kind, ())):
            if port in c.ports:
                ops[r, 7 + q] = layout.signal[c.ports[port].source]
        if c.kind == "delay":
            drows.append(r)
            if layout.delay_hermite(c):
                ops[r, 8] = layout.state[c.ports["input"].source]
        if cid in loc:
            lrows[loc[cid]] = r
        name = opname[cid]
        hot[r, 0] = layout.signal[cid]
        if name == "fold":
            name = "pot"
        if name == "copy":
            hot[r, 1] = layout.state[cid]
        elif name.startswith("sum"):
            hot[r, 1], hot[r, 2] = ops[r, 5], ops[r, 6]
        elif name in ("pot", "dac", "limiter"):
            hot[r, 1], hot[r, 2] = ops[r, 3], ops[r, 7]
        elif name == "dac_const":
            hot[r, 1] = ops[r, 3]
        elif name == "multiplier":
            hot[r, 1], hot[r, 2] = ops[r, 7], ops[r, 8]
        elif name == "adc":
            hot[r, 1] = ops[r, 7]
    integrators = sorted(patch.integrators, key=lambda c: len(c.inputs))   # grouped by inputs
    integ = np.zeros((len(integrators), 10), dtype=np.int64)
    iseg: list[list[int]] = []
    for r, c in enumerate(integrators):
        if iseg and iseg[-1][0] == len(c.inputs):
            iseg[-1][2] = r + 1
        else:
            iseg.append([len(c.inputs), r, r + 1])
        integ[r] = (layout.signal[c.id], layout.state[c.id], layout.poff[c.id], len(src),
                    len(c.inputs),
                    *(layout.signal[c.ports[q].source] if q in c.ports else -1 for q in INTEG_PORTS),
                    layout.moff[c.id])
        span(c)
    ictl = np.array([r for r, c in enumerate(integrators) if "hold" in c.ports or "reset" in c.ports],
                    dtype=np.int64)
    segs = np.array([s[:3] for s in seg], dtype=np.int64).reshape(-1, 3)
    meta = np.array([1 if has_modes(patch) else 0, len(loc)], dtype=np.int64)
    # a stage: no integrator copies (the loop writes the stage state into w), no folded rows,
    # every summing term of a folded element read as setting (pk: its p slot) × its input
    seg_s = segs[~np.isin(segs[:, 0], [SEG["copy"], SEG["fold"]])].reshape(-1, 3)
    srs = np.array(src, dtype=np.int64)
    pk = np.full(len(src), -1, dtype=np.int64)
    row_of = {cid: r for r, cid in enumerate(rows)}
    integ_of = {c.id: r for r, c in enumerate(integrators)}
    for c in patch.components.values():
        if c.kind in SUMMING:
            a = int(integ[integ_of[c.id], 3]) if c.kind == "integrator" else int(ops[row_of[c.id], 5])
            for q, w in enumerate(c.inputs):
                if w.source in fold:
                    f = patch.components[w.source]
                    srs[a + q] = layout.signal[f.ports["input"].source]
                    pk[a + q] = layout.poff[f.id]
    isig = np.array([layout.signal[c.id] for c in sorted(patch.integrators, key=lambda c: layout.state[c.id])],
                    dtype=IDX)
    # the hot path's indices unsigned (an index of a signed type is tested for < 0 on every read)
    ihot = np.column_stack([integ[:, 3], integ[:, 1], integ[:, 2] + 1]).astype(IDX).ravel()
    return (segs.astype(IDX), np.where(hot < 0, 0, hot)[:, :3].astype(IDX).ravel(), ops,
            np.array(src, dtype=IDX), np.array(gain, dtype=float), integ, ictl, lrows,
            np.array(drows, dtype=np.int64), meta, seg_s.astype(IDX), srs.astype(IDX), pk, isig,
            np.array(iseg, dtype=IDX).reshape(-1, 3), ihot)
