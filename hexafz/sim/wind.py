"""Wind: a steady vector plus seeded gusts (first-order Gauss-Markov per axis).

Per physics step of length dt, with a = exp(-dt/T_c) and gust std sigma::

    g[k+1] = a * g[k] + sigma * sqrt(1 - a^2) * n[k],   n[k] ~ N(0, 1)

so the gust is stationary with std sigma and correlation time T_c. The gust starts at a
sample of that stationary distribution. Normals are drawn in blocks (one numpy call per
4096 steps) to keep the per-step cost to a few float operations.
"""

from __future__ import annotations

import math

import numpy as np

from hexafz.sim.scene import Wind

__all__ = ["WindField"]

_BLOCK = 4096


class WindField:
    """Wind velocity (m/s, world ENU) = steady + gust. The simulation's hot loop inlines
    :meth:`step` using ``a``, ``b``, ``gust``, ``buf`` and ``index``; :meth:`store` puts
    its state back."""

    def __init__(self, wind: Wind, dt: float, rng: np.random.Generator) -> None:
        self.steady = wind.steady
        self.gusty = any(s > 0.0 for s in wind.gust_std)
        self._rng = rng
        self.a = math.exp(-dt / wind.gust_time_constant)
        b = [s * math.sqrt(1.0 - self.a * self.a) for s in wind.gust_std]
        self.b = (b[0], b[1], b[2])
        std = wind.gust_std
        if self.gusty:  # start in the stationary distribution
            n = rng.standard_normal(3)
            self.gust = (std[0] * float(n[0]), std[1] * float(n[1]), std[2] * float(n[2]))
        else:
            self.gust = (0.0, 0.0, 0.0)
        self.buf: list[float] = []
        self.index = 0
        self.current: tuple[float, float, float] = self._value()

    def _value(self) -> tuple[float, float, float]:
        s, g = self.steady, self.gust
        return (s[0] + g[0], s[1] + g[1], s[2] + g[2])

    def normals(self) -> list[float]:
        """A fresh block of standard normals (3 per step)."""
        block: list[float] = self._rng.standard_normal(3 * _BLOCK).tolist()
        return block

    def store(self, g0: float, g1: float, g2: float, buf: list[float], index: int) -> None:
        self.gust = (g0, g1, g2)
        self.buf, self.index = buf, index
        self.current = self._value()

    def step(self) -> tuple[float, float, float]:
        """Advance one physics step; return the wind velocity (m/s, world ENU)."""
        if not self.gusty:
            return self.current
        i, buf = self.index, self.buf
        if i + 3 > len(buf):
            buf, i = self.normals(), 0
        a, b, g = self.a, self.b, self.gust
        self.store(a * g[0] + b[0] * buf[i], a * g[1] + b[1] * buf[i + 1],
                   a * g[2] + b[2] * buf[i + 2], buf, i + 3)
        return self.current
