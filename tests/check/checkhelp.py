"""Shared helpers for the `hexafz check` tests: a small clean controller and an in-process CLI.

Imported as ``checkhelp`` (pytest puts this directory on sys.path: it has no __init__.py)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from click.testing import CliRunner, Result
from hexafz.cli import main

INPUTS = "e N -1000 -1000 -1 0\ne Z -1 0 0 1\ne P 0 1 1000 1000\n"
OUTPUTS = "u N -2 -1 -1 0\nu Z -1 0 0 1\nu P 0 1 1 2\n"
RULES = "R1 if e is N then u is N\nR2 if e is Z then u is Z\nR3 if e is P then u is P\n"

SINGLE = (
    "defuzzifier: centroid\n"
    "[inputs]\n" + INPUTS + "[outputs]\n" + OUTPUTS + "[rules]\n" + RULES
)

REFERENCE = Path(__file__).resolve().parents[2].parent / "shared/reference/hexaplus_tutorial"


def write_demo(d: Path, name: str = "demo", inputs: str = INPUTS, outputs: str = OUTPUTS,
               rules: str = RULES) -> Path:
    """The three files of a clean controller; returns the rule file."""
    d.mkdir(parents=True, exist_ok=True)
    (d / f"fz_i_{name}.fz").write_text(inputs)
    (d / f"fz_o_{name}.fz").write_text(outputs)
    (d / f"fz_r_{name}.fz").write_text(rules)
    return d / f"fz_r_{name}.fz"


def run_cli(args: Sequence[str], cwd: Path) -> Result:
    """`hexafz ARGS` in-process from ``cwd``; stdout and stderr come back separately."""
    old = Path.cwd()
    os.chdir(cwd)
    try:
        return CliRunner().invoke(main, list(args), catch_exceptions=False)
    finally:
        os.chdir(old)
