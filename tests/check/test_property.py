"""Property tests: `lint()` never raises on arbitrary text, in every file role, and every span of
every diagnostic lies inside its file."""

from __future__ import annotations

from pathlib import Path

from checkhelp import INPUTS, OUTPUTS, REFERENCE, RULES, SINGLE
from hexafz.lint import lint
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

REAL_LINES = [
    *(INPUTS + OUTPUTS + RULES + SINGLE).splitlines(),
    "e ZERO triangle -0.05 0 0.05", "e: range -5 5 unit m", "u: default 0.5", "type: sugeno",
    "R9 if e is N and (e is Z or e is not P) then u is N and u is Z with 0.5",
    "# hexafz: ignore[W401]", "# hexafz: ignore-file", "defuzzifier: wavg", "u C constant 1",
    "u L linear 1 2", "e G gaussian 0 0", "e X 1e999 0 0 1", "[outputs]", "[rules]",
]
if REFERENCE.is_dir():
    for f in sorted(REFERENCE.glob("*.fz"))[:6]:
        REAL_LINES += f.read_text().splitlines()[:12]

ROLES = ("i", "o", "r", "single")
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


@st.composite
def mutated_line(draw: st.DrawFn) -> str:
    line = draw(st.sampled_from(REAL_LINES))
    tokens = line.split(" ")
    op = draw(st.sampled_from(["keep", "delete", "duplicate", "swap", "insert", "bytes"]))
    if tokens and op in ("delete", "duplicate", "swap"):
        i = draw(st.integers(0, len(tokens) - 1))
        j = draw(st.integers(0, len(tokens) - 1))
        if op == "delete":
            del tokens[i]
        elif op == "duplicate":
            tokens.insert(i, tokens[i])
        else:
            tokens[i], tokens[j] = tokens[j], tokens[i]
    elif op == "insert":
        tokens.insert(draw(st.integers(0, len(tokens))),
                      draw(st.sampled_from(["if", "is", "not", "(", ")", "and", "or", "then",
                                            "with", ":", "[", "]", '"', "#", "-", "1e", ".",
                                            "\t", "\r", "\ufeff", "nan", "inf", "-0"])))
    line = " ".join(tokens)
    if op == "bytes":
        raw = bytearray(line.encode())
        for _ in range(draw(st.integers(1, 3))):
            pos = draw(st.integers(0, len(raw)))
            raw[pos:pos] = bytes([draw(st.integers(1, 255))])
        line = raw.decode("utf-8", errors="replace")
    return line


mutated_text = st.lists(mutated_line(), max_size=12).map("\n".join)
newline = st.sampled_from(["\n", "\r\n", ""])


def _write(d: Path, role: str, body: str) -> str:
    """A controller with ``body`` as the file of ``role``; the others clean."""
    d.mkdir(parents=True, exist_ok=True)
    if role == "single":
        (d / "one.fz").write_text(body, encoding="utf-8", newline="")
        return str(d / "one.fz")
    files = {"i": INPUTS, "o": OUTPUTS, "r": RULES}
    files[role] = body
    for r, text in files.items():
        (d / f"fz_{r}_p.fz").write_text(text, encoding="utf-8", newline="")
    return str(d / "fz_r_p.fz")


def _check_spans(paths: list[str]) -> None:
    run = lint(paths)
    for d in run.diagnostics:
        s = d.span
        source = run.sources.get(s.file)
        if source is None:  # I/O findings: the whole-file position
            assert (s.line, s.column) == (1, 1)
            continue
        lines = source.text.split("\n")
        n = len(lines)
        # a start column may sit one past the line's end (a "line ends too early" caret); the
        # end column is exclusive, so it may be one further
        for line, col, slack in ((s.line, s.column, 1), (s.end_line, s.end_column, 2)):
            assert 1 <= line <= n + 1, (d, n)
            width = len(lines[line - 1].rstrip("\r")) if line <= n else 0
            assert 1 <= col <= width + slack, (d, width)
        assert (s.line, s.column) <= (s.end_line, s.end_column), d
        for r in d.related:
            assert r.span.line >= 1 and r.span.column >= 1


@SETTINGS
@given(body=st.text(max_size=300), role=st.sampled_from(ROLES))
def test_random_text_never_raises(body: str, role: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        body = body.replace("\x00", "")  # NULs are E002, tested elsewhere
        _check_spans([_write(Path(d), role, body)])


@SETTINGS
@given(body=mutated_text, role=st.sampled_from(ROLES), end=newline)
def test_mutated_lines_never_raise(body: str, role: str, end: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        _check_spans([_write(Path(d), role, body + end)])


@SETTINGS
@given(data=st.binary(max_size=200), role=st.sampled_from(ROLES))
def test_random_bytes_never_raise(data: bytes, role: str) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = _write(Path(d), role, "")
        target = path if role in ("r", "single") else path.replace("_r_", f"_{role}_")
        Path(target).write_bytes(data)
        _check_spans([path])
