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


def write_if_changed(path: str | Path, text: str) -> bool:
    """Write ``text`` whole unless the file already holds exactly these bytes (its mtime then
    stays put, and a committed generated file leaves the git tree clean).  True if written."""
    path = Path(path)
    data = text.encode("utf-8")
    try:
        if path.is_file() and not path.is_symlink() and path.read_bytes() == data:
            return False
    except OSError:
        pass
    write_atomic(path, lambda p: p.write_bytes(data))
    return True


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
    """A trace as CSV: the header, then one row per sample, every value as ``repr`` of the
    float (the shortest text that reads back to the same double).  The rows are joined as
    Python floats (``tolist``), not through the csv module cell by cell: a number never
    needs quoting, and this is a fifth of the time."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(header)
    if columns:
        cols = [np.asarray(c, dtype=float).tolist() for c in columns]
        buf.write("".join([",".join(map(repr, row)) + "\n" for row in zip(*cols)]))
    return write_text(path, buf.getvalue())


#: Significant digits of a generated table (at its column's scale): well below the
#: accuracy of what is tabulated (the digital simulation's rtol is 1e-10), well above what
#: the rounding of another machine's floating point can change (1e-16).
TABLE_DIGITS = 12


def column_text(values: np.ndarray, digits: int = TABLE_DIGITS) -> list[str]:
    """One column of numbers as text, the same on every machine: each value rounded to
    ``digits`` significant digits *of the column's largest magnitude* (so rounding noise
    around zero, 1e-17 here and -3e-18 there, is written as 0), then in shortest form."""
    a = np.asarray(values, dtype=float)
    finite = a[np.isfinite(a)]
    big = float(np.max(np.abs(finite))) if finite.size else 0.0
    if big > 0.0:
        decimals = digits - 1 - int(math.floor(math.log10(big)))
        a = np.where(np.isfinite(a), np.round(a, decimals), a)
    return [f"{float(v) + 0.0:.{digits}g}" for v in a]


def table_csv_text(header: list[str], columns: list[np.ndarray], digits: int = TABLE_DIGITS) -> str:
    """The text of a generated numeric table (see :func:`column_text`)."""
    cols = [column_text(c, digits) for c in columns]
    lines = [",".join(header)] + [",".join(row) for row in zip(*cols)]
    return "\n".join(lines) + "\n"


def write_table_csv(path: str | Path, header: list[str], columns: list[np.ndarray], *,
                    digits: int = TABLE_DIGITS) -> bool:
    """Write a generated numeric table (DAC tables, a dynamic-check reference) whole, the
    same bytes on every machine, and only when it changed: a file that already holds the
    same header and, in every cell, a number within two units of the last digit written
    (another machine's rounding of the same computation) is left alone.  True if written."""
    path = Path(path)
    text = table_csv_text(header, columns, digits)
    old = _read_table(path)
    if old is not None and old[0] == list(header) and len(old[1]) == len(columns):
        same = True
        for got, want in zip(old[1], columns):
            want = np.asarray(want, dtype=float)
            if got.shape != want.shape or not np.array_equal(np.isfinite(got), np.isfinite(want)):
                same = False
                break
            ok = np.isfinite(want)
            big = float(np.max(np.abs(want[ok]))) if ok.any() else 0.0
            quantum = 10.0 ** (math.floor(math.log10(big)) - (digits - 1)) if big > 0 else 0.0
            if np.any(np.abs(got[ok] - want[ok]) > 2 * quantum) or \
                    not np.array_equal(got[~ok], want[~ok]):
                same = False
                break
        if same:
            return False
    return write_if_changed(path, text)


def _read_table(path: Path) -> tuple[list[str], list[np.ndarray]] | None:
    """A numeric CSV (header, columns) as :func:`write_table_csv` writes it, else None."""
    try:
        if not path.is_file() or path.is_symlink():
            return None
        rows = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
        data = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float)
    except (OSError, UnicodeDecodeError, ValueError, IndexError):
        return None
    if not rows or (len(rows) > 1 and data.ndim != 2):
        return None
    header = rows[0]
    if len(rows) == 1:
        return header, [np.empty(0) for _ in header]
    if data.shape[1] != len(header):
        return None
    return header, [data[:, j] for j in range(len(header))]
