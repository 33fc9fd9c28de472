"""Real-time scheduling for a paced run's frame loop (``pace: {realtime: true}``).

A paced run at 10 000× gives each interrupt a 100 µs wall budget; on a shared
machine the ordinary scheduler lets other processes take the core for a
millisecond now and then, and that tail — not the median cycle — is what
overruns.  Real-time simulators run their frame loop as a real-time task; so
does this, where the operating system permits:

* ``SCHED_FIFO`` at a fixed priority (the loop is not preempted by ordinary tasks),
* ``mlockall(MCL_CURRENT | MCL_FUTURE)`` (no page faults inside the loop),
* CPU affinity to one core (no migration between cores, warm caches).

Each request is tried on its own; what the system refuses is said in one line and
the run goes on without it.  Everything is undone when the run ends.  The kernel's
real-time throttle (``/proc/sys/kernel/sched_rt_runtime_us``, 95 % by default on
Linux) still leaves the core to other tasks for part of every second.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
from dataclasses import dataclass, field

#: SCHED_FIFO priority of the frame loop (1–99; the middle leaves room above for the OS).
DEFAULT_PRIORITY = 50
_MCL_CURRENT, _MCL_FUTURE = 1, 2


@dataclass
class RealtimeSection:
    """What was granted and refused; a context manager that undoes it on exit."""

    priority: int = DEFAULT_PRIORITY
    cpu: int | None = None
    granted: list[str] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)
    _policy: tuple | None = None
    _affinity: set | None = None
    _locked: bool = False

    def __enter__(self) -> "RealtimeSection":
        self._enter_fifo()
        self._enter_affinity()
        self._enter_mlock()
        return self

    def __exit__(self, *exc) -> None:
        if self._locked:
            libc = _libc()
            if libc is not None:
                libc.munlockall()
        if self._affinity is not None:
            try:
                os.sched_setaffinity(0, self._affinity)
            except OSError:
                pass
        if self._policy is not None:
            try:
                os.sched_setscheduler(0, self._policy[0], os.sched_param(self._policy[1]))
            except OSError:
                pass

    def _enter_fifo(self) -> None:
        if not hasattr(os, "sched_setscheduler"):
            self.refused.append("SCHED_FIFO (not available on this OS)")
            return
        try:
            old = (os.sched_getscheduler(0), os.sched_getparam(0).sched_priority)
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.priority))
            self._policy = old
            self.granted.append(f"SCHED_FIFO priority {self.priority}")
        except (OSError, ValueError) as exc:
            self.refused.append(f"SCHED_FIFO ({_why(exc)})")

    def _enter_affinity(self) -> None:
        if not hasattr(os, "sched_setaffinity"):
            self.refused.append("CPU affinity (not available on this OS)")
            return
        try:
            old = os.sched_getaffinity(0)
            cpu = self.cpu if self.cpu is not None else max(old)
            os.sched_setaffinity(0, {cpu})
            self._affinity = old
            self.granted.append(f"CPU {cpu}")
        except (OSError, ValueError) as exc:
            self.refused.append(f"CPU affinity ({_why(exc)})")

    def _enter_mlock(self) -> None:
        libc = _libc()
        if libc is None:
            self.refused.append("mlockall (no C library found)")
            return
        if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) == 0:
            self._locked = True
            self.granted.append("mlockall")
        else:
            self.refused.append(f"mlockall ({os.strerror(ctypes.get_errno())})")

    def as_dict(self) -> dict:
        return {"requested": True, "granted": list(self.granted), "refused": list(self.refused)}

    def text(self) -> str:
        """The operator's line: what the loop runs with, and what was refused."""
        got = ", ".join(self.granted) or "nothing"
        out = f"real-time scheduling: {got}"
        if self.refused:
            out += "; not permitted: " + ", ".join(self.refused) + " (the run goes on without)"
        return out


def _libc():
    name = ctypes.util.find_library("c")
    if not name:
        return None
    try:
        return ctypes.CDLL(name, use_errno=True)
    except OSError:
        return None


def _why(exc: BaseException) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
