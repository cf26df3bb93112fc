"""Legacy semantics: the chapter's worked example and the five original surfaces."""

from __future__ import annotations

import numpy as np
import pytest
from hexafz.infer import evaluate, trace
from hexafz.model import Controller, Semantics
from tests.engine.conftest import needs_reference
from tests.engine.legacy import NAMES, REFERENCE, legacy_eval


@needs_reference
def test_chapter_example_from_original_files(originals: dict[str, Controller]) -> None:
    # NOTES section 8: error -0.75 m, speed 0 -> 0.3324 with the library's own formula
    c = originals["stabZ"]
    y = evaluate(c, np.array([-0.75, 0.0]), Semantics.LEGACY)
    assert y[0] == pytest.approx(0.3324, abs=1e-4)
    tr = trace(c, {"uavZ_error": -0.75, "speed_uavZ": 0.0}, Semantics.LEGACY)
    fired = {r.name: r.strength for r in tr.fired_rules()}
    assert fired == pytest.approx({"STABZ_NMID_03": 0.25, "STABZ_NNEAR_03": 0.75 / 1.45})


@needs_reference
def test_chapter_example_through_the_loader() -> None:
    loader = pytest.importorskip("hexafz.loader")
    res = loader.load_controller(REFERENCE / "HexaPlus_r_stabZ.fz")
    assert res.controller is not None
    y = evaluate(res.controller, np.array([-0.75, 0.0]), Semantics.LEGACY)
    assert y[0] == pytest.approx(0.3324, abs=1e-4)


@needs_reference
@pytest.mark.parametrize(("err", "expected"), [(0.0, 0.4125), (0.75, 0.48), (3.0, 0.495),
                                                (-3.0, 0.225)])
def test_notes_extra_checks(originals: dict[str, Controller], err: float,
                            expected: float) -> None:
    y = evaluate(originals["stabZ"], np.array([err, 0.0]), Semantics.LEGACY)
    assert y[0] == pytest.approx(expected, abs=1e-4)


def _sample_points(c: Controller, rng: np.random.Generator) -> np.ndarray:
    axes = []
    for v in c.inputs:
        bps = sorted({p for t in v.terms for p in t.shape.params})
        inner = [p for p in bps if abs(p) < 100]
        lo, hi = min(inner) - 0.5, max(inner) + 0.5
        # every breakpoint exactly (strict edges live there), a uniform sweep, the far ends
        axes.append(np.unique(np.concatenate([bps, np.linspace(lo, hi, 41), [bps[0] - 1,
                                                                           bps[-1] + 1]])))
    mesh = np.meshgrid(*axes, indexing="ij")
    grid = np.stack([m.ravel() for m in mesh], axis=1)
    rand = np.stack([rng.uniform(a[1], a[-2], 500) for a in axes], axis=1)
    return np.concatenate([grid, rand])


@needs_reference
@pytest.mark.parametrize("name", NAMES)
def test_legacy_surface_matches_independent_reimplementation(
    originals: dict[str, Controller], name: str
) -> None:
    c = originals[name]
    pts = _sample_points(c, np.random.default_rng(1))
    got = evaluate(c, pts, Semantics.LEGACY)
    want = np.array([legacy_eval(c, list(p)) for p in pts])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


@needs_reference
def test_legacy_nothing_fires_gives_zero(originals: dict[str, Controller]) -> None:
    # beyond the far end points no set fires: FZ_MAX_OUTPUT = 0 (and the model's default)
    y = evaluate(originals["hnav"], np.array([2000.0, 0.05]), Semantics.LEGACY)
    assert y[0] == 0.0
    tr = trace(originals["hnav"], [2000.0, 0.05], Semantics.LEGACY)
    assert tr.outputs[0].default_used and not tr.fired_rules()
