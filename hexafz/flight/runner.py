"""Fly a mission: simulator, flight controller, waypoint logic, telemetry, summary, plots.

The summary and telemetry are written whatever happens: success, timeout, crash, a fault of
the simulator or Ctrl-C.
"""

from __future__ import annotations

import json
import math
import queue
import sys
import threading
import time as wallclock
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TextIO

import numpy as np
import numpy.typing as npt

from hexafz.flight.controller import CONTROLLERS, ControlConfig, FlightController
from hexafz.flight.fuzzy import FlightControllers, load_flight_controllers
from hexafz.flight.metrics import WaypointMetrics, rule_statistics, swing_settle_time
from hexafz.flight.mission import Mission
from hexafz.flight.telemetry import ATTITUDE_SIGNALS, OUTPUT_SIGNALS, SIGNALS, TelemetryWriter
from hexafz.model import Semantics
from hexafz.sim import ROTOR_AZIMUTHS_RAD, ROTOR_REACTION, Simulation, VehicleState

#: "arrived": inside the tolerance for ARRIVAL_HOLD_S and then slower than ARRIVAL_SPEED (m/s);
#: only then is the next target sent, as the chapter asks of its operator
ARRIVAL_SPEED = 0.3
ARRIVAL_HOLD_S = 1.0
#: after the last waypoint the vehicle holds this long, so residual swing can be measured
FINAL_DWELL_S = 4.0
CAMERA_PERIOD_S = 1.0
VIDEO_PERIOD_S = 0.2


@dataclass
class FlyOptions:
    out_dir: Path
    gui: bool = False
    video: Path | None = None
    camera: bool = False
    seed: int | None = None
    quiet: bool = False
    interactive: bool = False
    panel_input: TextIO | None = None  # where --interactive reads its commands (stdin)
    plots: bool = True
    status: Callable[[str], None] | None = None


@dataclass
class FlightResult:
    success: bool
    crashed: bool
    reason: str
    sim_time_s: float
    wall_time_s: float
    realtime_factor: float
    waypoints: list[WaypointMetrics] = field(default_factory=list)
    rules: dict[str, dict[str, object]] = field(default_factory=dict)
    out_dir: str = ""
    files: list[str] = field(default_factory=list)


class _Panel:
    """The chapter's command panel on stdin: ``s x y z`` target, ``y x y`` view, ``q`` quit."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream
        self.commands: queue.Queue[tuple[str, tuple[float, ...]]] = queue.Queue()
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        print("panel: 's x y z' new target, 'y x y' new heading point, 'q' quit", file=sys.stderr)
        for line in self.stream:
            parts = line.split()
            if not parts:
                continue
            try:
                numbers = tuple(float(x) for x in parts[1:])
            except ValueError:
                print(f"panel: not numbers: {line.strip()}", file=sys.stderr)
                continue
            cmd = parts[0].lower()
            if (cmd == "s" and len(numbers) == 3) or (cmd == "y" and len(numbers) == 2):
                self.commands.put((cmd, numbers))
            elif cmd == "q":
                self.commands.put(("q", ()))
                return
            else:
                print("panel: 's x y z', 'y x y' or 'q'", file=sys.stderr)
        self.commands.put(("q", ()))


def fly(mission: Mission, options: FlyOptions,
        controllers: FlightControllers | None = None) -> FlightResult:
    """Fly ``mission``; ``options.out_dir`` must not hold a previous run's files."""
    semantics = Semantics(mission.semantics)
    fcs = controllers or load_flight_controllers(mission.controllers, semantics)
    out = options.out_dir
    out.mkdir(parents=True, exist_ok=True)
    seed = mission.seed if options.seed is None else options.seed
    scene = mission.scene
    rates = mission.rates
    steps = rates.steps_per_tick(scene.physics_rate)
    tick_dt = steps / scene.physics_rate
    k_outer = rates.ticks_per_outer()

    telemetry = TelemetryWriter(out / "telemetry.csv")
    result = FlightResult(False, False, "not started", 0.0, 0.0, 0.0, out_dir=str(out))
    metrics = [WaypointMetrics(i + 1, list(w.position)) for i, w in enumerate(mission.waypoints)]
    sim: Simulation | None = None
    frames: list[npt.NDArray[np.uint8]] = []
    started = wallclock.perf_counter()
    fc: FlightController | None = None
    try:
        sim = Simulation(scene, seed=seed, gui=options.gui)
        config = ControlConfig(
            hover_command=scene.hover_command(),
            rotor_azimuths=tuple(ROTOR_AZIMUTHS_RAD),
            rotor_reactions=tuple(ROTOR_REACTION),
            attitude_dt=tick_dt,
            ticks_per_outer=k_outer,
            ticks_per_altitude=rates.ticks_per(rates.altitude),
            ticks_per_yaw=rates.ticks_per(rates.yaw),
            priority=mission.priority,
            gravity=scene.gravity,
            ground_z=scene.airframe.rest_height,
        )
        fc = FlightController(fcs.lookups, config, scene.initial_position, scene.start_yaw)
        fc.record = {name: [] for name in CONTROLLERS}
        panel = _Panel(options.panel_input or sys.stdin) if options.interactive else None
        realtime = options.gui or options.interactive
        _fly_loop(mission, options, sim, fc, telemetry, metrics, result, steps, k_outer,
                  panel, realtime, frames)
    except KeyboardInterrupt:
        result.reason = "interrupted (Ctrl-C)"
        result.success = False
    except Exception as exc:  # a bug: the summary says so, then the traceback follows
        result.reason = f"internal error: {type(exc).__name__}: {exc}"
        result.success = False
        raise
    finally:
        wall = wallclock.perf_counter() - started
        result.wall_time_s = wall
        if sim is not None:
            result.sim_time_s = sim.time
            sim.close()
        result.realtime_factor = result.sim_time_s / wall if wall > 0 else 0.0
        result.waypoints = metrics
        telemetry.close()
        if fc is not None and fc.record is not None:
            result.rules = rule_statistics(fcs, fc.record)
        _finish(out, result, telemetry, mission, options, frames)
    return result


def _fly_loop(mission: Mission, options: FlyOptions, sim: Simulation, fc: FlightController,
              telemetry: TelemetryWriter, metrics: list[WaypointMetrics], result: FlightResult,
              steps: int, k_outer: int, panel: _Panel | None, realtime: bool,
              frames: list[npt.NDArray[np.uint8]]) -> None:
    waypoints = mission.waypoints
    index = 0
    wp = waypoints[0]
    fc.set_target(wp.position, wp.heading)
    leg_start = 0.0
    first_inside: float | None = None
    dwell_until: float | None = None
    departing: WaypointMetrics | None = None  # arrived, waiting for the next leg to move off
    ticks = 0
    last_status = 0.0
    next_camera = 0.0
    next_frame = 0.0
    wall0 = wallclock.perf_counter()
    approach = _unit(sim.state().position, wp.position)
    rest_z = mission.scene.airframe.rest_height if mission.scene.world.ground else -math.inf
    while True:
        r = sim.sensors()
        commands = fc.tick(r.time, r.gps, r.euler, r.accelerometer)
        fault = sim.step(commands, steps)
        ticks += 1
        if fault is not None:
            result.crashed = fault.kind in ("crash", "flipped", "non-finite")
            result.reason = str(fault)
            _row(telemetry, sim, fc, index, commands, r.gps)
            return
        if ticks % k_outer:
            continue
        t = sim.time
        st = sim.state()
        _row(telemetry, sim, fc, index, commands, r.gps, st)
        if realtime:
            lag = t - (wallclock.perf_counter() - wall0)
            if lag > 0:
                wallclock.sleep(lag)
        if options.camera and t >= next_camera:
            _save_camera(sim, Path(result.out_dir), t)
            next_camera = t + CAMERA_PERIOD_S
        if options.video is not None and t >= next_frame:
            frames.append(sim.chase_image(320, 240))
            next_frame = t + VIDEO_PERIOD_S
        if panel is not None:
            while not panel.commands.empty():
                cmd, nums = panel.commands.get()
                if cmd == "q":
                    result.reason = ("all waypoints reached; stopped from the panel" if dwell_until
                                     else "stopped from the panel")
                    result.success = dwell_until is not None
                    return
                if cmd == "s":
                    fc.set_target(nums, None)
                else:
                    fc.set_view((nums[0], nums[1]))
        m = metrics[index] if index < len(metrics) else None
        # the hub cannot go below its rest height: a target on the ground is measured there
        tgt = fc.target
        dist = math.dist(st.position, (tgt[0], tgt[1], max(tgt[2], rest_z)))
        speed = math.hypot(*st.velocity)
        swing = math.degrees(st.swing_angle) if st.swing_angle is not None else 0.0
        if m is not None:
            if not st.cable_slack:  # a slack tether (payload on the ground) does not swing
                m.max_swing_deg = max(m.max_swing_deg, swing)
            past = sum((st.position[i] - wp.position[i]) * approach[i] for i in range(3))
            if m.time_to_reach_s is not None:  # past the target once first reached
                m.overshoot_m = max(m.overshoot_m, past)
            if dist < wp.tolerance:
                if first_inside is None:
                    first_inside = t
                    if m.time_to_reach_s is None:
                        m.time_to_reach_s = t - leg_start
            else:
                first_inside = None
            if departing is not None and fc.phase == "move":
                departing.departed_s = t
                departing = None
            # a landing is reached on touchdown (motors idle), a waypoint in the air after
            # holding inside its tolerance, slowly, for ARRIVAL_HOLD_S
            arrived = (fc.landed if fc.landing else
                       first_inside is not None and t - first_inside >= ARRIVAL_HOLD_S
                       and speed < ARRIVAL_SPEED)
            if arrived and dist < wp.tolerance:
                m.reached = True
                m.arrived_s = t
                m.final_error_m = dist
                departing = m
                index += 1
                if index < len(waypoints):
                    wp = waypoints[index]
                    approach = _unit(st.position, wp.position)
                    fc.set_target(wp.position, wp.heading)
                    leg_start = t
                    first_inside = None
                else:
                    dwell_until = t + FINAL_DWELL_S
            elif t - leg_start > wp.timeout:
                m.final_error_m = dist
                result.reason = (f"timeout: waypoint {index + 1} not reached within "
                                 f"{wp.timeout:.0f} s (still {dist:.2f} m away)")
                return
        if dwell_until is not None and t >= dwell_until and panel is None:
            result.success = True
            result.reason = "all waypoints reached"
            return
        if t > mission.max_time:
            result.reason = f"max_time: mission not finished after {mission.max_time:g} s"
            return
        if options.status is not None and (wallclock.perf_counter() - last_status > 0.25):
            last_status = wallclock.perf_counter()
            shown = min(index + 1, len(waypoints))
            options.status(f"t {t:6.1f} s  waypoint {shown}/{len(waypoints)} ({fc.phase:5})  "
                           f"dist {dist:6.2f} m  swing {swing:4.1f} deg")


def _unit(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, ...]:
    d = [b[i] - a[i] for i in range(3)]
    n = math.sqrt(sum(x * x for x in d))
    return tuple(x / n for x in d) if n > 1e-9 else (0.0, 0.0, 0.0)


def _row(telemetry: TelemetryWriter, sim: Simulation, fc: FlightController, index: int,
         commands: list[float], gps: Sequence[float], st: VehicleState | None = None) -> None:
    state = st if st is not None else sim.state()
    s = fc.s
    nan = math.nan
    view = fc.view
    pos, tgt = fc.pos, fc.target
    row: list[float | str] = [sim.time, float(index + 1), fc.phase, gps[0], gps[1], gps[2],
                              pos[0], pos[1], pos[2]]
    row += [s[k] for k in SIGNALS]
    row += [tgt[0], tgt[1], tgt[2], view[0] if view else nan, view[1] if view else nan]
    row += [s[k] for k in ATTITUDE_SIGNALS]
    row += state.euler
    row += [s[k] for k in OUTPUT_SIGNALS]
    row += commands
    row += state.position
    row += state.velocity
    pp = state.payload_position
    if pp is not None and state.swing_angle is not None:
        row += pp
        row += [math.degrees(state.swing_angle), float(state.cable_tension or 0.0),
                float(bool(state.cable_slack))]
    else:
        row += [nan] * 6
    row += [state.wind[0], state.wind[1]]
    telemetry.write(row)


def _save_camera(sim: Simulation, out: Path, t: float) -> None:
    from matplotlib import image

    folder = out / "camera"
    folder.mkdir(exist_ok=True)
    image.imsave(folder / f"frame_{t:07.2f}.png", sim.camera_image())


def _finish(out: Path, result: FlightResult, telemetry: TelemetryWriter, mission: Mission,
            options: FlyOptions, frames: list[npt.NDArray[np.uint8]]) -> None:
    settle_windows = []
    for m in result.waypoints:
        if m.arrived_s is not None:
            end = m.departed_s if m.departed_s is not None else result.sim_time_s
            settle_windows.append((m, m.arrived_s, end))
    times = telemetry.column("time")
    # a slack tether (the payload on the ground) does not swing, whatever its angle
    swings = [0.0 if slack == 1.0 else sw for sw, slack in
              zip(telemetry.column("swing_deg"), telemetry.column("cable_slack"), strict=True)]
    # settling is only observable over at least one pendulum period at the waypoint
    pl = mission.scene.payload
    period = 2.0 * math.pi * math.sqrt(pl.cable_length / mission.scene.gravity)
    for m, start, end in settle_windows:
        if end - start >= period:
            m.swing_settle_s = swing_settle_time(times, swings, start, end)
    files = ["telemetry.csv", "summary.json"]
    if options.plots and telemetry.rows:
        try:
            from hexafz.flight.plots import flight_plots

            files += flight_plots(out, telemetry, mission)
        except Exception as exc:  # a plot must never cost the summary
            result.reason += f" (plots failed: {exc})"
    if options.video is not None and frames:
        try:
            _write_gif(options.video, frames)
            files.append(str(options.video))
        except Exception as exc:
            result.reason += f" (video failed: {exc})"
    result.files = files
    summary = {
        "mission": mission.name,
        "source": mission.source,
        "success": result.success,
        "crashed": result.crashed,
        "reason": result.reason,
        "sim_time_s": round(result.sim_time_s, 3),
        "wall_time_s": round(result.wall_time_s, 3),
        "realtime_factor": round(result.realtime_factor, 1),
        "semantics": mission.semantics,
        "priority": mission.priority,
        "seed": mission.seed if options.seed is None else options.seed,
        "payload": {"model": mission.scene.payload.model, "mass": mission.scene.payload.mass,
                    "cable_length": mission.scene.payload.cable_length},
        "waypoints": [asdict(m) for m in result.waypoints],
        "rules": result.rules,
        "files": files,
    }
    (out / "summary.json").write_text(json.dumps(_jsonable(summary), indent=2) + "\n",
                                      encoding="utf-8")


def _jsonable(value: object) -> object:
    """Floats to 4 decimals (NaN and infinities, which JSON has not, to null)."""
    if isinstance(value, float):
        return round(value, 4) if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if value is None or isinstance(value, bool | int | str):
        return value
    return str(value)


def _write_gif(path: Path, frames: list[npt.NDArray[np.uint8]]) -> None:
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=int(VIDEO_PERIOD_S * 1000), loop=0)
