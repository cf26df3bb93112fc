"""Sensor models: true value + bias + Gaussian noise, optionally sampled at a fixed rate.

A sensor with ``rate=None`` gives a fresh sample on every read. With a rate it samples at
t = 0, 1/rate, 2/rate, ... (at the first physics step at or after each instant) and holds
the value in between (sample-and-hold), like a real GPS at 5-10 Hz.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hexafz.sim.scene import SensorSpec

__all__ = ["Sensor", "SensorReadings"]

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class SensorReadings:
    """What the flight controller may see.

    gps: world position (m, ENU). euler: (roll, pitch, yaw) rad, ZYX, FLU body.
    accelerometer: specific force (a - g) in body axes, m/s^2 (about +9.81 on z at rest).
    """

    time: float
    gps: Vec3
    euler: Vec3
    accelerometer: Vec3


class Sensor:
    def __init__(self, spec: SensorSpec, rng: np.random.Generator) -> None:
        self.spec = spec
        self._rng = rng
        self.period = 1.0 / spec.rate if spec.rate is not None else None
        self.next_time = 0.0 if self.period is not None else float("inf")
        self.held: Vec3 | None = None

    def measure(self, true: Vec3) -> Vec3:
        b, std = self.spec.bias, self.spec.noise_std
        if std > 0.0:
            n = self._rng.normal(0.0, std, 3)
            return (true[0] + b[0] + float(n[0]), true[1] + b[1] + float(n[1]),
                    true[2] + b[2] + float(n[2]))
        return (true[0] + b[0], true[1] + b[1], true[2] + b[2])

    def sample(self, true: Vec3, time: float) -> None:
        """Take a held sample at ``time`` (rated sensors only)."""
        assert self.period is not None
        self.held = self.measure(true)
        # Advance on the fixed grid so the average rate is exact despite step jitter.
        while self.next_time <= time + 1e-12:
            self.next_time += self.period

    def read(self, true: Callable[[], Vec3]) -> Vec3:
        """Current reading; ``true`` is called only when a fresh sample is needed."""
        if self.period is None:
            return self.measure(true())
        assert self.held is not None
        return self.held
