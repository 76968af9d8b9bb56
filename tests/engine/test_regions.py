"""A layer's region: the box its mask covers, the mask's codes held exactly (8 or 16
bits) and compactly."""

from __future__ import annotations

import numpy as np

from facerig.engine.regions import TILE, region_of

from support.engine import boxed_mask


def test_regions_hold_masks_exactly_and_compactly():
    rng = np.random.default_rng(4)
    shape = (150, 70)
    eight = boxed_mask(rng, shape, 255)
    sixteen = boxed_mask(rng, shape, 65535)
    floats = boxed_mask(rng, shape, 255) * rng.random(shape, dtype=np.float32)
    for mask, dtype in ((eight, np.uint8), (sixteen, np.uint16), (floats, np.float32)):
        region = region_of(mask, shape)
        assert region.codes.dtype == dtype
        rows, cols = np.nonzero(mask)
        assert (region.rows, region.cols) == (slice(rows.min(), rows.max() + 1),
                                              slice(cols.min(), cols.max() + 1))
        np.testing.assert_array_equal(region.mask(), mask[region.rows, region.cols])
        # a tile is occupied exactly when some texel of it is non-zero
        for (ty, tx), occupied in np.ndenumerate(region.tiles):
            block = mask[ty * TILE:(ty + 1) * TILE, tx * TILE:(tx + 1) * TILE]
            assert occupied == bool(np.any(block > 0))
    empty = region_of(np.zeros(shape, np.float32), shape)
    assert empty.empty and not empty.tiles.any()
