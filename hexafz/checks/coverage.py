"""Coverage gaps: input intervals where no set is active, input regions where no rule fires.

Each input's universe is cut at every breakpoint of its sets. On the open interval between two
neighbouring cuts, whether a set is active (membership > 0) and whether it is fully active
(membership 1, which makes ``not`` zero) does not change, so a rule either fires everywhere in
a cell of that grid or nowhere. The analysis is therefore exact for full-dimensional regions;
single points (where two sets touch at their feet) are reported per variable (W406).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator

import numpy as np

from hexafz import model as m
from hexafz.checks.rulebase import conjunction_table
from hexafz.diagnostics import Diagnostic

MAX_CELLS = 500_000
MAX_LISTED = 6


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _interval_pieces(var: m.Variable) -> list[tuple[float, float]]:
    lo, hi = var.universe
    cuts = sorted({lo, hi, *(x for t in var.terms for x in t.shape.breakpoints()
                             if lo < x < hi and math.isfinite(x))})
    return list(itertools.pairwise(cuts))


def _active_on(shape: m.Shape, a: float, b: float) -> tuple[bool, bool]:
    """(membership > 0, membership == 1) on the open interval (a, b) between breakpoints."""
    k = shape.kind
    p = shape.params
    mid = 0.5 * (a + b)
    if k in ("gaussian", "bell"):
        return True, False
    if k == "sigmoid":
        return True, False
    if k == "singleton":
        return False, False
    if k == "shoulder_left":
        return mid < p[1], mid <= p[0]
    if k == "shoulder_right":
        return mid > p[0], mid >= p[1]
    if k == "rectangle":
        return p[0] < mid < p[1], p[0] < mid < p[1]
    if k == "triangle":
        return p[0] < mid < p[2], False
    # trapezoid
    return p[0] < mid < p[3], p[1] <= a and b <= p[2]


def check_variable_gaps(c: m.Controller) -> Iterator[Diagnostic]:
    for var in c.inputs:
        pieces = _interval_pieces(var)
        gaps: list[tuple[float, float]] = []
        for a, b in pieces:
            if not any(_active_on(t.shape, a, b)[0] for t in var.terms):
                if gaps and gaps[-1][1] == a:
                    gaps[-1] = (gaps[-1][0], b)
                else:
                    gaps.append((a, b))
        # interior cut points where every set is exactly 0 (two sets touching at their feet)
        points = []
        for _, x in pieces[:-1]:
            if any(g[0] < x < g[1] or x in g for g in gaps):
                continue
            if all(_membership_at(t.shape, x) == 0.0 for t in var.terms):
                points.append(x)
        for a, b in gaps:
            yield Diagnostic(
                "W406", f"no set of '{var.name}' is active for {var.name} in "
                f"({_fmt(a)}, {_fmt(b)}): no rule can fire there", var.span,
                "widen a neighbouring set so that the sets overlap")
        for x in points:
            yield Diagnostic(
                "W406", f"no set of '{var.name}' is active at {var.name} = {_fmt(x)} (two sets "
                "meet at their feet): no rule fires there", var.span,
                "let neighbouring sets overlap rather than touch")


def _membership_at(shape: m.Shape, x: float) -> float:
    """Standard membership at one point, for the piecewise-linear kinds (0 or 1 is enough)."""
    k = shape.kind
    p = shape.params
    if k == "trapezoid":
        a, b, c, d = p
    elif k == "triangle":
        a, b, c, d = p[0], p[1], p[1], p[2]
    elif k == "rectangle":
        return 1.0 if p[0] <= x <= p[1] else 0.0
    elif k == "shoulder_left":
        return 1.0 if x <= p[0] else (0.0 if x >= p[1] else 0.5)
    elif k == "shoulder_right":
        return 1.0 if x >= p[1] else (0.0 if x <= p[0] else 0.5)
    elif k == "singleton":
        return 1.0 if x == p[0] else 0.0
    else:
        return 0.5
    if b <= x <= c:
        return 1.0
    if a < x < b or c < x < d:
        return 0.5
    return 0.0


def _fires(e: m.Expr, active: list[np.ndarray], full: list[np.ndarray]) -> np.ndarray:
    if isinstance(e, m.Is):
        return ~full[e.variable][..., e.term] if e.negated else active[e.variable][..., e.term]
    parts = [_fires(i, active, full) for i in e.items]
    out = parts[0]
    for p in parts[1:]:
        out = (out & p) if isinstance(e, m.And) else (out | p)
    return out


def check_rule_gaps(c: m.Controller) -> Iterator[Diagnostic]:
    """Regions of the input space where no rule fires, as boxes of input intervals."""
    pieces = [_interval_pieces(v) for v in c.inputs]
    n_cells = int(np.prod([len(p) for p in pieces]))
    if not c.rules or n_cells == 0 or n_cells > MAX_CELLS:
        return
    n = len(c.inputs)
    active: list[np.ndarray] = []
    full: list[np.ndarray] = []
    flat_active: list[np.ndarray] = []
    for vi, (var, ps) in enumerate(zip(c.inputs, pieces, strict=True)):
        act = np.array([[_active_on(t.shape, a, b)[0] for t in var.terms] for a, b in ps])
        ful = np.array([[_active_on(t.shape, a, b)[1] for t in var.terms] for a, b in ps])
        shape = [1] * n + [len(var.terms)]
        shape[vi] = len(ps)
        flat_active.append(act)
        active.append(act.reshape(shape))
        full.append(ful.reshape(shape))
    # the plain rules at once: cell (p1..pn) fires iff some table entry (t1..tn) has every
    # term ti active on piece pi, a boolean tensor contraction done with integer counts
    table, others = conjunction_table(c)
    counts = table.astype(np.int64)
    for act in flat_active:
        # contract the leading term axis; the new piece axis goes last, so after n steps
        # the axes are back in input order
        counts = np.tensordot(counts, act.astype(np.int64), axes=([0], [1]))
    fired = counts > 0
    for rule in others:
        fired |= np.broadcast_to(_fires(rule.premise, active, full), fired.shape)
    if fired.all():
        return
    boxes = _boxes(~fired)
    defaults = ", ".join(f"{o.name} = {c.output_default(i):g}" for i, o in enumerate(c.outputs))
    for box in boxes[:MAX_LISTED]:
        where = " and ".join(
            f"{c.inputs[v].name} in ({_fmt(pieces[v][lo][0])}, {_fmt(pieces[v][hi][1])})"
            for v, (lo, hi) in enumerate(box)
        )
        yield Diagnostic(
            "W407", f"no rule fires for {where}; the controller then outputs its default "
            f"{defaults} (the original library returned 0 silently)",
            c.rules[-1].span,
            "add a rule for that region, or declare the value with 'OUTPUT: default V'",
        )
    if len(boxes) > MAX_LISTED:
        yield Diagnostic("W407", f"{len(boxes) - MAX_LISTED} more regions where no rule fires",
                         c.rules[-1].span)


def _boxes(mask: np.ndarray) -> list[list[tuple[int, int]]]:
    """Cover the True cells of an N-D mask with disjoint boxes (greedy, in index order)."""
    todo = mask.copy()
    boxes: list[list[tuple[int, int]]] = []
    while todo.any():
        start = tuple(int(i) for i in np.argwhere(todo)[0])
        box = [(s, s) for s in start]
        for axis in range(todo.ndim):
            while box[axis][1] + 1 < todo.shape[axis]:
                trial = list(box)
                trial[axis] = (box[axis][0], box[axis][1] + 1)
                sl = tuple(slice(lo, hi + 1) for lo, hi in trial)
                if not todo[sl].all():
                    break
                box = trial
        todo[tuple(slice(lo, hi + 1) for lo, hi in box)] = False
        boxes.append(box)
    return boxes
