"""Diagnostic formatters: text (with the source line and a caret), json, sarif 2.1.0, github."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

from hexafz import __version__
from hexafz.diagnostics import CODES, Diagnostic, Severity
from hexafz.source import SourceFile

FORMATS = ("text", "json", "sarif", "github")


def format_text(diagnostics: Sequence[Diagnostic], sources: Mapping[str, SourceFile]) -> str:
    out: list[str] = []
    for d in diagnostics:
        out.append(str(d))
        source = sources.get(d.span.file)
        if source is not None and d.span.line >= 1:
            snippet = source.snippet(d.span)
            if snippet:
                out.extend("    " + s for s in snippet.split("\n"))
        if d.hint:
            out.append(f"    hint: {d.hint}")
        for r in d.related:
            out.append(f"    {r.span}: note: {r.message}")
    return "\n".join(out) + ("\n" if out else "")


def _as_dict(d: Diagnostic) -> dict[str, object]:
    s = d.span
    return {
        "code": d.code,
        "name": d.info.name,
        "severity": d.severity.value,
        "message": d.message,
        "file": s.file,
        "line": s.line,
        "column": s.column,
        "end_line": s.end_line,
        "end_column": s.end_column,
        "hint": d.hint,
        "related": [
            {"file": r.span.file, "line": r.span.line, "column": r.span.column,
             "message": r.message}
            for r in d.related
        ],
    }


def format_json(diagnostics: Sequence[Diagnostic]) -> str:
    return json.dumps({"version": __version__, "diagnostics": [_as_dict(d) for d in diagnostics]},
                      indent=2) + "\n"


_SARIF_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}


def _uri(path: str) -> str:
    p = Path(path)
    try:
        return p.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return p.resolve().as_uri()


def _location(file: str, line: int, column: int, end_line: int, end_column: int) -> dict[str, object]:
    return {"physicalLocation": {
        "artifactLocation": {"uri": _uri(file)},
        "region": {"startLine": max(1, line), "startColumn": max(1, column),
                   "endLine": max(1, end_line), "endColumn": max(1, end_column)},
    }}


def format_sarif(diagnostics: Sequence[Diagnostic]) -> str:
    used = sorted({d.code for d in diagnostics})
    rules = [
        {"id": c, "name": CODES[c].name, "shortDescription": {"text": CODES[c].summary},
         "defaultConfiguration": {"level": _SARIF_LEVEL[CODES[c].severity]}}
        for c in used
    ]
    results = []
    for d in diagnostics:
        s = d.span
        text = d.message + (f" ({d.hint})" if d.hint else "")
        result: dict[str, object] = {
            "ruleId": d.code,
            "ruleIndex": used.index(d.code),
            "level": _SARIF_LEVEL[d.severity],
            "message": {"text": text},
            "locations": [_location(s.file, s.line, s.column, s.end_line, s.end_column)],
        }
        if d.related:
            result["relatedLocations"] = [
                {"id": i, "message": {"text": r.message},
                 **_location(r.span.file, r.span.line, r.span.column, r.span.end_line,
                             r.span.end_column)}
                for i, r in enumerate(d.related)
            ]
        results.append(result)
    doc = {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "hexafz", "version": __version__,
                                "informationUri": "https://github.com/hexafz/hexafz",
                                "rules": rules}},
            "results": results,
        }],
    }
    return json.dumps(doc, indent=2) + "\n"


def _gh_escape(text: str, prop: bool = False) -> str:
    text = text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    if prop:
        text = text.replace(":", "%3A").replace(",", "%2C")
    return text


def format_github(diagnostics: Sequence[Diagnostic]) -> str:
    level = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "notice"}
    out = []
    for d in diagnostics:
        s = d.span
        msg = d.message + (f" ({d.hint})" if d.hint else "")
        out.append(
            f"::{level[d.severity]} file={_gh_escape(s.file, True)},line={s.line},"
            f"col={s.column},endLine={s.end_line},endColumn={s.end_column},"
            f"title={_gh_escape(d.code + ' ' + d.info.name, True)}::{_gh_escape(msg)}"
        )
    return "\n".join(out) + ("\n" if out else "")


def render(fmt: str, diagnostics: Sequence[Diagnostic], sources: Mapping[str, SourceFile]) -> str:
    if fmt == "text":
        return format_text(diagnostics, sources)
    if fmt == "json":
        return format_json(diagnostics)
    if fmt == "sarif":
        return format_sarif(diagnostics)
    if fmt == "github":
        return format_github(diagnostics)
    raise ValueError(f"unknown format {fmt!r}")


def list_codes() -> str:
    """The registry as a table: ``hexafz check --list-codes``."""
    lines = [f"{'code':<6} {'severity':<8} {'name':<27} summary"]
    for c in CODES.values():
        lines.append(f"{c.code:<6} {c.severity.value:<8} {c.name:<27} {c.summary}")
    return "\n".join(lines) + "\n"
