"""Hover: the computed hover command holds altitude, payload included."""

from __future__ import annotations

import pytest
from hexafz.sim import Airframe, Scene, Simulation
from simhelp import open_field, with_payload


def test_hover_command_figure(default_scene: Scene) -> None:
    af = Airframe()
    t_max = 1.11e-5 * 950.0**2
    expected = (2.1 + 0.3) * 9.80665 / (6 * t_max)
    assert default_scene.hover_command() == pytest.approx(expected, rel=1e-12)
    assert default_scene.hover_command() == pytest.approx(0.3916, abs=1e-4)
    assert af.hover_command() == pytest.approx(2.1 * 9.80665 / (6 * t_max))
    assert af.max_rotor_thrust == pytest.approx(10.0178, abs=1e-3)


@pytest.mark.parametrize("model", ["rigid", "elastic", "none"])
def test_hover_holds_altitude_10s(default_scene: Scene, model: str) -> None:
    scene = open_field(with_payload(default_scene, model))
    with Simulation(scene, seed=3) as sim:
        u = sim.hover_command()
        z0 = sim.state().position[2]
        worst = 0.0
        for _ in range(100):  # 10 s in 0.1 s ticks
            assert sim.step([u] * 6, n_steps=24) is None
            worst = max(worst, abs(sim.state().position[2] - z0))
        st = sim.state()
        assert st.time == pytest.approx(10.0)
        assert worst < 0.01
        if model != "none":
            assert st.cable_tension == pytest.approx(0.3 * 9.80665, rel=1e-3)
            assert st.cable_slack is False
            assert st.swing_angle is not None and st.swing_angle < 1e-6
