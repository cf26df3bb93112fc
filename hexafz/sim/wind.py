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
    def __init__(self, wind: Wind, dt: float, rng: np.random.Generator) -> None:
        self.steady = wind.steady
        self.gusty = any(s > 0.0 for s in wind.gust_std)
        self._rng = rng
        a = math.exp(-dt / wind.gust_time_constant)
        self._a = a
        self._b = tuple(s * math.sqrt(1.0 - a * a) for s in wind.gust_std)
        std = wind.gust_std
        if self.gusty:
            n = rng.standard_normal(3)
            self._g = [std[0] * float(n[0]), std[1] * float(n[1]), std[2] * float(n[2])]
        else:
            self._g = [0.0, 0.0, 0.0]
        self._buf: list[float] = []
        self._i = 0
        self.current: tuple[float, float, float] = self._value()

    def _value(self) -> tuple[float, float, float]:
        s, g = self.steady, self._g
        return (s[0] + g[0], s[1] + g[1], s[2] + g[2])

    def step(self) -> tuple[float, float, float]:
        """Advance one physics step; return the wind velocity (m/s, world ENU)."""
        if not self.gusty:
            return self.current
        i = self._i
        if i + 3 > len(self._buf):
            self._buf = self._rng.standard_normal(3 * _BLOCK).tolist()
            i = 0
        buf, a, b, g = self._buf, self._a, self._b, self._g
        g[0] = a * g[0] + b[0] * buf[i]
        g[1] = a * g[1] + b[1] * buf[i + 1]
        g[2] = a * g[2] + b[2] * buf[i + 2]
        self._i = i + 3
        self.current = self._value()
        return self.current
