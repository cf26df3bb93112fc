"""Model -> lookup tables, with an error report measured against the exact engine.

The grid of each input holds the universe's ends and every breakpoint of the input's sets that
lies inside it (the surface's kinks in that direction lie there), and is then refined by
bisecting the cells where the table misses the exact engine the most, measured at cell
midpoints, until the requested resolution (nodes per axis) is reached or the requested
tolerance holds. With neither, the tolerance is ``DEFAULT_REL_TOL`` of each output's range.

Discontinuities. Where the surface jumps across a breakpoint (a vertical edge a == b or
c == d; with the legacy strict edges; or where the last firing rule stops, e.g. at the legacy
far-away end points where the output falls back to its default) no table can follow both sides.
The compiler detects every jump at a breakpoint, puts a twin node ``JUMP_WIDTH`` (relative)
beside it, so the table is exact on both sides up to that sliver, and reports each jump
(input, position, size) separately. The slivers are excluded from the error figures, which are
measured at the midpoint of every other cell plus ``random_per_cell`` uniform random points in
each; the report says how many points it used.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hexafz.infer import evaluate
from hexafz.model import Controller, Semantics
from hexafz.tables import CompiledController

FloatArray = npt.NDArray[np.float64]

#: default maximum error, as a fraction of each output's range
DEFAULT_REL_TOL = 0.002
#: tolerance mode stops refining at this many table nodes in all (per axis: its d-th root)
MAX_TOTAL_NODES = 1 << 14
#: cells are not bisected below (narrowest breakpoint gap) / this
MIN_SPLIT_FRACTION = 256.0
#: width of the sliver that carries a jump, relative to max(1, |position|)
JUMP_WIDTH = 1e-9
#: cap on the points of one exact evaluation during refinement (bounds memory and time)
_MAX_POINTS = 2_000_000
_DEBUG = False


@dataclass(frozen=True)
class OutputError:
    name: str
    max_abs: float
    rms: float
    #: where the maximum was found (one value per input) and the two values there
    where: tuple[float, ...]
    exact: float
    table: float
    range: float  # the output's range (universe width), the scale of ``relative``

    @property
    def relative(self) -> float:
        return self.max_abs / self.range if self.range > 0 else math.inf


@dataclass(frozen=True)
class Jump:
    input: str
    at: float
    width: float
    size: float  # the largest difference across it, over the other axes' nodes


@dataclass(frozen=True)
class ErrorReport:
    outputs: tuple[OutputError, ...]
    samples: int
    grid: tuple[int, ...]
    method: str
    jumps: tuple[Jump, ...] = ()
    #: the box the table covers, per input (the universe unless compiled with bounds)
    domain: tuple[tuple[float, float], ...] = ()

    @property
    def max_abs(self) -> float:
        return max((o.max_abs for o in self.outputs), default=0.0)

    @property
    def max_relative(self) -> float:
        return max((o.relative for o in self.outputs), default=0.0)

    def to_dict(self) -> dict[str, Any]:
        return {
            "outputs": [dict(asdict(o), relative=o.relative) for o in self.outputs],
            "samples": self.samples,
            "grid": list(self.grid),
            "method": self.method,
            "jumps": [asdict(j) for j in self.jumps],
            "domain": [list(d) for d in self.domain],
        }

    def format_text(self, input_names: tuple[str, ...] = ()) -> str:
        lines = [f"grid {' x '.join(str(n) for n in self.grid)} nodes; error measured at "
                 f"{self.samples} points ({self.method})"]
        for o in self.outputs:
            at = ", ".join(
                f"{n}={v:.6g}" for n, v in zip(input_names or
                                                 tuple(f"x{k}" for k in range(len(o.where))),
                                                 o.where, strict=False))
            lines.append(
                f"{o.name}: max error {o.max_abs:.3g} ({100 * o.relative:.3g} % of range "
                f"{o.range:.6g}), rms {o.rms:.3g}; max at {at}")
        for j in self.jumps:
            lines.append(f"jump in {j.input} at {j.at:.9g}: {j.size:.3g} (carried by a "
                         f"{j.width:.1e} sliver, not counted above)")
        return "\n".join(lines)


def source_hash(controller: Controller) -> str:
    """sha256 over the controller's source files (or its model when it has none)."""
    h = hashlib.sha256()
    read = False
    for src in controller.sources:
        p = Path(src)
        if p.is_file():
            h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
            read = True
    if not read:
        h.update(repr(controller).encode())
    return h.hexdigest()


def output_range(controller: Controller, index: int) -> float:
    lo, hi = controller.outputs[index].universe
    return float(hi - lo)


def _base_axis(lo: float, hi: float, points: list[float]) -> list[float]:
    if not hi > lo:
        lo, hi = lo - 0.5, hi + 0.5
    inner = sorted({p for p in points if lo < p < hi and math.isfinite(p)})
    return [lo, *inner, hi]


def _grid_points(axes: list[FloatArray]) -> FloatArray:
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def _exact(controller: Controller, pts: FloatArray, semantics: Semantics) -> FloatArray:
    out = np.empty((pts.shape[0], len(controller.outputs)))
    for s in range(0, pts.shape[0], _MAX_POINTS):
        out[s : s + _MAX_POINTS] = evaluate(controller, pts[s : s + _MAX_POINTS], semantics)
    return out


def _interp(axes: list[FloatArray], table: FloatArray, pts: FloatArray) -> FloatArray:
    """Multilinear interpolation (reference implementation, used while compiling)."""
    d = len(axes)
    idx = []
    fr = []
    for k, g in enumerate(axes):
        x = np.clip(pts[:, k], g[0], g[-1])
        i = np.clip(np.searchsorted(g, x, side="right") - 1, 0, g.size - 2)
        idx.append(i)
        fr.append((x - g[i]) / (g[i + 1] - g[i]))
    out = np.zeros((pts.shape[0], table.shape[-1]))
    for corner in np.ndindex(*(2,) * d):
        w = np.ones(pts.shape[0])
        sel = []
        for k, c in enumerate(corner):
            w = w * (fr[k] if c else 1.0 - fr[k])
            sel.append(idx[k] + c)
        out += w[:, None] * table[tuple(sel)]
    return out


def compile_controller(
    controller: Controller,
    semantics: Semantics = Semantics.STANDARD,
    resolution: int | None = None,
    tolerance: float | None = None,
    *,
    random_per_cell: int = 1,
    seed: int = 0,
    bounds: Mapping[str, tuple[float, float]] | None = None,
) -> CompiledController:
    """Compile to one table per output over the inputs' grid; see the module docstring.

    ``resolution``: nodes per axis (at least the breakpoints). ``tolerance``: the largest
    acceptable absolute error, in each output's unit. ``bounds``: compile over a sub-box of
    some inputs' universes (name -> (lo, hi)); beyond it the table clamps, which is then *not*
    exact, and the error report covers the box only. The error report is in ``.error`` and
    ``.report``.
    """
    bounds = dict(bounds or {})
    unknown = [n for n in bounds if n not in {v.name for v in controller.inputs}]
    if unknown:
        raise ValueError(f"bounds name unknown input(s): {', '.join(unknown)}")
    if resolution is not None and tolerance is not None:
        raise ValueError("give a resolution or a tolerance, not both")
    if resolution is not None and resolution < 2:
        raise ValueError("resolution must be at least 2 nodes per axis")
    if tolerance is not None and not tolerance > 0:
        raise ValueError("tolerance must be positive")
    if not controller.inputs or not controller.outputs:
        raise ValueError("a controller needs at least one input and one output to compile")
    n_out = len(controller.outputs)
    ranges = np.array([output_range(controller, o) for o in range(n_out)])
    scale = np.where(ranges > 0, ranges, 1.0)
    if tolerance is None and resolution is None:
        tol_abs = DEFAULT_REL_TOL * scale
    elif tolerance is not None:
        tol_abs = np.full(n_out, float(tolerance))
    else:
        tol_abs = np.zeros(n_out)

    axes_l: list[list[float]] = []
    for v in controller.inputs:
        breaks = [b for t in v.terms for b in t.shape.breakpoints()]
        lo, hi = bounds.get(v.name, v.universe)
        if not lo < hi:
            raise ValueError(f"bounds of {v.name} must have lo < hi")
        axes_l.append(_base_axis(lo, hi, breaks))

    # --- jumps at breakpoints: twin nodes -------------------------------------------------
    jumps: list[Jump] = []
    base = [np.array(a) for a in axes_l]
    probe_axes = [np.unique(np.concatenate([a, 0.5 * (a[1:] + a[:-1])])) for a in base]
    twins: list[list[float]] = [[] for _ in axes_l]
    for k, a in enumerate(base):
        others = [probe_axes[j] for j in range(len(base)) if j != k]
        other_pts = _grid_points(others) if others else np.zeros((1, 0))
        for p in a:
            dlt = JUMP_WIDTH * max(1.0, abs(float(p)))
            trio = [p - dlt, p, p + dlt]
            rows = []
            for xv in trio:
                pts = np.insert(other_pts, k, xv, axis=1)
                rows.append(_exact(controller, pts, semantics))
            left = np.nanmax(np.abs(rows[1] - rows[0]) / scale) if p > a[0] else 0.0
            right = np.nanmax(np.abs(rows[2] - rows[1]) / scale) if p < a[-1] else 0.0
            thr = 1e-6
            if left > thr:
                twins[k].append(p - dlt)
            if right > thr:
                twins[k].append(p + dlt)
            if left > thr or right > thr:
                size = float(max(left, right) * scale.max())
                jumps.append(Jump(controller.inputs[k].name, float(p), dlt, size))
    axes = [np.array(sorted(set(axes_l[k]) | set(twins[k]))) for k in range(len(axes_l))]

    def sliver_mask(g: FloatArray) -> npt.NDArray[np.bool_]:
        w = np.diff(g)
        ref = JUMP_WIDTH * np.maximum(1.0, np.abs(g[:-1])) * 1.5
        return np.asarray(w <= ref)

    # --- refinement ---------------------------------------------------------------------
    cap = max(2, int(MAX_TOTAL_NODES ** (1.0 / len(axes))))
    nodes_cache: tuple[list[FloatArray], FloatArray] | None = None
    mids_cache: tuple[list[FloatArray], FloatArray] | None = None

    def grid_values(
        coords: list[FloatArray], cache: tuple[list[FloatArray], FloatArray] | None
    ) -> FloatArray:
        """Exact values on the tensor grid ``coords``, reusing the cached grid's values."""
        shape = tuple(c.size for c in coords)
        out = np.empty((*shape, n_out))
        todo = np.ones(shape, dtype=bool)
        if cache is not None:
            old, vals = cache
            sel_new, sel_old = [], []
            for c, o in zip(coords, old, strict=True):
                _, i_new, i_old = np.intersect1d(c, o, assume_unique=True, return_indices=True)
                sel_new.append(i_new)
                sel_old.append(i_old)
            out[np.ix_(*sel_new)] = vals[np.ix_(*sel_old)]
            todo[np.ix_(*sel_new)] = False
        if todo.any():
            pts = _grid_points(coords).reshape(*shape, len(coords))[todo]
            out[todo] = _exact(controller, pts, semantics)
        return out

    # never bisect below a fraction of the narrowest breakpoint gap: near a universe edge where
    # every set vanishes the surface has a 0/0 corner that bisection would chase forever
    min_width = []
    for g in axes:
        w = np.diff(g)
        w = w[w > 1e-6 * (g[-1] - g[0])]
        min_width.append(float(w.min()) / MIN_SPLIT_FRACTION if w.size else 0.0)
    target = resolution
    while True:
        table = grid_values(axes, nodes_cache)
        nodes_cache = ([g.copy() for g in axes], table)
        mids = [0.5 * (g[1:] + g[:-1]) for g in axes]
        exact_mid = grid_values(mids, mids_cache)
        mids_cache = (mids, exact_mid)
        err = np.abs(exact_mid.reshape(-1, n_out) - _interp(axes, table, _grid_points(mids)))
        cells_shape = tuple(g.size - 1 for g in axes)
        rel = np.nan_to_num((err / scale).max(axis=1)).reshape(cells_shape)
        masks = [sliver_mask(g) for g in axes]
        for k, m in enumerate(masks):
            if m.any():
                sel: list[Any] = [slice(None)] * len(axes)
                sel[k] = np.nonzero(m)[0]
                rel[tuple(sel)] = 0.0
        changed = False
        for k, g in enumerate(axes):
            other = tuple(j for j in range(len(axes)) if j != k)
            slab = rel.max(axis=other) if other else rel
            slab = np.where(masks[k] | (np.diff(g) < 2.0 * min_width[k]), 0.0, slab)
            if target is not None:
                room = target - g.size
                if room <= 0:
                    continue
                # the worst intervals first: bisecting where the error is largest is what lowers
                # the maximum (corners of legacy pseudo-shoulders need many halvings)
                order = np.argsort(-slab)
                pick = order[: min(room, max(1, g.size // 2))]
                pick = pick[(slab[pick] > 1e-12) & (slab[pick] >= 0.5 * slab.max())]
            else:
                tol_rel = float((tol_abs / scale).min())
                room = cap - g.size
                if room <= 0:
                    continue
                cand = np.nonzero((slab > tol_rel * 0.8) & (slab >= 0.5 * slab.max()))[0]
                pick = cand[np.argsort(-slab[cand])][: min(room, max(1, g.size // 2))]
            if pick.size:
                new = 0.5 * (g[pick] + g[pick + 1])
                axes[k] = np.unique(np.concatenate([g, new]))
                changed = True
        if _DEBUG:
            print("round", [g.size for g in axes], float(rel.max()))
        if not changed:
            break
    axes, table = nodes_cache

    # --- the report -----------------------------------------------------------------------
    rng = np.random.default_rng(seed)
    mids_pts = _grid_points([0.5 * (g[1:] + g[:-1]) for g in axes])
    assert mids_cache is not None
    mid_err = np.abs(mids_cache[1].reshape(-1, n_out) - _interp(axes, table, mids_pts))
    keep = np.ones(mids_pts.shape[0], dtype=bool)
    cell_idx = []
    for k, g in enumerate(axes):
        ci = np.clip(np.searchsorted(g, mids_pts[:, k]) - 1, 0, g.size - 2)
        cell_idx.append(ci)
        keep &= ~sliver_mask(g)[ci]
    pts_all = [mids_pts[keep]]
    err_all = [mid_err[keep]]
    for _ in range(random_per_cell):
        cell_lo = np.stack([axes[k][cell_idx[k][keep]] for k in range(len(axes))], axis=1)
        cell_hi = np.stack([axes[k][cell_idx[k][keep] + 1] for k in range(len(axes))], axis=1)
        rp = cell_lo + (cell_hi - cell_lo) * rng.random(cell_lo.shape)
        re = np.abs(_exact(controller, rp, semantics) - _interp(axes, table, rp))
        pts_all.append(rp)
        err_all.append(re)
    pts = np.concatenate(pts_all)
    errs = np.concatenate(err_all)
    outs = []
    for o in range(n_out):
        e = errs[:, o]
        e = np.where(np.isnan(e), 0.0, e)
        i = int(np.argmax(e)) if e.size else 0
        where = tuple(float(v) for v in pts[i]) if e.size else ()
        exact = float(_exact(controller, pts[i : i + 1], semantics)[0, o]) if e.size else 0.0
        tab = float(_interp(axes, table, pts[i : i + 1])[0, o]) if e.size else 0.0
        outs.append(OutputError(
            controller.outputs[o].name, float(e.max()) if e.size else 0.0,
            float(np.sqrt(np.mean(e * e))) if e.size else 0.0, where, exact, tab,
            float(ranges[o])))
    report = ErrorReport(
        tuple(outs), int(pts.shape[0]), tuple(g.size for g in axes),
        f"every cell's midpoint plus {random_per_cell} random point(s) per cell", tuple(jumps),
        tuple((float(g[0]), float(g[-1])) for g in axes))
    cc = CompiledController(
        tuple(axes), table,
        tuple(v.name for v in controller.inputs), tuple(v.name for v in controller.outputs),
        semantics.value, source_hash(controller), controller.name,
        tuple(v.unit for v in controller.inputs), tuple(v.unit for v in controller.outputs),
        report.to_dict(), report,
    )
    return cc
