"""Fixtures for the simulator tests."""

from __future__ import annotations

import pytest
from hexafz.sim import Scene, load_scene
from simhelp import DEFAULT_SCENE


@pytest.fixture(scope="session")
def default_scene() -> Scene:
    return load_scene(DEFAULT_SCENE)
