"""Faults end a run as data, with a reason; never a hang or a traceback."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hexafz.sim import Obstacle, Scene, Simulation
from simhelp import open_field, with_payload


def _run(sim: Simulation, cmd: list[float], seconds: float) -> None:
    for _ in range(round(seconds * 10)):
        if sim.step(cmd, n_steps=24) is not None:
            return


def test_hard_ground_hit_is_a_crash(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"), start_position=(0.0, 0.0, 5.0))
    with Simulation(scene) as sim:
        _run(sim, [0.0] * 6, 3.0)
        assert sim.fault is not None and sim.fault.kind == "crash"
        assert str(sim.fault).startswith("crash: hit ground at ")
        speed = float(sim.fault.reason.split()[-2])
        assert 8.0 < speed < 10.5  # free fall from ~4.95 m (less drag and idle thrust)
        t = sim.time
        assert sim.step([0.5] * 6, n_steps=10) is sim.fault  # no more physics
        assert sim.time == t


def test_gentle_landing_is_not_a_crash(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"), start_position=(0.0, 0.0, 1.0))
    with Simulation(scene) as sim:
        u = sim.hover_command() * 0.97  # sink slowly (~0.5 m/s at touchdown)
        _run(sim, [u] * 6, 5.0)
        st = sim.state()
        assert sim.fault is None
        # resting on its landing gear: hub at the rest height, touching the ground
        assert st.position[2] == pytest.approx(scene.airframe.rest_height, abs=2e-3)
        assert st.on_ground
        assert abs(st.velocity[2]) < 1e-2


def test_flip_past_limit(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"), start_position=(0.0, 0.0, 20.0))
    with Simulation(scene) as sim:
        u = sim.hover_command()
        _run(sim, [u, u - 0.2, u - 0.2, u, u + 0.2, u + 0.2], 3.0)
        assert sim.fault is not None and sim.fault.kind == "flipped"
        assert str(sim.fault).startswith("flipped: tilt ")
        assert sim.fault.reason.endswith("> 80°")


def test_leaving_bounds(default_scene: Scene) -> None:
    world = dataclasses.replace(default_scene.world, bounds_max=(60.0, 60.0, 6.0),
                                obstacles=())
    scene = dataclasses.replace(with_payload(default_scene, "rigid"), world=world)
    with Simulation(scene) as sim:
        _run(sim, [0.8] * 6, 5.0)
        assert sim.fault is not None and sim.fault.kind == "out-of-bounds"
        assert str(sim.fault).startswith("out-of-bounds: left world bounds")
        assert sim.state().position[2] > 6.0


def test_non_finite_command_is_a_fault(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "elastic"))
    with Simulation(scene) as sim:
        u = sim.hover_command()
        fault = sim.step([u, u, math.nan, u, u, u])
        assert fault is not None and fault.kind == "non-finite"
        assert "rotor command 2" in fault.reason


def test_non_finite_state_is_a_fault(default_scene: Scene) -> None:
    # A NaN in the scene's wind poisons the drag force and then the state.
    wind = dataclasses.replace(default_scene.wind, steady=(math.nan, 0.0, 0.0))
    scene = open_field(with_payload(default_scene, "rigid"), wind=wind)
    with Simulation(scene) as sim:
        fault = sim.step([sim.hover_command()] * 6, n_steps=5)
        assert fault is not None and str(fault) == "non-finite: the state is not finite"


def test_hitting_an_obstacle_is_a_crash(default_scene: Scene) -> None:
    box = Obstacle("box", (3.0, 0.0), size=(2.0, 2.0, 4.0))
    world = dataclasses.replace(default_scene.world, obstacles=(box,))
    wind = dataclasses.replace(default_scene.wind, steady=(6.0, 0.0, 0.0))
    scene = dataclasses.replace(with_payload(default_scene, "none"), world=world, wind=wind)
    with Simulation(scene) as sim:
        _run(sim, [sim.hover_command()] * 6, 5.0)  # the wind blows it into the box
        assert sim.fault is not None and sim.fault.kind == "crash"
        assert str(sim.fault).startswith("crash: hit obstacle")
        assert 1.0 < sim.state().position[0] < 2.5


def test_bad_command_length_is_misuse(default_scene: Scene) -> None:
    with Simulation(open_field(default_scene)) as sim:
        try:
            sim.step([0.5] * 5)
        except ValueError as exc:
            assert "6 rotor commands" in str(exc)
        else:  # pragma: no cover
            raise AssertionError("expected ValueError")
