"""Every construct of grammars/fz.lark parses to the right AST with the right spans; syntax
errors are all reported in one run, each at its line:column with what was expected."""

from __future__ import annotations

from pathlib import Path

import pytest
from checkhelp import INPUTS, OUTPUTS, run_cli, write_demo
from hexafz import ast
from hexafz.parse import parse
from hexafz.source import SourceFile, Span


def p(text: str) -> tuple[ast.FzFile, list[str]]:
    tree, diags = parse(SourceFile.from_text("t.fz", text))
    return tree, [f"{d.span.line}:{d.span.column} {d.code} {d.message}" for d in diags]


def one(text: str) -> ast.Statement:
    tree, errors = p(text)
    assert errors == []
    (st,) = tree.statements
    return st


def sp(line: int, col: int, end_col: int) -> Span:
    return Span("t.fz", line, col, line, end_col)


def test_legacy_term_line() -> None:
    st = one("uavZ_error NFAR -1001 -3 -3 -1.5\n")
    assert isinstance(st, ast.TermDef)
    assert (st.variable.text, st.term.text, st.shape) == ("uavZ_error", "NFAR", None)
    assert [n.value for n in st.params] == [-1001.0, -3.0, -3.0, -1.5]
    assert st.variable.span == sp(1, 1, 11)
    assert st.term.span == sp(1, 12, 16)
    assert [n.span.column for n in st.params] == [17, 23, 26, 29]
    assert st.span == sp(1, 1, 33)


@pytest.mark.parametrize(("text", "value"), [
    ("+0.174533", 0.174533), ("-1001", -1001.0), ("1e6", 1e6), ("1000000", 1e6), ("0", 0.0),
    ("-.5", -0.5), ("2.", 2.0), ("6.283185", 6.283185), ("1E-3", 1e-3), ("-2.5e+2", -250.0),
])
def test_numbers(text: str, value: float) -> None:
    st = one(f"x A {text} 0 0 0")
    assert isinstance(st, ast.TermDef)
    assert st.params[0].value == value
    assert st.params[0].text == text
    assert st.params[0].span == sp(1, 5, 5 + len(text))


def test_named_shape() -> None:
    st = one("e ZERO triangle -0.05 0 0.05\n")
    assert isinstance(st, ast.TermDef)
    assert st.shape is not None and st.shape.text == "triangle"
    assert st.shape.span == sp(1, 8, 16)
    assert [n.value for n in st.params] == [-0.05, 0.0, 0.05]


def test_declaration() -> None:
    st = one('speed: range -5 5 unit "m/s" default 0.5\n')
    assert isinstance(st, ast.Decl)
    assert st.key.text == "speed" and st.key.span == sp(1, 1, 6)
    kinds = [(type(v).__name__, v.text) for v in st.values]
    assert kinds == [("Name", "range"), ("Number", "-5"), ("Number", "5"), ("Name", "unit"),
                     ("String", "m/s"), ("Name", "default"), ("Number", "0.5")]
    assert st.values[4].span == sp(1, 24, 29)


@pytest.mark.parametrize("setting", ["type: sugeno", "and: prod", "or: probor",
                                     "implication: prod", "aggregation: sum",
                                     "defuzzifier: centroid", "default: -1"])
def test_settings(setting: str) -> None:
    st = one(setting)
    assert isinstance(st, ast.Decl)
    assert st.key.text == setting.split(":")[0]
    assert len(st.values) == 1


def test_section() -> None:
    st = one("  [inputs]  ")
    assert isinstance(st, ast.Section)
    assert st.name.text == "inputs" and st.name.span == sp(1, 4, 10)
    assert st.span == sp(1, 3, 11)


def _rule(text: str) -> ast.RuleDef:
    st = one(text)
    assert isinstance(st, ast.RuleDef)
    return st


def _shape(e: ast.Expr) -> object:
    if isinstance(e, ast.Premise):
        return f"{e.variable.text}{'!' if e.negated else ''}={e.term.text}"
    return ("and" if isinstance(e, ast.AndExpr) else "or", [_shape(i) for i in e.items])


def test_simple_rule_spans() -> None:
    r = _rule("R1 if e is N and v is SLOW then o is PMID")
    assert r.name.span == sp(1, 1, 3)
    assert _shape(r.premise) == ("and", ["e=N", "v=SLOW"])
    assert isinstance(r.premise, ast.AndExpr)
    assert r.premise.span == sp(1, 7, 27)
    assert r.premise.items[1].span == sp(1, 18, 27)
    (c,) = r.consequents
    assert (c.variable.text, c.term.text, c.negated) == ("o", "PMID", False)
    assert c.span == sp(1, 33, 42)
    assert r.weight is None


@pytest.mark.parametrize("text", [
    "R1 IF e IS N AND v IS S THEN o IS P", "R1 If e Is N aNd v iS S tHeN o is P",
    "R1 if e is N and v is S then o is P",
])
def test_keywords_in_any_case(text: str) -> None:
    r = _rule(text)
    assert _shape(r.premise) == ("and", ["e=N", "v=S"])


def test_and_binds_tighter_than_or() -> None:
    r = _rule("R if a is X or b is Y and c is Z then o is P")
    assert _shape(r.premise) == ("or", ["a=X", ("and", ["b=Y", "c=Z"])])
    r = _rule("R if a is X and b is Y or c is Z then o is P")
    assert _shape(r.premise) == ("or", [("and", ["a=X", "b=Y"]), "c=Z"])


def test_parentheses_and_not() -> None:
    r = _rule("R1 if e is NEAR and (v is SLOW or v is not FAST) then o is PMID")
    assert _shape(r.premise) == ("and", ["e=NEAR", ("or", ["v=SLOW", "v!=FAST"])])
    assert isinstance(r.premise, ast.AndExpr)
    inner = r.premise.items[1]
    assert inner.span == sp(1, 22, 48)  # the or inside the parentheses
    r = _rule("R2 if ((a is X)) then o is not P")
    assert _shape(r.premise) == "a=X"
    assert r.consequents[0].negated


def test_several_consequents_and_weight() -> None:
    r = _rule("R1 if e is N then o is PMID and p is ZERO with 0.5")
    assert [(c.variable.text, c.term.text) for c in r.consequents] == [("o", "PMID"),
                                                                     ("p", "ZERO")]
    assert r.weight is not None and r.weight.value == 0.5
    assert r.weight.span == sp(1, 48, 51)


def test_comments_blank_lines_tabs_anywhere() -> None:
    text = ("# heading\n\n   # indented\ne\tN -1 0 0 1   # trailing\n\t\n"
            "R1 if e is N then o is P# tight\n#\n")
    tree, errors = p(text)
    assert errors == []
    assert [type(s).__name__ for s in tree.statements] == ["TermDef", "RuleDef"]
    td, rd = tree.statements
    assert isinstance(td, ast.TermDef) and td.term.span == sp(4, 3, 4)
    assert rd.span.line == 6


def test_crlf_bom_and_no_final_newline() -> None:
    text = "\ufeffe N -1 0 0 1\r\ne Z 0 1 1 2\r\nR1 if e is N then o is P"
    src = SourceFile.from_text("t.fz", text)
    tree, diags = parse(src)
    assert diags == []
    a, b, c = tree.statements
    assert isinstance(a, ast.TermDef) and a.variable.span == sp(1, 1, 2)  # BOM not counted
    assert isinstance(b, ast.TermDef) and b.params[3].span == sp(2, 11, 12)  # CR not in a token
    assert isinstance(c, ast.RuleDef) and c.consequents[0].term.text == "P"
    assert c.span == sp(3, 1, 25)


def test_every_syntax_error_in_one_run() -> None:
    text = ("e N -1 0 0 1\n"
            "R1 if e N then o is P\n"        # 'is' missing
            "e Z 0 1 1 2\n"
            "R2 if e is Z then\n"            # consequent missing
            "R3 if e is Z & o is P\n"        # a character no token starts with
            "[inputs\n"                      # section not closed
            "R4 e is Z then o is P\n")       # 'if' missing: read as a term line 'R4 e is ...'
    tree, errors = p(text)
    assert errors == [
        "2:9 E100 unexpected name 'N'; expected 'is'",
        "4:18 E100 line ends too early; expected a name",
        "5:14 E101 unexpected character '&'; expected ')', 'and', 'or' or 'then'",
        "6:8 E100 line ends too early; expected ']'",
        "7:9 E100 unexpected name 'Z'; expected a number",
    ]
    # the good lines are kept
    assert [s.span.line for s in tree.statements] == [1, 3]


def test_syntax_errors_through_the_cli(tmp_path: Path) -> None:
    write_demo(tmp_path, rules="R1 if e is N then u is N\nR2 if e Z then u is Z\nR3 if e is\n")
    r = run_cli(["check", "."], tmp_path)
    assert [x for x in r.stdout.splitlines() if "E100" in x] == [
        "fz_r_demo.fz:2:9: E100 error: unexpected name 'Z'; expected 'is'",
        "fz_r_demo.fz:3:11: E100 error: line ends too early; expected 'not' or a name",
    ]
    assert r.exit_code == 1


def test_misspelt_if_reads_as_a_rule_error(tmp_path: Path) -> None:
    write_demo(tmp_path, rules="R1 iff e is N then u is N\nR2 iff\n")
    r = run_cli(["check", "."], tmp_path)
    assert "fz_r_demo.fz:2:4: E100 error: unexpected name 'iff'; expected 'if'" in r.stdout
    assert "hint: did you mean 'if'?" in r.stdout


def test_a_whole_controller_in_every_style(tmp_path: Path) -> None:
    """Keywords in any case, tabs, CRLF, a BOM, comments and no final newline: all clean."""
    inputs = "\ufeff# inputs\r\n" + INPUTS.replace(" ", "\t", 1).replace("\n", "\r\n")
    rules = ("R1 IF e IS N THEN u IS N  # shouting\n\n  # a group\n"
             "R2 if (e is Z) then u is Z with 1\nR3 If e Is P Then u Is P")
    write_demo(tmp_path, inputs=inputs, outputs=OUTPUTS, rules=rules)
    r = run_cli(["check", "--strict", "."], tmp_path)
    assert r.stdout == ""
    assert r.exit_code == 0
