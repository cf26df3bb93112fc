"""The lint families. Each check is a function from the model (or a source) to diagnostics."""

from __future__ import annotations

from hexafz.checks import coverage, legacy, rulebase
from hexafz.checks.suppress import Suppressions
from hexafz.diagnostics import Diagnostic
from hexafz.loader import LoadResult, cycle_collector_paused

MODEL_CHECKS = (
    rulebase.check_use,
    rulebase.check_duplicates,
    rulebase.check_table,
    coverage.check_variable_gaps,
    coverage.check_rule_gaps,
    legacy.check_strict_edges,
)


def check(result: LoadResult) -> list[Diagnostic]:
    """Every diagnostic for one loaded controller, suppressions applied, sorted by place."""
    with cycle_collector_paused():
        return _check(result)


def _check(result: LoadResult) -> list[Diagnostic]:
    found = list(result.diagnostics)
    for path, source in result.sources.items():
        tree = result.trees.get(path)
        if tree is not None:
            found.extend(legacy.check_source_syntax(source, tree))
    if result.controller is not None:
        for fn in MODEL_CHECKS:
            found.extend(fn(result.controller))
    suppressions = Suppressions()
    for source in result.sources.values():
        suppressions.add_source(source)
    kept = suppressions.apply(found)
    kept.sort(key=lambda d: d.sort_key)
    return kept
