"""The layers of a stack packed for the fused kernels: every layer's normals as x, y, z
planes of its box in one buffer, each colour channel's maps (albedo, roughness, cavity) as
they are, box after box, in one buffer per channel, its mask codes in one buffer per code
type, and which tiles of the map each layer occupies.

Packing moves the data, it does not copy it twice: each layer's maps and ``region.codes``
become views into these buffers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from facerig.errors import InputError
from facerig.engine.regions import tile_grid

if TYPE_CHECKING:
    from facerig.engine.stack import StackLayer

__all__ = ["PackedLayers", "pack_layers"]

_MASK_KINDS = {None: 0, np.dtype(np.uint8): 1, np.dtype(np.uint16): 2, np.dtype(np.float32): 3}


class PackedLayers:
    """The arrays :func:`facerig.engine.kernels.fused_normals` and
    :func:`facerig.engine.colour_kernel.fused_colour` read, for a stack's layers.

    ``colour[kind]`` is ``(values, offsets)``: layer ``l``'s ``kind`` map, float32 as the
    layer holds it (hxw or hxwxC), is ``values[offsets[l]:offsets[l + 1]]`` (empty: none).
    """

    def __init__(self, layers: Sequence[StackLayer], shape: tuple[int, int],
                 planes: np.ndarray, offsets: np.ndarray, masks: dict[int, np.ndarray],
                 mask_offsets: np.ndarray, tables: np.ndarray, table_offsets: np.ndarray,
                 colour: dict[str, tuple[np.ndarray, np.ndarray]]):
        count = len(layers)
        self.grid = tile_grid(shape)
        self.index = {layer.name: i for i, layer in enumerate(layers)}
        self.boxes = np.array([[l.region.rows.start, l.region.cols.start, *l.region.shape]
                               for l in layers], dtype=np.int64).reshape(count, 4)
        self.kinds = np.array([_MASK_KINDS[None if l.region.codes is None
                                           else l.region.codes.dtype] for l in layers],
                              dtype=np.int64)
        self.tiles = np.array([l.region.tiles.ravel() for l in layers], dtype=bool).reshape(
            count, self.grid[0] * self.grid[1])
        self.planes, self.offsets = planes, offsets
        self.m8, self.m16, self.m32 = masks[1], masks[2], masks[3]
        self.mask_offsets, self.tables, self.table_offsets = mask_offsets, tables, table_offsets
        self.colour = colour
        self._no_colour = (np.zeros(1, np.float32), np.zeros(count + 1, np.int64))

    def colour_maps(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """``(values, offsets)`` of the layers' ``kind`` maps (see the class)."""
        return self.colour.get(kind, self._no_colour)

    def schedule(self, active: Sequence[tuple[StackLayer, float]]
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(tiles, idle, starts, order, weights)``: the tiles some active layer occupies,
        the others, and for the ``n``-th of ``tiles`` the layers ``order[starts[n]:starts[n+1]]``,
        in order."""
        weights = np.zeros(len(self.index), dtype=np.float32)
        chosen = np.array([self.index[layer.name] for layer, _ in active], dtype=np.int64)
        for layer, weight in active:
            weights[self.index[layer.name]] = weight
        tile, which = np.nonzero(self.tiles[chosen].T)  # tile-major, stack order within
        tiles, counts = np.unique(tile, return_counts=True)
        starts = np.zeros(tiles.size + 1, dtype=np.int64)
        np.cumsum(counts, out=starts[1:])
        idle = np.ones(self.tiles.shape[1], dtype=bool)
        idle[tiles] = False
        return tiles.astype(np.int64), np.flatnonzero(idle), starts, chosen[which], weights


def _colour_offsets(layers: Sequence[StackLayer], kind: str) -> np.ndarray:
    """Where each layer's ``kind`` map starts in its channel's buffer (the last: the end);
    a map whose size is not its region's box is refused."""
    sizes = []
    for layer in layers:
        values = layer.maps.get(kind)
        if values is not None and values.shape[:2] != layer.region.shape:
            raise InputError(f"layer {layer.name!r} {kind} map is {values.shape[:2]} but its "
                             f"region's box is {layer.region.shape}")
        sizes.append(0 if values is None else values.size)
    return np.cumsum([0, *sizes], dtype=np.int64)


def pack_layers(layers: Sequence[StackLayer], shape: tuple[int, int]
                ) -> tuple[list[StackLayer], PackedLayers]:
    """The layers with their maps and mask codes moved into shared buffers, and those
    buffers; a layer without a normal map (an empty region) packs no normals."""
    sizes = [l.region.shape[0] * l.region.shape[1] if "normal" in l.maps else 0 for l in layers]
    offsets = np.cumsum([0, *(3 * s for s in sizes)], dtype=np.int64)
    planes = np.empty(int(offsets[-1]), dtype=np.float32)
    by_kind: dict[int, list[np.ndarray]] = {1: [], 2: [], 3: []}
    fill = {1: 0, 2: 0, 3: 0}
    mask_offsets = np.zeros(len(layers), dtype=np.int64)
    tables, table_offsets = [np.zeros(1, np.float32)], np.zeros(len(layers), dtype=np.int64)
    table_fill = 1
    for i, layer in enumerate(layers):
        codes = layer.region.codes
        if codes is not None:
            kind = _MASK_KINDS[codes.dtype]
            mask_offsets[i] = fill[kind]
            fill[kind] += codes.size
            by_kind[kind].append(codes)
            if layer.region.table is not None:
                table_offsets[i] = table_fill
                tables.append(layer.region.table)
                table_fill += layer.region.table.size
    kinds = dict.fromkeys(kind for l in layers for kind in l.maps if kind != "normal")
    colour = {}
    for kind in kinds:
        ends = _colour_offsets(layers, kind)
        colour[kind] = np.empty(max(1, int(ends[-1])), dtype=np.float32), ends
    dtypes = {1: np.uint8, 2: np.uint16, 3: np.float32}
    masks = {kind: np.concatenate([c.ravel() for c in parts]) if parts else np.zeros(1, dtypes[kind])
             for kind, parts in by_kind.items()}
    packed_layers = []
    for i, layer in enumerate(layers):
        maps = dict(layer.maps)
        region = layer.region
        if sizes[i]:
            h, w = region.shape
            view = planes[offsets[i]:offsets[i + 1]].reshape(3, h, w)
            view[...] = np.moveaxis(layer.maps["normal"], -1, 0)
            maps["normal"] = np.moveaxis(view, 0, -1)
        for kind, (values, ends) in colour.items():
            if kind in maps:
                view = values[ends[i]:ends[i + 1]].reshape(maps[kind].shape)
                view[...] = maps[kind]
                maps[kind] = view
        if region.codes is not None:
            kind = _MASK_KINDS[region.codes.dtype]
            start = mask_offsets[i]
            codes = masks[kind][start:start + region.codes.size].reshape(region.codes.shape)
            region = replace(region, codes=codes)
        packed_layers.append(replace(layer, maps=maps, region=region))
    packed = PackedLayers(packed_layers, shape, planes, offsets, masks, mask_offsets,
                          np.concatenate(tables), table_offsets, colour)
    return packed_layers, packed
