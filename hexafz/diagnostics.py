"""Diagnostics as values, and the one registry of their codes.

A diagnostic is (code, severity, message, span) plus an optional hint and related locations.
Codes are stable: the letter is the default severity (E error, W warning, I info), the first
digit the family:

- ``E0xx`` files and I/O (exit code 2: the input could not be read at all)
- ``E1xx`` syntax and statement shape
- ``E2xx``/``W2xx`` names
- ``E3xx``/``W3xx`` membership sets
- ``E4xx``/``W4xx`` the rule base: use, duplicates, contradictions, completeness, coverage
- ``I5xx`` where the meaning differs from the original hexaplus_tutorial library
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import Enum

from hexafz.source import Span


class Severity(Enum):
    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True)
class CodeInfo:
    code: str
    name: str
    severity: Severity
    summary: str
    #: I/O trouble: exit code 2 rather than 1
    io: bool = False


def _code(code: str, name: str, summary: str, io: bool = False) -> CodeInfo:
    severity = {"E": Severity.ERROR, "W": Severity.WARNING, "I": Severity.INFO}[code[0]]
    return CodeInfo(code, name, severity, summary, io)


CODES: dict[str, CodeInfo] = {
    c.code: c
    for c in (
        # files
        _code("E001", "unreadable-file", "A file is missing, unreadable or a directory.", io=True),
        _code("E002", "not-text", "A file is binary or not UTF-8 text.", io=True),
        _code("E003", "file-too-large", "A file is larger than hexafz accepts.", io=True),
        _code("E004", "no-controllers", "A directory holds no controller files.", io=True),
        _code("E005", "missing-sibling", "A rule file's _i_ or _o_ sibling is missing.", io=True),
        _code("E006", "empty-controller", "A controller has no inputs, outputs or rules."),
        _code("E007", "bad-suppression", "A suppression comment names no valid codes."),
        # syntax
        _code("E100", "syntax-error", "A line does not follow the .fz grammar."),
        _code("E101", "unexpected-character", "A character that no token of .fz starts with."),
        _code("E102", "misplaced-statement", "A statement in a file or section not meant for it."),
        _code("E110", "wrong-arity", "A membership shape has the wrong number of parameters."),
        _code("E111", "unknown-shape", "A membership shape name hexafz does not know."),
        _code("E112", "unknown-setting", "A controller setting or declaration key is unknown."),
        _code("E113", "bad-setting-value", "A setting or declaration has an invalid value."),
        _code("E114", "non-finite-number", "A number is infinite or NaN."),
        # names
        _code("E200", "undefined-variable", "A rule names a variable that is not defined."),
        _code("E201", "undefined-term", "A rule names a term its variable does not have."),
        _code("E202", "duplicate-variable", "A variable is defined twice."),
        _code("E203", "duplicate-term", "A variable defines the same term twice."),
        _code("W204", "duplicate-rule-name", "Two rules share a name."),
        _code("W205", "split-variable", "A variable's lines are split into two runs."),
        _code("E206", "output-as-premise", "An output variable is used in a rule's premise."),
        _code("E207", "input-as-consequent", "An input variable is used as a consequent."),
        _code("E208", "declared-unknown-variable", "A declaration names an unknown variable."),
        # sets
        _code("E300", "unordered-parameters", "Set parameters are out of order (a <= b <= c <= d)."),
        _code("E301", "zero-width-set", "A set has zero width, so it is never active."),
        _code("W302", "set-outside-universe", "A set lies partly outside its declared universe."),
        _code("E303", "output-set-no-area", "A Mamdani output set has no area to defuzzify."),
        _code("E304", "bad-shape-parameter", "A shape parameter is invalid (e.g. sigma <= 0)."),
        _code("E305", "bad-universe", "A declared universe is empty or reversed."),
        # rule base
        _code("W400", "unused-input", "No rule uses an input variable."),
        _code("W401", "unused-input-term", "No rule uses an input term."),
        _code("W402", "unproduced-output-term", "No rule produces an output term."),
        _code("W403", "duplicate-rule", "Two rules say the same thing."),
        _code("E404", "contradictory-rules", "Rules with the same premises conclude differently."),
        _code("W405", "incomplete-rule-table", "Combinations of input terms that no rule covers."),
        _code("W406", "variable-coverage-gap", "An input interval where no set is active."),
        _code("W407", "no-rule-fires", "An input region where no rule fires."),
        _code("E408", "bad-rule-weight", "A rule weight outside [0, 1]."),
        _code("W409", "unproduced-output", "No rule produces an output variable."),
        _code("E410", "sugeno-arity", "A linear consequent's coefficient count is wrong."),
        # legacy differences
        _code("I500", "legacy-or", "'or' here: the original library evaluated it as 'and'."),
        _code("I501", "legacy-not", "'not' here: the original library could not parse it."),
        _code("I502", "legacy-strict-edge", "A vertical edge the original library read as 0."),
        _code("I503", "legacy-syntax", "Syntax the original loader read differently."),
        _code("I504", "legacy-extension", "A hexafz extension the original library lacks."),
    )
}


@dataclass(frozen=True)
class Related:
    span: Span
    message: str


@dataclass(frozen=True)
class Diagnostic:
    code: str
    message: str
    span: Span
    hint: str | None = None
    related: tuple[Related, ...] = field(default=())
    severity_override: Severity | None = None

    def __post_init__(self) -> None:
        if self.code not in CODES:
            raise ValueError(f"unregistered diagnostic code {self.code!r}")

    @property
    def info(self) -> CodeInfo:
        return CODES[self.code]

    @property
    def severity(self) -> Severity:
        return self.severity_override or CODES[self.code].severity

    @property
    def sort_key(self) -> tuple[str, int, int, str]:
        # by position and code, never by message text (yamllint's habit)
        return (self.span.file, self.span.line, self.span.column, self.code)

    def __str__(self) -> str:
        return f"{self.span}: {self.code} {self.severity.value}: {self.message}"


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A hint naming the closest candidate, or None when nothing is close."""
    import difflib

    pool = list(dict.fromkeys(candidates))
    matches = difflib.get_close_matches(name, pool, n=1, cutoff=0.6)
    if not matches:
        lowered = {c.lower(): c for c in pool}
        if name.lower() in lowered:
            matches = [lowered[name.lower()]]
    return f"did you mean '{matches[0]}'?" if matches else None


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.severity is Severity.ERROR for d in diagnostics)
