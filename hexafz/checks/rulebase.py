"""Rule-base checks on the built model: what is unused, repeated, contradictory or missing."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from hexafz import model as m
from hexafz.diagnostics import Diagnostic, Related

#: the rule table is enumerated only up to this many combinations of input terms
MAX_TABLE_CELLS = 200_000
#: missing combinations named in one diagnostic
MAX_LISTED = 8


def check_use(c: m.Controller) -> Iterator[Diagnostic]:
    used_inputs: set[int] = set()
    used_terms: set[tuple[int, int]] = set()
    for rule in c.rules:
        for p in premises(rule.premise):
            used_inputs.add(p.variable)
            used_terms.add((p.variable, p.term))
    for vi, var in enumerate(c.inputs):
        if vi not in used_inputs:
            yield Diagnostic("W400", f"no rule uses input variable '{var.name}'", var.span,
                             "remove it or write rules that test it")
            continue
        for ti, term in enumerate(var.terms):
            if (vi, ti) not in used_terms:
                yield Diagnostic("W401", f"no rule uses term '{term.name}' of '{var.name}'",
                                 term.span)
    produced: dict[int, set[int]] = {}
    for rule in c.rules:
        for q in rule.consequents:
            produced.setdefault(q.variable, set()).add(q.term)
    for oi, var in enumerate(c.outputs):
        if oi not in produced:
            yield Diagnostic("W409", f"no rule produces output '{var.name}': it always takes "
                             f"its default {c.output_default(oi):g}", var.span)
            continue
        for ti, term in enumerate(var.terms):
            if ti not in produced[oi]:
                yield Diagnostic("W402", f"no rule produces term '{term.name}' of '{var.name}'",
                                 term.span)


def premises(e: m.Expr) -> list[m.Is]:
    if isinstance(e, m.Is):
        return [e]
    return [p for item in e.items for p in premises(item)]


def _canonical(e: m.Expr) -> object:
    """A form in which premises that only differ in order compare equal."""
    if isinstance(e, m.Is):
        return ("is", e.variable, e.term, e.negated)
    items = frozenset(_canonical(i) for i in e.items)
    if len(items) == 1:
        return next(iter(items))
    return ("and" if isinstance(e, m.And) else "or", items)


def check_duplicates(c: m.Controller) -> Iterator[Diagnostic]:
    by_premise: dict[object, list[m.Rule]] = {}
    for rule in c.rules:
        by_premise.setdefault(_canonical(rule.premise), []).append(rule)
    for rules in by_premise.values():
        first = rules[0]
        for other in rules[1:]:
            same = {(q.variable, q.term, q.negated) for q in first.consequents} == {
                (q.variable, q.term, q.negated) for q in other.consequents
            }
            if same:
                yield Diagnostic("W403", f"rule '{other.name}' repeats rule '{first.name}'",
                                 other.span, related=(Related(first.span, "the same rule"),))
                continue
            for q in other.consequents:
                for p in first.consequents:
                    if p.variable == q.variable and (p.term, p.negated) != (q.term, q.negated):
                        out = c.outputs[q.variable]
                        yield Diagnostic(
                            "E404",
                            f"rule '{other.name}' gives {out.name} is {out.terms[q.term].name} "
                            f"where rule '{first.name}' with the same premises gives "
                            f"{out.terms[p.term].name}",
                            other.span,
                            "keep one of them, or give them different premises",
                            (Related(first.span, "the other rule"),),
                        )


def _boolean(e: m.Expr, grids: list[np.ndarray]) -> np.ndarray:
    """Where the premise is true, over the grid of term combinations (crisp truth)."""
    if isinstance(e, m.Is):
        hit: np.ndarray = grids[e.variable] == e.term
        return ~hit if e.negated else hit
    parts = [_boolean(i, grids) for i in e.items]
    out = parts[0]
    for p in parts[1:]:
        out = (out & p) if isinstance(e, m.And) else (out | p)
    return out


def conjunction_table(c: m.Controller) -> tuple[np.ndarray, list[m.Rule]]:
    """The rule table of the plain rules, and the other rules.

    A plain rule's premise is ``v1 is A and v2 is B ...`` (no negation, each input at most
    once): it covers one cell of the term table per combination of the inputs it leaves out.
    Every other rule (``or``, ``not``, an input tested twice) is returned for evaluation on
    its own. Rules of weight 0 never fire and appear in neither.
    """
    sizes = [len(v.terms) for v in c.inputs]
    table = np.zeros(sizes, dtype=bool)
    others: list[m.Rule] = []
    for rule in c.rules:
        if rule.weight <= 0:
            continue
        e = rule.premise
        leaves = [e] if isinstance(e, m.Is) else list(e.items) if isinstance(e, m.And) else []
        index: list[int | slice] = [slice(None)] * len(sizes)
        plain = bool(leaves)
        for leaf in leaves:
            if (not isinstance(leaf, m.Is) or leaf.negated
                    or index[leaf.variable] != slice(None)):
                plain = False
                break
            index[leaf.variable] = leaf.term
        if plain:
            table[tuple(index)] = True
        else:
            others.append(rule)
    return table, others


def check_table(c: m.Controller) -> Iterator[Diagnostic]:
    """Combinations of one term per input that no rule's premise covers."""
    sizes = [len(v.terms) for v in c.inputs]
    cells = int(np.prod(sizes))
    if not c.rules or cells > MAX_TABLE_CELLS:
        return
    covered, others = conjunction_table(c)
    if others:
        grids = list(np.meshgrid(*[np.arange(s) for s in sizes], indexing="ij"))
        for rule in others:
            covered |= _boolean(rule.premise, grids)
    missing = np.argwhere(~covered)
    if len(missing) == 0:
        return
    listed = [
        "(" + ", ".join(f"{c.inputs[v].name} is {c.inputs[v].terms[t].name}"
                        for v, t in enumerate(combo)) + ")"
        for combo in missing[:MAX_LISTED]
    ]
    more = f" and {len(missing) - MAX_LISTED} more" if len(missing) > MAX_LISTED else ""
    span = c.rules[-1].span
    yield Diagnostic(
        "W405",
        f"the rule table is incomplete: {len(missing)} of {cells} combinations have no rule: "
        + ", ".join(listed) + more,
        span,
        "where only those sets are active no rule fires (see W407)",
    )
