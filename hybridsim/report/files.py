"""Output files are written whole or not at all, where they belong, over nothing else.

:func:`write_atomic` writes into a temporary file beside the target and renames it onto
the target, so a reader sees the old file or the new one, never half of one.  The target
must be absent or a regular file: a directory, FIFO, device or symlink at an output path is
refused (the rename would replace it).  Files get the permissions the umask gives a new
file (not mkstemp's 0600).  A temporary file left by a killed process (``.NAME.tmp-PID-…``)
is removed by the next write into that directory once its process is gone.
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import re
import signal
import stat
import tempfile
import threading
import time
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import HybridsimError

_TMP = re.compile(r"^\..+\.tmp-(\d+)-")


class OutputError(HybridsimError, OSError):
    """An output path that cannot be written: not a regular file, or not writable."""


class InterruptLatch(list):
    """Ctrl-C presses held back by :func:`deferred_interrupt` (truthy once one came).
    While ``holding`` is False a Ctrl-C raises ``KeyboardInterrupt`` as usual."""

    holding: bool = True


@contextlib.contextmanager
def deferred_interrupt(holding: bool = True):
    """Hold Ctrl-C (SIGINT) back while the block runs, so the files it writes are whole and
    its summary can say that an interrupt came; yields an :class:`InterruptLatch`.  Handlers
    installed inside the block (the digital console's) take over while they are in place."""
    latch = InterruptLatch()
    latch.holding = holding
    if threading.current_thread() is not threading.main_thread():
        yield latch
        return

    def hold(signum, frame):
        if not latch.holding:
            raise KeyboardInterrupt
        latch.append(time.monotonic())
    try:
        old = signal.signal(signal.SIGINT, hold)
    except (ValueError, OSError):
        yield latch
        return
    try:
        yield latch
    finally:
        signal.signal(signal.SIGINT, old)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_path(path: str | Path) -> Path:
    """``path`` if it may be (over)written: absent, or a regular file (not via a symlink)."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return path
    except OSError as exc:
        raise OutputError(f"cannot write here: {exc.strerror}", file=str(path)) from None
    if stat.S_ISLNK(st.st_mode):
        kind = "a symbolic link"
    elif stat.S_ISREG(st.st_mode):
        return path
    elif stat.S_ISDIR(st.st_mode):
        kind = "a directory"
    elif stat.S_ISFIFO(st.st_mode):
        kind = "a FIFO"
    elif stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode):
        kind = "a device"
    else:
        kind = "not a regular file"
    raise OutputError(f"the output path is {kind}; it is not replaced", file=str(path),
                      expected="a path that is absent or a regular file (choose another --out)")


def output_directory(path: str | Path) -> Path:
    """Make the output directory ``path`` (an existing non-directory there is an error)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError("the output directory is an existing file", file=str(path),
                          expected="a directory (choose another --out)") from None
    except OSError as exc:
        raise OutputError(f"cannot make the output directory: {exc.strerror}", file=str(path)) from None
    return path


def remove_stale_temporaries(directory: str | Path) -> list[Path]:
    """Remove the temporary files of processes that are gone (killed mid-write)."""
    removed = []
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for e in entries:
        m = _TMP.match(e.name)
        if not m or not e.is_file(follow_symlinks=False):
            continue
        pid = int(m.group(1))
        if pid != os.getpid() and _alive(pid):
            continue
        if pid == os.getpid():
            continue
        try:
            os.unlink(e.path)
            removed.append(Path(e.path))
        except OSError:
            pass
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_atomic(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)`` and move the result onto ``path`` atomically."""
    path = Path(path)
    output_directory(path.parent)
    check_output_path(path)
    remove_stale_temporaries(path.parent)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.tmp-{os.getpid()}-", suffix=path.suffix,
                               dir=path.parent)
    os.close(fd)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        write(Path(tmp))
        check_output_path(path)      # again: something may have appeared there meanwhile
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def write_text(path: str | Path, text: str) -> Path:
    return write_atomic(path, lambda p: p.write_text(text, encoding="utf-8"))


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def strict_json(data: Any) -> Any:
    """``data`` with every NaN or ±inf replaced by null and the reason beside it: a key
    ``K`` holding one becomes ``K: null`` plus ``K_nonfinite: "nan"`` (in a list, the item is
    null and the list's key gets ``K_nonfinite: {index: "inf", …}``)."""
    if isinstance(data, Mapping):
        out: dict = {}
        for k, v in data.items():
            v = _plain(v)
            if isinstance(v, float) and not math.isfinite(v):
                out[k] = None
                out[f"{k}_nonfinite"] = _why(v)
            elif isinstance(v, list):
                bad = {i: _why(x) for i, x in enumerate(v) if isinstance(x, float) and not math.isfinite(x)}
                out[k] = strict_json(v)
                if bad:
                    out[f"{k}_nonfinite"] = bad if len(bad) < 50 else f"{len(bad)} non-finite values"
            else:
                out[k] = strict_json(v)
        return out
    if isinstance(data, (list, tuple)):
        return [None if isinstance(x, float) and not math.isfinite(x) else strict_json(x)
                for x in (_plain(x) for x in data)]
    return _plain(data)


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.floating):
        return float(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def _why(v: float) -> str:
    return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")


def write_json(path: str | Path, data: Any) -> Path:
    """Strict JSON (no bare NaN/Infinity, see :func:`strict_json`), written whole."""
    return write_text(path, json.dumps(strict_json(data), indent=2, default=_json_default,
                                       allow_nan=False) + "\n")


def write_npz(path: str | Path, arrays: Mapping[str, np.ndarray]) -> Path:
    def _w(p: Path) -> None:
        with open(p, "wb") as fh:
            np.savez(fh, **arrays)
    return write_atomic(path, _w)


def write_csv(path: str | Path, header: list[str], columns: list[np.ndarray]) -> Path:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    if columns:
        for row in zip(*columns):
            w.writerow([repr(float(v)) for v in row])
    return write_text(path, buf.getvalue())
