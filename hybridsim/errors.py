"""One exception family for hybridsim.

Every error carries *where* (file and place: line, component id, column …) and
*what was expected*, so that the CLI can print one clear line and exit 2
instead of a traceback.  Classes subclass the matching builtin (``ValueError``
and friends) so that Python callers can catch them the usual way.
"""
from __future__ import annotations


class HybridsimError(Exception):
    """Base of all hybridsim errors.

    Parameters
    ----------
    message:
        What is wrong, in the user's words.
    file:
        The file the problem is in (tape, patchboard, problem, CSV), if any.
    place:
        Where in the file: ``"line 12"``, ``"component 'int1'"``, ``"column 'k2'"``.
    expected:
        What would have been correct.
    """

    exit_code = 2

    def __init__(self, message: str, *, file: str | None = None,
                 place: str | None = None, expected: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = None if file is None else str(file)
        self.place = place
        self.expected = expected

    def __str__(self) -> str:
        where = ""
        if self.file and self.place:
            where = f"{self.file}, {self.place}: "
        elif self.file:
            where = f"{self.file}: "
        elif self.place:
            where = f"{self.place}: "
        text = where + self.message
        if self.expected:
            text += f" (expected {self.expected})"
        return text

    def located(self, file: str | None = None, place: str | None = None) -> "HybridsimError":
        """Fill in file/place if they are still unknown and return self."""
        if self.file is None and file is not None:
            self.file = str(file)
        if self.place is None and place is not None:
            self.place = place
        return self


class InputError(HybridsimError, ValueError):
    """Malformed input file: YAML syntax, missing key, wrong type."""


class PatchError(InputError):
    """A patchboard that cannot be wired: unknown type or source, bad gain, duplicate id."""


class AlgebraicLoopError(PatchError):
    """A closed loop of amplifiers with no integrator or memory element in it."""


class PotRangeError(InputError):
    """A pot setting outside 0..1 (impossible on the machine)."""


class ExpressionError(InputError):
    """An expression in a problem or patch that cannot be parsed or names unknown symbols."""


class TableError(InputError):
    """A coefficient table with gaps, missing columns or not covering the run."""


class AutopatchError(InputError):
    """Equations automatic patching cannot wire (no element for a term), or a patch that
    does not fit the machine's complement."""


class ScalingError(HybridsimError, ValueError):
    """The problem cannot be scaled as asked."""


class CheckFailed(HybridsimError):
    """A static or dynamic check did not pass (exit 1: the machine, not the input, is wrong)."""

    exit_code = 1


class RunStopped(HybridsimError, RuntimeError):
    """A run stopped before its end (overload with policy 'stop', error, Ctrl-C)."""

    exit_code = 1


class SynthesisError(HybridsimError, ValueError):
    """A design tool cannot do what was asked (e.g. an unstabilising start gain)."""


class MissingDependency(HybridsimError, ImportError):
    """An optional package a feature needs is not installed (the message says which extra)."""


def numerical_failures_as(cls: type[HybridsimError], what: str, file_arg: str):
    """Decorator for a command whose inputs are read and type-checked but whose numbers may
    still be absurd (a maximum of 1e308, a delay of 1e300 s): the linear algebra or float
    overflow that follows becomes one ``cls`` error naming the input file, not a traceback;
    an error of the tool without a file gets the input file's name."""
    import functools

    def wrap(fn):
        @functools.wraps(fn)
        def run(args):
            import numpy as np
            try:
                return fn(args)
            except HybridsimError as exc:     # a refusal deep in the tool: say which file
                raise exc.located(getattr(args, file_arg, None))
            except (np.linalg.LinAlgError, OverflowError, FloatingPointError) as exc:
                raise cls(f"{what} cannot be computed: {exc}", file=getattr(args, file_arg, None),
                          expected="numbers of a plausible size for the problem") from None
        return run
    return wrap
