"""`hexafz check` as a function: load every controller a path names, check, filter, decide."""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from hexafz.checks import check
from hexafz.diagnostics import CODES, Diagnostic, Severity, did_you_mean
from hexafz.discover import ControllerFiles, files_for
from hexafz.loader import LoadResult, cycle_collector_paused, load_files, load_path
from hexafz.report import FORMATS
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


class LintConfigError(ValueError):
    """A mistake in ``[tool.hexafz]`` or in --select/--ignore: the CLI exits 2 with it."""


CONFIG_KEYS = ("select", "ignore", "strict", "format")


def code_prefixes(value: object, where: str = "--select/--ignore") -> tuple[str, ...]:
    """Code prefixes from "E1,W4" or ["E1", "W4"]; each must start at least one code."""
    if isinstance(value, str):
        items = [v.strip() for v in value.split(",")]
    elif isinstance(value, list) and all(isinstance(v, str) for v in value):
        items = [v.strip() for v in value]
    else:
        raise LintConfigError(f"{where}: expected code prefixes like \"E1,W4\" or a list of "
                              f"strings, got {value!r}")
    prefixes = tuple(v for v in items if v)
    for prefix in prefixes:
        if not any(code.startswith(prefix.upper()) for code in CODES):
            raise LintConfigError(f"{where}: {prefix!r} is the start of no diagnostic code "
                                  f"(hexafz check --list-codes)")
    return tuple(p.upper() for p in prefixes)


def find_config(start: Path | None = None) -> tuple[LintConfig, str | None]:
    """Defaults from ``[tool.hexafz]`` of the nearest pyproject.toml above ``start``; a
    mistake there raises LintConfigError naming file and key (a CI gate must not be switched
    by a typo without anyone noticing)."""
    here = (start or Path.cwd()).resolve()
    for d in (here, *here.parents):
        candidate = d / "pyproject.toml"
        if candidate.is_file():
            return _read_config(candidate), str(candidate)
    return LintConfig(), None


def _read_config(path: Path) -> LintConfig:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise LintConfigError(f"{path}: cannot read it: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise LintConfigError(f"{path}: not valid TOML: {exc}") from None
    tool = data.get("tool", {})
    section = tool.get("hexafz", {}) if isinstance(tool, dict) else {}
    if not isinstance(section, dict):
        raise LintConfigError(f"{path}: [tool.hexafz] must be a table")
    for key in section:
        if key not in CONFIG_KEYS:
            hint = did_you_mean(key, CONFIG_KEYS)
            raise LintConfigError(f"{path}: [tool.hexafz] {key}: unknown key"
                                  + (f" ({hint})" if hint else "")
                                  + f"; known: {', '.join(CONFIG_KEYS)}")
    strict = section.get("strict", False)
    if not isinstance(strict, bool):
        raise LintConfigError(f"{path}: [tool.hexafz] strict: expected true or false, "
                              f"got {strict!r}")
    fmt = section.get("format", "text")
    if fmt not in FORMATS:
        raise LintConfigError(f"{path}: [tool.hexafz] format: {fmt!r} is not one of "
                              f"{', '.join(FORMATS)}")
    return LintConfig(
        select=code_prefixes(section.get("select", []), f"{path}: [tool.hexafz] select"),
        ignore=code_prefixes(section.get("ignore", []), f"{path}: [tool.hexafz] ignore"),
        strict=strict, format=str(fmt))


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
    seen: set[ControllerFiles] = set()  # its _i_, _o_ and _r_ files all name one controller
    for path in paths:
        if inputs is not None or outputs is not None:
            results = [load_files(files_for(path, inputs, outputs))]
        elif not Path(path).exists():
            results = [LoadResult(files_for(path), None, [
                Diagnostic("E001", "no such file or directory", Span.whole_file(path))])]
        else:
            results = load_path(path)
        for r in results:
            if r.files in seen:
                continue
            seen.add(r.files)
            run.results.append(r)
            run.sources.update(r.sources)
            run.diagnostics.extend(
                d for d in check(r) if d.info.io or selected(d.code, select, ignore))
    # a file shared by two controllers (an inputs file reused) reports once
    run.diagnostics = sorted(dict.fromkeys(run.diagnostics), key=lambda d: d.sort_key)
    return run
