"""Tables over problem time, inline or from CSV: one reader and one set of checks for
the problem's coefficient tables and the tape's DAC tables.

A table is given as ``{time: [...], values: [...]}`` or
``{csv: FILE, column: NAME, time_column: t}`` (paths relative to the file that
names them).  It must have increasing times, a number in every row, and cover
the span it is used over.
"""
from __future__ import annotations

import csv
import difflib
import math
from pathlib import Path

import numpy as np

from ..errors import InputError, TableError
from ..yamlio import Node, as_number, read_input_text


def float_list(spec: Node, key: str) -> list[float]:
    """``spec[key]`` as a list of numbers, or an error naming the item's line."""
    v = spec.need(key, list, "a list of numbers")
    for i, e in enumerate(v):
        if isinstance(e, bool) or not isinstance(e, (int, float)) or not math.isfinite(e):
            gap = " (a gap in the table)" if isinstance(e, float) else ""
            raise InputError(f"'{key}' item {i + 1} is {e!r}{gap}", file=spec.file,
                             place=f"line {v.line_of(i)}" if hasattr(v, "line_of") else None,
                             expected="a finite number")
    return [float(e) for e in v]


def read_csv_columns(path: Path, node: Node, key: str) -> dict[str, np.ndarray]:
    """Every column of a CSV file with a header row, as float arrays (leading ``#`` lines are
    comments, e.g. where each column came from)."""
    if not path.exists():
        raise node.error(key, f"table file '{path.name}' not found in {path.parent}",
                         "an existing CSV file", TableError)
    lines = read_input_text(path, "table file", TableError).splitlines()
    # '#' lines at the top are comments: a data file's provenance header
    skip = next((i for i, ln in enumerate(lines) if not ln.lstrip().startswith("#")), len(lines))
    rows = list(csv.reader(lines[skip:]))
    if not rows:
        raise TableError("empty table file", file=str(path), place=f"line {skip + 1}",
                         expected="a header row")
    header = [h.strip() for h in rows[0]]
    cols: dict[str, list[float]] = {h: [] for h in header}
    for ln, row in enumerate(rows[1:], start=skip + 2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise TableError(f"row has {len(row)} fields", file=str(path), place=f"line {ln}",
                             expected=f"{len(header)} fields as in the header")
        for h, cell in zip(header, row):
            value = as_number(cell)
            if value is None or not math.isfinite(value):
                raise TableError(f"'{cell.strip()}' in column '{h}' is not a "
                                 + ("number" if value is None else "finite number"),
                                 file=str(path), place=f"line {ln}", expected="a finite number")
            cols[h].append(value)
    return {h: np.asarray(v) for h, v in cols.items()}


def table_from_spec(name: str, spec: Node, base: Path, file: str, cache: dict,
                    default_column: str | None = None) -> tuple[np.ndarray, np.ndarray, str, str, str]:
    """(t, y, source, file, place) of a table given inline or by CSV column."""
    if "csv" in spec:
        fname = spec.need("csv", str, "a CSV file path")
        col = (spec.get_typed("column", str, "a column name", default_column) if default_column
               else spec.need("column", str, "a column name"))
        tcol = spec.get_typed("time_column", str, "a column name", "t")
        fpath = base / fname
        if fpath not in cache:
            cache[fpath] = read_csv_columns(fpath, spec, "csv")
        cols = cache[fpath]
        for need in (tcol, col):
            if need not in cols:
                close = difflib.get_close_matches(need, list(cols), n=1)
                raise TableError(f"column '{need}' (table of '{name}') missing"
                                 + (f" (did you mean '{close[0]}'?)" if close else ""), file=str(fpath),
                                 place="line 1 (header)", expected="columns " + ", ".join(cols))
        return cols[tcol], cols[col], f"{fname}:{col}", str(fpath), f"column '{col}'"
    t = np.asarray(float_list(spec, "time"))
    y = np.asarray(float_list(spec, "values"))
    if len(t) != len(y):
        raise spec.error("values", f"table of '{name}' has {len(t)} times but {len(y)} values",
                         "as many values as times", TableError)
    return t, y, "inline", file, spec.where("time")


def check_table(name: str, t: np.ndarray, y: np.ndarray, start: float, end: float, file: str,
                place: str, min_rows: int = 1) -> None:
    """Increasing times, no gaps, and cover [start, end]."""
    if len(t) < min_rows:
        raise TableError(f"table of '{name}' has {len(t)} row(s)", file=file, place=place,
                         expected=f"at least {min_rows} rows")
    if np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0))
        raise TableError(f"table of '{name}' times are not increasing at t = {t[i + 1]:g}", file=file,
                         place=place, expected="strictly increasing times")
    if not np.all(np.isfinite(y)):
        raise TableError(f"table of '{name}' has a gap (non-finite value)", file=file, place=place,
                         expected="a number in every row")
    tol = 1e-9 * max(1.0, abs(end))
    if t[0] > start + tol or t[-1] < end - tol:
        raise TableError(f"table of '{name}' covers t = {t[0]:g}…{t[-1]:g} s but the run needs "
                         f"{start:g}…{end:g} s", file=file, place=place,
                         expected="a table that covers the whole run")


def resample(t: np.ndarray, y: np.ndarray, points: np.ndarray, name: str, file: str,
             place: str) -> np.ndarray:
    """Straight-line interpolation of a table to the data update points, with its checks."""
    if len(points):
        check_table(name, t, y, float(points[0]), float(points[-1]), file, place)
    if len(t) == 1:
        return np.full(len(points), y[0])
    return np.interp(points, t, y)
