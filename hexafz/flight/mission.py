"""Mission files (YAML): what to fly, validated in full before anything flies.

Schema (every key but ``waypoints`` optional; units SI, angles in degrees only where noted)::

    name: table2-long-flight
    scene: ../worlds/default.yaml       # world and vehicle; relative to this file
    controllers: ../../fz               # directory with the five controllers' .fz files
    start: [0, 0, 0]                    # m, world ENU; or {position: [...], yaw: rad}
    payload: {mass: 0.3, cable_length: 1.0, model: elastic}   # rigid | elastic | none
    wind: {speed: 2.0, direction: 90, gust: 1.0}   # m/s; degrees the wind blows FROM
    sensors: {gps: {noise_std: 0.05}}   # optional: gps, euler, accelerometer (rate Hz,
                                        # noise_std, bias) over the scene's
                                                   # (compass: 0 north, 90 east); gust std
    priority: sequential                # sequential (chapter Fig. 7) | simultaneous
    semantics: standard                 # standard | legacy (the original library's)
    rates: {outer: 10, attitude: 60}    # Hz: hnav; stabX/stabY (the tick); optional
                                        # altitude (stabZ) and yaw, default the tick rate;
                                        # each must divide the tick, the tick the physics
    seed: 1
    max_time: 600                       # s of simulated time for the whole mission
    waypoints:
      - position: [-15, 15, 3]          # absolute target, m
        heading: [-17, 11]              # optional: a point to face (the chapter's 'y')
        tolerance: 0.5                  # optional, m
        timeout: 60                     # optional, s (default 20 s + 4 s per metre)
      - move: [2, 0, 0]                 # or relative to the previous target (chapter's
                                        # movement commands)

The payload defaults to an elastic tether (it can go slack, so missions may start on and
return to the ground). A bad mission raises ``ConfigError``: one line naming file, line, key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from hexafz.sim.scene import PAYLOAD_MODELS, Payload, Scene, SensorsSpec, Wind, load_scene, sensor_spec
from hexafz.yamlio import ConfigError, Section, load_yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_MISSION = REPO_ROOT / "scenes" / "missions" / "table2-long-flight.yaml"
DEFAULT_SCENE = REPO_ROOT / "scenes" / "worlds" / "default.yaml"
DEFAULT_CONTROLLERS = REPO_ROOT / "fz"
PRIORITIES = ("sequential", "simultaneous")
SEMANTICS = ("standard", "legacy")

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Waypoint:
    position: Vec3
    heading: tuple[float, float] | None
    tolerance: float
    timeout: float
    line: int | None = None


@dataclass(frozen=True)
class Rates:
    outer: float = 10.0  # hnav and the manoeuvre logic (the chapter's 10 Hz loop)
    attitude: float = 60.0  # stabX and stabY: the control tick
    altitude: float = 60.0  # stabZ
    yaw: float = 60.0  # stab_yaw

    def steps_per_tick(self, physics_rate: float) -> int:
        return round(physics_rate / self.attitude)

    def ticks_per_outer(self) -> int:
        return round(self.attitude / self.outer)

    def ticks_per(self, rate: float) -> int:
        return round(self.attitude / rate)


@dataclass(frozen=True)
class Mission:
    name: str
    source: str
    scene: Scene
    controllers: Path
    waypoints: tuple[Waypoint, ...]
    priority: str = "sequential"
    semantics: str = "standard"
    rates: Rates = Rates()
    seed: int = 0
    max_time: float = 600.0


def _whole(ratio: float) -> bool:
    return abs(ratio - round(ratio)) < 1e-9 and round(ratio) >= 1


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission; every problem is a ConfigError with file, line and key."""
    doc = load_yaml(path)
    root = Section.root(doc)
    base = Path(path).resolve().parent
    name = root.string("name", Path(path).stem)

    scene_path = _path(root, "scene", base, DEFAULT_SCENE)
    try:
        scene = load_scene(scene_path)
    except ConfigError as exc:
        # the scene's own problem, reported where it is; the mission line names the key too
        raise ConfigError(exc.source, exc.key, exc.line,
                          exc.message + f" (scene of mission {Path(path).name})") from None
    controllers = _path(root, "controllers", base, DEFAULT_CONTROLLERS)
    if not controllers.is_dir():
        raise root.error("controllers", f"{controllers} is not a directory")

    start_yaw = scene.start_yaw
    if root.has("start") and isinstance(root.raw("start"), dict):
        st = root.section("start")
        start = st.vector("position", 3)
        start_yaw = st.number("yaw", 0.0)
        st.done()
    else:
        start = root.vector("start", 3, (0.0, 0.0, 0.0))
    bmin, bmax = scene.world.bounds_min, scene.world.bounds_max
    for i, axis in enumerate("xyz"):
        if not bmin[i] < start[i] < bmax[i]:
            raise root.error("start", f"{axis} = {start[i]:g} is outside the world bounds "
                             f"[{bmin[i]:g}, {bmax[i]:g}]")

    payload = _payload(root.section("payload"), scene.payload)
    wind = _wind(root.section("wind"), scene.wind)
    sensors = _sensors(root.section("sensors"), scene.sensors)
    scene = replace(scene, payload=payload, wind=wind, sensors=sensors,
                    start_position=(start[0], start[1], start[2]), start_yaw=start_yaw)
    problem = scene.start_problem()
    if problem is not None:
        raise root.error("start", problem)
    if scene.hover_command() >= 0.9:
        raise root.error("payload", f"the vehicle cannot fly this payload: hover needs "
                         f"{scene.hover_command():.0%} of maximum thrust")

    priority = root.choice("priority", PRIORITIES, "sequential")
    semantics = root.choice("semantics", SEMANTICS, "standard")
    rates_sec = root.section("rates")
    def rate(key: str, default: float) -> float:
        return rates_sec.number(key, default, minimum=0.0, exclusive_minimum=True)

    attitude = rate("attitude", Rates.attitude)
    rates = Rates(outer=rate("outer", Rates.outer), attitude=attitude,
                  altitude=rate("altitude", attitude), yaw=rate("yaw", attitude))
    rates_sec.done()
    if not _whole(scene.physics_rate / rates.attitude):
        raise rates_sec.error("attitude", f"{rates.attitude:g} Hz does not divide the physics "
                              f"rate {scene.physics_rate:g} Hz")
    for key in ("outer", "altitude", "yaw"):
        hz = getattr(rates, key)
        if hz > rates.attitude or not _whole(rates.attitude / hz):
            raise rates_sec.error(key, f"{hz:g} Hz does not divide the attitude rate "
                                  f"{rates.attitude:g} Hz (the control tick)")
    seed = root.integer("seed", 0, minimum=0)
    max_time = root.number("max_time", 600.0, minimum=0.0, exclusive_minimum=True)

    waypoints = _waypoints(root, start, scene)
    root.done()
    return Mission(name, str(path), scene, controllers, waypoints, priority, semantics, rates,
                   seed, max_time)


def _path(root: Section, key: str, base: Path, default: Path) -> Path:
    if not root.has(key):
        return default
    p = Path(root.string(key))
    p = p if p.is_absolute() else (base / p)
    if not p.exists():
        raise root.error(key, f"{p} does not exist")
    return p


def _payload(sec: Section, default: Payload) -> Payload:
    model = sec.choice("model", PAYLOAD_MODELS, "elastic")
    if model == "none":
        for key in ("mass", "cable_length"):
            sec.optional_number(key)
        sec.done()
        return replace(default, model="none")
    mass = sec.number("mass", default.mass, minimum=0.0, exclusive_minimum=True, maximum=5.0)
    length = sec.number("cable_length", default.cable_length, minimum=0.05, maximum=10.0)
    sec.done()
    return replace(default, model=model, mass=mass, cable_length=length)


def _wind(sec: Section, default: Wind) -> Wind:
    if not sec.data:
        return default
    speed = sec.number("speed", 0.0, minimum=0.0, maximum=30.0)
    direction = sec.number("direction", 0.0, minimum=-360.0, maximum=360.0)
    gust = sec.number("gust", 0.0, minimum=0.0, maximum=15.0)
    tau = sec.number("gust_time_constant", default.gust_time_constant, minimum=0.0,
                     exclusive_minimum=True)
    sec.done()
    # blowing FROM the compass direction: from 90 (east) pushes toward -x (west)
    rad = math.radians(direction)
    steady = (-speed * math.sin(rad), -speed * math.cos(rad), 0.0)
    return Wind(steady=steady, gust_std=(gust, gust, 0.5 * gust), gust_time_constant=tau)


def _sensors(sec: Section, default: SensorsSpec) -> SensorsSpec:
    """The scene's GPS, Euler and accelerometer specs, with what the mission changes."""
    spec = replace(default,
                   gps=sensor_spec(sec.section("gps"), default.gps),
                   euler=sensor_spec(sec.section("euler"), default.euler),
                   accelerometer=sensor_spec(sec.section("accelerometer"), default.accelerometer))
    sec.done()
    return spec


def _waypoints(root: Section, start: tuple[float, ...], scene: Scene) -> tuple[Waypoint, ...]:
    if not root.has("waypoints"):
        root.done()  # a misspelt 'waypoints' is reported as that, not as a missing key
    items = root.sections("waypoints")
    if not items:
        raise root.error("waypoints" if root.has("waypoints") else None,
                         "a mission needs at least one waypoint" if root.has("waypoints")
                         else "missing required key 'waypoints'")
    out: list[Waypoint] = []
    previous = (float(start[0]), float(start[1]), float(start[2]))
    bmin, bmax = scene.world.bounds_min, scene.world.bounds_max
    for w in items:
        if w.has("position") and w.has("move"):
            raise w.error("move", "give either 'position' or 'move', not both")
        if w.has("move"):
            d = w.vector("move", 3)
            pos = (previous[0] + d[0], previous[1] + d[1], previous[2] + d[2])
            key = "move"
        else:
            p = w.vector("position", 3)
            pos = (p[0], p[1], p[2])
            key = "position"
        for i, axis in enumerate("xyz"):
            lo = max(bmin[i], 0.0) if axis == "z" else bmin[i]
            if not lo <= pos[i] < bmax[i]:
                raise w.error(key, f"{axis} = {pos[i]:g} is outside the world "
                              f"[{lo:g}, {bmax[i]:g}]")
        heading: tuple[float, float] | None = None
        if w.has("heading") and w.raw("heading") is not None:
            h = w.vector("heading", 2)
            heading = (h[0], h[1])
        tolerance = w.number("tolerance", 0.5, minimum=0.05, maximum=10.0)
        distance = math.dist(previous, pos)
        timeout = w.number("timeout", 20.0 + 4.0 * distance, minimum=0.0, exclusive_minimum=True)
        w.done()
        out.append(Waypoint(pos, heading, tolerance, timeout, w.line()))
        previous = pos
    return tuple(out)
