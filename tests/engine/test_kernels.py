"""The fused normal kernel called on hand-built arguments (no stack, no packing): every
method's kernel code folds boxed layers, each with no mask, uint8 or uint16 codes looked
up in a table, or float32 weights, equal to blend_stack on the whole map; tiles no layer
occupies are copied bit for bit, and every texel of the frame is written."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.engine.kernels import fused_normals
from facerig.engine.regions import TILE
from facerig.maps.blend import METHODS, blend_stack

from support.engine import tilted
from support.schedules import grid, masks, schedule

SHAPE = (TILE + 13, 2 * TILE + 7)  # a grid of 2 x 3 tiles, the last row and column partial
GRID = grid(SHAPE)
#: Boxes (row, col, height, width): one across four tiles, one in a partial corner tile,
#: one of a single texel, one across the whole map; no layer reaches tile (0, 2) alone.
BOXES = [(30, 50, 40, 30), (TILE + 2, 2 * TILE + 1, 11, 6), (3, 5, 1, 1), (0, 0, *SHAPE)]
BOXES_SOME = BOXES[:3]


def _arguments(rng, boxes, mask_kinds, weights):
    """The kernel's schedule, layer planes and mask arrays for layers on ``boxes``, and
    what blend_stack takes for the same stack: whole-map layers (flat outside each box)
    and masks (0 outside each box)."""
    planes, offsets, full_layers = [], [0], []
    for r, c, bh, bw in boxes:
        normals = tilted(rng, (bh, bw), 1.5)
        planes.append(np.ascontiguousarray(normals.transpose(2, 0, 1)).reshape(-1))
        offsets.append(offsets[-1] + normals.size)
        layer = np.zeros((*SHAPE, 3), np.float32)
        layer[..., 2] = 1
        layer[r:r + bh, c:c + bw] = normals
        full_layers.append(layer)
    arrays, full_masks = masks(rng, SHAPE, boxes, mask_kinds)
    packed = (np.concatenate(planes), np.array(offsets, np.int64))
    return schedule(SHAPE, boxes, weights), packed, arrays, full_layers, full_masks


def _run(base, method, sched, packed, arrays):
    out = np.full_like(base, np.nan)  # a texel the kernel does not write stays NaN
    fused_normals(out, base, METHODS[method].kernel, *sched, *packed, *arrays)
    return out


@pytest.mark.parametrize("method", METHODS.having("kernel"))
def test_every_kernel_code_folds_as_its_method(method):
    rng = np.random.default_rng(sum(map(ord, method)))
    base = tilted(rng, SHAPE, 1.2)
    kinds = ["uint8", "none", "float32", "uint16"]
    weights = [0.8, 1.0, -0.6, 0.5]
    sched, packed, arrays, layers, full_masks = _arguments(rng, BOXES, kinds, weights)
    got = _run(base, method, sched, packed, arrays)
    expected = blend_stack(base, layers, method, weights=weights, masks=full_masks)
    assert not np.isnan(got).any()
    np.testing.assert_allclose(got, expected, atol=1e-5, rtol=0)


@pytest.mark.parametrize("kinds", [["none"] * 3, ["uint8", "uint16", "float32"]])
def test_tiles_and_texels_no_layer_changes_are_the_base_bit_for_bit(kinds):
    rng = np.random.default_rng(7)
    base = tilted(rng, SHAPE, 1.2)
    weights = [1.0, 0.7, 1.3]
    sched, packed, arrays, layers, full_masks = _arguments(rng, BOXES_SOME, kinds, weights)
    assert sched[2].size > 0  # some tiles are idle
    got = _run(base, "rnm", sched, packed, arrays)
    untouched = np.ones(SHAPE, bool)
    for mask, weight in zip(full_masks, weights):
        untouched &= mask * np.float32(weight) == 0
    if kinds[0] == "none":  # a maskless layer changes its whole box
        r, c, bh, bw = BOXES_SOME[0]
        untouched[r:r + bh, c:c + bw] = False
    np.testing.assert_array_equal(got[untouched], base[untouched])
    expected = blend_stack(base, layers, "rnm", weights=weights, masks=full_masks)
    np.testing.assert_allclose(got, expected, atol=1e-5, rtol=0)
    assert not np.array_equal(got, base)


def test_an_inactive_layer_in_the_weights_is_not_applied_and_no_tile_is_skipped():
    rng = np.random.default_rng(3)
    base = tilted(rng, SHAPE, 1.2)
    sched, packed, arrays, layers, full_masks = _arguments(
        rng, BOXES, ["none"] * 4, [0.0, 0.0, 0.0, 0.0])
    assert sched[1].size == 0 and sched[2].size == GRID[0] * GRID[1]
    np.testing.assert_array_equal(_run(base, "compound", sched, packed, arrays), base)


def test_a_steep_pair_is_laid_on_the_horizon():
    # compound of two 80-degree tilts the same way: z = 2 cos(1.4) - 1 < 0, floored at 1e-3
    tilt = np.array([np.sin(1.4), 0.0, np.cos(1.4)], np.float32)
    base = np.broadcast_to(tilt, (*SHAPE, 3)).copy()
    rng = np.random.default_rng(0)
    sched, packed, arrays, _, _ = _arguments(rng, [BOXES[0]], ["none"], [1.0])
    packed = (np.repeat(tilt, packed[0].size // 3).astype(np.float32), packed[1])
    got = _run(base, "compound", sched, packed, arrays)
    r, c, bh, bw = BOXES[0]
    inside = got[r:r + bh, c:c + bw]
    np.testing.assert_allclose(inside[..., 2], 1e-3, atol=1e-7)
    np.testing.assert_allclose(inside[..., 1], 0, atol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(inside, axis=-1), 1, atol=1e-6)
    np.testing.assert_array_equal(got[:r], base[:r])
