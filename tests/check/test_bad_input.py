"""Bad input is never a traceback: each case is one clear diagnostic and the right exit code."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from checkhelp import INPUTS, OUTPUTS, RULES, run_cli, write_demo


def _lines(stdout: str) -> list[str]:
    return [x for x in stdout.splitlines() if re.match(r"\S+:\d+:\d+: [EWI]\d{3} ", x)]


def test_empty_file(tmp_path: Path) -> None:
    (tmp_path / "empty.fz").write_text("")
    r = run_cli(["check", "empty.fz"], tmp_path)
    assert _lines(r.stdout) == [
        "empty.fz:1:1: E006 error: no input variables",
        "empty.fz:1:1: E006 error: no output variables",
        "empty.fz:1:1: E006 error: no rules",
    ]
    assert r.exit_code == 1


def test_empty_rule_file_of_the_layout(tmp_path: Path) -> None:
    write_demo(tmp_path, rules="")
    r = run_cli(["check", "."], tmp_path)
    assert _lines(r.stdout) == ["fz_r_demo.fz:1:1: E006 error: no rules"]
    assert r.exit_code == 1


def test_binary_garbage(tmp_path: Path) -> None:
    (tmp_path / "junk.fz").write_bytes(bytes(range(256)) * 4)
    r = run_cli(["check", "junk.fz"], tmp_path)
    assert _lines(r.stdout) == [
        "junk.fz:1:1: E002 error: binary file (contains NUL bytes), expected text"]
    assert r.exit_code == 2


def test_not_utf8(tmp_path: Path) -> None:
    (tmp_path / "latin.fz").write_bytes("e N\u00e9 -1 0 0 1\n".encode("latin-1"))
    r = run_cli(["check", "latin.fz"], tmp_path)
    assert _lines(r.stdout) == [
        "latin.fz:1:1: E002 error: not UTF-8 text (invalid byte at offset 3)"]
    assert r.exit_code == 2


def test_ten_megabyte_file(tmp_path: Path) -> None:
    big = tmp_path / "big.fz"
    big.write_bytes((RULES.encode() * 400_000)[: 10 * 1024 * 1024])
    r = run_cli(["check", "big.fz"], tmp_path)
    assert _lines(r.stdout) == [
        "big.fz:1:1: E003 error: file is 10485760 bytes, more than the 8388608 accepted"]
    assert r.exit_code == 2


def test_missing_sibling(tmp_path: Path) -> None:
    write_demo(tmp_path)
    (tmp_path / "fz_i_demo.fz").unlink()
    r = run_cli(["check", "fz_r_demo.fz"], tmp_path)
    assert _lines(r.stdout) == [
        "fz_i_demo.fz:1:1: E005 error: no such file (needed beside fz_r_demo.fz)"]
    assert r.exit_code == 2


def test_both_siblings_missing(tmp_path: Path) -> None:
    (tmp_path / "fz_r_demo.fz").write_text(RULES)
    r = run_cli(["check", "."], tmp_path)
    assert [x.split(": ", 1)[0] + " " + x.split()[1] for x in _lines(r.stdout)] == [
        "fz_i_demo.fz:1:1 E005", "fz_o_demo.fz:1:1 E005"]
    assert r.exit_code == 2


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root can read a chmod 000 file")
def test_unreadable_file(tmp_path: Path) -> None:
    rules = write_demo(tmp_path)
    rules.chmod(0)
    try:
        r = run_cli(["check", "."], tmp_path)
    finally:
        rules.chmod(0o644)
    assert _lines(r.stdout) == ["fz_r_demo.fz:1:1: E001 error: permission denied"]
    assert r.exit_code == 2


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root can read a chmod 000 file")
def test_unreadable_sibling(tmp_path: Path) -> None:
    write_demo(tmp_path)
    (tmp_path / "fz_o_demo.fz").chmod(0)
    try:
        r = run_cli(["check", "."], tmp_path)
    finally:
        (tmp_path / "fz_o_demo.fz").chmod(0o644)
    assert _lines(r.stdout) == [
        "fz_o_demo.fz:1:1: E001 error: permission denied (needed beside fz_r_demo.fz)"]
    assert r.exit_code == 2


def test_permission_error_simulated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The same path as chmod 000, testable as root: reading raises PermissionError."""
    rules = write_demo(tmp_path)
    real = Path.read_bytes

    def deny(self: Path) -> bytes:
        if self.name == rules.name:
            raise PermissionError(13, "Permission denied")
        return real(self)

    monkeypatch.setattr(Path, "read_bytes", deny)
    r = run_cli(["check", "."], tmp_path)
    assert _lines(r.stdout) == ["fz_r_demo.fz:1:1: E001 error: permission denied"]
    assert r.exit_code == 2


def test_directory_without_controllers(tmp_path: Path) -> None:
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "readme.txt").write_text(INPUTS)
    r = run_cli(["check", "docs"], tmp_path)
    assert _lines(r.stdout) == [
        "docs:1:1: E004 error: no controller files (*.fz) in this directory"]
    assert r.exit_code == 2


def test_a_directory_named_like_a_file(tmp_path: Path) -> None:
    (tmp_path / "x.fz").mkdir()
    write_demo(tmp_path / "x.fz")  # a directory: its controllers are checked
    assert run_cli(["check", "x.fz"], tmp_path).exit_code == 0
    # a directory where a sibling file should be
    write_demo(tmp_path / "d", outputs=OUTPUTS)
    (tmp_path / "d" / "fz_o_demo.fz").unlink()
    (tmp_path / "d" / "fz_o_demo.fz").mkdir()
    r = run_cli(["check", "d"], tmp_path)
    assert _lines(r.stdout) == [
        "d/fz_o_demo.fz:1:1: E001 error: is a directory, expected a .fz file "
        "(needed beside fz_r_demo.fz)"]
    assert r.exit_code == 2


@pytest.mark.parametrize("text", [
    "\n\n\n", "# only a comment\n", "\ufeff", "\r\n\r\n", "   \t  \n", "[inputs]\n[rules]\n",
])
def test_nothing_to_check(text: str, tmp_path: Path) -> None:
    (tmp_path / "blank.fz").write_text(text, newline="")
    r = run_cli(["check", "blank.fz"], tmp_path)
    assert {x.split()[1] for x in _lines(r.stdout)} == {"E006"}
    assert r.exit_code == 1
