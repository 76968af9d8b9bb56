"""Measuring methods against the truth: the error maths, and every method and failure
measured on the test maps."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.maps.blend import method_names
from facerig.paper.compare import angular_error, error_stats
from facerig.paper.failures import FAILURES


def test_angular_error_of_known_pairs():
    x, y = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert angular_error(x, y) == pytest.approx(90)
    assert angular_error(x, -x) == pytest.approx(180)
    tiny = np.array([np.cos(1e-6), np.sin(1e-6), 0])  # acos would round this to 0
    assert angular_error(x, tiny) == pytest.approx(np.degrees(1e-6), rel=1e-6)


@settings(max_examples=50, deadline=None)
@given(st.floats(0, 3.1), st.floats(-3, 3))
def test_angular_error_recovers_a_rotation(angle, axis_angle):
    a = np.array([np.cos(axis_angle), np.sin(axis_angle), 0.0])
    b = np.array([np.cos(axis_angle + angle), np.sin(axis_angle + angle), 0.0])
    assert angular_error(a, b) == pytest.approx(np.degrees(angle), abs=1e-9)


def test_error_stats():
    stats = error_stats(np.arange(101, dtype=float))
    assert (stats.mean, stats.p99, stats.max) == (50, 99, 100)


def test_every_method_failure_and_the_reference_is_measured(results):
    names = set(results)
    assert set(method_names()) | set(FAILURES) | {"undesired outcome (cross unaffected)"} == names


def test_the_exact_method_wins_and_averaging_loses(results):
    method_means = {n: r.cross.mean for n, r in results.items() if r.kind == "method"}
    ranked = sorted(method_means, key=method_means.get)
    assert ranked[0] == "surface" and ranked[-1] == "average"
    assert method_means["surface"] < 0.5
    assert method_means["rnm"] < method_means["compound"] < method_means["overlay"]
    # every real method follows the indentation better than leaving the cross unaffected
    undesired = results["undesired outcome (cross unaffected)"].cross.mean
    assert all(mean < undesired for name, mean in method_means.items() if name != "average")


def test_whole_map_error_is_diluted_by_untouched_texels(results, maps):
    r = results["compound"]
    share = maps.cross_region.mean()
    # outside the cross compound returns the base, which is the truth there
    assert r.whole.mean == pytest.approx(r.cross.mean * share, rel=1e-6)
