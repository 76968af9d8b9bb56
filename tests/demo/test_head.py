"""The demo head's UV mapping: the map's left half on the character's left (+X), its
middle facing forward."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.demo import head


@settings(max_examples=60, deadline=None)
@given(st.floats(0.001, 0.999), st.floats(0.0, 1.0))
def test_uv_to_direction_puts_the_left_half_at_plus_x(u: float, v: float) -> None:
    d = head.uv_to_direction(np.array([u]), np.array([v]))[0]
    assert abs(np.linalg.norm(d) - 1.0) < 1e-9
    if 0.02 < v < 0.98 and abs(u - 0.5) > 1e-3:
        assert np.sign(d[0]) == np.sign(u - 0.5)
    if abs(u - 0.5) < 0.2 and 0.02 < v < 0.98:
        assert d[2] > 0  # the middle of the map faces forward
