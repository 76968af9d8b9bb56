"""Meshes for review renders: read with trimesh (OBJ, glTF/GLB, PLY...), UVs required."""

from __future__ import annotations

import os

import numpy as np

from facerig.errors import InputError
from facerig.io.bundled import BUNDLED_HEAD
from facerig.io.files import check_readable
from facerig.review.tangents import SurfaceMesh, tangent_mesh

__all__ = ["surface_mesh", "load_mesh"]


def surface_mesh(mesh, source: str = "the mesh") -> SurfaceMesh:
    """A :class:`SurfaceMesh` of a ``trimesh.Trimesh``; one without UVs is refused."""
    uv = getattr(mesh.visual, "uv", None) if mesh.visual is not None else None
    if uv is None or len(uv) != len(mesh.vertices):
        raise InputError(f"{source}: the mesh has no UV coordinates, so its normal and albedo "
                         f"maps cannot be placed on it; export it with UVs (OBJ vt, glTF "
                         f"TEXCOORD_0, PLY s/t)")
    return tangent_mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces), np.asarray(uv))


def load_mesh(path: str | os.PathLike | None = None) -> SurfaceMesh:
    """Read a mesh file (the bundled head when ``path`` is None), all its parts as one."""
    import trimesh

    path = BUNDLED_HEAD if path is None else check_readable(path, "mesh")
    try:
        mesh = trimesh.load(str(path), process=False, force="mesh")
    except Exception as exc:  # trimesh raises assorted types for unreadable files
        raise InputError(f"{path}: exists but cannot be read as a mesh ({exc})") from exc
    if len(getattr(mesh, "faces", ())) == 0:
        raise InputError(f"{path}: holds no triangles")
    return surface_mesh(mesh, str(path))
