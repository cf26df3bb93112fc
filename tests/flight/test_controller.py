"""The flight controller's layers in isolation: signs, frames, mixer, manoeuvre priority."""

from __future__ import annotations

import math

import pytest
from hexafz.flight.controller import ControlConfig, FlightController, wrap
from hexafz.sim import ROTOR_AZIMUTHS_RAD, ROTOR_NAMES, ROTOR_REACTION

HOVER = 0.4


def zero(_a: float, _b: float) -> float:
    return 0.0


def const(value: float):
    return lambda _a, _b: value


def controller(priority: str = "simultaneous", **lookups) -> FlightController:
    table = {"stabX": zero, "stabY": zero, "stabZ": zero, "stab_yaw": zero, "hnav": zero}
    table.update(lookups)
    cfg = ControlConfig(HOVER, tuple(ROTOR_AZIMUTHS_RAD), tuple(ROTOR_REACTION), 1 / 60, 6,
                        priority=priority)
    return FlightController(table, cfg, (0.0, 0.0, 5.0), 0.0)


LEVEL = (0.0, 0.0, 0.0)
AT_REST = (0.0, 0.0, 9.80665)  # specific force of a vehicle held still


def commands(fc: FlightController) -> dict[str, float]:
    out = fc.tick(0.0, (0.0, 0.0, 5.0), LEVEL, AT_REST)
    return dict(zip(ROTOR_NAMES, out, strict=True))


def test_zero_outputs_give_hover_on_every_rotor() -> None:
    assert commands(controller()) == pytest.approx(dict.fromkeys(ROTOR_NAMES, HOVER))


def test_throttle_is_a_fraction_of_hover_thrust() -> None:
    cmd = commands(controller(stabZ=const(0.25)))
    assert cmd == pytest.approx(dict.fromkeys(ROTOR_NAMES, HOVER * 1.25))


def test_positive_roll_command_raises_the_left_rotors() -> None:
    cmd = commands(controller(stabX=const(0.05)))
    for name in ("LEFT_FRONT", "LEFT_REAR"):
        assert cmd[name] == pytest.approx(HOVER + 0.05 * math.sin(math.radians(60)))
    for name in ("RIGHT_FRONT", "RIGHT_REAR"):
        assert cmd[name] == pytest.approx(HOVER - 0.05 * math.sin(math.radians(60)))
    assert cmd["FRONT"] == pytest.approx(HOVER)
    assert cmd["REAR"] == pytest.approx(HOVER)


def test_positive_pitch_command_raises_the_rear_rotor_nose_down() -> None:
    cmd = commands(controller(stabY=const(0.05)))
    assert cmd["REAR"] == pytest.approx(HOVER + 0.05)
    assert cmd["FRONT"] == pytest.approx(HOVER - 0.05)


def test_positive_yaw_command_speeds_up_the_clockwise_rotors() -> None:
    cmd = commands(controller(stab_yaw=const(0.02)))
    for name, reaction in zip(ROTOR_NAMES, ROTOR_REACTION, strict=True):
        assert cmd[name] == pytest.approx(HOVER + 0.02 * reaction)
    assert cmd["FRONT"] > HOVER  # FRONT spins clockwise: its reaction yaws the body +z


def test_commands_saturate_to_the_unit_interval() -> None:
    cmd = commands(controller(stabZ=const(2.0), stabX=const(0.3)))
    assert max(cmd.values()) == 1.0
    cmd = commands(controller(stabZ=const(-1.0), stabY=const(0.2)))
    assert min(cmd.values()) == 0.0


@pytest.mark.parametrize(
    ("target", "yaw", "pitch_sign", "roll_sign"),
    [
        ((10.0, 0.0), 0.0, +1, 0),  # goal ahead (east, facing east): nose down
        ((-10.0, 0.0), 0.0, -1, 0),  # goal behind: nose up
        ((0.0, 10.0), 0.0, 0, -1),  # goal to the left (north): roll left = negative roll
        ((0.0, 10.0), math.pi / 2, +1, 0),  # facing north, goal north: nose down
    ],
)
def test_tilt_setpoint_points_at_the_goal(target: tuple[float, float], yaw: float,
                                          pitch_sign: int, roll_sign: int) -> None:
    fc = controller(hnav=lambda d, _v: 0.2 if d > 0.1 else 0.0)
    fc.set_target((target[0], target[1], 5.0), None)
    fc.tick(0.0, (0.0, 0.0, 5.0), (0.0, 0.0, yaw), AT_REST)
    for key, sign in (("pitch_setpoint", pitch_sign), ("roll_setpoint", roll_sign)):
        value = fc.s[key]
        if sign == 0:
            assert abs(value) < 1e-9
        else:
            assert math.copysign(1, value) == sign and abs(value) == pytest.approx(0.2)


def test_attitude_errors_are_measured_minus_setpoint() -> None:
    seen: list[tuple[float, float]] = []

    def stab_x(e: float, r: float) -> float:
        seen.append((e, r))
        return 0.0

    fc = controller(stabX=stab_x)
    fc.tick(0.0, (0.0, 0.0, 5.0), (0.1, 0.0, 0.0), AT_REST)
    assert seen[-1][0] == pytest.approx(0.1)


def test_sequential_priority_climbs_first_holding_position() -> None:
    fc = controller("sequential", hnav=lambda d, _v: 0.2 if d > 0.1 else 0.0)
    fc.set_target((10.0, 10.0, 8.0), (20.0, 10.0))
    fc.tick(0.0, (0.0, 0.0, 5.0), LEVEL, AT_REST)
    assert fc.phase == "climb"
    assert fc.s["pitch_setpoint"] == 0.0 and fc.s["roll_setpoint"] == 0.0  # holds position
    assert fc.yaw_setpoint == 0.0  # and heading


def test_sequential_priority_turns_to_face_then_moves() -> None:
    fc = controller("sequential", hnav=lambda d, _v: 0.2 if d > 0.1 else 0.0)
    fc.set_target((10.0, 10.0, 5.0), (20.0, 10.0))  # already at the target altitude
    fc.tick(0.0, (0.0, 0.0, 5.0), LEVEL, AT_REST)
    assert fc.phase == "turn"
    assert fc.yaw_setpoint == pytest.approx(math.atan2(10.0, 20.0))
    assert fc.s["pitch_setpoint"] == 0.0 and fc.s["roll_setpoint"] == 0.0
    for k in range(1, 7):
        fc.tick(k / 60, (0.0, 0.0, 5.0), (0.0, 0.0, fc.yaw_setpoint), AT_REST)
    assert fc.phase == "move"
    assert math.hypot(fc.s["pitch_setpoint"], fc.s["roll_setpoint"]) == pytest.approx(0.2)


def test_simultaneous_priority_moves_at_once() -> None:
    fc = controller("simultaneous", hnav=lambda d, _v: 0.2 if d > 0.1 else 0.0)
    fc.set_target((10.0, 0.0, 8.0), None)
    fc.tick(0.0, (0.0, 0.0, 5.0), LEVEL, AT_REST)
    assert fc.phase == "move" and fc.s["pitch_setpoint"] > 0


def test_vertical_speed_is_estimated_every_tick_with_its_sign() -> None:
    fc = controller()
    # GPS fixes at 10 Hz show a descent of 1 m/s; the estimate must follow with a minus sign
    for k in range(60):
        t = k / 60
        fix = 5.0 - math.floor(t * 10) / 10
        fc.tick(t, (0.0, 0.0, fix), LEVEL, AT_REST)
    assert fc.vel[2] == pytest.approx(-1.0, abs=0.15)


def test_wrap() -> None:
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
    assert wrap(0.3) == pytest.approx(0.3)


def test_each_controller_runs_at_its_own_rate() -> None:
    calls = dict.fromkeys(("stabX", "stabZ", "stab_yaw", "hnav"), 0)

    def counting(name: str, value: float):
        def lookup(_a: float, _b: float) -> float:
            calls[name] += 1
            return value
        return lookup

    table = {"stabX": counting("stabX", 0.0), "stabY": zero, "stabZ": counting("stabZ", 0.1),
             "stab_yaw": counting("stab_yaw", 0.0), "hnav": counting("hnav", 0.0)}
    cfg = ControlConfig(HOVER, tuple(ROTOR_AZIMUTHS_RAD), tuple(ROTOR_REACTION), 1 / 60, 6,
                        ticks_per_altitude=2, ticks_per_yaw=3, priority="simultaneous")
    fc = FlightController(table, cfg, (0.0, 0.0, 5.0), 0.0)
    for k in range(60):
        out = fc.tick(k / 60, (0.0, 0.0, 5.0), LEVEL, AT_REST)
        # between its runs stabZ's output is held: the collective never falls back to hover
        assert out[0] == pytest.approx(HOVER * 1.1)
    assert calls == {"stabX": 60, "stabZ": 30, "stab_yaw": 20, "hnav": 2 * 10}


def _landing_controller(start: tuple[float, float, float]) -> FlightController:
    cfg = ControlConfig(HOVER, tuple(ROTOR_AZIMUTHS_RAD), tuple(ROTOR_REACTION), 1 / 60, 6,
                        ground_z=0.2, priority="sequential")
    table = {"stabX": zero, "stabY": zero, "stabZ": lambda e, _v: max(-0.3, min(0.3, e)),
             "stab_yaw": zero, "hnav": zero}
    fc = FlightController(table, cfg, start, 0.0)
    fc.set_target((2.0, 0.0, 0.0), None)  # a landing 2 m east
    return fc


def test_sequential_landing_holds_altitude_until_over_the_spot() -> None:
    fc = _landing_controller((0.0, 0.0, 3.0))
    out = fc.tick(0.0, (0.0, 0.0, 3.0), LEVEL, AT_REST)
    assert fc.landing and not fc.descending
    assert out == pytest.approx([HOVER] * 6)
    assert fc.s["uavZ_error"] == pytest.approx(0.0)


def test_over_the_spot_the_landing_aims_below_the_ground() -> None:
    fc = _landing_controller((1.9, 0.0, 3.0))
    out = fc.tick(0.0, (1.9, 0.0, 3.0), LEVEL, AT_REST)
    assert fc.descending
    assert fc.s["uavZ_error"] == pytest.approx(0.2 - 0.5 - 3.0)
    assert out == pytest.approx([HOVER * 0.7] * 6)


@pytest.mark.parametrize(("z", "pauses"), [(3.0, True), (0.8, False)])
def test_drifting_off_pauses_the_descent_above_the_decision_height(z: float,
                                                                   pauses: bool) -> None:
    fc = _landing_controller((1.9, 0.0, z))
    fc.tick(0.0, (1.9, 0.0, z), LEVEL, AT_REST)
    assert fc.descending
    fc.tick(1 / 60, (1.3, 0.0, z), LEVEL, AT_REST)  # a gust: 0.7 m off the spot
    assert fc.descending is not pauses
    if pauses:  # waits where it is
        assert fc.s["uavZ_error"] == pytest.approx(0.0, abs=1e-6)


def test_touchdown_idles_the_motors_and_a_new_target_takes_off() -> None:
    fc = _landing_controller((2.0, 0.0, 0.21))
    out = fc.tick(0.0, (2.0, 0.0, 0.21), LEVEL, AT_REST)
    assert fc.landed and out == [0.0] * 6
    fc.set_target((2.0, 0.0, 3.0), None)
    out = fc.tick(1 / 60, (2.0, 0.0, 0.21), LEVEL, AT_REST)
    assert not fc.landed and min(out) > HOVER
