"""A head: its neutral mesh, its blendshapes as sparse deltas, and each frame's surface.

Blendshapes are linear (docs/conventions.md, "Heads"): a frame's vertices are the neutral
plus the sum over shapes of weight x delta, in float32. Vertices are kept twice over: the
*source* vertices the file numbers (which shapes move, and which share a normal), and the
*render* vertices the triangles index, split where a UV seam passes (``vertex_source``
maps one to the other), so a deformed frame costs one gather, not a re-split.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.errors import InputError
from facerig.heads.surface import SurfaceMesh, tangent_mesh, vertex_normals

__all__ = ["Shapes", "Head", "deform", "surface"]


@dataclass(frozen=True)
class Shapes:
    """Blendshape deltas, sparse: each shape lists only the source vertices it moves
    (``indices``, int32, ascending) and their offsets from the neutral (``deltas``, Kx3
    float32)."""

    names: tuple[str, ...]
    indices: tuple[np.ndarray, ...]
    deltas: tuple[np.ndarray, ...]

    def __len__(self) -> int:
        return len(self.names)

    @staticmethod
    def none() -> Shapes:
        """No shapes: a head that cannot move."""
        return Shapes((), (), ())

    def dense(self, vertex_count: int) -> np.ndarray:
        """Every shape's delta at every vertex, SxVx3 float32 (a reference, and for writers
        that store full targets)."""
        full = np.zeros((len(self), vertex_count, 3), np.float32)
        for s, (at, delta) in enumerate(zip(self.indices, self.deltas)):
            full[s, at] = delta
        return full


@dataclass(frozen=True)
class Head:
    """A mesh with blendshapes, as read from ``source`` (a file or a folder).

    ``positions`` are the neutral's source vertices (Vx3 float32, the file's order);
    ``faces`` (Fx3 uint32, counter-clockwise seen from outside) index the render vertices,
    each of which has a source vertex (``vertex_source``, N int32) and a UV (Nx2 float32,
    v up); ``face_material`` (F int32) indexes ``materials``.
    """

    positions: np.ndarray
    faces: np.ndarray
    vertex_source: np.ndarray
    uv: np.ndarray
    face_material: np.ndarray
    materials: tuple[str, ...]
    shapes: Shapes
    source: str

    def shape_index(self, name: str) -> int:
        """The index of the shape named ``name``; the error lists the head's shapes."""
        if name not in self.shapes.names:
            listed = ", ".join(self.shapes.names[:12]) or "(none)"
            more = ", ..." if len(self.shapes) > 12 else ""
            raise InputError(f"{self.source}: no shape named {name!r} (it has {listed}{more})")
        return self.shapes.names.index(name)


def deform(head: Head, weights: np.ndarray) -> np.ndarray:
    """The source vertices (Vx3 float32) with each shape added at its weight (``weights``,
    one per shape in ``head.shapes`` order). Shapes at weight 0 are not touched, so all
    zeros give the neutral's vertices exactly."""
    weights = np.asarray(weights, dtype=np.float32).reshape(-1)
    if len(weights) != len(head.shapes):
        raise InputError(f"{head.source}: {len(weights)} weights for {len(head.shapes)} shapes")
    if not np.isfinite(weights).all():
        raise InputError(f"{head.source}: a shape weight is not finite "
                         f"({weights[~np.isfinite(weights)][0]})")
    vertices = head.positions.copy()
    for s in np.flatnonzero(weights):
        at = head.shapes.indices[s]
        vertices[at] += weights[s] * head.shapes.deltas[s]
    return vertices


def surface(head: Head, vertices: np.ndarray | None = None) -> SurfaceMesh:
    """The render mesh of one frame (``vertices``: source vertices, the neutral when None):
    positions, angle-weighted normals shared by the render vertices of one source vertex
    (so a UV seam shows no crease), UVs and MikkTSpace tangents with their sign."""
    vertices = head.positions if vertices is None else np.asarray(vertices, np.float32)
    if vertices.shape != head.positions.shape:
        raise InputError(f"{head.source}: {vertices.shape} vertices for a head of "
                         f"{head.positions.shape}")
    source_faces = head.vertex_source[head.faces]
    normals = vertex_normals(vertices, source_faces, weld=False)
    return tangent_mesh(vertices[head.vertex_source], head.faces, head.uv,
                        normals=normals[head.vertex_source])
