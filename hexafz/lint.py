"""`hexafz check` as a function: load every controller a path names, check, filter, decide."""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from hexafz.checks import check
from hexafz.diagnostics import Diagnostic, Severity
from hexafz.discover import files_for
from hexafz.loader import LoadResult, cycle_collector_paused, load_files, load_path
from hexafz.source import SourceFile, Span


@dataclass(frozen=True)
class LintConfig:
    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    strict: bool = False
    format: str = "text"


@dataclass
class LintRun:
    diagnostics: list[Diagnostic]
    sources: dict[str, SourceFile] = field(default_factory=dict)
    results: list[LoadResult] = field(default_factory=list)

    def exit_code(self, strict: bool) -> int:
        if any(d.info.io for d in self.diagnostics):
            return 2
        if any(d.severity is Severity.ERROR for d in self.diagnostics):
            return 1
        if strict and any(d.severity is Severity.WARNING for d in self.diagnostics):
            return 1
        return 0


def _codes(value: object) -> tuple[str, ...]:
    if isinstance(value, str):
        return tuple(v.strip() for v in value.split(",") if v.strip())
    if isinstance(value, list):
        return tuple(str(v).strip() for v in value)
    return ()


def find_config(start: Path | None = None) -> tuple[LintConfig, str | None]:
    """Defaults from ``[tool.hexafz]`` of the nearest pyproject.toml above ``start``."""
    here = (start or Path.cwd()).resolve()
    for d in (here, *here.parents):
        candidate = d / "pyproject.toml"
        if candidate.is_file():
            try:
                data = tomllib.loads(candidate.read_text(encoding="utf-8"))
            except (OSError, tomllib.TOMLDecodeError, UnicodeDecodeError):
                return LintConfig(), None
            section = data.get("tool", {}).get("hexafz", {})
            if not isinstance(section, dict):
                return LintConfig(), str(candidate)
            return LintConfig(
                select=_codes(section.get("select")),
                ignore=_codes(section.get("ignore")),
                strict=bool(section.get("strict", False)),
                format=str(section.get("format", "text")),
            ), str(candidate)
    return LintConfig(), None


#: portability notes (reading a file with the original C++ loader): only when selected
OPT_IN = frozenset({"I503", "I504"})


def selected(code: str, select: Sequence[str], ignore: Sequence[str]) -> bool:
    chosen = any(code.startswith(p) for p in select)
    if (select or code in OPT_IN) and not chosen:
        return False
    return not any(code.startswith(p) for p in ignore)


def lint(paths: Sequence[str], *, inputs: str | None = None, outputs: str | None = None,
         select: Sequence[str] = (), ignore: Sequence[str] = ()) -> LintRun:
    """Load and check every controller the paths name (the cycle collector paused, as in
    ``hexafz.loader.load_files``)."""
    with cycle_collector_paused():
        return _lint(paths, inputs, outputs, select, ignore)


def _lint(paths: Sequence[str], inputs: str | None, outputs: str | None,
          select: Sequence[str], ignore: Sequence[str]) -> LintRun:
    run = LintRun([])
    for path in paths:
        if inputs is not None or outputs is not None:
            results = [load_files(files_for(path, inputs, outputs))]
        elif not Path(path).exists():
            results = [LoadResult(files_for(path), None, [
                Diagnostic("E001", "no such file or directory", Span.whole_file(path))])]
        else:
            results = load_path(path)
        for r in results:
            run.results.append(r)
            run.sources.update(r.sources)
            run.diagnostics.extend(
                d for d in check(r) if d.info.io or selected(d.code, select, ignore))
    # a file shared by two controllers (an inputs file reused) reports once
    run.diagnostics = sorted(dict.fromkeys(run.diagnostics), key=lambda d: d.sort_key)
    return run
