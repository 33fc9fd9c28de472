"""YAML loading that remembers line numbers, so errors can name the place.

``load_yaml(path)`` returns plain Python containers in which every mapping is a
:class:`Node` (a ``dict``) that knows the line of each key, and every list a
:class:`Seq` that knows the line of each item.  Helpers ``need``/``get`` read
keys with type checks and raise :class:`~hybridsim.errors.InputError` naming
file, line and what was expected.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError


class Node(dict):
    """A YAML mapping with the line of the mapping and of each key (1-based)."""

    file: str | None = None
    line: int = 0
    key_lines: dict

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)

    def where(self, key: str | None = None) -> str:
        src = getattr(self, "set_by", {}).get(key) if key is not None else None
        if src is not None:       # a what-if from the command line (hybridsim.tape.overrides)
            return f"--set {src}"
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
        if types is float:
            number = as_number(value)
            if number is not None:
                return number
        if types is not object and (not isinstance(value, types) or
                                    (isinstance(value, bool) and types in (int, float))):
            raise self.error(key, f"'{key}' is {value!r}", what or _type_name(types))
        return value

    def number(self, key: str, default: float | None = None, *, positive: bool = False,
               nonnegative: bool = False) -> float:
        """A finite number at ``key`` (``default`` when absent; required when no default)."""
        if key not in self:
            if default is None:
                raise self.error(None, f"missing key '{key}'", "a number")
            return float(default)
        v = self.get_typed(key, float, "a number")
        if not math.isfinite(v) or (positive and not v > 0) or (nonnegative and v < 0):
            raise self.error(key, f"'{key}' is {v:g}", "a positive number" if positive else
                             "a number ≥ 0" if nonnegative else "a finite number")
        return v

    def unknown_keys(self, allowed: set[str] | frozenset[str], context: str) -> None:
        """Error on the first key not in ``allowed`` (catches typos)."""
        for key in self:
            if key not in allowed:
                raise self.error(key, f"unknown key '{key}' in {context}",
                                 "one of " + ", ".join(sorted(allowed)))


class Seq(list):
    """A YAML sequence with the line of each item."""

    file: str | None = None
    line: int = 0
    item_lines: list

    def line_of(self, i: int) -> int:
        return self.item_lines[i] if i < len(self.item_lines) else self.line


def as_number(value: Any) -> float | None:
    """``value`` as a float: numbers, and strings YAML 1.1 leaves unparsed such as ``1e-4``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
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


class _LineLoader(yaml.SafeLoader):
    pass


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


def _construct_sequence(loader: _LineLoader, node: yaml.SequenceNode) -> Seq:
    result = Seq(loader.construct_object(child, deep=True) for child in node.value)
    result.file = loader.hybridsim_file
    result.line = node.start_mark.line + 1
    result.item_lines = [child.start_mark.line + 1 for child in node.value]
    return result


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


def parse_yaml(text: str, file: str | None = None) -> Any:
    """Parse YAML text into :class:`Node`/:class:`Seq` containers with line numbers."""
    loader = _LineLoader(text)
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
    finally:
        loader.dispose()


def load_yaml(path: str | Path, what: str = "file") -> Node:
    """Load a YAML file whose top level must be a mapping."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{what} not found", file=str(path), expected="an existing file") from None
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", file=str(path)) from None
    data = parse_yaml(text, str(path))
    if not isinstance(data, Node):
        raise InputError(f"the {what} must be a YAML mapping at top level", file=str(path),
                         place="line 1", expected="'key: value' lines")
    return data
