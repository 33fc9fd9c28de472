"""Where compiled code lives on disk, and how a damaged entry heals.

Everything hybridsim compiles goes under one directory, ``$HYBRIDSIM_CACHE`` (default
``~/.cache/hybridsim``): the generated kernel sources (``kernels/``) and numba's cache of
every ``cache=True`` function — the generated kernels *and* the package's own compiled
helpers (:mod:`hybridsim.machine.support`, ``numba/``), so an installed package directory is
never written.  numba reads its cache directory (``NUMBA_CACHE_DIR``) when it is imported
and when a function is decorated; :func:`configure_numba` runs first thing in
``hybridsim.machine`` (before any numba import there) and sets it, unless the user has set
``NUMBA_CACHE_DIR`` themself.

A truncated, emptied or garbage entry — a generated source, a numba index (``.nbi``) or
data file (``.nbc``) — is found when it is loaded, removed, and rebuilt (:func:`heal_call`),
with one warning line on stderr per run however many entries were damaged
(:func:`warn_damaged`); never a traceback, never the same failure next run.

A warm load skips numba's registry refresh (:func:`load_without_refresh`): in a fresh process
that refresh is most of what loading a cached kernel costs.
"""
from __future__ import annotations

import contextlib
import functools
import os
import sys
from pathlib import Path
from types import ModuleType
from typing import Any, Callable

from ..errors import HybridsimError


class CacheError(HybridsimError, OSError):
    """The cache directory cannot be used (``HYBRIDSIM_CACHE`` names a file, no permission)."""


def cache_root(create: bool = True) -> Path:
    """``$HYBRIDSIM_CACHE`` (default ``~/.cache/hybridsim``), made if absent."""
    env = os.environ.get("HYBRIDSIM_CACHE")
    root = Path(env) if env else Path.home() / ".cache" / "hybridsim"
    if root.exists() and not root.is_dir():
        raise CacheError("the cache directory is a file", file=str(root), place="HYBRIDSIM_CACHE",
                         expected="a directory (or unset HYBRIDSIM_CACHE for ~/.cache/hybridsim)")
    if create:
        try:
            root.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CacheError(f"cannot make the cache directory: {exc.strerror}", file=str(root),
                             place="HYBRIDSIM_CACHE", expected="a writable directory") from None
    return root


def cache_subdir(name: str) -> Path:
    d = cache_root() / name
    try:
        d.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise CacheError("a cache entry is in the way", file=str(d), expected="a directory") from None
    return d


def numba_cache_dir() -> Path:
    """Where numba keeps the compiled code of hybridsim's functions."""
    return cache_root(create=False) / "numba"


def configure_numba() -> None:
    """Point numba's cache at :func:`numba_cache_dir` (before any ``@njit(cache=True)``)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    try:
        d = str(numba_cache_dir())
    except CacheError:
        return      # reported when a kernel is compiled; nothing is cached before that
    os.environ["NUMBA_CACHE_DIR"] = d
    config = sys.modules.get("numba.core.config")
    if config is not None:      # numba already imported by the caller: set it there too
        config.CACHE_DIR = d


def _damaged_entries(exc: BaseException) -> list[Path]:
    """The numba cache files a failed load was reading (empty: not a cache failure)."""
    paths: list[Path] = []
    tb = exc.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        if frame.f_code.co_filename.replace("\\", "/").endswith("numba/core/caching.py"):
            me = frame.f_locals.get("self")
            index = getattr(me, "_index_path", None)
            if index:
                base = Path(index)
                stem = base.name[:-len(".nbi")] if base.name.endswith(".nbi") else base.stem
                paths.append(base)
                paths.extend(base.parent.glob(f"{stem}.*.nbc"))
        tb = tb.tb_next
    return list(dict.fromkeys(paths))


def warn(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


#: Damaged cache entries found in this process (the first one is reported).
_damaged_seen: list[Path] = []


def warn_damaged(path: Path, why: str) -> None:
    """Say once per run that the cache held damaged entries (a killed compile often leaves
    several: a kernel's source, its index and its data); the later ones heal silently."""
    _damaged_seen.append(Path(path))
    if len(_damaged_seen) == 1:
        warn(f"the compiled-code cache held damaged entries (first: {path}, {why}); "
             f"each is removed and compiled again")


@contextlib.contextmanager
def interrupt_held():
    """Hold Ctrl-C (SIGINT) back while numba compiles or loads a kernel, and deliver it to
    the handler in place as soon as the block ends.  A ``KeyboardInterrupt`` raised inside
    numba's compiler leaves the kernel half registered: the next call raised
    ``RuntimeError: no compiled object yet``, or the process crashed or hung.  A compiled
    call cannot stop midway anyway, so the press is only moved to the call's end."""
    import signal
    import threading
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pressed: list[int] = []
    try:
        old = signal.signal(signal.SIGINT, lambda signum, frame: pressed.append(signum))
    except (ValueError, OSError):
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)
        if pressed:
            signal.raise_signal(signal.SIGINT)


def heal_call(fn: Callable, *args: Any, what: str = "kernel") -> Any:
    """``fn(*args)``; when numba fails to load a damaged cache entry, remove it, say so in
    one line, and call again (numba then compiles afresh and rewrites the entry)."""
    for _ in range(8):
        try:
            return fn(*args)
        except Exception as exc:  # noqa: BLE001 - only cache failures are handled, others re-raised
            damaged = _damaged_entries(exc)
            if not damaged:
                raise
            for p in damaged:
                try:
                    p.unlink()
                except FileNotFoundError:
                    pass
            warn_damaged(damaged[0], f"{type(exc).__name__} loading the {what}")
    return fn(*args)


def _load_cached(cache: Any, sig: Any, target_context: Any) -> Any:
    """numba's ``Cache.load_overload`` without its ``target_context.refresh()``; the
    runtime (NRT) that compiled code allocates through is initialised, as the refresh would."""
    from numba.core.runtime import nrt
    nrt.rtsys.initialize(target_context)
    return cache._load_overload(sig, target_context)


def load_without_refresh(module: ModuleType) -> int:
    """Let every cached numba function in ``module``'s namespace load its machine code from
    the disk cache without refreshing numba's registries first; returns how many.

    numba refreshes the target context before every cache load, and the first refresh in a
    process imports and installs every lowering registry numba has — arrays, typed
    containers, random, datetime, linear algebra (and with it ``scipy.linalg``): 0.3–0.5 s
    of CPU, a third of a warm ``hybridsim run``, of which a load needs nothing: linking
    cached object code needs only the runtime.  A cache miss compiles as before (numba's
    compiler refreshes the contexts itself), and a damaged entry fails inside numba's cache
    files as before (:func:`heal_call` finds it).  Applied to the generated kernels and the
    compiled helpers they use (:func:`hybridsim.machine.kernel.compile_kernel`)."""
    n = 0
    for obj in list(vars(module).values()):
        cache = getattr(obj, "_cache", None)
        own = getattr(cache, "__dict__", None)
        if own is None or "load_overload" in own or not callable(getattr(cache, "_load_overload", None)):
            continue        # not a cached dispatcher (numba's NullCache), or done already
        cache.load_overload = functools.partial(_load_cached, cache)
        n += 1
    return n
