"""Source text and spans: byte-free, character offsets <-> 1-based line:column.

A ``SourceFile`` is the decoded text of one file, normalised for the parser (BOM removed, CRLF
kept as the user wrote it so columns match their editor). Spans are 1-based, end-exclusive in
columns, like lark's ``end_column``.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

#: files larger than this are refused rather than parsed (a guard against mistakes, not a limit
#: any real controller reaches: the 10,000-rule benchmark file is about 800 kB)
MAX_FILE_BYTES = 8 * 1024 * 1024


class Span(NamedTuple):
    """Immutable and ordered by (file, line, column, ...); a tuple because the parser makes
    hundreds of thousands of them."""

    file: str
    line: int
    column: int
    end_line: int
    end_column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    @staticmethod
    def whole_file(file: str) -> Span:
        return Span(file, 1, 1, 1, 1)


class SourceError(Exception):
    """A file that cannot be read as text: missing, unreadable, binary or too large."""

    def __init__(self, path: str, message: str, code: str = "E001") -> None:
        super().__init__(f"{path}: {message}")
        self.path = path
        self.message = message
        self.code = code


@dataclass(frozen=True)
class SourceFile:
    path: str
    text: str

    @staticmethod
    def from_text(path: str, text: str) -> SourceFile:
        if text.startswith("\ufeff"):
            text = text[1:]
        return SourceFile(path, text)

    @staticmethod
    def read(path: str | Path) -> SourceFile:
        name = str(path)
        p = Path(path)
        try:
            size = p.stat().st_size
            if p.is_dir():
                raise SourceError(name, "is a directory, expected a .fz file", "E001")
            if size > MAX_FILE_BYTES:
                raise SourceError(
                    name, f"file is {size} bytes, more than the {MAX_FILE_BYTES} accepted", "E003"
                )
            data = p.read_bytes()
        except FileNotFoundError:
            raise SourceError(name, "no such file", "E001") from None
        except PermissionError:
            raise SourceError(name, "permission denied", "E001") from None
        except OSError as exc:
            raise SourceError(name, f"cannot read: {exc.strerror or exc}", "E001") from None
        if b"\x00" in data:
            raise SourceError(name, "binary file (contains NUL bytes), expected text", "E002")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise SourceError(
                name, f"not UTF-8 text (invalid byte at offset {exc.start})", "E002"
            ) from None
        return SourceFile.from_text(name, text)

    @property
    def line_starts(self) -> list[int]:
        return _line_starts(self.text)

    def lines(self) -> list[str]:
        return self.text.splitlines()

    def line_text(self, line: int) -> str:
        lines = self.text.split("\n")
        if 1 <= line <= len(lines):
            return lines[line - 1].rstrip("\r")
        return ""

    def position(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset."""
        starts = self.line_starts
        i = bisect.bisect_right(starts, offset) - 1
        return i + 1, offset - starts[i] + 1

    def span(self, start: int, end: int) -> Span:
        line, col = self.position(start)
        end_line, end_col = self.position(max(start, end))
        return Span(self.path, line, col, end_line, end_col)

    def snippet(self, span: Span) -> str:
        """The span's first line with a caret line under it."""
        text = self.line_text(span.line)
        if not text:
            return ""
        width = (
            max(1, span.end_column - span.column) if span.end_line == span.line else
            max(1, len(text) - span.column + 1)
        )
        prefix = "".join("\t" if ch == "\t" else " " for ch in text[: span.column - 1])
        return f"{text}\n{prefix}{'^' * width}"


_STARTS_CACHE: dict[int, tuple[str, list[int]]] = {}


def _line_starts(text: str) -> list[int]:
    cached = _STARTS_CACHE.get(id(text))
    if cached is not None and cached[0] is text:
        return cached[1]
    starts = [0]
    pos = text.find("\n")
    while pos >= 0:
        starts.append(pos + 1)
        pos = text.find("\n", pos + 1)
    if len(_STARTS_CACHE) > 256:
        _STARTS_CACHE.clear()
    _STARTS_CACHE[id(text)] = (text, starts)
    return starts
