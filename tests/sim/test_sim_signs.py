"""Every sign convention the flight controller relies on, checked against the physics."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hexafz.sim import (
    ROTOR_AZIMUTHS_RAD,
    ROTOR_NAMES,
    ROTOR_REACTION,
    ROTOR_SPIN,
    Scene,
    Simulation,
)
from simhelp import open_field, with_payload


def test_rotor_constants() -> None:
    assert ROTOR_NAMES == ("FRONT", "RIGHT_FRONT", "RIGHT_REAR", "REAR", "LEFT_REAR",
                           "LEFT_FRONT")
    assert [round(math.degrees(a)) for a in ROTOR_AZIMUTHS_RAD] == [0, -60, -120, 180, 120, 60]
    assert ROTOR_SPIN == (-1, 1, -1, 1, -1, 1)  # FRONT clockwise, then alternating
    assert ROTOR_REACTION == (1, -1, 1, -1, 1, -1)  # a CW rotor yaws the body +z


# (roll, pitch, yaw) acceleration signs from extra thrust on each rotor; 0 = none.
EXPECTED = {
    "FRONT": (0, -1, +1),  # nose up
    "RIGHT_FRONT": (-1, -1, -1),
    "RIGHT_REAR": (-1, +1, +1),
    "REAR": (0, +1, -1),  # nose down
    "LEFT_REAR": (+1, +1, +1),
    "LEFT_FRONT": (+1, -1, -1),
}


@pytest.mark.parametrize("index", range(6), ids=ROTOR_NAMES)
def test_one_rotor_gives_documented_angular_acceleration(default_scene: Scene,
                                                         index: int) -> None:
    scene = open_field(with_payload(default_scene, "none"))
    with Simulation(scene) as sim:
        u = sim.hover_command()
        cmd = [u] * 6
        cmd[index] += 0.2
        sim.step(cmd, n_steps=12)  # 0.05 s: past the motor lag, attitude still tiny
        w = sim.state().angular_velocity  # body axes, started at zero
    expected = EXPECTED[ROTOR_NAMES[index]]
    largest = max(abs(c) for c in w)
    for axis, (got, sign) in enumerate(zip(w, expected, strict=True)):
        if sign == 0:  # only gyroscopic coupling (I_yy - I_zz) w_y w_z, tiny
            assert abs(got) < 1e-3 * largest, (axis, w)
        else:
            assert got * sign > 0.01 * largest, (axis, w)
            assert abs(got) > 1e-3


def test_yaw_reaction_magnitude(default_scene: Scene) -> None:
    """CW rotors up, CCW rotors down by the same thrust: pure yaw, rate matches Q/Izz."""
    scene = open_field(with_payload(default_scene, "none"))
    af = scene.airframe
    with Simulation(scene) as sim:
        u = sim.hover_command()
        du = 0.05
        cmd = [u + du if r > 0 else u - du for r in ROTOR_REACTION]
        sim.step(cmd, n_steps=240)
        st = sim.state()
        w_body = st.angular_velocity
        # Thrust is linear in u above idle: per-rotor delta thrust = du * T_max.
        torque = 6 * af.torque_ratio * du * af.max_rotor_thrust
        assert abs(st.position[2] - scene.start_position[2]) < 1e-3  # total thrust unchanged
    assert abs(w_body[0]) < 1e-9 and abs(w_body[1]) < 1e-9
    # Independent integration of the documented motor model and I_zz w' = Q - c w.
    alpha = 1.0 - math.exp(-scene.dt / af.motor_time_constant)
    om = [af.hover_rotor_speed()] * 6
    target = [math.sqrt(c) * af.omega_max for c in cmd]
    wz = 0.0
    for _ in range(240):
        om = [o + alpha * (t - o) for o, t in zip(om, target, strict=True)]
        q = sum(r * af.torque_ratio * af.thrust_constant * o * o
                for r, o in zip(ROTOR_REACTION, om, strict=True))
        wz += scene.dt * (q - af.drag_angular[2] * wz) / af.inertia[2]
    assert w_body[2] == pytest.approx(wz, rel=2e-3)
    # Rough figure: Q t / I, less ~3 % for the motor lag and ~3 % for angular drag.
    assert w_body[2] == pytest.approx(torque / af.inertia[2], rel=0.1)


def test_positive_pitch_is_nose_down_and_moves_forward(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"))
    with Simulation(scene) as sim:
        u = sim.hover_command()
        cmd = [u] * 6
        cmd[3] += 0.05  # REAR up: pitch positive
        sim.step(cmd, n_steps=24)
        st = sim.state()
        roll, pitch, _yaw = st.euler
        assert pitch > 0.01 and abs(roll) < 1e-4  # roll only from gyroscopic coupling
        qx, qy, qz, qw = st.quaternion
        nose_z = 2 * (qx * qz - qw * qy)  # world z of body +x
        assert nose_z < 0  # nose down
        sim.step([u] * 6, n_steps=120)
        assert sim.state().velocity[0] > 0.05  # accelerating forward (+x, east at yaw 0)


def test_positive_roll_moves_right(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"))
    with Simulation(scene) as sim:
        u = sim.hover_command()
        cmd = [u] * 6
        cmd[4] += 0.05  # LEFT_REAR and LEFT_FRONT up: roll positive
        cmd[5] += 0.05
        sim.step(cmd, n_steps=24)
        assert sim.state().euler[0] > 0.01
        sim.step([u] * 6, n_steps=120)
        assert sim.state().velocity[1] < -0.05  # toward -y: the vehicle's right


def test_start_yaw_and_euler(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"), start_yaw=0.7)
    with Simulation(scene) as sim:
        assert sim.state().euler == pytest.approx((0.0, 0.0, 0.7), abs=1e-9)
        assert sim.sensors().euler == pytest.approx((0.0, 0.0, 0.7), abs=1e-9)


def test_accelerometer_reads_specific_force(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "none"))
    with Simulation(scene) as sim:
        sim.step([sim.hover_command()] * 6, n_steps=10)
        assert sim.sensors().accelerometer == pytest.approx((0.0, 0.0, 9.80665), abs=1e-6)
    # Free fall with no thrust and no drag: the accelerometer reads zero.
    af = dataclasses.replace(scene.airframe, omega_min=0.0, drag_linear=(0.0, 0.0, 0.0),
                             drag_quadratic=(0.0, 0.0, 0.0))
    fall = dataclasses.replace(scene, airframe=af, start_position=(0.0, 0.0, 20.0))
    with Simulation(fall) as sim:
        sim.step([0.0] * 6, n_steps=48)  # rotors spin down within ~0.1 s
        sim.step([0.0] * 6, n_steps=24)
        assert sim.sensors().accelerometer == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)
