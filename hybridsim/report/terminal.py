"""The terminal: one way to make a rich console that never rewrites the user's text.

Messages carry ids, expressions and file names the user wrote; rich's markup (``[x]``) and
emoji codes (``:id:``) would rewrite them ("expected gain:id:N" became an emoji).  Every
console of hybridsim is made here with markup, emoji and highlighting off; styled words are
:class:`rich.text.Text` pieces made with :func:`styled`, never markup strings.
"""
from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.progress import TextColumn
from rich.text import Text


def console(*, stderr: bool = False, quiet: bool = False, **kw: Any) -> Console:
    """A console that prints text as given (no markup, no emoji, no highlighting)."""
    return Console(stderr=stderr, quiet=quiet, markup=False, emoji=False, highlight=False, **kw)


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
