"""Starting on the ground: the vehicle rests on its landing gear, an elastic payload lies
slack below it; hover commands lift off and pick the payload up without flinging it."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hexafz.sim import Scene, Simulation
from simhelp import open_field, with_payload


def _ground_scene(default_scene: Scene, model: str = "elastic", z: float = 0.0) -> Scene:
    return open_field(with_payload(default_scene, model), start_position=(1.0, -2.0, z))


def _moved(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    return math.dist(a, b)


@pytest.mark.parametrize("model", ["elastic", "none"])
def test_ground_start_rests_on_the_gear_at_zero_command(default_scene: Scene,
                                                        model: str) -> None:
    scene = _ground_scene(default_scene, model)
    af = scene.airframe
    assert scene.starts_on_ground
    assert scene.initial_position == (1.0, -2.0, af.rest_height)
    with Simulation(scene) as sim:
        st0 = sim.state()
        assert st0.position == pytest.approx((1.0, -2.0, af.rest_height), abs=1e-12)
        assert st0.on_ground
        assert st0.rotor_speeds == (af.omega_min,) * 6  # idle, as command 0 gives
        worst = worst_payload = 0.0
        for _ in range(50):  # 5 s in 0.1 s ticks
            assert sim.step([0.0] * 6, n_steps=24) is None
            st = sim.state()
            assert st.on_ground
            worst = max(worst, _moved(st.position, st0.position))
            if st.payload_position is not None and st0.payload_position is not None:
                worst_payload = max(worst_payload,
                                    _moved(st.payload_position, st0.payload_position))
        assert worst < 3e-3  # nothing moves: a few tenths of a millimetre of settling
        assert worst_payload < 3e-3
        assert max(abs(a) for a in sim.state().euler[:2]) < 1e-3


def test_elastic_payload_lies_slack_below_the_hub(default_scene: Scene) -> None:
    scene = _ground_scene(default_scene)
    pl, af = scene.payload, scene.airframe
    attach_z = af.rest_height + pl.attach_point[2]  # 0.12 m: room for the 0.1 m sphere
    with Simulation(scene) as sim:
        for seconds in (0.0, 2.0):
            sim.step([0.0] * 6, n_steps=round(seconds * scene.physics_rate))
            st = sim.state()
            assert st.payload_position is not None
            assert st.payload_position == pytest.approx((1.0, -2.0, pl.radius), abs=2e-3)
            assert st.cable_length == pytest.approx(attach_z - pl.radius, abs=2e-3)
            assert st.cable_length is not None and st.cable_length < 0.1 * pl.cable_length
            assert st.cable_slack is True
            assert st.cable_tension == 0.0
            # the line attach point -> payload points straight down: 0, not 180 degrees
            assert st.swing_angle is not None and st.swing_angle < math.radians(1.0)
        assert sim.fault is None


def test_lift_off_and_payload_pick_up(default_scene: Scene) -> None:
    """Hover command (vehicle plus payload) with the payload on the ground leaves
    0.3 kg * g of excess thrust: the vehicle climbs about 0.93 m on a slack cable, then
    picks the payload up. The payload lies right below the attach point and the thrust is
    symmetric, so the pick-up pulls straight up: the swing must stay under 2 degrees
    (the flight metrics' "settled" threshold). The jerk is that of a spring-damper struck
    at the relative speed v: peak tension at most v (sqrt(k m_eff) + c)."""
    scene = _ground_scene(default_scene)
    pl, af, g = scene.payload, scene.airframe, scene.gravity
    m_eff = pl.mass * af.mass / (pl.mass + af.mass)
    with Simulation(scene) as sim:
        u = sim.hover_command()
        lifted_off = taut_at = payload_up = None
        taut_speed = taut_height = taut_vz = peak = prev_vz = prev_pvz = 0.0
        swings: list[float] = []
        for _ in range(240 * 4):
            assert sim.step([u] * 6) is None
            st = sim.state()
            assert st.payload_position is not None and st.payload_velocity is not None
            assert st.swing_angle is not None and st.cable_tension is not None
            if lifted_off is None and not st.on_ground:
                lifted_off = st.time
            if taut_at is None and st.cable_slack is False:
                # speeds of the step before: this one already felt the cable's pull
                taut_at, taut_height, taut_vz = st.time, st.position[2], prev_vz
                taut_speed = prev_vz - prev_pvz
            if taut_at is None:  # slack: the payload must lie still (no pop out of the ground)
                assert _moved(st.payload_position, (1.0, -2.0, pl.radius)) < 2e-3
            else:
                swings.append(st.swing_angle)
                peak = max(peak, st.cable_tension)
            if payload_up is None and st.payload_position[2] > pl.radius + 0.05:
                payload_up = st.time
            prev_vz, prev_pvz = st.velocity[2], st.payload_velocity[2]
        final = sim.state()
    assert lifted_off is not None and lifted_off < 0.3  # motors spin up from idle first
    assert taut_at is not None and payload_up is not None
    assert lifted_off < taut_at < payload_up < taut_at + 0.2
    # slack until the hub has climbed the cable's slack length; the climb runs on the
    # excess thrust a = m_p g / m_v alone (the payload's weight is not carried), so
    # v^2 = 2 a h less some drag (about 10 % at 1.5 m/s)
    slack_length = pl.cable_length - (af.rest_height + pl.attach_point[2] - pl.radius)
    assert taut_height - af.rest_height == pytest.approx(slack_length, abs=0.02)
    free = 2.0 * (pl.mass * g / af.mass) * slack_length
    assert 0.8 * free < taut_vz**2 < free
    assert abs(taut_speed - taut_vz) < 1e-3  # the payload was at rest until then
    assert max(swings) < math.radians(2.0)
    assert peak <= taut_speed * (math.sqrt(pl.stiffness * m_eff) + pl.damping)
    assert peak > 2.0 * pl.mass * g  # it is a real jerk, not a gentle take-up
    assert final.position[2] > 3.0 and final.payload_position is not None
    assert final.position[2] - final.payload_position[2] == pytest.approx(
        pl.cable_length - pl.attach_point[2], abs=0.05)  # hanging on a taut cable


def test_landing_lays_the_payload_down_slack(default_scene: Scene) -> None:
    scene = open_field(with_payload(default_scene, "elastic"), start_position=(0, 0, 2.0))
    af, pl = scene.airframe, scene.payload
    with Simulation(scene) as sim:
        u = sim.hover_command() * 0.97  # sink slowly; the payload touches down first
        for _ in range(240 * 10):
            assert sim.step([u] * 6) is None
            st = sim.state()
            assert st.payload_position is not None
            if st.payload_position[2] < pl.radius + 1e-3:  # then the vehicle alone sinks
                u = af.hover_command(0.0, scene.gravity) * 0.97
            if st.on_ground:
                break
        sim.step([0.0] * 6, n_steps=240)
        st = sim.state()
    assert sim.fault is None and st.on_ground
    assert st.position[2] == pytest.approx(scene.airframe.rest_height, abs=3e-3)
    assert st.payload_position is not None
    assert st.payload_position[2] == pytest.approx(scene.payload.radius, abs=3e-3)
    assert st.cable_slack is True
    assert st.swing_angle is not None and st.swing_angle < math.radians(5.0)


def test_low_air_start_leaves_the_payload_on_the_ground(default_scene: Scene) -> None:
    """Between rest height and hanging clearance: the vehicle starts in the air, the
    payload on the ground below, the rotors at the vehicle's own hover speed."""
    scene = _ground_scene(default_scene, z=0.6)
    assert not scene.starts_on_ground and scene.initial_position == (1.0, -2.0, 0.6)
    af = scene.airframe
    with Simulation(scene) as sim:
        st = sim.state()
        assert not st.on_ground and st.cable_slack is True
        assert st.payload_position is not None
        assert st.payload_position[2] == pytest.approx(scene.payload.radius, abs=1e-9)
        assert st.rotor_speeds[0] == pytest.approx(af.hover_rotor_speed(0.0, scene.gravity))
        u = af.hover_command(0.0, scene.gravity)  # the vehicle alone
        worst = 0.0
        for _ in range(20):
            assert sim.step([u] * 6, n_steps=24) is None
            worst = max(worst, abs(sim.state().position[2] - 0.6))
    assert worst < 0.01


def test_start_below_rest_height_means_on_the_ground(default_scene: Scene) -> None:
    rest = default_scene.airframe.rest_height
    for z in (-0.5, 0.0, rest):
        scene = _ground_scene(default_scene, z=z)
        assert scene.starts_on_ground
        assert scene.initial_position == (1.0, -2.0, rest)
    assert not _ground_scene(default_scene, z=rest + 1e-6).starts_on_ground
    # without a ground there is nothing to rest on: the start is where it says
    world = dataclasses.replace(default_scene.world, ground=False)
    scene = dataclasses.replace(_ground_scene(default_scene, z=0.0), world=world)
    assert not scene.starts_on_ground and scene.initial_position == (1.0, -2.0, 0.0)


def test_rigid_rod_must_hang_clear(default_scene: Scene) -> None:
    """The scene-file form of this refusal: test_sim_scene_errors."""
    pl = default_scene.payload
    lowest = pl.cable_length + pl.radius - pl.attach_point[2]  # 1.13 m
    for z in (0.0, 1.0):
        with pytest.raises(ValueError, match="rigid payload cannot start"):
            Simulation(_ground_scene(default_scene, "rigid", z=z))
    with Simulation(_ground_scene(default_scene, "rigid", z=lowest + 0.01)) as sim:
        st = sim.state()
        assert st.payload_position is not None and st.payload_position[2] > pl.radius


def test_payload_on_the_ground_does_not_roll_away_in_the_wind(default_scene: Scene) -> None:
    # wind drag on a 0.1 m sphere is far below ground friction: a bag or box stays put
    scene = dataclasses.replace(_ground_scene(default_scene),
                                wind=dataclasses.replace(default_scene.wind, steady=(8.0, 0, 0)))
    with Simulation(scene) as sim:
        start = sim.state().payload_position
        sim.step([0.0] * 6, n_steps=round(5.0 * scene.physics_rate))
        end = sim.state().payload_position
    assert start is not None and end is not None
    assert _moved(start, end) < 0.01
