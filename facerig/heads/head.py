"""A head: its neutral mesh, its blendshapes as sparse deltas, and each frame's surface.

Blendshapes are linear (docs/conventions.md, "Heads"): a frame's vertices are the neutral
plus the sum over shapes of weight x delta, in float32. Vertices are kept twice over: the
*source* vertices the file numbers (which shapes move, and which share a normal), and the
*render* vertices the triangles index, split where a UV seam passes (``vertex_source``
maps one to the other), so a deformed frame costs one gather, not a re-split.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from facerig.errors import InputError
from facerig.heads.surface import SurfaceMesh, SurfacePlan, weld_groups

__all__ = ["DENSE_LIMIT", "Shapes", "Head", "deform", "surface"]

#: Shapes x moved vertices x 3 up to which a head's deltas are also kept as one dense
#: float32 matrix over the vertices any shape moves (400 MB at the limit): a frame is then
#: one product of the weights and that matrix (ICT-FaceKit: 57 x 21,247 x 3, 0.5 ms),
#: where adding shape by shape scatters every moved vertex (25 ms). The product is
#: numpy's einsum, not BLAS, so its sums run in one order whatever the thread count.
DENSE_LIMIT = 100_000_000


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

    @cached_property
    def normal_groups(self) -> np.ndarray:
        """Each source vertex's group of vertices that share one normal: those at one
        position (to 1e-6) in the neutral that every shape moves alike, so a seam where a
        file splits its vertices shows no crease, while touching lips stay apart."""
        groups = weld_groups(self.positions)
        shared = np.flatnonzero(np.bincount(groups)[groups] > 1)
        if not shared.size or not len(self.shapes):
            return groups
        columns = [groups[shared, None].astype(np.float64)]
        for at, delta in zip(self.shapes.indices, self.shapes.deltas):
            where = np.minimum(np.searchsorted(at, shared), max(len(at) - 1, 0))
            hit = (at[where] == shared) if len(at) else np.zeros(len(shared), bool)
            moved = np.zeros((len(shared), 3))
            moved[hit] = delta[where[hit]]
            columns.append(np.round(moved, 6))
        _, split = np.unique(np.column_stack(columns), axis=0, return_inverse=True)
        groups = groups.copy()
        groups[shared] = groups.max() + 1 + split.reshape(-1)
        return np.unique(groups, return_inverse=True)[1].reshape(-1)

    @cached_property
    def plan(self) -> SurfacePlan:
        """What each frame's surface shares with every other (:class:`SurfacePlan`)."""
        return SurfacePlan(self.faces, self.vertex_source, self.uv, self.normal_groups)

    @cached_property
    def _blend(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The vertices any shape moves and every shape's delta there, SxKx3 float32, or
        None where that would pass :data:`DENSE_LIMIT`."""
        if not len(self.shapes):
            return None
        moved = np.unique(np.concatenate(self.shapes.indices))
        if len(self.shapes) * len(moved) * 3 > DENSE_LIMIT:
            return None
        dense = np.zeros((len(self.shapes), len(moved), 3), np.float32)
        for s, (at, delta) in enumerate(zip(self.shapes.indices, self.shapes.deltas)):
            dense[s, np.searchsorted(moved, at)] = delta
        return moved, dense.reshape(len(self.shapes), -1)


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
    active = np.flatnonzero(weights)
    if not active.size:
        return vertices
    blend = head._blend
    if blend is not None:
        moved, dense = blend
        vertices[moved] += np.einsum("s,sk->k", weights, dense).reshape(-1, 3)
        return vertices
    for s in active:
        vertices[head.shapes.indices[s]] += weights[s] * head.shapes.deltas[s]
    return vertices


def surface(head: Head, vertices: np.ndarray | None = None) -> SurfaceMesh:
    """The render mesh of one frame (``vertices``: source vertices, the neutral when None):
    positions, angle-weighted normals pooled over each of :attr:`Head.normal_groups`, UVs
    and MikkTSpace tangents with their sign (:func:`~facerig.heads.surface.tangent_mesh`'s
    rules). Triangle ``i`` of the surface is ``head.faces[i]`` (so ``head.face_material``
    applies), over vertices split further where mirrored UV islands meet."""
    vertices = head.positions if vertices is None else np.asarray(vertices, np.float32)
    if vertices.shape != head.positions.shape:
        raise InputError(f"{head.source}: {vertices.shape} vertices for a head of "
                         f"{head.positions.shape}")
    return head.plan(vertices)
