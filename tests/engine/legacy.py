"""Test helpers: the original .fz files read with str.split, and an independent legacy engine.

Both are written straight from NOTES sections 2 and 4 (scalar, loop-based, no numpy), so that the
vectorised engine in hexafz.infer is checked against code that shares nothing with it.
"""

from __future__ import annotations

import os
from pathlib import Path

from hexafz.model import And, Consequent, Controller, Is, Rule, Shape, Term, Variable
from hexafz.source import Span

REFERENCE = Path(
    os.environ.get("HEXAFZ_REFERENCE", Path(__file__).resolve().parents[3] / "shared" / "reference"
                   / "hexaplus_tutorial")
)
NAMES = ("stabX", "stabY", "stabZ", "stab_yaw", "hnav")


def have_reference() -> bool:
    return all((REFERENCE / f"HexaPlus_{k}_{n}.fz").is_file() for n in NAMES for k in "ior")


def _variables(path: Path) -> list[Variable]:
    groups: list[tuple[str, list[Term]]] = []
    for no, raw in enumerate(path.read_text().splitlines(), 1):
        line = " ".join(raw.split(" ")).strip()
        if not line or line.startswith("#"):
            continue
        tok = line.split()
        name, term = tok[0], tok[1]
        a, b, c, d = (float(t) for t in tok[2:6])
        span = Span(str(path), no, 1, no, len(raw) + 1)
        t = Term(term, Shape("trapezoid", (a, b, c, d)), span)
        if groups and groups[-1][0] == name:
            groups[-1][1].append(t)
        else:
            groups.append((name, [t]))
    out = []
    for name, terms in groups:
        ps = [p for t in terms for p in t.shape.params]
        out.append(Variable(name, tuple(terms), (min(ps), max(ps)), False, terms[0].span))
    return out


def load_legacy(name: str) -> Controller:
    """The original controller ``name`` (e.g. 'stabZ') as a model, parsed with str.split."""
    ins = _variables(REFERENCE / f"HexaPlus_i_{name}.fz")
    outs = _variables(REFERENCE / f"HexaPlus_o_{name}.fz")
    rpath = REFERENCE / f"HexaPlus_r_{name}.fz"
    rules = []
    for no, raw in enumerate(rpath.read_text().splitlines(), 1):
        tok = raw.split()
        if not tok or tok[0].startswith("#"):
            continue
        span = Span(str(rpath), no, 1, no, len(raw) + 1)
        then = [t.lower() for t in tok].index("then")
        prem = []
        i = 2
        while i < then:
            vi = [v.name for v in ins].index(tok[i])
            prem.append(Is(vi, ins[vi].term_index(tok[i + 2]), False, span))
            i += 4
        ov = [v.name for v in outs].index(tok[then + 1])
        cons = Consequent(ov, outs[ov].term_index(tok[then + 3]), False, span)
        premise = prem[0] if len(prem) == 1 else And(tuple(prem), span)
        rules.append(Rule(tok[0], premise, (cons,), 1.0, span))
    return Controller(name, tuple(ins), tuple(outs), tuple(rules),
                      sources=tuple(str(REFERENCE / f"HexaPlus_{k}_{name}.fz") for k in "ior"))


# ---- the independent legacy engine (NOTES section 4), one point at a time ----------------


def _degree(x: float, a: float, b: float, c: float, d: float) -> float:
    d1 = x - a
    d2 = d - x
    if d1 <= 0 or d2 <= 0:
        return 0.0
    left = d1 / (b - a) if b != a else float("inf")
    right = d2 / (d - c) if d != c else float("inf")
    return min(left, right, 1.0)


def legacy_eval(ctrl: Controller, xs: list[float]) -> list[float]:
    deg: dict[tuple[int, int], float] = {}
    for i, v in enumerate(ctrl.inputs):
        for t, term in enumerate(v.terms):
            deg[(i, t)] = _degree(xs[i], *term.shape.params)
    out_deg: dict[tuple[int, int], float] = {}
    for rule in ctrl.rules:
        for c in rule.consequents:
            out_deg[(c.variable, c.term)] = 0.0
    for rule in ctrl.rules:
        strength = 1.0
        leaves = [rule.premise] if isinstance(rule.premise, Is) else list(rule.premise.items)
        for leaf in leaves:
            assert isinstance(leaf, Is)
            strength = min(strength, deg[(leaf.variable, leaf.term)])
        for c in rule.consequents:
            out_deg[(c.variable, c.term)] = max(out_deg[(c.variable, c.term)], strength)
    res = []
    for o, var in enumerate(ctrl.outputs):
        num = 0.0
        den = 0.0
        for t, term in enumerate(var.terms):
            h = out_deg.get((o, t), 0.0)
            a, b, c, d = term.shape.params
            bottom = d - a
            top = bottom - h * (d - c) - h * (b - a)
            area = h * (bottom + top) / 2
            num += area * (a + (d - a) / 2)
            den += area
        res.append(num / den if den != 0 else 0.0)
    return res
