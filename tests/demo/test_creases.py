"""The creases' albedo: white on the surface, darker the deeper, by the full strength at
the deepest texel."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.demo import creases


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-0.01, 0.01), min_size=16, max_size=16))
def test_crease_albedo_is_white_unless_below_the_surface(values: list[float]) -> None:
    height = np.array(values).reshape(4, 4)
    albedo = creases.crease_albedo(height)
    assert np.all(albedo[height >= 0] == 1.0)
    assert albedo.max() <= 1.0 and albedo.min() >= 0.0
    order = np.argsort(height, axis=None)  # deeper texels are no lighter
    green = albedo[..., 1].ravel()[order]
    assert np.all(np.diff(green) >= -1e-6)
    if height.min() < 0:  # the deepest is darkened by the full strength, 0.45 (red 0.75 of it)
        linear = 1.0 - 0.45 * np.array([0.75, 1.0, 1.0])
        srgb = 1.055 * linear ** (1 / 2.4) - 0.055
        assert np.allclose(albedo.reshape(-1, 3)[order[0]], srgb, atol=1e-6)
