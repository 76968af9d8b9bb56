"""Flat meshes with known strain: a grid of unit quads in z = 0, and a head made of one,
its shapes given as functions of the neutral's vertices."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from facerig.heads import Head, Shapes


def grid(n: int = 3, flip: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """An n x n grid of unit quads in the plane z = 0 (vertex ``i + (n + 1) j`` at
    ``(i, j, 0)``), two counter-clockwise triangles each, split along one diagonal (or
    the other, ``flip``)."""
    x, y = np.meshgrid(np.arange(n + 1, dtype=float), np.arange(n + 1, dtype=float))
    positions = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    i = np.arange(n)
    a = (i[None, :] + (n + 1) * i[:, None]).ravel()
    b, c, d = a + 1, a + n + 2, a + n + 1
    if flip:
        faces = np.concatenate([np.column_stack([a, b, d]), np.column_stack([b, c, d])])
    else:
        faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return positions, faces


def grid_head(shapes: dict[str, Callable[[np.ndarray], np.ndarray]], n: int = 4,
              uv: np.ndarray | None = None, materials: np.ndarray | None = None,
              source: str = "grid.obj") -> Head:
    """The n x n grid as a head, UVs ``(x, y) / n`` (tile 1001) unless given per vertex,
    one material unless ``materials`` numbers each triangle's, each shape the positions
    its function returns."""
    positions, faces = grid(n)
    uv = positions[:, :2] / n if uv is None else uv
    materials = np.zeros(len(faces), np.int32) if materials is None else materials
    everyone = np.arange(len(positions), dtype=np.int32)
    return Head(
        positions=positions.astype(np.float32), faces=faces.astype(np.uint32),
        vertex_source=everyone, uv=np.asarray(uv, np.float32),
        face_material=np.asarray(materials, np.int32),
        materials=tuple(f"m{k}" for k in range(int(np.max(materials)) + 1)),
        shapes=Shapes(tuple(shapes), tuple(everyone for _ in shapes),
                      tuple((f(positions) - positions).astype(np.float32)
                            for f in shapes.values())),
        source=source)
