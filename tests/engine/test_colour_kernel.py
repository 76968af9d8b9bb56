"""The fused colour kernel called on hand-built arguments (no stack, no packing): every
mode's kernel code applies boxed layers, one channel or three, under every kind of mask,
bit for bit as facerig.maps.modes' numpy functions fold them over the whole map; tiles no
layer occupies are copied, every texel is written."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.engine.colour_kernel import fused_colour
from facerig.engine.regions import TILE
from facerig.maps.modes import MODES, apply_mode

from support.schedules import grid, masks, schedule

SHAPE = (TILE + 13, 2 * TILE + 7)  # 2 x 3 tiles, the last row and column partial
BOXES = [(30, 50, 40, 30), (TILE + 2, 2 * TILE + 1, 11, 6), (3, 5, 1, 1), (0, 0, *SHAPE)]


def _fold(base, layers, codes, weights, full_masks):
    """The numpy reference: each layer's mode function over the whole map, its map there
    the base's value beneath outside its box (so any weight 0 leaves it)."""
    by_code = {mode.kernel: mode.name for mode in MODES.values()}
    out = base
    for layer, code, weight, mask in zip(layers, codes, weights, full_masks):
        w = mask * np.float32(weight)
        if out.ndim == 3:
            w = w[..., None]
        out = apply_mode(by_code[code], out, layer, w)
    return out


def _run(rng, channels, boxes, codes, kinds, weights):
    height, width = SHAPE
    extra = () if channels == 1 else (channels,)
    base = rng.uniform(0, 1, (*SHAPE, *extra)).astype(np.float32)
    values, offsets, layers = [], [0], []
    for r, c, bh, bw in boxes:
        box = rng.uniform(0, 1, (bh, bw, *extra)).astype(np.float32)
        values.append(box.reshape(-1))
        offsets.append(offsets[-1] + box.size)
        layer = np.full((*SHAPE, *extra), 0.5, np.float32)
        layer[r:r + bh, c:c + bw] = box
        layers.append(layer)
    arrays, full_masks = masks(rng, SHAPE, boxes, kinds)
    out = np.full(base.size, np.nan, np.float32)
    fused_colour(out, base.reshape(-1), height, width, channels,
                 *schedule(SHAPE, boxes, weights), np.array(codes, np.int64),
                 np.concatenate(values), np.array(offsets, np.int64), *arrays)
    return base, out.reshape(base.shape), _fold(base, layers, codes, weights, full_masks), \
        full_masks


@pytest.mark.parametrize("channels", [1, 3])
@pytest.mark.parametrize("mode", list(MODES))
def test_every_mode_code_applies_as_its_function(mode, channels):
    rng = np.random.default_rng(sum(map(ord, mode)) + channels)
    code = MODES[mode].kernel
    _, got, expected, _ = _run(rng, channels, BOXES, [code] * 4,
                               ["uint8", "none", "float32", "uint16"], [0.8, 1.0, -0.6, 0.5])
    assert not np.isnan(got).any()
    np.testing.assert_array_equal(got, expected)


def test_layers_of_different_modes_fold_in_stack_order():
    # lerp then multiply differs from multiply then lerp: the order is the stack's
    rng = np.random.default_rng(11)
    codes = [MODES["lerp"].kernel, MODES["multiply"].kernel, MODES["overlay"].kernel,
             MODES["add"].kernel]
    _, got, expected, _ = _run(rng, 3, BOXES, codes, ["float32", "uint8", "none", "uint16"],
                               [0.9, 0.7, 1.0, 0.2])
    np.testing.assert_array_equal(got, expected)


def test_idle_tiles_and_unweighted_texels_are_the_base():
    rng = np.random.default_rng(5)
    boxes = BOXES[:3]
    weights = [1.0, 0.0, 0.6]  # the second layer is inactive this frame
    base, got, expected, full_masks = _run(rng, 1, boxes, [MODES["lerp"].kernel] * 3,
                                           ["uint8", "none", "float32"], weights)
    np.testing.assert_array_equal(got, expected)
    untouched = np.ones(SHAPE, bool)
    for mask, weight in zip(full_masks, weights):
        untouched &= mask * np.float32(weight) == 0
    np.testing.assert_array_equal(got[untouched], base[untouched])
    assert untouched[:TILE, 2 * TILE:].all()  # tile (0, 2): no layer reaches it
    assert not np.array_equal(got, base)


@pytest.mark.parametrize("mode, b, a, w, expected", [
    ("multiply", 0.5, 0.25, 0.5, 0.5 * (1 + 0.5 * (0.25 - 1))),
    ("lerp", 0.2, 1.0, 0.25, 0.4),
    ("add", 0.25, 0.5, -0.5, 0.0),
    ("overlay", 0.25, 0.75, 1.0, 2 * 0.25 * 0.75),  # below mid grey: 2 b a
    ("overlay", 0.75, 0.25, 1.0, 1 - 2 * 0.25 * 0.75),  # above: the screen side
])
def test_one_texel_by_hand(mode, b, a, w, expected):
    out = np.full(1, np.nan, np.float32)
    fused_colour(out, np.array([b], np.float32), 1, 1, 1,
                 *schedule((1, 1), [(0, 0, 1, 1)], [w]), np.array([MODES[mode].kernel]),
                 np.array([a], np.float32), np.array([0, 1], np.int64),
                 *masks(np.random.default_rng(0), (1, 1), [(0, 0, 1, 1)], ["none"])[0])
    assert out[0] == pytest.approx(expected, abs=1e-7)
