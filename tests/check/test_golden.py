"""One minimal golden input per diagnostic code, and its exact expected `hexafz check` output.

Each ``tests/golden/<CODE>/`` holds the .fz files, an optional ``args`` file (the arguments to
``hexafz check``, default ``.``), ``expected.txt`` (the exact text-format stdout) and
``expected_exit``. The directory is copied to a temporary directory and checked from there, so
paths in the output are relative and no pyproject.toml of this repository is picked up.

Regenerate the expected files with ``HEXAFZ_REGEN=1 pytest tests/check/test_golden.py`` and
then read every changed file: a golden that records wrong behaviour is a defect.
"""

from __future__ import annotations

import os
import shlex
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner
from hexafz.cli import main
from hexafz.diagnostics import CODES
from hexafz.source import MAX_FILE_BYTES

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
REGEN = os.environ.get("HEXAFZ_REGEN") == "1"


def _binary(d: Path) -> None:
    # a .fz name, but bytes no text editor wrote: NULs and invalid UTF-8
    (d / "binary.fz").write_bytes(b"e N -1 0 0 1\n\x00\x01\x02\xff\xfe garbage\n")


def _huge(d: Path) -> None:
    # valid text, a 10 MiB comment block: refused on size before it is read
    line = b"# " + b"x" * 1021 + b"\n"
    (d / "huge.fz").write_bytes(line * (10 * 1024))


#: inputs too awkward to commit: written into the copy of the golden directory before the run
GENERATED: dict[str, Callable[[Path], None]] = {"E002": _binary, "E003": _huge}


def golden_dirs() -> list[Path]:
    return sorted(p for p in GOLDEN.iterdir() if p.is_dir())


def run_golden(src: Path, work: Path) -> tuple[str, int]:
    shutil.copytree(src, work, dirs_exist_ok=True,
                    ignore=shutil.ignore_patterns("expected.txt", "expected_exit", "args"))
    gen = GENERATED.get(src.name)
    if gen is not None:
        gen(work)
    args_file = src / "args"
    args = shlex.split(args_file.read_text()) if args_file.exists() else ["."]
    runner = CliRunner()
    cwd = Path.cwd()
    os.chdir(work)
    try:
        result = runner.invoke(main, ["check", *args], catch_exceptions=False)
    finally:
        os.chdir(cwd)
    return result.stdout, result.exit_code


def test_every_code_has_a_golden() -> None:
    have = {p.name for p in golden_dirs()}
    assert set(CODES) - have == set(), "codes without a golden directory"
    assert have - set(CODES) == set(), "golden directories for unregistered codes"


def test_generated_inputs_are_as_described(tmp_path: Path) -> None:
    _huge(tmp_path)
    assert (tmp_path / "huge.fz").stat().st_size == 10 * 1024 * 1024 > MAX_FILE_BYTES
    _binary(tmp_path)
    assert b"\x00" in (tmp_path / "binary.fz").read_bytes()


@pytest.mark.parametrize("src", golden_dirs(), ids=lambda p: p.name)
def test_golden(src: Path, tmp_path: Path) -> None:
    stdout, code = run_golden(src, tmp_path / "work")
    expected_txt = src / "expected.txt"
    expected_exit = src / "expected_exit"
    if REGEN:
        expected_txt.write_text(stdout, encoding="utf-8")
        expected_exit.write_text(f"{code}\n")
    # the code the directory is named for is reported, as a diagnostic of its own
    assert f": {src.name} " in stdout
    assert stdout == expected_txt.read_text(encoding="utf-8")
    assert code == int(expected_exit.read_text())
    # the exit code follows from the severities shown
    if CODES[src.name].io:
        assert code == 2
    elif CODES[src.name].severity.value == "error":
        assert code == 1
    else:
        assert code in (0, 1)
