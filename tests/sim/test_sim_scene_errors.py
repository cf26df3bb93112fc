"""Scene files: the shipped ones load; every bad one gets a one-line message with key+line."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hexafz.sim import load_airframe, load_scene, scene_from_mapping
from hexafz.yamlio import ConfigError, Section, load_yaml, parse_yaml
from simhelp import DEFAULT_SCENE, REPO


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _error(tmp_path: Path, text: str) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_scene(_write(tmp_path, text))
    return info.value


def test_shipped_files_load() -> None:
    scene = load_scene(DEFAULT_SCENE)
    af = load_airframe(REPO / "scenes" / "vehicles" / "f550.yaml")
    assert scene.airframe == af
    assert af.mass == 2.1 and af.arm_length == 0.275 and af.inertia == (0.025, 0.025, 0.047)
    assert af.thrust_constant == 1.11e-5 and af.torque_ratio == 0.0145
    assert (af.omega_min, af.omega_max, af.motor_time_constant) == (95.0, 950.0, 0.03)
    assert (af.gear_height, af.gear_radius, af.rest_height) == (0.20, 0.15, 0.20)
    assert scene.payload.model == "rigid" and scene.payload.mass == 0.3
    assert len(scene.world.obstacles) == 10
    assert {o.type for o in scene.world.obstacles} == {"tree", "box"}
    assert all(abs(c) <= 30 for o in scene.world.obstacles for c in o.position)
    assert scene.wind.steady == (0.0, 0.0, 0.0)
    assert scene.physics_rate == 240.0
    assert scene.limits.max_tilt == pytest.approx(math.radians(80), abs=1e-3)


def test_minimal_scene_defaults(tmp_path: Path) -> None:
    scene = load_scene(_write(tmp_path, "physics_rate: 480\n"))
    assert scene.physics_rate == 480.0 and scene.payload.model == "none"
    assert scene.airframe.name == "f550"


def test_vehicle_by_relative_path_and_inline(tmp_path: Path) -> None:
    (tmp_path / "heavy.yaml").write_text("name: heavy\nmass: 3.0\n", encoding="utf-8")
    scene = load_scene(_write(tmp_path, "vehicle: ./heavy.yaml\n"))
    assert scene.airframe.mass == 3.0 and scene.airframe.name == "heavy"
    scene = load_scene(_write(tmp_path, "vehicle: {name: x, mass: 1.5}\n"))
    assert scene.airframe.mass == 1.5


def test_unknown_key_with_suggestion(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  model: rigid\n  mas: 0.3\n")
    assert err.key == "payload.mas" and err.line == 3
    assert "did you mean 'mass'" in err.message
    assert str(err) == f"{tmp_path / 'scene.yaml'}:3: payload.mas: unknown key " \
                       "(did you mean 'mass'?)"


def test_unknown_top_level_key(tmp_path: Path) -> None:
    err = _error(tmp_path, "physics_rate: 240\nwnd: {steady: [1, 0, 0]}\n")
    assert err.key == "wnd" and err.line == 2 and "did you mean 'wind'" in err.message


def test_wrong_type(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  model: rigid\n  cable_length: long\n")
    assert (err.key, err.line) == ("payload.cable_length", 3)
    assert "expected a number" in err.message and "'long'" in err.message


def test_boolean_is_not_a_number(tmp_path: Path) -> None:
    err = _error(tmp_path, "gravity: true\n")
    assert (err.key, err.line) == ("gravity", 1) and "expected a number" in err.message


def test_out_of_range(tmp_path: Path) -> None:
    err = _error(tmp_path, "# comment\npayload:\n  model: elastic\n  cable_length: -1\n")
    assert (err.key, err.line) == ("payload.cable_length", 4)
    assert err.message == "must be > 0, got -1"


def test_bad_choice(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  model: rigd\n")
    assert (err.key, err.line) == ("payload.model", 2)
    assert "did you mean 'rigid'" in err.message


def test_error_inside_a_list(tmp_path: Path) -> None:
    text = ("world:\n  obstacles:\n    - {type: tree, position: [1, 2]}\n"
            "    - type: box\n      position: [3, 4]\n      size: [1, 1]\n")
    err = _error(tmp_path, text)
    assert (err.key, err.line) == ("world.obstacles[1].size", 6)
    assert "expected 3 numbers" in err.message


def test_missing_required_key(tmp_path: Path) -> None:
    err = _error(tmp_path, "world:\n  obstacles:\n    - {type: tree}\n")
    assert err.key == "world.obstacles[0]" and err.line == 3
    assert "missing required key 'position'" in err.message


def test_error_in_vehicle_file_names_that_file(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("mass: 2\nomega_max: 0\n", encoding="utf-8")
    err = _error(tmp_path, "vehicle: bad.yaml\n")
    assert err.source is not None and err.source.endswith("bad.yaml")
    assert (err.key, err.line) == ("omega_max", 2)


def test_unknown_vehicle_name(tmp_path: Path) -> None:
    err = _error(tmp_path, "vehicle: f5500\n")
    assert (err.key, err.line) == ("vehicle", 1) and "known: f550" in err.message


def test_payload_too_heavy_to_hover(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  model: rigid\n  mass: 5.0\n")
    assert (err.key, err.line) == ("payload.mass", 3) and "cannot hover" in err.message


def test_landing_gear_keys(tmp_path: Path) -> None:
    err = _error(tmp_path, "vehicle:\n  height: 0.1\n  gear_height: 0.04\n")
    assert (err.key, err.line) == ("vehicle.gear_height", 3)
    assert "must exceed half the disc height (0.05)" in err.message
    err = _error(tmp_path, "vehicle:\n  radius: 0.4\n  gear_radius: 0.5\n")
    assert (err.key, err.line) == ("vehicle.gear_radius", 3)
    assert "must be < radius (0.4)" in err.message


def test_rigid_payload_on_the_ground(tmp_path: Path) -> None:
    err = _error(tmp_path, "start:\n  position: [0, 0, 0]\npayload: {model: rigid}\n")
    assert (err.key, err.line) == ("start.position", 2)
    assert err.message == ("a rigid payload cannot start on the ground: its rod cannot lie "
                           "slack (start at z >= 1.13 or use payload.model: elastic)")
    scene = load_scene(_write(tmp_path, "start:\n  position: [0, 0, 0]\n"
                                        "payload: {model: elastic}\n"))
    assert scene.starts_on_ground


def test_start_outside_bounds(tmp_path: Path) -> None:
    err = _error(tmp_path, "start: {position: [0, 0, 100]}\n")
    assert err.key == "start.position" and "outside world.bounds" in err.message


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as info:
        load_scene(tmp_path / "nope.yaml")
    assert str(info.value) == f"{tmp_path / 'nope.yaml'}: file not found"
    assert info.value.line is None


def test_yaml_syntax_error(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  model: rigid\n  mass: [0.3\n")
    assert err.line is not None and err.line >= 3 and "YAML syntax error" in err.message


def test_duplicate_key(tmp_path: Path) -> None:
    err = _error(tmp_path, "payload:\n  mass: 0.3\n  mass: 0.4\n")
    assert (err.key, err.line, err.message) == ("payload.mass", 3, "duplicate key")


def test_top_level_not_a_mapping(tmp_path: Path) -> None:
    err = _error(tmp_path, "- 1\n- 2\n")
    assert "expected a mapping at top level" in err.message


def test_scene_from_mapping_without_lines() -> None:
    with pytest.raises(ConfigError) as info:
        scene_from_mapping({"limits": {"max_tilt": 7}}, source="mission.yaml")
    assert str(info.value) == "mission.yaml: limits.max_tilt: must be <= 3.14159, got 7"


def test_yamlio_lines_and_sections() -> None:
    doc = parse_yaml("a:\n  b: 1\n  c:\n    - x: 2\n    - y: 3\n", "t.yaml")
    assert doc.lines == {"": 1, "a": 1, "a.b": 2, "a.c": 3, "a.c[0]": 4, "a.c[0].x": 4,
                         "a.c[1]": 5, "a.c[1].y": 5}
    root = Section.root(doc)
    a = root.section("a")
    assert a.integer("b") == 1
    items = a.sections("c")
    assert items[1].number("y", minimum=0.0) == 3.0
    with pytest.raises(ConfigError, match=r"t.yaml:4: a.c\[0\].x: must be >= 5, got 2"):
        items[0].number("x", minimum=5.0)
    assert load_yaml(DEFAULT_SCENE).lines["world.obstacles[0]"] > 1
