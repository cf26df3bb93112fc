"""Sensor models: true value + bias + Gaussian noise, optionally sampled at a fixed rate.

A sensor with ``rate=None`` gives a fresh sample on every read. With a rate it samples at
t = 0, 1/rate, 2/rate, ... (at the first physics step at or after each instant) and holds
the value in between (sample-and-hold), like a real GPS at 5-10 Hz.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from hexafz.sim.scene import SensorSpec

__all__ = ["Sensor", "SensorReadings"]

Vec3 = tuple[float, float, float]


class SensorReadings(NamedTuple):
    """What the flight controller may see.

    gps: world position (m, ENU). euler: (roll, pitch, yaw) rad, ZYX, FLU body.
    accelerometer: specific force (a - g) in body axes, m/s^2 (about +9.81 on z at rest).
    """

    time: float
    gps: Vec3
    euler: Vec3
    accelerometer: Vec3


Snapshot = tuple[Any, ...]
"""The simulation state a sensor's truth function reads (kept as-is, converted lazily)."""


class Sensor:
    """One 3-axis sensor. ``truth`` maps a state snapshot to the true value.

    A rated sensor's sample costs almost nothing in the physics loop: the snapshot and the
    noise are taken at the sample instant, the truth is computed on the first read.
    """

    def __init__(self, spec: SensorSpec, rng: np.random.Generator,
                 truth: Callable[[Snapshot], Vec3]) -> None:
        self.spec = spec
        self.truth = truth
        self._rng = rng
        self.period = 1.0 / spec.rate if spec.rate is not None else None
        self.next_time = 0.0 if self.period is not None else float("inf")
        self._held: Vec3 = (0.0, 0.0, 0.0)
        self._pending: tuple[Snapshot, Vec3] | None = None
        self._buf: list[float] = []
        self._i = 0

    def _noise(self) -> Vec3:
        b, std = self.spec.bias, self.spec.noise_std
        if std <= 0.0:
            return b
        i = self._i
        if i + 3 > len(self._buf):
            # Normals in blocks: one numpy call per 4096 samples, not one per sample.
            self._buf = (self._rng.standard_normal(3 * 4096) * std).tolist()
            i = 0
        n = self._buf
        self._i = i + 3
        return (b[0] + n[i], b[1] + n[i + 1], b[2] + n[i + 2])

    def sample(self, snapshot: Snapshot, time: float) -> None:
        """Take a held sample at ``time`` (rated sensors only)."""
        assert self.period is not None
        self._pending = (snapshot, self._noise())
        # Advance on the fixed grid so the average rate is exact.
        while self.next_time <= time + 1e-12:
            self.next_time += self.period

    def read(self, snapshot: Snapshot) -> Vec3:
        """Current reading; ``snapshot`` (the state now) is used only when unrated."""
        if self.period is None:
            t, n = self.truth(snapshot), self._noise()
            return (t[0] + n[0], t[1] + n[1], t[2] + n[2])
        if self._pending is not None:
            snap, n = self._pending
            t = self.truth(snap)
            self._held = (t[0] + n[0], t[1] + n[1], t[2] + n[2])
            self._pending = None
        return self._held
