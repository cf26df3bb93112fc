from __future__ import annotations

import pytest
from hexafz.model import Controller
from tests.engine.legacy import NAMES, have_reference, load_legacy

needs_reference = pytest.mark.skipif(not have_reference(),
                                     reason="shared/reference/hexaplus_tutorial not present")


@pytest.fixture(scope="session")
def originals() -> dict[str, Controller]:
    if not have_reference():
        pytest.skip("shared/reference/hexaplus_tutorial not present")
    return {n: load_legacy(n) for n in NAMES}
