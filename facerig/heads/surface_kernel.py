"""One frame's normals and tangents in three passes (numba, ``cache=True``): each
triangle's corner angles, normal and ``dP/du``; each normal group's corners gathered into
its normal; each output vertex's corners gathered into its tangent. Corners are gathered
through index lists fixed per mesh (:class:`facerig.heads.surface.SurfacePlan`), never
scattered, so each pass could run its items on threads in any order and give the same
sums. It runs serially: a frame is one task of a pipeline that already runs frames on
several processes (a turntable's ``--workers``), where threads inside each would only
compete for the cores (on 2 cores, 7 ms a frame serially, 13-36 ms on threads that then
slow what follows them). The maths is the numpy reference's
(:func:`~facerig.heads.surface.vertex_normals`, :func:`~facerig.heads.surface
.tangent_mesh`), in float64. This module imports numba: import it only inside the
function that draws.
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
                  group_starts: np.ndarray, group_corners: np.ndarray, dv1: np.ndarray,
                  dv2: np.ndarray, out_starts: np.ndarray, out_corners: np.ndarray,
                  out_source: np.ndarray, sign: np.ndarray, positions: np.ndarray,
                  normals: np.ndarray, tangents: np.ndarray) -> None:
    """Fill ``positions``, ``normals`` (Ox3 float32) and ``tangents`` (Ox4 float32) of the
    output vertices from source ``vertices`` (Vx3 float64). Corner ``c`` is corner
    ``c % 3`` of triangle ``c // 3``; group ``g``'s corners are
    ``group_corners[group_starts[g]:group_starts[g + 1]]``, an output vertex's likewise."""
    face_count = source_faces.shape[0]
    angles = np.empty(3 * face_count)
    face_normal = np.empty((face_count, 3))
    face_tangent = np.empty((face_count, 3))
    for f in range(face_count):
        a, b, c = source_faces[f, 0], source_faces[f, 1], source_faces[f, 2]
        e1x, e1y, e1z = (vertices[b, 0] - vertices[a, 0], vertices[b, 1] - vertices[a, 1],
                         vertices[b, 2] - vertices[a, 2])
        e2x, e2y, e2z = (vertices[c, 0] - vertices[a, 0], vertices[c, 1] - vertices[a, 1],
                         vertices[c, 2] - vertices[a, 2])
        e3x, e3y, e3z = e2x - e1x, e2y - e1y, e2z - e1z  # b -> c
        angles[3 * f] = _angle(e1x, e1y, e1z, e2x, e2y, e2z)
        angles[3 * f + 1] = _angle(e3x, e3y, e3z, -e1x, -e1y, -e1z)
        angles[3 * f + 2] = _angle(-e2x, -e2y, -e2z, -e3x, -e3y, -e3z)
        nx, ny, nz = e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x
        length = max(math.sqrt(nx * nx + ny * ny + nz * nz), _TINY)
        face_normal[f, 0], face_normal[f, 1], face_normal[f, 2] = (
            nx / length, ny / length, nz / length)
        tx = e1x * dv1[f] - e2x * dv2[f]
        ty = e1y * dv1[f] - e2y * dv2[f]
        tz = e1z * dv1[f] - e2z * dv2[f]
        length = max(math.sqrt(tx * tx + ty * ty + tz * tz), _TINY)
        face_tangent[f, 0], face_tangent[f, 1], face_tangent[f, 2] = (
            tx / length, ty / length, tz / length)

    group_count = group_starts.shape[0] - 1
    pooled = np.empty((group_count, 3))
    for g in range(group_count):
        sx = sy = sz = 0.0
        for i in range(group_starts[g], group_starts[g + 1]):
            corner = group_corners[i]
            f, w = corner // 3, angles[corner]
            sx += face_normal[f, 0] * w
            sy += face_normal[f, 1] * w
            sz += face_normal[f, 2] * w
        length = max(math.sqrt(sx * sx + sy * sy + sz * sz), _TINY)
        pooled[g, 0], pooled[g, 1], pooled[g, 2] = sx / length, sy / length, sz / length

    for o in range(out_starts.shape[0] - 1):
        s = out_source[o]
        g = groups[s]
        nx, ny, nz = pooled[g, 0], pooled[g, 1], pooled[g, 2]
        sx = sy = sz = 0.0
        for i in range(out_starts[o], out_starts[o + 1]):
            corner = out_corners[i]
            f, w = corner // 3, angles[corner]
            tx, ty, tz = face_tangent[f, 0], face_tangent[f, 1], face_tangent[f, 2]
            along = nx * tx + ny * ty + nz * tz
            px, py, pz = tx - nx * along, ty - ny * along, tz - nz * along
            length = max(math.sqrt(px * px + py * py + pz * pz), _TINY)
            sx += px / length * w
            sy += py / length * w
            sz += pz / length * w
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
