"""Vectorised membership functions.

Two conventions exist for the same parameters:

* standard (fuzzylite 8 / MATLAB): closed edges. A trapezoid is 1 on [b, c], linear on (a, b)
  and (c, d), 0 outside [a, d]; a vertical edge (a == b or c == d) belongs to the set, so the
  degree at x == a == b is 1.
* legacy (the original hexaplus_tutorial C++ library, NOTES section 4): strict edges. With
  d1 = x - a and d2 = d - x the degree is 0 when d1 <= 0 or d2 <= 0, else
  min(d1 / (b - a), d2 / (d - c), 1) where a zero width gives an infinite slope. So a vertical
  edge does *not* belong to the set: the degree at x == a == b is 0 and jumps to 1 just above.

Every function takes and returns float64 arrays of the same shape; NaN in gives NaN out.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from hexafz.model import PIECEWISE_LINEAR, SUGENO_KINDS, Semantics, Shape

FloatArray = npt.NDArray[np.float64]

INF = math.inf


def as_trapezoid(shape: Shape) -> tuple[float, float, float, float] | None:
    """The (a, b, c, d) of a trapezoid-family shape (infinite ends for shoulders), else None."""
    p = shape.params
    k = shape.kind
    if k == "trapezoid":
        return (p[0], p[1], p[2], p[3])
    if k == "triangle":
        return (p[0], p[1], p[1], p[2])
    if k == "rectangle":
        return (p[0], p[0], p[1], p[1])
    if k == "shoulder_left":
        return (-INF, -INF, p[0], p[1])
    if k == "shoulder_right":
        return (p[0], p[1], INF, INF)
    return None


def _trapezoid_standard(x: FloatArray, a: float, b: float, c: float, d: float) -> FloatArray:
    # Written with np.where chains so that the closed-edge cases are explicit.
    with np.errstate(divide="ignore", invalid="ignore"):
        rise = (x - a) / (b - a) if b > a else np.ones_like(x)
        fall = (d - x) / (d - c) if d > c else np.ones_like(x)
        y = np.where(x < b, rise, np.where(x <= c, 1.0, fall))
    y = np.where((x < a) | (x > d), 0.0, y)
    if a == -INF:
        y = np.where(x < b, 1.0, y)
    if d == INF:
        y = np.where(x > c, 1.0, y)
    return np.where(np.isnan(x), np.nan, y)


def _trapezoid_legacy(x: FloatArray, a: float, b: float, c: float, d: float) -> FloatArray:
    d1 = x - a
    d2 = d - x
    with np.errstate(divide="ignore", invalid="ignore"):
        # a zero width is an infinite slope in the C++ code (1/0 in float): the side is then 1
        left = d1 / (b - a) if (b > a and a != -INF) else np.full_like(x, INF)
        right = d2 / (d - c) if (d > c and d != INF) else np.full_like(x, INF)
        y = np.minimum(np.minimum(left, right), 1.0)
    y = np.where((d1 <= 0.0) | (d2 <= 0.0), 0.0, y)
    return np.where(np.isnan(x), np.nan, y)


def membership(shape: Shape, x: FloatArray, semantics: Semantics = Semantics.STANDARD) -> FloatArray:
    """Degree of membership of every element of ``x`` in ``shape``."""
    x = np.asarray(x, dtype=np.float64)
    trap = as_trapezoid(shape)
    if trap is not None:
        a, b, c, d = trap
        if -INF < a < b <= c < d < INF:
            # no vertical edge: strict and closed edges agree (the degree is 0 at a and d anyway)
            y = np.minimum((x - a) / (b - a), (d - x) / (d - c))
            return np.clip(y, 0.0, 1.0, out=y)
        if semantics is Semantics.LEGACY:
            return _trapezoid_legacy(x, *trap)
        return _trapezoid_standard(x, *trap)
    k = shape.kind
    p = shape.params
    if k == "singleton":
        return np.where(np.isnan(x), np.nan, np.where(x == p[0], 1.0, 0.0))
    if k == "gaussian":
        mean, sigma = p
        return np.asarray(np.exp(-0.5 * ((x - mean) / sigma) ** 2), dtype=np.float64)
    if k == "bell":
        width, slope, center = p
        return np.asarray(1.0 / (1.0 + np.abs((x - center) / width) ** (2.0 * slope)),
                          dtype=np.float64)
    if k == "sigmoid":
        slope, center = p
        with np.errstate(over="ignore"):
            return np.asarray(1.0 / (1.0 + np.exp(-slope * (x - center))), dtype=np.float64)
    if k in SUGENO_KINDS:
        raise ValueError(f"'{k}' is a Takagi-Sugeno consequent, not a membership function")
    raise ValueError(f"unknown shape kind '{k}'")


def is_piecewise_linear(shape: Shape) -> bool:
    return shape.kind in PIECEWISE_LINEAR


def peak(shape: Shape) -> float:
    """A representative abscissa of the set's core (used by the Mamdani weighted average)."""
    trap = as_trapezoid(shape)
    p = shape.params
    if trap is not None:
        _, b, c, _ = trap
        lo = b if math.isfinite(b) else c
        hi = c if math.isfinite(c) else b
        return 0.5 * (lo + hi)
    if shape.kind in ("singleton", "gaussian"):
        return p[0]
    if shape.kind == "bell":
        return p[2]
    if shape.kind == "sigmoid":
        return p[1]
    return p[0] if p else 0.0
