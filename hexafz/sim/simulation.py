"""The simulated "+" hexacopter with an optional slung payload (PyBullet).

Frames and signs (the flight controller relies on these; tests check each one):

* World frame ENU: x east, y north, z up. Body frame FLU: x forward, y left, z up.
* Euler angles (roll, pitch, yaw): ZYX, as ``pybullet.getEulerFromQuaternion``; roll about
  body x, pitch about body y, yaw about z. Because body y points LEFT, a positive pitch
  tips the NOSE DOWN (and accelerates the vehicle forward); a positive roll lifts the
  left side (right side down, vehicle moves right, i.e. toward -y); positive yaw turns
  the nose counter-clockwise seen from above (toward the left).
* Rotors 0..5 = FRONT, RIGHT_FRONT, RIGHT_REAR, REAR, LEFT_REAR, LEFT_FRONT: clockwise
  seen from above, at body azimuths 0, -60, -120, 180, +120, +60 degrees (counter-clockwise
  from +x). Spin alternates starting with FRONT clockwise: ``ROTOR_SPIN`` = -1, +1, -1, +1,
  -1, +1 (+1 = counter-clockwise seen from above). A rotor's reaction torque on the body
  opposes its spin: ``ROTOR_REACTION`` = -ROTOR_SPIN, so a CW rotor yaws the body +z.
* Extra thrust on one rotor at body position (x_i, y_i) gives body torque
  (y_i * dT, -x_i * dT, reaction_i * torque_ratio * dT): FRONT pitches the nose up
  (negative pitch acceleration), the RIGHT rotors roll negative, the LEFT rotors roll
  positive, CW rotors (FRONT, RIGHT_REAR, LEFT_REAR) yaw positive.
* Rotor command u in [0, 1] (clipped) is a fraction of maximum thrust; see airframe.py
  for the motor model. ``hover_command()`` balances vehicle plus payload weight.

``VehicleState.position`` is the hub (body origin = centre of mass). A start height at or
below ``airframe.rest_height`` means on the ground: the vehicle rests on its landing gear
with the hub at ``rest_height``, rotors idle, an elastic payload lying slack on the ground
below the attach point (a rigid rod must hang clear: ``Scene.start_problem``). Otherwise the
rotors start at the hover speed (so a vehicle released at hover command holds altitude from
t = 0), the payload hanging at rest, or lying on the ground if it would not clear it.

PyBullet's default linear/angular damping is zeroed on every body; damping comes only
from the explicit drag model (body-axis linear + quadratic drag on the air-relative
velocity, angular drag, and sphere drag on the payload).

Faults end the run as data: ``step`` returns a :class:`Fault` (also ``sim.fault``) and
later steps do no physics. Ground contact faster than ``limits.crash_speed`` (vertical),
any contact with an obstacle, tilt beyond ``limits.max_tilt``, a non-finite state or
command, and leaving the world bounds are faults. A gentle landing is not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Final, NamedTuple

import numpy as np
import numpy.typing as npt

from hexafz.sim._pybullet import pybullet as p
from hexafz.sim.scene import Obstacle, Scene
from hexafz.sim.sensors import Sensor, SensorReadings, Snapshot
from hexafz.sim.wind import WindField

__all__ = [
    "ROTOR_AZIMUTHS_RAD",
    "ROTOR_NAMES",
    "ROTOR_REACTION",
    "ROTOR_SPIN",
    "Fault",
    "Simulation",
    "VehicleState",
]

ROTOR_NAMES: Final = ("FRONT", "RIGHT_FRONT", "RIGHT_REAR", "REAR", "LEFT_REAR", "LEFT_FRONT")
ROTOR_AZIMUTHS_RAD: Final = tuple(math.radians(a) for a in (0.0, -60.0, -120.0, 180.0,
                                                            120.0, 60.0))
ROTOR_SPIN: Final = (-1, +1, -1, +1, -1, +1)  # +1 = counter-clockwise seen from above
ROTOR_REACTION: Final = tuple(-s for s in ROTOR_SPIN)  # sign of yaw reaction on the body

Vec3 = tuple[float, float, float]
_WORLD: Final = p.WORLD_FRAME
_CELL: Final = 1.0  # m, grid cell of the obstacle proximity map
#: PyBullet rolling/spinning friction of the elastic payload on the ground (it must not roll)
PAYLOAD_ROLLING_FRICTION: Final = 0.1
_FOOT: Final = 0.015  # m, radius of a landing-gear foot (collision sphere)
_GEAR_AZIMUTHS: Final = tuple(math.radians(a) for a in (45.0, 135.0, 225.0, 315.0))


@dataclass(frozen=True)
class Fault:
    """Why a run ended. kind: "crash", "flipped", "non-finite" or "out-of-bounds"; reason:
    what happened, without the kind (``str(fault)`` joins them: "crash: hit ground at ...")."""

    kind: str
    reason: str
    time: float

    def __str__(self) -> str:
        return f"{self.kind}: {self.reason}"


class VehicleState(NamedTuple):
    """True state. Positions/velocities world ENU; angular velocity in body axes (FLU).

    An immutable NamedTuple (cheap to build at every controller tick); fields by name.

    position is the hub: the body origin, which is the centre of mass (on flat ground at
    rest it is ``airframe.rest_height`` up). quaternion is (x, y, z, w) body->world.
    Payload fields are None without a payload. cable_length is the distance attach point
    <-> payload centre; cable_tension (N) is the pull along the cable (for the rigid rod it
    may be negative: compression); cable_slack is True when the elastic cable pulls
    nothing (always False for the rod); swing_angle (rad) is the angle between the
    downward world vertical and the line attach point -> payload centre, taut or slack:
    0 for a payload hanging straight down or lying on the ground right below the attach
    point, pi/2 level with it. on_ground: the vehicle touches the ground plane.
    """

    time: float
    position: Vec3
    velocity: Vec3
    quaternion: tuple[float, float, float, float]
    euler: Vec3
    angular_velocity: Vec3
    rotor_speeds: tuple[float, ...]
    wind: Vec3
    payload_position: Vec3 | None
    payload_velocity: Vec3 | None
    cable_length: float | None
    cable_tension: float | None
    cable_slack: bool | None
    swing_angle: float | None
    fault: Fault | None
    on_ground: bool


def _rotation(qx: float, qy: float, qz: float, qw: float) -> tuple[float, ...]:
    """Row-major body->world rotation matrix of a unit quaternion."""
    xx, yy, zz = qx * qx, qy * qy, qz * qz
    xy, xz, yz = qx * qy, qx * qz, qy * qz
    wx, wy, wz = qw * qx, qw * qy, qw * qz
    return (1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy))


def _gps_truth(snap: Snapshot) -> Vec3:
    pos: Vec3 = snap[0]
    return pos


def _euler_truth(snap: Snapshot) -> Vec3:
    """ZYX Euler angles (roll, pitch, yaw) of a quaternion (x, y, z, w), as pybullet's."""
    x, y, z, w = snap[1]
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    sp = 2.0 * (w * y - z * x)
    pitch = math.asin(1.0 if sp > 1.0 else (-1.0 if sp < -1.0 else sp))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return (roll, pitch, yaw)


class Simulation:
    """One simulated vehicle in its own PyBullet client (several may coexist).

    ``hold_vehicle`` fixes the vehicle in place (a test stand: e.g. a pendulum rig).
    """

    def __init__(
        self, scene: Scene, seed: int = 0, gui: bool = False, hold_vehicle: bool = False
    ) -> None:
        self.scene = scene
        self.seed = seed
        self.dt = scene.dt
        self.time = 0.0
        self.fault: Fault | None = None
        self.steps = 0
        self._hold = hold_vehicle
        self._gui = gui
        problem = scene.start_problem()
        if problem is not None:
            raise ValueError(problem)
        self._client = p.connect(p.GUI if gui else p.DIRECT)
        if self._client < 0:
            raise RuntimeError("could not connect to PyBullet" + (" GUI" if gui else ""))
        self._closed = False
        self._tension = 0.0
        self._pay_force: Vec3 = (0.0, 0.0, 0.0)
        self._state_cache: tuple[int, VehicleState] | None = None
        try:
            self._build()
        except BaseException:
            self.close()
            raise
        streams = np.random.SeedSequence(seed).spawn(4)
        self._wind = WindField(scene.wind, self.dt, np.random.default_rng(streams[0]))
        ss = scene.sensors
        self._gps = Sensor(ss.gps, np.random.default_rng(streams[1]), _gps_truth)
        self._euler = Sensor(ss.euler, np.random.default_rng(streams[2]), _euler_truth)
        self._accel = Sensor(ss.accelerometer, np.random.default_rng(streams[3]),
                             self._accel_truth)
        self._rated = [s for s in (self._gps, self._euler, self._accel)
                       if s.period is not None]
        self._read_state()
        self._v_prev = self._v
        self._pv_prev = self._pv
        self._sample_due(0.0, self._snapshot(), force=True)
        sc, af, pl = scene, scene.airframe, scene.payload
        # Constants of the hot loop, unpacked once per step() call.
        self._hot = (
            self._client, self._veh, self._pay, p.applyExternalForce, p.applyExternalTorque,
            p.stepSimulation, p.getBasePositionAndOrientation, p.getBaseVelocity,
            p.getLinkState, p.getContactPoints, self.dt, self._alpha, self._k,
            *self._rx, *self._ry, *self._rq, *af.drag_linear, *af.drag_quadratic,
            *af.drag_angular, self._rigid, self._elastic, pl.active, self._pay_drag,
            *pl.attach_point, pl.cable_length, pl.stiffness, pl.damping, None,
            self._wind.gusty, *sc.world.bounds_min, *sc.world.bounds_max,
            math.cos(sc.limits.max_tilt), sc.limits.crash_speed, self._near, af.radius + 0.3,
            self._ground, self._obstacles,
        )

    # ------------------------------------------------------------------------- building
    def _build(self) -> None:
        sc, af, pl, cid = self.scene, self.scene.airframe, self.scene.payload, self._client
        if self._gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=cid)
        p.setGravity(0.0, 0.0, -sc.gravity, physicsClientId=cid)
        p.setTimeStep(self.dt, physicsClientId=cid)
        p.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=cid)
        self._ground = -1
        if sc.world.ground:
            col = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
            vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[200, 200, 0.005],
                                      visualFramePosition=[0, 0, -0.005],
                                      rgbaColor=[0.45, 0.6, 0.35, 1], physicsClientId=cid)
            self._ground = p.createMultiBody(0, col, vis, physicsClientId=cid)
        self._obstacles = self._build_obstacles(sc.world.obstacles)
        self._near = self._proximity_map(sc.world.obstacles, af.radius + 0.3)

        # Vehicle: a disc (rotor plane) plus four landing-gear feet for collisions; mass
        # and inertia straight from the airframe. The hub (body origin) is the centre of
        # mass. A ground start puts the feet on the ground (Scene.initial_position).
        foot = min(_FOOT, 0.5 * af.gear_height)
        feet = [[af.gear_radius * math.cos(a), af.gear_radius * math.sin(a),
                 foot - af.gear_height] for a in _GEAR_AZIMUTHS]
        col = p.createCollisionShapeArray(
            [p.GEOM_CYLINDER] + [p.GEOM_SPHERE] * 4, radii=[af.radius] + [foot] * 4,
            halfExtents=[[0.0, 0.0, 0.0]] * 5, lengths=[af.height] + [0.0] * 4,
            collisionFramePositions=[[0.0, 0.0, 0.0], *feet],
            collisionFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * 5, physicsClientId=cid)
        vis = self._vehicle_visual(feet)
        start = sc.initial_position
        yaw_q = p.getQuaternionFromEuler([0.0, 0.0, sc.start_yaw])
        base_mass = 0.0 if self._hold else af.mass
        kw: dict[str, Any] = {}
        self._rigid = pl.model == "rigid"
        self._elastic = pl.model == "elastic"
        # Where the payload starts: hanging at rest below the attach point if it clears
        # the ground, else lying on the ground (elastic only: see _ground_payload and
        # Scene.start_problem, which refuses a rigid rod that cannot hang clear).
        r = _rotation(*yaw_q)
        a = pl.attach_point
        attach = (start[0] + r[0] * a[0] + r[1] * a[1] + r[2] * a[2],
                  start[1] + r[3] * a[0] + r[4] * a[1] + r[5] * a[2],
                  start[2] + r[6] * a[0] + r[7] * a[1] + r[8] * a[2])
        stretch = pl.mass * sc.gravity / pl.stiffness if self._elastic else 0.0
        self.payload_starts_on_ground = (
            pl.active and sc.world.ground
            and attach[2] - pl.cable_length - stretch - pl.radius < 0.0)
        if self._rigid:
            # Massless rigid rod as a spherical joint at the attach point: exact cable
            # length (reduced coordinates) and cheaper than a point-to-point constraint.
            pcol = p.createCollisionShape(p.GEOM_SPHERE, radius=pl.radius,
                                          collisionFramePosition=[0, 0, -pl.cable_length],
                                          physicsClientId=cid)
            pvis = p.createVisualShape(p.GEOM_SPHERE, radius=pl.radius,
                                       visualFramePosition=[0, 0, -pl.cable_length],
                                       rgbaColor=[0.8, 0.3, 0.1, 1], physicsClientId=cid)
            kw = {
                "linkMasses": [pl.mass], "linkCollisionShapeIndices": [pcol],
                "linkVisualShapeIndices": [pvis], "linkPositions": [list(pl.attach_point)],
                "linkOrientations": [[0, 0, 0, 1]],
                "linkInertialFramePositions": [[0, 0, -pl.cable_length]],
                "linkInertialFrameOrientations": [[0, 0, 0, 1]], "linkParentIndices": [0],
                "linkJointTypes": [p.JOINT_SPHERICAL], "linkJointAxis": [[0, 0, 1]],
            }
        self._veh = p.createMultiBody(base_mass, col, vis, list(start), yaw_q,
                                      physicsClientId=cid, **kw)
        if base_mass > 0.0:
            p.changeDynamics(self._veh, -1, localInertiaDiagonal=list(af.inertia),
                             physicsClientId=cid)
        p.changeDynamics(self._veh, -1, linearDamping=0.0, angularDamping=0.0,
                         physicsClientId=cid)
        self._pay = -1
        if self._rigid:
            p.changeDynamics(self._veh, 0, linearDamping=0.0, angularDamping=0.0,
                             jointDamping=0.0, physicsClientId=cid)
            # Spherical joints carry a default motor; zero force makes the joint free.
            p.setJointMotorControlMultiDof(self._veh, 0, p.POSITION_CONTROL,
                                           targetPosition=[0, 0, 0, 1], positionGain=0.0,
                                           velocityGain=0.0, force=[0.0, 0.0, 0.0],
                                           physicsClientId=cid)
        elif self._elastic:
            if self.payload_starts_on_ground:
                where = self._ground_payload(attach, sc.start_yaw)
            else:  # hanging at rest: the cable stretched by the payload's weight
                where = (attach[0], attach[1], attach[2] - pl.cable_length - stretch)
            pcol = p.createCollisionShape(p.GEOM_SPHERE, radius=pl.radius, physicsClientId=cid)
            pvis = p.createVisualShape(p.GEOM_SPHERE, radius=pl.radius,
                                       rgbaColor=[0.8, 0.3, 0.1, 1], physicsClientId=cid)
            self._pay = p.createMultiBody(pl.mass, pcol, pvis, list(where),
                                          physicsClientId=cid)
            # the collision sphere stands for a bag or a box: on the ground it must not roll
            # away in the wind, so it gets rolling and spinning friction
            p.changeDynamics(self._pay, -1, linearDamping=0.0, angularDamping=0.0,
                             rollingFriction=PAYLOAD_ROLLING_FRICTION,
                             spinningFriction=PAYLOAD_ROLLING_FRICTION, physicsClientId=cid)
            p.setCollisionFilterPair(self._veh, self._pay, -1, -1, 0, physicsClientId=cid)
        # The cable's pull at t = 0: the payload's weight when it hangs, none on the ground.
        self._tension0 = pl.mass * sc.gravity if pl.active and \
            not self.payload_starts_on_ground else 0.0

        # Motor and rotor geometry, cached as plain floats for the hot loop.
        self._k = af.thrust_constant
        # Rotors start idle on the ground, else at the speed holding what the vehicle
        # carries (the payload's weight only if it hangs).
        if sc.starts_on_ground:
            omega0 = af.omega_min
        else:
            carried = 0.0 if self.payload_starts_on_ground else pl.carried_mass
            omega0 = af.hover_rotor_speed(carried, sc.gravity)
        self._omega = [omega0] * 6
        self._omega_cmd = list(self._omega)
        self._alpha = 1.0 - math.exp(-self.dt / af.motor_time_constant)
        self._rx = tuple(af.arm_length * math.cos(a) for a in ROTOR_AZIMUTHS_RAD)
        self._ry = tuple(af.arm_length * math.sin(a) for a in ROTOR_AZIMUTHS_RAD)
        self._rq = tuple(r * af.torque_ratio for r in ROTOR_REACTION)
        self._pay_drag = 0.5 * sc.world.air_density * pl.drag_coefficient * math.pi \
            * pl.radius**2 if pl.active else 0.0

    def _ground_payload(self, attach: Vec3, yaw: float) -> Vec3:
        """Where an elastic payload lies on the ground (z = radius) at the start: right
        below the attach point if the sphere fits under it, else just behind the vehicle's
        tail. Either way the cable is slack (shorter than its length)."""
        r = self.scene.payload.radius
        if attach[2] >= 2.0 * r:
            return (attach[0], attach[1], r)
        return (attach[0] - 2.0 * r * math.cos(yaw), attach[1] - 2.0 * r * math.sin(yaw), r)

    def _set_rod(self, body_q: Sequence[float], angle: float, azimuth: float) -> None:
        """Turn the rigid rod (spherical joint) to ``angle`` rad from the world's downward
        vertical, toward world azimuth ``azimuth``, at rest; ``body_q`` is the vehicle's
        orientation (x, y, z, w)."""
        cid = self._client
        axis = (math.sin(azimuth), -math.cos(azimuth), 0.0)
        swing_w = p.getQuaternionFromAxisAngle(axis, angle, physicsClientId=cid)
        _, inv_q = p.invertTransform([0, 0, 0], body_q, physicsClientId=cid)
        _, q_joint = p.multiplyTransforms([0, 0, 0], inv_q, [0, 0, 0], swing_w,
                                          physicsClientId=cid)
        p.resetJointStateMultiDof(self._veh, 0, targetValue=list(q_joint),
                                  targetVelocity=[0.0, 0.0, 0.0], physicsClientId=cid)

    def _build_obstacles(self, obstacles: Sequence[Obstacle]) -> int:
        """All obstacles as one static compound body (many bodies slow every step)."""
        if not obstacles:
            return -1
        types, radii, halves, lengths, poss, orns, colours = [], [], [], [], [], [], []
        for ob in obstacles:
            x, y = ob.position
            if ob.type == "tree":
                types.append(p.GEOM_CYLINDER)
                radii.append(ob.trunk_radius)
                halves.append([0.0, 0.0, 0.0])
                lengths.append(ob.height)
                poss.append([x, y, 0.5 * ob.height])
                orns.append([0.0, 0.0, 0.0, 1.0])
                colours.append([0.45, 0.3, 0.15, 1.0])
                if ob.canopy_radius > 0.0:
                    types.append(p.GEOM_SPHERE)
                    radii.append(ob.canopy_radius)
                    halves.append([0.0, 0.0, 0.0])
                    lengths.append(0.0)
                    poss.append([x, y, ob.height])
                    orns.append([0.0, 0.0, 0.0, 1.0])
                    colours.append([0.15, 0.5, 0.2, 1.0])
            else:
                types.append(p.GEOM_BOX)
                radii.append(0.0)
                halves.append([0.5 * s for s in ob.size])
                lengths.append(0.0)
                poss.append([x, y, 0.5 * ob.size[2]])
                orns.append(list(p.getQuaternionFromEuler([0.0, 0.0, ob.yaw])))
                colours.append([0.6, 0.6, 0.62, 1.0])
        cid = self._client
        col = p.createCollisionShapeArray(types, radii=radii, halfExtents=halves,
                                          lengths=lengths, collisionFramePositions=poss,
                                          collisionFrameOrientations=orns,
                                          physicsClientId=cid)
        vis = p.createVisualShapeArray(types, radii=radii, halfExtents=halves, lengths=lengths,
                                       visualFramePositions=poss,
                                       visualFrameOrientations=orns, rgbaColors=colours,
                                       physicsClientId=cid)
        return int(p.createMultiBody(0, col, vis, physicsClientId=cid))

    @staticmethod
    def _proximity_map(obstacles: Sequence[Obstacle], margin: float) -> dict[tuple[int, int],
                                                                              float]:
        """Grid cells near an obstacle -> height below which contacts must be queried.
        Far from everything the step skips the contact query (a few microseconds)."""
        near: dict[tuple[int, int], float] = {}
        for ob in obstacles:
            lo, hi = ob.aabb()
            top = hi[2] + margin
            for i in range(math.floor((lo[0] - margin) / _CELL),
                           math.floor((hi[0] + margin) / _CELL) + 1):
                for j in range(math.floor((lo[1] - margin) / _CELL),
                               math.floor((hi[1] + margin) / _CELL) + 1):
                    near[(i, j)] = max(near.get((i, j), -math.inf), top)
        return near

    def _vehicle_visual(self, feet: list[list[float]]) -> int:
        """Hub, arms, rotor discs and landing-gear legs: 15 shapes (PyBullet takes at most
        16 in one visual shape array, so opposite side arms share one bar)."""
        af = self.scene.airframe
        types, radii, halves, lengths, poss, orns, colours = [], [], [], [], [], [], []

        def add(kind: int, radius: float, half: list[float], length: float,
                pos: list[float], orn: Sequence[float], colour: list[float]) -> None:
            types.append(kind)
            radii.append(radius)
            halves.append(half)
            lengths.append(length)
            poss.append(pos)
            orns.append(list(orn))
            colours.append(colour)

        level = (0.0, 0.0, 0.0, 1.0)
        add(p.GEOM_CYLINDER, 0.09, [0.0] * 3, 0.05, [0.0] * 3, level, [0.2, 0.2, 0.2, 1.0])
        arm = af.arm_length
        for i in (0, 3):  # FRONT (red: the nose) and REAR as half arms
            az = ROTOR_AZIMUTHS_RAD[i]
            add(p.GEOM_BOX, 0.0, [0.5 * arm, 0.012, 0.01], 0.0,
                [0.5 * arm * math.cos(az), 0.5 * arm * math.sin(az), 0.0],
                p.getQuaternionFromEuler([0.0, 0.0, az]),
                [0.85, 0.1, 0.1, 1.0] if i == 0 else [0.3, 0.3, 0.3, 1.0])
        for i in (1, 2):  # RIGHT_FRONT-LEFT_REAR and RIGHT_REAR-LEFT_FRONT as bars
            add(p.GEOM_BOX, 0.0, [arm, 0.012, 0.01], 0.0, [0.0] * 3,
                p.getQuaternionFromEuler([0.0, 0.0, ROTOR_AZIMUTHS_RAD[i]]),
                [0.3, 0.3, 0.3, 1.0])
        for i, az in enumerate(ROTOR_AZIMUTHS_RAD):
            add(p.GEOM_CYLINDER, 0.12, [0.0] * 3, 0.005,
                [arm * math.cos(az), arm * math.sin(az), 0.03], level,
                [0.2, 0.4, 0.9, 0.5] if ROTOR_SPIN[i] > 0 else [0.9, 0.8, 0.2, 0.5])
        for fx, fy, fz in feet:  # landing-gear legs down to the feet
            add(p.GEOM_CYLINDER, 0.008, [0.0] * 3, -fz, [fx, fy, 0.5 * fz], level,
                [0.15, 0.15, 0.15, 1.0])
        return int(p.createVisualShapeArray(types, radii=radii, halfExtents=halves,
                                            lengths=lengths, visualFramePositions=poss,
                                            visualFrameOrientations=orns, rgbaColors=colours,
                                            physicsClientId=self._client))

    # ---------------------------------------------------------------------- state reads
    def _read_state(self) -> None:
        cid = self._client
        pos, orn = p.getBasePositionAndOrientation(self._veh, cid)
        lin, ang = p.getBaseVelocity(self._veh, cid)
        self._p, self._q, self._v, self._w = pos, orn, lin, ang
        self._pp: Vec3 = (0.0, 0.0, 0.0)
        self._pv: Vec3 = (0.0, 0.0, 0.0)
        if self._rigid:
            ls = p.getLinkState(self._veh, 0, 1, 1, physicsClientId=cid)
            self._pp, self._pv = ls[0], ls[6]
        elif self._elastic:
            self._pp = p.getBasePositionAndOrientation(self._pay, cid)[0]
            self._pv = p.getBaseVelocity(self._pay, cid)[0]

    # ----------------------------------------------------------------------------- API
    @property
    def client_id(self) -> int:
        return int(self._client)

    def hover_command(self) -> float:
        """Rotor command (all six) that balances vehicle plus payload weight."""
        return self.scene.hover_command()

    def set_payload_swing(self, angle: float, azimuth: float = 0.0) -> None:
        """Place the payload at rest, its cable ``angle`` rad from the world vertical,
        displaced toward world azimuth ``azimuth`` (rad from +x, counter-clockwise)."""
        pl, cid = self.scene.payload, self._client
        if not pl.active:
            raise ValueError("the scene has no payload")
        st, ct = math.sin(angle), math.cos(angle)
        direction = (st * math.cos(azimuth), st * math.sin(azimuth), -ct)
        if self._rigid:
            self._set_rod(self._q, angle, azimuth)
        else:
            r = _rotation(*self._q)
            a = pl.attach_point
            length = pl.cable_length + pl.mass * self.scene.gravity * ct / pl.stiffness
            target = [self._p[i] + r[3 * i] * a[0] + r[3 * i + 1] * a[1] + r[3 * i + 2] * a[2]
                      + length * direction[i] for i in range(3)]
            p.resetBasePositionAndOrientation(self._pay, target, [0, 0, 0, 1],
                                              physicsClientId=cid)
            p.resetBaseVelocity(self._pay, [0, 0, 0], [0, 0, 0], physicsClientId=cid)
        self._read_state()
        self._pv_prev = self._pv
        self._state_cache = None

    def step(self, commands: Sequence[float], n_steps: int = 1) -> Fault | None:
        """Hold ``commands`` (six fractions of max thrust, clipped to [0, 1]) for ``n_steps``
        physics steps. Returns the fault that ended the run, if any (also ``self.fault``)."""
        if self._closed:
            raise RuntimeError("simulation is closed")
        if len(commands) != 6:
            raise ValueError(f"expected 6 rotor commands, got {len(commands)}")
        if self.fault is not None:
            return self.fault
        af = self.scene.airframe
        wmin, wmax = af.omega_min, af.omega_max
        wc = self._omega_cmd
        for i, u in enumerate(commands):
            u = float(u)
            if not math.isfinite(u):
                return self._set_fault("non-finite", f"rotor command {i} is not finite: {u}")
            u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
            w = math.sqrt(u) * wmax
            wc[i] = wmin if w < wmin else (wmax if w > wmax else w)
        self._run(n_steps)
        return self.fault

    def _run(self, n: int) -> None:
        """``n`` physics steps with the rotor commands held: the hot path. Everything the
        loop needs is bound to locals once per call; the loop body is straight-line float
        code with one force and one torque call on the vehicle, plus the payload's."""
        (cid, veh, pay, apply_force, apply_torque, step_sim, get_pose, get_vel, get_link,
         contacts, dt, alpha, k, rx0, rx1, rx2, rx3, rx4, rx5, ry0, ry1, ry2, ry3, ry4, ry5,
         rq0, rq1, rq2, rq3, rq4, rq5, cl0, cl1, cl2, cq0, cq1, cq2, ca0, ca1, ca2, rigid,
         elastic, has_payload, cd, a0, a1, a2, cable, stiff, damp, _unused, gusty, lo0, lo1,
         lo2, hi0, hi1, hi2, cos_tilt_max, crash_speed, near, ground_near, ground,
         obstacles) = self._hot
        sqrt, floor = math.sqrt, math.floor
        c0, c1, c2, c3, c4, c5 = self._omega_cmd
        w0, w1, w2, w3, w4, w5 = self._omega
        wind_field = self._wind
        wind = wind_field.current
        ga, (gb0, gb1, gb2), (ws0, ws1, ws2) = wind_field.a, wind_field.b, wind_field.steady
        gu0, gu1, gu2 = wind_field.gust
        gbuf, gi = wind_field.buf, wind_field.index
        pos, q, v, w = self._p, self._q, self._v, self._w
        pp, pv = self._pp, self._pv
        v_prev, pv_prev = self._v_prev, self._pv_prev
        tension, pay_force = self._tension, self._pay_force
        steps, due = self.steps, self._due
        fault: tuple[str, str] | None = None
        for _ in range(n):
            # Motors: exact first-order lag toward the held command; thrust k w^2.
            w0 += alpha * (c0 - w0)
            w1 += alpha * (c1 - w1)
            w2 += alpha * (c2 - w2)
            w3 += alpha * (c3 - w3)
            w4 += alpha * (c4 - w4)
            w5 += alpha * (c5 - w5)
            t0, t1, t2 = k * w0 * w0, k * w1 * w1, k * w2 * w2
            t3, t4, t5 = k * w3 * w3, k * w4 * w4, k * w5 * w5
            fz = t0 + t1 + t2 + t3 + t4 + t5
            tx = ry0 * t0 + ry1 * t1 + ry2 * t2 + ry3 * t3 + ry4 * t4 + ry5 * t5
            ty = -(rx0 * t0 + rx1 * t1 + rx2 * t2 + rx3 * t3 + rx4 * t4 + rx5 * t5)
            tz = rq0 * t0 + rq1 * t1 + rq2 * t2 + rq3 * t3 + rq4 * t4 + rq5 * t5
            if gusty:  # Gauss-Markov gusts inlined (see wind.py); normals from a block
                if gi + 3 > len(gbuf):
                    gbuf, gi = wind_field.normals(), 0
                gu0 = ga * gu0 + gb0 * gbuf[gi]
                gu1 = ga * gu1 + gb1 * gbuf[gi + 1]
                gu2 = ga * gu2 + gb2 * gbuf[gi + 2]
                gi += 3
                wind = (ws0 + gu0, ws1 + gu1, ws2 + gu2)
            qx, qy, qz, qw = q
            xx, yy, zz = qx * qx, qy * qy, qz * qz
            xy, xz, yz = qx * qy, qx * qz, qy * qz
            qwx, qwy, qwz = qw * qx, qw * qy, qw * qz
            r0, r1, r2 = 1.0 - 2.0 * (yy + zz), 2.0 * (xy - qwz), 2.0 * (xz + qwy)
            r3, r4, r5 = 2.0 * (xy + qwz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - qwx)
            r6, r7, r8 = 2.0 * (xz - qwy), 2.0 * (yz + qwx), 1.0 - 2.0 * (xx + yy)
            px, py, pz = pos
            vx, vy, vz = v
            # Drag on the air-relative velocity, in body axes (linear + quadratic).
            ux, uy, uz = vx - wind[0], vy - wind[1], vz - wind[2]
            bx = r0 * ux + r3 * uy + r6 * uz
            by = r1 * ux + r4 * uy + r7 * uz
            bz = r2 * ux + r5 * uy + r8 * uz
            fbx = -(cl0 + cq0 * abs(bx)) * bx
            fby = -(cl1 + cq1 * abs(by)) * by
            fbz = fz - (cl2 + cq2 * abs(bz)) * bz
            wx, wy, wz = w
            tbx = tx - ca0 * (r0 * wx + r3 * wy + r6 * wz)
            tby = ty - ca1 * (r1 * wx + r4 * wy + r7 * wz)
            tbz = tz - ca2 * (r2 * wx + r5 * wy + r8 * wz)
            fx = r0 * fbx + r1 * fby + r2 * fbz
            fy = r3 * fbx + r4 * fby + r5 * fbz
            fzw = r6 * fbx + r7 * fby + r8 * fbz
            mx = r0 * tbx + r1 * tby + r2 * tbz
            my = r3 * tbx + r4 * tby + r5 * tbz
            mz = r6 * tbx + r7 * tby + r8 * tbz
            if has_payload:
                pvx, pvy, pvz = pv
                if cd > 0.0:
                    ex, ey, ez = pvx - wind[0], pvy - wind[1], pvz - wind[2]
                    s = -cd * sqrt(ex * ex + ey * ey + ez * ez)
                    gx, gy, gz = s * ex, s * ey, s * ez
                else:
                    gx = gy = gz = 0.0
                if elastic:
                    # Tension-only spring-damper between attach point and payload.
                    ox = r0 * a0 + r1 * a1 + r2 * a2
                    oy = r3 * a0 + r4 * a1 + r5 * a2
                    oz = r6 * a0 + r7 * a1 + r8 * a2
                    dx, dy, dz = pp[0] - px - ox, pp[1] - py - oy, pp[2] - pz - oz
                    length = sqrt(dx * dx + dy * dy + dz * dz)
                    tension = 0.0
                    if length > cable:
                        avx = vx + wy * oz - wz * oy
                        avy = vy + wz * ox - wx * oz
                        avz = vz + wx * oy - wy * ox
                        rate = (dx * (pvx - avx) + dy * (pvy - avy) + dz * (pvz - avz)) / length
                        tension = stiff * (length - cable) + damp * rate
                        if tension < 0.0:  # a cable cannot push
                            tension = 0.0
                    if tension > 0.0:
                        s = tension / length
                        hx, hy, hz = s * dx, s * dy, s * dz  # pull on the vehicle
                        fx += hx
                        fy += hy
                        fzw += hz
                        mx += oy * hz - oz * hy
                        my += oz * hx - ox * hz
                        mz += ox * hy - oy * hx
                        gx -= hx
                        gy -= hy
                        gz -= hz
                    apply_force(pay, -1, (gx, gy, gz), pp, _WORLD, cid)
                elif cd > 0.0:
                    apply_force(veh, 0, (gx, gy, gz), pp, _WORLD, cid)
                pay_force = (gx, gy, gz)
            apply_force(veh, -1, (fx, fy, fzw), pos, _WORLD, cid)
            apply_torque(veh, -1, (mx, my, mz), _WORLD, cid)
            step_sim(cid)
            steps += 1
            v_prev, pv_prev = v, pv
            pos, q = get_pose(veh, cid)
            v, w = get_vel(veh, cid)
            if rigid:
                ls = get_link(veh, 0, 1, 1, cid)  # fresh kinematics: cached ones lag a step
                pp, pv = ls[0], ls[6]
            elif elastic:
                pp = get_pose(pay, cid)[0]
                pv = get_vel(pay, cid)[0]
            # Faults, cheapest tests first.
            px, py, pz = pos
            qx, qy = q[0], q[1]
            s = px + py + pz + v[0] + v[1] + v[2] + w[0] + w[1] + w[2] + pp[2] + pv[2]
            if s - s != 0.0:  # NaN or infinity anywhere makes this NaN
                fault = ("non-finite", "the state is not finite")
                break
            if not (lo0 <= px <= hi0 and lo1 <= py <= hi1 and lo2 <= pz <= hi2):
                fault = ("out-of-bounds",
                         f"left world bounds at ({px:.1f}, {py:.1f}, {pz:.1f})")
                break
            cos_tilt = 1.0 - 2.0 * (qx * qx + qy * qy)
            if cos_tilt < cos_tilt_max:
                tilt = math.degrees(math.acos(max(-1.0, min(1.0, cos_tilt))))
                limit = math.degrees(math.acos(cos_tilt_max))
                fault = ("flipped", f"tilt {tilt:.0f}° > {limit:.0f}°")
                break
            top = near.get((floor(px), floor(py))) if near else None
            if pz < ground_near or (top is not None and pz < top):
                for c in contacts(veh, -1, -1, -1, cid):
                    if c[3] != -1:  # the rigid payload link touching something is fine
                        continue
                    if c[2] == ground:
                        if -v_prev[2] > crash_speed:
                            fault = ("crash", f"hit ground at {-v_prev[2]:.1f} m/s")
                            break
                    elif c[2] == obstacles:
                        speed = sqrt(v_prev[0] ** 2 + v_prev[1] ** 2 + v_prev[2] ** 2)
                        fault = ("crash", f"hit obstacle at ({px:.1f}, {py:.1f}, "
                                          f"{pz:.1f}), {speed:.1f} m/s")
                        break
                if fault is not None:
                    break
            if steps * dt >= due:
                due = self._sample_due(steps * dt, (pos, q, v, v_prev))
        self._omega[:] = [w0, w1, w2, w3, w4, w5]
        if gusty:
            wind_field.store(gu0, gu1, gu2, gbuf, gi)
        self._tension, self._pay_force = tension, pay_force
        self._store(pos, q, v, w, pp, pv, v_prev, pv_prev, steps)
        if fault is not None:
            self._set_fault(*fault)

    def _store(self, pos: Vec3, q: tuple[float, float, float, float], v: Vec3, w: Vec3,
               pp: Vec3, pv: Vec3, v_prev: Vec3, pv_prev: Vec3, steps: int) -> None:
        self._p, self._q, self._v, self._w, self._pp, self._pv = pos, q, v, w, pp, pv
        self._v_prev, self._pv_prev = v_prev, pv_prev
        self.steps = steps
        self.time = steps * self.dt

    def _set_fault(self, kind: str, reason: str) -> Fault:
        self.fault = Fault(kind, reason, self.time)
        self._state_cache = None
        return self.fault

    # ------------------------------------------------------------------------- sensors
    def _accel_truth(self, snap: Snapshot) -> Vec3:
        """Specific force a - g in body axes from the velocity change over one step."""
        _, q, v, v0 = snap
        dt, g = self.dt, self.scene.gravity
        ax, ay, az = (v[0] - v0[0]) / dt, (v[1] - v0[1]) / dt, (v[2] - v0[2]) / dt + g
        r = _rotation(*q)
        return (r[0] * ax + r[3] * ay + r[6] * az,
                r[1] * ax + r[4] * ay + r[7] * az,
                r[2] * ax + r[5] * ay + r[8] * az)

    def _snapshot(self) -> Snapshot:
        return (self._p, self._q, self._v, self._v_prev)

    def _sample_due(self, t: float, snap: Snapshot, force: bool = False) -> float:
        """Sample the rated sensors that are due (at the first physics step at or after
        each sample instant); return the time the next one is due."""
        due = math.inf
        for sensor in self._rated:
            if force or t >= sensor.next_time - 1e-9:
                sensor.sample(snap, t)
            if sensor.next_time < due:
                due = sensor.next_time
        self._due = due - 1e-9
        return self._due

    def sensors(self) -> SensorReadings:
        """Sensor readings now (noise, bias and sample-and-hold per the scene)."""
        snap = self._snapshot()
        e = self._euler.read(snap)
        e = (e[0], e[1], math.atan2(math.sin(e[2]), math.cos(e[2])))
        return SensorReadings(self.time, self._gps.read(snap), e, self._accel.read(snap))

    # --------------------------------------------------------------------------- state
    def state(self) -> VehicleState:
        """The true state now (cached until the next physics step)."""
        cached = self._state_cache
        if cached is not None and cached[0] == self.steps:
            return cached[1]
        r = _rotation(*self._q)
        w = self._w
        w_body = (r[0] * w[0] + r[3] * w[1] + r[6] * w[2],
                  r[1] * w[0] + r[4] * w[1] + r[7] * w[2],
                  r[2] * w[0] + r[5] * w[1] + r[8] * w[2])
        pl = self.scene.payload
        pp = pv = None
        length = tension = swing = None
        slack = None
        if pl.active:
            pp, pv = self._pp, self._pv
            a = pl.attach_point
            ax = self._p[0] + r[0] * a[0] + r[1] * a[1] + r[2] * a[2]
            ay = self._p[1] + r[3] * a[0] + r[4] * a[1] + r[5] * a[2]
            az = self._p[2] + r[6] * a[0] + r[7] * a[1] + r[8] * a[2]
            d = (pp[0] - ax, pp[1] - ay, pp[2] - az)
            length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
            swing = math.acos(max(-1.0, min(1.0, -d[2] / length))) if length > 0 else 0.0
            if self._elastic:
                tension = self._tension if self.steps else self._tension0
                slack = tension <= 0.0
            else:
                tension = self._rigid_tension(d, length)
                slack = False
        state = VehicleState(  # positional: NamedTuple keywords cost twice as much
            self.time, self._p, self._v, self._q, _euler_truth(self._snapshot()), w_body,
            tuple(self._omega), self._wind.current, pp, pv, length, tension, slack, swing,
            self.fault, self._on_ground())
        self._state_cache = (self.steps, state)
        return state

    def _on_ground(self) -> bool:
        """The vehicle (disc or gear) touches the ground plane: a contact point of the
        last step closer than 1 mm (PyBullet also lists points within its few-centimetre
        contact margin). At t = 0: whether it started on the ground."""
        if self._ground < 0:
            return False
        if self.steps == 0:
            return self.scene.starts_on_ground
        if self._p[2] >= self.scene.airframe.radius + 0.3:  # too high to touch, no query
            return False
        return any(c[3] == -1 and c[8] < 1e-3
                   for c in p.getContactPoints(self._veh, self._ground,
                                               physicsClientId=self._client))

    def _rigid_tension(self, d: Vec3, length: float) -> float:
        """Rod force on the payload from its momentum balance over the last step:
        F_rod = m (a - g) - F_drag; tension is its component pulling toward the vehicle."""
        pl, g = self.scene.payload, self.scene.gravity
        if self.steps == 0:
            return self._tension0
        v, v0, dt = self._pv, self._pv_prev, self.dt
        f = self._pay_force
        rod = (pl.mass * (v[0] - v0[0]) / dt - f[0],
               pl.mass * (v[1] - v0[1]) / dt - f[1],
               pl.mass * ((v[2] - v0[2]) / dt + g) - f[2])
        return -(rod[0] * d[0] + rod[1] * d[1] + rod[2] * d[2]) / length

    # -------------------------------------------------------------------------- camera
    def camera_image(self, width: int | None = None,
                     height: int | None = None) -> npt.NDArray[np.uint8]:
        """RGB image (height x width x 3, uint8) from a camera on the nose, looking
        forward and ``sensors.camera.tilt`` rad down. Costly (tens of ms): call rarely."""
        cam = self.scene.sensors.camera
        w = width or cam.width
        h = height or cam.height
        r = _rotation(*self._q)
        ct, st = math.cos(cam.tilt), math.sin(cam.tilt)
        fwd_b, up_b, mount = (ct, 0.0, -st), (st, 0.0, ct), (0.12, 0.0, -0.06)

        def world(v: Vec3) -> list[float]:
            return [r[0] * v[0] + r[1] * v[1] + r[2] * v[2],
                    r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
                    r[6] * v[0] + r[7] * v[1] + r[8] * v[2]]

        m, f = world(mount), world(fwd_b)
        eye = [self._p[0] + m[0], self._p[1] + m[1], self._p[2] + m[2]]
        target = [eye[0] + f[0], eye[1] + f[1], eye[2] + f[2]]
        return self._render(w, h, eye, target, world(up_b), cam.fov)

    def chase_image(self, width: int = 320, height: int = 240, distance: float = 4.0,
                    elevation: float = 1.5) -> npt.NDArray[np.uint8]:
        """RGB image (height x width x 3, uint8) from a chase camera ``distance`` m behind
        the vehicle's heading and ``elevation`` m above it, looking at the vehicle."""
        yaw = _euler_truth(self._snapshot())[2]
        px, py, pz = self._p
        eye = [px - distance * math.cos(yaw), py - distance * math.sin(yaw), pz + elevation]
        target = [px, py, pz - 0.3]  # a little low, so a hanging payload is in view
        return self._render(width, height, eye, target, [0.0, 0.0, 1.0], 1.0)

    def _render(self, w: int, h: int, eye: list[float], target: list[float],
                up: list[float], fov: float) -> npt.NDArray[np.uint8]:
        cid = self._client
        view = p.computeViewMatrix(eye, target, up, physicsClientId=cid)
        proj = p.computeProjectionMatrixFOV(math.degrees(fov), w / h, 0.05, 200.0,
                                            physicsClientId=cid)
        renderer = p.ER_BULLET_HARDWARE_OPENGL if self._gui else p.ER_TINY_RENDERER
        img = p.getCameraImage(w, h, view, proj, renderer=renderer, physicsClientId=cid)
        rgba = np.asarray(img[2], dtype=np.uint8).reshape(h, w, 4)
        return np.ascontiguousarray(rgba[:, :, :3])

    # ------------------------------------------------------------------------ lifetime
    def close(self) -> None:
        if not self._closed:
            self._closed = True
            p.disconnect(physicsClientId=self._client)

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
