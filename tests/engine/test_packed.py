"""Packing a stack's layers for the fused kernels: each layer's maps and mask codes become
views into one buffer per kind, holding the values the layer held, and a frame's schedule
lists the tiles its active layers occupy, layer by layer in stack order."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.engine.layers import StackLayer
from facerig.engine.packed import pack_layers
from facerig.engine.regions import TILE, region_of
from facerig.errors import InputError

from support.engine import tilted

SHAPE = (2 * TILE + 5, TILE + 3)  # a grid of 3 x 2 tiles


def _layers(rng: np.random.Generator) -> list[StackLayer]:
    """A layer masked in the first tile only (8-bit codes, with albedo), one unmasked."""
    mask = np.zeros(SHAPE, np.float32)
    mask[3:10, 5:20] = rng.integers(1, 256, (7, 15)) / np.float32(255)
    masked = region_of(mask, SHAPE)
    h, w = masked.shape
    first = StackLayer("crease", masked, {"normal": tilted(rng, (h, w), 0.5),
                                          "albedo": rng.random((h, w, 3)).astype(np.float32)})
    whole = region_of(None, SHAPE)
    second = StackLayer("furrow", whole, {"normal": tilted(rng, SHAPE, 0.5)})
    return [first, second]


def test_maps_and_codes_become_views_of_the_buffers_holding_the_same_values():
    layers = _layers(np.random.default_rng(2))
    packed_layers, packed = pack_layers(layers, SHAPE)
    assert [l.name for l in packed_layers] == ["crease", "furrow"]
    for before, after in zip(layers, packed_layers):
        for kind, values in before.maps.items():
            np.testing.assert_array_equal(after.maps[kind], values)
    # the normals are the x, y, z planes of each layer's box, one layer after the other
    assert packed.offsets.tolist() == [0, 3 * 7 * 15, 3 * 7 * 15 + 3 * SHAPE[0] * SHAPE[1]]
    crease, furrow = packed_layers
    assert np.shares_memory(crease.maps["normal"], packed.planes)
    assert np.shares_memory(furrow.maps["normal"], packed.planes)
    np.testing.assert_array_equal(packed.planes[:7 * 15], layers[0].maps["normal"][..., 0].ravel())
    values, ends = packed.colour_maps("albedo")
    assert ends.tolist() == [0, 7 * 15 * 3, 7 * 15 * 3]  # the furrow has no albedo
    assert np.shares_memory(crease.maps["albedo"], values)
    # 8-bit codes in the uint8 buffer; the unmasked layer has none
    assert packed.masks.dtypes.tolist() == [1, 0]
    assert crease.region.codes.dtype == np.uint8
    assert np.shares_memory(crease.region.codes, packed.masks.m8)
    np.testing.assert_array_equal(crease.region.codes, layers[0].region.codes)
    # a channel no layer has is empty
    _, offsets = packed.colour_maps("cavity")
    assert offsets.tolist() == [0, 0, 0]


def test_a_schedule_lists_the_tiles_of_the_active_layers_in_stack_order():
    packed_layers, packed = pack_layers(_layers(np.random.default_rng(3)), SHAPE)
    crease, furrow = packed_layers
    only_crease = packed.schedule([(crease, 0.5)])
    assert only_crease.grid_cols == 2
    assert only_crease.tiles.tolist() == [0] and only_crease.idle.tolist() == [1, 2, 3, 4, 5]
    assert only_crease.order.tolist() == [0] and only_crease.starts.tolist() == [0, 1]
    assert only_crease.weights.tolist() == [0.5, 0.0]
    both = packed.schedule([(crease, 1.0), (furrow, 0.25)])
    assert both.tiles.tolist() == [0, 1, 2, 3, 4, 5] and both.idle.tolist() == []
    assert both.starts.tolist() == [0, 2, 3, 4, 5, 6, 7]
    assert both.order.tolist() == [0, 1, 1, 1, 1, 1, 1]  # tile 0: the crease, then the furrow
    assert both.boxes.tolist() == [[3, 5, 7, 15], [0, 0, *SHAPE]]


def test_a_colour_map_not_the_size_of_its_box_is_refused():
    rng = np.random.default_rng(4)
    region = region_of(None, (4, 4))
    layer = StackLayer("crease", region, {"normal": tilted(rng, (4, 4), 0.3),
                                          "cavity": np.zeros((4, 3), np.float32)})
    with pytest.raises(InputError, match=r"layer 'crease' cavity map is \(4, 3\) but its "
                                         r"region's box is \(4, 4\)"):
        pack_layers([layer], (4, 4))
