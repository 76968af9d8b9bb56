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
from typing import NamedTuple

import numpy as np

from facerig.errors import InputError
from facerig.engine.layers import StackLayer
from facerig.engine.regions import tile_grid

__all__ = ["Schedule", "MaskArrays", "PackedLayers", "pack_layers"]

#: The code of each mask's dtype, as the kernels take it (0: the layer has no mask).
_DTYPE_CODES = {None: 0, np.dtype(np.uint8): 1, np.dtype(np.uint16): 2, np.dtype(np.float32): 3}
#: The dtype of each code's buffer.
_CODE_DTYPES = {code: dtype for dtype, code in _DTYPE_CODES.items() if dtype is not None}


class Schedule(NamedTuple):
    """One frame's work, the arguments both fused kernels take in this order after their
    own leading ones: the tile grid's width, the tiles some active layer occupies, the
    others (``idle``), and for the ``n``-th of ``tiles`` the layers
    ``order[starts[n]:starts[n+1]]`` in stack order; every layer's box (row, col, height,
    width) and its weight this frame (0 unless active)."""

    grid_cols: int
    tiles: np.ndarray
    idle: np.ndarray
    starts: np.ndarray
    order: np.ndarray
    boxes: np.ndarray
    weights: np.ndarray


class MaskArrays(NamedTuple):
    """The layers' masks, the arguments both fused kernels end with, in this order: per
    layer the code of its mask's dtype (0 none, 1 uint8 codes in ``m8``, 2 uint16 in
    ``m16``, 3 float32 in ``m32``) and where its codes start there, and the tables the
    integer codes are looked up in, each layer's from ``table_offsets[l]`` on."""

    dtypes: np.ndarray
    offsets: np.ndarray
    m8: np.ndarray
    m16: np.ndarray
    m32: np.ndarray
    tables: np.ndarray
    table_offsets: np.ndarray


class PackedLayers:
    """The arrays :func:`facerig.engine.kernels.fused_normals` and
    :func:`facerig.engine.colour_kernel.fused_colour` read, for a stack's layers.

    ``planes[offsets[l]:offsets[l + 1]]`` holds layer ``l``'s normals as x, y, z planes of
    its box; ``masks`` every layer's mask (:class:`MaskArrays`). ``colour[kind]`` is
    ``(values, offsets)``: layer ``l``'s ``kind`` map, float32 as the layer holds it (hxw
    or hxwxC), is ``values[offsets[l]:offsets[l + 1]]`` (empty: none).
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
        mask_dtypes = np.array([_DTYPE_CODES[None if l.region.codes is None
                                             else l.region.codes.dtype] for l in layers],
                               dtype=np.int64)
        self.tiles = np.array([l.region.tiles.ravel() for l in layers], dtype=bool).reshape(
            count, self.grid[0] * self.grid[1])
        self.planes, self.offsets = planes, offsets
        self.masks = MaskArrays(mask_dtypes, mask_offsets, masks[1], masks[2], masks[3], tables,
                                table_offsets)
        self.colour = colour
        self._no_colour = (np.zeros(1, np.float32), np.zeros(count + 1, np.int64))

    def colour_maps(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """``(values, offsets)`` of the layers' ``kind`` maps (see the class)."""
        return self.colour.get(kind, self._no_colour)

    def schedule(self, active: Sequence[tuple[StackLayer, float]]) -> Schedule:
        """The :class:`Schedule` of a frame whose active layers and weights are ``active``."""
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
        return Schedule(self.grid[1], tiles.astype(np.int64), np.flatnonzero(idle), starts,
                        chosen[which], self.boxes, weights)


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
    by_code: dict[int, list[np.ndarray]] = {code: [] for code in _CODE_DTYPES}
    fill = dict.fromkeys(_CODE_DTYPES, 0)
    mask_offsets = np.zeros(len(layers), dtype=np.int64)
    tables, table_offsets = [np.zeros(1, np.float32)], np.zeros(len(layers), dtype=np.int64)
    table_fill = 1
    for i, layer in enumerate(layers):
        codes = layer.region.codes
        if codes is not None:
            code = _DTYPE_CODES[codes.dtype]
            mask_offsets[i] = fill[code]
            fill[code] += codes.size
            by_code[code].append(codes)
            if layer.region.table is not None:
                table_offsets[i] = table_fill
                tables.append(layer.region.table)
                table_fill += layer.region.table.size
    kinds = dict.fromkeys(kind for l in layers for kind in l.maps if kind != "normal")
    colour = {}
    for kind in kinds:
        ends = _colour_offsets(layers, kind)
        colour[kind] = np.empty(max(1, int(ends[-1])), dtype=np.float32), ends
    masks = {code: np.concatenate([c.ravel() for c in parts]) if parts
             else np.zeros(1, _CODE_DTYPES[code]) for code, parts in by_code.items()}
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
            start = mask_offsets[i]
            codes = masks[_DTYPE_CODES[region.codes.dtype]][start:start + region.codes.size]
            codes = codes.reshape(region.codes.shape)
            region = replace(region, codes=codes)
        packed_layers.append(replace(layer, maps=maps, region=region))
    packed = PackedLayers(packed_layers, shape, planes, offsets, masks, mask_offsets,
                          np.concatenate(tables), table_offsets, colour)
    return packed_layers, packed
