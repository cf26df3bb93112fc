"""Compiled tables against the exact engine: nodes, the error report, the evaluation paths, files.

The error report's maximum is checked against 200,000 uniform random points per table. Margin:
the report samples every cell's centre and edge midpoints, a random point per cell and a 5 x 5
interior lattice (spacing 1/6 of the cell) inside up to 512 worst cells, then zooms in on the
maximum. Inside a cell the interpolation error of a smooth surface is largest at the centre to
leading order, and near a maximum it falls off quadratically, so a lattice point at most 1/12
of the cell from the peak sees at least 1 - 4 (1/12)^2 ~ 97.2 % of it; we allow 5 %.
(Measured over the ten original and project tables, both semantics: the sampled maximum never
exceeded 0.98 of the reported one.)
"""

from __future__ import annotations

import hashlib
import json
import math
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hexafz.compile import DEFAULT_REL_TOL, CompiledController, compile_controller, source_hash
from hexafz.infer import evaluate
from hexafz.loader import load_controller
from hexafz.model import Controller, Semantics, Settings, Shape, Term, Variable
from hexafz.tables import TableFormatError, load
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.engine.conftest import needs_reference
from tests.engine.gen import SPAN, controllers
from tests.engine.legacy import NAMES, REFERENCE

ROOT = Path(__file__).resolve().parents[2]
PROJECT = ROOT / "fz"
MARGIN = 1.05
SEMANTICS = (Semantics.STANDARD, Semantics.LEGACY)

_compiled: dict[tuple[str, str, Semantics], tuple[Controller, CompiledController]] = {}


def _load(folder: Path, name: str) -> Controller:
    res = load_controller(folder / f"HexaPlus_r_{name}.fz")
    assert res.controller is not None, [str(d) for d in res.diagnostics]
    return res.controller


def _compiled_default(where: str, name: str, sem: Semantics) -> tuple[Controller, CompiledController]:
    key = (where, name, sem)
    if key not in _compiled:
        folder = REFERENCE if where == "reference" else PROJECT
        c = _load(folder, name)
        _compiled[key] = (c, compile_controller(c, sem))
    return _compiled[key]


def _nodes(cc: CompiledController) -> np.ndarray:
    mesh = np.meshgrid(*cc.grids, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def _outside_slivers(cc: CompiledController, pts: np.ndarray) -> np.ndarray:
    """Rows not inside a jump sliver (an interval no wider than 1.5e-9 relative)."""
    keep = np.ones(pts.shape[0], dtype=bool)
    for k, g in enumerate(cc.grids):
        sliver = np.diff(g) <= 1.5e-9 * np.maximum(1.0, np.abs(g[:-1]))
        i = np.clip(np.searchsorted(g, pts[:, k], side="right") - 1, 0, g.size - 2)
        keep &= ~sliver[i]
    return keep


def _sets() -> list[tuple[str, str]]:
    out = [("project", n) for n in NAMES]
    return out + [("reference", n) for n in NAMES]


def _skip_absent(where: str) -> None:
    if where == "reference" and not (REFERENCE / "HexaPlus_r_stabZ.fz").is_file():
        pytest.skip("shared/reference/hexaplus_tutorial not present")


def _check_location(c: Controller, cc: CompiledController, sem: Semantics) -> None:
    """The maximum is attained where the report says, with the values it names. (The report's
    table value comes from the compiler's reference interpolation; the batch path's
    coefficient form agrees with it to rounding, 1e-12 of the output range.)"""
    rep = cc.report.outputs[0]
    at = np.array([rep.where])
    assert evaluate(c, at, sem)[0, 0] == rep.exact
    assert cc.evaluate(at)[0, 0] == pytest.approx(rep.table, abs=1e-12 * rep.range)
    assert abs(rep.exact - rep.table) == rep.max_abs


# ---- nodes and the error report ------------------------------------------------------------


@pytest.mark.parametrize("sem", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize(("where", "name"), _sets())
def test_table_equals_exact_engine_at_every_node(where: str, name: str, sem: Semantics) -> None:
    _skip_absent(where)
    c, cc = _compiled_default(where, name, sem)
    pts = _nodes(cc)
    exact = evaluate(c, pts, sem)
    np.testing.assert_array_equal(cc.values.reshape(-1, cc.n_outputs), exact)
    # the interpolation reproduces them (t = 0 or 1 exactly; a + b*t + ... rounds to an ulp)
    np.testing.assert_allclose(cc.evaluate(pts), exact, rtol=0, atol=1e-12)


@pytest.mark.parametrize("sem", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize(("where", "name"), _sets())
def test_reported_maximum_is_true(where: str, name: str, sem: Semantics) -> None:
    _skip_absent(where)
    c, cc = _compiled_default(where, name, sem)
    rep = cc.report.outputs[0]
    _check_location(c, cc, sem)
    # and not beaten by dense uniform sampling between the nodes
    rng = np.random.default_rng(2024)
    pts = np.stack([rng.uniform(lo, hi, 200_000) for lo, hi in cc.report.domain], axis=1)
    pts = pts[_outside_slivers(cc, pts)]
    err = np.abs(evaluate(c, pts, sem) - cc.evaluate(pts))[:, 0]
    assert err.max() <= rep.max_abs * MARGIN
    assert rep.rms <= rep.max_abs


@pytest.mark.parametrize("sem", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize(("where", "name"), [("reference", "stabZ"), *(("project", n) for n in NAMES)])
def test_default_table_meets_the_default_tolerance(where: str, name: str, sem: Semantics) -> None:
    # the figure: at most 0.5 % of the output range (these sets have no singular points)
    _skip_absent(where)
    _, cc = _compiled_default(where, name, sem)
    assert cc.report.max_relative <= DEFAULT_REL_TOL <= 0.005
    assert not cc.report.unresolved


@needs_reference
@pytest.mark.parametrize("name", ["stab_yaw", "hnav"])
def test_singular_corners_are_counted_and_listed(name: str) -> None:
    # near a corner of the universe where every firing set vanishes, the output's limit depends
    # on the direction of approach: the error there is in the maximum and named as unresolved
    _, cc = _compiled_default("reference", name, Semantics.STANDARD)
    rep = cc.report
    assert rep.max_relative > 0.05
    assert rep.unresolved
    worst = max(rep.unresolved, key=lambda u: u.relative)
    assert worst.relative == pytest.approx(rep.max_relative)
    assert worst.where == rep.outputs[0].where
    assert "unresolved near" in rep.format_text(cc.input_names)


@needs_reference
def test_jumps_are_reported_with_their_slivers() -> None:
    _, cc = _compiled_default("reference", "hnav", Semantics.STANDARD)
    jumps = {(j.input, j.at) for j in cc.report.jumps}
    assert ("speed_goal", -0.001) in jumps
    for j in cc.report.jumps:
        k = cc.input_names.index(j.input)
        g = cc.grids[k]
        # a twin node within the sliver width, on the side where the surface jumps
        assert np.min(np.abs(g - j.at)) == 0.0
        assert np.sort(np.abs(g - j.at))[1] == pytest.approx(j.width, rel=1e-6)


@needs_reference
def test_tolerance_and_resolution_modes() -> None:
    c = _load(REFERENCE, "stabZ")
    tight = compile_controller(c, tolerance=0.0015)
    assert tight.report.max_abs <= 0.0015
    coarse = compile_controller(c, resolution=40)
    assert coarse.report.grid == (40, 40)
    assert coarse.report.max_abs > tight.report.max_abs
    with pytest.raises(ValueError, match="not both"):
        compile_controller(c, resolution=40, tolerance=0.01)
    with pytest.raises(ValueError, match="at least 2"):
        compile_controller(c, resolution=1)
    with pytest.raises(ValueError, match="positive"):
        compile_controller(c, tolerance=0.0)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(controllers(), st.sampled_from(SEMANTICS), st.integers(0, 2**16))
def test_random_controllers_nodes_and_report(c: Controller, sem: Semantics, seed: int) -> None:
    cc = compile_controller(c, sem, resolution=10, seed=seed)
    pts = _nodes(cc)
    exact = evaluate(c, pts, sem)
    np.testing.assert_array_equal(cc.values.reshape(-1, cc.n_outputs), exact)
    _check_location(c, cc, sem)
    # the three evaluation paths agree everywhere, inside and beyond the grid
    rng = np.random.default_rng(seed)
    lo = np.array([g[0] for g in cc.grids])
    hi = np.array([g[-1] for g in cc.grids])
    x = lo + (hi - lo) * rng.uniform(-0.2, 1.2, (50, cc.n_inputs))
    batch = cc.evaluate(x)
    for row, b in zip(x, batch, strict=True):
        np.testing.assert_allclose(cc.eval1(row.tolist()), b, rtol=0, atol=1e-12)
        if cc.n_inputs == 2:
            assert cc.eval_scalar(float(row[0]), float(row[1])) == pytest.approx(b[0], abs=1e-12)


# ---- evaluation paths ----------------------------------------------------------------------


def _shoulders() -> Controller:
    """Two inputs with true open shoulders (degree 1 beyond the universe), one output."""
    def var(name: str) -> Variable:
        return Variable(name, (
            Term("N", Shape("shoulder_left", (-1.0, 0.0)), SPAN),
            Term("Z", Shape("triangle", (-1.0, 0.0, 1.0)), SPAN),
            Term("P", Shape("shoulder_right", (0.0, 1.0)), SPAN),
        ), (-1.0, 1.0), True, SPAN)

    from hexafz.model import And, Consequent, Is, Rule

    out = Variable("y", (
        Term("LO", Shape("triangle", (-2.0, -1.0, 0.0)), SPAN),
        Term("MID", Shape("triangle", (-1.0, 0.0, 1.0)), SPAN),
        Term("HI", Shape("triangle", (0.0, 1.0, 2.0)), SPAN),
    ), (-2.0, 2.0), True, SPAN)
    rules = []
    for i, a in enumerate("NZP"):
        for j, b in enumerate("NZP"):
            o = ("LO", "MID", "HI")[min(2, max(0, (i + j) // 2))]
            rules.append(Rule(f"r{a}{b}", And((Is(0, i, False, SPAN), Is(1, j, False, SPAN)), SPAN),
                              (Consequent(0, ("LO", "MID", "HI").index(o), False, SPAN),), 1.0,
                              SPAN))
    return Controller("shoulders", (var("a"), var("b")), (out,), tuple(rules), Settings())


@pytest.fixture(scope="module")
def shoulders() -> tuple[Controller, CompiledController]:
    c = _shoulders()
    return c, compile_controller(c)


def test_scalar_batch_and_eval1_agree(shoulders: tuple[Controller, CompiledController]) -> None:
    _, cc = shoulders
    rng = np.random.default_rng(5)
    x = rng.uniform(-1.5, 1.5, (2000, 2))
    x[:20] = np.array([[g0, g1] for g0 in cc.grids[0][:5] for g1 in cc.grids[1][-4:]])
    batch = cc.evaluate(x)[:, 0]
    scalar = np.array([cc.eval_scalar(float(a), float(b)) for a, b in x])
    one = np.array([cc.eval1((float(a), float(b)))[0] for a, b in x])
    np.testing.assert_allclose(scalar, batch, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(one, scalar)
    np.testing.assert_array_equal(cc.evaluate(x[7]), batch[7:8])  # one row in, one row out


def test_beyond_the_grid_clamps_exactly_for_open_shoulders(
    shoulders: tuple[Controller, CompiledController]
) -> None:
    c, cc = shoulders
    _, g1 = cc.grids
    inside = np.array([[-1.0, 0.3], [1.0, -0.6], [0.25, 1.0], [-1.0, -1.0], [1.0, g1[3]]])
    beyond = np.array([[-7.0, 0.3], [3.0, -0.6], [0.25, 40.0], [-1e9, -2.0], [1e300, g1[3]]])
    np.testing.assert_array_equal(cc.evaluate(beyond), cc.evaluate(inside))
    for (a, b), want in zip(beyond, cc.evaluate(inside)[:, 0], strict=True):
        assert cc.eval_scalar(float(a), float(b)) == pytest.approx(want, abs=1e-12)
    # with open shoulders the exact surface is constant beyond the universe, so clamping adds
    # no error: at a clamped node the table is exact
    np.testing.assert_array_equal(evaluate(c, beyond), evaluate(c, inside))
    assert cc.evaluate(beyond[-1])[0] == pytest.approx(evaluate(c, beyond[-1])[0], abs=1e-15)


def test_nan_input_gives_nan(shoulders: tuple[Controller, CompiledController]) -> None:
    _, cc = shoulders
    x = np.array([[0.1, 0.2], [math.nan, 0.2], [0.1, math.nan], [math.inf, 0.2]])
    y = cc.evaluate(x)[:, 0]
    assert np.isnan(y[1]) and np.isnan(y[2])
    assert np.isfinite(y[0]) and y[3] == cc.evaluate(np.array([[1.0, 0.2]]))[0, 0]
    assert math.isnan(cc.eval_scalar(math.nan, 0.2))
    assert math.isnan(cc.eval_scalar(0.1, math.nan))
    assert math.isnan(cc.eval_scalar(math.nan, math.nan))
    assert math.isnan(cc.eval1((math.nan, 0.2))[0])
    assert cc.eval_scalar(math.inf, 0.2) == pytest.approx(y[3], abs=1e-12)
    assert cc.eval_scalar(-math.inf, -math.inf) == cc.values[0, 0, 0]


def test_wrong_input_shape_is_refused(shoulders: tuple[Controller, CompiledController]) -> None:
    _, cc = shoulders
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        cc.evaluate(np.zeros((4, 3)))


# ---- files ---------------------------------------------------------------------------------


@needs_reference
def test_save_load_roundtrip(tmp_path: Path) -> None:
    c, cc = _compiled_default("reference", "stabZ", Semantics.LEGACY)
    path = tmp_path / "z.npz"
    cc.save(path)
    back = load(path)
    assert back.input_names == cc.input_names == ("uavZ_error", "speed_uavZ")
    assert back.output_names == cc.output_names
    assert back.input_units == cc.input_units and back.output_units == cc.output_units
    assert back.semantics == "legacy" and back.name == cc.name
    assert back.source_hash == cc.source_hash == source_hash(c)
    h = hashlib.sha256()
    for k in "ior":
        p = REFERENCE / f"HexaPlus_{k}_stabZ.fz"
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    assert back.source_hash == h.hexdigest()
    for g, g2 in zip(cc.grids, back.grids, strict=True):
        np.testing.assert_array_equal(g, g2)
    np.testing.assert_array_equal(back.values, cc.values)
    assert back.error == json.loads(json.dumps(cc.report.to_dict()))
    assert back.error["grid"] == list(cc.report.grid)
    assert back.error["outputs"][0]["max_abs"] == cc.report.max_abs
    assert back.metadata()["grid"] == [g.size for g in cc.grids]
    x = np.random.default_rng(3).uniform(-3.5, 3.5, (500, 2))
    np.testing.assert_array_equal(back.evaluate(x), cc.evaluate(x))
    assert back.eval_scalar(-0.75, 0.0) == cc.eval_scalar(-0.75, 0.0)


def test_source_hash_follows_the_files(tmp_path: Path) -> None:
    for k in "ior":
        shutil.copy(PROJECT / f"HexaPlus_{k}_stabZ.fz", tmp_path)
    a = source_hash(_load(tmp_path, "stabZ"))
    rules = tmp_path / "HexaPlus_r_stabZ.fz"
    rules.write_text(rules.read_text() + "\n# a comment\n")
    assert source_hash(_load(tmp_path, "stabZ")) != a


def _write_npz(path: Path, **arrays: np.ndarray) -> None:
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)  # type: ignore[arg-type]


def _meta(**over: object) -> np.ndarray:
    meta: dict[str, object] = {"format": "hexafz-table", "version": 1, "inputs": ["a", "b"],
                               "outputs": ["y"]}
    meta.update(over)
    return np.array(json.dumps(meta))


@pytest.mark.parametrize("case", ["garbage", "truncated", "empty", "no-meta", "foreign-meta",
                                  "meta-not-json", "meta-list", "missing-grid", "bad-shape",
                                  "unsorted-grid", "pickled"])
def test_corrupt_or_foreign_file_gives_table_format_error(
    tmp_path: Path, shoulders: tuple[Controller, CompiledController], case: str
) -> None:
    _, cc = shoulders
    path = tmp_path / f"{case}.npz"
    good = {"grid_0": np.array([0.0, 1.0]), "grid_1": np.array([0.0, 1.0]),
            "values": np.zeros((2, 2, 1))}
    if case == "garbage":
        path.write_bytes(b"this is not a table\n" * 10)
    elif case == "truncated":
        cc.save(path)
        path.write_bytes(path.read_bytes()[:300])
    elif case == "empty":
        path.write_bytes(b"")
    elif case == "no-meta":
        _write_npz(path, **good)
    elif case == "foreign-meta":
        _write_npz(path, meta=np.array(json.dumps({"format": "something-else"})), **good)
    elif case == "meta-not-json":
        _write_npz(path, meta=np.array("{not json"), **good)
    elif case == "meta-list":
        _write_npz(path, meta=np.array("[1, 2]"), **good)
    elif case == "missing-grid":
        _write_npz(path, meta=_meta(), grid_0=good["grid_0"], values=good["values"])
    elif case == "bad-shape":
        _write_npz(path, meta=_meta(), grid_0=good["grid_0"], grid_1=good["grid_1"],
                   values=np.zeros((3, 2, 1)))
    elif case == "unsorted-grid":
        _write_npz(path, meta=_meta(), grid_0=np.array([1.0, 0.0]), grid_1=good["grid_1"],
                   values=good["values"])
    else:
        with zipfile.ZipFile(path, "w") as z:
            z.writestr("meta.npy", b"\x93NUMPY\x01\x00v\x00{'descr': '|O', 'fortran_order': "
                       b"False, 'shape': (), }" + b" " * 60 + b"\n" + b"\x80\x04N.")
    with pytest.raises(TableFormatError, match=str(path.name)):
        load(path)


def test_missing_file_gives_table_format_error(tmp_path: Path) -> None:
    with pytest.raises(TableFormatError, match=r"nothing\.npz"):
        load(tmp_path / "nothing.npz")

