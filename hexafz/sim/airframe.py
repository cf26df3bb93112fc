"""Airframe data: one block holds every physical figure of the vehicle.

Rotor model (per rotor i, command ``u_i`` = fraction of maximum thrust, clipped to [0, 1])::

    omega_cmd = clip(sqrt(u) * omega_max, omega_min, omega_max)      rad/s
    omega    += (1 - exp(-dt / tau)) * (omega_cmd - omega)           exact first-order lag
    T         = k * omega**2                                         N, along body +z
    Q         = reaction_sign * torque_ratio * T                     N m, about body z

so ``u = 1`` gives ``T_max = k * omega_max**2`` and, above idle, ``T = u * T_max``.

Landing gear: four feet (small spheres) ``gear_height`` below the hub (the body origin,
which is the centre of mass), at ``gear_radius`` from the hub axis at azimuths 45, 135,
225 and 315 degrees. On flat ground the hub rests at ``rest_height`` = ``gear_height``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hexafz.yamlio import Document, Section, load_yaml

__all__ = ["Airframe", "airframe_from_section", "load_airframe"]

STANDARD_GRAVITY = 9.80665


@dataclass(frozen=True)
class Airframe:
    """A "+" hexacopter airframe. SI units; inertia is the body-frame diagonal (kg m^2)."""

    name: str = "f550"
    mass: float = 2.1
    arm_length: float = 0.275
    inertia: tuple[float, float, float] = (0.025, 0.025, 0.047)
    thrust_constant: float = 1.11e-5  # N / (rad/s)^2
    torque_ratio: float = 0.0145  # m: yaw reaction torque / thrust
    omega_min: float = 95.0  # rad/s, idle
    omega_max: float = 950.0  # rad/s
    motor_time_constant: float = 0.03  # s
    drag_linear: tuple[float, float, float] = (0.3, 0.3, 0.1)  # N/(m/s), body axes
    drag_quadratic: tuple[float, float, float] = (0.03, 0.03, 0.06)  # N/(m/s)^2, body axes
    drag_angular: tuple[float, float, float] = (0.002, 0.002, 0.003)  # N m/(rad/s)
    radius: float = 0.40  # m, collision disc: arm plus propeller radius
    height: float = 0.10  # m, collision disc thickness
    gear_height: float = 0.20  # m, hub (centre of mass) down to the bottom of the feet
    gear_radius: float = 0.15  # m, feet from the hub axis (horizontal)

    @property
    def rest_height(self) -> float:
        """Height of the hub above flat ground when the vehicle rests on its gear (m)."""
        return self.gear_height

    @property
    def max_rotor_thrust(self) -> float:
        return self.thrust_constant * self.omega_max**2

    @property
    def max_total_thrust(self) -> float:
        return 6.0 * self.max_rotor_thrust

    def hover_command(self, extra_mass: float = 0.0, g: float = STANDARD_GRAVITY) -> float:
        """Command u (same on all six rotors) whose thrust balances the weight of
        the vehicle plus ``extra_mass`` (e.g. a payload). May exceed 1 if infeasible."""
        return (self.mass + extra_mass) * g / self.max_total_thrust

    def hover_rotor_speed(self, extra_mass: float = 0.0, g: float = STANDARD_GRAVITY) -> float:
        u = min(max(self.hover_command(extra_mass, g), 0.0), 1.0)
        return min(max(math.sqrt(u) * self.omega_max, self.omega_min), self.omega_max)


def airframe_from_section(sec: Section) -> Airframe:
    """Build an Airframe from a YAML mapping (unknown keys are errors)."""
    d = Airframe()
    arm = sec.positive("arm_length", d.arm_length)
    af = Airframe(
        name=sec.string("name", d.name),
        mass=sec.positive("mass", d.mass),
        arm_length=arm,
        inertia=_vec3(sec.vector("inertia", 3, d.inertia, minimum=0.0, exclusive_minimum=True)),
        thrust_constant=sec.positive("thrust_constant", d.thrust_constant),
        torque_ratio=sec.number("torque_ratio", d.torque_ratio, minimum=0.0, maximum=1.0),
        omega_min=sec.number("omega_min", d.omega_min, minimum=0.0),
        omega_max=sec.positive("omega_max", d.omega_max),
        motor_time_constant=sec.positive("motor_time_constant", d.motor_time_constant),
        drag_linear=_vec3(sec.vector("drag_linear", 3, d.drag_linear, minimum=0.0,
                                     allow_scalar=True)),
        drag_quadratic=_vec3(sec.vector("drag_quadratic", 3, d.drag_quadratic, minimum=0.0,
                                        allow_scalar=True)),
        drag_angular=_vec3(sec.vector("drag_angular", 3, d.drag_angular, minimum=0.0,
                                      allow_scalar=True)),
        radius=sec.number("radius", arm + 0.125, minimum=arm),
        height=sec.positive("height", d.height),
        gear_height=sec.positive("gear_height", d.gear_height),
        gear_radius=sec.positive("gear_radius", d.gear_radius),
    )
    if af.gear_height <= 0.5 * af.height:
        raise sec.error("gear_height", f"must exceed half the disc height "
                                       f"({0.5 * af.height:g}), got {af.gear_height:g}")
    if af.gear_radius >= af.radius:
        raise sec.error("gear_radius", f"must be < radius ({af.radius:g}), "
                                       f"got {af.gear_radius:g}")
    if af.omega_min >= af.omega_max:
        raise sec.error("omega_min", f"must be < omega_max ({af.omega_max:g}), "
                                     f"got {af.omega_min:g}")
    sec.done()
    return af


def _vec3(v: tuple[float, ...]) -> tuple[float, float, float]:
    return (v[0], v[1], v[2])


def load_airframe(path: str | Path) -> Airframe:
    """Load a vehicle file such as ``scenes/vehicles/f550.yaml``."""
    doc: Document = load_yaml(path)
    return airframe_from_section(Section.root(doc))
