"""YAML configuration files with line numbers for every key, and validation helpers.

Generic: the simulator's scene loader and the mission loader both use it.

    doc = load_yaml("scenes/worlds/default.yaml")      # -> Document(data, lines, source)
    root = Section.root(doc)
    rate = root.number("physics_rate", 240.0, minimum=1.0)
    payload = root.section("payload")                   # {} when absent
    mass = payload.number("mass", minimum=0.0, exclusive_minimum=True)
    payload.done()                                      # unknown keys -> ConfigError
    root.done()

Every problem is a :class:`ConfigError` whose ``str()`` is one line,
``path:line: key.path: message``, e.g.
``scenes/worlds/default.yaml:12: payload.cable_length: must be > 0, got -1``.
Missing files and YAML syntax errors are ConfigErrors too (with no key).

Key paths are dotted; list items are indexed: ``world.obstacles[2].height``.
``Document.lines`` maps each key path to the 1-based line where that key (or list item)
starts; the root (path ``""``) maps to the first line of the document.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

import yaml

__all__ = [
    "REQUIRED",
    "ConfigError",
    "Document",
    "Section",
    "did_you_mean",
    "join_key",
    "load_yaml",
    "parse_yaml",
]


class ConfigError(Exception):
    """A problem in a configuration file, located by file, key path and line."""

    def __init__(
        self, source: str | Path | None, key: str | None, line: int | None, message: str
    ) -> None:
        self.source = str(source) if source is not None else None
        self.key = key or None
        self.line = line
        self.message = message
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.source or "<config>"
        if self.line is not None:
            where = f"{where}:{self.line}"
        if self.key:
            return f"{where}: {self.key}: {self.message}"
        return f"{where}: {self.message}"


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Final = _Required()
"""Default marker: the key must be present."""


def did_you_mean(word: str, options: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest option, or ``""``."""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def join_key(base: str, key: str | int) -> str:
    """Dotted key path: ``join_key("a", "b") == "a.b"``, ``join_key("a", 2) == "a[2]"``."""
    if isinstance(key, int):
        return f"{base}[{key}]"
    return f"{base}.{key}" if base else key


@dataclass(frozen=True)
class Document:
    """Parsed YAML: plain Python data plus the line of every key path."""

    data: Any
    lines: Mapping[str, int] = field(default_factory=dict)
    source: str | None = None

    def line(self, key: str) -> int | None:
        return self.lines.get(key)


_EXPONENT_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+\Z")


class _LineLoader(yaml.SafeLoader):
    """SafeLoader; line numbers are collected from the composed node tree."""


def _record_lines(node: yaml.Node, path: str, lines: dict[str, int], source: str | None,
                  ancestors: frozenset[int] = frozenset()) -> None:
    if id(node) in ancestors:
        raise ConfigError(source, path, node.start_mark.line + 1,
                          "a YAML alias refers to a node that contains it (a recursive anchor)")
    ancestors = ancestors | {id(node)}
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            sub = join_key(path, key)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise ConfigError(source, sub, line, "duplicate key")
            seen.add(key)
            lines[sub] = line
            _record_lines(value_node, sub, lines, source, ancestors)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            sub = join_key(path, i)
            lines[sub] = item.start_mark.line + 1
            _record_lines(item, sub, lines, source, ancestors)


def parse_yaml(text: str, source: str | Path | None = None) -> Document:
    """Parse YAML text (safe subset) into a :class:`Document`."""
    src = str(source) if source is not None else None
    loader = _LineLoader(text)
    try:
        node = loader.get_single_node()
        lines: dict[str, int] = {}
        if node is None:
            return Document({}, lines, src)
        lines[""] = node.start_mark.line + 1
        _record_lines(node, "", lines, src)
        data = loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "invalid YAML"
        raise ConfigError(src, None, line, f"YAML syntax error: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(src, None, None, f"YAML error: {exc}") from None
    finally:
        loader.dispose()
    return Document(data, lines, src)


def load_yaml(path: str | Path) -> Document:
    """Read and parse a YAML file; a missing or unreadable file is a ConfigError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(p, None, None, "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(p, None, None, f"cannot read file: {exc}") from None
    return parse_yaml(text, p)


def _type_name(value: object) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    return type(value).__name__


def _fmt(x: float) -> str:
    return f"{x:g}"


class Section:
    """A mapping in a :class:`Document`, with typed accessors that raise ConfigError.

    Accessors remember the keys they were asked for; :meth:`done` reports any other key
    as unknown, with a did-you-mean hint.
    """

    def __init__(self, data: Mapping[str, Any], path: str, doc: Document) -> None:
        self.data = data
        self.path = path
        self.doc = doc
        self._known: list[str] = []

    @classmethod
    def root(cls, doc: Document) -> Section:
        if not isinstance(doc.data, Mapping):
            raise ConfigError(doc.source, None, doc.line(""),
                              f"expected a mapping at top level, got {_type_name(doc.data)}")
        return cls(doc.data, "", doc)

    # -- locating -----------------------------------------------------------------------
    def key_path(self, key: str | int) -> str:
        return join_key(self.path, key)

    def line(self, key: str | int | None = None) -> int | None:
        if key is None:
            return self.doc.line(self.path)
        found = self.doc.line(self.key_path(key))
        return found if found is not None else self.doc.line(self.path)

    def error(self, key: str | int | None, message: str) -> ConfigError:
        path = self.key_path(key) if key is not None else self.path
        return ConfigError(self.doc.source, path, self.line(key), message)

    # -- presence -----------------------------------------------------------------------
    def has(self, key: str) -> bool:
        self._note(key)
        return key in self.data

    def _note(self, key: str) -> None:
        if key not in self._known:
            self._known.append(key)

    def raw(self, key: str, default: Any = REQUIRED) -> Any:
        self._note(key)
        if key in self.data:
            return self.data[key]
        if default is REQUIRED:
            raise self.error(None, f"missing required key '{key}'")
        return default

    def done(self) -> None:
        """Raise ConfigError for the first key no accessor asked for."""
        for key in self.data:
            if str(key) not in self._known:
                hint = did_you_mean(str(key), self._known)
                raise self.error(str(key), f"unknown key{hint}")

    # -- typed values -------------------------------------------------------------------
    def _check_range(
        self,
        key: str | int,
        value: float,
        minimum: float | None,
        maximum: float | None,
        exclusive_minimum: bool,
    ) -> None:
        if not math.isfinite(value):
            raise self.error(key, f"must be a finite number, got {value}")
        if minimum is not None:
            if exclusive_minimum and not value > minimum:
                raise self.error(key, f"must be > {_fmt(minimum)}, got {_fmt(value)}")
            if not exclusive_minimum and value < minimum:
                raise self.error(key, f"must be >= {_fmt(minimum)}, got {_fmt(value)}")
        if maximum is not None and value > maximum:
            raise self.error(key, f"must be <= {_fmt(maximum)}, got {_fmt(value)}")

    def _as_number(self, key: str | int, value: object) -> float:
        if isinstance(value, str) and _EXPONENT_NUMBER.match(value):
            return float(value)  # YAML 1.1 reads 1e3 (no dot) as a string
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(key, f"expected a number, got {_type_name(value)} {value!r}")
        return float(value)

    def number(
        self,
        key: str,
        default: float | _Required = REQUIRED,
        *,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_minimum: bool = False,
    ) -> float:
        """A finite number (int or float; booleans refused) within the bounds given."""
        value = self.raw(key, default)
        number = self._as_number(key, value)
        self._check_range(key, number, minimum, maximum, exclusive_minimum)
        return number

    def positive(self, key: str, default: float | _Required = REQUIRED) -> float:
        """A finite number > 0."""
        return self.number(key, default, minimum=0.0, exclusive_minimum=True)

    def optional_number(
        self,
        key: str,
        default: float | None = None,
        *,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_minimum: bool = False,
    ) -> float | None:
        """Like :meth:`number`, but absent or ``null`` gives ``default``."""
        value = self.raw(key, default)
        if value is None:
            return None
        number = self._as_number(key, value)
        self._check_range(key, number, minimum, maximum, exclusive_minimum)
        return number

    def integer(
        self,
        key: str,
        default: int | _Required = REQUIRED,
        *,
        minimum: int | None = None,
        maximum: int | None = None,
    ) -> int:
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {_type_name(value)} {value!r}")
        self._check_range(key, float(value), minimum, maximum, False)
        return value

    def boolean(self, key: str, default: bool | _Required = REQUIRED) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {_type_name(value)} {value!r}")
        return value

    def string(self, key: str, default: str | _Required = REQUIRED) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {_type_name(value)} {value!r}")
        return value

    def choice(self, key: str, options: Sequence[str], default: str | _Required = REQUIRED) -> str:
        """One of ``options``; otherwise an error listing them, with did-you-mean."""
        value = self.string(key, default)
        if value not in options:
            hint = did_you_mean(value, options)
            listed = ", ".join(options)
            raise self.error(key, f"'{value}' is not one of {listed}{hint}")
        return value

    def vector(
        self,
        key: str,
        length: int,
        default: Sequence[float] | _Required = REQUIRED,
        *,
        minimum: float | None = None,
        maximum: float | None = None,
        exclusive_minimum: bool = False,
        allow_scalar: bool = False,
    ) -> tuple[float, ...]:
        """A list of ``length`` numbers; with ``allow_scalar`` one number fills all."""
        value = self.raw(key, default)
        if allow_scalar and isinstance(value, int | float) and not isinstance(value, bool):
            value = [value] * length
        if not isinstance(value, list | tuple):
            raise self.error(key, f"expected a list of {length} numbers, got {_type_name(value)}")
        if len(value) != length:
            raise self.error(key, f"expected {length} numbers, got {len(value)}")
        out = []
        for item in value:
            number = self._as_number(key, item)
            self._check_range(key, number, minimum, maximum, exclusive_minimum)
            out.append(number)
        return tuple(out)

    def section(self, key: str, *, required: bool = False) -> Section:
        """A nested mapping (an empty one when absent and not required, or ``null``)."""
        value = self.raw(key, REQUIRED if required else None)
        if value is None:
            value = {}
        if not isinstance(value, Mapping):
            raise self.error(key, f"expected a mapping, got {_type_name(value)}")
        return Section(value, self.key_path(key), self.doc)

    def sections(self, key: str) -> list[Section]:
        """A list of mappings (empty when absent or ``null``)."""
        value = self.raw(key, None)
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.error(key, f"expected a list, got {_type_name(value)}")
        out = []
        base = self.key_path(key)
        for i, item in enumerate(value):
            if not isinstance(item, Mapping):
                raise ConfigError(self.doc.source, join_key(base, i),
                                  self.doc.line(join_key(base, i)),
                                  f"expected a mapping, got {_type_name(item)}")
            out.append(Section(item, join_key(base, i), self.doc))
        return out
