"""Standard semantics against pyfuzzylite (GPL, test-only oracle) and dense integration.

Tolerance: pyfuzzylite's integral defuzzifiers sample the output universe with a midpoint rule
of ``resolution`` cells (1000 by default). For a piecewise-linear aggregate its centroid error
is O(h^2) per kink with h = range / resolution, but O(h) at a vertical edge (a set with a == b,
common in the original files): up to half a cell's moment when one edge dominates. We raise the
resolution to 20,000 and allow half a cell, h / 2 = 2.5e-5 of the output range, for the centroid
(measured worst: 1.2e-6 of the range, at a vertical edge of stabX).

A negated consequent (`then o is not T`) is the complement of the output set, 1 - mu(z), as in
MATLAB; fuzzylite instead complements the rule's activation degree. The random controllers
compared with pyfuzzylite therefore have plain consequents; the dense-integration tests cover
negated ones. Bisector and the maxima are
located to within one cell by sampling, so they are allowed 2 cells (2 * range / resolution).
"""

from __future__ import annotations

import numpy as np
import pytest
from hexafz.infer import evaluate, trace
from hexafz.membership import membership
from hexafz.model import Consequent, Controller, Rule, Settings, Shape, Term
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.engine import oracle
from tests.engine.conftest import needs_reference
from tests.engine.gen import SPAN, controllers
from tests.engine.legacy import NAMES

fl = pytest.importorskip("fuzzylite")
RES = 20_000


def _points(c: Controller, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.stack([rng.uniform(*v.universe, n) for v in c.inputs], axis=1)


def _range(c: Controller) -> float:
    lo, hi = c.outputs[0].universe
    return hi - lo


@needs_reference
@pytest.mark.parametrize("name", NAMES)
def test_originals_match_pyfuzzylite(originals: dict[str, Controller], name: str) -> None:
    c = originals[name]
    pts = np.concatenate([_points(c, 1500, 2),
                          np.stack(np.meshgrid(*[np.unique([p for t in v.terms
                                                            for p in t.shape.params])
                                                 for v in c.inputs], indexing="ij"),
                                   -1).reshape(-1, len(c.inputs))])
    got = evaluate(c, pts)
    want = oracle.run(oracle.engine(c, RES), pts)
    np.testing.assert_allclose(got, want, rtol=0, atol=0.5 * _range(c) / RES)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(controllers(negated_consequents=False), st.integers(0, 2**16))
def test_random_controllers_match_pyfuzzylite(c: Controller, seed: int) -> None:
    pts = _points(c, 60, seed)
    got = evaluate(c, pts)
    want = oracle.run(oracle.engine(c, RES), pts)
    np.testing.assert_allclose(got, want, rtol=0, atol=0.5 * _range(c) / RES)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(controllers(defuzzifiers=("bisector", "som", "mom", "lom"), negated_consequents=False),
       st.integers(0, 2**16))
def test_random_controllers_other_defuzzifiers(c: Controller, seed: int) -> None:
    pts = _points(c, 40, seed)
    got = evaluate(c, pts)
    want = oracle.run(oracle.engine(c, RES), pts)
    lo, hi = c.outputs[0].universe
    cell = (hi - lo) / RES
    bad = np.abs(got - want) > 2.0 * cell + 1e-12
    how = c.settings.defuzzifier
    for i in np.flatnonzero(bad.ravel()):
        if how in ("som", "lom", "mom"):
            # a tie between separate maxima of equal height: fuzzylite's samples pick one by
            # rounding, so judge ours against the definition on a dense grid instead
            expected = _dense_maximum(c, list(pts[i]), how)
            bad[i] = abs(got[i, 0] - expected) > 2.0 * (hi - lo) / 400_000
    assert not bad.any(), (c.settings, pts[bad.ravel()], got[bad], want[bad])


def _dense_maximum(c: Controller, x: list[float], how: str) -> float:
    """som / lom / mom by definition on 400,001 samples: the ends of the set of maxima, and
    for mom its mean, plateaus weighted by their length (isolated maximising points, when
    there is no plateau, count alike)."""
    lo, hi = c.outputs[0].universe
    z = np.linspace(lo, hi, 400_001)
    agg = _aggregate(c, x, z)
    at = agg >= agg.max() - 1e-12
    top = z[at]
    if how != "mom":
        return float(top.min() if how == "som" else top.max())
    # runs of consecutive maximising samples: a run of more than a few samples is a plateau
    edges = np.flatnonzero(np.diff(np.concatenate([[0], at.astype(int), [0]])))
    runs = [(z[a], z[b - 1]) for a, b in zip(edges[::2], edges[1::2], strict=True)]
    cell = (hi - lo) / 400_000
    plateaus = [(a, b) for a, b in runs if b - a > 4 * cell]
    if plateaus:
        length = sum(b - a for a, b in plateaus)
        return float(sum((b - a) * 0.5 * (a + b) for a, b in plateaus) / length)
    return float(np.mean([0.5 * (a + b) for a, b in runs]))


def _aggregate(c: Controller, x: list[float], z: np.ndarray) -> np.ndarray:
    """The first output's aggregated set, sampled at ``z``, built here from the trace."""
    tr = trace(c, x)
    var = c.outputs[0]
    agg = np.zeros_like(z)
    for a in tr.outputs[0].activations:
        mu = membership(var.terms[var.term_index(a.term)].shape, z)
        mu = 1.0 - mu if a.negated else mu
        part = np.minimum(a.activation, mu) if c.settings.implication == "min" else a.activation * mu
        agg = np.maximum(agg, part) if c.settings.aggregation == "max" else agg + part
    return agg


def _dense_centroid(c: Controller, x: list[float]) -> float:
    """Centroid by the midpoint rule on 4 million cells of the aggregate built here.

    Every output-set breakpoint is a cell edge, so a vertical edge (a == b) falls between
    samples instead of inside a cell, where it would cost O(h); what remains is O(h^2) at the
    kinks where clipped sets cross.
    """
    var = c.outputs[0]
    lo, hi = var.universe
    bps = [p for t in var.terms for p in t.shape.params if lo < p < hi]
    edges = np.unique(np.concatenate([np.linspace(lo, hi, 4_000_001), bps]))
    mid = 0.5 * (edges[1:] + edges[:-1])
    w = np.diff(edges)
    agg = _aggregate(c, x, mid)
    return float(np.sum(w * mid * agg) / np.sum(w * agg))


@needs_reference
@pytest.mark.parametrize("x", [[-0.75, 0.0], [0.02, -0.3], [1.7, 0.61], [0.049, 0.001]])
def test_exact_centroid_against_dense_integration(originals: dict[str, Controller],
                                                  x: list[float]) -> None:
    c = originals["stabZ"]
    assert evaluate(c, np.array(x))[0] == pytest.approx(_dense_centroid(c, x), abs=1e-9)


@settings(max_examples=15, deadline=None)
@given(controllers(n_inputs=1), st.floats(0.0, 1.0))
def test_exact_centroid_random_against_dense(c: Controller, u: float) -> None:
    c = Controller(c.name, c.inputs, c.outputs, c.rules,
                   Settings(c.settings.and_op, c.settings.or_op, c.settings.implication,
                            c.settings.implication, "max", "centroid"))
    lo, hi = c.inputs[0].universe
    x = [lo + u * (hi - lo)]
    tr = trace(c, x)
    if not tr.outputs[0].fired or tr.outputs[0].default_used:
        return
    assert evaluate(c, np.array(x))[0] == pytest.approx(_dense_centroid(c, x), abs=1e-9)


def _one_rule_controller(out_shape: Shape, kind: str = "mamdani",
                         defuzz: str = "centroid") -> Controller:
    from hexafz.model import Is, Variable

    iv = Variable("x", (Term("LO", Shape("shoulder_left", (0.0, 1.0)), SPAN),
                        Term("HI", Shape("shoulder_right", (0.0, 1.0)), SPAN)),
                  (0.0, 1.0), True, SPAN)
    ov = Variable("y", (Term("A", out_shape, SPAN),
                        Term("B", Shape("triangle", (0.5, 1.5, 2.5)) if kind == "mamdani"
                             else Shape("constant", (2.0,)), SPAN)), (-3.0, 3.0), True, SPAN)
    rules = (Rule("r0", Is(0, 0, False, SPAN), (Consequent(0, 0, False, SPAN),), 1.0, SPAN),
             Rule("r1", Is(0, 1, False, SPAN), (Consequent(0, 1, False, SPAN),), 1.0, SPAN))
    return Controller("one", (iv,), (ov,), rules, Settings(kind=kind, defuzzifier=defuzz))


@pytest.mark.parametrize("shape", [Shape("gaussian", (-0.5, 0.4)), Shape("bell", (0.6, 2.0, -1.0)),
                                   Shape("sigmoid", (4.0, 0.5))])
def test_quadrature_for_smooth_sets(shape: Shape) -> None:
    c = _one_rule_controller(shape)
    pts = np.linspace(0.0, 1.0, 21).reshape(-1, 1)
    np.testing.assert_allclose(evaluate(c, pts), oracle.run(oracle.engine(c, RES), pts),
                               rtol=0, atol=1e-5)


@pytest.mark.parametrize("shape", [Shape("constant", (-1.0,)), Shape("linear", (3.0, -1.0))])
def test_sugeno_matches_pyfuzzylite(shape: Shape) -> None:
    c = _one_rule_controller(shape, "sugeno", "wavg")
    pts = np.linspace(0.0, 1.0, 21).reshape(-1, 1)
    np.testing.assert_allclose(evaluate(c, pts), oracle.run(oracle.engine(c), pts),
                               rtol=0, atol=1e-12)


def test_default_when_nothing_fires_and_nan_propagates() -> None:
    c = _one_rule_controller(Shape("triangle", (-2.0, -1.0, 0.0)))
    y = evaluate(c, np.array([[5.0], [np.nan]]))  # beyond the shoulders: both still fire
    assert np.isfinite(y[0, 0]) and np.isnan(y[1, 0])
    empty = Controller("e", c.inputs, c.outputs, (), Settings(default=0.25))
    assert evaluate(empty, np.array([0.3]))[0] == 0.25
    tr = trace(empty, {"x": 0.3})
    assert tr.outputs[0].default_used and tr.outputs[0].value == 0.25


def test_vectorised_equals_one_at_a_time() -> None:
    c = _one_rule_controller(Shape("trapezoid", (-2.0, -1.0, -1.0, 0.0)))
    pts = np.linspace(-0.5, 1.5, 37).reshape(-1, 1)
    batch = evaluate(c, pts)
    for p, b in zip(pts, batch, strict=True):
        assert evaluate(c, p)[0] == b[0]


@pytest.mark.parametrize("how", ["som", "lom", "mom"])
def test_maxima_of_a_thin_clipped_plateau(how: str) -> None:
    # a set clipped at a degree of 0.002: the plateau's right end is found by a line whose
    # recomputed degree misses the clip level by ~4e-12 relative; it is still a maximum
    from hexafz.model import And, Is, Variable

    edge = Shape("trapezoid", (-1.0, -1.0, -1.0, -0.9875))
    iv = Variable("x", (Term("A", Shape("shoulder_left", (-1.0, -0.8125)), SPAN),
                        Term("B", Shape("shoulder_right", (-0.825, -0.5125)), SPAN)),
                  (-1.0, 0.0), True, SPAN)
    ov = Variable("y", (Term("E", edge, SPAN),), (-1.0, 0.0), True, SPAN)
    rule = Rule("r", And((Is(0, 0, False, SPAN), Is(0, 1, False, SPAN)), SPAN),
                (Consequent(0, 0, False, SPAN),), 1.0, SPAN)
    c = Controller("thin", (iv,), (ov,), (rule,), Settings(defuzzifier=how))
    x = float.fromhex("-0x1.a610776c4e8dcp-1")  # found by hypothesis
    w = trace(c, [x]).outputs[0].activations[0].activation
    assert 0.002 < w < 0.0021
    end = -0.9875 - w * 0.0125  # where the descending edge meets the clip level
    want = {"som": -1.0, "lom": end, "mom": 0.5 * (-1.0 + end)}[how]
    assert evaluate(c, np.array([x]))[0] == pytest.approx(want, abs=1e-12)


@pytest.mark.parametrize("how", ["som", "lom", "mom"])
def test_maximum_on_a_vertical_edge(how: str) -> None:
    # product implication keeps the peak a single point, on the set's vertical left edge:
    # the edge repeats the abscissa, and the maximum must still be found there once
    from hexafz.model import Is, Variable

    iv = Variable("x", (Term("A", Shape("shoulder_left", (0.0, 1.0)), SPAN),), (0.0, 1.0), True,
                  SPAN)
    ov = Variable("y", (Term("E", Shape("triangle", (-0.9875, -0.9875, -0.975)), SPAN),),
                  (-1.0, 0.0), True, SPAN)
    rule = Rule("r", Is(0, 0, False, SPAN), (Consequent(0, 0, False, SPAN),), 1.0, SPAN)
    c = Controller("edge", (iv,), (ov,), (rule,), Settings(implication="prod", defuzzifier=how))
    assert evaluate(c, np.array([0.22]))[0] == pytest.approx(-0.9875, abs=1e-12)
