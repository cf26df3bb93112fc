"""`hexafz eval`, `hexafz compile` and `hexafz surface` through click's CliRunner."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner, Result
from hexafz.cli import main
from hexafz.tables import load
from tests.engine.legacy import REFERENCE

ROOT = Path(__file__).resolve().parents[2]
PROJECT_Z = ROOT / "fz" / "HexaPlus_r_stabZ.fz"
STABZ = REFERENCE / "HexaPlus_r_stabZ.fz"
needs_stabz = pytest.mark.skipif(not STABZ.is_file(),
                                 reason="shared/reference/hexaplus_tutorial not present")


def run(*args: object) -> Result:
    return CliRunner().invoke(main, [str(a) for a in args])


def assert_user_error(res: Result, *fragments: str) -> None:
    """Exit code 2, one line on stderr naming the trouble, no traceback."""
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert "Traceback" not in res.output
    for f in fragments:
        assert f in lines[0], lines[0]


@pytest.fixture
def three(tmp_path: Path) -> Path:
    """A controller with three inputs (a, b, c) and one output."""
    (tmp_path / "T_i_three.fz").write_text("".join(
        f"{v} N -2 -1 -1 0\n{v} Z -1 0 0 1\n{v} P 0 1 1 2\n#\n" for v in "abc"))
    (tmp_path / "T_o_three.fz").write_text("y LO -1 -0.5 -0.5 0\ny MID -0.5 0 0 0.5\n"
                                           "y HI 0 0.5 0.5 1\n")
    rules = []
    for i, ta in enumerate("NZP"):
        for j, tb in enumerate("NZP"):
            for k, tc in enumerate("NZP"):
                out = ("LO", "MID", "HI")[min(2, (i + j + k) // 2)]
                rules.append(f"R{i}{j}{k} if a is {ta} and b is {tb} and c is {tc} then y is {out}")
    path = tmp_path / "T_r_three.fz"
    path.write_text("\n".join(rules) + "\n")
    return path


# ---- eval ----------------------------------------------------------------------------------


@needs_stabz
def test_eval_chapter_example() -> None:
    res = run("eval", STABZ, "uavZ_error=-0.75", "speed_uavZ=0", "--semantics", "legacy")
    assert res.exit_code == 0, res.output
    name, _, value = res.stdout.strip().partition(" = ")
    assert name == "Othrottle"
    assert float(value) == pytest.approx(0.3324, abs=1e-4)


@needs_stabz
def test_eval_trace_names_the_rules_that_fired() -> None:
    res = run("eval", STABZ, "uavZ_error=-0.75", "speed_uavZ=0", "--semantics", "legacy",
              "--trace")
    assert res.exit_code == 0, res.output
    assert "STABZ_NMID_03" in res.stdout and "STABZ_NNEAR_03" in res.stdout
    assert "STABZ_PFAR_01" not in res.stdout
    assert "2 of 35" in res.stdout


@needs_stabz
def test_eval_json() -> None:
    res = run("eval", STABZ, "uavZ_error=-0.75", "speed_uavZ=0", "--semantics", "legacy",
              "--format", "json")
    assert res.exit_code == 0, res.output
    d = json.loads(res.stdout)
    assert d["outputs"]["Othrottle"] == pytest.approx(0.3324, abs=1e-4)
    assert d["inputs"] == {"uavZ_error": -0.75, "speed_uavZ": 0.0}
    assert d["semantics"] == "legacy"
    traced = json.loads(run("eval", STABZ, "uavZ_error=-0.75", "speed_uavZ=0", "--semantics",
                            "legacy", "--format", "json", "--trace").stdout)
    assert traced["outputs"]["Othrottle"]["value"] == pytest.approx(0.3324, abs=1e-4)


def test_eval_standard_is_the_default() -> None:
    std = run("eval", PROJECT_Z, "uavZ_error=-0.75", "speed_uavZ=0")
    leg = run("eval", PROJECT_Z, "uavZ_error=-0.75", "speed_uavZ=0", "--semantics", "legacy")
    assert std.exit_code == leg.exit_code == 0
    assert std.stdout != leg.stdout


@pytest.mark.parametrize(("args", "fragments"), [
    (["uavz_error=-0.75", "speed_uavZ=0"], ["unknown input 'uavz_error'", "did you mean 'uavZ_error'"]),
    (["uavZ_error=-0.75"], ["missing speed_uavZ"]),
    (["uavZ_error=abc", "speed_uavZ=0"], ["'abc' is not a number"]),
    (["uavZ_error=nan", "speed_uavZ=0"], ["not a finite number"]),
    (["uavZ_error=-99", "speed_uavZ=0"], ["uavZ_error=-99 is outside its universe"]),
    (["uavZ_error", "speed_uavZ=0"], ["expected VAR=VALUE"]),
    (["uavZ_error=1", "uavZ_error=2", "speed_uavZ=0"], ["given twice"]),
])
def test_eval_bad_values(args: list[str], fragments: list[str]) -> None:
    assert_user_error(run("eval", PROJECT_Z, *args), *fragments)


def test_missing_file(tmp_path: Path) -> None:
    for cmd in (["eval"], ["compile", "-o", tmp_path / "t.npz"], ["surface"]):
        assert_user_error(run(*cmd, tmp_path / "HexaPlus_r_none.fz"), "HexaPlus_r_none.fz",
                          "no such file")


def test_malformed_controller(tmp_path: Path) -> None:
    for k in "io":
        shutil.copy(PROJECT_Z.with_name(f"HexaPlus_{k}_stabZ.fz"), tmp_path)
    bad = tmp_path / "HexaPlus_r_stabZ.fz"
    bad.write_text("R1 if uavZ_error is ZERO and then Othrottle is ZERO\n"
                   "R2 if speed_uavZ is WARP then Othrottle is ZERO\n")
    for cmd in (["eval", bad, "uavZ_error=0", "speed_uavZ=0"],
                ["compile", bad, "-o", tmp_path / "t.npz"], ["surface", bad]):
        res = run(*cmd)
        assert_user_error(res, "cannot load the controller", "HexaPlus_r_stabZ.fz:1:", "more")
    assert not (tmp_path / "t.npz").exists()


# ---- compile -------------------------------------------------------------------------------


def test_compile_writes_the_table_and_prints_the_report(tmp_path: Path) -> None:
    out = tmp_path / "z.npz"
    res = run("compile", PROJECT_Z, "-o", out)
    assert res.exit_code == 0, res.output
    cc = load(out)
    assert cc.input_names == ("uavZ_error", "speed_uavZ") and cc.semantics == "standard"
    lines = res.stdout.splitlines()
    assert lines[0] == f"wrote {out} (standard semantics)"
    grid = " x ".join(str(g.size) for g in cc.grids)
    assert lines[1].startswith(f"grid {grid} nodes")
    rel = cc.error["outputs"][0]["relative"]
    assert f"Othrottle: max error {cc.error['outputs'][0]['max_abs']:.3g} ({100 * rel:.3g} %" \
        in lines[2]
    assert rel <= 0.005


def test_compile_resolution_and_tolerance(tmp_path: Path) -> None:
    res = run("compile", PROJECT_Z, "-o", tmp_path / "r.npz", "--resolution", 33,
              "--semantics", "legacy")
    assert res.exit_code == 0, res.output
    coarse = load(tmp_path / "r.npz")
    assert [g.size for g in coarse.grids] == [33, 33] and coarse.semantics == "legacy"
    assert "grid 33 x 33 nodes" in res.stdout
    res = run("compile", PROJECT_Z, "-o", tmp_path / "t.npz", "--tolerance", 0.002)
    assert res.exit_code == 0, res.output
    fine = load(tmp_path / "t.npz")
    assert fine.error["outputs"][0]["max_abs"] <= 0.002
    assert coarse.error["outputs"][0]["max_abs"] > fine.error["outputs"][0]["max_abs"]


@pytest.mark.parametrize(("opts", "fragment"), [
    (["--resolution", "10", "--tolerance", "0.01"], "not both"),
    (["--resolution", "1"], "at least 2"),
    (["--tolerance", "-1"], "positive"),
    (["--tolerance", "nan"], "positive"),
])
def test_compile_bad_options(tmp_path: Path, opts: list[str], fragment: str) -> None:
    assert_user_error(run("compile", PROJECT_Z, "-o", tmp_path / "t.npz", *opts), fragment)


def test_compile_unwritable_output(tmp_path: Path) -> None:
    assert_user_error(run("compile", PROJECT_Z, "-o", tmp_path / "no" / "such" / "t.npz"),
                      "cannot write")


# ---- surface -------------------------------------------------------------------------------


def _csv(path: Path) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(path.open()))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def test_surface_csv_npz_json(tmp_path: Path) -> None:
    for fmt in ("csv", "npz", "json"):
        out = tmp_path / f"s.{fmt}"
        res = run("surface", PROJECT_Z, "-o", out, "--resolution", 11, "--exact")
        assert res.exit_code == 0, res.output
    header, data = _csv(tmp_path / "s.csv")
    assert header == ["uavZ_error", "speed_uavZ", "Othrottle"]
    with np.load(tmp_path / "s.npz") as z:
        assert list(z["inputs"]) == header[:2] and list(z["outputs"]) == header[2:]
        np.testing.assert_array_equal(z["points"], data[:, :2])
        np.testing.assert_array_equal(z["values"], data[:, 2:])
    d = json.loads((tmp_path / "s.json").read_text())
    assert d["inputs"] == header[:2] and d["varying"] == header[:2] and d["source"] == "exact"
    np.testing.assert_array_equal(np.array(d["values"]), data[:, 2:])
    # 11 samples per axis plus the breakpoints inside the range
    xs, ys = np.unique(data[:, 0]), np.unique(data[:, 1])
    assert data.shape[0] == xs.size * ys.size and xs.size >= 11 and ys.size >= 11
    # the exact engine's values
    from hexafz.infer import evaluate
    from hexafz.loader import load_controller

    c = load_controller(PROJECT_Z).controller
    assert c is not None
    np.testing.assert_array_equal(data[:, 2:], evaluate(c, data[:, :2]))


def test_surface_table_is_close_to_exact(tmp_path: Path) -> None:
    assert run("surface", PROJECT_Z, "-o", tmp_path / "t.csv", "--resolution", 21).exit_code == 0
    assert run("surface", PROJECT_Z, "-o", tmp_path / "e.csv", "--resolution", 21,
               "--exact").exit_code == 0
    _, t = _csv(tmp_path / "t.csv")
    _, e = _csv(tmp_path / "e.csv")
    np.testing.assert_array_equal(t[:, :2], e[:, :2])
    from hexafz.compile import DEFAULT_REL_TOL
    from hexafz.loader import load_controller

    c = load_controller(PROJECT_Z).controller
    assert c is not None
    lo, hi = c.outputs[0].universe
    # within the default table's tolerance (0.4 % of the range; its report confirms it)
    assert 0 < np.abs(t[:, 2] - e[:, 2]).max() <= DEFAULT_REL_TOL * (hi - lo)


def test_surface_one_input_curve(tmp_path: Path) -> None:
    out = tmp_path / "c.csv"
    res = run("surface", PROJECT_Z, "--fix", "speed_uavZ=0.2", "-o", out, "--resolution", 9)
    assert res.exit_code == 0, res.output
    header, data = _csv(out)
    assert header == ["uavZ_error", "speed_uavZ", "Othrottle"]
    assert np.all(data[:, 1] == 0.2) and np.unique(data[:, 0]).size == data.shape[0] >= 9


def test_surface_more_inputs_need_fix(tmp_path: Path, three: Path) -> None:
    assert_user_error(run("surface", three), "3 inputs", "--fix", "(c)")
    out = tmp_path / "f.csv"
    res = run("surface", three, "--fix", "b=0.5", "-o", out, "--resolution", 5, "--exact")
    assert res.exit_code == 0, res.output
    header, data = _csv(out)
    assert header == ["a", "b", "c", "y"]
    assert np.all(data[:, 1] == 0.5) and np.unique(data[:, 0]).size > 1
    res = run("surface", three, "--x", "c", "--fix", "a=0", "--fix", "b=0", "-o", out)
    assert res.exit_code == 0, res.output
    _, data = _csv(out)
    assert np.all(data[:, :2] == 0.0) and np.unique(data[:, 2]).size == data.shape[0]


@pytest.mark.parametrize(("opts", "fragments"), [
    (["--fix", "foo=1"], ["--fix: unknown input 'foo'"]),
    (["--fix", "speed_uavZ=7"], ["speed_uavZ=7 is outside its universe"]),
    (["--fix", "speed_uavZ=fast"], ["'fast' is not a number"]),
    (["--x", "nope"], ["unknown input 'nope'"]),
    (["--resolution", "1"], ["at least 2"]),
    (["--tolerance", "-1"], ["non-negative"]),
])
def test_surface_bad_input(opts: list[str], fragments: list[str]) -> None:
    assert_user_error(run("surface", PROJECT_Z, *opts), *fragments)


def test_surface_plot(tmp_path: Path, three: Path) -> None:
    png = tmp_path / "s.png"
    res = run("surface", PROJECT_Z, "--plot", png, "--resolution", 15)
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    curve = tmp_path / "c.png"
    assert run("surface", three, "--fix", "a=0", "--fix", "b=1", "--plot", curve,
               "--resolution", 9).exit_code == 0
    assert curve.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_surface_compare(tmp_path: Path) -> None:
    base = tmp_path / "base.csv"
    assert run("surface", PROJECT_Z, "-o", base, "--resolution", 15, "--exact").exit_code == 0
    res = run("surface", PROJECT_Z, "--compare", base, "--exact")
    assert res.exit_code == 0, res.output
    assert "surface matches" in res.stdout and "max difference 0" in res.stdout
    # the table differs from the exact baseline by less than its reported error
    assert run("surface", PROJECT_Z, "--compare", base, "--tolerance", 0.005).exit_code == 0
    assert run("surface", PROJECT_Z, "--compare", base, "--tolerance", 0).exit_code == 1
    # move the surface: one rule's consequent changes
    moved = tmp_path / "moved"
    moved.mkdir()
    for k in "io":
        shutil.copy(PROJECT_Z.with_name(f"HexaPlus_{k}_stabZ.fz"), moved)
    rules = PROJECT_Z.read_text().splitlines()
    i = next(n for n, line in enumerate(rules) if " then " in line and not line.startswith("#"))
    head, _, term = rules[i].rpartition(" is ")
    rules[i] = f"{head} is {'PMAX' if term.strip() != 'PMAX' else 'NMAX'}"
    (moved / "HexaPlus_r_stabZ.fz").write_text("\n".join(rules) + "\n")
    res = run("surface", moved / "HexaPlus_r_stabZ.fz", "--compare", base, "--exact")
    assert res.exit_code == 1, res.output
    assert "surface moved beyond 1e-06" in res.stderr
    first = res.stderr.splitlines()[1]
    assert first.strip().startswith("Othrottle at uavZ_error=") and "speed_uavZ=" in first
    assert "baseline" in first and "now" in first


@pytest.mark.parametrize("content", [None, "", "a,b\n1,2\n", "uavZ_error,speed_uavZ,Othrottle\n1,x,2\n",
                                     "uavZ_error,speed_uavZ,Othrottle\n1,2\n"])
def test_surface_unreadable_baseline(tmp_path: Path, content: str | None) -> None:
    path = tmp_path / "base.csv"
    if content is not None:
        path.write_text(content)
    assert_user_error(run("surface", PROJECT_Z, "--compare", path, "--exact"), "base.csv")


def test_surface_binary_baseline(tmp_path: Path) -> None:
    path = tmp_path / "base.csv"
    path.write_bytes(b"\xff\xfe\x00\x81" * 50)
    assert_user_error(run("surface", PROJECT_Z, "--compare", path, "--exact"), "base.csv")


def test_compile_says_when_the_tolerance_was_not_reached(tmp_path: Path) -> None:
    res = run("compile", PROJECT_Z, "-o", tmp_path / "t.npz", "--tolerance", "1e-12")
    assert res.exit_code == 1
    assert "--tolerance 1e-12 not reached" in res.stderr
    assert (tmp_path / "t.npz").is_file()  # the table made is kept, with its true report


def test_compile_refuses_a_resolution_beyond_the_node_cap(tmp_path: Path) -> None:
    res = run("compile", PROJECT_Z, "-o", tmp_path / "t.npz", "--resolution", "5000")
    assert_user_error(res, "--resolution 5000", "more than 4,000,000")
    assert not (tmp_path / "t.npz").exists()


def test_surface_plot_must_be_png_and_nothing_is_written(tmp_path: Path) -> None:
    res = run("surface", PROJECT_Z, "-o", tmp_path / "s.csv", "--plot", tmp_path / "p.xyz")
    assert_user_error(res, "only .png")
    assert not (tmp_path / "s.csv").exists()


def test_surface_same_input_twice(tmp_path: Path) -> None:
    res = run("surface", PROJECT_Z, "--x", "uavZ_error", "--y", "uavZ_error")
    assert_user_error(res, "both name uavZ_error")
