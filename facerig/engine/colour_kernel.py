"""The fused colour kernel: every active layer's albedo, roughness or cavity map over the
base by its mode, one tile of the map at a time, tiles in parallel (numba,
``parallel=True``, ``cache=True``), in the schedule and packed masks of the normal kernel
(:mod:`facerig.engine.kernels`).

Each tile an active layer occupies is copied from the base into the frame, then each layer
that occupies it is applied there in stack order, row piece by row piece, while the tile
sits in cache: its weight times its mask, then the mode of :mod:`facerig.maps.modes`, in
float32 and in numpy's order of operations (no fast-math), on every texel of its box as
the numpy path does. Every other tile is copied from the base once, in the same kernel.
A test holds the kernel to :func:`facerig.maps.modes.mode_stack`.

This module imports numba: import it only inside the functions that composite.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from facerig.engine.kernels import (_INLINE, _ONE, _OPTIONS, _copy_tile, _layer_weights,
                                    _overlap, _tile_box)
from facerig.engine.regions import TILE

__all__ = ["fused_colour"]

_TWO = np.float32(2.0)
_HALF = np.float32(0.5)


@njit(**_INLINE)
def _mode(code, b, a, w):
    """Base ``b`` with layer value ``a`` applied at weight ``w`` by the mode whose
    ``kernel`` is ``code`` in :data:`facerig.maps.modes.MODES`, as its function writes it."""
    if code == 0:  # multiply
        return b * (_ONE + w * (a - _ONE))
    if code == 1:  # lerp
        return b + w * (a - b)
    if code == 2:  # overlay
        mixed = _TWO * b * a if b < _HALF else _ONE - _TWO * (_ONE - b) * (_ONE - a)
        return b + w * (mixed - b)
    return b + w * a  # add


@njit(**_INLINE)
def _apply_row(code, out, layer, w):
    """One row piece: ``out`` (updated) with ``layer`` by mode ``code`` at weights ``w``."""
    for k in range(out.size):
        out[k] = _mode(code, out[k], layer[k], w[k])


@njit(**_OPTIONS)
def _tile(n, flat, base, height, width, channels, grid_cols, tiles, starts, order, boxes,
          weights, modes, values, offsets, mask_dtypes, mask_offsets, m8, m16, m32, tables,
          table_offsets):
    """Tile ``tiles[n]`` of ``base`` composited into ``flat`` (both HxWxC flattened)."""
    _copy_tile(tiles[n], flat, base, height, width, channels, grid_cols)
    r0, c0, th, tw = _tile_box(tiles[n], height, width, grid_cols)
    w = np.empty(TILE, np.float32)
    spread = np.empty(TILE * channels, np.float32)  # each texel's weight, once per channel
    for k in range(starts[n], starts[n + 1]):
        layer = order[k]
        box_r, box_c, _, box_w, i0, i1, j0, j1 = _overlap(boxes, layer, r0, c0, th, tw)
        count = j1 - j0
        size = count * channels
        for i in range(i0, i1):
            at = (i - box_r) * box_w + j0 - box_c  # the piece's first texel in the box
            _layer_weights(w, mask_dtypes[layer], mask_offsets[layer] + at, count,
                           weights[layer], m8, m16, m32, tables, table_offsets[layer])
            for j in range(count):
                for c in range(channels):
                    spread[j * channels + c] = w[j]
            dst = (i * width + j0) * channels
            src = offsets[layer] + at * channels
            _apply_row(modes[layer], flat[dst:dst + size], values[src:src + size],
                       spread[:size])


@njit(parallel=True, **_OPTIONS)
def fused_colour(out, base, height, width, channels, grid_cols, tiles, idle, starts, order,
                 boxes, weights, modes, values, offsets, mask_dtypes, mask_offsets, m8, m16,
                 m32, tables, table_offsets):
    """The frame into ``out``: ``base`` (both HxWxC flattened, C = ``channels``) with the
    listed tiles composited, the tiles ``idle`` copied as they are.

    ``grid_cols`` to ``weights`` are a :class:`~facerig.engine.packed.Schedule` and
    ``mask_dtypes`` to ``table_offsets`` a :class:`~facerig.engine.packed.MaskArrays`, as
    :func:`facerig.engine.kernels.fused_normals` takes them. Layer ``l`` applies by the
    mode whose kernel code is ``modes[l]`` (:data:`facerig.maps.modes.MODES`) its map
    ``values[offsets[l]:offsets[l + 1]]``, its box's texels in order, C values each.
    """
    for n in prange(tiles.size):
        _tile(n, out, base, height, width, channels, grid_cols, tiles, starts, order, boxes,
              weights, modes, values, offsets, mask_dtypes, mask_offsets, m8, m16, m32, tables,
              table_offsets)
    for n in prange(idle.size):
        _copy_tile(idle[n], out, base, height, width, channels, grid_cols)
