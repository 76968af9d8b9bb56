"""Surface strain of a deformation, per triangle: how much a blendshape (or a frame)
compresses and stretches the skin, and along which direction in UV space.

Continuum mechanics' measure (docs/conventions.md, "Surface strain"): with the neutral's
edge vectors in the triangle's own 2D tangent frame ``D0`` and the deformed edges ``D1``
(3x2), the deformation gradient ``F = D1 D0^-1`` gives the right Cauchy-Green tensor
``C = F^T F``, whose eigenvalues ``l1 >= l2`` are the squared principal stretches. Unlike
Source's per-flex displacement weights or Blender's summed edge-length changes, it is
exactly zero for any rigid motion and independent of the mesh's resolution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.errors import InputError
from facerig.heads.head import Head, deform

__all__ = ["Strain", "StrainPlan", "triangle_strain", "head_plan", "shape_strain"]

#: A triangle whose doubled area is at most this fraction of its squared longest edge (a
#: sliver with an angle under about 1e-9 rad), in the neutral or deformed, is degenerate.
DEGENERATE = 1e-9


@dataclass(frozen=True)
class Strain:
    """Per-triangle strain (float64, one row per triangle).

    ``compression`` is ``max(0, -ln s2)`` and ``stretch`` ``max(0, ln s1)``, where
    ``s1 >= s2`` are the principal stretch ratios (20 % longer: ``ln 1.2``).
    ``direction`` (Fx2, unit, sign chosen so ``u > 0``, or ``v > 0`` where ``u`` is 0)
    is the UV direction of greatest compression, the one folds run across: in the
    texture it is perpendicular to the image of the fold lines (the surface direction
    perpendicular to the greatest compression), so a fold's height gradient in UV lies
    along it. Where the UV map is conformal it is the compression direction's own
    image; under a sheared UV map the two differ and this is the one a texture needs.
    ``valid`` is False for degenerate triangles (zero area in the neutral or deformed, or
    no UV area), whose values are 0; ``flipped`` marks triangles the deformation turned
    over: facing against the triangles around them where the neutral faced with them
    (valid ones: their strain is measured, and a caller reports them).
    """

    compression: np.ndarray
    stretch: np.ndarray
    direction: np.ndarray
    valid: np.ndarray
    flipped: np.ndarray

    @property
    def degenerate(self) -> int:
        """How many triangles were skipped as degenerate."""
        return int(np.count_nonzero(~self.valid))


def _frames(edges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each triangle's orthonormal tangent frame (e1 along its first edge, e2 in its
    plane) and unit normal, from its two edge vectors (Fx2x3)."""
    e1 = edges[:, 0]
    normal = np.cross(e1, edges[:, 1])
    e1 = e1 / np.maximum(np.linalg.norm(e1, axis=1, keepdims=True), 1e-300)
    normal = normal / np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    return e1, np.cross(normal, e1), normal


def _edges(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    corners = np.asarray(positions, np.float64)[faces]
    return np.stack([corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]], axis=1)


def _flat(edges: np.ndarray) -> np.ndarray:
    """Per triangle, whether it is a sliver (:data:`DEGENERATE`)."""
    area2 = np.linalg.norm(np.cross(edges[:, 0], edges[:, 1]), axis=1)
    third = edges[:, 1] - edges[:, 0]
    longest = np.max([np.einsum("ij,ij->i", e, e) for e in (edges[:, 0], edges[:, 1], third)],
                     axis=0)
    return ~(area2 > DEGENERATE * longest)


def _facing(normal: np.ndarray, edges: np.ndarray, faces: np.ndarray, vertex_count: int
            ) -> np.ndarray:
    """Per triangle, its unit normal's dot with the area-weighted normals of the triangles
    around its corners: negative where it faces against its neighbourhood, turned over.
    Unlike a comparison with the neutral's normals, it holds under any rotation."""
    weighted = np.cross(edges[:, 0], edges[:, 1])
    around = np.zeros(len(faces))
    for axis in range(3):
        at_vertex = sum(np.bincount(faces[:, k], weighted[:, axis], vertex_count)
                        for k in range(3))
        around += normal[:, axis] * at_vertex[faces].sum(axis=1)
    return around


class StrainPlan:
    """What every deformation of one neutral shares: each triangle's rest frame ``D0^-1``
    and its map from that frame into UV space. Calling it with deformed positions gives
    their :class:`Strain`; built once per head, a frame costs a few array passes.

    ``positions`` are the neutral's vertices (Vx3), ``faces`` (Fx3) index them and
    ``uv_faces`` (Fx3x2) are each corner's UV.
    """

    def __init__(self, positions: np.ndarray, faces: np.ndarray, uv_faces: np.ndarray):
        positions = np.asarray(positions)
        faces = np.ascontiguousarray(faces, np.int64)
        uv_faces = np.asarray(uv_faces, np.float64)
        if faces.ndim != 2 or faces.shape[1] != 3:
            raise InputError(f"expected Fx3 triangles, got shape {faces.shape}")
        if uv_faces.shape != (len(faces), 3, 2):
            raise InputError(f"expected {len(faces)}x3x2 corner UVs, got shape {uv_faces.shape}")
        if faces.size and (faces.min() < 0 or faces.max() >= len(positions)):
            raise InputError(f"a triangle indexes a vertex outside 0..{len(positions) - 1}")
        self.faces, self.vertex_count = faces, len(positions)
        edges = _edges(positions, faces)
        e1, e2, self.normal = _frames(edges)
        d0 = np.stack([np.einsum("fkc,fc->fk", edges, e1),
                       np.einsum("fkc,fc->fk", edges, e2)], axis=1)  # rows: frame axis
        uv_edges = np.stack([uv_faces[:, 1] - uv_faces[:, 0], uv_faces[:, 2] - uv_faces[:, 0]],
                            axis=2)  # columns: edge
        uv_area2 = np.abs(uv_edges[:, 0, 0] * uv_edges[:, 1, 1]
                          - uv_edges[:, 0, 1] * uv_edges[:, 1, 0])
        uv_scale = np.max(np.abs(uv_edges), axis=(1, 2)) ** 2
        self.rest_valid = ~_flat(edges) & (uv_area2 > DEGENERATE * uv_scale)
        d0[~self.rest_valid] = np.eye(2)
        uv_edges[~self.rest_valid] = np.eye(2)
        self.rest_inverse = np.linalg.inv(d0)  # Fx2x2: frame coordinates -> edge weights
        # A UV gradient of a function along frame direction a is M^-T a, with M the
        # frame -> UV map: the UV direction folds run across (see Strain.direction).
        self.across = np.ascontiguousarray(
            np.swapaxes(np.linalg.inv(uv_edges @ self.rest_inverse), 1, 2))
        self.area = 0.5 * np.linalg.norm(np.cross(edges[:, 0], edges[:, 1]), axis=1)
        self.rest_facing = _facing(self.normal, edges, faces, len(positions)) > 0


    def _checked(self, deformed: np.ndarray) -> np.ndarray:
        deformed = np.asarray(deformed, np.float64)
        if deformed.shape != (self.vertex_count, 3):
            raise InputError(f"{deformed.shape} deformed vertices for a mesh of "
                             f"({self.vertex_count}, 3)")
        return deformed

    def __call__(self, deformed: np.ndarray) -> Strain:
        """The strain of ``deformed`` (Vx3), by the numba kernel
        (:mod:`facerig.heads.strain_kernel`)."""
        from facerig.heads.strain_kernel import frame_strain

        deformed = np.ascontiguousarray(self._checked(deformed))
        count = len(self.faces)
        out = Strain(np.empty(count), np.empty(count), np.empty((count, 2)),
                     np.empty(count, bool), np.empty(count, bool))
        frame_strain(deformed, self.faces, self.rest_inverse, self.across, self.rest_valid,
                     self.rest_facing, DEGENERATE, out.compression, out.stretch, out.direction,
                     out.valid, out.flipped)
        return out

    def reference(self, deformed: np.ndarray) -> Strain:
        """The same strain in numpy array passes: the kernel's reference."""
        edges = _edges(self._checked(deformed), self.faces)
        gradient = np.swapaxes(edges, 1, 2) @ self.rest_inverse  # Fx3x2: F = D1 D0^-1
        c = np.swapaxes(gradient, 1, 2) @ gradient  # Fx2x2: C = F^T F
        a, b, d = c[:, 0, 0], c[:, 0, 1], c[:, 1, 1]
        half = 0.5 * (a - d)
        radius = np.hypot(half, b)
        l1 = 0.5 * (a + d) + radius
        det = a * d - b * b
        valid = self.rest_valid & ~_flat(edges) & (l1 > 0)
        l1 = np.where(valid, l1, 1.0)
        l2 = np.where(valid, det / l1, 1.0)  # det / l1: no cancellation when l2 << l1
        # eigenvector of l2: the better conditioned of (C - l2 I)'s two null-space forms
        first = np.stack([-b, a - l2], axis=1)
        second = np.stack([d - l2, -b], axis=1)
        pick = (np.einsum("ij,ij->i", first, first)
                >= np.einsum("ij,ij->i", second, second))[:, None]
        along = np.where(pick, first, second)
        isotropic = radius <= 1e-12 * np.maximum(l1, 1e-300)
        along[isotropic] = (1.0, 0.0)  # every direction is principal: the frame's first
        direction = np.einsum("fij,fj->fi", self.across, along)
        direction /= np.maximum(np.linalg.norm(direction, axis=1, keepdims=True), 1e-300)
        u, v = direction[:, 0], direction[:, 1]
        direction[np.where(np.abs(u) > 1e-12, u < 0, v < 0)] *= -1
        direction[~valid] = 0.0
        _, _, normal = _frames(edges)
        facing = _facing(normal, edges, self.faces, self.vertex_count)
        flipped = valid & self.rest_facing & (facing < 0)
        compression = np.where(valid, np.maximum(0.0, -0.5 * np.log(l2)), 0.0)
        stretch = np.where(valid, np.maximum(0.0, 0.5 * np.log(l1)), 0.0)
        return Strain(compression, stretch, direction, valid, flipped)


def triangle_strain(neutral: np.ndarray, deformed: np.ndarray, faces: np.ndarray,
                    uv_faces: np.ndarray) -> Strain:
    """The strain taking ``neutral`` to ``deformed`` (both Vx3, indexed by ``faces``),
    directions in the UV space of ``uv_faces`` (Fx3x2): :class:`StrainPlan` used once."""
    return StrainPlan(neutral, faces, uv_faces)(deformed)


def head_plan(head: Head) -> StrainPlan:
    """The :class:`StrainPlan` of a head's neutral: its triangles over the source vertices
    (so a UV seam does not split what a shape moves), each corner's UV from the render
    vertex. Call it with :func:`~facerig.heads.head.deform`'s vertices."""
    if not len(head.faces):
        raise InputError(f"{head.source}: the head has no triangles")
    return StrainPlan(head.positions, head.vertex_source[head.faces], head.uv[head.faces])


def shape_strain(head: Head, shape: str | int, weight: float = 1.0,
                 plan: StrainPlan | None = None) -> Strain:
    """The strain of one of ``head``'s shapes (by name or index) at ``weight``."""
    index = head.shape_index(shape) if isinstance(shape, str) else int(shape)
    weights = np.zeros(len(head.shapes), np.float32)
    weights[index] = weight
    return (plan or head_plan(head))(deform(head, weights))
