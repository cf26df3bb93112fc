"""Hypothesis strategies: random (valid) controllers for the engine and compiler tests."""

from __future__ import annotations

from hexafz.model import And, Consequent, Controller, Expr, Is, Or, Rule, Settings, Shape, Term, Variable
from hexafz.source import Span
from hypothesis import strategies as st

SPAN = Span("<gen>", 1, 1, 1, 2)


@st.composite
def shapes(draw: st.DrawFn, lo: float, hi: float, output: bool) -> Shape:
    kinds = ["trapezoid", "triangle"] if output else [
        "trapezoid", "triangle", "shoulder_left", "shoulder_right"]
    k = draw(st.sampled_from(kinds))
    n = {"trapezoid": 4, "triangle": 3, "shoulder_left": 2, "shoulder_right": 2}[k]
    # integers on a 1/8 grid: exact coincidences (vertical edges, shared breakpoints) happen
    pts = sorted(draw(st.lists(st.integers(0, 80), min_size=n, max_size=n)))
    vals = [lo + (hi - lo) * p / 80 for p in pts]
    if k in ("trapezoid", "triangle") and vals[-1] == vals[0]:
        vals[-1] = vals[0] + (hi - lo) / 80
    if k.startswith("shoulder") and vals[1] == vals[0]:
        vals[1] = vals[0] + (hi - lo) / 80
    return Shape(k, tuple(vals))


@st.composite
def variables(draw: st.DrawFn, name: str, output: bool) -> Variable:
    lo = draw(st.sampled_from([-1.0, 0.0, -10.0]))
    hi = lo + draw(st.sampled_from([1.0, 2.0, 20.0]))
    n = draw(st.integers(2, 4))
    terms = tuple(Term(f"T{i}", draw(shapes(lo, hi, output)), SPAN) for i in range(n))
    if output:
        lo = min(lo, *(t.shape.params[0] for t in terms))
        hi = max(hi, *(t.shape.params[-1] for t in terms))
    return Variable(name, terms, (lo, hi), True, SPAN)


@st.composite
def premises(draw: st.DrawFn, inputs: tuple[Variable, ...], depth: int = 0) -> Expr:
    if depth >= 1 or draw(st.booleans()):
        v = draw(st.integers(0, len(inputs) - 1))
        t = draw(st.integers(0, len(inputs[v].terms) - 1))
        return Is(v, t, draw(st.booleans()) and draw(st.booleans()), SPAN)
    items = tuple(draw(st.lists(premises(inputs, depth + 1), min_size=2, max_size=3)))
    return And(items, SPAN) if draw(st.booleans()) else Or(items, SPAN)


@st.composite
def controllers(draw: st.DrawFn, n_inputs: int | None = None,
                defuzzifiers: tuple[str, ...] = ("centroid",),
                negated_consequents: bool = True) -> Controller:
    n_in = n_inputs or draw(st.integers(1, 3))
    inputs = tuple(draw(variables(f"in{i}", False)) for i in range(n_in))
    outputs = (draw(variables("out", True)),)
    rules = []
    for r in range(draw(st.integers(1, 8))):
        cons = Consequent(0, draw(st.integers(0, len(outputs[0].terms) - 1)),
                          negated_consequents and draw(st.booleans()) and draw(st.booleans()),
                          SPAN)
        w = draw(st.sampled_from([1.0, 1.0, 0.5, 0.25]))
        rules.append(Rule(f"r{r}", draw(premises(inputs)), (cons,), w, SPAN))
    settings = Settings(
        and_op=draw(st.sampled_from(["min", "prod"])),
        or_op=draw(st.sampled_from(["max", "probor"])),
        implication=draw(st.sampled_from(["min", "prod"])),
        aggregation=draw(st.sampled_from(["max", "sum"])),
        defuzzifier=draw(st.sampled_from(defuzzifiers)),
        default=draw(st.sampled_from([0.0, -1.0])),
    )
    return Controller("gen", inputs, outputs, tuple(rules), settings)
