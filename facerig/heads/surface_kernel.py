"""One frame's normals and tangents in three passes (numba, ``cache=True``): corners
pooled into normal groups, tangents projected and pooled into the output vertices, each
output vertex's frame finished. The maths of :class:`facerig.heads.surface.SurfacePlan`'s
numpy reference, in float64, serial (accumulating corners into shared vertices is a
scatter that threads would race on). This module imports numba: import it only inside
the function that draws.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["frame_surface"]

_TINY = 1e-20


@njit(inline="always")
def _angle(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> float:
    """The angle between two vectors, each made unit as the reference does."""
    la = max(math.sqrt(ax * ax + ay * ay + az * az), _TINY)
    lb = max(math.sqrt(bx * bx + by * by + bz * bz), _TINY)
    cosine = (ax * bx + ay * by + az * bz) / (la * lb)
    return math.acos(min(1.0, max(-1.0, cosine)))


@njit(cache=True, fastmath=False, error_model="numpy")
def frame_surface(vertices: np.ndarray, source_faces: np.ndarray, groups: np.ndarray,
                  group_count: int, dv1: np.ndarray, dv2: np.ndarray, corner_out: np.ndarray,
                  out_source: np.ndarray, out_count: int, sign: np.ndarray,
                  positions: np.ndarray, normals: np.ndarray, tangents: np.ndarray) -> None:
    """Fill ``positions``, ``normals`` (Ox3 float32) and ``tangents`` (Ox4 float32) of the
    output vertices from source ``vertices`` (Vx3); see :class:`SurfacePlan`."""
    face_count = source_faces.shape[0]
    pooled = np.zeros((group_count, 3))
    angles = np.empty((face_count, 3))
    face_tangent = np.empty((face_count, 3))
    for f in range(face_count):
        a, b, c = source_faces[f, 0], source_faces[f, 1], source_faces[f, 2]
        e1x, e1y, e1z = (vertices[b, 0] - vertices[a, 0], vertices[b, 1] - vertices[a, 1],
                         vertices[b, 2] - vertices[a, 2])
        e2x, e2y, e2z = (vertices[c, 0] - vertices[a, 0], vertices[c, 1] - vertices[a, 1],
                         vertices[c, 2] - vertices[a, 2])
        e3x, e3y, e3z = e2x - e1x, e2y - e1y, e2z - e1z  # b -> c
        angles[f, 0] = _angle(e1x, e1y, e1z, e2x, e2y, e2z)
        angles[f, 1] = _angle(e3x, e3y, e3z, -e1x, -e1y, -e1z)
        angles[f, 2] = _angle(-e2x, -e2y, -e2z, -e3x, -e3y, -e3z)
        nx, ny, nz = e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x
        length = max(math.sqrt(nx * nx + ny * ny + nz * nz), _TINY)
        nx, ny, nz = nx / length, ny / length, nz / length
        for k in range(3):
            g = groups[source_faces[f, k]]
            pooled[g, 0] += nx * angles[f, k]
            pooled[g, 1] += ny * angles[f, k]
            pooled[g, 2] += nz * angles[f, k]
        tx = e1x * dv1[f] - e2x * dv2[f]
        ty = e1y * dv1[f] - e2y * dv2[f]
        tz = e1z * dv1[f] - e2z * dv2[f]
        length = max(math.sqrt(tx * tx + ty * ty + tz * tz), _TINY)
        face_tangent[f, 0], face_tangent[f, 1], face_tangent[f, 2] = (
            tx / length, ty / length, tz / length)
    for g in range(group_count):
        length = max(math.sqrt(pooled[g, 0] ** 2 + pooled[g, 1] ** 2 + pooled[g, 2] ** 2),
                     _TINY)
        pooled[g, 0] /= length
        pooled[g, 1] /= length
        pooled[g, 2] /= length
    sums = np.zeros((out_count, 3))
    for f in range(face_count):
        tx, ty, tz = face_tangent[f, 0], face_tangent[f, 1], face_tangent[f, 2]
        for k in range(3):
            g = groups[source_faces[f, k]]
            nx, ny, nz = pooled[g, 0], pooled[g, 1], pooled[g, 2]
            along = nx * tx + ny * ty + nz * tz
            px, py, pz = tx - nx * along, ty - ny * along, tz - nz * along
            length = max(math.sqrt(px * px + py * py + pz * pz), _TINY)
            o = corner_out[3 * f + k]
            sums[o, 0] += px / length * angles[f, k]
            sums[o, 1] += py / length * angles[f, k]
            sums[o, 2] += pz / length * angles[f, k]
    for o in range(out_count):
        s = out_source[o]
        g = groups[s]
        nx, ny, nz = pooled[g, 0], pooled[g, 1], pooled[g, 2]
        sx, sy, sz = sums[o, 0], sums[o, 1], sums[o, 2]
        along = nx * sx + ny * sy + nz * sz
        tx, ty, tz = sx - nx * along, sy - ny * along, sz - nz * along
        length = math.sqrt(tx * tx + ty * ty + tz * tz)
        if length < 1e-12:  # no UV extent here: any tangent in the surface
            if abs(nx) < 0.9:
                tx, ty, tz = 0.0, nz, -ny
            else:
                tx, ty, tz = -nz, 0.0, nx
            length = math.sqrt(tx * tx + ty * ty + tz * tz)
        length = max(length, _TINY)
        positions[o, 0], positions[o, 1], positions[o, 2] = (
            vertices[s, 0], vertices[s, 1], vertices[s, 2])
        normals[o, 0], normals[o, 1], normals[o, 2] = nx, ny, nz
        tangents[o, 0], tangents[o, 1], tangents[o, 2] = tx / length, ty / length, tz / length
        tangents[o, 3] = sign[o]
