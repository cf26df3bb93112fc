"""Simulator speed: headless physics steps per second with the payload and all per-step
work (motor lag, rotor forces and torques, drag, gusty wind, tether, fault checks, sensor
sampling), plus one state and sensor read per controller tick, as a flight would do.

Run: .venv/bin/python bench/bench_sim.py
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hexafz.sim import (
    ROTOR_AZIMUTHS_RAD,
    ROTOR_REACTION,
    Scene,
    SensorSpec,
    Simulation,
    VehicleState,
    Wind,
    load_scene,
)

TARGET = 40_000.0  # steps/s, about 170x real time at 240 Hz
SCENE = Path(__file__).resolve().parents[1] / "scenes" / "worlds" / "default.yaml"


def bench_scene(model: str) -> Scene:
    base = load_scene(SCENE)
    sensors = dataclasses.replace(
        base.sensors,
        gps=SensorSpec(rate=10.0, noise_std=0.3),
        euler=SensorSpec(rate=100.0, noise_std=0.005),
        accelerometer=SensorSpec(rate=240.0, noise_std=0.05),
    )
    return dataclasses.replace(
        base,
        payload=dataclasses.replace(base.payload, model=model),
        wind=Wind(steady=(1.0, 0.5, 0.0), gust_std=(0.5, 0.5, 0.2), gust_time_constant=2.0),
        sensors=sensors,
        start_position=(0.0, 0.0, 10.0),
    )


class HoldController:
    """A small PD position-hold controller (benchmark only: keeps the vehicle flying so
    the figures are those of flight, not of a crashed vehicle on the ground)."""

    def __init__(self, scene: Scene) -> None:
        af = scene.airframe
        self.g = scene.gravity
        self.mass = af.mass + scene.payload.carried_mass
        self.inertia = af.inertia
        self.t_max = af.max_rotor_thrust
        self.target = scene.start_position
        self.rx = [af.arm_length * math.cos(a) for a in ROTOR_AZIMUTHS_RAD]
        self.ry = [af.arm_length * math.sin(a) for a in ROTOR_AZIMUTHS_RAD]
        self.rq = [r * af.torque_ratio for r in ROTOR_REACTION]
        self.sx = sum(x * x for x in self.rx)
        self.sy = sum(y * y for y in self.ry)
        self.sq = sum(q * q for q in self.rq)

    def __call__(self, st: VehicleState) -> list[float]:
        (x, y, z), (vx, vy, vz) = st.position, st.velocity
        roll, pitch, yaw = st.euler
        p, q, r = st.angular_velocity
        tx, ty, tz = self.target
        ax = 0.6 * (tx - x) - 1.2 * vx
        ay = 0.6 * (ty - y) - 1.2 * vy
        pitch_d = max(-0.3, min(0.3, ax / self.g))  # positive pitch: nose down, go +x
        roll_d = max(-0.3, min(0.3, -ay / self.g))  # positive roll: go -y
        ix, iy, iz = self.inertia
        mx = ix * (25.0 * (roll_d - roll) - 7.0 * p)
        my = iy * (25.0 * (pitch_d - pitch) - 7.0 * q)
        mz = iz * (4.0 * (0.0 - yaw) - 3.0 * r)
        thrust = self.mass * (self.g + 2.0 * (tz - z) - 2.5 * vz) / max(
            0.5, math.cos(roll) * math.cos(pitch))
        return [(thrust / 6.0 + mx * yi / self.sy - my * xi / self.sx + mz * qi / self.sq)
                / self.t_max for xi, yi, qi in zip(self.rx, self.ry, self.rq, strict=True)]


def measure(model: str, n_steps: int, seconds: float = 60.0) -> tuple[float, int]:
    """Physics steps per second over ``seconds`` of simulated flight, with a position-hold
    controller reading the true state and the sensors at every tick. Only simulator time
    counts (step, state, sensors), not the controller's.
    Should the vehicle still fault, a fresh simulation continues (its set-up untimed);
    only physics steps actually taken count. Returns (steps/s, faults)."""
    scene = bench_scene(model)
    control = HoldController(scene)
    total = round(seconds * scene.physics_rate)
    done, elapsed, faults = 0, 0.0, 0
    while done < total:
        with Simulation(scene, seed=faults + 1) as sim:
            ticks = (total - done + n_steps - 1) // n_steps
            clock = time.perf_counter
            for _ in range(ticks):
                t0 = clock()
                sim.sensors()
                st = sim.state()
                t1 = clock()
                cmd = control(st)  # the benchmark's controller: not simulator time
                t2 = clock()
                fault = sim.step(cmd, n_steps)
                elapsed += (t1 - t0) + (clock() - t2)
                if fault is not None:
                    faults += 1
                    break
            done += sim.steps
    return done / elapsed, faults


def pybullet_floor(model: str, steps: int = 20000) -> float:
    """Steps/s of the PyBullet calls alone that one physics step needs (step, state reads,
    force and torque applications) with no Python work: the ceiling for this machine."""
    import pybullet as p

    with Simulation(bench_scene(model), seed=1) as sim:
        cid, veh, pay = sim.client_id, sim._veh, sim._pay  # benchmark only: private ids
        pos = sim.state().position
        weight = (0.0, 0.0, (sim.scene.airframe.mass + sim.scene.payload.carried_mass)
                  * sim.scene.gravity)  # hover, so the figure is not of a grounded vehicle
        rigid = model == "rigid"
        t0 = time.perf_counter()
        for _ in range(steps):
            p.applyExternalForce(veh, -1, weight, pos, p.WORLD_FRAME, cid)
            p.applyExternalTorque(veh, -1, (0.0, 0.0, 0.0), p.WORLD_FRAME, cid)
            if rigid:
                p.applyExternalForce(veh, 0, (0.0, 0.0, 0.0), pos, p.WORLD_FRAME, cid)
            elif pay >= 0:  # the elastic cable's pull holding the payload up
                p.applyExternalForce(pay, -1, (0.0, 0.0, sim.scene.payload.mass
                                               * sim.scene.gravity), pos, p.WORLD_FRAME, cid)
            p.stepSimulation(cid)
            p.getBasePositionAndOrientation(veh, cid)
            p.getBaseVelocity(veh, cid)
            if rigid:
                p.getLinkState(veh, 0, 1, 1, cid)
            elif pay >= 0:
                p.getBasePositionAndOrientation(pay, cid)
                p.getBaseVelocity(pay, cid)
        return steps / (time.perf_counter() - t0)


def main() -> int:
    rate = load_scene(SCENE).physics_rate
    print(f"physics {rate:g} Hz, DIRECT, default world (10 obstacles), gusty wind, "
          "noisy rated sensors")
    print(f"{'payload':<8} {'ctrl Hz':>8} {'n_steps':>8} {'steps/s':>10} {'x realtime':>11} {'faults':>7}")
    best = 0.0
    for model in ("rigid", "elastic", "none"):
        for n in (24, 4, 1):
            runs = [measure(model, n) for _ in range(3)]
            sps = max(r[0] for r in runs)  # best of three: least disturbed by the machine
            faults = sum(r[1] for r in runs)
            if model != "none" and n == 24:
                best = max(best, sps)
            print(f"{model:<8} {rate / n:>8.0f} {n:>8d} {sps:>10.0f} {sps / rate:>11.0f}"
                  f" {faults:>7d}")
    for model in ("rigid", "elastic", "none"):
        print(f"PyBullet calls alone ({model}, hovering, no Python work): "
              f"{pybullet_floor(model):.0f} steps/s")
    print(f"target {TARGET:.0f} steps/s with payload: "
          f"{'met' if best >= TARGET else 'NOT met'} (best {best:.0f} at 10 Hz control)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
