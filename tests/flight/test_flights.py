"""Closed-loop flights: the project's fuzzy sets fly the missions; a broken set does not."""

from __future__ import annotations

import csv
import itertools
import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner
from hexafz.cli import main
from hexafz.flight.fuzzy import FlightControllers, load_flight_controllers
from hexafz.flight.mission import Mission, load_mission
from hexafz.flight.runner import FlyOptions, fly
from hexafz.model import Semantics

REPO = Path(__file__).resolve().parents[2]
MISSIONS = REPO / "scenes" / "missions"
FZ = REPO / "fz"

SUMMARY_KEYS = {"success", "crashed", "reason", "sim_time_s", "wall_time_s", "realtime_factor",
                "waypoints", "rules"}
WAYPOINT_KEYS = {"reached", "time_to_reach_s", "final_error_m", "overshoot_m", "max_swing_deg",
                 "swing_settle_s"}
TELEMETRY_FIELDS = {"gpsX", "gpsY", "gpsZ", "gpsX_error", "gpsY_error", "gpsZ_error",
                    "drift_angle", "uav_goal_angle", "uav_goal_dist", "speed_uavZ", "speed_goal",
                    "gpsX_setpoint", "gpsY_setpoint", "gpsZ_setpoint", "roll", "pitch", "yaw",
                    "rotor_FRONT", "rotor_LEFT_FRONT", "payload_x", "payload_z", "swing_deg"}


@pytest.fixture(scope="module")
def project_controllers() -> FlightControllers:
    return load_flight_controllers(FZ, Semantics.STANDARD)


def _fly(mission: Mission, out: Path, fcs: FlightControllers, **kw: object) -> dict[str, object]:
    fly(mission, FlyOptions(out, plots=False, **kw), fcs)  # type: ignore[arg-type]
    def no_nan(name: str) -> object:
        raise AssertionError(f"summary.json holds {name}, which is not JSON")

    summary: dict[str, object] = json.loads((out / "summary.json").read_text(encoding="utf-8"),
                                            parse_constant=no_nan)
    return summary


#: regression fences per mission: (longest flight, s; largest swing, deg), about 25 % above
#: the flight time and 10 degrees above the swing measured when the sets were last tuned
#: (12.4 s / 21 deg, 65.2 s / 32 deg, 36.5 s / 40 deg, 45.2 s / 26 deg, 45.4 s / 27 deg). A
#: change that flies slower or swings more has to move these on purpose.
FENCES = {"smoke": (16.0, 31.0), "table2-long-flight": (82.0, 42.0),
          "table3-short-flight": (46.0, 50.0), "hard-heavy-windy": (57.0, 36.0),
          "hard-noisy-sensors": (57.0, 37.0)}


@pytest.mark.parametrize("name", list(FENCES))
def test_mission_succeeds(name: str, tmp_path: Path, project_controllers: FlightControllers) -> None:
    mission = load_mission(MISSIONS / f"{name}.yaml")
    s = _fly(mission, tmp_path, project_controllers)
    assert s["success"] is True and s["crashed"] is False, s["reason"]
    longest, widest = FENCES[name]
    assert float(s["sim_time_s"]) <= longest  # type: ignore[arg-type]
    assert max(w["max_swing_deg"] for w in s["waypoints"]) <= widest  # type: ignore[union-attr]
    assert set(s) >= SUMMARY_KEYS
    wps = s["waypoints"]
    assert isinstance(wps, list) and len(wps) == len(mission.waypoints)
    for w, spec in zip(wps, mission.waypoints, strict=True):
        assert set(w) >= WAYPOINT_KEYS
        assert w["reached"] is True
        assert w["final_error_m"] <= spec.tolerance
    rules = s["rules"]
    assert isinstance(rules, dict)
    assert set(rules) == {"stabX", "stabY", "stabZ", "stab_yaw", "hnav"}
    # the climb and the moves need more than the rule of a zero error
    assert sum(r["fired"] > 0 for r in rules["stabZ"]["rules"].values()) > 5


def test_telemetry_at_the_control_rate(tmp_path: Path,
                                       project_controllers: FlightControllers) -> None:
    mission = load_mission(MISSIONS / "smoke.yaml")
    s = _fly(mission, tmp_path, project_controllers)
    with (tmp_path / "telemetry.csv").open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert set(rows[0]) >= TELEMETRY_FIELDS
    times = [float(r["time"]) for r in rows]
    steps = {round(b - a, 6) for a, b in itertools.pairwise(times)}
    assert steps == {round(1.0 / mission.rates.outer, 6)}
    assert times[-1] == pytest.approx(float(s["sim_time_s"]), abs=0.11)  # type: ignore[arg-type]


def _constant(tmp_path: Path, name: str = "stabZ", output: str = "Othrottle") -> Path:
    """The project's sets with every rule of one controller producing ZERO: a constant."""
    fz = tmp_path / "fz"
    shutil.copytree(FZ, fz)
    rules = fz / f"HexaPlus_r_{name}.fz"
    lines = []
    for line in rules.read_text(encoding="utf-8").splitlines():
        if " then " in line:
            line = line.split(" then ")[0] + f" then {output} is ZERO"
        lines.append(line)
    rules.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return fz


@pytest.mark.parametrize(("name", "output"), [("stabX", "Oroll"), ("stabY", "Opitch"),
                                              ("stab_yaw", "Oyaw"), ("hnav", "Opitch_nav")])
def test_every_controller_is_in_the_loop(tmp_path: Path, name: str, output: str) -> None:
    # the hard mission needs all five: a constant roll or pitch law loses the attitude, a
    # constant yaw law never faces the goal (the sequential priority waits for it), a
    # constant hnav never moves
    fcs = load_flight_controllers(_constant(tmp_path, name, output), Semantics.STANDARD)
    s = _fly(load_mission(MISSIONS / "hard-heavy-windy.yaml"), tmp_path / "run", fcs)
    assert s["success"] is False
    assert not all(w["reached"] for w in s["waypoints"])  # type: ignore[union-attr]


def test_constant_stabz_cannot_fly_the_mission(tmp_path: Path) -> None:
    fz = _constant(tmp_path)
    fcs = load_flight_controllers(fz, Semantics.STANDARD)
    table = fcs.tables["stabZ"].values
    assert abs(table).max() < 1e-12  # the centroid of ZERO, to rounding
    out = tmp_path / "run"
    s = _fly(load_mission(MISSIONS / "smoke.yaml"), out, fcs)
    assert s["success"] is False
    assert not all(w["reached"] for w in s["waypoints"])  # type: ignore[union-attr]
    # telemetry and summary are written on failure too
    assert (out / "telemetry.csv").stat().st_size > 1000


def test_cli_exit_codes_and_files(tmp_path: Path) -> None:
    good = tmp_path / "good"
    r = CliRunner().invoke(main, ["fly", str(MISSIONS / "smoke.yaml"), "--out", str(good),
                                  "--quiet"])
    assert r.exit_code == 0, r.output
    assert {"telemetry.csv", "summary.json", "trajectory.png", "timeseries.png"} <= {
        p.name for p in good.iterdir()}
    fz = _constant(tmp_path)
    mission = tmp_path / "m.yaml"
    text = (MISSIONS / "smoke.yaml").read_text(encoding="utf-8")
    mission.write_text(text + f"controllers: {fz}\n", encoding="utf-8")
    bad = tmp_path / "bad"
    r = CliRunner().invoke(main, ["fly", str(mission), "--out", str(bad), "--quiet"])
    assert r.exit_code == 1, r.output
    assert json.loads((bad / "summary.json").read_text(encoding="utf-8"))["success"] is False


def test_interrupt_still_writes_telemetry_and_summary(
        tmp_path: Path, project_controllers: FlightControllers) -> None:
    calls = []

    def status(line: str) -> None:
        calls.append(line)
        if len(calls) == 1:  # the first status line comes at the first outer tick
            raise KeyboardInterrupt

    mission = load_mission(MISSIONS / "table2-long-flight.yaml")
    s = _fly(mission, tmp_path, project_controllers, status=status)
    assert s["success"] is False and "interrupted" in str(s["reason"])
    assert float(s["sim_time_s"]) > 0.0  # type: ignore[arg-type]
    with (tmp_path / "telemetry.csv").open(encoding="utf-8") as fh:
        assert len(list(csv.DictReader(fh))) >= 1


def test_same_seed_same_flight(tmp_path: Path, project_controllers: FlightControllers) -> None:
    mission = load_mission(MISSIONS / "hard-heavy-windy.yaml")
    a = _fly(mission, tmp_path / "a", project_controllers)
    b = _fly(mission, tmp_path / "b", project_controllers)
    assert (tmp_path / "a" / "telemetry.csv").read_bytes() == (
        tmp_path / "b" / "telemetry.csv").read_bytes()
    assert a["waypoints"] == b["waypoints"]


def test_interactive_panel_sets_target_and_view(tmp_path: Path,
                                                project_controllers: FlightControllers) -> None:
    import os
    import threading
    import time

    read_fd, write_fd = os.pipe()
    panel_in = os.fdopen(read_fd, "r", encoding="utf-8")
    panel_out = os.fdopen(write_fd, "w", encoding="utf-8")

    def operator() -> None:  # the chapter's panel: a new target, a heading point, quit
        panel_out.write("s 1.5 -1 2.5\ny 10 -1\n")
        panel_out.flush()
        time.sleep(1.0)
        panel_out.write("q\n")
        panel_out.close()

    thread = threading.Thread(target=operator)
    thread.start()
    mission = load_mission(MISSIONS / "smoke.yaml")
    s = _fly(mission, tmp_path, project_controllers, interactive=True, panel_input=panel_in)
    thread.join()
    assert "panel" in str(s["reason"])
    with (tmp_path / "telemetry.csv").open(encoding="utf-8") as fh:
        last = list(csv.DictReader(fh))[-1]
    assert (float(last["gpsX_setpoint"]), float(last["gpsY_setpoint"]),
            float(last["gpsZ_setpoint"])) == (1.5, -1.0, 2.5)
    assert (float(last["viewX_setpoint"]), float(last["viewY_setpoint"])) == (10.0, -1.0)
