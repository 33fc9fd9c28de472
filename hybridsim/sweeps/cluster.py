"""Compiled batches as tasks on Dask distributed: the cluster a sweep or the optimiser
runs on, one task per batch, results by task index whatever order they finish in.

``TaskPool(workers=N)`` starts a LocalCluster of N single-threaded worker processes;
``TaskPool(scheduler="tcp://HOST:8786")`` uses a running cluster.  Objects every task
reads (the tape, the spec) are scattered once to every worker.  Ctrl-C while tasks
run cancels what is left and is raised again, so the caller keeps what finished; the
cluster is closed (its worker processes ended) on leaving the ``with`` block.
"""
from __future__ import annotations

import os
import time
from typing import Any, Callable, Sequence

from ..errors import InputError, MissingDependency


class TaskPool:
    """A Dask client, and the LocalCluster it started (if it started one).

    Parameters
    ----------
    workers : int, optional
        Worker processes of the LocalCluster (default: the cores of this machine).
    scheduler : str, optional
        Address of a running scheduler; no cluster is started.
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None) -> None:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise MissingDependency("running on Dask needs dask[distributed], which is not installed",
                                    expected="pip install 'hybridsim[sweep]'") from None
        t0 = time.perf_counter()
        self.cluster = None
        self.scheduler = scheduler
        self.workers = None if scheduler else (workers or os.cpu_count() or 1)
        self._shared: dict[int, tuple[Any, Any]] = {}
        self._tasks = 0
        if scheduler:
            try:
                self.client = Client(scheduler, timeout=30)
            except (ValueError, TypeError, OSError) as exc:   # no such address, no scheduler there
                raise InputError(f"cannot use the Dask scheduler {scheduler!r}: {exc}", file="the command line",
                                 place="--scheduler", expected="the address of a running Dask scheduler, "
                                                               "tcp://HOST:8786") from None
        else:
            import logging
            # worker logs off (a task's error still reaches here, raised by its result)
            self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.CRITICAL)
            try:
                self.client = Client(self.cluster)
            except BaseException:
                self.cluster.close()
                raise
        #: seconds to start the cluster or connect to it
        self.startup_s = time.perf_counter() - t0

    @property
    def where(self) -> str:
        """Where the tasks run, for the operator."""
        if self.scheduler:
            return f"the Dask scheduler {self.scheduler}"
        return f"a Dask LocalCluster of {self.workers} worker{'s' if self.workers != 1 else ''}"

    def shared(self, obj: Any) -> Any:
        """``obj`` on every worker (scattered once per object), for tasks to read."""
        got = self._shared.get(id(obj))
        if got is None or got[0] is not obj:
            got = (obj, self.client.scatter(obj, broadcast=True))
            self._shared[id(obj)] = got
        return got[1]

    def run(self, fn: Callable, shared: Sequence[Any], items: Sequence[tuple],
            on_result: Callable[[int, Any], None]) -> None:
        """``fn(*shared, *items[i])`` as one task per item; ``on_result(i, result)`` as each
        finishes.  Ctrl-C (or an error) cancels the tasks not finished and is raised again."""
        from dask.distributed import as_completed
        args = [self.shared(s) for s in shared]
        self._tasks += 1
        futures = {}
        for i, item in enumerate(items):
            f = self.client.submit(fn, *args, *item, key=f"hybridsim-{id(self)}-{self._tasks}-{i}", pure=False)
            futures[f] = i
        try:
            for f in as_completed(list(futures)):
                on_result(futures[f], f.result())
        except BaseException:
            self.client.cancel(list(futures))
            raise

    def map(self, fn: Callable, shared: Sequence[Any], items: Sequence[tuple]) -> list:
        """The results of :meth:`run`, in the order of ``items``."""
        out: list = [None] * len(items)

        def keep(i: int, r: Any) -> None:
            out[i] = r
        self.run(fn, shared, items, keep)
        return out

    def close(self) -> None:
        """Disconnect; a LocalCluster started here is shut down with its worker processes
        (a second Ctrl-C meanwhile is ignored, so that none is left behind)."""
        import signal
        import threading
        old = None
        if threading.current_thread() is threading.main_thread():
            old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            try:
                self.client.close()
            finally:
                if self.cluster is not None:
                    self.cluster.close()
                    self.cluster = None
        finally:
            if old is not None:
                signal.signal(signal.SIGINT, old)

    def __enter__(self) -> "TaskPool":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
