"""The fused normal-map kernel: every active layer of a frame over the base, one tile of
the map at a time, tiles in parallel (numba, ``parallel=True``, ``cache=True``).

Each tile an active layer occupies is copied from the base into a small planar scratch
(x, y, z planes, so the texel loops vectorise), then each layer that occupies it is applied
in stack order: its weight times its mask, the layer weighted (its slopes scaled), the
method, the normalisation and the horizon floor of :func:`facerig.maps.blend.blend`. A
texel whose weight is 0 keeps the composite beneath it. The tile is then written out.
Every other tile is copied from the base as it is, in the same parallel kernel: the frame
is written once, never copied first and then overwritten.
The maths follows :mod:`facerig.maps.blend` texel by texel; a test holds the two equal.

This module imports numba: import it only inside the functions that composite.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from facerig.engine.regions import TILE
from facerig.maps.normals import Z_FLOOR

__all__ = ["fused_normals"]

_ONE = np.float32(1.0)
_ZERO = np.float32(0.0)
_FLOOR = np.float32(Z_FLOOR)
_ACROSS = np.float32(math.sqrt(1.0 - Z_FLOOR**2))
#: No fast-math: the kernel does numpy's float32 operations in numpy's order (no fused
#: multiply-adds, exact division and square root), so it matches the reference to rounding.
_FAST = False


_OPTIONS = dict(cache=True, fastmath=_FAST, error_model="numpy")
_INLINE = dict(inline="always", **_OPTIONS)

# Each method: the unnormalised result for base b and weighted layer a (its ``function`` in
# facerig.maps.blend.METHODS).


@njit(**_INLINE)
def _average(bx, by, bz, ax, ay, az):
    return bx + ax, by + ay, bz + az


@njit(**_INLINE)
def _udn(bx, by, bz, ax, ay, az):
    return bx + ax, by + ay, bz


@njit(**_INLINE)
def _compound(bx, by, bz, ax, ay, az):
    return bx + ax, by + ay, bz + az - _ONE


@njit(**_INLINE)
def _whiteout(bx, by, bz, ax, ay, az):
    return bx + ax, by + ay, bz * az


@njit(**_INLINE)
def _derivative(bx, by, bz, ax, ay, az):
    return bx / bz + ax / az, by / bz + ay / az, _ONE


@njit(**_INLINE)
def _rnm(bx, by, bz, ax, ay, az):
    tz = bz + _ONE
    scale = (bx * -ax + by * -ay + tz * az) / tz
    return bx * scale + ax, by * scale + ay, tz * scale - az


@njit(**_INLINE)
def _surface(bx, by, bz, ax, ay, az):
    """(T_u + a_u b) x (T_v + a_v b) with T_u = (1, 0, h_u), T_v = (0, 1, h_v)."""
    a_u = -ax / az
    a_v = -ay / az
    pu_x = _ONE + a_u * bx
    pu_y = a_u * by
    pu_z = -bx / bz + a_u * bz
    pv_x = a_v * bx
    pv_y = _ONE + a_v * by
    pv_z = -by / bz + a_v * bz
    return (pu_y * pv_z - pu_z * pv_y, pu_z * pv_x - pu_x * pv_z, pu_x * pv_y - pu_y * pv_x)


# Selects rather than branches below, so that the texel loops vectorise.

@njit(**_INLINE)
def _unit(x, y, z):
    """``normalize``: unit length, a zero vector becoming U."""
    length = np.sqrt(x * x + y * y + z * z)
    some = length > _ZERO
    length = length if some else _ONE
    return x / length if some else _ZERO, y / length if some else _ZERO, \
        z / length if some else _ONE


@njit(**_INLINE)
def _hemisphere(sx, sy, sz, w):
    """``to_hemisphere`` on a row piece: a texel the layer changed (weight not 0) whose z
    fell below the floor is laid on the horizon (or becomes U); such texels are rare."""
    for k in range(w.size):
        if sz[k] < _FLOOR and w[k] != _ZERO:
            across = np.sqrt(sx[k] * sx[k] + sy[k] * sy[k])
            if across > _FLOOR:
                sx[k] *= _ACROSS / across
                sy[k] *= _ACROSS / across
                sz[k] = _FLOOR
            else:
                sx[k], sy[k], sz[k] = _ZERO, _ZERO, _ONE


@njit(**_INLINE)
def _layer_weights(w, dtype, start, count, weight, m8, m16, m32, tables, table):
    """Fill ``w[:count]`` with the layer's weight times its mask of dtype code ``dtype``
    from code ``start`` on (codes looked up in ``tables`` from ``table`` on)."""
    if dtype == 0:
        for j in range(count):
            w[j] = weight
    elif dtype == 1:
        for j in range(count):
            w[j] = tables[table + m8[start + j]] * weight
    elif dtype == 2:
        for j in range(count):
            w[j] = tables[table + m16[start + j]] * weight
    else:
        for j in range(count):
            w[j] = m32[start + j] * weight


@njit(**_INLINE)
def _texel(sx, sy, sz, ax, ay, az, w, j, raw):
    """The composite beneath and the weighted layer at texel ``j`` of a row piece; ``raw``
    (weight 1, no mask) takes the layer as it is, as ``weighted`` does."""
    wt = w[j]
    x, y, z = _unit(ax[j] * wt, ay[j] * wt, az[j])
    return sx[j], sy[j], sz[j], ax[j] if raw else x, ay[j] if raw else y, az[j] if raw else z


@njit(**_INLINE)
def _store(sx, sy, sz, w, j, bx, by, bz, combined):
    """Normalise the method's result and keep it where the weight is not 0."""
    x, y, z = _unit(combined[0], combined[1], combined[2])
    keep = w[j] == _ZERO
    sx[j] = bx if keep else x
    sy[j] = by if keep else y
    sz[j] = bz if keep else z


@njit(**_INLINE)
def _method(code, bx, by, bz, ax, ay, az):
    """The unnormalised result of the method whose ``kernel`` is ``code`` in
    :data:`facerig.maps.blend.METHODS` (a test holds each code to its method's function)."""
    if code == 0:  # average
        return _average(bx, by, bz, ax, ay, az)
    if code == 1:  # udn
        return _udn(bx, by, bz, ax, ay, az)
    if code == 2:  # compound
        return _compound(bx, by, bz, ax, ay, az)
    if code == 3:  # whiteout
        return _whiteout(bx, by, bz, ax, ay, az)
    if code == 4:  # derivative
        return _derivative(bx, by, bz, ax, ay, az)
    if code == 5:  # rnm
        return _rnm(bx, by, bz, ax, ay, az)
    return _surface(bx, by, bz, ax, ay, az)  # 6


@njit(**_INLINE)
def _blend_row(code, sx, sy, sz, ax, ay, az, w, raw):
    """One row piece of a tile: the layer (rows of its planes ``ax, ay, az``) over the
    composite (rows of the scratch planes ``sx, sy, sz``, updated) at weights ``w``."""
    for j in range(w.size):
        bx, by, bz, x, y, z = _texel(sx, sy, sz, ax, ay, az, w, j, raw)
        _store(sx, sy, sz, w, j, bx, by, bz, _method(code, bx, by, bz, x, y, z))
    _hemisphere(sx, sy, sz, w)


@njit(**_INLINE)
def _tile_box(tile, height, width, grid_cols):
    """First row and column, height and width of tile number ``tile``."""
    r0 = (tile // grid_cols) * TILE
    c0 = (tile % grid_cols) * TILE
    return r0, c0, min(TILE, height - r0), min(TILE, width - c0)


@njit(**_INLINE)
def _overlap(boxes, layer, r0, c0, th, tw):
    """Layer ``layer``'s box (row, col, height, width) and the rows ``i0:i1`` and columns
    ``j0:j1`` of the map it shares with the tile at ``r0, c0`` of ``th`` x ``tw``."""
    box_r, box_c, box_h, box_w = boxes[layer, 0], boxes[layer, 1], boxes[layer, 2], boxes[layer, 3]
    return (box_r, box_c, box_h, box_w, max(r0, box_r), min(r0 + th, box_r + box_h),
            max(c0, box_c), min(c0 + tw, box_c + box_w))


@njit(**_OPTIONS)
def _copy_tile(tile, flat, base, height, width, channels, grid_cols):
    """Tile number ``tile`` of ``base`` into ``flat`` (both HxWxC flattened, C =
    ``channels``), row by row."""
    r0, c0, th, tw = _tile_box(tile, height, width, grid_cols)
    for i in range(th):
        at = ((r0 + i) * width + c0) * channels
        flat[at:at + channels * tw] = base[at:at + channels * tw]


@njit(**_OPTIONS)
def _tile(n, flat, base, height, width, code, grid_cols, tiles, starts, order, boxes, weights,
          planes, offsets, mask_dtypes, mask_offsets, m8, m16, m32, tables, table_offsets):
    """Tile ``tiles[n]`` of ``base`` composited into ``flat`` (both HxWx3 flattened)."""
    r0, c0, th, tw = _tile_box(tiles[n], height, width, grid_cols)
    sx = np.empty((TILE, TILE), np.float32)  # the tile as x, y, z planes
    sy = np.empty((TILE, TILE), np.float32)
    sz = np.empty((TILE, TILE), np.float32)
    w = np.empty(TILE, np.float32)
    for i in range(th):
        at = ((r0 + i) * width + c0) * 3
        for j in range(tw):
            sx[i, j] = base[at + 3 * j]
            sy[i, j] = base[at + 3 * j + 1]
            sz[i, j] = base[at + 3 * j + 2]
    for k in range(starts[n], starts[n + 1]):
        layer = order[k]
        box_r, box_c, box_h, box_w, i0, i1, j0, j1 = _overlap(boxes, layer, r0, c0, th, tw)
        size = box_h * box_w
        count = j1 - j0
        raw = mask_dtypes[layer] == 0 and weights[layer] == _ONE
        cj, sj = j0 - box_c, j0 - c0  # the piece's first column in the box, in the tile
        for i in range(i0, i1):
            at = (i - box_r) * box_w + cj  # the row's first texel in the box
            _layer_weights(w, mask_dtypes[layer], mask_offsets[layer] + at, count,
                           weights[layer], m8, m16, m32, tables, table_offsets[layer])
            # 1-D contiguous views (row first, then columns), so the loops vectorise
            src = offsets[layer] + at
            _blend_row(code, sx[i - r0][sj:sj + count], sy[i - r0][sj:sj + count],
                       sz[i - r0][sj:sj + count], planes[src:src + count],
                       planes[src + size:src + size + count],
                       planes[src + 2 * size:src + 2 * size + count], w[:count], raw)
    for i in range(th):
        at = ((r0 + i) * width + c0) * 3
        for j in range(tw):
            flat[at + 3 * j] = sx[i, j]
            flat[at + 3 * j + 1] = sy[i, j]
            flat[at + 3 * j + 2] = sz[i, j]


@njit(parallel=True, **_OPTIONS)
def fused_normals(out, base, code, grid_cols, tiles, idle, starts, order, boxes, weights, planes,
                  offsets, mask_dtypes, mask_offsets, m8, m16, m32, tables, table_offsets):
    """The frame into ``out`` (HxWx3): ``base`` (HxWx3) with the listed tiles composited by
    the method whose kernel code is ``code``, the tiles ``idle`` copied as they are
    (together, every tile of the map).

    ``grid_cols`` to ``weights`` are a :class:`~facerig.engine.packed.Schedule` and
    ``mask_dtypes`` to ``table_offsets`` a :class:`~facerig.engine.packed.MaskArrays`, which
    say what each holds. Tile ``tiles[n]`` (numbered row-major on a grid ``grid_cols``
    wide) has the active layers ``order[starts[n]:starts[n+1]]``, in stack order; layer
    ``l``'s normals are x, y, z planes of its box from ``planes[offsets[l]]`` on.
    """
    height, width = out.shape[0], out.shape[1]
    flat, source = out.reshape(-1), base.reshape(-1)
    for n in prange(tiles.size):
        _tile(n, flat, source, height, width, code, grid_cols, tiles, starts, order, boxes,
              weights, planes, offsets, mask_dtypes, mask_offsets, m8, m16, m32, tables,
              table_offsets)
    for n in prange(idle.size):
        _copy_tile(idle[n], flat, source, height, width, 3, grid_cols)
