"""Per-vertex tangent frames that match how tangent-space normal maps are baked.

Follows MikkTSpace (Mikkelsen, "Simulation of Wrinkled Surfaces Revisited", 2008; the
reference implementation Blender, xNormal, Substance and glTF use): each corner's tangent is
the face's ``dP/du`` projected onto the plane of the vertex normal, the corners of a vertex
are summed weighted by their angle, and corners are pooled only where they share the vertex
(so its position, normal and UV: vertices are already split at UV seams) and the same UV
orientation, so a mirrored UV island gets vertices of its own. The bitangent sign is in
``w``: the shader rebuilds ``B = w * cross(N, T)`` per pixel, as bakers do.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.errors import InputError

__all__ = ["SurfaceMesh", "weld_groups", "vertex_normals", "tangent_mesh", "SurfacePlan"]

_TINY = 1e-20


@dataclass(frozen=True)
class SurfaceMesh:
    """A triangle mesh ready to draw: one tangent frame and one UV per vertex."""

    positions: np.ndarray  # Vx3 float32
    normals: np.ndarray  # Vx3 float32, unit
    uv: np.ndarray  # Vx2 float32
    tangents: np.ndarray  # Vx4 float32: unit tangent, bitangent sign in w
    faces: np.ndarray  # Fx3 uint32, counter-clockwise seen from outside


def _unit(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(length, _TINY)


def _corner_angles(corners: np.ndarray) -> np.ndarray:
    """The angle (radians) of each corner of each triangle: Fx3 from Fx3x3 positions."""
    to_next = _unit(np.roll(corners, -1, axis=1) - corners)
    to_prev = _unit(np.roll(corners, 1, axis=1) - corners)
    return np.arccos(np.clip((to_next * to_prev).sum(axis=-1), -1.0, 1.0))


def weld_groups(positions: np.ndarray) -> np.ndarray:
    """Each vertex's group of vertices at the same position (to 1e-6): V int64 indices."""
    _, welded = np.unique(np.round(np.asarray(positions, np.float64), 6), axis=0,
                          return_inverse=True)
    return welded.reshape(-1)


def vertex_normals(positions: np.ndarray, faces: np.ndarray, *,
                   groups: np.ndarray | None = None) -> np.ndarray:
    """Angle-weighted smooth normals, pooled over vertices at the same position (or over
    ``groups``, one per vertex, where given), so a UV seam (where vertices are split)
    does not show as a crease in the shading."""
    positions = np.asarray(positions, dtype=np.float64)
    corners = positions[faces]
    face_normal = _unit(np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]))
    welded = weld_groups(positions) if groups is None else np.asarray(groups, np.int64)
    weighted = face_normal[:, None, :] * _corner_angles(corners)[..., None]
    sums = np.zeros((welded.max() + 1, 3))
    np.add.at(sums, welded[faces].reshape(-1), weighted.reshape(-1, 3))
    return _unit(sums[welded]).astype(np.float32)


def _perpendicular(n: np.ndarray) -> np.ndarray:
    """Some unit vector perpendicular to each unit ``n`` (for corners with no UV extent)."""
    axis = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    return _unit(np.cross(n, axis))


def tangent_mesh(
    positions: np.ndarray, faces: np.ndarray, uv: np.ndarray, normals: np.ndarray | None = None
) -> SurfaceMesh:
    """The mesh with MikkTSpace-style per-vertex tangents, vertices split where mirrored and
    unmirrored UV triangles meet. ``uv`` is per vertex (v up, glTF/OBJ style)."""
    positions = np.asarray(positions, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    uv = np.asarray(uv, dtype=np.float64)
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise InputError(f"expected Fx3 triangles, got an array of shape {faces.shape}")
    if uv.shape != (len(positions), 2):
        raise InputError(f"expected one UV per vertex ({len(positions)}x2), got {uv.shape}")
    normals = vertex_normals(positions, faces) if normals is None else _unit(
        np.asarray(normals, dtype=np.float64))

    corners, corner_uv = positions[faces], uv[faces]
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    d1, d2 = corner_uv[:, 1] - corner_uv[:, 0], corner_uv[:, 2] - corner_uv[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]  # twice the signed UV area
    flipped = det < 0
    has_extent = np.abs(det) > _TINY
    dp_du = (e1 * d2[:, 1:] - e2 * d1[:, 1:]) / np.where(has_extent, det, 1.0)[:, None]
    face_tangent = _unit(dp_du) * has_extent[:, None]

    corner_normal = normals[faces]  # Fx3x3
    projected = face_tangent[:, None, :] - corner_normal * (
        (corner_normal * face_tangent[:, None, :]).sum(axis=-1, keepdims=True))
    contribution = _unit(projected) * _corner_angles(corners)[..., None]

    # one output vertex per (input vertex, UV orientation) in use
    keys = faces * 2 + flipped[:, None]
    unique_keys, inverse = np.unique(keys.reshape(-1), return_inverse=True)
    sums = np.zeros((len(unique_keys), 3))
    np.add.at(sums, inverse, contribution.reshape(-1, 3))
    source = unique_keys // 2
    out_normals = normals[source]
    tangent = sums - out_normals * (sums * out_normals).sum(axis=-1, keepdims=True)
    empty = np.linalg.norm(tangent, axis=-1) < 1e-12
    tangent[empty] = _perpendicular(out_normals[empty])
    sign = np.where(unique_keys % 2 == 1, -1.0, 1.0)
    return SurfaceMesh(
        positions=positions[source].astype(np.float32),
        normals=out_normals.astype(np.float32),
        uv=uv[source].astype(np.float32),
        tangents=np.column_stack([_unit(tangent), sign]).astype(np.float32),
        faces=inverse.reshape(-1, 3).astype(np.uint32),
    )


def _lists(owner: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Each of ``count`` owners' items (the positions where ``owner`` names it, in order)
    as one list: owner ``i``'s are ``items[starts[i]:starts[i + 1]]``."""
    items = np.argsort(owner, kind="stable")
    starts = np.concatenate([[0], np.cumsum(np.bincount(owner, minlength=count))])
    return starts.astype(np.int64), items.astype(np.int64)


class SurfacePlan:
    """The frames of one deforming mesh, drawn fast: what does not move (the triangles'
    UVs, which corners pool into which normal and tangent, the split where UVs mirror) is
    found once, and each frame costs only its geometry (:meth:`__call__`). The result is
    :func:`tangent_mesh`'s, with normals pooled over ``groups`` of source vertices.

    ``faces`` index render vertices, ``vertex_source`` maps each to a source vertex (the
    vertices a frame gives), ``uv`` is per render vertex and ``groups`` gives each source
    vertex the group whose vertices share one normal.
    """

    def __init__(self, faces: np.ndarray, vertex_source: np.ndarray, uv: np.ndarray,
                 groups: np.ndarray) -> None:
        faces = np.asarray(faces, np.int64)
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
            raise InputError(f"expected Fx3 triangles, got an array of shape {faces.shape}")
        uv = np.asarray(uv, np.float64)
        self.vertex_source = np.asarray(vertex_source, np.int64)
        self.render_faces, self.render_uv = faces, uv
        self.source_faces = self.vertex_source[faces]
        self.groups = np.asarray(groups, np.int64)
        self.group_starts, self.group_corners = _lists(
            self.groups[self.source_faces].reshape(-1), int(self.groups.max()) + 1)
        corner_uv = uv[faces]
        d1, d2 = corner_uv[:, 1] - corner_uv[:, 0], corner_uv[:, 2] - corner_uv[:, 0]
        det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]  # twice the signed UV area
        has_extent = np.abs(det) > _TINY
        scale = np.where(has_extent, 1.0 / np.where(has_extent, det, 1.0), 0.0)
        self.dv1, self.dv2 = d2[:, 1] * scale, d1[:, 1] * scale
        keys = faces * 2 + (det < 0)[:, None]
        unique_keys, inverse = np.unique(keys.reshape(-1), return_inverse=True)
        self.out_count = len(unique_keys)
        self.out_starts, self.out_corners = _lists(inverse.reshape(-1), self.out_count)
        render = unique_keys // 2
        self.out_source = self.vertex_source[render]
        self.uv = uv[render].astype(np.float32)
        self.sign = np.where(unique_keys % 2 == 1, -1.0, 1.0).astype(np.float32)
        self.faces = inverse.reshape(-1, 3).astype(np.uint32)

    def __call__(self, vertices: np.ndarray) -> SurfaceMesh:
        """The surface of one frame of source ``vertices`` (Vx3), by the compiled kernel."""
        from facerig.heads.surface_kernel import frame_surface

        vertices = np.ascontiguousarray(vertices, np.float64)
        positions = np.empty((self.out_count, 3), np.float32)
        normals = np.empty((self.out_count, 3), np.float32)
        tangents = np.empty((self.out_count, 4), np.float32)
        frame_surface(vertices, self.source_faces, self.groups, self.group_starts,
                      self.group_corners, self.dv1, self.dv2, self.out_starts,
                      self.out_corners, self.out_source, self.sign, positions, normals,
                      tangents)
        return SurfaceMesh(positions, normals, self.uv, tangents, self.faces)

    def reference(self, vertices: np.ndarray) -> SurfaceMesh:
        """The same surface by :func:`vertex_normals` and :func:`tangent_mesh` (numpy)."""
        vertices = np.asarray(vertices, np.float64)
        normals = vertex_normals(vertices, self.source_faces, groups=self.groups)
        return tangent_mesh(vertices[self.vertex_source], self.render_faces, self.render_uv,
                            normals=normals[self.vertex_source])
