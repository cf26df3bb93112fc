"""Model -> lookup tables, with an error report measured against the exact engine.

The grid of each input holds the universe's ends and every breakpoint of the input's sets that
lies inside it (the surface's kinks in that direction lie there). It is then refined, round by
round, by bisecting intervals where the table misses the exact engine, until the requested
resolution (nodes per axis) is reached or the requested tolerance holds (with neither, the
tolerance is ``DEFAULT_REL_TOL`` of each output's range, within ``MAX_TOTAL_NODES`` nodes).

Where to bisect. Every round samples the exact surface at the midpoint of every cell edge and
at every cell's centre. An edge midpoint's error comes from interpolating along that edge's
input only, so it blames that input; what the centre misses beyond the edges (a kink running
across the cell, as ``min`` of two inputs' degrees draws) blames every input. Intervals are
bisected worst first, and a surface steep in one input refines only that input, which matters
on a tensor grid where a node costs a whole row of the other inputs.

Discontinuities. Where the surface jumps across a breakpoint (a vertical edge a == b or
c == d; with the legacy strict edges; or where the last firing rule stops, e.g. at the legacy
far-away end points where the output falls back to its default) no table can follow both sides.
The compiler detects every jump at a breakpoint, puts a twin node ``JUMP_WIDTH`` (relative)
beside it, so the table is exact on both sides up to that sliver, and reports each jump
(input, position, size) separately. The slivers are excluded from the error figures.

Singular points. Near a node where no rule fires (see ``WEAK_ACTIVATION``) the output is a
ratio of vanishing activations; where several vanish together (a corner of the universe in
the original stab_yaw and hnav files) its limit depends on the direction of approach, the
surface is self-similar about that point and bisection would chase it forever. Cells touching
such nodes are bisected only down to a coarser floor. Nothing is excluded from the figures:
their error is counted, and the report lists the places as ``unresolved``.

The error figures are measured at every sample point of the last round (cell centres and edge
midpoints), ``random_per_cell`` uniform random points in every cell, a dense lattice in up to
``DENSE_CELLS`` of the worst cells and a zoom on the maximum in ``ZOOM_CELLS`` of them; the
report says how many points it used and where the maximum is, with the exact and table values
there. It is the maximum over those points: a kink that crosses a cell away from its centre
and edge midpoints, in a cell whose samples stay below a quarter of the maximum, can hide a
larger error (random 2-input controllers on coarse grids show up to about 20 %).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hexafz.infer import evaluate, rule_strengths
from hexafz.model import Controller, Semantics
from hexafz.tables import CompiledController

FloatArray = npt.NDArray[np.float64]

#: default maximum error, as a fraction of each output's range
DEFAULT_REL_TOL = 0.004
#: tolerance mode stops refining at this many table nodes in all (the product of the axes)
MAX_TOTAL_NODES = 1 << 16
#: cells are not bisected below (narrowest breakpoint gap of the axis) / this
MIN_SPLIT_FRACTION = 4096.0
#: width of the sliver that carries a jump, relative to max(1, |position|)
JUMP_WIDTH = 1e-9
#: tolerance mode refines intervals whose sampled error exceeds this fraction of the tolerance
#: (the report samples more points than the refinement does)
REFINE_MARGIN = 0.8
#: a node where no rule fires above this (relative to the largest rule weight) is weak: near
#: it the output is a ratio of vanishing activations, which where several vanish together
#: (e.g. a corner of the universe) depends on the direction of approach and no table can
#: follow. Cells touching a weak node are bisected only down to (narrowest breakpoint gap) /
#: ``WEAK_SPLIT_FRACTION``; their error stays in the figures and is listed as ``unresolved``.
WEAK_ACTIVATION = 1e-2
WEAK_SPLIT_FRACTION = 64.0
#: tolerance mode: times the report's random and lattice points may send the refinement back
REPORT_ROUNDS = 4
#: the report also samples a dense lattice in up to this many of the worst cells, and zooms in
#: on the maximum in this many of them
DENSE_CELLS = 512
ZOOM_CELLS = 16
#: cap on the points of one exact evaluation during refinement (bounds memory and time)
_MAX_POINTS = 2_000_000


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
class Unresolved:
    """Where cells at the minimum width still miss the tolerance (the surface is singular)."""

    where: tuple[float, ...]
    relative: float  # the largest error there, as a fraction of the output's range


@dataclass(frozen=True)
class ErrorReport:
    outputs: tuple[OutputError, ...]
    samples: int
    grid: tuple[int, ...]
    method: str
    jumps: tuple[Jump, ...] = ()
    #: the box the table covers, per input (the universe unless compiled with bounds)
    domain: tuple[tuple[float, float], ...] = ()
    #: tolerance mode: places refinement could not fix (see ``format_text``)
    unresolved: tuple[Unresolved, ...] = ()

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
            "unresolved": [asdict(u) for u in self.unresolved],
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
        names = input_names or tuple(f"x{k}" for k in range(len(self.grid)))
        for u in self.unresolved:
            at = ", ".join(f"{n}={v:.6g}" for n, v in zip(names, u.where, strict=False))
            lines.append(f"unresolved near {at}: {100 * u.relative:.3g} % of range (counted "
                         f"above) where refinement stops: no rule fires there, or the cells are "
                         f"at the minimum width")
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


def _max_strength(controller: Controller, pts: FloatArray, semantics: Semantics) -> FloatArray:
    """(N, 1): the strongest rule's firing strength (weight applied) at each point."""
    out = np.zeros((pts.shape[0], 1))
    if controller.rules:
        for s in range(0, pts.shape[0], _MAX_POINTS):
            out[s : s + _MAX_POINTS, 0] = rule_strengths(
                controller, pts[s : s + _MAX_POINTS], semantics).max(axis=1)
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


def _sliver_mask(g: FloatArray) -> npt.NDArray[np.bool_]:
    """The intervals of axis ``g`` that are jump slivers."""
    ref = JUMP_WIDTH * np.maximum(1.0, np.abs(g[:-1])) * 1.5
    return np.asarray(np.diff(g) <= ref)


def _zero_slivers(cells: FloatArray, masks: list[npt.NDArray[np.bool_]]) -> FloatArray:
    out = cells.copy()
    for k, m in enumerate(masks):
        if m.any():
            sel: list[Any] = [slice(None)] * cells.ndim
            sel[k] = m
            out[tuple(sel)] = 0.0
    return out


def _pair(a: FloatArray, k: int) -> tuple[FloatArray, FloatArray]:
    """The array without its last / first entry along axis ``k``."""
    n = a.shape[k]
    return a.take(np.arange(n - 1), axis=k), a.take(np.arange(1, n), axis=k)


def _to_cells(a: npt.NDArray[Any], skip: int) -> npt.NDArray[Any]:
    """Max over the two neighbours along every axis but ``skip``: edge values -> cell values."""
    for j in range(a.ndim):
        if j != skip:
            lo, hi = _pair(a, j)
            a = np.maximum(lo, hi)
    return a


class _GridValues:
    """Exact values on tensor grids, reusing every value computed on earlier grids."""

    def __init__(self, fn: Callable[[FloatArray], FloatArray], n_out: int) -> None:
        self.fn = fn
        self.n_out = n_out
        self.store: dict[object, tuple[list[FloatArray], FloatArray]] = {}
        self.evaluated = 0

    def get(self, key: object, coords: list[FloatArray]) -> FloatArray:
        shape = tuple(c.size for c in coords)
        out = np.empty((*shape, self.n_out))
        todo = np.ones(shape, dtype=bool)
        for old, vals in self.store.values():
            sel_new, sel_old = [], []
            for c, o in zip(coords, old, strict=True):
                _, i_new, i_old = np.intersect1d(c, o, assume_unique=True, return_indices=True)
                sel_new.append(i_new)
                sel_old.append(i_old)
            if all(i.size for i in sel_new):
                out[np.ix_(*sel_new)] = vals[np.ix_(*sel_old)]
                todo[np.ix_(*sel_new)] = False
        if todo.any():
            pts = _grid_points(coords).reshape(*shape, len(coords))[todo]
            out[todo] = self.fn(pts)
            self.evaluated += pts.shape[0]
        self.store[key] = ([c.copy() for c in coords], out)
        return out


@dataclass
class _Samples:
    """The exact surface at the nodes (the table), at the midpoint of every cell edge and at
    every cell's centre, and the table's errors there (absolute, per output)."""

    axes: list[FloatArray]
    scale: FloatArray
    nodes: FloatArray
    edge_err: list[FloatArray]  # axis k: shape of the nodes with n_k - 1 along k
    centre_err: FloatArray | None  # cells; None for one input (the edges are the centres)

    def _rel(self, a: FloatArray) -> FloatArray:
        return np.asarray(np.nan_to_num(a / self.scale).max(axis=-1))

    def edge_cells(self) -> list[FloatArray]:
        return [_to_cells(self._rel(e), k) for k, e in enumerate(self.edge_err)]

    def cell_error(self) -> FloatArray:
        """The largest sampled relative error on each cell (its centre or an edge midpoint)."""
        out = np.maximum.reduce(self.edge_cells())
        if self.centre_err is not None:
            out = np.maximum(out, self._rel(self.centre_err))
        return np.asarray(out)

    def axis_scores(self, cell_err: FloatArray,
                    blocked: list[npt.NDArray[np.bool_]]) -> list[FloatArray]:
        """Per axis and interval: the worst error of the cells that bisecting it would fix.

        An edge midpoint's error comes from interpolating along that edge only, so it blames
        one axis; the part of the centre's error the edges do not explain (a kink running
        across the cell) blames every axis. A cell is charged to the axes with at least half
        of its largest blame: a surface steep in one input refines that input only. A cell is
        never charged to an axis where it is ``blocked``.
        """
        edges = self.edge_cells()
        if self.centre_err is not None:
            rest = np.maximum(self._rel(self.centre_err) - np.add.reduce(edges), 0.0)
        else:
            rest = np.zeros_like(cell_err)
        blame = [e + rest for e in edges]
        top = np.maximum.reduce(blame)
        out = []
        for k, b in enumerate(blame):
            # (a cell only the report's extra points found wrong blames every axis)
            charged = np.where(((b >= 0.5 * top) & (b > 0) | (top == 0)) & ~blocked[k],
                               cell_err, 0.0)
            other = tuple(j for j in range(cell_err.ndim) if j != k)
            out.append(np.asarray(charged.max(axis=other) if other else charged))
        return out

    def points_and_errors(
        self, masks: list[npt.NDArray[np.bool_]]
    ) -> tuple[list[FloatArray], list[FloatArray]]:
        """Every sample point outside the jump slivers, with its absolute errors."""
        mids = [0.5 * (g[1:] + g[:-1]) for g in self.axes]
        pts, errs = [], []
        for k, e in enumerate(self.edge_err):
            coords = [mids[k] if j == k else g for j, g in enumerate(self.axes)]
            keep = np.ones(e.shape[:-1], dtype=bool)
            sel: list[Any] = [slice(None)] * len(self.axes)
            sel[k] = masks[k]
            keep[tuple(sel)] = False
            pts.append(_grid_points(coords)[keep.ravel()])
            errs.append(e.reshape(-1, e.shape[-1])[keep.ravel()])
        if self.centre_err is not None:
            keep = _zero_slivers(np.ones(self.centre_err.shape[:-1]), masks) > 0
            pts.append(_grid_points(mids)[keep.ravel()])
            errs.append(self.centre_err.reshape(-1, self.centre_err.shape[-1])[keep.ravel()])
        return pts, errs


def _sample_errors(axes: list[FloatArray], values: _GridValues, scale: FloatArray) -> _Samples:
    table = values.get("nodes", axes)
    mids = [0.5 * (g[1:] + g[:-1]) for g in axes]
    edge_err = []
    for k in range(len(axes)):
        exact = values.get(("edge", k), [mids[k] if j == k else g for j, g in enumerate(axes)])
        lo, hi = _pair(table, k)
        edge_err.append(np.abs(exact - 0.5 * (lo + hi)))
    centre_err = None
    if len(axes) > 1:
        exact = values.get("centre", mids)
        avg = table
        for k in range(len(axes)):
            lo, hi = _pair(avg, k)
            avg = 0.5 * (lo + hi)
        centre_err = np.abs(exact - avg)
    return _Samples(axes, scale, table, edge_err, centre_err)


def _outer(parts: list[Any], op: Any = np.logical_and) -> Any:
    """Per-axis factors combined by ``op`` into an array shaped like the cells."""
    out = parts[0]
    for q in parts[1:]:
        out = op.outer(out, q)
    return np.asarray(out)


def _cell_points(axes: list[FloatArray], cells: npt.NDArray[np.intp],
                 frac: FloatArray) -> FloatArray:
    """Points at fractions ``frac`` (N, d) of the flat-indexed ``cells`` (N,)."""
    idx = np.unravel_index(cells, tuple(g.size - 1 for g in axes))
    lo = np.stack([g[i] for g, i in zip(axes, idx, strict=True)], axis=1)
    hi = np.stack([g[i + 1] for g, i in zip(axes, idx, strict=True)], axis=1)
    return np.asarray(lo + (hi - lo) * frac)


def _cells_of(axes: list[FloatArray], pts: FloatArray) -> npt.NDArray[np.intp]:
    """Flat index of the cell holding each point."""
    idx = [np.clip(np.searchsorted(g, pts[:, k], side="right") - 1, 0, g.size - 2)
           for k, g in enumerate(axes)]
    return np.asarray(np.ravel_multi_index(tuple(idx), tuple(g.size - 1 for g in axes)))


def _unresolved(axes: list[FloatArray], stuck: npt.NDArray[np.bool_], pts: FloatArray,
                rel: FloatArray, tol_rel: float, limit: int = 8) -> tuple[Unresolved, ...]:
    """The worst point of each stuck cell (self-similar, or at the minimum width) that misses the
    tolerance; cells that touch one another count once."""
    bad = np.nonzero(rel > tol_rel)[0]
    if not bad.size:
        return ()
    cells = _cells_of(axes, pts[bad])
    ok = stuck.ravel()[cells]
    bad, cells = bad[ok], cells[ok]
    found: list[tuple[float, tuple[float, ...], tuple[int, ...]]] = []
    shape = tuple(g.size - 1 for g in axes)
    for i, c in sorted(zip(bad.tolist(), cells.tolist(), strict=True), key=lambda t: -rel[t[0]]):
        idx = tuple(int(v) for v in np.unravel_index(c, shape))
        near = [f for f in found if max(abs(a - b) for a, b in zip(idx, f[2], strict=True)) <= 8]
        if near:
            continue
        found.append((float(rel[i]), tuple(float(v) for v in pts[i]), idx))
        if len(found) >= limit:
            break
    return tuple(Unresolved(w, r) for r, w, _ in found)

def _refine(axes: list[FloatArray], values: _GridValues, firing: _GridValues,
            scale: FloatArray, gaps: list[float], floor: list[float], threshold: float,
            resolution: int | None, extra_pts: FloatArray,
            extra_exact: FloatArray) -> tuple[_Samples, list[npt.NDArray[np.bool_]]]:
    """Bisect round by round (see the module docstring); the samples of the final grid and,
    per axis, the cells that may not be bisected along it any more."""
    axes = list(axes)
    while True:
        s = _sample_errors(axes, values, scale)
        masks = [_sliver_mask(g) for g in axes]
        cell_err = s.cell_error()
        if extra_pts.shape[0]:
            rel = np.nan_to_num(np.abs(extra_exact - _interp(axes, s.nodes, extra_pts)) / scale)
            np.maximum.at(cell_err.reshape(-1), _cells_of(axes, extra_pts), rel.max(axis=1))
        cell_err = _zero_slivers(cell_err, masks)
        weak = _to_cells(firing.get("nodes", axes)[..., 0] < WEAK_ACTIVATION, -1)
        blocked = [weak & _outer([np.diff(h) < 2.0 * gap / WEAK_SPLIT_FRACTION if j == k
                                  else np.ones(h.size - 1, dtype=bool)
                                  for j, (h, gap) in enumerate(zip(axes, gaps, strict=True))])
                   for k in range(len(axes))]
        scores = s.axis_scores(cell_err, blocked)
        candidates: list[tuple[float, int, int]] = []
        for k, g in enumerate(axes):
            slab = np.where(masks[k] | (np.diff(g) < 2.0 * floor[k]), 0.0, scores[k])
            if resolution is not None:
                room = resolution - g.size
                if room <= 0 or not slab.max() > 1e-12:
                    continue
                # the worst intervals first, at most doubling the axis per round: bisecting where
                # the error is largest is what lowers the maximum
                order = np.argsort(-slab)[: min(room, max(1, g.size // 2))]
                order = order[(slab[order] > 1e-12) & (slab[order] >= 0.5 * slab.max())]
            else:
                order = np.nonzero(slab > threshold)[0]
                order = order[np.argsort(-slab[order])][: max(1, g.size // 2)]
            candidates.extend((float(slab[i]), k, int(i)) for i in order)
        # worst first over all axes; tolerance mode stops at the node budget (a new node on
        # axis k costs one node per point of the other axes' grid)
        candidates.sort(key=lambda c: -c[0])
        sizes = [g.size for g in axes]
        picks: list[list[int]] = [[] for _ in axes]
        for _, k, i in candidates:
            if resolution is None:
                trial = sizes.copy()
                trial[k] += 1
                if math.prod(trial) > MAX_TOTAL_NODES:
                    continue
            sizes[k] += 1
            picks[k].append(i)
        if not any(picks):
            return s, blocked
        for k, pk in enumerate(picks):
            if pk:
                g = axes[k]
                idx = np.array(pk)
                axes[k] = np.unique(np.concatenate([g, 0.5 * (g[idx] + g[idx + 1])]))


def _report_samples(s: _Samples, masks: list[npt.NDArray[np.bool_]], lattice: FloatArray,
                    random_per_cell: int, rng: np.random.Generator,
                    fn: Callable[[FloatArray], FloatArray]) -> tuple[FloatArray, FloatArray]:
    """The points the error figures are measured at, outside the jump slivers, and the
    absolute errors there: the refinement's last samples, random points in every cell, then a
    dense lattice in the worst cells (inside a cell the error of a smooth surface peaks near
    the centre, but a kink crossing the cell can move it)."""
    axes, table = s.axes, s.nodes
    d = len(axes)
    pts_all, err_all = s.points_and_errors(masks)
    keep = _zero_slivers(np.ones(tuple(g.size - 1 for g in axes)), masks) > 0
    flat = np.flatnonzero(keep.ravel())
    for _ in range(random_per_cell):
        rp = _cell_points(axes, flat, rng.random((flat.size, d)))
        pts_all.append(rp)
        err_all.append(np.abs(fn(rp) - _interp(axes, table, rp)))
    scale = s.scale
    pts = np.concatenate(pts_all)
    errs = np.nan_to_num(np.concatenate(err_all))
    rel = (errs / scale).max(axis=1)
    order = np.argsort(-rel)
    order = order[rel[order] >= 0.25 * rel[order[0]]] if order.size else order
    worst = _cells_of(axes, pts[order])
    worst = worst[np.sort(np.unique(worst, return_index=True)[1])][:DENSE_CELLS]
    if not worst.size:
        return pts, errs
    # a lattice in every cell whose samples reach a quarter of the largest error (a kink inside
    # a cell can hide most of its peak from the centre and edge midpoints),
    # then zoom in twice, four-fold each, around the best lattice point of the worst of them
    step = 1.0 / (len(lattice) + 1)
    frac = np.tile(_grid_points([lattice] * d), (worst.size, 1))
    cells = np.repeat(worst, len(lattice) ** d)
    near = _grid_points([np.linspace(-1.0, 1.0, 9)] * d)
    for level in range(3):
        lp = _cell_points(axes, cells, frac)
        le = np.nan_to_num(np.abs(fn(lp) - _interp(axes, table, lp)))
        pts = np.concatenate([pts, lp])
        errs = np.concatenate([errs, le])
        if level == 2:
            break
        lr = (le / scale).max(axis=1)
        best: dict[int, int] = {}
        for i in np.argsort(-lr).tolist():
            best.setdefault(int(cells[i]), i)
            if len(best) >= ZOOM_CELLS:
                break
        centre = frac[list(best.values())]
        frac = np.clip((centre[:, None, :] + step * near[None, :, :]).reshape(-1, d), 0.0, 1.0)
        cells = np.repeat(np.array(list(best), dtype=np.intp), near.shape[0])
        step /= 4.0
    return pts, errs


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

    gaps, floor = [], []
    for g in axes:
        w = np.diff(g)
        w = w[w > 1e-6 * (g[-1] - g[0])]
        gaps.append(float(w.min()) if w.size else 0.0)
        floor.append(gaps[-1] / MIN_SPLIT_FRACTION)
    tol_rel = float((tol_abs / scale).min())
    threshold = REFINE_MARGIN * tol_rel if resolution is None else 1e-12
    values = _GridValues(lambda p: _exact(controller, p, semantics), n_out)
    top_weight = max((r.weight for r in controller.rules), default=1.0) or 1.0
    firing = _GridValues(lambda p: _max_strength(controller, p, semantics) / top_weight, 1)
    rng = np.random.default_rng(seed)
    d = len(axes)
    lattice = np.linspace(0.0, 1.0, {1: 33, 2: 7, 3: 5}.get(d, 3))[1:-1]
    # points the report found above the tolerance: they join the refinement's samples
    extra_pts = np.zeros((0, d))
    extra_exact = np.zeros((0, n_out))
    for _ in range(REPORT_ROUNDS):
        s, blocked = _refine(axes, values, firing, scale, gaps, floor, threshold, resolution,
                             extra_pts, extra_exact)
        axes = s.axes
        table = s.nodes
        masks = [_sliver_mask(g) for g in axes]
        pts, errs = _report_samples(s, masks, lattice, random_per_cell, rng,
                                    lambda q: _exact(controller, q, semantics))
        stuck = _outer([np.diff(g) < 2.0 * f for g, f in zip(axes, floor, strict=True)],
                       np.logical_or)
        stuck |= np.logical_or.reduce(blocked)
        rel = (errs / scale).max(axis=1)
        over = rel > tol_rel
        if resolution is not None or not over.any():
            break
        over &= ~stuck.ravel()[_cells_of(axes, pts)]
        if not over.any() or math.prod(g.size for g in axes) >= MAX_TOTAL_NODES:
            break
        extra_pts = np.concatenate([extra_pts, pts[over]])
        extra_exact = np.concatenate([extra_exact, _exact(controller, pts[over], semantics)])

    outs = []
    for o in range(n_out):
        e = errs[:, o]
        i = int(np.argmax(e)) if e.size else 0
        where = tuple(float(v) for v in pts[i]) if e.size else ()
        exact = float(_exact(controller, pts[i : i + 1], semantics)[0, o]) if e.size else 0.0
        tab = float(_interp(axes, table, pts[i : i + 1])[0, o]) if e.size else 0.0
        # the figure is recomputed at its location, so that max_abs == |exact - table| there
        # exactly (the sampled value can differ from it by rounding of the interpolation)
        outs.append(OutputError(
            controller.outputs[o].name, abs(exact - tab),
            float(np.sqrt(np.mean(e * e))) if e.size else 0.0, where, exact, tab,
            float(ranges[o])))
    n_cells = math.prod(g.size - 1 for g in axes)
    unresolved = _unresolved(axes, stuck, pts, rel,
                             tol_rel if resolution is None else math.inf)
    report = ErrorReport(
        tuple(outs), int(pts.shape[0]), tuple(g.size for g in axes),
        f"every cell's centre and edge midpoints, {random_per_cell} random point(s) per cell "
        f"and a {len(lattice)}^{d} lattice in up to {min(DENSE_CELLS, n_cells)} worst cells, "
        f"zooming in on the maximum",
        tuple(jumps), tuple((float(g[0]), float(g[-1])) for g in axes), unresolved)
    cc = CompiledController(
        tuple(axes), table,
        tuple(v.name for v in controller.inputs), tuple(v.name for v in controller.outputs),
        semantics.value, source_hash(controller), controller.name,
        tuple(v.unit for v in controller.inputs), tuple(v.unit for v in controller.outputs),
        report.to_dict(), report,
    )
    return cc
