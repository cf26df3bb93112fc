"""Where hexafz and the original hexaplus_tutorial library read the same file differently."""

from __future__ import annotations

import re
from collections.abc import Iterator

from hexafz import ast
from hexafz import model as m
from hexafz.diagnostics import Diagnostic
from hexafz.model import SHAPE_ARITY
from hexafz.source import SourceFile, Span

_MIXED_CASE_KEYWORD = re.compile(r"\b(?!(?:if|IF|is|IS|and|AND|or|OR|then|THEN)\b)"
                                 r"(?i:if|is|and|or|then)\b")


def check_strict_edges(c: m.Controller) -> Iterator[Diagnostic]:
    """A vertical edge inside the universe: 1 there in hexafz, 0 in the original."""
    for var in c.inputs:
        lo, hi = var.universe
        for t in var.terms:
            if t.shape.kind != "trapezoid":
                continue
            a, b, cc, d = t.shape.params
            for x, edge in ((a, a == b), (d, cc == d)):
                if edge and lo < x < hi:
                    yield Diagnostic(
                        "I502", f"set '{t.name}' of '{var.name}' has a vertical edge at "
                        f"{x:g}: there hexafz's standard semantics give 1, the original "
                        "library 0 (its edges are strict)", t.span)


def check_source_syntax(source: SourceFile, tree: ast.FzFile) -> Iterator[Diagnostic]:
    """Syntax the original loader would have read differently; one note per kind and file."""
    text = source.text
    path = source.path
    lines = text.split("\n")
    found: dict[str, tuple[int, int, str]] = {}

    def note(kind: str, line: int, col: int, message: str) -> None:
        found.setdefault(kind, (line, col, message))

    for i, raw in enumerate(lines, start=1):
        line = raw.rstrip("\r")
        if raw.endswith("\r"):
            note("crlf", i, len(line) + 1, "CRLF line endings: the original loader kept the CR "
                 "in the last name, so look-ups failed")
        if "\t" in line:
            note("tab", i, line.index("\t") + 1, "a tab: the original loader split on spaces "
                 "only")
        stripped = line.lstrip(" \t")
        if stripped.startswith("#") and stripped is not line and len(stripped) < len(line):
            note("indented-comment", i, 1, "an indented comment: the original loader only "
                 "skipped lines whose first character is '#'")
        hash_at = line.find("#")
        if hash_at > 0 and line[:hash_at].strip():
            note("inline-comment", i, hash_at + 1, "an inline comment: the original loader "
                 "read it as part of the line")
        mixed = _MIXED_CASE_KEYWORD.search(line.split("#", 1)[0])
        if mixed and line.split("#", 1)[0].split()[1:2] and not re.match(r"\S+\s+\S+\s+[-+\d.]",
                                                                          line):
            note("keyword-case", i, mixed.start() + 1, f"keyword '{mixed.group(0)}': the "
                 "original loader knew only all-lowercase or all-uppercase keywords")
    if text and not text.endswith("\n"):
        last = len(lines)
        note("final-newline", last, len(lines[-1].rstrip("\r")) + 1, "no final newline: the "
             "original loader dropped the last character of the file")
    for line_no, col, message in found.values():
        yield Diagnostic("I503", message, Span(path, line_no, col, line_no, col + 1))

    for st in tree.statements:
        ext = _extension(st)
        if ext is not None:
            yield Diagnostic("I504", f"{ext}: a hexafz extension the original library cannot "
                             "read", st.span)
            break


def _extension(st: ast.Statement) -> str | None:
    if isinstance(st, ast.TermDef) and st.shape is not None and st.shape.text.lower() in SHAPE_ARITY:
        return f"the named shape '{st.shape.text}'"
    if isinstance(st, ast.Decl):
        return f"the declaration '{st.key.text}:'"
    if isinstance(st, ast.Section):
        return "a single-file controller section"
    if isinstance(st, ast.RuleDef):
        if st.weight is not None:
            return "a rule weight"
        if len(st.consequents) > 1:
            return None  # the original accepted several consequents
        if not isinstance(st.premise, ast.Premise | ast.AndExpr) or any(
            not isinstance(i, ast.Premise) for i in getattr(st.premise, "items", ())
        ):
            return "a nested premise (parentheses or 'or')"
    return None
