"""The hexacopter simulator (PyBullet is imported only inside this package).

Quick use::

    from hexafz.sim import Simulation, load_scene
    scene = load_scene("scenes/worlds/default.yaml")
    with Simulation(scene, seed=1) as sim:
        u = sim.hover_command()
        fault = sim.step([u] * 6, n_steps=24)       # 0.1 s at 240 Hz
        state, readings = sim.state(), sim.sensors()

Frames, rotor order and sign conventions: see :mod:`hexafz.sim.simulation`.
Scene schema: see :mod:`hexafz.sim.scene` and README.md in this directory.
"""

from hexafz.sim.airframe import Airframe, load_airframe
from hexafz.sim.scene import (
    CameraSpec,
    Limits,
    Obstacle,
    Payload,
    Scene,
    SensorSpec,
    SensorsSpec,
    Wind,
    World,
    load_scene,
    scene_from_mapping,
)
from hexafz.sim.sensors import SensorReadings
from hexafz.sim.simulation import (
    ROTOR_AZIMUTHS_RAD,
    ROTOR_NAMES,
    ROTOR_REACTION,
    ROTOR_SPIN,
    Fault,
    Simulation,
    VehicleState,
)

__all__ = [
    "ROTOR_AZIMUTHS_RAD",
    "ROTOR_NAMES",
    "ROTOR_REACTION",
    "ROTOR_SPIN",
    "Airframe",
    "CameraSpec",
    "Fault",
    "Limits",
    "Obstacle",
    "Payload",
    "Scene",
    "SensorReadings",
    "SensorSpec",
    "SensorsSpec",
    "Simulation",
    "VehicleState",
    "Wind",
    "World",
    "load_airframe",
    "load_scene",
    "scene_from_mapping",
]
