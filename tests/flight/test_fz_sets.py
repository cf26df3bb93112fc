"""The project's five rule sets: clean under --strict, and their surfaces pinned by baselines.

A deliberate change to a set regenerates the baselines (`make baselines`) in the same commit,
so the diff shows the surface moving; an accidental one fails here.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from hexafz.cli import main

FZ = Path(__file__).resolve().parents[2] / "fz"
NAMES = ["stabX", "stabY", "stabZ", "stab_yaw", "hnav"]


def test_sets_pass_strict_check() -> None:
    r = CliRunner().invoke(main, ["check", "--strict", str(FZ)])
    assert r.exit_code == 0, r.output


@pytest.mark.parametrize("name", NAMES)
def test_surface_matches_its_baseline(name: str) -> None:
    baseline = FZ / "surfaces" / f"{name}.csv"
    r = CliRunner().invoke(main, ["surface", str(FZ / f"HexaPlus_r_{name}.fz"), "--exact",
                                  "--resolution", "41", "--compare", str(baseline),
                                  "--tolerance", "1e-9"])
    assert r.exit_code == 0, r.output


def test_a_moved_set_is_caught(tmp_path: Path) -> None:
    for f in FZ.glob("HexaPlus_*_stabZ.fz"):
        (tmp_path / f.name).write_text(f.read_text(encoding="utf-8"), encoding="utf-8")
    out = tmp_path / "HexaPlus_o_stabZ.fz"
    out.write_text(out.read_text(encoding="utf-8").replace("-0.1 0 0.1", "-0.1 0.01 0.1"),
                   encoding="utf-8")
    r = CliRunner().invoke(main, ["surface", str(tmp_path / "HexaPlus_r_stabZ.fz"), "--exact",
                                  "--resolution", "41", "--compare",
                                  str(FZ / "surfaces" / "stabZ.csv"), "--tolerance", "1e-9"])
    assert r.exit_code == 1
    assert "surface moved beyond 1e-09" in r.stderr
    # each moved point is named: the output, where, the baseline's value and the new one
    assert re.search(r"Othrottle at uavZ_error=\S+, speed_uavZ=\S+: baseline \S+, now \S+",
                     r.stderr)
