"""The wall clock inside compiled code, and the paced frame loop built on it.

:func:`wall_clock` reads the monotonic clock (``clock_gettime(CLOCK_MONOTONIC)``, the
clock of :func:`time.perf_counter` on Linux) from nopython code: a numba intrinsic that
calls the C library's ``clock_gettime`` by name, so the kernels that use it stay cacheable
(an external symbol of the C library, not a run-time address).  :func:`now` is the same
clock for Python code, so that times taken on both sides of a compiled call compare.

:data:`PACED_SOURCE` is appended to every generated kernel: ``run_paced``, the intervals of a
table-driven schedule each started at its wall deadline, in one compiled call for many
interrupts (the digital console's frame loop when no Python task needs the interval; see
:mod:`hybridsim.digital.console`).
"""
from __future__ import annotations

import time

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

#: The clock id of ``CLOCK_MONOTONIC`` on this OS (1 on Linux), baked into the compiled code.
CLOCK_ID = int(getattr(time, "CLOCK_MONOTONIC", 1))


@intrinsic
def _monotonic_ns(typingctx):
    """``clock_gettime(CLOCK_MONOTONIC)`` in integer nanoseconds."""
    def codegen(context, builder, signature, args):
        i32, i64 = ir.IntType(32), ir.IntType(64)
        timespec = ir.LiteralStructType([i64, i64])       # struct timespec {time_t; long}
        fnty = ir.FunctionType(i32, [i32, timespec.as_pointer()])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
        ts = cgutils.alloca_once(builder, timespec)
        builder.call(fn, [ir.Constant(i32, CLOCK_ID), ts])
        sec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 0))
        nsec = builder.load(cgutils.gep_inbounds(builder, ts, 0, 1))
        return builder.add(builder.mul(sec, ir.Constant(i64, 1_000_000_000)), nsec)
    return types.int64(), codegen


@njit(cache=True, nogil=True)
def wall_clock() -> float:
    """Monotonic wall time in seconds (callable from nopython code)."""
    return _monotonic_ns() / 1e9      # as time.perf_counter rounds it


def now() -> float:
    """The same clock as :func:`wall_clock`, from Python."""
    return wall_clock()


#: Rows of the per-interrupt log ``run_paced`` writes (column = interrupt).
LOG_ROWS = ("t", "lateness", "digital", "analog", "cycle", "budget", "time_scale")
#: Slots of the ``clock`` array passed to ``run_paced``.
CLK_DEADLINE, CLK_BUDGET, CLK_SPIN, CLK_RETURN_BY, CLK_TIME_SCALE, CLK_WAKE, CLK_DONE, CLK_PACED = range(8)
#: ``run_paced`` return codes beyond the kernel's (0 done, 1 overload, 2 non-finite).
PACED_OVERRUN, PACED_SLEEP, PACED_RETURN = 3, 4, 5

PACED_SOURCE = '''

from hybridsim.machine.wallclock import (wall_clock, CLK_DEADLINE, CLK_BUDGET, CLK_SPIN, CLK_RETURN_BY,
                                         CLK_TIME_SCALE, CLK_WAKE, CLK_DONE, CLK_PACED, PACED_OVERRUN,
                                         PACED_SLEEP, PACED_RETURN)


@njit(**_JIT)
def run_paced(x, p, m, v, w, prog, k0, i0, i1, i_last, spi, h, method, dac_slot, dac_scale,
              dac_q, dac_ramp, dac_table, rec_idx, rec_every, rec_t, rec_v, cnt, watch, thr, ovl_t,
              ovl_peak, stop_on_overload, done, clock, log):
    """Intervals i0 … i1-1 as run_schedule (from step k0; cnt[1] counts the steps), each
    started on the wall clock at its deadline.

    clock: [deadline of interval i0, budget, spin, return-by (wall time after which to hand
    back at the next interrupt), time scale, out: wake and end of the last interval, paced
    (0: unpaced, no waiting, no overrun)].  Before interval i: if its deadline is more
    than spin away, return 4 (the caller sleeps); past return-by, return 5; otherwise spin to
    the deadline, load the DACs (row i, quantised; ramps), integrate the interval.  log
    (rows t, lateness, digital, analog, cycle, budget, time scale) gets column i.  A cycle
    over the budget returns 3 after its interval; the kernel's status 1/2 is returned as
    is; 0 when interval i1-1 is done.  done[0]: the next interval; clock[0]: its deadline."""
    deadline = clock[CLK_DEADLINE]
    budget = clock[CLK_BUDGET]
    spin = clock[CLK_SPIN]
    until = clock[CLK_RETURN_BY]
    beta = clock[CLK_TIME_SCALE]
    paced = clock[CLK_PACED] != 0.0
    no_slot = np.zeros(0, dtype=np.int64)
    no_val = np.zeros(0)
    no_row = np.zeros((1, 0))
    one = np.zeros(1, dtype=np.int64)
    k = k0
    done[0] = i0
    for i in range(i0, i1):
        now = wall_clock()
        if paced and now < deadline - spin:
            clock[CLK_DEADLINE] = deadline
            return PACED_SLEEP
        if i > i0 and now >= until:
            clock[CLK_DEADLINE] = deadline
            return PACED_RETURN
        if paced:
            while now < deadline:
                now = wall_clock()
        wake = now
        kb = k
        if dac_slot.shape[0] > 0:
            load_dacs(p, dac_table[i], dac_slot, dac_scale, dac_q)
            if dac_ramp.shape[0] > 0:
                load_ramps(p, dac_table, i, dac_slot, dac_scale, dac_q, dac_ramp, kb * h, spi * h)
        t_dig = wall_clock()
        c1 = cnt[1]
        st = run_schedule(x, p, m, v, w, prog, kb, i, i + 1, i_last, spi, h, method, no_slot, no_val,
                          no_val, no_slot, no_row, rec_idx, rec_every, rec_t, rec_v, cnt, watch, thr,
                          ovl_t, ovl_peak, stop_on_overload, one)
        t_done = wall_clock()
        k += cnt[1] - c1       # the steps done (fewer than spi when the kernel stopped)
        log[0, i] = kb * h
        log[1, i] = wake - deadline if paced else np.nan
        log[2, i] = t_dig - wake
        log[3, i] = t_done - t_dig
        log[4, i] = t_done - wake
        log[5, i] = budget
        log[6, i] = beta
        done[0] = i + 1
        clock[CLK_WAKE] = wake
        clock[CLK_DONE] = t_done
        if st != 0:
            return st
        if paced and t_done - wake > budget:
            clock[CLK_DEADLINE] = deadline
            return PACED_OVERRUN
        deadline = deadline + budget if paced else t_done
    clock[CLK_DEADLINE] = deadline
    return 0
'''
