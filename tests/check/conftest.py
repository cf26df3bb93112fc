"""Fixtures for the `hexafz check` tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from checkhelp import REFERENCE


@pytest.fixture
def reference() -> Path:
    if not REFERENCE.is_dir():
        pytest.skip(f"reference files not found at {REFERENCE}")
    return REFERENCE
