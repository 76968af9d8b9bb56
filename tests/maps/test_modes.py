"""Colour modes worked by hand (each mode against its numpy function, and the fused
kernel against both: maps/test_registry.py, engine/test_composite.py)."""

from __future__ import annotations

import numpy as np

from facerig.maps.modes import mode_stack


def test_multiply_by_hand():
    # 0.5 under a 0.2 multiply map at weight 0.5: 0.5 * (1 + 0.5 * (0.2 - 1)) = 0.3
    out = mode_stack(np.full((1, 1, 3), 0.5, np.float32), [np.full((1, 1, 3), 0.2, np.float32)],
                     ["multiply"], weights=[0.5], masks=[None])
    np.testing.assert_allclose(out, 0.3, atol=1e-7)
