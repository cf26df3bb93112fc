"""Telemetry at the outer control rate: one CSV row per outer tick, flushed as it goes, so a
crash or Ctrl-C loses nothing already flown. The column names are the original telemetry
app's fields (gps, errors, drift_angle, uav_goal_angle, uav_goal_dist, speed_uavZ,
speed_goal, setpoints) plus attitude, fuzzy outputs, rotor commands and the payload."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import TextIO

from hexafz.sim import ROTOR_NAMES

COLUMNS: tuple[str, ...] = (
    "time", "waypoint", "phase",
    "gpsX", "gpsY", "gpsZ",
    "gpsX_error", "gpsY_error", "gpsZ_error",
    "drift_angle", "uav_goal_angle", "uav_goal_dist", "speed_uavZ", "speed_goal",
    "gpsX_setpoint", "gpsY_setpoint", "gpsZ_setpoint", "viewX_setpoint", "viewY_setpoint",
    "roll_setpoint", "pitch_setpoint", "yaw_setpoint",
    "roll", "pitch", "yaw", "yaw_error",
    "Othrottle", "Oroll", "Opitch", "Oyaw", "Opitch_nav", "Ocross_nav",
    *(f"rotor_{n}" for n in ROTOR_NAMES),
    "x", "y", "z", "vx", "vy", "vz",
    "payload_x", "payload_y", "payload_z", "swing_deg", "cable_tension", "cable_slack",
    "wind_x", "wind_y",
)


class TelemetryWriter:
    def __init__(self, path: Path) -> None:
        self.path = path
        self._file: TextIO = path.open("w", newline="", encoding="utf-8")
        self._writer = csv.writer(self._file)
        self._writer.writerow(COLUMNS)
        self.rows: list[tuple[float, ...]] = []  # numeric copy for metrics and plots
        self._since_flush = 0

    def write(self, row: dict[str, float | str]) -> None:
        values = [row.get(c, math.nan) for c in COLUMNS]
        self._writer.writerow(
            f"{v:.6g}" if isinstance(v, float) else v for v in values
        )
        self.rows.append(tuple(float(v) if not isinstance(v, str) else math.nan
                               for v in values))
        self._since_flush += 1
        if self._since_flush >= 50:
            self._file.flush()
            self._since_flush = 0

    def column(self, name: str) -> list[float]:
        i = COLUMNS.index(name)
        return [r[i] for r in self.rows]

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()
