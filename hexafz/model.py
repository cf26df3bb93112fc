"""The checked controller model: what the inference engine and the compiler consume.

The model is built from the AST once the checks have passed (``hexafz.loader``). Names are
resolved to indices here, so the numeric stages never look anything up by string. Spans are
kept so that runtime findings (a rule that never fires, say) can point back at the source.

Membership shapes and their parameters (all numbers in the variable's own unit):

=============  ===================  =================================================
kind           params               membership
=============  ===================  =================================================
trapezoid      a, b, c, d           0 at a, rises to 1 at b, 1 until c, 0 at d
triangle       a, b, c              a trapezoid with b == c
shoulder_left  a, b                 1 up to a, falls to 0 at b (open to -inf)
shoulder_right a, b                 0 up to a, rises to 1 at b (open to +inf)
singleton      x                    1 at x only (a spike; outputs only)
rectangle      a, b                 1 on [a, b]
gaussian       mean, sigma          exp(-((x-mean)/sigma)^2 / 2)
bell           width, slope, center 1 / (1 + |(x-center)/width|^(2 slope))
sigmoid        slope, center        1 / (1 + exp(-slope (x-center)))
constant       value                Takagi-Sugeno consequent z = value
linear         c1 .. cn, c0         Takagi-Sugeno consequent z = sum(ci xi) + c0
=============  ===================  =================================================

A legacy line ``var TERM a b c d`` is a ``trapezoid`` (a triangle when b == c).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from hexafz.source import Span

#: shape kind -> number of parameters (None: variable, the Sugeno ``linear`` kind)
SHAPE_ARITY: dict[str, int | None] = {
    "trapezoid": 4,
    "triangle": 3,
    "shoulder_left": 2,
    "shoulder_right": 2,
    "singleton": 1,
    "rectangle": 2,
    "gaussian": 2,
    "bell": 3,
    "sigmoid": 2,
    "constant": 1,
    "linear": None,
}

#: shapes made of straight segments, for which the exact (analytic) centroid applies
PIECEWISE_LINEAR = frozenset(
    {"trapezoid", "triangle", "shoulder_left", "shoulder_right", "singleton", "rectangle"}
)

#: Takagi-Sugeno consequents: not membership functions but output formulas
SUGENO_KINDS = frozenset({"constant", "linear"})


class Semantics(Enum):
    """Which inference the numbers follow."""

    STANDARD = "standard"  # Mamdani / Takagi-Sugeno as fuzzylite and MATLAB define them
    LEGACY = "legacy"  # the original hexaplus_tutorial C++ library, quirks included


@dataclass(frozen=True)
class Shape:
    kind: str
    params: tuple[float, ...]

    def support(self) -> tuple[float, float]:
        """The interval where membership is non-zero (may be infinite)."""
        p = self.params
        k = self.kind
        if k == "trapezoid":
            return (p[0], p[3])
        if k == "triangle":
            return (p[0], p[2])
        if k == "shoulder_left":
            return (float("-inf"), p[1])
        if k == "shoulder_right":
            return (p[0], float("inf"))
        if k in ("singleton", "constant"):
            return (p[0], p[0])
        if k == "rectangle":
            return (p[0], p[1])
        return (float("-inf"), float("inf"))

    def breakpoints(self) -> tuple[float, ...]:
        """Abscissae where the membership function has a kink (for grids and integration)."""
        k = self.kind
        if k in PIECEWISE_LINEAR:
            return tuple(self.params)
        if k == "gaussian":
            return (self.params[0],)
        if k == "bell":
            return (self.params[2],)
        if k == "sigmoid":
            return (self.params[1],)
        return ()


@dataclass(frozen=True)
class Term:
    name: str
    shape: Shape
    span: Span


@dataclass(frozen=True)
class Variable:
    name: str
    terms: tuple[Term, ...]
    #: declared universe (lo, hi); when absent, derived from the finite breakpoints
    universe: tuple[float, float]
    universe_declared: bool
    span: Span
    unit: str = ""
    #: output only: the value when no rule fires (None: not declared, see Settings)
    default: float | None = None

    def term_index(self, name: str) -> int:
        for i, t in enumerate(self.terms):
            if t.name == name:
                return i
        raise KeyError(name)


# Premise expressions, with names resolved to (variable index, term index).
@dataclass(frozen=True)
class Is:
    variable: int
    term: int
    negated: bool
    span: Span


@dataclass(frozen=True)
class And:
    items: tuple[Expr, ...]
    span: Span


@dataclass(frozen=True)
class Or:
    items: tuple[Expr, ...]
    span: Span


Expr = Is | And | Or


@dataclass(frozen=True)
class Consequent:
    variable: int  # index into Controller.outputs
    term: int
    negated: bool
    span: Span


@dataclass(frozen=True)
class Rule:
    name: str
    premise: Expr
    consequents: tuple[Consequent, ...]
    weight: float
    span: Span


@dataclass(frozen=True)
class Settings:
    """Per-controller operators. Defaults are fuzzylite's/MATLAB's Mamdani defaults."""

    kind: str = "mamdani"  # mamdani | sugeno
    and_op: str = "min"  # min | prod
    or_op: str = "max"  # max | probor
    implication: str = "min"  # min | prod
    aggregation: str = "max"  # max | sum
    defuzzifier: str = "centroid"  # centroid | bisector | som | mom | lom | wavg
    #: output value when no rule fires, for outputs that declare none; NaN: "undefined"
    default: float = 0.0


AND_OPS = ("min", "prod")
OR_OPS = ("max", "probor")
IMPLICATIONS = ("min", "prod")
AGGREGATIONS = ("max", "sum")
DEFUZZIFIERS = ("centroid", "bisector", "som", "mom", "lom", "wavg")
KINDS = ("mamdani", "sugeno")


@dataclass(frozen=True)
class Controller:
    name: str
    inputs: tuple[Variable, ...]
    outputs: tuple[Variable, ...]
    rules: tuple[Rule, ...]
    settings: Settings = field(default_factory=Settings)
    #: paths of the files it came from
    sources: tuple[str, ...] = ()

    def input_index(self, name: str) -> int:
        for i, v in enumerate(self.inputs):
            if v.name == name:
                return i
        raise KeyError(name)

    def output_default(self, index: int) -> float:
        """The value output ``index`` takes when no rule fires."""
        declared = self.outputs[index].default
        return self.settings.default if declared is None else declared
