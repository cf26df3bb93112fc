"""Parse .fz text into the AST, collecting every syntax error of a file in one run.

The whole file is parsed in one go (the fast path). When that fails, each line is parsed on its
own with the grammar's ``line`` start symbol: the language is line-oriented, so this recovers
exactly, reports each broken line once at its own line:column, and keeps every good line.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from typing import Final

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
    """The file's AST (every line that parsed) and its syntax diagnostics.

    Each line is a statement. The common shapes (term lines and flat ``and`` rules) are read by
    a direct tokenizer that builds the same AST, spans included, as the grammar would; any
    other line goes to the lark parser, which stays the definition of the language (the tests
    check that both paths agree). A broken line is reported at its own line:column and every
    other line is kept, so one run reports every syntax error of a file.
    """
    return _parse_lines(source, fast=True)


def parse_with_grammar(source: SourceFile) -> tuple[ast.FzFile, list[Diagnostic]]:
    """The reference path: every line through lark (what :func:`parse` must agree with)."""
    return _parse_lines(source, fast=False)


def _parse_lines(source: SourceFile, fast: bool) -> tuple[ast.FzFile, list[Diagnostic]]:
    statements: list[ast.Statement] = []
    diagnostics: list[Diagnostic] = []
    lark: Lark | None = None
    path = source.path
    for index, raw in enumerate(source.text.split("\n")):
        text = raw.rstrip("\r")
        if not text or text.isspace():
            continue
        if fast:
            quick = fast_statement(path, index, text)
            if quick is _COMMENT:
                continue
            if quick is not None:
                statements.append(quick)
                continue
        if lark is None:
            lark = parser()
        try:
            tree = lark.parse(text, start="line")
        except UnexpectedInput as exc:
            diagnostics.append(_syntax_diagnostic(path, index, text, exc))
            continue
        statements.extend(_Builder(path, index).statements(tree))
    return ast.FzFile(path, tuple(statements)), diagnostics


# -- the direct tokenizer for the common line shapes ----------------------------------------
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*\Z")
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\Z")
_KEYWORDS = frozenset({"if", "then", "is", "not", "and", "or", "with"})
_SPECIAL = re.compile(r'[():\[\]"\v\x1c-\x1f]')
#: token -> is it a name (and not a keyword)? Tokens repeat a lot, so remember the answer.
_IS_NAME: dict[str, bool] = {}
_NOWHERE = Span("", 0, 0, 0, 0)
_new_tuple = tuple.__new__
#: marker: the line holds only a comment
_COMMENT: Final = ast.Section(ast.Name("", _NOWHERE), _NOWHERE)

Word = tuple[int, str]  # (1-based column, text)


def fast_statement(path: str, index: int, text: str) -> ast.Statement | None:
    """The statement on line ``index`` (0-based), or None when it needs the full grammar."""
    hash_at = text.find("#")
    body = text if hash_at < 0 else text[:hash_at]
    if not body.isascii() or _SPECIAL.search(body):
        return None  # str.split knows more whitespace than the grammar does
    words: list[Word] = []
    pos = 0
    for token in body.split():
        pos = body.index(token, pos)
        words.append((pos + 1, token))
        pos += len(token)
    if not words:
        return _COMMENT
    line = index + 1
    if len(words) >= 2 and words[1][1].lower() == "if":
        return _fast_rule(path, line, words)
    return _fast_term(path, line, words)


def _span(path: str, line: int, col: int, end: int) -> Span:
    # tuple.__new__ skips NamedTuple's Python-level constructor: this runs per token
    return _new_tuple(Span, (path, line, col, line, end))


def _name(path: str, line: int, word: Word) -> ast.Name | None:
    col, text = word
    ok = _IS_NAME.get(text)
    if ok is None:
        ok = _IS_NAME[text] = bool(_NAME.match(text)) and text.lower() not in _KEYWORDS
        if len(_IS_NAME) > 100_000:
            _IS_NAME.clear()
    if not ok:
        return None
    return ast.Name(text, _span(path, line, col, col + len(text)))


def _number(path: str, line: int, word: Word) -> ast.Number | None:
    col, text = word
    if not _NUMBER.match(text):
        return None
    return ast.Number(float(text), text, _span(path, line, col, col + len(text)))


def _whole(path: str, line: int, words: list[Word]) -> Span:
    last_col, last = words[-1]
    return _span(path, line, words[0][0], last_col + len(last))


def _fast_term(path: str, line: int, words: list[Word]) -> ast.Statement | None:
    if len(words) < 2:
        return None
    var = _name(path, line, words[0])
    term = _name(path, line, words[1])
    if var is None or term is None:
        return None
    rest = words[2:]
    shape = None
    if rest and not _NUMBER.match(rest[0][1]):
        shape = _name(path, line, rest[0])
        if shape is None:
            return None
        rest = rest[1:]
    params = []
    for w in rest:
        number = _number(path, line, w)
        if number is None:
            return None
        params.append(number)
    return ast.TermDef(var, term, shape, tuple(params), _whole(path, line, words))


def _clause(path: str, line: int, words: list[Word], i: int
            ) -> tuple[ast.Name, ast.Name, bool, Span, int] | None:
    """``var is [not] TERM`` at word ``i``: its parts and the index after it."""
    n = len(words)
    if i + 2 >= n + 1 or i + 1 >= n:
        return None
    var = _name(path, line, words[i])
    if var is None or words[i + 1][1].lower() != "is":
        return None
    j = i + 2
    negated = j < n and words[j][1].lower() == "not"
    if negated:
        j += 1
    if j >= n:
        return None
    term = _name(path, line, words[j])
    if term is None:
        return None
    return var, term, negated, _span(path, line, var.span.column, term.span.end_column), j + 1


def _fast_rule(path: str, line: int, words: list[Word]) -> ast.Statement | None:
    name = _name(path, line, words[0])
    if name is None:
        return None
    n = len(words)
    i = 2
    premises: list[ast.Premise] = []
    while True:
        c = _clause(path, line, words, i)
        if c is None or c[4] >= n:
            return None
        premises.append(ast.Premise(c[0], c[1], c[2], c[3]))
        kw = words[c[4]][1].lower()
        i = c[4] + 1
        if kw == "then":
            break
        if kw != "and":
            return None  # 'or' and anything unusual: the grammar handles precedence
    consequents: list[ast.ConsequentDef] = []
    weight: ast.Number | None = None
    while True:
        c = _clause(path, line, words, i)
        if c is None:
            return None
        consequents.append(ast.ConsequentDef(c[0], c[1], c[2], c[3]))
        i = c[4]
        if i >= n:
            break
        kw = words[i][1].lower()
        if kw == "and":
            i += 1
            continue
        if kw == "with" and i + 2 == n:
            weight = _number(path, line, words[i + 1])
            if weight is None:
                return None
            break
        return None
    premise: ast.Expr = premises[0] if len(premises) == 1 else ast.AndExpr(
        tuple(premises),
        _span(path, line, premises[0].span.column, premises[-1].span.end_column))
    return ast.RuleDef(name, premise, tuple(consequents), weight, _whole(path, line, words))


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
