"""The parser's direct tokenizer must build exactly the AST (spans included) and diagnostics
that the lark grammar builds, on every line it accepts."""

from __future__ import annotations

from pathlib import Path

from checkhelp import REFERENCE
from hexafz.parse import fast_statement, parse, parse_with_grammar
from hexafz.source import SourceFile
from hypothesis import given, settings
from hypothesis import strategies as st
from test_property import REAL_LINES, mutated_line

ROOT = Path(__file__).resolve().parents[2]


def corpus() -> list[Path]:
    files = sorted((ROOT / "fz").glob("*.fz")) + sorted((ROOT / "tests" / "golden").rglob("*.fz"))
    if REFERENCE.is_dir():
        files += sorted(REFERENCE.glob("*.fz"))
    return files


def test_both_paths_agree_on_every_committed_file() -> None:
    files = corpus()
    assert len(files) > 60
    accepted = 0
    for f in files:
        source = SourceFile.read(f)
        assert parse(source) == parse_with_grammar(source), f
        accepted += sum(fast_statement(str(f), i, line) is not None
                        for i, line in enumerate(source.text.split("\n")) if line.strip())
    assert accepted > 300  # the fast path really is the one taken for ordinary lines


@settings(max_examples=300, deadline=None)
@given(st.lists(mutated_line(), min_size=1, max_size=6))
def test_both_paths_agree_on_mutated_lines(lines: list[str]) -> None:
    source = SourceFile.from_text("m.fz", "\n".join(lines))
    assert parse(source) == parse_with_grammar(source)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.sampled_from(list(" \t\f\v\u00a0#():x1.-e+ifthenisandornotwith")),
               max_size=40))
def test_both_paths_agree_on_odd_characters(text: str) -> None:
    source = SourceFile.from_text("m.fz", text)
    assert parse(source) == parse_with_grammar(source)


def test_real_lines_are_taken_by_the_fast_path() -> None:
    plain = [ln for ln in REAL_LINES if ln and not ln.lstrip().startswith(("#", "["))
             and ":" not in ln and "(" not in ln]
    assert plain
    assert all(fast_statement("m.fz", 0, ln) is not None for ln in plain if " or " not in ln)
