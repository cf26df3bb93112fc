"""Compiled controllers: N-D lookup tables evaluated by multilinear interpolation.

A table has one axis per input (a sorted, non-uniform grid) and one value array per output.
Inputs outside an axis clamp to its end node: exact for open shoulders, and for the legacy
far-away end points (beyond them nothing fires and the output is its default, which is the end
node's value). Everything the interpolation needs is precomputed at construction, so the scalar
path (``eval1`` / ``eval_scalar``) does a bisection on a small Python list and a few float
operations, and the batch path (``evaluate``) does a uniform-bin lookup per axis instead of a
binary search (see ``_Locator``). NaN inputs give NaN outputs on both paths.

Saved as ``.npz``: ``grid_<k>`` arrays, ``values`` (n_1, ..., n_d, n_out) and ``meta`` (JSON:
names, units, semantics, source hash, error report, format version).
"""

from __future__ import annotations

import json
import math
import zipfile
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
FORMAT_VERSION = 1


class _Locator:
    """Finds the grid cells of many points at once without a binary search per point.

    Two levels of uniform bins: the axis is cut into ``_L1`` bins; a bin holding several nodes
    gets its own uniform sub-bins, fine enough to separate them (up to ``_L2``). A point's
    sub-bin gives a first guess (the cell holding the sub-bin's left edge), then ``steps``
    vectorised "move right if past the next node" corrections finish; ``steps`` is the most
    nodes any sub-bin holds. Twin nodes of a jump sliver share a sub-bin, which costs one step.
    If the grid is too clustered for that (``steps`` > 8), it falls back to ``np.searchsorted``.
    When one uniform level fine enough for every node fits in ``_SINGLE_MAX`` bins (the usual
    case), that is used instead: a single gather and at most two steps.
    """

    _L1 = 4096
    _L2 = 1 << 16
    _SINGLE_MAX = 1 << 20

    def __init__(self, g: FloatArray) -> None:
        n = g.size
        self.g = g
        self.last = n - 2
        # gnext[i] = g[i+1]; the NaN sentinel stops every step at the last cell (even x = inf)
        self.gnext = np.append(g[1:-1], np.nan)
        self.inv = 1.0 / np.diff(g)
        lo, hi = float(g[0]), float(g[-1])
        self.lo = lo
        m1 = self._L1
        self.scale1 = m1 / (hi - lo)
        edges = lo + np.arange(m1 + 1) * ((hi - lo) / m1)
        first = np.searchsorted(g, edges[:-1], "right")
        count = np.searchsorted(g, edges[1:], "left") - first
        nsub = np.ones(m1, dtype=np.intp)
        gaps = np.diff(g)
        busy = np.nonzero(count > 1)[0]
        if busy.size:
            # the narrowest gap between the bin's edges and its inner nodes, sliver twins
            # (gaps below 1e-6 of the bin) ignored
            width = (hi - lo) / m1
            need = np.ones(busy.size)
            for n_i, i in enumerate(busy):
                pts = np.concatenate([[edges[i]], g[first[i] : first[i] + count[i]],
                                      [edges[i + 1]]])
                d = np.diff(pts)
                d = d[d > 1e-6 * width]
                if d.size:
                    need[n_i] = width / d.min()
            nsub[busy] = np.minimum(self._L2, np.maximum(1, np.ceil(2.0 * need))).astype(np.intp)
        offs = np.zeros(m1, dtype=np.intp)
        offs[1:] = np.cumsum(nsub)[:-1]
        owner = np.repeat(np.arange(m1), nsub)
        within = np.arange(owner.size) - offs[owner]
        starts = edges[owner] + within * ((edges[owner + 1] - edges[owner]) / nsub[owner])
        ends = np.append(starts[1:], hi)
        self.lut = np.clip(np.searchsorted(g, starts, "right") - 1, 0, self.last).astype(np.intp)
        self.offs = offs
        self.sub_scale = nsub.astype(np.float64) * self.scale1  # sub-bins per unit length
        self.nsub_max = (nsub - 1).astype(np.float64)
        self.bin_lo = edges[:-1]
        inside_n = np.searchsorted(g, ends, "left") - np.searchsorted(g, starts, "right")
        self.steps = int(max(1, inside_n.max()))
        self.fallback = self.steps > 8 or not bool(np.all(gaps > 0))
        self._single_level(g)

    def _single_level(self, g: FloatArray) -> None:
        """One uniform level fine enough to separate every pair of nodes (sliver twins
        aside), when it fits in ``_SINGLE_MAX`` bins: one gather instead of five."""
        lo, hi = float(g[0]), float(g[-1])
        d = np.diff(g)
        d = d[d > 1e-6 * (hi - lo) / self._L1]
        m = math.ceil(2.0 * (hi - lo) / float(d.min())) if d.size else 1
        self.single = m <= self._SINGLE_MAX
        if not self.single:
            return
        self.m = m
        self.scale_s = m / (hi - lo)
        starts = lo + np.arange(m) * ((hi - lo) / m)
        self.lut_s = np.clip(np.searchsorted(g, starts, "right") - 1, 0, self.last).astype(np.intp)
        ends = np.append(starts[1:], hi)
        inside = np.searchsorted(g, ends, "left") - np.searchsorted(g, starts, "right")
        self.steps_s = int(max(1, inside.max()))

    def locate(self, x: FloatArray) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """(cell index, fraction in [0, 1]) of every point; clamps outside the grid.

        A NaN gets a valid index (``fmax``/``fmin`` drop NaN where ``clip`` keeps it) and a NaN
        fraction, so its row interpolates to NaN without indexing out of bounds.
        """
        if self.single and self.steps_s <= 2:
            u = x - self.lo
            u *= self.scale_s
            np.fmax(u, 0.0, out=u)
            np.fmin(u, self.m - 1, out=u)
            idx = np.take(self.lut_s, u.astype(np.intp))
            for _ in range(self.steps_s):
                idx += x >= np.take(self.gnext, idx)
        elif self.fallback:
            idx = np.clip(np.searchsorted(self.g, x, side="right") - 1, 0, self.last)
        else:
            u = (x - self.lo) * self.scale1
            np.fmax(u, 0.0, out=u)
            np.fmin(u, self._L1 - 1, out=u)
            b = u.astype(np.intp)
            v = (x - self.bin_lo[b]) * self.sub_scale[b]
            np.fmax(v, 0.0, out=v)
            np.fmin(v, self.nsub_max[b], out=v)
            idx = self.lut[self.offs[b] + v.astype(np.intp)]
            for _ in range(self.steps):
                idx += x >= self.gnext[idx]
        t = x - np.take(self.g, idx)
        t *= np.take(self.inv, idx)
        np.clip(t, 0.0, 1.0, out=t)
        return idx, t


@dataclass
class CompiledController:
    """A controller compiled to lookup tables (see ``hexafz.compile.compile_controller``)."""

    grids: tuple[FloatArray, ...]
    values: FloatArray  # (n_1, ..., n_d, n_out)
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    semantics: str = "standard"
    source_hash: str = ""
    name: str = ""
    input_units: tuple[str, ...] = ()
    output_units: tuple[str, ...] = ()
    #: ``ErrorReport.to_dict()`` of the compile that produced it
    error: dict[str, Any] = field(default_factory=dict)
    #: the ``hexafz.compile.ErrorReport`` itself when compiled in this process (not saved)
    report: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.grids = tuple(np.ascontiguousarray(g, dtype=np.float64) for g in self.grids)
        self.values = np.ascontiguousarray(self.values, dtype=np.float64)
        d = len(self.grids)
        if self.values.ndim != d + 1 or self.values.shape[:d] != tuple(g.size for g in self.grids):
            raise ValueError("values must have shape (*grid sizes, n_outputs)")
        for g in self.grids:
            if g.size < 2 or not np.all(np.diff(g) > 0):
                raise ValueError("every grid needs at least two strictly increasing nodes")
        self.n_inputs = d
        self.n_outputs = int(self.values.shape[-1])
        shape = self.values.shape[:d]
        strides = [1] * d
        for k in range(d - 2, -1, -1):
            strides[k] = strides[k + 1] * shape[k + 1]
        self._strides = strides
        self._locators = [_Locator(g) for g in self.grids]
        # per output, a flat copy for the batch gathers
        self._flat = [np.ascontiguousarray(self.values[..., o]).ravel() for o in range(self.n_outputs)]
        # scalar path: plain Python lists (bisect and float arithmetic beat numpy for one point)
        self._glists: list[list[float]] = [g.tolist() for g in self.grids]
        self._flists = [f.tolist() for f in self._flat]
        self._corners = list(product((0, 1), repeat=d))
        if d == 2 and self.n_outputs == 1:
            self._prepare_2d()

    # ---- scalar path ------------------------------------------------------------------------

    def _prepare_2d(self) -> None:
        g0, g1 = self._glists
        v = self.values[..., 0]
        # bilinear coefficients per cell: f = a + b*t + c*u + d*t*u (t, u in [0, 1])
        v00 = v[:-1, :-1]
        v10 = v[1:, :-1]
        v01 = v[:-1, 1:]
        v11 = v[1:, 1:]
        coef = np.stack([v00, v10 - v00, v01 - v00, v11 - v10 - v01 + v00], axis=-1)
        self._coef2 = coef.reshape(-1, 4)
        self._coef2_flat: list[float] = self._coef2.ravel().tolist()
        self._coef2_cols = tuple(np.ascontiguousarray(self._coef2[:, k]) for k in range(4))
        self._n1c = len(g1) - 1
        self._inv0: list[float] = (1.0 / np.diff(self.grids[0])).tolist()
        self._inv1: list[float] = (1.0 / np.diff(self.grids[1])).tolist()
        self._lo0, self._hi0, self._lo1, self._hi1 = g0[0], g0[-1], g1[0], g1[-1]
        self._last0, self._last1 = len(g0) - 2, len(g1) - 2

    def eval_scalar(self, x0: float, x1: float) -> float:
        """The fast path of a 2-input, 1-output table (every flight controller): one float.

        Clamps beyond the grid; a NaN input gives NaN (it fails every comparison below).
        """
        g0, g1 = self._glists
        if x0 < self._hi0:
            if x0 > self._lo0:
                i = bisect_right(g0, x0) - 1
                t = (x0 - g0[i]) * self._inv0[i]
            else:
                i, t = 0, 0.0
        elif x0 >= self._hi0:
            i, t = self._last0, 1.0
        else:
            return math.nan
        if x1 < self._hi1:
            if x1 > self._lo1:
                j = bisect_right(g1, x1) - 1
                u = (x1 - g1[j]) * self._inv1[j]
            else:
                j, u = 0, 0.0
        elif x1 >= self._hi1:
            j, u = self._last1, 1.0
        else:
            return math.nan
        k = 4 * (i * self._n1c + j)
        c = self._coef2_flat
        return c[k] + c[k + 1] * t + (c[k + 2] + c[k + 3] * t) * u

    def eval1(self, x: Sequence[float]) -> tuple[float, ...]:
        """One point (n_inputs values, in ``input_names`` order) -> one value per output."""
        if self.n_inputs == 2 and self.n_outputs == 1:
            return (self.eval_scalar(x[0], x[1]),)
        base = 0
        fr: list[float] = []
        for k, g in enumerate(self._glists):
            xk = x[k]
            if xk != xk:
                return tuple(math.nan for _ in range(self.n_outputs))
            n = len(g)
            if xk <= g[0]:
                i, t = 0, 0.0
            elif xk >= g[-1]:
                i, t = n - 2, 1.0
            else:
                i = bisect_right(g, xk) - 1
                t = (xk - g[i]) / (g[i + 1] - g[i])
            base += i * self._strides[k]
            fr.append(t)
        out = []
        for flist in self._flists:
            acc = 0.0
            for corner in self._corners:
                w = 1.0
                off = base
                for k, c in enumerate(corner):
                    if c:
                        w *= fr[k]
                        off += self._strides[k]
                    else:
                        w *= 1.0 - fr[k]
                if w:
                    acc += w * flist[off]
            out.append(acc)
        return tuple(out)

    # ---- batch path -------------------------------------------------------------------------

    def evaluate(self, x: npt.ArrayLike) -> FloatArray:
        """(N, n_inputs) -> (N, n_outputs) by multilinear interpolation; (n,) -> (n_outputs,)."""
        a = np.asarray(x, dtype=np.float64)
        single = a.ndim == 1
        a2 = a.reshape(1, -1) if single else a
        if a2.ndim != 2 or a2.shape[1] != self.n_inputs:
            raise ValueError(f"expected inputs of shape (N, {self.n_inputs}), got {a.shape}")
        n = a2.shape[0]
        out = np.empty((n, self.n_outputs))
        block = 1 << 16
        for s in range(0, n, block):
            # a NaN input needs no pass of its own: its fraction is NaN, and so is the result
            out[s : s + block] = self._evaluate_block(a2[s : s + block])
        return out[0] if single else out

    def _evaluate_block(self, x: FloatArray) -> FloatArray:
        n = x.shape[0]
        cols = [np.ascontiguousarray(x[:, k]) for k in range(self.n_inputs)]
        locs = [loc.locate(c) for loc, c in zip(self._locators, cols, strict=True)]
        if self.n_inputs == 2 and self.n_outputs == 1:
            (i, t), (j, u) = locs
            cell = i * self._n1c
            cell += j
            c0, c1, c2, c3 = self._coef2_cols
            r = np.take(c3, cell)
            r *= t
            r += np.take(c2, cell)
            r *= u
            c1t = np.take(c1, cell)
            c1t *= t
            r += c1t
            r += np.take(c0, cell)
            out: FloatArray = r.reshape(n, 1)
            return out
        base = np.zeros(n, dtype=np.intp)
        for k, (idx, _) in enumerate(locs):
            base += idx * self._strides[k]
        out = np.zeros((n, self.n_outputs))
        for corner in self._corners:
            w = np.ones(n)
            off = base.copy()
            for k, c in enumerate(corner):
                t = locs[k][1]
                if c:
                    w *= t
                    off += self._strides[k]
                else:
                    w *= 1.0 - t
            for o, flat in enumerate(self._flat):
                out[:, o] += w * flat[off]
        return out

    # ---- persistence ------------------------------------------------------------------------

    def metadata(self) -> dict[str, Any]:
        return {
            "format": "hexafz-table",
            "version": FORMAT_VERSION,
            "name": self.name,
            "inputs": list(self.input_names),
            "outputs": list(self.output_names),
            "input_units": list(self.input_units),
            "output_units": list(self.output_units),
            "semantics": self.semantics,
            "source_sha256": self.source_hash,
            "grid": [g.size for g in self.grids],
            "error": self.error,
        }

    def save(self, path: str | Path) -> None:
        arrays = {f"grid_{k}": g for k, g in enumerate(self.grids)}
        meta = np.array(json.dumps(self.metadata()))
        with open(path, "wb") as fh:
            np.savez_compressed(fh, values=self.values, meta=meta, **arrays)  # type: ignore[arg-type]


class TableFormatError(ValueError):
    """A file that is not a hexafz table."""


def load(path: str | Path) -> CompiledController:
    """Read a table written by :meth:`CompiledController.save`.

    Anything else (not an npz, no or foreign metadata, missing arrays, inconsistent shapes)
    raises :class:`TableFormatError` naming the file.
    """
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if not isinstance(meta, dict) or meta.get("format") != "hexafz-table":
                raise TableFormatError(f"{path}: not a hexafz table")
            d = len(meta["inputs"])
            grids = tuple(np.array(z[f"grid_{k}"]) for k in range(d))
            values = np.array(z["values"])
        return CompiledController(
            grids, values, tuple(meta["inputs"]), tuple(meta["outputs"]),
            meta.get("semantics", ""), meta.get("source_sha256", ""), meta.get("name", ""),
            tuple(meta.get("input_units", ())), tuple(meta.get("output_units", ())),
            meta.get("error", {}),
        )
    except TableFormatError:
        raise
    except (OSError, KeyError, TypeError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise TableFormatError(f"{path}: cannot read table ({exc})") from None
