"""Wind pushes the vehicle downwind; runs are reproducible; simulations are independent."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hexafz.sim import Scene, Simulation, VehicleState, Wind
from hexafz.sim.wind import WindField
from simhelp import open_field, with_payload


def _fly(scene: Scene, seed: int, ticks: int = 50) -> list[VehicleState]:
    with Simulation(scene, seed=seed) as sim:
        u = sim.hover_command()
        out = []
        for i in range(ticks):
            # A varying command so the motors never settle.
            sim.step([u + 0.002 * math.sin(0.3 * i + j) for j in range(6)], n_steps=4)
            out.append(sim.state())
        return out


def test_steady_wind_pushes_downwind(default_scene: Scene) -> None:
    wind = Wind(steady=(-3.0, 2.0, 0.0))
    scene = open_field(with_payload(default_scene, "rigid"), wind=wind,
                       start_position=(0.0, 0.0, 10.0))
    with Simulation(scene) as sim:
        sim.step([sim.hover_command()] * 6, n_steps=240 * 2)
        st = sim.state()
    dx, dy = st.position[0], st.position[1]
    assert math.hypot(dx, dy) > 0.2
    # Displacement points along the wind (within 15 degrees).
    angle = math.atan2(dy, dx) - math.atan2(2.0, -3.0)
    assert abs(math.atan2(math.sin(angle), math.cos(angle))) < math.radians(15)
    assert st.velocity[0] < 0 < st.velocity[1]


def test_still_air_stays_put(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "rigid"))
    with Simulation(scene) as sim:
        sim.step([sim.hover_command()] * 6, n_steps=480)
        assert math.hypot(*sim.state().position[:2]) < 1e-6


def _gusty(scene: Scene) -> Scene:
    wind = Wind(steady=(1.0, 0.0, 0.0), gust_std=(1.0, 1.0, 0.3), gust_time_constant=1.0)
    sensors = dataclasses.replace(
        scene.sensors,
        gps=dataclasses.replace(scene.sensors.gps, noise_std=0.3),
        accelerometer=dataclasses.replace(scene.sensors.accelerometer, noise_std=0.1))
    return open_field(with_payload(scene, "elastic"), wind=wind, sensors=sensors,
                      start_position=(0.0, 0.0, 10.0))


def test_same_seed_same_run(default_scene: Scene) -> None:
    scene = _gusty(default_scene)
    a, b = _fly(scene, seed=7), _fly(scene, seed=7)
    assert a == b  # bit for bit
    c = _fly(scene, seed=8)
    assert a[-1].position != c[-1].position


def test_same_seed_same_sensor_noise(default_scene: Scene) -> None:
    scene = _gusty(default_scene)
    readings = []
    for _ in range(2):
        with Simulation(scene, seed=11) as sim:
            series = []
            for _ in range(20):
                sim.step([sim.hover_command()] * 6, n_steps=12)
                series.append(sim.sensors())
            readings.append(series)
    assert readings[0] == readings[1]


def test_interleaved_simulations_do_not_interfere(default_scene: Scene) -> None:
    scene = _gusty(default_scene)
    alone = _fly(scene, seed=5, ticks=30)
    other = dataclasses.replace(scene, wind=Wind(steady=(5.0, 5.0, 0.0)))
    with Simulation(scene, seed=5) as s1, Simulation(other, seed=9) as s2:
        assert s1.client_id != s2.client_id
        u = s1.hover_command()
        together = []
        for i in range(30):
            cmd = [u + 0.002 * math.sin(0.3 * i + j) for j in range(6)]
            s2.step([0.6] * 6, n_steps=3)
            s1.step(cmd, n_steps=4)
            together.append(s1.state())
    assert together == alone


def test_simulation_wind_is_the_documented_process(default_scene: Scene) -> None:
    """The hot loop's inlined gust update equals WindField.step on the same stream."""
    scene = _gusty(default_scene)
    with Simulation(scene, seed=21, hold_vehicle=True) as sim:  # held: no crash in 21 s
        assert sim.step([0.0] * 6, n_steps=5000) is None  # crosses a block of normals
        got = sim.state().wind
    rng = np.random.default_rng(np.random.SeedSequence(21).spawn(4)[0])
    field = WindField(scene.wind, scene.dt, rng)
    for _ in range(5000):
        expected = field.step()
    assert got == pytest.approx(expected, abs=1e-12)


def test_gust_statistics() -> None:
    """Gauss-Markov gusts: stationary std and correlation time as configured."""
    dt = 1.0 / 240.0
    field = WindField(Wind(gust_std=(2.0, 1.0, 0.5), gust_time_constant=0.5), dt,
                      np.random.default_rng(0))
    samples = np.array([field.step() for _ in range(240 * 600)])
    std = samples.std(axis=0)
    assert np.allclose(std, [2.0, 1.0, 0.5], rtol=0.08)
    x = samples[:, 0] - samples[:, 0].mean()
    lag = 120  # 0.5 s = one time constant -> correlation exp(-1)
    corr = float(np.dot(x[:-lag], x[lag:]) / np.dot(x, x))
    assert abs(corr - math.exp(-1.0)) < 0.06
