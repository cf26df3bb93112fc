"""Shared helpers for the simulator tests (imported as a top-level module, like
tests/check/checkhelp.py)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from hexafz.sim import Scene

REPO = Path(__file__).resolve().parents[2]
DEFAULT_SCENE = REPO / "scenes" / "worlds" / "default.yaml"


def with_payload(scene: Scene, model: str, **kw: Any) -> Scene:
    return dataclasses.replace(scene, payload=dataclasses.replace(scene.payload, model=model,
                                                                  **kw))


def open_field(scene: Scene, **kw: Any) -> Scene:
    """The scene without obstacles (and optionally other fields replaced)."""
    world = dataclasses.replace(scene.world, obstacles=())
    return dataclasses.replace(scene, world=world, **kw)


def signed_swing_x(pp: tuple[float, float, float], attach: tuple[float, float, float]) -> float:
    """Swing angle of the cable in the x-z plane (positive toward +x)."""
    return math.atan2(pp[0] - attach[0], attach[2] - pp[2])
