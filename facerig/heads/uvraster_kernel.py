"""The UV rasteriser's inner loop (numba, ``cache=True``): every triangle's texel-space
bounding box scanned for the texel centres it covers. Each edge's function is computed
from its two end points taken in one fixed order (the lesser point first), so the two
triangles sharing an edge get exactly opposite values and a centre on the edge goes to
exactly one of them by the top-left rule. This module imports numba: import it only
inside the function that rasterises (:mod:`facerig.heads.uvraster`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["cover"]


@njit(inline="always")
def _edge(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> float:
    """Twice the signed area of (a, b, p), exactly antisymmetric in a and b."""
    if ax < bx or (ax == bx and ay < by):
        return (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    return -((ax - bx) * (py - by) - (ay - by) * (px - bx))


@njit(inline="always")
def _owns(ax: float, ay: float, bx: float, by: float) -> bool:
    """Whether edge a -> b of a positively turning triangle keeps the centres on it: of an
    edge's two directions exactly one does."""
    return by < ay or (by == ay and bx > ax)


@njit(inline="always")
def _inside(w: float, ax: float, ay: float, bx: float, by: float) -> bool:
    return w > 0.0 or (w == 0.0 and _owns(ax, ay, bx, by))


@njit(cache=True, fastmath=False, error_model="numpy")
def cover(corners: np.ndarray, triangle: np.ndarray, barycentric: np.ndarray,
          other: np.ndarray) -> None:
    """Fill ``triangle`` (HxW int32, -1 beforehand) with the first triangle covering each
    texel centre, ``barycentric`` (HxWx3 float32) with the centre's coordinates in it and
    ``other`` (HxW int32, -1 beforehand) with the last other triangle covering it, from
    ``corners`` (Fx3x2 float64: each corner's column and row, texel centres at integers).
    Triangles with no area or a non-finite corner cover nothing."""
    height, width = triangle.shape
    for f in range(corners.shape[0]):
        x0, y0 = corners[f, 0, 0], corners[f, 0, 1]
        x1, y1 = corners[f, 1, 0], corners[f, 1, 1]
        x2, y2 = corners[f, 2, 0], corners[f, 2, 1]
        area = _edge(x0, y0, x1, y1, x2, y2)
        if not (abs(area) > 0.0 and math.isfinite(area)):
            continue
        i1, i2 = 1, 2
        if area < 0.0:  # turn it positively: swap corners 1 and 2
            x1, y1, x2, y2 = x2, y2, x1, y1
            i1, i2 = 2, 1
            area = -area
        top = max(0, int(math.ceil(min(y0, y1, y2))))
        bottom = min(height - 1, int(math.floor(max(y0, y1, y2))))
        left = max(0, int(math.ceil(min(x0, x1, x2))))
        right = min(width - 1, int(math.floor(max(x0, x1, x2))))
        for r in range(top, bottom + 1):
            py = float(r)
            for c in range(left, right + 1):
                px = float(c)
                w0 = _edge(x1, y1, x2, y2, px, py)  # opposite corner 0
                if not _inside(w0, x1, y1, x2, y2):
                    continue
                w1 = _edge(x2, y2, x0, y0, px, py)
                if not _inside(w1, x2, y2, x0, y0):
                    continue
                w2 = _edge(x0, y0, x1, y1, px, py)
                if not _inside(w2, x0, y0, x1, y1):
                    continue
                if triangle[r, c] >= 0:
                    other[r, c] = f
                    continue
                triangle[r, c] = f
                barycentric[r, c, 0] = w0 / area
                barycentric[r, c, i1] = w1 / area
                barycentric[r, c, i2] = w2 / area
