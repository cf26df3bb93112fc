"""The exact inference engine: the reference every other stage is checked against.

Two semantics (``hexafz.model.Semantics``):

STANDARD, Mamdani (as fuzzylite 8 and MATLAB define it)
    and = min | prod, or = max | probor, not = 1 - mu; a rule's activation is its firing strength
    times its weight; implication min (clip) | prod (scale); aggregation max | sum (unbounded
    sum, as MATLAB's ``sum``). The aggregate is defuzzified over the output's universe.
    For piecewise-linear output sets the aggregate is piecewise linear, so centroid, bisector
    and the maxima are computed *exactly*: the universe is split at every breakpoint, and inside
    each piece at every point where a clipped or scaled line can cross another or its clip level;
    each resulting segment is linear and integrated in closed form. Other output shapes
    (gaussian, bell, sigmoid) use the composite trapezoid rule on ``QUADRATURE_NODES`` uniform
    nodes plus every breakpoint (error O(h^2), about 1e-7 of the range).
    ``mom`` is the mean of the set of maxima (the measure-weighted centre of the plateaus, or the
    mean of the isolated maximising points), as fuzzylite 8 and MATLAB; ``som``/``lom`` its ends.
    ``wavg`` on Mamdani sets is sum(h_t * peak_t) / sum(h_t) with peak_t the centre of the set's
    core (fuzzylite's Tsukamoto-style reading is not used). Singleton output sets are point
    masses of weight h in centroid, bisector is computed on the continuous part only.
STANDARD, Takagi-Sugeno
    z = sum(H_t z_t) / sum(H_t), with H_t the term's activation aggregated over the rules by
    the aggregation operator (fuzzylite 8 groups the same way) and z_t the constant or linear
    consequent. Implication and defuzzifier settings are ignored.
LEGACY
    The original C++ library exactly (NOTES section 4): strict trapezoid edges, rule strength =
    running min over the premises whatever the connector (a negated premise would replace the
    running strength by 1 - strength), per-term max of the strengths (times the rule weight, 1 in
    every legacy file), output = sum(area_t * mid_t) / sum(area_t) with area_t the trapezoid
    clipped at h_t and mid_t the support midpoint (a + d) / 2. Computed in float64 where the
    original used float32: results differ from it by float32 rounding only (about 1e-7).

When no rule fires for an output (all activations 0, or a zero-area aggregate) the output is
``Controller.output_default(i)``: the variable's declared default, else ``Settings.default``,
which is 0.0 when the file is silent (as the legacy FZ_MAX_OUTPUT). NaN inputs give NaN outputs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from hexafz.membership import as_trapezoid, is_piecewise_linear, membership, peak
from hexafz.model import And, Controller, Expr, Is, Or, Semantics, Shape
from hexafz.source import Span

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

#: uniform nodes of the trapezoid rule used for non-piecewise-linear output sets
QUADRATURE_NODES = 4001
#: rows evaluated per block (keeps the temporaries in cache)
_BLOCK = 2048
_QUAD_BLOCK = 128


# --------------------------------------------------------------------------------------------
# plans: everything that depends only on the controller, computed once and cached


@dataclass
class _Item:
    """One activated set of an output: a term (maybe negated) fed by one or more rules."""

    term: int
    negated: bool
    rules: list[tuple[int, float]]  # (rule index, weight)


@dataclass
class _PLPlan:
    """Exact integration plan for one Mamdani output with piecewise-linear sets."""

    left: FloatArray  # (K,) interval starts
    right: FloatArray  # (K,)
    slot_item: IntArray  # (K, A) item column in the activation matrix (n_items: always 0)
    v0: FloatArray  # (K, A) the item's set at the interval's left end (right limit)
    slope: FloatArray  # (K, A)
    fixed: FloatArray  # (K, F) h-independent candidate points (line crossings)
    singletons: list[tuple[int, float]]  # (item, position): point masses


@dataclass
class _OutputPlan:
    kind: str  # legacy | sugeno | wavg | pl | quad
    items: list[_Item]
    default: float
    lo: float
    hi: float
    pl: _PLPlan | None = None
    quad_z: FloatArray | None = None
    quad_g: FloatArray | None = None  # (n_items, M)
    # legacy: per term (area factors and midpoints)
    leg_width: FloatArray | None = None
    leg_slopes: FloatArray | None = None
    leg_mid: FloatArray | None = None
    # sugeno / wavg: per item constant z (NaN: linear), linear coefficients
    z_const: FloatArray | None = None
    z_lin: FloatArray | None = None  # (n_items, n_inputs + 1)
    peaks: FloatArray | None = None


@dataclass
class _Plan:
    controller: Controller
    semantics: Semantics
    shapes: list[list[Shape]]  # per input, per term
    offsets: list[int]  # column of input i's first term in the fuzzy matrix
    n_cols: int
    flat_rules: IntArray | None  # (R, k) columns (padded with the ones column) or None
    outputs: list[_OutputPlan] = field(default_factory=list)


_CACHE: dict[tuple[int, Semantics], _Plan] = {}


def _leaves(e: Expr) -> list[Is]:
    if isinstance(e, Is):
        return [e]
    out: list[Is] = []
    for it in e.items:
        out.extend(_leaves(it))
    return out


def _is_flat_and(e: Expr) -> bool:
    if isinstance(e, Is):
        return not e.negated
    if isinstance(e, And):
        return all(isinstance(it, Is) and not it.negated for it in e.items)
    return False


def _g(shape: Shape, negated: bool, z: FloatArray) -> FloatArray:
    m = membership(shape, z, Semantics.STANDARD)
    return 1.0 - m if negated else m


def _plan(controller: Controller, semantics: Semantics) -> _Plan:
    key = (id(controller), semantics)
    hit = _CACHE.get(key)
    if hit is not None and hit.controller is controller:
        return hit
    shapes = [[t.shape for t in v.terms] for v in controller.inputs]
    offsets: list[int] = []
    n = 0
    for s in shapes:
        offsets.append(n)
        n += len(s)
    flat: IntArray | None = None
    rules = controller.rules
    if rules and all(_is_flat_and(r.premise) for r in rules):
        cols = [[offsets[leaf.variable] + leaf.term for leaf in _leaves(r.premise)] for r in rules]
        width = max(len(c) for c in cols)
        flat = np.full((len(rules), width), n, dtype=np.intp)  # column n is all ones
        for i, c in enumerate(cols):
            flat[i, : len(c)] = c
    plan = _Plan(controller, semantics, shapes, offsets, n, flat)
    settings = controller.settings
    for oi, var in enumerate(controller.outputs):
        items: list[_Item] = []
        per_rule = semantics is Semantics.STANDARD and settings.kind != "sugeno" and (
            settings.aggregation == "sum"
        )
        index: dict[tuple[int, bool], int] = {}
        for ri, rule in enumerate(rules):
            for cons in rule.consequents:
                if cons.variable != oi:
                    continue
                neg = cons.negated and settings.kind != "sugeno"
                if per_rule:
                    items.append(_Item(cons.term, neg, [(ri, rule.weight)]))
                    continue
                k = (cons.term, neg)
                if k not in index:
                    index[k] = len(items)
                    items.append(_Item(cons.term, neg, []))
                items[index[k]].rules.append((ri, rule.weight))
        lo, hi = var.universe
        op = _OutputPlan("pl", items, controller.output_default(oi), lo, hi)
        terms = [t.shape for t in var.terms]
        if semantics is Semantics.LEGACY:
            op.kind = "legacy"
            traps = []
            for t in var.terms:
                tr = as_trapezoid(t.shape)
                if tr is None or not all(math.isfinite(v) for v in tr):
                    raise ValueError(
                        f"legacy semantics needs finite trapezoid output sets; "
                        f"{var.name}.{t.name} is {t.shape.kind}"
                    )
                traps.append(tr)
            arr = np.array(traps, dtype=np.float64).reshape(-1, 4)
            op.leg_width = arr[:, 3] - arr[:, 0]
            op.leg_slopes = (arr[:, 1] - arr[:, 0]) + (arr[:, 3] - arr[:, 2])
            op.leg_mid = arr[:, 0] + op.leg_width / 2.0
        elif settings.kind == "sugeno" or settings.defuzzifier == "wavg":
            op.kind = "sugeno" if settings.kind == "sugeno" else "wavg"
            zc = np.full(len(items), np.nan)
            zl = np.zeros((len(items), len(controller.inputs) + 1))
            pk = np.zeros(len(items))
            for j, it in enumerate(items):
                sh = terms[it.term]
                if sh.kind == "linear":
                    zl[j, : len(sh.params)] = sh.params
                elif sh.kind == "constant":
                    zc[j] = sh.params[0]
                else:
                    zc[j] = peak(sh)
                pk[j] = zc[j]
            op.z_const, op.z_lin, op.peaks = zc, zl, pk
        elif all(is_piecewise_linear(terms[it.term]) for it in items):
            op.pl = _pl_plan(items, terms, lo, hi, settings.implication, settings.aggregation)
        else:
            op.kind = "quad"
            pts = [lo, hi]
            for it in items:
                pts.extend(b for b in terms[it.term].breakpoints() if lo < b < hi)
            z = np.unique(np.concatenate([np.linspace(lo, hi, QUADRATURE_NODES), pts]))
            op.quad_z = z
            g = np.zeros((len(items) + 1, z.size))
            for j, it in enumerate(items):
                g[j] = _g(terms[it.term], it.negated, z)
            op.quad_g = g
        plan.outputs.append(op)
    if len(_CACHE) > 64:
        _CACHE.clear()
    _CACHE[key] = plan
    return plan


def _pl_plan(
    items: list[_Item], terms: list[Shape], lo: float, hi: float, implication: str, agg: str
) -> _PLPlan:
    cuts = {lo, hi}
    singles: list[tuple[int, float]] = []
    for j, it in enumerate(items):
        s = terms[it.term]
        if s.kind == "singleton" and not it.negated:
            if lo <= s.params[0] <= hi:
                singles.append((j, s.params[0]))
            continue
        cuts.update(b for b in s.breakpoints() if lo < b < hi)
    edges = np.array(sorted(cuts))
    left, right = edges[:-1], edges[1:]
    k_n = left.size
    slots: list[list[tuple[int, float, float]]] = []
    for k in range(k_n):
        a, b = left[k], right[k]
        w = b - a
        # the set is linear inside (a, b): two interior samples give its one-sided end values
        z = np.array([a + w / 3.0, a + 2.0 * w / 3.0])
        row: list[tuple[int, float, float]] = []
        for j, it in enumerate(items):
            s = terms[it.term]
            if s.kind == "singleton" and not it.negated:
                continue
            y1, y2 = _g(s, it.negated, z)
            if y1 == 0.0 and y2 == 0.0:
                continue
            slope = (y2 - y1) / (w / 3.0)
            row.append((j, y1 - slope * w / 3.0, slope))
        slots.append(row)
    n_a = max([len(r) for r in slots] + [1])
    dummy = len(items)
    slot_item = np.full((k_n, n_a), dummy, dtype=np.intp)
    v0 = np.zeros((k_n, n_a))
    sl = np.zeros((k_n, n_a))
    for k, row in enumerate(slots):
        for a, (j, v, s_) in enumerate(row):
            slot_item[k, a], v0[k, a], sl[k, a] = j, v, s_
    fixed_list: list[FloatArray] = []
    if implication == "min" and agg == "max":
        # two unclipped lines may cross inside a piece whatever the activations
        for a in range(n_a):
            for b in range(a + 1, n_a):
                with np.errstate(divide="ignore", invalid="ignore"):
                    fixed_list.append(left + (v0[:, b] - v0[:, a]) / (sl[:, a] - sl[:, b]))
    fixed = np.stack(fixed_list, axis=1) if fixed_list else np.zeros((k_n, 0))
    fixed = np.where(np.isfinite(fixed), fixed, left[:, None])
    fixed = np.clip(fixed, left[:, None], right[:, None])
    return _PLPlan(left, right, slot_item, v0, sl, fixed, singles)


# --------------------------------------------------------------------------------------------
# evaluation


def _fuzzify(plan: _Plan, x: FloatArray) -> FloatArray:
    """(n_cols + 1, N): every input term's degree, row-major per term; the last row is all 1."""
    mu = np.empty((plan.n_cols + 1, x.shape[0]))
    for i, shapes in enumerate(plan.shapes):
        col = np.ascontiguousarray(x[:, i])
        for t, s in enumerate(shapes):
            mu[plan.offsets[i] + t] = membership(s, col, plan.semantics)
    mu[plan.n_cols] = 1.0
    return mu


def _expr(plan: _Plan, e: Expr, mu: FloatArray) -> FloatArray:
    st = plan.controller.settings
    if isinstance(e, Is):
        m: FloatArray = mu[plan.offsets[e.variable] + e.term]
        return 1.0 - m if e.negated else m
    vals = [_expr(plan, it, mu) for it in e.items]
    out = vals[0].copy()
    for v in vals[1:]:
        if isinstance(e, And):
            out = np.minimum(out, v) if st.and_op == "min" else out * v
        elif isinstance(e, Or):
            out = np.maximum(out, v) if st.or_op == "max" else out + v - out * v
    return out


def _strengths(plan: _Plan, mu: FloatArray) -> FloatArray:
    """(R, N) firing strength of every rule (before the weight)."""
    rules = plan.controller.rules
    n = mu.shape[1]
    if not rules:
        return np.zeros((0, n))
    flat = plan.flat_rules
    if flat is not None:
        s = mu[flat[:, 0]]
        use_min = plan.semantics is Semantics.LEGACY or plan.controller.settings.and_op == "min"
        for j in range(1, flat.shape[1]):
            if use_min:
                np.minimum(s, mu[flat[:, j]], out=s)
            else:
                s *= mu[flat[:, j]]
        return s
    out = np.empty((len(rules), n))
    for r, rule in enumerate(rules):
        if plan.semantics is Semantics.LEGACY:
            s1 = np.ones(n)
            for leaf in _leaves(rule.premise):
                s1 = np.minimum(s1, mu[plan.offsets[leaf.variable] + leaf.term])
                if leaf.negated:
                    s1 = 1.0 - s1
            out[r] = s1
        else:
            out[r] = _expr(plan, rule.premise, mu)
    return out


def _activations(plan: _Plan, op: _OutputPlan, strength: FloatArray) -> FloatArray:
    """(n_items + 1, N) activation of each item; the last row is always 0."""
    n = strength.shape[1]
    h = np.zeros((len(op.items) + 1, n))
    settings = plan.controller.settings
    use_sum = plan.semantics is Semantics.STANDARD and settings.aggregation == "sum"
    for j, it in enumerate(op.items):
        row = h[j]
        for ri, w in it.rules:
            s = strength[ri] if w == 1.0 else strength[ri] * w
            if use_sum:
                row += s
            else:
                np.maximum(row, s, out=row)
            if it.negated and plan.semantics is Semantics.LEGACY:
                row[:] = 1.0 - row  # the unreachable legacy consequent "not" (NOTES 4.3)
    return h


def _segments_defuzz(z: FloatArray, f: FloatArray, how: str) -> tuple[FloatArray, FloatArray]:
    """Defuzzify piecewise-linear functions given by sorted vertices ``z`` (N, P), ``f`` (N, P).

    Returns (value, area); value is NaN where the area is 0.
    """
    z0, z1 = z[:, :-1], z[:, 1:]
    f0, f1 = f[:, :-1], f[:, 1:]
    w = z1 - z0
    seg = 0.5 * w * (f0 + f1)
    area = seg.sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        if how == "centroid":
            mom = (w / 6.0 * (f0 * (2.0 * z0 + z1) + f1 * (z0 + 2.0 * z1))).sum(axis=1)
            return mom / area, area
        if how == "bisector":
            cum = np.cumsum(seg, axis=1)
            half = 0.5 * area
            j = np.argmax(cum >= half[:, None], axis=1)
            rows = np.arange(z.shape[0])
            before = np.where(j > 0, cum[rows, j - 1], 0.0)
            rem = half - np.where(j > 0, before, 0.0)
            a0, b0, ww = f0[rows, j], f1[rows, j], w[rows, j]
            qa = (b0 - a0) / (2.0 * ww)
            disc = np.sqrt(np.maximum(a0 * a0 + 4.0 * qa * rem, 0.0))
            t = np.where(np.abs(qa) * ww < 1e-15 * np.maximum(a0, 1e-300),
                         rem / a0, 2.0 * rem / (a0 + disc))
            t = np.where(ww > 0, np.clip(t, 0.0, ww), 0.0)
            val = z0[rows, j] + t
            return np.where(area > 0, val, np.nan), area
        # maxima
        top = f.max(axis=1)
        # a vertex's degree is recomputed from its line, which costs about slope * eps * |z|
        # (1e-14 here): count degrees within 1e-12 of the top (at most half of it) as maxima
        tol = np.minimum(1e-12, 0.5 * top)[:, None]
        at = (f >= top[:, None] - tol) & (top[:, None] > 0)
        if how == "som":
            idx = np.argmax(at, axis=1)
            val = z[np.arange(z.shape[0]), idx]
        elif how == "lom":
            idx = z.shape[1] - 1 - np.argmax(at[:, ::-1], axis=1)
            val = z[np.arange(z.shape[0]), idx]
        else:  # mom: plateaus weighted by length; else the distinct maximising points
            plate = at[:, :-1] & at[:, 1:]
            pw = np.where(plate, w, 0.0)
            plen = pw.sum(axis=1)
            pc = (pw * 0.5 * (z0 + z1)).sum(axis=1)
            # a maximising point once, even where a vertical edge repeats its abscissa
            repeat = np.concatenate(
                [np.zeros((z.shape[0], 1), dtype=bool), (np.diff(z, axis=1) <= 0) & at[:, :-1]],
                axis=1,
            )
            pts = at & ~repeat
            pm = (np.where(pts, z, 0.0)).sum(axis=1) / pts.sum(axis=1)
            val = np.where(plen > 0, pc / np.where(plen > 0, plen, 1.0), pm)
        return np.where(top > 0, val, np.nan), top


def _sort_network(v: list[FloatArray]) -> list[FloatArray]:
    """Sort a short list of equally-shaped arrays element-wise (odd-even transposition)."""
    m = len(v)
    if m > 8:
        s = np.sort(np.stack(v), axis=0)
        return list(s)
    v = list(v)
    for rnd in range(m):
        for i in range(rnd % 2, m - 1, 2):
            lo = np.minimum(v[i], v[i + 1])
            np.maximum(v[i], v[i + 1], out=v[i + 1])
            v[i] = lo
    return v


def _pl_vertices(
    pl: _PLPlan, h: FloatArray, implication: str, agg: str
) -> tuple[list[FloatArray], list[FloatArray]]:
    """Sorted vertices of the aggregate inside each piece: lists of (K, N) arrays z and f.

    Between two consecutive vertices of a piece the aggregate is linear, so these vertices
    describe it exactly (the first and last vertex of a piece are its ends).
    """
    ht = h
    n = h.shape[1]
    k_n, n_a = pl.v0.shape
    left = pl.left[:, None]
    right = pl.right[:, None]
    hh = [ht[pl.slot_item[:, a]] for a in range(n_a)]  # each (K, N)
    v0 = [pl.v0[:, a : a + 1] for a in range(n_a)]
    sl = [pl.slope[:, a : a + 1] for a in range(n_a)]
    with np.errstate(divide="ignore"):
        inv = [np.where(s != 0.0, 1.0 / np.where(s != 0.0, s, 1.0), 0.0) for s in sl]
    cands: list[FloatArray] = []
    if implication == "min":
        pairs = [(a, b) for a in range(n_a) for b in range(n_a)] if agg == "max" else [
            (a, a) for a in range(n_a)]
        for a, b in pairs:
            # line a reaches the clip level of b (kink of a, or where a crosses b's plateau)
            if sl[a].any():
                cands.append((hh[b] - v0[a]) * inv[a] + left)
        if agg == "max":
            for j in range(pl.fixed.shape[1]):
                cands.append(np.broadcast_to(pl.fixed[:, j : j + 1], (k_n, n)).copy())
    elif agg == "max":
        with np.errstate(divide="ignore", invalid="ignore"):
            for a in range(n_a):
                for b in range(a + 1, n_a):
                    num = hh[b] * v0[b] - hh[a] * v0[a]
                    den = hh[a] * sl[a] - hh[b] * sl[b]
                    z = num / den + left
                    cands.append(np.where(np.isfinite(z), z, left))
    for c in cands:
        np.maximum(c, left, out=c)
        np.minimum(c, right, out=c)
    zs = [np.broadcast_to(left, (k_n, n)), *_sort_network(cands), np.broadcast_to(right, (k_n, n))]
    fs: list[FloatArray] = []
    for z in zs:
        dz = z - left
        f: FloatArray | None = None
        for a in range(n_a):
            line = sl[a] * dz
            line += v0[a]
            part = np.minimum(line, hh[a], out=line) if implication == "min" else line * hh[a]
            if f is None:
                f = part
            elif agg == "max":
                np.maximum(f, part, out=f)
            else:
                f += part
        assert f is not None
        fs.append(f)
    return zs, fs


def _defuzz_pl(pl: _PLPlan, h: FloatArray, implication: str, agg: str, how: str) -> FloatArray:
    zs, fs = _pl_vertices(pl, h, implication, agg)
    if how == "centroid":
        # vertex form of the exact integrals of a piecewise-linear f over each piece:
        #   2 * area = sum f_i (z_{i+1} - z_{i-1}),
        #   6 * moment = sum f_i (z_{i+1} - z_{i-1}) (z_{i-1} + z_i + z_{i+1})
        m = len(zs)
        area = np.zeros_like(fs[0])
        mom = np.zeros_like(fs[0])
        for i in range(m):
            zp = zs[i - 1] if i > 0 else zs[0]
            zn = zs[i + 1] if i < m - 1 else zs[m - 1]
            fd = fs[i] * (zn - zp)
            area += fd
            fd *= zp + zs[i] + zn
            mom += fd
        a_tot = area.sum(axis=0) / 2.0
        m_tot = mom.sum(axis=0) / 6.0
        for j, pos in pl.singletons:
            a_tot = a_tot + h[j]
            m_tot = m_tot + h[j] * pos
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(m_tot / a_tot)
    n = h.shape[1]
    zf = np.stack(zs, axis=2).transpose(1, 0, 2).reshape(n, -1)
    ff = np.stack(fs, axis=2).transpose(1, 0, 2).reshape(n, -1)
    return _segments_defuzz(zf, ff, how)[0]


def _defuzz(plan: _Plan, op: _OutputPlan, h: FloatArray, x: FloatArray) -> FloatArray:
    settings = plan.controller.settings
    hi = h[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        if op.kind == "legacy":
            assert op.leg_width is not None and op.leg_slopes is not None
            assert op.leg_mid is not None
            n_terms = op.leg_width.size
            ht = np.zeros((n_terms, h.shape[1]))
            for j, it in enumerate(op.items):
                np.maximum(ht[it.term], hi[j], out=ht[it.term])
            area = ht * op.leg_width[:, None] - ht * ht * (op.leg_slopes[:, None] / 2.0)
            tot = area.sum(axis=0)
            num = (area * op.leg_mid[:, None]).sum(axis=0)
            return np.asarray(np.where(tot != 0.0, num / tot, np.nan))
        if op.kind in ("sugeno", "wavg"):
            assert op.z_const is not None and op.z_lin is not None
            zlin = (x @ op.z_lin[:, :-1].T + op.z_lin[:, -1]).T
            z = np.where(np.isnan(op.z_const)[:, None], zlin, op.z_const[:, None])
            tot = hi.sum(axis=0)
            return np.asarray((hi * z).sum(axis=0) / tot)
        if op.kind == "pl":
            assert op.pl is not None
            return _defuzz_pl(op.pl, h, settings.implication, settings.aggregation,
                              settings.defuzzifier)
        assert op.quad_g is not None and op.quad_z is not None
        out = np.empty(h.shape[1])
        for b in range(0, h.shape[1], _QUAD_BLOCK):
            hb = h[:, b : b + _QUAD_BLOCK].T[:, :, None]
            g = op.quad_g[None]
            parts = np.minimum(hb, g) if settings.implication == "min" else hb * g
            f = parts.max(axis=1) if settings.aggregation == "max" else parts.sum(axis=1)
            zz = np.broadcast_to(op.quad_z, f.shape)
            out[b : b + _QUAD_BLOCK] = _segments_defuzz(zz, f, settings.defuzzifier)[0]
        return out


@dataclass
class _Detail:
    strengths: FloatArray
    activations: list[FloatArray]
    fired: npt.NDArray[np.bool_]  # (N, n_outputs)


def _evaluate_block(plan: _Plan, x: FloatArray, detail: bool) -> tuple[FloatArray, _Detail | None]:
    mu = _fuzzify(plan, x)
    strength = _strengths(plan, mu)
    n_out = len(plan.outputs)
    out = np.empty((x.shape[0], n_out))
    acts: list[FloatArray] = []
    fired = np.zeros((x.shape[0], n_out), dtype=bool)
    for oi, op in enumerate(plan.outputs):
        h = _activations(plan, op, strength)
        v = _defuzz(plan, op, h, x)
        f = (h[:-1] > 0).any(axis=0) & np.isfinite(v)
        fired[:, oi] = f
        out[:, oi] = np.where(f, v, op.default)
        if detail:
            acts.append(h[:-1])
    bad = np.isnan(x).any(axis=1)
    if bad.any():
        out[bad] = np.nan
    return out, (_Detail(strength, acts, fired) if detail else None)


def evaluate(
    controller: Controller,
    inputs: npt.ArrayLike,
    semantics: Semantics = Semantics.STANDARD,
) -> FloatArray:
    """Evaluate the controller exactly: (N, n_inputs) -> (N, n_outputs); (n_inputs,) -> (n_outputs,).

    Like MATLAB's evalfis, with the columns in ``controller.inputs`` order.
    """
    x = np.asarray(inputs, dtype=np.float64)
    single = x.ndim == 1
    x2 = x.reshape(1, -1) if single else x
    if x2.ndim != 2 or x2.shape[1] != len(controller.inputs):
        raise ValueError(
            f"expected inputs of shape (N, {len(controller.inputs)}), got {x.shape}"
        )
    plan = _plan(controller, semantics)
    n = x2.shape[0]
    out = np.empty((n, len(controller.outputs)))
    for b in range(0, n, _BLOCK):
        out[b : b + _BLOCK] = _evaluate_block(plan, x2[b : b + _BLOCK], False)[0]
    return out[0] if single else out


# --------------------------------------------------------------------------------------------
# trace


@dataclass(frozen=True)
class RuleFiring:
    index: int
    name: str
    span: Span
    strength: float  # the premise's degree
    activation: float  # strength * weight

    @property
    def fired(self) -> bool:
        return self.activation > 0.0


@dataclass(frozen=True)
class TermActivation:
    term: str
    negated: bool
    activation: float  # aggregated over the rules that feed it


@dataclass(frozen=True)
class OutputTrace:
    name: str
    value: float
    fired: bool
    default_used: bool
    default: float
    activations: tuple[TermActivation, ...]


@dataclass(frozen=True)
class Trace:
    controller: str
    semantics: Semantics
    inputs: tuple[tuple[str, float], ...]
    rules: tuple[RuleFiring, ...]
    outputs: tuple[OutputTrace, ...]

    def fired_rules(self) -> list[RuleFiring]:
        return [r for r in self.rules if r.fired]

    def to_dict(self) -> dict[str, Any]:
        return {
            "controller": self.controller,
            "semantics": self.semantics.value,
            "inputs": dict(self.inputs),
            "outputs": {
                o.name: {
                    "value": _json_float(o.value),
                    "fired": o.fired,
                    "default_used": o.default_used,
                    "default": _json_float(o.default),
                    "activations": {
                        ("not " if a.negated else "") + a.term: a.activation
                        for a in o.activations
                    },
                }
                for o in self.outputs
            },
            "rules": [
                {"index": r.index, "name": r.name, "at": str(r.span), "strength": r.strength,
                 "activation": r.activation}
                for r in self.rules if r.fired
            ],
        }

    def format_text(self) -> str:
        lines = [f"{o.name} = {o.value:.6g}" + (
            f"  (no rule fired: default {o.default:g})" if o.default_used else "")
            for o in self.outputs]
        fired = self.fired_rules()
        lines.append(f"rules fired: {len(fired)} of {len(self.rules)}")
        for r in fired:
            lines.append(f"  {r.span}: {r.name}  strength {r.strength:.6g}"
                         + (f"  activation {r.activation:.6g}"
                            if r.activation != r.strength else ""))
        for o in self.outputs:
            acts = [a for a in o.activations if a.activation > 0]
            if acts:
                lines.append(f"  {o.name}: " + ", ".join(
                    f"{'not ' if a.negated else ''}{a.term} {a.activation:.6g}" for a in acts))
        return "\n".join(lines)


def _json_float(v: float) -> float | None:
    return v if math.isfinite(v) else None


def trace(
    controller: Controller,
    values: Mapping[str, float] | Sequence[float],
    semantics: Semantics = Semantics.STANDARD,
) -> Trace:
    """Evaluate one point and keep every intermediate: rule strengths, term activations, outputs.

    ``values`` maps every input name to its value (or is a sequence in input order).
    """
    if isinstance(values, Mapping):
        missing = [v.name for v in controller.inputs if v.name not in values]
        if missing:
            raise KeyError(f"missing input(s): {', '.join(missing)}")
        xs = [float(values[v.name]) for v in controller.inputs]
    else:
        xs = [float(v) for v in values]
    x = np.array([xs], dtype=np.float64)
    plan = _plan(controller, semantics)
    out, det = _evaluate_block(plan, x, True)
    assert det is not None
    rules = tuple(
        RuleFiring(i, r.name, r.span, float(det.strengths[i, 0]),
                   float(det.strengths[i, 0]) * (r.weight if semantics is Semantics.STANDARD
                                                 or r.weight != 1.0 else 1.0))
        for i, r in enumerate(controller.rules)
    )
    outs = []
    for oi, op in enumerate(plan.outputs):
        var = controller.outputs[oi]
        agg: dict[tuple[int, bool], float] = {}
        use_sum = semantics is Semantics.STANDARD and controller.settings.aggregation == "sum"
        for j, it in enumerate(op.items):
            k = (it.term, it.negated)
            v = float(det.activations[oi][j, 0])
            agg[k] = agg.get(k, 0.0) + v if use_sum else max(agg.get(k, 0.0), v)
        acts = tuple(TermActivation(var.terms[t].name, neg, v) for (t, neg), v in agg.items())
        fired = bool(det.fired[0, oi])
        outs.append(OutputTrace(var.name, float(out[0, oi]), fired,
                                not fired and not math.isnan(out[0, oi]), op.default, acts))
    return Trace(controller.name, semantics,
                 tuple((v.name, xs[i]) for i, v in enumerate(controller.inputs)), rules,
                 tuple(outs))


def rule_strengths(
    controller: Controller,
    inputs: npt.ArrayLike,
    semantics: Semantics = Semantics.STANDARD,
) -> FloatArray:
    """(N, n_rules) firing strength of every rule (weight applied) at each input row."""
    x = np.atleast_2d(np.asarray(inputs, dtype=np.float64))
    plan = _plan(controller, semantics)
    weights = np.array([r.weight for r in controller.rules])
    out = np.empty((x.shape[0], len(controller.rules)))
    for b in range(0, x.shape[0], _BLOCK):
        block = x[b : b + _BLOCK]
        out[b : b + _BLOCK] = (_strengths(plan, _fuzzify(plan, block)) * weights[:, None]).T
    return out
