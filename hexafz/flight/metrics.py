"""How the flight went: per-waypoint figures, payload swing, and how often each rule fired."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hexafz.infer import rule_strengths

if TYPE_CHECKING:
    from hexafz.flight.fuzzy import FlightControllers

#: swing below this counts as settled (degrees)
SWING_SETTLED_DEG = 5.0


@dataclass
class WaypointMetrics:
    index: int
    target: list[float]
    reached: bool = False
    time_to_reach_s: float | None = None  # leg start -> first within tolerance
    arrived_s: float | None = None  # mission time of arrival (within tolerance and slow)
    departed_s: float | None = None  # mission time the next leg started moving horizontally
    final_error_m: float | None = None  # distance to the target at arrival (or at the end)
    overshoot_m: float = 0.0  # furthest past the target along the approach direction
    max_swing_deg: float = 0.0  # largest cable angle from vertical during the leg, taut
    swing_settle_s: float | None = None  # arrival -> swing stays below SWING_SETTLED_DEG


def swing_settle_time(times: Sequence[float], swings: Sequence[float], start: float,
                      end: float) -> float | None:
    """Seconds after ``start`` until the swing stays below the threshold up to ``end``;
    None when it never settles in the window (or there is no payload)."""
    t = np.asarray(times)
    s = np.asarray(swings)
    window = (t >= start) & (t <= end)
    if not window.any() or np.isnan(s[window]).all():
        return None
    tw, sw = t[window], s[window]
    above = np.nonzero(sw >= SWING_SETTLED_DEG)[0]
    if len(above) == 0:
        return 0.0
    last = above[-1]
    if last == len(sw) - 1:
        return None
    return float(tw[last + 1] - start)


RuleStats = dict[str, dict[str, float]]


def rule_statistics(fcs: FlightControllers,
                    record: dict[str, list[tuple[float, float]]]) -> dict[str, dict[str, object]]:
    """Per controller and rule: the share of evaluations in which it fired, and its mean
    strength when it did, from the exact engine on the recorded inputs."""
    out: dict[str, dict[str, object]] = {}
    for name, samples in record.items():
        model = fcs.models.get(name)
        if model is None or not samples:
            continue
        x = np.asarray(samples, dtype=np.float64)
        strengths = rule_strengths(model, x, fcs.semantics)  # (N, R)
        fired = strengths > 0.0
        counts = fired.sum(axis=0)
        total = float(len(x))
        stats: RuleStats = {}
        for r, rule in enumerate(model.rules):
            n = int(counts[r])
            mean = float(strengths[fired[:, r], r].mean()) if n else 0.0
            stats[rule.name] = {"fired": n, "share": round(n / total, 4),
                                "mean_strength": round(mean, 4)}
        never = [rule.name for r, rule in enumerate(model.rules) if counts[r] == 0]
        out[name] = {"evaluations": int(total), "rules": stats, "never_fired": never}
    return out
