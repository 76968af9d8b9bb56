"""The smooth ramp: 3t² - 2t³ worked by hand, clamped outside its edges, any edges."""

from __future__ import annotations

import numpy as np

from facerig.maps.ramps import smoothstep


def test_smoothstep_by_hand_and_clamped_outside_the_edges():
    x = np.array([-1.0, 0.0, 0.25, 0.5, 0.75, 1.0, 2.0])
    # t = 0.25: 3/16 - 2/64 = 0.15625; t = 0.75: 27/16 - 54/64 = 0.84375
    np.testing.assert_allclose(smoothstep(x), [0, 0, 0.15625, 0.5, 0.84375, 1, 1], atol=1e-12)


def test_smoothstep_between_other_edges_and_falling_when_they_are_reversed():
    np.testing.assert_allclose(smoothstep(np.array([2.0, 3.0, 4.0]), 2.0, 4.0), [0, 0.5, 1])
    np.testing.assert_allclose(smoothstep(np.array([0.0, 0.25, 1.0]), 1.0, 0.0),
                               [1, 0.84375, 0], atol=1e-12)
    assert smoothstep(0.5).shape == ()  # a scalar in, a scalar out
