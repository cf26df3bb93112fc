"""The pre-commit hook definition other repositories use."""

from __future__ import annotations

import re
from pathlib import Path

import yaml

HOOKS = Path(__file__).resolve().parents[2] / ".pre-commit-hooks.yaml"


def test_hexafz_check_hook() -> None:
    (hook,) = yaml.safe_load(HOOKS.read_text())
    assert hook["id"] == "hexafz-check"
    assert hook["entry"] == "hexafz check"
    assert hook["language"] == "python"
    assert hook["pass_filenames"] is True
    files = re.compile(hook["files"])
    assert files.search("fz/HexaPlus_r_stabZ.fz")
    assert not files.search("fz/notes.fz.txt")
