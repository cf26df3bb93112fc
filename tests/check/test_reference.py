"""The 15 original hexaplus_tutorial files load unchanged as five controllers."""

from __future__ import annotations

from pathlib import Path

from checkhelp import run_cli
from hexafz.lint import lint

NAMES = ["hnav", "stabX", "stabY", "stabZ", "stab_yaw"]


def test_fifteen_files(reference: Path) -> None:
    assert sorted(p.name for p in reference.glob("*.fz")) == sorted(
        f"HexaPlus_{r}_{n}.fz" for r in "ior" for n in NAMES)


def test_five_controllers_no_errors_one_true_warning(reference: Path) -> None:
    run = lint([str(reference)])
    assert sorted(r.files.name for r in run.results) == NAMES
    assert all(r.controller is not None for r in run.results)
    found = [(d.code, Path(d.span.file).name, d.span.line, d.span.column)
             for d in run.diagnostics]
    # the rule on line 5 is a PFAR rule misnamed NFAR (NOTES.md §2): a true finding
    assert found == [("W204", "HexaPlus_r_stabY.fz", 41, 1)]
    (w,) = run.diagnostics
    assert w.message == "rule name 'STABY_NFAR_05' is used twice"
    assert [(Path(r.span.file).name, r.span.line) for r in w.related] == [
        ("HexaPlus_r_stabY.fz", 5)]
    assert run.exit_code(strict=False) == 0
    assert run.exit_code(strict=True) == 1


def test_model_facts(reference: Path) -> None:
    run = lint([str(reference)])
    ctl = {r.files.name: r.controller for r in run.results}
    counts = {n: len(c.rules) for n, c in ctl.items() if c is not None}
    assert counts == {"stabX": 35, "stabY": 35, "stabZ": 35, "stab_yaw": 28, "hnav": 16}
    z = ctl["stabZ"]
    assert z is not None
    assert [(v.name, len(v.terms)) for v in z.inputs] == [("uavZ_error", 7), ("speed_uavZ", 5)]
    for c in ctl.values():
        assert c is not None
        assert len(c.inputs) == 2 and len(c.outputs) == 1  # NOTES §2: two inputs, one output
        # complete grids: the rule count is the product of the input term counts
        assert len(c.rules) == len(c.inputs[0].terms) * len(c.inputs[1].terms)
        assert all(not v.universe_declared for v in (*c.inputs, *c.outputs))
    hnav = ctl["hnav"]
    assert hnav is not None
    far = hnav.inputs[hnav.input_index("uav_goal_dist")].terms
    assert [t.shape.params for t in far if t.name == "FAR"] == [(1.0, 2.0, 1000.0, 1001.0)]


def test_cli_on_the_reference(reference: Path, tmp_path: Path) -> None:
    r = run_cli(["check", str(reference)], tmp_path)
    assert r.exit_code == 0
    assert r.stderr.strip() == "5 controllers checked: 0 errors, 1 warning"
    assert r.stdout.count(" W204 warning: ") == 1
