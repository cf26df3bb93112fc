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


_BLOCK = 4096  # samples of noise drawn per numpy call


class Sensor:
    """One 3-axis sensor. ``truth`` maps a state snapshot to the true value.

    A rated sensor's sample costs almost nothing in the physics loop: it records the
    state snapshot and the sample's index; truth and noise are computed on the first read.
    Sample k always gets the k-th noise draw of the sensor's own stream, so the noise
    does not depend on when (or whether) readings are taken.
    """

    def __init__(self, spec: SensorSpec, rng: np.random.Generator,
                 truth: Callable[[Snapshot], Vec3]) -> None:
        self.spec = spec
        self.truth = truth
        self.rate = spec.rate
        self.period = 1.0 / spec.rate if spec.rate is not None else None
        self.next_time = 0.0 if self.period is not None else float("inf")
        self.count = 0  # samples taken (rated) or readings given (unrated)
        self._rng = rng
        self._held: Vec3 = (0.0, 0.0, 0.0)
        self._pending: Snapshot | None = None
        self._buf: list[float] = []
        self._buf_start = 0  # index of the first sample the buffer covers
        self._buf_end = 0

    def _noise(self, k: int) -> Vec3:
        """Bias plus the k-th noise draw (k never decreases between calls)."""
        b, std = self.spec.bias, self.spec.noise_std
        if std <= 0.0:
            return b
        while k >= self._buf_end:
            self._buf = (self._rng.standard_normal(3 * _BLOCK) * std).tolist()
            self._buf_start, self._buf_end = self._buf_end, self._buf_end + _BLOCK
        i = 3 * (k - self._buf_start)
        n = self._buf
        return (b[0] + n[i], b[1] + n[i + 1], b[2] + n[i + 2])

    def sample(self, snapshot: Snapshot, time: float) -> None:
        """Take a held sample at ``time`` (rated sensors only)."""
        assert self.rate is not None
        self._pending = snapshot
        # Sample instants are k / rate; count them from the time, so float sums never drift.
        self.count = int(time * self.rate + 1e-9) + 1
        self.next_time = self.count / self.rate

    def read(self, snapshot: Snapshot) -> Vec3:
        """Current reading; ``snapshot`` (the state now) is used only when unrated."""
        if self.period is None:
            t, n = self.truth(snapshot), self._noise(self.count)
            self.count += 1
            return (t[0] + n[0], t[1] + n[1], t[2] + n[2])
        if self._pending is not None:
            t, n = self.truth(self._pending), self._noise(self.count - 1)
            self._held = (t[0] + n[0], t[1] + n[1], t[2] + n[2])
            self._pending = None
        return self._held
