"""Suppression comments: ``# hexafz: ignore[W401,W402]`` for that line,
``# hexafz: ignore-file[W405]`` for the whole file. A suppression must name its codes."""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from hexafz.diagnostics import CODES, Diagnostic
from hexafz.source import SourceFile, Span

_PATTERN = re.compile(r"#\s*hexafz:\s*(?P<kind>ignore-file|ignore)\b(?:\[(?P<codes>[^\]]*)\])?")


@dataclass
class Suppressions:
    by_line: dict[tuple[str, int], set[str]] = field(default_factory=dict)
    by_file: dict[str, set[str]] = field(default_factory=dict)
    problems: list[Diagnostic] = field(default_factory=list)

    def add_source(self, source: SourceFile) -> None:
        if "hexafz:" not in source.text:
            return
        for i, line in enumerate(source.text.split("\n"), start=1):
            m = _PATTERN.search(line)
            if not m:
                continue
            span = Span(source.path, i, m.start() + 1, i, m.end() + 1)
            codes_text = m.group("codes")
            codes = {c.strip() for c in (codes_text or "").split(",") if c.strip()}
            unknown = sorted(c for c in codes if c not in CODES)
            if not codes:
                self.problems.append(Diagnostic(
                    "E007", "a suppression must name the codes it silences", span,
                    f"write '# hexafz: {m.group('kind')}[CODE, ...]'"))
                continue
            if unknown:
                self.problems.append(Diagnostic(
                    "E007", f"unknown code{'s' * (len(unknown) > 1)} in suppression: "
                    + ", ".join(unknown), span, "see 'hexafz check --list-codes'"))
            if m.group("kind") == "ignore-file":
                self.by_file.setdefault(source.path, set()).update(codes)
            else:
                self.by_line.setdefault((source.path, i), set()).update(codes)

    def keep(self, d: Diagnostic) -> bool:
        if d.code in self.by_file.get(d.span.file, ()):
            return False
        return d.code not in self.by_line.get((d.span.file, d.span.line), ())

    def apply(self, diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
        return [d for d in diagnostics if self.keep(d)] + self.problems
