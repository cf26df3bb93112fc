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
    "gpsX", "gpsY", "gpsZ",  # the latest GPS fix, as the original telemetry printed it
    "estX", "estY", "estZ",  # the controller's estimate (complementary filter) it flies on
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


#: the controller signals (FlightController.s) among the columns, in column order
SIGNALS: tuple[str, ...] = (
    "gpsX_error", "gpsY_error", "gpsZ_error",
    "drift_angle", "uav_goal_angle", "uav_goal_dist", "speed_uavZ", "speed_goal")
ATTITUDE_SIGNALS: tuple[str, ...] = ("roll_setpoint", "pitch_setpoint", "yaw_setpoint")
OUTPUT_SIGNALS: tuple[str, ...] = ("yaw_error", "Othrottle", "Oroll", "Opitch", "Oyaw",
                                   "Opitch_nav", "Ocross_nav")


class TelemetryWriter:
    """Rows are written in ``COLUMNS`` order; ``phase`` is the one text column."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._file: TextIO = path.open("w", newline="", encoding="utf-8")
        self._writer = csv.writer(self._file)
        self._writer.writerow(COLUMNS)
        self.rows: list[list[float]] = []  # numeric copy (phase as NaN) for metrics and plots
        self._phase = COLUMNS.index("phase")
        self._since_flush = 0

    def write(self, values: list[float | str]) -> None:
        if len(values) != len(COLUMNS):
            raise ValueError(f"telemetry row of {len(values)} values, {len(COLUMNS)} columns")
        self._writer.writerow([f"{v:.6g}" if type(v) is float else v for v in values])
        numeric: list[float] = values  # type: ignore[assignment]
        numeric = numeric.copy()
        numeric[self._phase] = math.nan
        self.rows.append(numeric)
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
