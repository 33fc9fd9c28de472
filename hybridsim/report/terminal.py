"""The terminal: one way to make a rich console that never rewrites the user's text.

Messages carry ids, expressions and file names the user wrote; rich's markup (``[x]``) and
emoji codes (``:id:``) would rewrite them ("expected gain:id:N" became an emoji).  Every
console of hybridsim is made here with markup, emoji and highlighting off; styled words are
:class:`rich.text.Text` pieces made with :func:`styled`, never markup strings.

Output that is not a terminal (a pipe, a file) is kept whole: no line is wrapped or cut
at a terminal's width, and every table is drawn at its full width with plain ASCII rules
(``| a | b |``, as Markdown writes a table), so ``hybridsim ... | grep``, ``> file`` and
scripts see every cell as written.  Paths in printed text are shown normalised: no
``./`` or ``a/../``, and relative to the working directory where that is shorter.
"""
from __future__ import annotations

import contextlib
import copy
import os
import re
import time
from pathlib import PurePath
from typing import Any, Callable, Iterable, Iterator

from rich import box
from rich.console import Console, ConsoleOptions
from rich.measure import Measurement
from rich.progress import TextColumn
from rich.segment import Segment
from rich.table import Table
from rich.text import Text

#: The line width of a console that is not a terminal (rules, panels, right-justified
#: text); tables and text lines are never cut to it.
PIPE_WIDTH = 200


class HybridConsole(Console):
    """A rich console that shows paths normalised and, off a terminal, keeps tables whole."""

    def print(self, *objects: Any, **kw: Any) -> None:
        super().print(*(_normalised(o) for o in objects), **kw)

    def render(self, renderable: Any, options: ConsoleOptions | None = None) -> Iterable[Segment]:
        if isinstance(renderable, Table) and not self.is_terminal:
            renderable, options = full_table(self, renderable, options or self.options)
        return super().render(renderable, options)


def full_table(con: Console, table: Table, options: ConsoleOptions) -> tuple[Table, ConsoleOptions]:
    """``table`` drawn with ASCII rules at its natural width (never narrowed, no cell cut)."""
    plain = copy.copy(table)
    plain.box = box.MARKDOWN
    plain.safe_box = True
    plain.show_edge = False
    wide = Measurement.get(con, options.update(max_width=1_000_000), plain).maximum
    return plain, options.update(max_width=max(options.max_width, wide))


def console(*, stderr: bool = False, quiet: bool = False, **kw: Any) -> Console:
    """A console that prints text as given (no markup, no emoji, no highlighting).

    Not on a terminal: lines are not wrapped or cut (soft wrap), the width is
    :data:`PIPE_WIDTH` and tables are plain and full width (see :class:`HybridConsole`)."""
    con = HybridConsole(stderr=stderr, quiet=quiet, markup=False, emoji=False, highlight=False, **kw)
    if not con.is_terminal:
        con.soft_wrap = True
        if "width" not in kw:
            con.width = PIPE_WIDTH
    return con


_WORD = re.compile(r"[^\s'\"()\[\]{}<>,;=]*/[^\s'\"()\[\]{}<>,;=]*")


def shown_path(path: str | os.PathLike) -> str:
    """``path`` as it is best shown: normalised (no ``./``, no ``a/../``), and relative to the
    working directory when that is shorter than the absolute path."""
    text = os.fspath(path)
    if not text:
        return text
    norm = os.path.normpath(text)
    if os.path.isabs(norm):
        try:
            rel = os.path.relpath(norm)
        except (ValueError, OSError):       # another drive (Windows), or no working directory
            return norm
        return rel if len(rel) < len(norm) else norm
    return norm


def normalise_paths(text: str) -> str:
    """Every path in ``text`` shown by :func:`shown_path`.  A path is a word with a ``/``
    that is absolute or has a ``.`` or ``..`` part (so ``x/X`` or ``rad/s`` stay as they
    are); a sentence's ``.``, ``:`` or ``/`` after it stays as written."""
    def one(m: re.Match) -> str:
        word = m.group(0)
        core = word.rstrip(".:")
        tail = word[len(core):]
        parts = core.split("/")
        if len(core) < 2 or not (core.startswith("/") or any(p in (".", "..") for p in parts[:-1])
                                 or parts[-1] == ".."):
            return word
        return shown_path(core) + ("/" if core.endswith("/") else "") + tail
    return _WORD.sub(one, text)


def _normalised(obj: Any) -> Any:
    if isinstance(obj, PurePath):
        return shown_path(obj)
    if isinstance(obj, str):
        return normalise_paths(obj)
    if isinstance(obj, Text) and not obj.spans and "/" in obj.plain:
        new = obj.copy()
        new.plain = normalise_paths(obj.plain)
        return new
    return obj


class _StageLine:
    """What a live status line shows: the title, the stage, its count, the seconds in it
    (re-read at every refresh, so the clock runs while a kernel compiles)."""

    def __init__(self, title: str) -> None:
        self.title = title
        self.text = "starting"
        self.count = ""
        self.t0 = time.monotonic()

    def set(self, text: str, done: int | None, total: int | None) -> None:
        if text != self.text:
            self.t0 = time.monotonic()
        self.text = text
        self.count = f" ({done} of {total})" if total else ""

    def __rich__(self) -> Text:
        return styled((self.title, "bold"), f": {self.text}{self.count}",
                      (f"  {time.monotonic() - self.t0:.0f} s", "dim"))


@contextlib.contextmanager
def live_status(title: str, *, quiet: bool = False) -> Iterator[Callable[[str, int | None, int | None], None] | None]:
    """A spinner on stderr showing the stage the work reports (:func:`hybridsim.progress.stage`)
    and the seconds spent in it, for work that cannot count its progress (a kernel compile).
    Nothing with ``quiet`` or when stderr is not a terminal (a log, a pipe, a test); yields
    the listener (None when off), gone when the block ends.  What the block prints to a
    terminal stdout appears above the status line; a redirected stdout is left alone."""
    import sys

    from rich.live import Live
    from rich.spinner import Spinner

    from ..progress import reporting_stages
    con = console(stderr=True)
    if quiet or not con.is_terminal:
        yield None
        return
    line = _StageLine(title)
    try:
        stdout_tty = sys.stdout.isatty()
    except (AttributeError, ValueError):
        stdout_tty = False
    live = Live(Spinner("dots", text=line), console=con, transient=True, refresh_per_second=8,
                redirect_stdout=stdout_tty, redirect_stderr=True)
    with live, reporting_stages(line.set):
        yield line.set


def styled(*parts: str | tuple[str, str]) -> Text:
    """A line from plain strings and ``(text, style)`` pairs, e.g.
    ``styled(("error:", "bold red"), " ", message)``; the text is never parsed."""
    out = Text()
    for part in parts:
        if isinstance(part, tuple):
            out.append(part[0], style=part[1])
        else:
            out.append(part)
    return out


def cell(text: str, style: str | None = None) -> Text:
    """A table cell shown as written (with an optional style)."""
    return Text(text, style=style or "")


def description_column() -> TextColumn:
    """The progress bar's task description (a tape or file name), shown as written."""
    return TextColumn("{task.description}", markup=False, style="bold")
