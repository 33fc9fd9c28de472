"""YAML loading that remembers line numbers, so errors can name the place.

``load_yaml(path)`` returns plain Python containers in which every mapping is a
:class:`Node` (a ``dict``) that knows the line of each key, and every list a
:class:`Seq` that knows the line of each item.  Helpers ``need``/``get`` read
keys with type checks and raise :class:`~hybridsim.errors.InputError` naming
file, line and what was expected.
"""
from __future__ import annotations

import math
import os
import stat
import sys
from pathlib import Path
from typing import Any

import yaml
from yaml.composer import Composer
from yaml.constructor import SafeConstructor
from yaml.resolver import Resolver

from .errors import InputError

#: Largest input file read (tapes, patchboards, problems, CSV tables): a bigger one is refused
#: before it is read, so that a wrong path (a disk image, a log) cannot exhaust memory.
MAX_INPUT_BYTES = 32 * 1024 * 1024
#: Deepest nesting of YAML collections accepted (real files nest fewer than ten levels).
MAX_DEPTH = 100
#: Most YAML nodes a document may expand to through aliases (guards against alias bombs).
MAX_NODES = 1_000_000
#: Longest scalar string in a YAML input (an expression, a name) in characters.
MAX_SCALAR = 100_000


def _kind_of(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def read_input_bytes(path: str | Path, what: str = "file",
                     cls: type[InputError] = InputError) -> bytes:
    """The bytes of an input file, refused unless it is a regular file of at most
    :data:`MAX_INPUT_BYTES` (checked before opening, so a FIFO never blocks)."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise cls(f"{what} not found", file=str(path), expected="an existing file") from None
    except OSError as exc:
        raise cls(f"cannot read {what}: {exc.strerror}", file=str(path)) from None
    if not stat.S_ISREG(st.st_mode):
        raise cls(f"the {what} is {_kind_of(st.st_mode)}", file=str(path),
                  expected="a regular file")
    if st.st_size > MAX_INPUT_BYTES:
        raise cls(f"the {what} is {st.st_size / 2**20:.0f} MiB", file=str(path),
                  expected=f"an input file of at most {MAX_INPUT_BYTES // 2**20} MiB")
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise cls(f"cannot read {what}: {exc.strerror}", file=str(path)) from None
    if len(data) > MAX_INPUT_BYTES:
        raise cls(f"the {what} is larger than {MAX_INPUT_BYTES // 2**20} MiB", file=str(path),
                  expected="a smaller input file")
    return data


def read_input_text(path: str | Path, what: str = "file",
                    cls: type[InputError] = InputError) -> str:
    """An input file as UTF-8 text; bytes that are not UTF-8 (a binary or UTF-16 file) are an
    error naming the line, as is a NUL character."""
    data = read_input_bytes(path, what, cls)
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        hint = " (UTF-16?)" if data[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise cls(f"the {what} is not UTF-8 text{hint}: byte 0x{data[exc.start]:02x}",
                  file=str(path), place=f"line {line}", expected="a UTF-8 text file") from None
    nul = text.find("\0")
    if nul >= 0:
        raise cls(f"the {what} holds a NUL character (a binary file?)", file=str(path),
                  place=f"line {text.count(chr(10), 0, nul) + 1}", expected="a text file")
    return text


class Node(dict):
    """A YAML mapping with the line of the mapping and of each key (1-based).

    Hashable by identity (as is :class:`Seq`): a mapping or list written where a name is
    expected is then simply an unknown name in every lookup, and the reader's own error
    (naming the file, line and the names it knows) follows, never a ``TypeError``."""

    file: str | None = None
    line: int = 0
    key_lines: dict
    __hash__ = object.__hash__

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)

    def where(self, key: str | None = None) -> str:
        option = getattr(self, "option", None)
        if option is not None:    # a mapping made from a command-line option (sweep --vary)
            return option
        src = getattr(self, "set_by", {}).get(key) if key is not None else None
        if src is not None:       # an option that set this key (--set kx=4, sweep --runs 50)
            return src
        inherited = getattr(self, "inherited", {}).get(key) if key is not None else None
        if inherited is not None:  # an entry taken over from an extended file (tape.problem)
            return inherited
        return f"line {self.line_of(key) if key is not None else self.line}"

    def error(self, key: str | None, message: str, expected: str | None = None,
              cls: type[InputError] = InputError) -> InputError:
        return cls(message, file=self.file, place=self.where(key), expected=expected)

    def need(self, key: str, types: type | tuple = object, what: str | None = None) -> Any:
        """The value at ``key``; an error naming file and line when absent or mistyped."""
        if key not in self:
            raise self.error(None, f"missing key '{key}'", what or _type_name(types))
        return self.get_typed(key, types, what)

    def get_typed(self, key: str, types: type | tuple = object, what: str | None = None,
                  default: Any = None) -> Any:
        """The value at ``key`` (or ``default``), type-checked."""
        if key not in self:
            return default
        value = self[key]
        if types is float or types is int:
            number = as_number(value)
            if number is not None and not math.isfinite(number):
                raise self.error(key, f"'{key}' is {number:g}", what or "a finite number")
            if number is not None and types is float:
                return number
        if types is not object and (not isinstance(value, types) or
                                    (isinstance(value, bool) and types in (int, float))):
            raise self.error(key, f"'{key}' is {value!r}", what or _type_name(types))
        return value

    def number(self, key: str, default: float | None = None, *, positive: bool = False,
               nonnegative: bool = False, maximum: float | None = None) -> float:
        """A finite number at ``key`` (``default`` when absent; required when no default)."""
        return read_number(self, key, default, positive=positive, nonnegative=nonnegative,
                           maximum=maximum)

    def text(self, key: str, default: str = "") -> str:
        """A name or description at ``key``: a string (a number written as a name is read as
        its text); a list or mapping there is an error."""
        v = self.get_typed(key, (str, int, float), "a string", default)
        return str(v) if v is not None else default

    def integer(self, key: str, default: int | None = None, *, minimum: int | None = None,
                maximum: int | None = None) -> int:
        """A whole number at ``key`` within ``minimum``..``maximum`` (``default`` when absent)."""
        if key not in self:
            if default is None:
                raise self.error(None, f"missing key '{key}'", "a whole number")
            return int(default)
        v = self[key]
        number = as_number(v)
        if number is None or not math.isfinite(number) or number != int(number):
            raise self.error(key, f"'{key}' is {v!r}", "a whole number")
        n = int(number)
        if (minimum is not None and n < minimum) or (maximum is not None and n > maximum):
            bounds = (f"{minimum} ≤ {key} ≤ {maximum}" if minimum is not None and maximum is not None
                      else f"{key} ≥ {minimum}" if minimum is not None else f"{key} ≤ {maximum}")
            raise self.error(key, f"'{key}' is {n}", f"a whole number, {bounds}")
        return n

    def unknown_keys(self, allowed: set[str] | frozenset[str], context: str) -> None:
        """Error on the first key not in ``allowed`` (catches typos)."""
        for key in self:
            if key not in allowed:
                raise self.error(key, f"unknown key '{key}' in {context}",
                                 "one of " + ", ".join(sorted(allowed)))


class Seq(list):
    """A YAML sequence with the line of each item (hashable by identity, see :class:`Node`)."""

    file: str | None = None
    line: int = 0
    item_lines: list
    __hash__ = object.__hash__

    def line_of(self, i: int) -> int:
        return self.item_lines[i] if i < len(self.item_lines) else self.line


def read_number(node: Any, key: str, default: float | None = None, *, file: str | None = None,
                positive: bool = False, nonnegative: bool = False, maximum: float | None = None,
                what: str = "") -> float:
    """The number at ``node[key]``: finite (never NaN or ±inf), > 0 with ``positive``, ≥ 0 with
    ``nonnegative``, at most ``maximum``; ``default`` when absent (required when None).
    ``node`` may be a :class:`Node` (the error names its line) or a plain mapping (Python
    callers; ``file`` names the file)."""
    file = getattr(node, "file", None) or file
    place = node.where(key) if hasattr(node, "where") and key in node else (
        node.where() if hasattr(node, "where") else None)
    label = f"{what} '{key}'" if what else f"'{key}'"
    if key not in node:
        if default is None:
            raise InputError(f"missing key '{key}'" + (f" in {what}" if what else ""), file=file,
                             place=place, expected="a number")
        return float(default)
    v = as_number(node[key])
    expected = ("a positive number" if positive else "a number ≥ 0" if nonnegative
                else "a number" if v is None else "a finite number") + (
                    f" ≤ {maximum:g}" if maximum is not None else "")
    if v is None:
        raise InputError(f"{label} is {node[key]!r}", file=file, place=place, expected=expected)
    if (not math.isfinite(v) or (positive and not v > 0) or (nonnegative and v < 0)
            or (maximum is not None and v > maximum)):
        raise InputError(f"{label} is {v:g}", file=file, place=place, expected=expected)
    return v


def as_number(value: Any) -> float | None:
    """``value`` as a float: numbers, and strings YAML 1.1 leaves unparsed such as ``1e-4``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        try:
            return float(value)
        except OverflowError:     # an int beyond the floats (a Python caller's 10**400)
            return math.inf if value > 0 else -math.inf
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return None
    return None


def _type_name(types: type | tuple) -> str:
    if types is object:
        return "a value"
    if isinstance(types, tuple):
        return " or ".join(_type_name(t) for t in types)
    return {str: "a string", int: "an integer", float: "a number", dict: "a mapping",
            list: "a list", bool: "true or false", Node: "a mapping", Seq: "a list"}.get(
                types, types.__name__)


class _Limits:
    """Line numbers, a nesting-depth limit and an alias-expansion limit, for either loader."""

    hybridsim_file: str | None = None
    _depth = 0

    def _fail(self, message: str, mark, expected: str) -> InputError:
        return InputError(message, file=self.hybridsim_file,
                          place=f"line {mark.line + 1}" if mark else None, expected=expected)

    def compose_node(self, parent, index):
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise self._fail(f"nesting deeper than {MAX_DEPTH} levels",
                                 self.peek_event().start_mark, "a flatter file")
            return Composer.compose_node(self, parent, index)
        finally:
            self._depth -= 1

    def construct_document(self, node):
        _check_expansion(node, self)
        return SafeConstructor.construct_document(self, node)


class _LineLoader(_Limits, yaml.SafeLoader):
    """SafeLoader with the limits (pure Python)."""


_CParser = getattr(getattr(yaml, "_yaml", None), "CParser", None) if yaml.__with_libyaml__ else None
if _CParser is not None:
    class _FastLineLoader(_Limits, _CParser, Composer, SafeConstructor, Resolver):
        """libyaml's scanner and parser (5–6× faster on a 30 000-line built tape) under the
        same composer, limits and constructors as :class:`_LineLoader` (the nodes, lines
        and errors are the same)."""

        get_single_node = Composer.get_single_node      # not libyaml's composer: ours counts depth
        compose_document = Composer.compose_document

        def __init__(self, stream):
            _CParser.__init__(self, stream)
            Composer.__init__(self)
            SafeConstructor.__init__(self)
            Resolver.__init__(self)
else:  # pragma: no cover - PyYAML built without libyaml
    _FastLineLoader = _LineLoader


def _check_expansion(root: yaml.Node, loader: _LineLoader) -> None:
    """Refuse a document whose aliases expand to more than :data:`MAX_NODES` nodes, or that
    refers to itself (each node's expanded size is counted once, so this is linear)."""
    sizes: dict[int, int] = {}
    active: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            active.discard(key)
            children = _children(node)
            sizes[key] = 1 + sum(sizes[id(c)] for c in children)
            if sizes[key] > MAX_NODES:
                raise loader._fail(f"the aliases expand to more than {MAX_NODES:,} nodes",
                                   node.start_mark, "a document without alias bombs")
            continue
        if key in sizes:
            continue
        if key in active:
            raise loader._fail("an alias refers to the node that holds it", node.start_mark,
                               "no recursive aliases")
        if isinstance(node, yaml.ScalarNode):
            if len(node.value) > MAX_SCALAR:
                raise loader._fail(f"a value of {len(node.value):,} characters", node.start_mark,
                                   f"values of at most {MAX_SCALAR:,} characters")
            sizes[key] = 1
            continue
        active.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node) if id(c) not in sizes)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode) -> Node:
    loader.flatten_mapping(node)
    result = Node()
    result.file = loader.hybridsim_file
    result.line = node.start_mark.line + 1
    result.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, (str, int, float, bool)) :
            raise InputError("mapping keys must be plain scalars", file=loader.hybridsim_file,
                             place=f"line {key_node.start_mark.line + 1}")
        if key in result:
            raise InputError(f"duplicate key '{key}'", file=loader.hybridsim_file,
                             place=f"line {key_node.start_mark.line + 1}",
                             expected="each key once per mapping")
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
    return result


def _construct_int(loader: _LineLoader, node: yaml.ScalarNode) -> int:
    """A YAML integer, refused at its line when no float holds it (``10**400`` written out:
    every reader takes numbers as floats) or when Python will not convert it (more than 4300
    digits), instead of an ``OverflowError`` or ``ValueError`` deep in a reader."""
    try:
        value = SafeConstructor.construct_yaml_int(loader, node)
    except ValueError:
        value = None
    if value is None or abs(value) > sys.float_info.max:
        raise loader._fail(f"an integer too large to be a number ({len(node.value):,} characters)",
                           node.start_mark,
                           f"a number of magnitude at most {sys.float_info.max:.3g}")
    return value


def _construct_sequence(loader: _LineLoader, node: yaml.SequenceNode) -> Seq:
    result = Seq(loader.construct_object(child, deep=True) for child in node.value)
    result.file = loader.hybridsim_file
    result.line = node.start_mark.line + 1
    result.item_lines = [child.start_mark.line + 1 for child in node.value]
    return result


for _loader in {_LineLoader, _FastLineLoader}:
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
    _loader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def parse_yaml(text: str, file: str | None = None) -> Any:
    """Parse YAML text into :class:`Node`/:class:`Seq` containers with line numbers."""
    try:
        loader = _FastLineLoader(text)
    except yaml.YAMLError as exc:     # the reader refuses control characters at once
        raise InputError(f"not valid YAML: {exc}", file=file, expected="printable text") from None
    loader.hybridsim_file = file
    try:
        return loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        place = f"line {mark.line + 1}, column {mark.column + 1}" if mark else None
        raise InputError(f"not valid YAML: {exc.problem or exc}", file=file, place=place,
                         expected="well-formed YAML") from None
    except yaml.YAMLError as exc:
        raise InputError(f"not valid YAML: {exc}", file=file) from None
    except RecursionError:
        raise InputError("nesting too deep to read", file=file, expected="a flatter file") from None
    finally:
        loader.dispose()


def load_yaml(path: str | Path, what: str = "file") -> Node:
    """Load a YAML file whose top level must be a mapping."""
    path = Path(path)
    data = parse_yaml(read_input_text(path, what), str(path))
    if not isinstance(data, Node):
        raise InputError(f"the {what} must be a YAML mapping at top level", file=str(path),
                         place="line 1", expected="'key: value' lines")
    return data
