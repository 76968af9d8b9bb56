"""BC4 blocks (one channel) and BC5 (two), encoded with the nearest palette entry per
texel and refitted endpoints.

A BC4 block is 8 bytes: endpoints ``e0`` and ``e1`` (one byte each), then sixteen 3-bit
indices, texel ``i`` (row-major in the 4x4 block) at bit ``16 + 3 i`` of the little-endian
64-bit word. When ``e0 > e1`` the palette holds eight levels, ``e0``, ``e1`` and
``((7 - k) e0 + k e1) / 7`` for indices ``k + 1``, k = 1..6; otherwise six, ``e0``, ``e1``
and ``((5 - k) e0 + k e1) / 5`` for k = 1..4, then 0 and 255 (Microsoft, "Block
Compression (Direct3D 10)", BC4: https://learn.microsoft.com/windows/win32/direct3d10/
d3d10-graphics-programming-guide-resources-block-compression#bc4). BC5 is two BC4 blocks
per 4x4 texels, red first.

Direct3D interpolates in float; software decoders round the levels their own ways
(texture2ddecoder and bcdec truncate, OpenImageIO's bcdec adds 1 before it truncates), all
within a level of the exact value. This encoder scores against the exact palette, kept in
integers by counting in 1/35 of a level (a step of 1/7 is 5 units, 1/5 is 7), so it favours
no decoder.

The score of a pair is the block's largest texel error, then its sum of squared errors:
a normal map's visible flaw is its worst texel. Each block starts, in the eight-level
mode, from its minimum and maximum and from those ends moved one level out (a level past
either end left unused fits some blocks better), and in the six-level mode from the
minimum and maximum of the texels 0 and 255 do not already serve; each start is refitted
:data:`REFITS` times (nearest indices, then the endpoints that fit them best in least
squares, rounded), and the pairs within :data:`RADIUS` of the best are tried. A block
then more than :data:`MARGIN` (1 level) off is searched, over every pair that could beat
it by more than a level, with bounds that skip the rest (see ``bc4_kernel._search``), so
every block ends within a level of the best any pair gives. :func:`exhaustive` tries all 65,536 pairs, for tests and benchmarks.

:func:`encode_blocks` runs the numba kernel (:mod:`facerig.gamekit.bc4_kernel`, imported
when first used) or, with ``compiled=False``, this module's numpy version of the same
steps, which gives the same blocks.
"""

from __future__ import annotations

import functools

import numpy as np

from facerig.errors import InputError

__all__ = ["UNITS", "REFITS", "RADIUS", "MARGIN", "blocks_of", "encode_blocks",
           "encode", "unpack", "palette", "texel_errors", "pair_order", "exhaustive"]

#: Errors are counted in 1/UNITS of a level: both modes' palettes are whole units.
UNITS = 35
#: Least-squares refits of each start, and how far (codes) around the best pair to look.
REFITS = 3
RADIUS = 1
#: Blocks whose largest error passes MARGIN (1 level) are searched for any pair more than
#: MARGIN better: every block ends within MARGIN of the best pair.
MARGIN = UNITS
#: The score's weight on the largest error, above any sum of squares of a block.
_MAX_WEIGHT = 16 * (UNITS * 255) ** 2 + 1
#: Where each texel's 3-bit index starts in a block's 64-bit word.
_SHIFTS = np.arange(16, dtype=np.uint64) * np.uint64(3) + np.uint64(16)


def blocks_of(codes: np.ndarray) -> np.ndarray:
    """An HxW map of uint8 codes (sides multiples of 4) as (blocks, 16) texels, blocks and
    texels row-major."""
    height, width = codes.shape
    if height % 4 or width % 4:
        raise InputError(f"a {width}x{height} map is not whole 4x4 blocks")
    return np.ascontiguousarray(codes.reshape(height // 4, 4, width // 4, 4)
                                .transpose(0, 2, 1, 3).reshape(-1, 16))


def texel_errors(texels: np.ndarray, e0: np.ndarray, e1: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For (..., 16) ``texels`` and endpoints (...): each texel's nearest palette index,
    its error in 1/UNITS level, and ``j``, its step from ``e1`` towards ``e0`` on the
    interpolated line (-1 where 0 or 255 is nearer)."""
    x = np.asarray(texels, dtype=np.int64)
    e0 = np.asarray(e0, dtype=np.int64)[..., None]
    e1 = np.asarray(e1, dtype=np.int64)[..., None]
    steps = np.where(e0 > e1, 7, 5)
    span = e0 - e1
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = steps / span
        j = np.where(span == 0, steps,
                     np.clip(np.floor((x - e1) * scale + 0.5), 0, steps)).astype(np.int64)
    error = np.abs(UNITS * x - (UNITS // steps) * (j * e0 + (steps - j) * e1))
    index = np.where(j == steps, 0, np.where(j == 0, 1, 1 + steps - j))
    six = steps == 5
    for extreme, code in ((0, 6), (255, 7)):
        nearer = six & (UNITS * np.abs(x - extreme) < error)
        error = np.where(nearer, UNITS * np.abs(x - extreme), error)
        index = np.where(nearer, code, index)
        j = np.where(nearer, -1, j)
    return index, error, j


def _score(error: np.ndarray) -> np.ndarray:
    return error.max(axis=-1) * _MAX_WEIGHT + (error * error).sum(axis=-1)


def _refit(texels: np.ndarray, e0: np.ndarray, e1: np.ndarray, j: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """The endpoints that fit the texels on their steps ``j`` best in least squares,
    rounded; the old ones where the steps do not fix a line."""
    steps = np.where(e0 > e1, 7, 5)[:, None]
    on = j >= 0
    w0, w1 = np.where(on, j, 0), np.where(on, steps - j, 0)
    x = texels.astype(np.int64)
    a, b, c = (w0 * w0).sum(1), (w0 * w1).sum(1), (w1 * w1).sum(1)
    x0, x1 = (w0 * x).sum(1) * steps[:, 0], (w1 * x).sum(1) * steps[:, 0]
    det = a * c - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        f0 = np.floor((x0 * c - x1 * b) / det + 0.5)
        f1 = np.floor((a * x1 - b * x0) / det + 0.5)
    fixed = det != 0
    return (np.where(fixed, np.clip(f0, 0, 255), e0).astype(np.int64),
            np.where(fixed, np.clip(f1, 0, 255), e1).astype(np.int64))


def _lower(found: tuple[np.ndarray, ...], kept: tuple[np.ndarray, ...]
           ) -> tuple[np.ndarray, ...]:
    """Per block, ``found`` (score, e0, e1) where it scores below ``kept``, else ``kept``."""
    better = found[0] < kept[0]
    return tuple(np.where(better, f, k) for f, k in zip(found, kept))


def _refined(x: np.ndarray, e0: np.ndarray, e1: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The best (score, e0, e1) of each block's start and its REFITS refits."""
    best = (np.full(len(x), np.iinfo(np.int64).max), e0, e1)
    for step in range(REFITS + 1):
        if step:
            e0, e1 = _refit(x, e0, e1, j)
        _, error, j = texel_errors(x, e0, e1)
        best = _lower((_score(error), e0, e1), best)
    return best


def _window(x: np.ndarray, best: np.ndarray, centre0: np.ndarray, centre1: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The best of the centres (scoring ``best``) and the pairs within RADIUS of them."""
    kept = (best, centre0, centre1)
    for d0 in range(-RADIUS, RADIUS + 1):
        for d1 in range(-RADIUS, RADIUS + 1):
            e0, e1 = np.clip(centre0 + d0, 0, 255), np.clip(centre1 + d1, 0, 255)
            kept = _lower((_score(texel_errors(x, e0, e1)[1]), e0, e1), kept)
    return kept


@functools.cache
def pair_order() -> tuple[np.ndarray, np.ndarray]:
    """All 65,536 endpoint pairs (e0, e1, read-only) in the order the search walks them:
    eight-level mode by difference d = 1..255, then six-level by d = 0..255, each by its
    lower endpoint."""
    pairs = [(low + d, low) for d in range(1, 256) for low in range(256 - d)]
    pairs += [(low, low + d) for d in range(256) for low in range(256 - d)]
    e0, e1 = np.array(pairs, dtype=np.int64).T.copy()
    e0.flags.writeable = e1.flags.writeable = False
    return e0, e1


def _tops(texels: np.ndarray) -> np.ndarray:
    """The largest texel error (1/UNITS level) of one block under each pair of
    :func:`pair_order`, in that order."""
    e0, e1 = pair_order()
    return texel_errors(np.broadcast_to(texels, (len(e0), 16)), e0, e1)[1].max(axis=1)


def _search(x: np.ndarray, worst: int, e0: int, e1: int) -> tuple[int, int]:
    """Walk :func:`pair_order`, taking each pair whose largest error is more than MARGIN
    below the best so far (``worst``, of ``(e0, e1)``)."""
    order0, order1 = pair_order()
    tops = _tops(x)
    at = -1
    while True:
        ahead = np.nonzero(tops[at + 1:] < worst - MARGIN)[0]
        if not len(ahead):
            return e0, e1
        at += 1 + int(ahead[0])
        worst, e0, e1 = int(tops[at]), int(order0[at]), int(order1[at])


def _encode_numpy(texels: np.ndarray) -> np.ndarray:
    x = texels.astype(np.int64)
    high, low = x.max(1), x.min(1)
    step = (high - low) / 6  # one level past either end: the lowest or highest unused
    eight = _refined(x, high, low)
    for e0, e1 in ((high, np.floor(low - step + 0.5)), (np.floor(high + step + 0.5), low)):
        eight = _lower(_refined(x, np.minimum(e0, 255).astype(np.int64),
                                np.maximum(e1, 0).astype(np.int64)), eight)
    reach = (eight[0] // _MAX_WEIGHT)[:, None]
    served = (UNITS * x > reach) & (UNITS * (255 - x) > reach)
    some = served.any(1)
    six = _refined(x, np.where(some, np.where(served, x, 255).min(1), 0),
                   np.where(some, np.where(served, x, 0).max(1), 0))
    best, best0, best1 = _window(x, *_lower(six, eight))
    for n in np.nonzero(best // _MAX_WEIGHT > MARGIN)[0]:
        e0, e1 = _search(x[n], int(best[n] // _MAX_WEIGHT), int(best0[n]), int(best1[n]))
        if (e0, e1) != (best0[n], best1[n]):  # a pair the search took: its own window
            score = _score(texel_errors(x[n:n + 1], e0, e1)[1])
            found = _window(x[n:n + 1], score, np.array([e0]), np.array([e1]))
            best0[n], best1[n] = found[1][0], found[2][0]
    index, _, _ = texel_errors(x, best0, best1)
    return _pack(best0, best1, index)


def _pack(e0: np.ndarray, e1: np.ndarray, index: np.ndarray) -> np.ndarray:
    bits = (index.astype(np.uint64) << _SHIFTS).sum(axis=-1, dtype=np.uint64)
    return e0.astype(np.uint64) | (e1.astype(np.uint64) << np.uint64(8)) | bits


def encode_blocks(texels: np.ndarray, *, compiled: bool = True) -> np.ndarray:
    """(blocks, 16) uint8 texels as BC4 blocks, each a uint64 (its 8 bytes, little-endian).

    ``compiled`` runs the numba kernel; False runs the numpy steps, which give the same
    blocks.
    """
    texels = np.asarray(texels)
    if texels.dtype != np.uint8 or texels.ndim != 2 or texels.shape[1] != 16:
        raise InputError(f"texels must be (blocks, 16) uint8, not {texels.shape} "
                         f"{texels.dtype}")
    if not compiled:
        return _encode_numpy(texels)
    from facerig.gamekit.bc4_kernel import encode_kernel

    out = np.empty(len(texels), dtype=np.uint64)
    encode_kernel(np.ascontiguousarray(texels), REFITS, RADIUS, MARGIN, out)
    return out


def encode(codes: np.ndarray, *, compiled: bool = True) -> bytes:
    """An HxWxC map of uint8 codes (sides multiples of 4) as BC4 (C = 1) or BC5 (C = 2)
    data: per 4x4 block, row-major, one BC4 block per channel in channel order."""
    codes = np.asarray(codes)
    if codes.dtype != np.uint8 or codes.ndim != 3 or codes.shape[2] not in (1, 2):
        raise InputError(f"codes must be HxWx1 or HxWx2 uint8, not {codes.shape} "
                         f"{codes.dtype}")
    channels = [blocks_of(codes[..., c]) for c in range(codes.shape[2])]
    blocks = encode_blocks(np.concatenate(channels), compiled=compiled)
    return blocks.reshape(len(channels), -1).T.astype("<u8").tobytes()


def unpack(blocks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """BC4 blocks (uint64) as their endpoints ``e0``, ``e1`` and (blocks, 16) indices."""
    blocks = np.asarray(blocks, dtype=np.uint64)
    index = (blocks[:, None] >> _SHIFTS) & np.uint64(7)
    return ((blocks & np.uint64(255)).astype(np.int64),
            ((blocks >> np.uint64(8)) & np.uint64(255)).astype(np.int64),
            index.astype(np.int64))


def palette(e0: np.ndarray, e1: np.ndarray) -> np.ndarray:
    """The exact palette (levels of 255, float64) of endpoints (...): (..., 8)."""
    e0 = np.asarray(e0, dtype=np.float64)[..., None]
    e1 = np.asarray(e1, dtype=np.float64)[..., None]
    k = np.arange(8)
    eight = ((8 - k) * e0 + (k - 1) * e1) / 7
    six = np.where(k == 6, 0.0, np.where(k == 7, 255.0, ((6 - k) * e0 + (k - 1) * e1) / 5))
    out = np.where(e0 > e1, eight, six)
    out[..., 0], out[..., 1] = e0[..., 0], e1[..., 0]
    return out


def exhaustive(texels: np.ndarray) -> int:
    """The least largest texel error (1/UNITS level) any endpoint pair gives one block of
    16 texels, over all 65,536 pairs with nearest indices."""
    return int(_tops(texels).min())
