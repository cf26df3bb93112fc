"""pyfuzzylite (GPL, test-only) as the reference for the standard semantics.

Builds a fuzzylite Engine from a hexafz Controller. Imported only by tests and the benchmark.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hexafz.model import And, Controller, Expr, Is, Or, Shape


def _term(fl: Any, name: str, s: Shape) -> Any:
    p = s.params
    k = s.kind
    if k == "trapezoid":
        return fl.Trapezoid(name, *p)
    if k == "triangle":
        return fl.Triangle(name, *p)
    if k == "rectangle":
        return fl.Rectangle(name, *p)
    if k == "shoulder_left":
        return fl.Trapezoid(name, -np.inf, -np.inf, p[0], p[1])
    if k == "shoulder_right":
        return fl.Trapezoid(name, p[0], p[1], np.inf, np.inf)
    if k == "gaussian":
        return fl.Gaussian(name, p[0], p[1])
    if k == "bell":
        return fl.Bell(name, p[2], p[0], p[1])
    if k == "sigmoid":
        return fl.Sigmoid(name, p[1], p[0])
    if k == "constant":
        return fl.Constant(name, p[0])
    raise ValueError(k)


def _text(ctrl: Controller, e: Expr) -> str:
    if isinstance(e, Is):
        v = ctrl.inputs[e.variable]
        return f"{v.name} is {'not ' if e.negated else ''}{v.terms[e.term].name}"
    op = " and " if isinstance(e, And) else " or "
    assert isinstance(e, And | Or)
    return "(" + op.join(_text(ctrl, it) for it in e.items) + ")"


def engine(ctrl: Controller, resolution: int = 1000) -> Any:
    import fuzzylite as fl

    st = ctrl.settings
    defuzz = {
        "centroid": lambda: fl.Centroid(resolution),
        "bisector": lambda: fl.Bisector(resolution),
        "som": lambda: fl.SmallestOfMaximum(resolution),
        "mom": lambda: fl.MeanOfMaximum(resolution),
        "lom": lambda: fl.LargestOfMaximum(resolution),
        "wavg": lambda: fl.WeightedAverage(),
    }[st.defuzzifier]
    agg = fl.Maximum() if st.aggregation == "max" else fl.UnboundedSum()
    eng = fl.Engine(ctrl.name)
    for v in ctrl.inputs:
        eng.input_variables.append(fl.InputVariable(
            v.name, minimum=v.universe[0], maximum=v.universe[1],
            terms=[_term(fl, t.name, t.shape) for t in v.terms]))
    for i, v in enumerate(ctrl.outputs):
        out = fl.OutputVariable(
            v.name, minimum=v.universe[0], maximum=v.universe[1], default_value=ctrl.output_default(i),
            aggregation=agg, defuzzifier=defuzz())
        for t in v.terms:
            if t.shape.kind == "linear":
                out.terms.append(fl.Linear(t.name, list(t.shape.params), eng))
            else:
                out.terms.append(_term(fl, t.name, t.shape))
        eng.output_variables.append(out)
    block = fl.RuleBlock(
        conjunction=fl.Minimum() if st.and_op == "min" else fl.AlgebraicProduct(),
        disjunction=fl.Maximum() if st.or_op == "max" else fl.AlgebraicSum(),
        implication=None if st.kind == "sugeno" else (
            fl.Minimum() if st.implication == "min" else fl.AlgebraicProduct()),
        activation=fl.General(),
    )
    for r in ctrl.rules:
        cons = " and ".join(
            f"{ctrl.outputs[c.variable].name} is {'not ' if c.negated else ''}"
            f"{ctrl.outputs[c.variable].terms[c.term].name}" for c in r.consequents)
        text = f"if {_text(ctrl, r.premise)} then {cons}"
        if r.weight != 1.0:
            text += f" with {r.weight!r}"
        block.rules.append(fl.Rule.create(text, eng))
    eng.rule_blocks.append(block)
    return eng


def run(eng: Any, x: np.ndarray) -> np.ndarray:
    eng.input_values = np.atleast_2d(x)
    eng.process()
    return np.asarray(eng.output_values, dtype=float).reshape(np.atleast_2d(x).shape[0], -1)
