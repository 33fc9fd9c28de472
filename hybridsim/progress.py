"""Long work says where it is: the stage it is in (compiling the kernel, the static check,
the dynamic check's run ...) and, when it counts, how far (``done`` of ``total``).

The parts call :func:`stage`; whoever listens — the command line shows a live status line —
sets a listener for a block of work with :func:`reporting_stages`.  Nobody listens by
default, and then a stage costs one context-variable read.  This module imports nothing of
hybridsim, so every layer (the machine too) may report.
"""
from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from typing import Callable, Iterator

Listener = Callable[[str, "int | None", "int | None"], None]

_listener: ContextVar[Listener | None] = ContextVar("hybridsim_stage_listener", default=None)


@contextmanager
def reporting_stages(listener: Listener) -> Iterator[None]:
    """Within the block, every :func:`stage` calls ``listener(text, done, total)``."""
    token = _listener.set(listener)
    try:
        yield
    finally:
        _listener.reset(token)


def stage(text: str, done: int | None = None, total: int | None = None) -> None:
    """Say what the work is doing now (``done`` of ``total`` when it counts)."""
    listener = _listener.get()
    if listener is not None:
        listener(text, done, total)
