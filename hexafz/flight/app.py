"""`hexafz fly` as a function: validate everything, fly, report; errors become exit codes."""

from __future__ import annotations

import os
import re
import sys
import time
from pathlib import Path

from hexafz.flight.fuzzy import ControllerSetupError, load_flight_controllers
from hexafz.flight.mission import DEFAULT_MISSION, load_mission
from hexafz.flight.runner import FlyOptions, fly
from hexafz.model import Semantics
from hexafz.yamlio import ConfigError


def _error(message: str) -> int:
    print(f"hexafz: error: {message}", file=sys.stderr)
    return 2


def run_fly(mission_path: str | None, out_dir: str | None, *, gui: bool = False,
            video: str | None = None, camera: bool = False, seed: int | None = None,
            quiet: bool = False, interactive: bool = False, plots: bool = True) -> int:
    path = Path(mission_path) if mission_path else DEFAULT_MISSION
    # everything that can be wrong with the input is found before a file is written
    try:
        mission = load_mission(path)
    except ConfigError as exc:
        return _error(str(exc))
    try:
        controllers = load_flight_controllers(mission.controllers, Semantics(mission.semantics))
    except ControllerSetupError as exc:
        return _error(f"the controllers cannot fly:\n{exc}")
    if gui and sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                         or os.environ.get("WAYLAND_DISPLAY")):
        # PyBullet's GUI would print "cannot connect to X server" and exit the process
        return _error("--gui needs a display, and DISPLAY is not set (run headless without "
                      "--gui, or record a chase view with --video FILE.gif)")
    if video is not None and not video.lower().endswith(".gif"):
        return _error(f"--video {video}: only .gif is written")
    if video is not None and not Path(video).resolve().parent.is_dir():
        return _error(f"--video {video}: directory {Path(video).parent} does not exist")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    # the name is free text: only safe characters reach the file system
    slug = re.sub(r"[^A-Za-z0-9._-]+", "-", mission.name).strip(".-") or "mission"
    out = Path(out_dir) if out_dir else Path("runs") / f"{slug}-{stamp}"
    if out.exists() and any(out.iterdir()):
        return _error(f"--out {out}: directory exists and is not empty")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        return _error(f"--out {out}: {exc.strerror}")

    status = None
    if not quiet:
        tty = sys.stderr.isatty()

        def status(line: str) -> None:
            if tty:
                print("\r" + line, end="", file=sys.stderr, flush=True)

    options = FlyOptions(out, gui=gui, video=Path(video) if video else None, camera=camera,
                         seed=seed, quiet=quiet, interactive=interactive, plots=plots,
                         status=status)
    result = fly(mission, options, controllers)
    if status is not None and sys.stderr.isatty():
        print(file=sys.stderr)
    reached = sum(w.reached for w in result.waypoints)
    print(f"{mission.name}: {'success' if result.success else 'FAILED'}: {result.reason}; "
          f"{reached}/{len(result.waypoints)} waypoints, {result.sim_time_s:.1f} s simulated in "
          f"{result.wall_time_s:.2f} s ({result.realtime_factor:.0f}x real time)")
    for w in result.waypoints:
        if w.reached:
            print(f"  waypoint {w.index}: reached in {w.time_to_reach_s:.1f} s, error "
                  f"{w.final_error_m:.2f} m, overshoot {w.overshoot_m:.2f} m, max swing "
                  f"{w.max_swing_deg:.1f} deg")
        else:
            print(f"  waypoint {w.index}: not reached")
    print(f"  wrote {out}/: {', '.join(Path(f).name for f in result.files)}")
    return 0 if result.success else 1
