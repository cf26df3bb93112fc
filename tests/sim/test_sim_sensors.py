"""Sensors: noise, bias, rate (sample-and-hold) and the onboard camera."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hexafz.sim import Obstacle, Scene, SensorSpec, Simulation
from simhelp import open_field, with_payload


def _with_sensors(scene: Scene, gps: SensorSpec | None = None,
                  euler: SensorSpec | None = None,
                  accelerometer: SensorSpec | None = None) -> Scene:
    s = scene.sensors
    return dataclasses.replace(scene, sensors=dataclasses.replace(
        s, gps=gps or s.gps, euler=euler or s.euler,
        accelerometer=accelerometer or s.accelerometer))


def test_noise_and_bias_statistics(default_scene: Scene) -> None:
    scene = _with_sensors(open_field(with_payload(default_scene, "none")),
                          gps=SensorSpec(rate=None, noise_std=0.5, bias=(1.0, -2.0, 0.5)),
                          accelerometer=SensorSpec(noise_std=0.2, bias=(0.1, 0.0, 0.0)),
                          euler=SensorSpec(noise_std=0.01))
    with Simulation(scene, seed=4) as sim:
        sim.step([sim.hover_command()] * 6)
        gps = np.array([sim.sensors().gps for _ in range(4000)])
        acc = np.array([sim.sensors().accelerometer for _ in range(4000)])
        eul = np.array([sim.sensors().euler for _ in range(4000)])
        true = np.array(sim.state().position)
    assert np.allclose(gps.mean(axis=0) - true, [1.0, -2.0, 0.5], atol=0.03)
    assert np.allclose(gps.std(axis=0), 0.5, rtol=0.05)
    assert np.allclose(acc.mean(axis=0), [0.1, 0.0, 9.80665], atol=0.015)
    assert np.allclose(acc.std(axis=0), 0.2, rtol=0.05)
    assert np.allclose(eul.std(axis=0), 0.01, rtol=0.05)


def test_rate_is_sample_and_hold(default_scene: Scene) -> None:
    # Climb steadily so the true position changes every step.
    scene = _with_sensors(open_field(with_payload(default_scene, "none")),
                          gps=SensorSpec(rate=10.0))
    with Simulation(scene) as sim:
        u = sim.hover_command() * 1.1
        changes, last = [], sim.sensors().gps
        for i in range(1, 121):  # 0.5 s, one physics step at a time
            sim.step([u] * 6)
            reading = sim.sensors().gps
            if reading != last:
                changes.append(i)
                assert reading == sim.state().position  # a fresh sample is the truth now
            last = reading
    assert changes == [24, 48, 72, 96, 120]  # every 0.1 s at 240 Hz


def test_camera_image(default_scene: Scene) -> None:
    box = Obstacle("box", (6.0, 0.0), size=(3.0, 3.0, 3.0))
    world = dataclasses.replace(default_scene.world, obstacles=(box,))
    scene = dataclasses.replace(with_payload(default_scene, "rigid"), world=world)
    with Simulation(scene) as sim:
        img = sim.camera_image(64, 48)
        assert img.shape == (48, 64, 3) and img.dtype == np.uint8
        assert img.std() > 5  # not a blank frame: ground, sky and a box
        default = sim.camera_image()
        assert default.shape == (scene.sensors.camera.height, scene.sensors.camera.width, 3)
        chase = sim.chase_image(80, 60)
        assert chase.shape == (60, 80, 3) and chase.std() > 5


def test_euler_matches_pybullet(default_scene: Scene) -> None:
    """The pure-Python Euler conversion equals pybullet.getEulerFromQuaternion."""
    import pybullet as p
    from hexafz.sim.simulation import _euler_truth

    rng = np.random.default_rng(0)
    for q in rng.normal(size=(200, 4)):
        q /= np.linalg.norm(q)
        quat = tuple(float(c) for c in q)
        assert _euler_truth((None, quat)) == pytest.approx(p.getEulerFromQuaternion(quat),
                                                           abs=1e-9)


def test_closed_simulation_refuses_steps(default_scene: Scene) -> None:
    sim = Simulation(open_field(default_scene))
    sim.close()
    sim.close()  # idempotent
    with pytest.raises(RuntimeError):
        sim.step([0.5] * 6)
