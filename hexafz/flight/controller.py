"""The flight controller: the chapter's three layers around five fuzzy controllers.

1. **Pre-processing** turns sensor readings into the fuzzy inputs, with the chapter's names:
   position errors (``gpsX_error`` ...), ``uav_goal_dist`` and ``uav_goal_angle`` (polar form
   of the horizontal error), ``drift_angle`` (heading minus goal bearing), ``speed_uavZ`` and
   ``speed_goal``, ``yaw_error`` and the attitude errors. Speeds come from a complementary
   filter (accelerometer between GPS fixes, corrected at every fix) updated on every tick; the
   original updated them once every 1000 s and took the absolute value of the vertical one.
2. **Five fuzzy controllers**, compiled lookup tables of the ``.fz`` files:

   ========  ==================================  ====================================
   stabZ     uavZ_error, speed_uavZ              Othrottle (fraction of hover thrust)
   stabX     roll_error, roll_rate               Oroll  (roll torque, thrust fraction)
   stabY     pitch_error, pitch_rate             Opitch (pitch torque, thrust fraction)
   yaw       yaw_error, yaw_rate                 Oyaw   (yaw torque, thrust fraction)
   hnav      uav_goal_dist, speed_goal           Opitch_nav (tilt toward the goal, rad)
   ========  ==================================  ====================================

   hnav runs twice per outer tick: along the goal bearing with the closing speed, and across
   it at distance 0 with the cross-track speed (its law is odd in the speed there, so it
   brakes sideways drift). The resulting tilt vector becomes the roll and pitch setpoints.
3. **Post-processing**: the mixer puts collective, roll, pitch and yaw onto the six rotors by
   their geometry (``u_i = T + Oroll sin(az_i) - Opitch cos(az_i) + Oyaw r_i``, r_i the
   rotor's reaction sign) and saturates each command to [0, 1]. The manoeuvre priority of the
   chapter's Fig. 7 (``sequential``): reach the target altitude, then turn to face, then move
   horizontally; ``simultaneous`` does everything at once, as the original code did.

Only the fuzzy controllers close the loops. The collective is scaled by the computed hover
thrust and by 1/(cos roll cos pitch) (feed-forward physics, not feedback); errors follow the
original's sign convention (measured minus setpoint for attitude, setpoint minus measured for
altitude). Angles in radians; frames world ENU and body FLU (see :mod:`hexafz.sim`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

Lookup2 = Callable[[float, float], float]

#: the five controllers and their (input, input, output) names, in evaluation order
CONTROLLERS: dict[str, tuple[str, str, str]] = {
    "stabX": ("roll_error", "roll_rate", "Oroll"),
    "stabY": ("pitch_error", "pitch_rate", "Opitch"),
    "stabZ": ("uavZ_error", "speed_uavZ", "Othrottle"),
    "stab_yaw": ("yaw_error", "yaw_rate", "Oyaw"),
    "hnav": ("uav_goal_dist", "speed_goal", "Opitch_nav"),
}

PHASES = ("climb", "turn", "move")
TWO_PI = 2.0 * math.pi


def wrap(angle: float) -> float:
    """An angle in [-pi, pi)."""
    return (angle + math.pi) % TWO_PI - math.pi


@dataclass(frozen=True)
class ControlConfig:
    hover_command: float  # rotor command that holds the loaded vehicle in hover
    rotor_azimuths: tuple[float, ...]
    rotor_reactions: tuple[int, ...]
    attitude_dt: float  # s between ticks
    ticks_per_outer: int  # ticks between runs of hnav and the manoeuvre logic
    ticks_per_altitude: int = 1  # ticks between runs of stabZ (its output is held between)
    ticks_per_yaw: int = 1  # ticks between runs of stab_yaw
    priority: str = "sequential"
    gravity: float = 9.80665
    max_tilt: float = 0.3  # rad: saturation of the tilt setpoint
    altitude_tolerance: float = 0.3  # m: "target altitude reached" in the sequential mode
    heading_tolerance: float = 0.12  # rad: "facing" in the sequential mode
    face_min_distance: float = 1.5  # m: nearer than this a heading point is not chased
    gps_gain: float = 0.35  # complementary filter: weight of a GPS fix against prediction
    ground_z: float = 0.0  # m: hub height of the vehicle resting on the ground
    landing_sink: float = 0.5  # m: a landing aims this far below the ground, so stabZ descends
    touchdown_speed: float = 0.3  # m/s: on the ground and slower than this is "landed"
    land_radius: float = 0.25  # m: a sequential landing descends once this near the spot
    land_pause_radius: float = 0.45  # m: drifting this far off the spot pauses the descent
    decision_height: float = 1.0  # m above the ground: below it a descent is not paused


class FlightController:
    """Call :meth:`tick` at the attitude rate with the latest sensor readings."""

    def __init__(self, lookups: dict[str, Lookup2], config: ControlConfig,
                 position: Sequence[float], yaw: float) -> None:
        missing = [n for n in CONTROLLERS if n not in lookups]
        if missing:
            raise ValueError(f"missing fuzzy controllers: {', '.join(missing)}")
        self.stabX = lookups["stabX"]
        self.stabY = lookups["stabY"]
        self.stabZ = lookups["stabZ"]
        self.yaw_flc = lookups["stab_yaw"]
        self.hnav = lookups["hnav"]
        self.cfg = config
        self._sin = tuple(math.sin(a) for a in config.rotor_azimuths)
        self._cos = tuple(math.cos(a) for a in config.rotor_azimuths)
        self._react = tuple(float(r) for r in config.rotor_reactions)
        self.ticks = 0
        # estimator state
        self.pos = [float(position[0]), float(position[1]), float(position[2])]
        self.vel = [0.0, 0.0, 0.0]
        self._last_fix = (float(position[0]), float(position[1]), float(position[2]))
        self._last_fix_time = 0.0
        self._prev_euler: tuple[float, float, float] | None = None
        # setpoints (the chapter's gps*_setpoint, view*_setpoint)
        self.target = (self.pos[0], self.pos[1], self.pos[2])
        self.hold_xy = (self.pos[0], self.pos[1])
        self.hold_z = self.pos[2]
        self.view: tuple[float, float] | None = None
        self.yaw_setpoint = yaw
        self.phase = "move"
        self.landed = False  # on the ground with a landing target: motors idle
        self.descending = False  # a sequential landing over its spot
        # the signals of the last tick, by the chapter's names (telemetry reads them)
        self.s: dict[str, float] = dict.fromkeys(
            ("gpsX_error", "gpsY_error", "gpsZ_error", "uavZ_error", "speed_uavZ",
             "speed_goal", "speed_cross", "uav_goal_dist", "uav_goal_angle", "drift_angle",
             "yaw_error", "yaw_rate", "roll_error", "roll_rate", "pitch_error", "pitch_rate",
             "roll_setpoint", "pitch_setpoint", "Othrottle", "Oroll", "Opitch", "Oyaw",
             "Opitch_nav", "Ocross_nav"), 0.0)
        self.s["yaw_setpoint"] = yaw
        self.commands = [config.hover_command] * 6
        #: inputs of every fuzzy evaluation, per controller, for rule statistics
        self.record: dict[str, list[tuple[float, float]]] | None = None

    # -- commands ------------------------------------------------------------------------
    def set_target(self, position: Sequence[float], view: tuple[float, float] | None) -> None:
        """A new target (the panel's ``s x y z``) and optional point to face (``y x y``)."""
        self.hold_xy = (self.target[0], self.target[1])
        self.hold_z = self.target[2]
        self.target = (float(position[0]), float(position[1]), float(position[2]))
        if not self.landing:
            self.landed = False
        if view is not None:
            self.view = (float(view[0]), float(view[1]))
        self.phase = "climb" if self.cfg.priority == "sequential" else "move"

    @property
    def landing(self) -> bool:
        """The target is on the ground (at or below the resting hub height)."""
        return self.target[2] <= self.cfg.ground_z + 1e-9

    def _landing_setpoint(self, vz: float) -> float:
        """Altitude setpoint of a landing. Sequential: hold altitude until over the spot,
        then aim landing_sink below the ground, so that stabZ keeps descending at the sink
        rate its speed terms allow; drifting past land_pause_radius pauses the descent,
        except below the decision height, where a pause only bounces on the slackening
        tether. Touchdown (slow, on the gear) sets ``landed``: the motors go idle."""
        cfg = self.cfg
        off = math.hypot(self.target[0] - self.pos[0], self.target[1] - self.pos[1])
        low = self.pos[2] < cfg.ground_z + cfg.decision_height
        going_on = self.descending and (low or off < cfg.land_pause_radius)
        self.descending = self.phase == "move" and (off < cfg.land_radius or going_on)
        if cfg.priority != "sequential" or self.descending:
            z_sp = cfg.ground_z - cfg.landing_sink
            self.hold_z = self.pos[2]  # where to wait if the descent pauses
        else:
            z_sp = self.hold_z
        if self.pos[2] < cfg.ground_z + 0.05 and abs(vz) < cfg.touchdown_speed:
            self.landed = True
        return z_sp

    def set_view(self, view: tuple[float, float]) -> None:
        self.view = (float(view[0]), float(view[1]))
        if self.cfg.priority == "sequential" and self.phase == "move":
            self.phase = "turn"

    # -- the loop ------------------------------------------------------------------------
    def tick(self, time: float, gps: Sequence[float], euler: Sequence[float],
             accel: Sequence[float]) -> list[float]:
        """One control tick: pre-processing, fuzzy controllers, mixer. Returns six commands."""
        cfg = self.cfg
        dt = cfg.attitude_dt
        s = self.s
        roll, pitch, yaw = euler[0], euler[1], euler[2]
        self._estimate(time, gps, roll, pitch, yaw, accel, dt)
        prev = self._prev_euler
        if prev is None:
            roll_rate = pitch_rate = yaw_rate = 0.0
        else:
            roll_rate = (roll - prev[0]) / dt
            pitch_rate = (pitch - prev[1]) / dt
            yaw_rate = wrap(yaw - prev[2]) / dt
        self._prev_euler = (roll, pitch, yaw)

        tick = self.ticks
        if tick % cfg.ticks_per_outer == 0:
            self._outer(yaw)
        self.ticks = tick + 1

        vz = self.vel[2]
        z_sp = self._landing_setpoint(vz) if self.landing else self.target[2]
        z_err = z_sp - self.pos[2]
        rec = self.record
        if tick % cfg.ticks_per_altitude == 0:
            s["Othrottle"] = self.stabZ(z_err, vz)
            if rec is not None:
                rec["stabZ"].append((z_err, vz))
        throttle = s["Othrottle"]
        # attitude
        roll_err = roll - s["roll_setpoint"]
        pitch_err = pitch - s["pitch_setpoint"]
        o_roll = self.stabX(roll_err, roll_rate)
        o_pitch = self.stabY(pitch_err, pitch_rate)
        yaw_err = wrap(yaw - self.yaw_setpoint)
        if tick % cfg.ticks_per_yaw == 0:
            s["Oyaw"] = self.yaw_flc(yaw_err, yaw_rate)
            if rec is not None:
                rec["stab_yaw"].append((yaw_err, yaw_rate))
        o_yaw = s["Oyaw"]
        if rec is not None:
            rec["stabX"].append((roll_err, roll_rate))
            rec["stabY"].append((pitch_err, pitch_rate))

        s["uavZ_error"] = s["gpsZ_error"] = z_err
        s["speed_uavZ"] = vz
        s["roll_error"], s["roll_rate"] = roll_err, roll_rate
        s["pitch_error"], s["pitch_rate"] = pitch_err, pitch_rate
        s["yaw_error"], s["yaw_rate"] = yaw_err, yaw_rate
        s["Oroll"], s["Opitch"] = o_roll, o_pitch

        if self.landed:
            self.commands = [0.0] * 6
            return self.commands
        # mixer
        tilt = max(math.cos(roll) * math.cos(pitch), 0.5)
        collective = cfg.hover_command * (1.0 + throttle) / tilt
        sn, cs, rc = self._sin, self._cos, self._react
        out = [0.0] * 6  # a new list each tick: callers may keep the last one
        for i in range(6):
            u = collective + o_roll * sn[i] - o_pitch * cs[i] + o_yaw * rc[i]
            out[i] = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
        self.commands = out
        return out

    def _estimate(self, time: float, gps: Sequence[float], roll: float, pitch: float,
                  yaw: float, accel: Sequence[float], dt: float) -> None:
        """Complementary filter: accelerometer-propagated position and velocity, pulled
        toward each new GPS fix (GPS is slower than the control tick)."""
        # body specific force -> world acceleration (ZYX Euler rotation, plus gravity)
        cr, sr = math.cos(roll), math.sin(roll)
        cp, sp = math.cos(pitch), math.sin(pitch)
        cy, sy = math.cos(yaw), math.sin(yaw)
        fx, fy, fz = accel[0], accel[1], accel[2]
        ax = cy * cp * fx + (cy * sp * sr - sy * cr) * fy + (cy * sp * cr + sy * sr) * fz
        ay = sy * cp * fx + (sy * sp * sr + cy * cr) * fy + (sy * sp * cr - cy * sr) * fz
        az = -sp * fx + cp * sr * fy + cp * cr * fz - self.cfg.gravity
        v = self.vel
        p = self.pos
        p[0] += v[0] * dt + 0.5 * ax * dt * dt
        p[1] += v[1] * dt + 0.5 * ay * dt * dt
        p[2] += v[2] * dt + 0.5 * az * dt * dt
        v[0] += ax * dt
        v[1] += ay * dt
        v[2] += az * dt
        fix = (gps[0], gps[1], gps[2])
        if fix != self._last_fix:
            span = time - self._last_fix_time
            k = self.cfg.gps_gain
            if span > 0:
                for i in range(3):
                    v_fix = (fix[i] - self._last_fix[i]) / span
                    v[i] += k * (v_fix - v[i])
            # a fix is the position at its time: snap to it, keep the filtered speed
            p[0], p[1], p[2] = fix
            self._last_fix = fix
            self._last_fix_time = time

    def _outer(self, yaw: float) -> None:
        """The chapter's 10 Hz layer: manoeuvre logic, heading setpoint, hnav."""
        cfg = self.cfg
        s = self.s
        p, v = self.pos, self.vel
        tx, ty, tz = self.target
        s["gpsX_error"] = tx - p[0]
        s["gpsY_error"] = ty - p[1]
        phase = self.phase
        if phase == "climb" and (self.landing or (abs(tz - p[2]) < cfg.altitude_tolerance
                                                  and abs(v[2]) < 0.3)):
            phase = "turn"  # a landing descends last, over the spot (see tick)

        # heading: face the view point, else the target while far from it, else hold
        face = self.view
        if face is None and math.hypot(tx - p[0], ty - p[1]) > cfg.face_min_distance:
            face = (tx, ty)
        if (face is not None and phase != "climb"
                and math.hypot(face[0] - p[0], face[1] - p[1]) > cfg.face_min_distance):
            self.yaw_setpoint = math.atan2(face[1] - p[1], face[0] - p[0])
        if phase == "turn" and abs(wrap(yaw - self.yaw_setpoint)) < cfg.heading_tolerance:
            phase = "move"
        self.phase = phase
        s["yaw_setpoint"] = self.yaw_setpoint
        goal_x, goal_y = (self.hold_xy if phase in ("climb", "turn") else (tx, ty))

        # horizontal navigation
        ex, ey = goal_x - p[0], goal_y - p[1]
        dist = math.hypot(ex, ey)
        angle = math.atan2(ey, ex)
        ux, uy = (ex / dist, ey / dist) if dist > 1e-6 else (math.cos(yaw), math.sin(yaw))
        closing = v[0] * ux + v[1] * uy
        cross = -v[0] * uy + v[1] * ux  # along (-uy, ux), 90 degrees left of the bearing
        along_tilt = self.hnav(dist, closing)
        cross_tilt = self.hnav(0.0, cross)
        if self.record is not None:
            self.record["hnav"].append((dist, closing))
        tilt_x = along_tilt * ux - cross_tilt * uy
        tilt_y = along_tilt * uy + cross_tilt * ux
        mag = math.hypot(tilt_x, tilt_y)
        if mag > cfg.max_tilt:
            tilt_x *= cfg.max_tilt / mag
            tilt_y *= cfg.max_tilt / mag
        # world tilt direction -> body setpoints; positive pitch tips the nose down (FLU)
        cy, sy = math.cos(yaw), math.sin(yaw)
        fwd = tilt_x * cy + tilt_y * sy
        left = -tilt_x * sy + tilt_y * cy
        s["pitch_setpoint"] = fwd
        s["roll_setpoint"] = -left
        s["uav_goal_dist"] = dist
        s["uav_goal_angle"] = angle
        s["drift_angle"] = wrap(yaw - angle)
        s["speed_goal"] = closing
        s["speed_cross"] = cross
        s["Opitch_nav"] = along_tilt
        s["Ocross_nav"] = cross_tilt
