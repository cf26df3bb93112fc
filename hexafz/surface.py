"""Control surfaces: sampling over one or two inputs (the others fixed), dumps, baseline checks.

A surface is sampled on a uniform grid over each varying input's range, with the input's
breakpoints added so the kinks show. The default range is the universe; where the universe is
far wider than the sets' cores (legacy pseudo-shoulders at +-1e6), it is narrowed to the span of
the cores plus 25 % on each side, which is where anything happens.

Files: csv (a header of input names then output names, one row per point, every input
including the fixed ones), npz (``inputs``, ``outputs``, ``points``, ``values``) or json.
``compare_baseline`` re-evaluates the controller at a baseline csv's own points, so a baseline
stays valid when the sampling changes.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hexafz.membership import as_trapezoid
from hexafz.model import Controller, Variable

FloatArray = npt.NDArray[np.float64]
Evaluator = Callable[[FloatArray], FloatArray]


class SurfaceError(ValueError):
    """A user error: unknown variable, value outside its universe, unreadable baseline."""


def default_range(var: Variable) -> tuple[float, float]:
    lo, hi = var.universe
    cores: list[float] = []
    for t in var.terms:
        tr = as_trapezoid(t.shape)
        if tr is not None:
            cores.extend(v for v in (tr[1], tr[2]) if math.isfinite(v))
        else:
            cores.extend(v for v in t.shape.breakpoints() if math.isfinite(v))
    if len(cores) >= 2:
        c0, c1 = min(cores), max(cores)
        pad = 0.25 * (c1 - c0) if c1 > c0 else 1.0
        if (hi - lo) > 4.0 * (c1 - c0 + 2 * pad):
            return max(lo, c0 - pad), min(hi, c1 + pad)
    return lo, hi


@dataclass(frozen=True)
class Surface:
    input_names: tuple[str, ...]  # all inputs, controller order
    output_names: tuple[str, ...]
    varying: tuple[int, ...]  # indices of the one or two inputs that vary
    axes: tuple[FloatArray, ...]  # their sample values
    fixed: dict[str, float]
    points: FloatArray  # (N, n_inputs)
    values: FloatArray  # (N, n_outputs)
    source: str  # "exact" | "table"

    def grid(self, output: int = 0) -> FloatArray:
        """Values as an array shaped like the axes (len(axes[0]), len(axes[1]))."""
        return self.values[:, output].reshape(*(a.size for a in self.axes))

    def to_dict(self) -> dict[str, Any]:
        return {
            "inputs": list(self.input_names),
            "outputs": list(self.output_names),
            "varying": [self.input_names[i] for i in self.varying],
            "fixed": self.fixed,
            "source": self.source,
            "points": self.points.tolist(),
            "values": [[v if math.isfinite(v) else None for v in row]
                       for row in self.values.tolist()],
        }

    def save(self, path: str | Path, fmt: str | None = None) -> None:
        p = Path(path)
        fmt = (fmt or p.suffix.lstrip(".") or "csv").lower()
        if fmt == "csv":
            with open(p, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow([*self.input_names, *self.output_names])
                for pt, val in zip(self.points.tolist(), self.values.tolist(), strict=True):
                    w.writerow([repr(v) for v in (*pt, *val)])
        elif fmt == "npz":
            with open(p, "wb") as fh:
                np.savez_compressed(
                    fh, inputs=np.array(self.input_names), outputs=np.array(self.output_names),
                    points=self.points, values=self.values,
                    meta=np.array(json.dumps({"fixed": self.fixed, "source": self.source})))
        elif fmt == "json":
            p.write_text(json.dumps(self.to_dict()) + "\n")
        else:
            raise SurfaceError(f"unknown format '{fmt}' (expected csv, npz or json)")


def sample(
    controller: Controller,
    evaluator: Evaluator,
    varying: Sequence[str] = (),
    fixed: Mapping[str, float] | None = None,
    resolution: int = 101,
    ranges: Mapping[str, tuple[float, float]] | None = None,
    source: str = "exact",
) -> Surface:
    """Sample ``evaluator`` ((N, n_inputs) -> (N, n_outputs)) over one or two inputs.

    ``varying`` defaults to the first two inputs not in ``fixed``; every other input must be
    fixed when there are more than two (its universe's midpoint is NOT assumed).
    """
    names = [v.name for v in controller.inputs]
    fixed = dict(fixed or {})
    for n, val in fixed.items():
        if n not in names:
            raise SurfaceError(f"--fix: unknown input '{n}' (inputs: {', '.join(names)})")
        lo, hi = controller.inputs[names.index(n)].universe
        if not (math.isfinite(val) and lo <= val <= hi):
            raise SurfaceError(f"--fix: {n}={val:g} is outside its universe [{lo:g}, {hi:g}]")
    for n in varying:
        if n not in names:
            raise SurfaceError(f"unknown input '{n}' (inputs: {', '.join(names)})")
        if n in fixed:
            raise SurfaceError(f"input '{n}' cannot both vary and be fixed")
    free = [n for n in names if n not in fixed]
    vary = list(varying) or free[:2]
    rest = [n for n in free if n not in vary]
    if rest:
        raise SurfaceError(
            f"{len(names)} inputs: fix the ones not plotted with --fix ({', '.join(rest)})")
    if not vary:
        raise SurfaceError("nothing varies: every input is fixed")
    if len(vary) > 2:
        raise SurfaceError("at most two inputs can vary")
    if resolution < 2:
        raise SurfaceError("resolution must be at least 2")
    axes = []
    for n in vary:
        var = controller.inputs[names.index(n)]
        lo, hi = (ranges or {}).get(n, default_range(var))
        a = np.linspace(lo, hi, resolution)
        bps = [b for t in var.terms for b in t.shape.breakpoints() if lo < b < hi]
        axes.append(np.unique(np.concatenate([a, np.array(bps, dtype=np.float64)])))
    mesh = np.meshgrid(*axes, indexing="ij")
    pts = np.empty((mesh[0].size, len(names)))
    for i, n in enumerate(names):
        if n in vary:
            pts[:, i] = mesh[vary.index(n)].ravel()
        else:
            pts[:, i] = fixed[n]
    vals = np.asarray(evaluator(pts), dtype=np.float64).reshape(pts.shape[0], -1)
    return Surface(tuple(names), tuple(v.name for v in controller.outputs),
                   tuple(names.index(n) for n in vary), tuple(axes), fixed, pts, vals, source)


@dataclass(frozen=True)
class Difference:
    output: str
    point: tuple[float, ...]
    baseline: float
    current: float

    @property
    def delta(self) -> float:
        return abs(self.current - self.baseline)


@dataclass(frozen=True)
class Comparison:
    points: int
    tolerance: float
    differences: tuple[Difference, ...]  # those beyond the tolerance, worst first
    max_delta: float

    @property
    def ok(self) -> bool:
        return not self.differences


def read_baseline(path: str | Path) -> tuple[list[str], FloatArray]:
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise SurfaceError(f"cannot read baseline {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SurfaceError(f"baseline {path} is not a text csv file") from None
    if not rows:
        raise SurfaceError(f"baseline {path} is empty")
    header = [h.strip() for h in rows[0]]
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=np.float64)
    except ValueError:
        raise SurfaceError(f"baseline {path}: non-numeric value in the data rows") from None
    if data.size == 0 or data.ndim != 2 or data.shape[1] != len(header):
        raise SurfaceError(f"baseline {path}: rows do not match its header of {len(header)} columns")
    return header, data


def compare_baseline(
    controller: Controller, evaluator: Evaluator, path: str | Path, tolerance: float
) -> Comparison:
    """Re-evaluate at the baseline's points and list every output beyond ``tolerance``."""
    header, data = read_baseline(path)
    ins = [v.name for v in controller.inputs]
    outs = [v.name for v in controller.outputs]
    missing = [n for n in (*ins, *outs) if n not in header]
    if missing:
        raise SurfaceError(f"baseline {path} lacks column(s): {', '.join(missing)}")
    pts = np.stack([data[:, header.index(n)] for n in ins], axis=1)
    base = np.stack([data[:, header.index(n)] for n in outs], axis=1)
    cur = np.asarray(evaluator(pts), dtype=np.float64).reshape(pts.shape[0], -1)
    delta = np.abs(cur - base)
    delta = np.where(np.isnan(cur) & np.isnan(base), 0.0, delta)
    delta = np.where(np.isnan(delta), np.inf, delta)
    diffs = []
    for r, o in zip(*np.nonzero(delta > tolerance), strict=True):
        diffs.append(Difference(outs[o], tuple(float(v) for v in pts[r]), float(base[r, o]),
                                float(cur[r, o])))
    diffs.sort(key=lambda d: -d.delta)
    return Comparison(int(pts.shape[0]), tolerance, tuple(diffs),
                      float(delta.max()) if delta.size else 0.0)
