"""The paper's fixtures: ``maps``, the test maps at 96x96 (test_testmaps.py makes its own
at 128), and ``results``, every method and failure measured on them, by name."""

from __future__ import annotations

import pytest

from facerig.paper.compare import compare_methods
from facerig.paper.testmaps import make_test_maps


@pytest.fixture(scope="module")
def maps():
    return make_test_maps(96)


@pytest.fixture(scope="module")
def results(maps):
    return {r.name: r for r in compare_methods(maps)}
