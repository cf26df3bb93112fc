"""The tethered payload against pendulum physics."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hexafz.sim import Scene, Simulation
from simhelp import open_field, signed_swing_x, with_payload


def _attach(sim: Simulation) -> tuple[float, float, float]:
    a = sim.scene.payload.attach_point
    p = sim.state().position
    return (p[0] + a[0], p[1] + a[1], p[2] + a[2])  # vehicle held level, yaw 0


def _swing_history(sim: Simulation, seconds: float) -> list[float]:
    attach = _attach(sim)
    out = []
    for _ in range(round(seconds * sim.scene.physics_rate)):
        sim.step([0.0] * 6)
        pp = sim.state().payload_position
        assert pp is not None
        out.append(signed_swing_x(pp, attach))
    return out


def _period_and_peaks(theta: list[float], dt: float) -> tuple[float, list[float]]:
    """Mean period from upward zero crossings (interpolated) and per-half-cycle peaks."""
    ups = []
    for i in range(1, len(theta)):
        if theta[i - 1] < 0.0 <= theta[i]:
            frac = -theta[i - 1] / (theta[i] - theta[i - 1])
            ups.append((i - 1 + frac) * dt)
    period = (ups[-1] - ups[0]) / (len(ups) - 1)
    peaks, current = [], 0.0
    for i in range(1, len(theta)):
        current = max(current, abs(theta[i]))
        if (theta[i - 1] < 0.0) != (theta[i] < 0.0):
            peaks.append(current)
            current = 0.0
    return period, peaks


@pytest.mark.parametrize("model", ["rigid", "elastic"])
def test_released_pendulum_period_and_amplitude(default_scene: Scene, model: str) -> None:
    # No payload drag: any loss of amplitude would be hidden damping.
    scene = open_field(with_payload(default_scene, model, cable_length=1.0,
                                    drag_coefficient=0.0), start_position=(0.0, 0.0, 3.0))
    g, length = scene.gravity, scene.payload.cable_length
    with Simulation(scene, hold_vehicle=True) as sim:
        sim.set_payload_swing(math.radians(10.0))
        theta = _swing_history(sim, 20.0)
    period, peaks = _period_and_peaks(theta, scene.dt)
    assert period == pytest.approx(2 * math.pi * math.sqrt(length / g), rel=0.02)
    assert peaks[0] == pytest.approx(math.radians(10.0), rel=0.01)
    assert min(peaks[1:]) > 0.95 * peaks[0]
    assert max(peaks) < 1.05 * peaks[0]


def test_large_swing_period_follows_amplitude_correction(default_scene: Scene) -> None:
    """At 30 degrees the period is longer by about theta0^2 / 16 (1.7 %)."""
    scene = open_field(with_payload(default_scene, "rigid", drag_coefficient=0.0),
                       start_position=(0.0, 0.0, 3.0))
    with Simulation(scene, hold_vehicle=True) as sim:
        sim.set_payload_swing(math.radians(30.0))
        theta = _swing_history(sim, 10.0)
    period, _ = _period_and_peaks(theta, scene.dt)
    t0 = 2 * math.pi * math.sqrt(1.0 / scene.gravity)
    th = math.radians(30.0)
    assert period == pytest.approx(t0 * (1 + th**2 / 16 + 11 * th**4 / 3072), rel=0.003)


def test_rigid_cable_length_holds_in_flight(default_scene: Scene) -> None:
    """Free vehicle, payload released at 25 degrees: the rod keeps its length."""
    scene = open_field(with_payload(default_scene, "rigid"), start_position=(0.0, 0.0, 10.0))
    with Simulation(scene) as sim:
        sim.set_payload_swing(math.radians(25.0), azimuth=0.5)
        u = sim.hover_command()
        worst, swing_max = 0.0, 0.0
        for _ in range(200):  # 5 s at 40 Hz ticks
            assert sim.step([u] * 6, n_steps=6) is None
            st = sim.state()
            assert st.cable_length is not None and st.swing_angle is not None
            worst = max(worst, abs(st.cable_length - 1.0))
            swing_max = max(swing_max, st.swing_angle)
    assert worst < 0.01  # the requirement
    assert worst < 1e-4  # a spherical joint keeps it exact, up to float32 link state
    assert swing_max > math.radians(10.0)  # it really swung


def test_elastic_cable_goes_slack_in_free_fall(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "elastic", drag_coefficient=0.0),
                       start_position=(0.0, 0.0, 40.0))
    # No idle thrust and no drag, so vehicle and payload fall alike.
    af = dataclasses.replace(scene.airframe, omega_min=0.0, drag_linear=(0.0, 0.0, 0.0),
                             drag_quadratic=(0.0, 0.0, 0.0))
    scene = dataclasses.replace(scene, airframe=af)
    with Simulation(scene) as sim:
        st = sim.state()
        assert st.cable_slack is False
        assert st.cable_tension == pytest.approx(0.3 * scene.gravity, rel=1e-6)
        sim.step([0.0] * 6, n_steps=48)  # rotors spin down (tau 0.03 s)
        slack, tensions = 0, []
        for _ in range(240):
            sim.step([0.0] * 6)
            st = sim.state()
            slack += bool(st.cable_slack)
            assert st.cable_tension is not None
            tensions.append(st.cable_tension)
        assert sim.fault is None
    assert slack > 0.9 * 240
    assert max(tensions) < 0.05 * 0.3 * scene.gravity


def test_elastic_cable_static_stretch(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "elastic"))
    with Simulation(scene) as sim:
        sim.step([sim.hover_command()] * 6, n_steps=240)
        st = sim.state()
    pl = scene.payload
    assert st.cable_length == pytest.approx(pl.cable_length + pl.mass * scene.gravity
                                            / pl.stiffness, abs=1e-6)
