"""A strip chart drawn by a second Python process, started before the machine is set up.

A one-shot ``hybridsim run`` of a small tape spends about a third of its time in matplotlib:
importing it (its artists build their docstrings at class creation) and drawing the chart.
None of that needs the machine, and the machine's set-up (numba's import, its registries, the
kernel's load from the disk cache) needs no matplotlib; so the command line starts a helper
process first (:meth:`ChartProcess.start`), which imports matplotlib on the other core while
the parent loads the kernel and runs, then draws the chart the parent hands it
(:meth:`ChartProcess.strip_chart`) with :func:`hybridsim.report.plots.strip_chart` itself:
the same code, the same file (written whole, :func:`~hybridsim.report.files.write_atomic`).

Nothing depends on the helper: if it cannot be started, dies, or fails on a chart, the parent
draws the chart itself (the failure, if it is the chart's own, is then raised there as it
would have been).  The helper ignores Ctrl-C (the parent decides what an interrupt does) and
ends when the parent closes it or exits (end of file on its input).  Warnings the chart
raised in the helper are raised again in the parent, under the parent's warning filters.
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any, BinaryIO

#: What the helper runs: ``python -c CHILD``.
CHILD = "from hybridsim.report.chart_process import serve; serve()"
#: The byte the helper writes once matplotlib is imported.
READY = b"R"


class ChartProcess:
    """The helper process (see the module docstring); ``None`` from :meth:`start` when
    there is no point (matplotlib already imported here) or no way (no subprocess)."""

    def __init__(self, proc: subprocess.Popen) -> None:
        self._proc = proc
        self._ready = False
        self.drawn = 0      # charts the helper drew (the others fell back to this process)

    @classmethod
    def start(cls) -> "ChartProcess | None":
        """The helper, importing matplotlib from now on; ``None`` when matplotlib is already
        imported in this process (drawing here then costs no import) or the helper cannot
        be started."""
        if "matplotlib.figure" in sys.modules:
            return None
        return cls.spawn()

    @classmethod
    def spawn(cls) -> "ChartProcess | None":
        """The helper, whether or not this process has matplotlib (``None``: cannot start)."""
        try:
            proc = subprocess.Popen([sys.executable, "-c", CHILD], stdin=subprocess.PIPE,
                                    stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                    close_fds=True)
        except OSError:
            return None
        return cls(proc)

    def strip_chart(self, path: str | Path, t, channels, **kw: Any) -> Path:
        """:func:`hybridsim.report.plots.strip_chart` drawn by the helper (here if it fails)."""
        job = {"path": os.path.abspath(path), "t": t, "channels": dict(channels), "kw": kw}
        reply = self._ask(job)
        if reply is not None and reply.get("ok"):
            self.drawn += 1
            for category, message in reply.get("warnings", ()):
                warnings.warn(message, category, stacklevel=2)
            return Path(path)
        from .plots import strip_chart
        return strip_chart(path, t, channels, **kw)

    def wait_ready(self) -> bool:
        """Block until the helper has imported matplotlib (False: it died).  A paced run
        calls this before its clock starts, so that no import runs beside its interrupts."""
        if not self._ready:
            try:
                self._ready = self._proc.stdout.read(1) == READY
            except (OSError, ValueError):
                return False
        return self._ready

    def _ask(self, job: dict) -> dict | None:
        proc = self._proc
        if not self.wait_ready() or proc.poll() is not None:
            return None
        try:
            pickle.dump(job, proc.stdin, protocol=pickle.HIGHEST_PROTOCOL)
            proc.stdin.flush()
            return pickle.load(proc.stdout)
        except (OSError, EOFError, pickle.PickleError, ValueError):
            return None

    def close(self) -> None:
        """End the helper and reap it.  Every chart it was given has been answered, so it is
        idle or still importing (a run that failed before its chart): it is killed rather
        than waited for."""
        proc = self._proc
        for f in (proc.stdin, proc.stdout):
            try:
                f.close()
            except OSError:
                pass
        if proc.poll() is None:
            proc.kill()
        proc.wait()

    def __enter__(self) -> "ChartProcess":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def serve(inp: BinaryIO | None = None, out: BinaryIO | None = None) -> None:
    """The helper's loop: import matplotlib, say :data:`READY`, then draw every job read
    from ``inp`` (stdin) and answer each on ``out`` (stdout) — ``{"ok": True, "warnings":
    [...]}`` or ``{"ok": False, "error": ...}`` — until end of file."""
    import signal
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    except (ValueError, OSError):      # not the main thread (called from a test)
        pass
    inp = inp if inp is not None else sys.stdin.buffer
    out = out if out is not None else sys.stdout.buffer
    from .plots import figure, strip_chart
    figure().clear()      # matplotlib imported (and its figure machinery set up) before any job
    out.write(READY)
    out.flush()
    while True:
        try:
            job = pickle.load(inp)
        except (EOFError, OSError, pickle.UnpicklingError):
            return
        try:
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always")
                strip_chart(job["path"], job["t"], job["channels"], **job["kw"])
            reply = {"ok": True, "warnings": [(w.category, str(w.message)) for w in seen]}
        except Exception as exc:  # noqa: BLE001 - the parent draws it again and sees the error
            reply = {"ok": False, "error": f"{type(exc).__name__}: {exc}"}
        pickle.dump(reply, out, protocol=pickle.HIGHEST_PROTOCOL)
        out.flush()
