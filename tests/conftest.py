"""Hypothesis profiles: ``repeatable`` (the default: the same examples on every run, so CI
fails only on a change) and ``explore`` (a fresh random search, five times as many examples).
Choose with HEXAFZ_HYPOTHESIS=explore."""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("repeatable", derandomize=True)
settings.register_profile("explore", derandomize=False,
                          max_examples=5 * settings.get_profile("default").max_examples)
settings.load_profile(os.environ.get("HEXAFZ_HYPOTHESIS", "repeatable"))
