"""The BC4 encoder's compiled pass (numba, ``parallel=True``, ``cache=True``): the steps of
:func:`facerig.gamekit.bc4._encode_numpy` block by block, chunks of blocks in parallel.

Integer arithmetic throughout but for the float64 steps the numpy version makes (a texel's
step along the line, a refit's endpoints, the starts one level out), made in the same
order without fast-math, and the search walks the pairs in the same order and takes the
same ones, so the blocks are the same bits; a test holds the two equal. This module
imports numba: import it only inside the function that encodes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from facerig.gamekit.bc4 import UNITS, _MAX_WEIGHT

__all__ = ["encode_kernel"]

_OPTIONS = dict(cache=True, fastmath=False, error_model="numpy")
#: Blocks a thread encodes with one set of scratch arrays.
_CHUNK = 4096


@njit(inline="always", **_OPTIONS)
def _nearest(x: int, e0: int, e1: int, steps: int, scale: float) -> tuple[int, int, int]:
    """One texel's palette index, error (1/UNITS level) and step (-1 for 0 or 255)."""
    if e0 == e1:
        j = steps
    else:
        j = int(min(max(math.floor((x - e1) * scale + 0.5), 0.0), float(steps)))
    error = abs(UNITS * x - (UNITS // steps) * (j * e0 + (steps - j) * e1))
    index = 0 if j == steps else (1 if j == 0 else 1 + steps - j)
    if steps == 5:
        if UNITS * x < error:
            error, index, j = UNITS * x, 6, -1
        if UNITS * (255 - x) < error:
            error, index, j = UNITS * (255 - x), 7, -1
    return index, error, j


@njit(**_OPTIONS)
def _evaluate(x: np.ndarray, e0: int, e1: int, j: np.ndarray) -> int:
    """The score of endpoints ``(e0, e1)`` on texels ``x``; each texel's step into ``j``."""
    steps = 7 if e0 > e1 else 5
    scale = steps / (e0 - e1) if e0 != e1 else 0.0
    worst = 0
    squares = 0
    for i in range(16):
        _, error, j[i] = _nearest(x[i], e0, e1, steps, scale)
        worst = max(worst, error)
        squares += error * error
    return worst * _MAX_WEIGHT + squares


@njit(**_OPTIONS)
def _refit(x: np.ndarray, e0: int, e1: int, j: np.ndarray) -> tuple[int, int]:
    steps = 7 if e0 > e1 else 5
    a = b = c = x0 = x1 = 0
    for i in range(16):
        if j[i] >= 0:
            w0, w1 = j[i], steps - j[i]
            a += w0 * w0
            b += w0 * w1
            c += w1 * w1
            x0 += w0 * x[i]
            x1 += w1 * x[i]
    x0 *= steps
    x1 *= steps
    det = a * c - b * b
    if det == 0:
        return e0, e1
    f0 = math.floor((x0 * c - x1 * b) / det + 0.5)
    f1 = math.floor((a * x1 - b * x0) / det + 0.5)
    return int(min(max(f0, 0.0), 255.0)), int(min(max(f1, 0.0), 255.0))


@njit(**_OPTIONS)
def _window(x: np.ndarray, j: np.ndarray, best: int, centre0: int, centre1: int, radius: int
            ) -> tuple[int, int, int]:
    """The best of the centre (scoring ``best``) and the pairs within ``radius`` of it."""
    best0, best1 = centre0, centre1
    for e0 in range(max(centre0 - radius, 0), min(centre0 + radius, 255) + 1):
        for e1 in range(max(centre1 - radius, 0), min(centre1 + radius, 255) + 1):
            if e0 == centre0 and e1 == centre1:
                continue
            score = _evaluate(x, e0, e1, j)
            if score < best:
                best, best0, best1 = score, e0, e1
    return best, best0, best1


@njit(**_OPTIONS)
def _refined(x: np.ndarray, j: np.ndarray, e0: int, e1: int, refits: int
             ) -> tuple[int, int, int]:
    """The best of endpoints ``(e0, e1)`` and their ``refits`` refits: (score, e0, e1).
    A refit that returns its own pair ends them: the rest would repeat it."""
    best, best0, best1 = _evaluate(x, e0, e1, j), e0, e1
    for _ in range(refits):
        f0, f1 = _refit(x, e0, e1, j)
        if f0 == e0 and f1 == e1:
            break
        e0, e1 = f0, f1
        score = _evaluate(x, e0, e1, j)
        if score < best:
            best, best0, best1 = score, e0, e1
    return best, best0, best1


@njit(**_OPTIONS)
def _within(x: np.ndarray, e0: int, e1: int, limit: int, order: np.ndarray) -> int:
    """The largest texel error of ``(e0, e1)`` if none passes ``limit``, else -1. Texels
    are tried in ``order``, and the first to fail moves to its front: the texel one pair
    fails on, the next pair usually fails on too."""
    steps = 7 if e0 > e1 else 5
    scale = steps / (e0 - e1) if e0 != e1 else 0.0
    top = 0
    for n in range(16):
        i = order[n]
        _, error, _ = _nearest(x[i], e0, e1, steps, scale)
        if error > limit:
            for k in range(n, 0, -1):
                order[k] = order[k - 1]
            order[0] = i
            return -1
        top = max(top, error)
    return top


@njit(**_OPTIONS)
def _served(x: int, worst: int, six: bool) -> bool:
    """Whether a texel needs the line between e0 and e1 (in six-level mode, 0 and 255 serve
    those within ``worst``)."""
    return not six or (UNITS * x > worst and UNITS * (255 - x) > worst)


@njit(**_OPTIONS)
def _bounds(values: np.ndarray, limit: int, six: bool, gaps: np.ndarray
            ) -> tuple[int, int, int]:
    """The lowest and highest of the sorted texels ``values`` the line must serve within
    ``limit``, and into ``gaps`` the gaps between those it serves; returns (low, high,
    number of gaps), (255, 0, 0) when it serves none."""
    low, high, count = 255, 0, 0
    previous = -1
    for i in range(16):
        if _served(values[i], limit, six):
            if previous < 0:
                low = values[i]
            elif values[i] > previous:
                gaps[count] = values[i] - previous
                count += 1
            previous = high = values[i]
    return low, high, count


@njit(**_OPTIONS)
def _room(gaps: np.ndarray, count: int, d: int, steps: int, limit: int, needed: int
          ) -> bool:
    """Whether the gaps can hold the texel-free stretches (s - 2 r long, s apart) of
    ``needed`` of a line's steps (d over ``steps``)."""
    stretch = UNITS * d - 2 * limit * steps  # in 1/(UNITS steps) of a level
    if stretch <= 0:
        return True
    room = 0
    for k in range(count):
        free = UNITS * steps * gaps[k]
        if free >= stretch:
            room += (free - stretch) // (UNITS * d) + 1
            if room >= needed:
                return True
    return False


@njit(**_OPTIONS)
def _coverable(values: np.ndarray, limit: int) -> bool:
    """Whether 8 levels, anywhere, could keep every texel (``values``, sorted) within
    ``limit``: a palette has at most 8, so where they cannot, no pair can."""
    levels = 0
    i = 0
    while i < 16:
        levels += 1
        reach = UNITS * values[i] + 2 * limit
        while i < 16 and UNITS * values[i] <= reach:
            i += 1
    return levels <= 8


@njit(**_OPTIONS)
def _search(x: np.ndarray, worst: int, best0: int, best1: int, margin: int,
            order: np.ndarray, values: np.ndarray, gaps: np.ndarray) -> tuple[int, int]:
    """Walk the pairs in :func:`facerig.gamekit.bc4.pair_order`, taking each whose largest
    error is more than ``margin`` below the best so far (``worst``, of ``(best0,
    best1)``), and skipping those that cannot be.

    With r the largest error a pair may have: the line's levels lie from b to b + d
    (d = |e0 - e1|) in steps of s = d / 7 or d / 5, so the lowest texel it serves needs
    b <= low + r and the highest b >= high - d - r, hence d >= high - low - 2 r; where it
    serves more than one level (high - low > 2 r), the levels it uses span at least
    (high - low - 2 r) / s steps, and each step leaves a stretch of s - 2 r that no
    texel may fall in: the gaps between the sorted texels must hold them all.
    """
    for i in range(16):  # sorted, for the bounds
        k = i
        while k > 0 and values[k - 1] > x[i]:
            values[k] = values[k - 1]
            k -= 1
        values[k] = x[i]
    if not _coverable(values, worst - margin - 1):
        return best0, best1
    for mode in range(2):
        steps, six = (7, False) if mode == 0 else (5, True)
        d = 1 if mode == 0 else 0
        seen = -1
        while d < 256:
            limit = worst - margin - 1
            if limit < 0:
                return best0, best1
            if limit != seen:
                low, high, count = _bounds(values, limit, six, gaps)
                widest = 0
                for k in range(count):
                    widest = max(widest, gaps[k])
                seen = limit
            spread = UNITS * (high - low) - 2 * limit
            if spread > 0:
                d = max(d, -(-spread // UNITS))
                if d > 255:
                    break
                if UNITS * steps * widest < UNITS * d - 2 * limit * steps:
                    break  # no gap holds one stretch, nor will at a larger d
                if not _room(gaps, count, d, steps, limit, -(-spread * steps // (UNITS * d))):
                    d += 1
                    continue
            first = max(0, -((limit - UNITS * (high - d)) // UNITS))
            last = min(255 - d, (UNITS * low + limit) // UNITS)
            for b in range(first, last + 1):
                e0, e1 = (b + d, b) if mode == 0 else (b, b + d)
                top = _within(x, e0, e1, limit, order)
                if top >= 0:
                    worst, best0, best1 = top, e0, e1
                    limit = worst - margin - 1
                    if limit < 0:
                        return best0, best1
            d += 1
    return best0, best1


@njit(**_OPTIONS)
def _encode_block(x: np.ndarray, j: np.ndarray, order: np.ndarray, values: np.ndarray,
                  gaps: np.ndarray, refits: int, radius: int, margin: int) -> np.uint64:
    high, low = 0, 255
    for i in range(16):
        high, low = max(high, x[i]), min(low, x[i])
    eight = _refined(x, j, high, low, refits)
    step = (high - low) / 6  # one level past either end: the lowest or highest unused
    for e0, e1 in ((high, math.floor(low - step + 0.5)), (math.floor(high + step + 0.5), low)):
        found = _refined(x, j, min(int(e0), 255), max(int(e1), 0), refits)
        if found[0] < eight[0]:
            eight = found
    inner_low, inner_high = 255, 0
    for i in range(16):
        if _served(x[i], eight[0] // _MAX_WEIGHT, True):
            inner_low, inner_high = min(inner_low, x[i]), max(inner_high, x[i])
    if inner_low > inner_high:
        inner_low = inner_high = 0
    six = _refined(x, j, inner_low, inner_high, refits)
    best, best0, best1 = six if six[0] < eight[0] else eight
    best, best0, best1 = _window(x, j, best, best0, best1, radius)
    if best // _MAX_WEIGHT > margin:  # else no pair can be more than margin better
        for i in range(16):
            order[i] = i
        found0, found1 = _search(x, best // _MAX_WEIGHT, best0, best1, margin, order, values,
                                 gaps)
        if found0 != best0 or found1 != best1:  # a pair the search took: its own window
            best, best0, best1 = _window(x, j, _evaluate(x, found0, found1, j), found0, found1,
                                         radius)
    steps = 7 if best0 > best1 else 5
    scale = steps / (best0 - best1) if best0 != best1 else 0.0
    block = np.uint64(best0) | (np.uint64(best1) << np.uint64(8))
    for i in range(16):
        index, _, _ = _nearest(x[i], best0, best1, steps, scale)
        block |= np.uint64(index) << np.uint64(16 + 3 * i)
    return block


@njit(parallel=True, **_OPTIONS)
def encode_kernel(texels: np.ndarray, refits: int, radius: int, margin: int, out: np.ndarray
                  ) -> None:
    """Encode (blocks, 16) uint8 ``texels`` into ``out`` (blocks,) uint64."""
    count = texels.shape[0]
    for chunk in prange((count + _CHUNK - 1) // _CHUNK):
        x = np.empty(16, dtype=np.int64)
        j = np.empty(16, dtype=np.int64)
        order = np.empty(16, dtype=np.int64)
        values = np.empty(16, dtype=np.int64)
        gaps = np.empty(16, dtype=np.int64)
        for n in range(chunk * _CHUNK, min(count, (chunk + 1) * _CHUNK)):
            for i in range(16):
                x[i] = texels[n, i]
            out[n] = _encode_block(x, j, order, values, gaps, refits, radius, margin)
