"""Parse .fz text into the AST, collecting every syntax error of a file in one run.

The whole file is parsed in one go (the fast path). When that fails, each line is parsed on its
own with the grammar's ``line`` start symbol: the language is line-oriented, so this recovers
exactly, reports each broken line once at its own line:column, and keeps every good line.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from hexafz import ast
from hexafz.diagnostics import Diagnostic
from hexafz.source import SourceFile, Span

GRAMMAR_PATH = Path(__file__).resolve().parent.parent / "grammars" / "fz.lark"

_TERMINAL_WORDS = {
    "NAME": "a name",
    "SIGNED_NUMBER": "a number",
    "STRING": "a quoted string",
    "_IF": "'if'",
    "_THEN": "'then'",
    "_IS": "'is'",
    "NOT": "'not'",
    "_AND": "'and'",
    "_OR": "'or'",
    "_WITH": "'with'",
    "LPAR": "'('",
    "RPAR": "')'",
    "LSQB": "'['",
    "RSQB": "']'",
    "COLON": "':'",
    "_NL": "end of line",
    "$END": "end of file",
}


def _grammar_text() -> str:
    try:
        return GRAMMAR_PATH.read_text(encoding="utf-8")
    except OSError:
        # installed without the source tree: the grammar ships as package data
        from importlib.resources import files

        return (files("hexafz") / "fz.lark").read_text(encoding="utf-8")


@lru_cache(maxsize=1)
def parser() -> Lark:
    return Lark(
        _grammar_text(),
        start=["file", "line"],
        parser="lalr",
        lexer="contextual",
        propagate_positions=True,
        maybe_placeholders=True,
        cache=False,
    )


def parse(source: SourceFile) -> tuple[ast.FzFile, list[Diagnostic]]:
    """The file's AST (every line that parsed) and its syntax diagnostics."""
    try:
        tree = parser().parse(source.text, start="file")
    except UnexpectedInput:
        return _parse_by_line(source)
    builder = _Builder(source.path, 0)
    return ast.FzFile(source.path, tuple(builder.statements(tree))), []


def _parse_by_line(source: SourceFile) -> tuple[ast.FzFile, list[Diagnostic]]:
    statements: list[ast.Statement] = []
    diagnostics: list[Diagnostic] = []
    lark = parser()
    for index, raw in enumerate(source.text.split("\n")):
        text = raw.rstrip("\r")
        if not text.strip():
            continue
        try:
            tree = lark.parse(text, start="line")
        except UnexpectedInput as exc:
            diagnostics.append(_syntax_diagnostic(source.path, index, text, exc))
            continue
        statements.extend(_Builder(source.path, index).statements(tree))
    return ast.FzFile(source.path, tuple(statements)), diagnostics


def _describe_expected(expected: set[str] | frozenset[str]) -> str:
    words = sorted({_TERMINAL_WORDS.get(t, t.lower()) for t in expected if t != "_NL"})
    if not words:
        return "end of line"
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _syntax_diagnostic(path: str, line_index: int, text: str, exc: UnexpectedInput) -> Diagnostic:
    line = line_index + 1
    if isinstance(exc, UnexpectedCharacters):
        col = exc.column
        ch = text[col - 1] if 0 < col <= len(text) else "?"
        return Diagnostic(
            "E101",
            f"unexpected character {ch!r}; expected {_describe_expected(exc.allowed or set())}",
            Span(path, line, col, line, col + 1),
        )
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        expected = _describe_expected(exc.expected)
        if token.type in ("$END", "_NL"):
            col = len(text.rstrip()) + 1
            return Diagnostic(
                "E100",
                f"line ends too early; expected {expected}",
                Span(path, line, col, line, col + 1),
                hint=_hint_for(exc.expected),
            )
        col = token.column or 1
        end = token.end_column or col + len(str(token))
        return Diagnostic(
            "E100",
            f"unexpected {_found_word(token.type)} {str(token)!r}; expected {expected}",
            Span(path, line, col, line, end),
            hint=_hint_for(exc.expected),
        )
    if isinstance(exc, UnexpectedEOF):
        col = len(text.rstrip()) + 1
        return Diagnostic(
            "E100",
            f"line ends too early; expected {_describe_expected(set(exc.expected))}",
            Span(path, line, col, line, col + 1),
        )
    return Diagnostic("E100", "syntax error", Span(path, line, 1, line, len(text) + 1))


def _found_word(terminal: str) -> str:
    """'name' for NAME, as in "unexpected name 'x'" (the table's words carry an article)."""
    word = _TERMINAL_WORDS.get(terminal, terminal.lower())
    for article in ("a ", "an "):
        if word.startswith(article):
            return word[len(article):]
    return word


def _hint_for(expected: set[str] | frozenset[str]) -> str | None:
    if "_IS" in expected:
        return "a premise or consequent reads 'variable is TERM'"
    if "_THEN" in expected and "_AND" in expected:
        return "join premises with 'and' or 'or', then give the consequent after 'then'"
    return None


class _Builder:
    """Parse tree -> AST, shifting line numbers by ``line_offset`` (for per-line parses)."""

    def __init__(self, path: str, line_offset: int) -> None:
        self.path = path
        self.offset = line_offset

    def _span_tok(self, tok: Token) -> Span:
        line = (tok.line or 1) + self.offset
        end_line = (tok.end_line or tok.line or 1) + self.offset
        col = tok.column or 1
        return Span(self.path, line, col, end_line, tok.end_column or col + len(tok))

    def _span_tree(self, tree: Tree[Token]) -> Span:
        m = tree.meta
        return Span(
            self.path, m.line + self.offset, m.column, m.end_line + self.offset, m.end_column
        )

    def name(self, tok: Token) -> ast.Name:
        return ast.Name(str(tok), self._span_tok(tok))

    def number(self, tree: Tree[Token]) -> ast.Number:
        tok = tree.children[0]
        assert isinstance(tok, Token)
        return ast.Number(float(tok), str(tok), self._span_tok(tok))

    def statements(self, tree: Tree[Token]) -> list[ast.Statement]:
        out: list[ast.Statement] = []
        for child in tree.children:
            if isinstance(child, Tree):
                out.append(self.statement(child))
        return out

    def statement(self, tree: Tree[Token]) -> ast.Statement:
        kind = tree.data
        ch = tree.children
        span = self._span_tree(tree)
        if kind == "term_def":
            var, term, shape, *params = ch
            assert isinstance(var, Token) and isinstance(term, Token)
            return ast.TermDef(
                self.name(var),
                self.name(term),
                self.name(shape) if isinstance(shape, Token) else None,
                tuple(self.number(p) for p in params if isinstance(p, Tree)),
                span,
            )
        if kind == "decl":
            key, *values = ch
            assert isinstance(key, Token)
            out: list[ast.Name | ast.Number | ast.String] = []
            for v in values:
                if isinstance(v, Tree):
                    out.append(self.number(v))
                elif isinstance(v, Token) and v.type == "STRING":
                    out.append(ast.String(str(v)[1:-1], self._span_tok(v)))
                elif isinstance(v, Token):
                    out.append(self.name(v))
            return ast.Decl(self.name(key), tuple(out), span)
        if kind == "rule":
            name, premise, *rest = ch
            assert isinstance(name, Token) and isinstance(premise, Tree)
            consequents: list[ast.ConsequentDef] = []
            weight: ast.Number | None = None
            for r in rest:
                if not isinstance(r, Tree):
                    continue
                if r.data == "consequent":
                    var, neg, term = r.children
                    assert isinstance(var, Token) and isinstance(term, Token)
                    consequents.append(
                        ast.ConsequentDef(
                            self.name(var), self.name(term), neg is not None, self._span_tree(r)
                        )
                    )
                elif r.data == "weight":
                    w = r.children[0]
                    assert isinstance(w, Tree)
                    weight = self.number(w)
            return ast.RuleDef(self.name(name), self.expr(premise), tuple(consequents), weight, span)
        if kind == "section":
            (name_tok,) = ch
            assert isinstance(name_tok, Token)
            return ast.Section(self.name(name_tok), span)
        raise AssertionError(f"unexpected statement {kind}")

    def expr(self, tree: Tree[Token]) -> ast.Expr:
        span = self._span_tree(tree)
        if tree.data == "premise":
            var, neg, term = tree.children
            assert isinstance(var, Token) and isinstance(term, Token)
            return ast.Premise(self.name(var), self.name(term), neg is not None, span)
        items = tuple(self.expr(c) for c in tree.children if isinstance(c, Tree))
        if tree.data == "and_expr":
            return ast.AndExpr(items, span)
        if tree.data == "or_expr":
            return ast.OrExpr(items, span)
        raise AssertionError(f"unexpected expression {tree.data}")


def is_finite(number: ast.Number) -> bool:
    return math.isfinite(number.value)
