"""Scene: everything a simulation is built from, loaded from YAML.

Schema (all keys optional unless marked; SI units, angles in radians)::

    physics_rate: 240            # Hz, physics steps per second
    gravity: 9.80665             # m/s^2
    vehicle: f550                # name in scenes/vehicles/, a path relative to this
                                 # file, or an inline airframe mapping (see airframe.py)
    start:
      position: [0, 0, 2]        # m, ENU: the hub (centre of mass); z at or below the
                                 # airframe's rest_height (e.g. 0) = on the ground at x, y
      yaw: 0.0                   # rad
    payload:
      model: rigid               # rigid | elastic | none (rigid if payload is given)
      mass: 0.3                  # kg (> 0)
      cable_length: 1.0          # m (> 0)
      attach_point: [0, 0, -0.08]  # m, body frame FLU, below the hub
      radius: 0.05               # m, payload sphere
      drag_coefficient: 0.47     # sphere Cd (0 disables payload drag)
      stiffness: 3000            # N/m, elastic only
      damping: 20                # N s/m, elastic only
    world:
      ground: true
      air_density: 1.225         # kg/m^3
      bounds: {min: [-60, -60, -1], max: [60, 60, 80]}   # leaving them ends the run
      obstacles:
        - {type: tree, position: [8, 6], height: 7, trunk_radius: 0.15, canopy_radius: 1.8}
        - {type: box, position: [-10, 4], size: [4, 3, 2.5], yaw: 0.3}   # position: x, y
    wind:
      steady: [0, 0, 0]          # m/s, ENU, the direction the air moves
      gust_std: [0, 0, 0]        # m/s per axis (or one number), first-order Gauss-Markov
      gust_time_constant: 2.0    # s
    sensors:
      gps:           {rate: 10, noise_std: 0.0, bias: [0, 0, 0]}   # rate: Hz or null
      euler:         {rate: null, noise_std: 0.0, bias: [0, 0, 0]}  # null = every read
      accelerometer: {rate: null, noise_std: 0.0, bias: [0, 0, 0]}
      camera:        {width: 160, height: 120, fov: 1.2, tilt: 0.5} # tilt down from nose
    limits:
      crash_speed: 2.0           # m/s, vertical speed at ground contact that is a crash
      max_tilt: 1.396            # rad (80 deg), tilt from upright that counts as flipped

A mission can override parts with ``dataclasses.replace(scene, payload=..., wind=...)``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hexafz.sim.airframe import Airframe, airframe_from_section
from hexafz.yamlio import Document, Section, load_yaml

__all__ = [
    "CameraSpec",
    "Limits",
    "Obstacle",
    "Payload",
    "Scene",
    "SensorSpec",
    "SensorsSpec",
    "Wind",
    "World",
    "load_scene",
    "scene_from_mapping",
]

Vec3 = tuple[float, float, float]
PAYLOAD_MODELS = ("rigid", "elastic", "none")
OBSTACLE_TYPES = ("tree", "box")

VEHICLES_DIR = Path(__file__).resolve().parents[2] / "scenes" / "vehicles"


@dataclass(frozen=True)
class Payload:
    """A slung load on a cable. ``model``: "rigid" (massless rod, spherical joint: exact
    length, cannot go slack), "elastic" (tension-only spring-damper; goes slack) or "none"."""

    model: str = "none"
    mass: float = 0.3
    cable_length: float = 1.0
    attach_point: Vec3 = (0.0, 0.0, -0.08)
    radius: float = 0.05
    drag_coefficient: float = 0.47
    stiffness: float = 3000.0
    damping: float = 20.0

    @property
    def active(self) -> bool:
        return self.model != "none"

    @property
    def carried_mass(self) -> float:
        return self.mass if self.active else 0.0


@dataclass(frozen=True)
class Obstacle:
    """A static obstacle. Tree: trunk cylinder plus spherical canopy at its top.
    Box: ``size`` full extents (x, y, z), resting on the ground, rotated by ``yaw``."""

    type: str
    position: tuple[float, float]
    height: float = 6.0
    trunk_radius: float = 0.15
    canopy_radius: float = 1.5
    size: Vec3 = (2.0, 2.0, 2.0)
    yaw: float = 0.0

    def aabb(self) -> tuple[Vec3, Vec3]:
        """Conservative world bounding box."""
        x, y = self.position
        if self.type == "tree":
            r = max(self.trunk_radius, self.canopy_radius)
            return (x - r, y - r, 0.0), (x + r, y + r, self.height + self.canopy_radius)
        half = 0.5 * math.hypot(self.size[0], self.size[1])
        return (x - half, y - half, 0.0), (x + half, y + half, self.size[2])


@dataclass(frozen=True)
class World:
    ground: bool = True
    air_density: float = 1.225
    bounds_min: Vec3 = (-60.0, -60.0, -1.0)
    bounds_max: Vec3 = (60.0, 60.0, 80.0)
    obstacles: tuple[Obstacle, ...] = ()


@dataclass(frozen=True)
class Wind:
    steady: Vec3 = (0.0, 0.0, 0.0)
    gust_std: Vec3 = (0.0, 0.0, 0.0)
    gust_time_constant: float = 2.0


@dataclass(frozen=True)
class SensorSpec:
    """``rate`` in Hz (sample-and-hold between samples) or None (fresh on every read)."""

    rate: float | None = None
    noise_std: float = 0.0
    bias: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class CameraSpec:
    width: int = 160
    height: int = 120
    fov: float = 1.2  # rad, vertical field of view
    tilt: float = 0.5  # rad, optical axis below the nose direction


@dataclass(frozen=True)
class SensorsSpec:
    gps: SensorSpec = field(default_factory=SensorSpec)
    euler: SensorSpec = field(default_factory=SensorSpec)
    accelerometer: SensorSpec = field(default_factory=SensorSpec)
    camera: CameraSpec = field(default_factory=CameraSpec)


@dataclass(frozen=True)
class Limits:
    crash_speed: float = 2.0
    max_tilt: float = math.radians(80.0)


@dataclass(frozen=True)
class Scene:
    airframe: Airframe = field(default_factory=Airframe)
    payload: Payload = field(default_factory=Payload)
    world: World = field(default_factory=World)
    wind: Wind = field(default_factory=Wind)
    sensors: SensorsSpec = field(default_factory=SensorsSpec)
    limits: Limits = field(default_factory=Limits)
    physics_rate: float = 240.0
    gravity: float = 9.80665
    start_position: Vec3 = (0.0, 0.0, 2.0)
    start_yaw: float = 0.0
    source: str | None = None

    @property
    def dt(self) -> float:
        return 1.0 / self.physics_rate

    def hover_command(self) -> float:
        """Rotor command that balances vehicle plus payload weight."""
        return self.airframe.hover_command(self.payload.carried_mass, self.gravity)

    @property
    def starts_on_ground(self) -> bool:
        """True when the start is on the ground: the world has a ground and the start
        height is at or below the airframe's rest height (``start: [x, y, 0]``)."""
        return self.world.ground and self.start_position[2] <= self.airframe.rest_height

    @property
    def initial_position(self) -> Vec3:
        """Where the hub (``VehicleState.position``) is at t = 0: on the ground at
        (x, y, rest_height) for a ground start, else ``start_position`` itself."""
        x, y, z = self.start_position
        return (x, y, self.airframe.rest_height) if self.starts_on_ground else (x, y, z)

    def start_problem(self) -> str | None:
        """Why this start cannot be simulated, or None. A rigid rod cannot lie slack: on
        the ground it would lie flat and drag its payload, pulling the vehicle over as it
        lifts off (hover commands flip it within about 1.2 s). So a rigid payload must
        hang clear of the ground at the start; an elastic cable may lie slack."""
        pl = self.payload
        if pl.model != "rigid" or not self.world.ground:
            return None
        lowest = pl.cable_length + pl.radius - pl.attach_point[2]  # hub z to hang clear
        if self.initial_position[2] >= lowest:
            return None
        where = "on the ground" if self.starts_on_ground else \
            f"at z = {self.start_position[2]:g}"
        return (f"a rigid payload cannot start {where}: its rod cannot lie slack (start at "
                f"z >= {lowest:.3g} or use payload.model: elastic)")


# ------------------------------------------------------------------------------ loading
def _v3(v: tuple[float, ...]) -> Vec3:
    return (v[0], v[1], v[2])


def _vehicle(sec: Section, base_dir: Path | None) -> Airframe:
    value = sec.raw("vehicle", None)
    if value is None:
        return Airframe()
    if isinstance(value, Mapping):
        return airframe_from_section(sec.section("vehicle"))
    if not isinstance(value, str):
        raise sec.error("vehicle", "expected a vehicle name, a file path or a mapping")
    candidates: list[Path] = []
    if value.endswith((".yaml", ".yml")) or "/" in value:
        p = Path(value)
        candidates.append(p if p.is_absolute() or base_dir is None else base_dir / p)
    else:
        if base_dir is not None:
            candidates.append(base_dir.parent / "vehicles" / f"{value}.yaml")
        candidates.append(VEHICLES_DIR / f"{value}.yaml")
    for path in candidates:
        if path.is_file():
            doc = load_yaml(path)
            return airframe_from_section(Section.root(doc))
    known = sorted(p.stem for p in VEHICLES_DIR.glob("*.yaml"))
    raise sec.error("vehicle", f"no vehicle file for '{value}' (looked for "
                               f"{', '.join(str(c) for c in candidates)}; known: "
                               f"{', '.join(known)})")


def _payload(sec: Section) -> Payload:
    d = Payload()
    model = sec.choice("model", PAYLOAD_MODELS, "none" if not sec.data else "rigid")
    payload = Payload(
        model=model,
        mass=sec.positive("mass", d.mass),
        cable_length=sec.positive("cable_length", d.cable_length),
        attach_point=_v3(sec.vector("attach_point", 3, d.attach_point)),
        radius=sec.positive("radius", d.radius),
        drag_coefficient=sec.number("drag_coefficient", d.drag_coefficient, minimum=0.0),
        stiffness=sec.positive("stiffness", d.stiffness),
        damping=sec.number("damping", d.damping, minimum=0.0),
    )
    if payload.active and payload.cable_length <= payload.radius:
        raise sec.error("cable_length", f"must exceed the payload radius ({payload.radius:g})")
    sec.done()
    return payload


def _obstacle(sec: Section) -> Obstacle:
    kind = sec.choice("type", OBSTACLE_TYPES)
    xy = sec.vector("position", 2)
    if kind == "tree":
        ob = Obstacle(kind, (xy[0], xy[1]),
                      height=sec.positive("height", 6.0),
                      trunk_radius=sec.positive("trunk_radius", 0.15),
                      canopy_radius=sec.number("canopy_radius", 1.5, minimum=0.0))
    else:
        ob = Obstacle(kind, (xy[0], xy[1]),
                      size=_v3(sec.vector("size", 3, (2.0, 2.0, 2.0), minimum=0.0, exclusive_minimum=True)),
                      yaw=sec.number("yaw", 0.0))
    sec.done()
    return ob


def _world(sec: Section) -> World:
    d = World()
    bounds = sec.section("bounds")
    bmin = _v3(bounds.vector("min", 3, d.bounds_min))
    bmax = _v3(bounds.vector("max", 3, d.bounds_max))
    for i, axis in enumerate("xyz"):
        if bmin[i] >= bmax[i]:
            raise bounds.error("max", f"{axis}: max ({bmax[i]:g}) must exceed min ({bmin[i]:g})")
    bounds.done()
    world = World(
        ground=sec.boolean("ground", d.ground),
        air_density=sec.number("air_density", d.air_density, minimum=0.0),
        bounds_min=bmin,
        bounds_max=bmax,
        obstacles=tuple(_obstacle(s) for s in sec.sections("obstacles")),
    )
    sec.done()
    return world


def _wind(sec: Section) -> Wind:
    d = Wind()
    wind = Wind(
        steady=_v3(sec.vector("steady", 3, d.steady)),
        gust_std=_v3(sec.vector("gust_std", 3, d.gust_std, minimum=0.0, allow_scalar=True)),
        gust_time_constant=sec.number("gust_time_constant", d.gust_time_constant,
                                      minimum=0.0, exclusive_minimum=True),
    )
    sec.done()
    return wind


def sensor_spec(sec: Section, default: SensorSpec) -> SensorSpec:
    """One sensor's rate, noise and bias from a section; absent keys keep ``default``."""
    spec = SensorSpec(
        rate=sec.optional_number("rate", default.rate, minimum=0.0, exclusive_minimum=True),
        noise_std=sec.number("noise_std", default.noise_std, minimum=0.0),
        bias=_v3(sec.vector("bias", 3, default.bias, allow_scalar=True)),
    )
    sec.done()
    return spec


def _sensors(sec: Section) -> SensorsSpec:
    cam_sec = sec.section("camera")
    dc = CameraSpec()
    camera = CameraSpec(
        width=cam_sec.integer("width", dc.width, minimum=8, maximum=4096),
        height=cam_sec.integer("height", dc.height, minimum=8, maximum=4096),
        fov=cam_sec.number("fov", dc.fov, minimum=0.01, maximum=3.0),
        tilt=cam_sec.number("tilt", dc.tilt, minimum=-math.pi / 2, maximum=math.pi / 2),
    )
    cam_sec.done()
    spec = SensorsSpec(
        gps=sensor_spec(sec.section("gps"), SensorSpec()),
        euler=sensor_spec(sec.section("euler"), SensorSpec()),
        accelerometer=sensor_spec(sec.section("accelerometer"), SensorSpec()),
        camera=camera,
    )
    sec.done()
    return spec


def scene_from_mapping(
    data: Any,
    source: str | Path | None = None,
    lines: Mapping[str, int] | None = None,
) -> Scene:
    """Build a Scene from parsed YAML data (``lines``: key path -> line, for messages)."""
    doc = Document(data, dict(lines or {}), str(source) if source is not None else None)
    root = Section.root(doc)
    base_dir = Path(source).resolve().parent if source is not None else None
    d = Scene()
    rate = root.number("physics_rate", d.physics_rate, minimum=10.0, maximum=100000.0)
    gravity = root.number("gravity", d.gravity, minimum=0.0)
    airframe = _vehicle(root, base_dir)
    start = root.section("start")
    start_pos = _v3(start.vector("position", 3, d.start_position))
    start_yaw = start.number("yaw", d.start_yaw)
    start.done()
    payload = _payload(root.section("payload"))
    world = _world(root.section("world"))
    wind = _wind(root.section("wind"))
    sensors = _sensors(root.section("sensors"))
    lim = root.section("limits")
    limits = Limits(
        crash_speed=lim.number("crash_speed", Limits.crash_speed, minimum=0.0,
                               exclusive_minimum=True),
        max_tilt=lim.number("max_tilt", Limits.max_tilt, minimum=0.0, exclusive_minimum=True,
                            maximum=math.pi),
    )
    lim.done()
    root.done()
    scene = Scene(airframe, payload, world, wind, sensors, limits, rate, gravity,
                  start_pos, start_yaw, doc.source)
    if scene.hover_command() >= 1.0:
        sec = root.section("payload") if payload.active else root
        key = "mass" if payload.active else "vehicle"
        raise sec.error(key, f"vehicle cannot hover: needs {scene.hover_command():.2f} of "
                             "maximum thrust")
    for i, axis in enumerate("xyz"):
        if not world.bounds_min[i] < start_pos[i] < world.bounds_max[i]:
            raise start.error("position", f"{axis} = {start_pos[i]:g} is outside world.bounds")
    problem = scene.start_problem()
    if problem is not None:
        raise start.error("position", problem)
    return scene


def load_scene(path: str | Path) -> Scene:
    """Load a scene file; every problem is a ConfigError naming the key and line."""
    doc = load_yaml(path)
    return scene_from_mapping(doc.data, path, doc.lines)
