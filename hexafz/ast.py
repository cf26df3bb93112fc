"""The .fz abstract syntax tree: typed, frozen, every node with its span.

The tree says what was written, not what it means: a ``TermDef`` keeps the shape name and the
numbers as text so that the checks can quote them; ``hexafz.loader`` gives them meaning.
"""

from __future__ import annotations

from dataclasses import dataclass

from hexafz.source import Span


@dataclass(frozen=True)
class Name:
    text: str
    span: Span


@dataclass(frozen=True)
class Number:
    value: float
    text: str
    span: Span


@dataclass(frozen=True)
class String:
    text: str  # without the quotes
    span: Span


@dataclass(frozen=True)
class TermDef:
    """``variable TERM [shape] p1 p2 ...``"""

    variable: Name
    term: Name
    shape: Name | None
    params: tuple[Number, ...]
    span: Span


@dataclass(frozen=True)
class Decl:
    """``key: value ...``: a variable declaration or a controller setting."""

    key: Name
    values: tuple[Name | Number | String, ...]
    span: Span


@dataclass(frozen=True)
class Premise:
    variable: Name
    term: Name
    negated: bool
    span: Span


@dataclass(frozen=True)
class AndExpr:
    items: tuple[Expr, ...]
    span: Span


@dataclass(frozen=True)
class OrExpr:
    items: tuple[Expr, ...]
    span: Span


Expr = Premise | AndExpr | OrExpr


@dataclass(frozen=True)
class ConsequentDef:
    variable: Name
    term: Name
    negated: bool
    span: Span


@dataclass(frozen=True)
class RuleDef:
    name: Name
    premise: Expr
    consequents: tuple[ConsequentDef, ...]
    weight: Number | None
    span: Span


@dataclass(frozen=True)
class Section:
    name: Name
    span: Span


Statement = TermDef | Decl | RuleDef | Section


@dataclass(frozen=True)
class FzFile:
    path: str
    statements: tuple[Statement, ...]


def premises(expr: Expr) -> list[Premise]:
    """Every premise of an expression, left to right."""
    if isinstance(expr, Premise):
        return [expr]
    out: list[Premise] = []
    for item in expr.items:
        out.extend(premises(item))
    return out
