"""PyBullet, imported without the build-time banner its extension writes to stderr (it would
otherwise open every `hexafz fly` report, error messages included)."""

from __future__ import annotations

import importlib
import os
import sys
from types import ModuleType


def _import_quietly() -> ModuleType:
    try:
        fd = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):  # no real stderr (captured): nothing to hide
        return importlib.import_module("pybullet")
    sys.stderr.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            return importlib.import_module("pybullet")
    finally:
        os.dup2(saved, fd)
        os.close(saved)


pybullet = _import_quietly()
