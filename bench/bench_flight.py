"""Benchmark `hexafz fly`: the Table 2 mission headless, real-time factor (target >= 100x).

The figure is the runner's own: simulated time over the wall time of the flight (simulator
set-up, the control loop, physics, telemetry), median of 3 flights. Compiling the controllers
and writing plots are timed separately: they happen once per flight, not per tick.

Run: .venv/bin/python bench/bench_flight.py [--profile]
"""

from __future__ import annotations

import cProfile
import io
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

from hexafz.flight.fuzzy import load_flight_controllers
from hexafz.flight.mission import DEFAULT_MISSION, load_mission
from hexafz.flight.runner import FlyOptions, fly
from hexafz.model import Semantics

TARGET = 100.0


def main() -> int:
    mission = load_mission(DEFAULT_MISSION)
    t0 = time.perf_counter()
    fcs = load_flight_controllers(mission.controllers, Semantics(mission.semantics))
    compile_s = time.perf_counter() - t0
    factors = []
    profile = "--profile" in sys.argv
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(3):
            prof = cProfile.Profile() if profile and i == 0 else None
            if prof is not None:
                prof.enable()
            result = fly(mission, FlyOptions(Path(tmp) / f"run{i}", plots=False, quiet=True), fcs)
            if prof is not None:
                prof.disable()
                out = io.StringIO()
                pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(20)
                print(out.getvalue())
            if not result.success:
                print(f"flight failed: {result.reason}")
                return 1
            factors.append(result.realtime_factor)
            sim_time, wall = result.sim_time_s, result.wall_time_s
        t0 = time.perf_counter()
        fly(mission, FlyOptions(Path(tmp) / "plots", quiet=True), fcs)
        with_plots = time.perf_counter() - t0
    factor = statistics.median(factors)
    print(f"{mission.name}: {sim_time:.1f} s simulated in {wall:.2f} s")
    print(f"compile five controllers: {compile_s * 1000:.0f} ms; one flight with plots and "
          f"summary: {with_plots:.2f} s")
    verdict = "PASS" if factor >= TARGET else "FAIL"
    print(f"real-time factor (median of 3): {factor:.0f}x  (target >= {TARGET:.0f}x)  {verdict}")
    return 0 if factor >= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
