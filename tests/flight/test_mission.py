"""Malformed missions: one clear line naming file, line and key; exit 2; nothing written."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from hexafz.cli import main
from hexafz.flight.mission import DEFAULT_MISSION, load_mission

REPO = Path(__file__).resolve().parents[2]
MISSIONS = REPO / "scenes" / "missions"

GOOD = """\
name: t
start: [0, 0, 0]
waypoints:
  - position: [0, 0, 2]
"""

BAD = [
    # (mission text, expected line, expected fragment of the message)
    ("name: t\nwaypoints:\n  - position: [0, 0]\n", 3, "waypoints[0].position: expected 3 numbers"),
    ("name: t\nwaypoint:\n  - position: [0, 0, 1]\n", 2, "waypoint: unknown key (did you mean 'waypoints'?)"),
    ("name: t\n", None, "missing required key 'waypoints'"),
    ("name: t\nwaypoints: []\n", 2, "a mission needs at least one waypoint"),
    ("name: t\npayload: {mass: 0.3, model: rope}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "payload.model: 'rope' is not one of rigid, elastic, none"),
    ("name: t\npayload: {mass: -1}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "payload.mass: must be > 0"),
    ("name: t\npayload: {mass: 4.9}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "cannot fly this payload"),
    ("name: t\nwaypoints:\n  - position: [0, 0, 1]\n    tolerance: -0.5\n", 4,
     "waypoints[0].tolerance: must be >= 0.05"),
    ("name: t\nwaypoints:\n  - position: [0, 0, 1]\n    timeout: fast\n", 4,
     "waypoints[0].timeout: expected a number, got a string 'fast'"),
    ("name: t\nwaypoints:\n  - position: [500, 0, 1]\n", 3, "x = 500 is outside the world"),
    ("name: t\nwaypoints:\n  - {position: [0, 0, 1], move: [1, 0, 0]}\n", 3, "not both"),
    ("name: t\nrates: {attitude: 70}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "rates.attitude: 70 Hz does not divide the physics rate 240 Hz"),
    ("name: t\nrates: {attitude: 60, altitude: 25}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "rates.altitude: 25 Hz does not divide the attitude rate 60 Hz"),
    ("name: t\nrates: {attitude: 60, yaw: 120}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "rates.yaw: 120 Hz does not divide the attitude rate 60 Hz"),
    ("name: t\nwind: {speed: 2, direction: 90, gusts: 1}\nwaypoints:\n  - position: [0, 0, 1]\n",
     2, "wind.gusts: unknown key (did you mean 'gust'?)"),
    ("name: t\npriority: fastest\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "priority: 'fastest' is not one of sequential, simultaneous"),
    ("name: t\nwaypoints:\n  - position: [0, 0, 1]\n  bad: [\n", None, "YAML"),
    ("- just\n- a list\n", 1, "expected a mapping at top level"),
    ("name: t\nx: &a [*a]\nwaypoints:\n  - position: [0, 0, 1]\n", 2, "recursive anchor"),
    ("name: t\nsensors: {gps: {noise: 0.1}}\nwaypoints:\n  - position: [0, 0, 1]\n", 2,
     "sensors.gps.noise: unknown key"),
    ("name: t\nstart: [0, 0, 0]\npayload: {mass: 0.3, model: rigid}\nwaypoints:\n"
     "  - position: [0, 0, 1]\n", 2, "start: a rigid payload"),
]


@pytest.mark.parametrize(("text", "line", "fragment"), BAD)
def test_bad_mission_is_one_line_exit_2_and_writes_nothing(tmp_path: Path, text: str,
                                                            line: int | None,
                                                            fragment: str) -> None:
    mission = tmp_path / "m.yaml"
    mission.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["fly", str(mission), "--out", str(out), "--quiet"])
    assert result.exit_code == 2, result.output
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"hexafz: error: {mission}"), lines[0]
    if line is not None:
        assert f"{mission}:{line}:" in lines[0], lines[0]
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in result.output
    assert not out.exists()


def test_missing_mission_file(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["fly", str(tmp_path / "nope.yaml"), "--quiet"])
    assert result.exit_code == 2
    assert "nope.yaml" in result.stderr and "Traceback" not in result.output


def test_out_dir_that_holds_files_is_refused(tmp_path: Path) -> None:
    mission = tmp_path / "m.yaml"
    mission.write_text(GOOD, encoding="utf-8")
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("x", encoding="utf-8")
    result = CliRunner().invoke(main, ["fly", str(mission), "--out", str(out), "--quiet"])
    assert result.exit_code == 2 and "not empty" in result.stderr
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]


def test_exponent_numbers_without_a_dot_are_numbers(tmp_path: Path) -> None:
    # YAML 1.1 reads 1e3 as a string; a mission author means a thousand
    path = tmp_path / "m.yaml"
    path.write_text("name: t\nwaypoints:\n  - position: [0, 0, 1]\n    timeout: 1e3\n",
                    encoding="utf-8")
    assert load_mission(path).waypoints[0].timeout == 1000.0


def test_relative_moves_and_defaults() -> None:
    m = load_mission(MISSIONS / "hard-heavy-windy.yaml")
    assert m.waypoints[2].position == pytest.approx((4.0, 6.0, 6.0))  # move [-10, 4, 0]
    assert m.scene.payload.model == "elastic" and m.scene.payload.mass == 0.6
    # wind 3 m/s FROM 45 degrees (north-east) blows toward the south-west
    wx, wy, _ = m.scene.wind.steady
    assert wx == pytest.approx(-3 / math.sqrt(2)) and wy == pytest.approx(-3 / math.sqrt(2))
    assert m.waypoints[0].timeout == pytest.approx(20 + 4 * 4)


def test_the_chapter_missions_hold_the_chapter_tables() -> None:
    t2 = load_mission(DEFAULT_MISSION)
    assert [w.position for w in t2.waypoints] == [
        (-15, 15, 3), (-7, 10, 10), (7, 10, 10), (2, -3.5, 10), (2, -3.5, 0)]
    assert [w.heading for w in t2.waypoints] == [(-17, 11), (-17, 11), (-3, 2), (-3, 2), (-3, 2)]
    t3 = load_mission(MISSIONS / "table3-short-flight.yaml")
    assert [w.position for w in t3.waypoints] == [(-20, 18, 3), (-18, 18, 3), (-23, 22, 5)]
    assert t2.scene.payload.mass == 0.3 and t2.scene.payload.cable_length == 1.0


def test_gui_without_a_display_is_a_clear_error(tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    if not sys.platform.startswith("linux"):
        pytest.skip("the DISPLAY check is for X11/Wayland")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["fly", str(MISSIONS / "smoke.yaml"), "--gui", "--out",
                                       str(out)])
    assert result.exit_code == 2 and "--gui needs a display" in result.stderr
    assert not out.exists()


def test_negative_seed_is_a_usage_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["fly", str(MISSIONS / "smoke.yaml"), "--seed", "-5",
                                       "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "--seed" in result.stderr
    assert not (tmp_path / "o").exists()


def test_video_into_a_missing_directory_is_refused_before_flying(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["fly", str(MISSIONS / "smoke.yaml"), "--video",
                                       str(tmp_path / "nope" / "x.gif"), "--out",
                                       str(tmp_path / "o")])
    assert result.exit_code == 2 and "does not exist" in result.stderr
    assert not (tmp_path / "o").exists()


def test_mission_name_cannot_steer_the_output_directory(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    mission = tmp_path / "m.yaml"
    mission.write_text(GOOD.replace("name: t", "name: ../../escape me"), encoding="utf-8")
    result = CliRunner().invoke(main, ["fly", str(mission), "--quiet", "--no-plots"])
    assert result.exit_code in (0, 1), result.output
    (run,) = (tmp_path / "runs").iterdir()
    assert run.name.startswith("escape-me-")
