"""One frame's strain in two passes (numba, ``cache=True``): each triangle's area-weighted
normal summed at its corners, then per triangle the deformation gradient, the principal
stretches, the direction folds run across and whether it turned over. The maths, the
thresholds and the order of operations are the numpy reference's
(:meth:`facerig.heads.strain.StrainPlan.reference`), in float64; it runs serially for the
reason :mod:`facerig.heads.surface_kernel` gives. This module imports numba: import it
only inside the function that measures.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["frame_strain"]


@njit(cache=True, fastmath=False, error_model="numpy")
def frame_strain(vertices: np.ndarray, faces: np.ndarray, rest_inverse: np.ndarray,
                 across: np.ndarray, rest_valid: np.ndarray, rest_facing: np.ndarray,
                 degenerate: float, compression: np.ndarray, stretch: np.ndarray,
                 direction: np.ndarray, valid: np.ndarray, flipped: np.ndarray) -> None:
    """Fill ``compression``, ``stretch`` (F float64), ``direction`` (Fx2), ``valid`` and
    ``flipped`` (F bool) from the deformed ``vertices`` (Vx3 float64) of ``faces``
    (Fx3), each triangle's rest frame ``rest_inverse`` (D0^-1) and its frame to UV
    covector map ``across`` (Fx2x2 each)."""
    count = faces.shape[0]
    weighted = np.empty((count, 3))
    at_vertex = np.zeros((vertices.shape[0], 3))
    edges = np.empty((count, 2, 3))
    for f in range(count):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        for i in range(3):
            edges[f, 0, i] = vertices[b, i] - vertices[a, i]
            edges[f, 1, i] = vertices[c, i] - vertices[a, i]
        e1, e2 = edges[f, 0], edges[f, 1]
        n0 = e1[1] * e2[2] - e1[2] * e2[1]
        n1 = e1[2] * e2[0] - e1[0] * e2[2]
        n2 = e1[0] * e2[1] - e1[1] * e2[0]
        weighted[f, 0], weighted[f, 1], weighted[f, 2] = n0, n1, n2
        for k in range(3):
            v = faces[f, k]
            at_vertex[v, 0] += n0
            at_vertex[v, 1] += n1
            at_vertex[v, 2] += n2
    for f in range(count):
        e1, e2 = edges[f, 0], edges[f, 1]
        n0, n1, n2 = weighted[f, 0], weighted[f, 1], weighted[f, 2]
        area2 = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        s1 = s2 = s3 = 0.0
        for i in range(3):
            s1 += e1[i] * e1[i]
            s2 += e2[i] * e2[i]
            s3 += (e2[i] - e1[i]) * (e2[i] - e1[i])
        longest = max(s1, s2, s3)
        # F = D1 D0^-1 (3x2), C = F^T F (2x2 symmetric: p, q / q, r)
        r00, r01 = rest_inverse[f, 0, 0], rest_inverse[f, 0, 1]
        r10, r11 = rest_inverse[f, 1, 0], rest_inverse[f, 1, 1]
        p = q = r = 0.0
        for i in range(3):
            g0 = e1[i] * r00 + e2[i] * r10
            g1 = e1[i] * r01 + e2[i] * r11
            p += g0 * g0
            q += g0 * g1
            r += g1 * g1
        radius = math.hypot(0.5 * (p - r), q)
        l1 = 0.5 * (p + r) + radius
        ok = rest_valid[f] and area2 > degenerate * longest and l1 > 0.0
        valid[f] = ok
        if not ok:
            compression[f] = stretch[f] = 0.0
            direction[f, 0] = direction[f, 1] = 0.0
            flipped[f] = False
            continue
        l2 = (p * r - q * q) / l1
        # the eigenvector of l2: the better conditioned of (C - l2 I)'s two null-space forms
        x0, x1 = -q, p - l2
        y0, y1 = r - l2, -q
        if not x0 * x0 + x1 * x1 >= y0 * y0 + y1 * y1:
            x0, x1 = y0, y1
        if radius <= 1e-12 * max(l1, 1e-300):
            x0, x1 = 1.0, 0.0  # every direction is principal: the frame's first
        du = across[f, 0, 0] * x0 + across[f, 0, 1] * x1
        dv = across[f, 1, 0] * x0 + across[f, 1, 1] * x1
        length = max(math.sqrt(du * du + dv * dv), 1e-300)
        du, dv = du / length, dv / length
        if (du < 0.0) if abs(du) > 1e-12 else (dv < 0.0):
            du, dv = -du, -dv
        direction[f, 0], direction[f, 1] = du, dv
        scale = max(area2, 1e-300)
        around = 0.0
        for k in range(3):
            v = faces[f, k]
            around += (n0 * at_vertex[v, 0] + n1 * at_vertex[v, 1] + n2 * at_vertex[v, 2]) / scale
        flipped[f] = rest_facing[f] and around < 0.0
        compression[f] = max(0.0, -0.5 * math.log(l2))
        stretch[f] = max(0.0, 0.5 * math.log(l1))
