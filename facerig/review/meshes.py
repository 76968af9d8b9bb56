"""Meshes for review renders: read with trimesh (OBJ, glTF/GLB, PLY...), UVs required,
every position and UV finite (a NaN would draw nothing and say nothing)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from facerig.errors import InputError, located
from facerig.io.bundled import BUNDLED_HEAD
from facerig.io.files import check_readable
from facerig.review.tangents import SurfaceMesh, tangent_mesh

__all__ = ["surface_mesh", "load_mesh"]


def _obj_line(path: Path, record: str) -> int | None:
    """The line of the first ``record`` (``v`` or ``vt``) of an OBJ file holding a value
    that is not finite."""
    with path.open(encoding="utf-8", errors="replace") as lines:
        for number, line in enumerate(lines, 1):
            fields = line.split()
            if not fields or fields[0] != record:
                continue
            try:
                values = [float(field) for field in fields[1:4 if record == "v" else 3]]
            except ValueError:
                continue
            if not all(math.isfinite(value) for value in values):
                return number
    return None


def _check_finite(source: str, positions: np.ndarray, uv: np.ndarray) -> None:
    """Refuse a position or UV that is NaN or infinite, naming the first (and its OBJ line)."""
    for what, record, values in (("vertex position", "v", positions), ("UV", "vt", uv)):
        bad = np.flatnonzero(~np.isfinite(values).all(axis=1))
        if not len(bad):
            continue
        path = Path(source)
        line = _obj_line(path, record) if path.suffix.lower() == ".obj" and path.is_file() \
            else None
        first = ", ".join(f"{value:g}" for value in values[bad[0]])
        raise InputError(f"{located(source, line)}: the {what} of vertex {bad[0]} is not "
                         f"finite ({first}; {len(bad)} of {len(values)} vertices are not); a "
                         f"mesh's positions and UVs are finite numbers")


def surface_mesh(mesh, source: str = "the mesh") -> SurfaceMesh:
    """A :class:`SurfaceMesh` of a ``trimesh.Trimesh``; one without UVs, or with a position
    or UV that is not finite, is refused naming ``source``."""
    uv = getattr(mesh.visual, "uv", None) if mesh.visual is not None else None
    if uv is None or len(uv) != len(mesh.vertices):
        raise InputError(f"{source}: the mesh has no UV coordinates, so its normal and albedo "
                         f"maps cannot be placed on it; export it with UVs (OBJ vt, glTF "
                         f"TEXCOORD_0, PLY s/t)")
    positions, uv = np.asarray(mesh.vertices), np.asarray(uv)
    _check_finite(source, positions, uv)
    return tangent_mesh(positions, np.asarray(mesh.faces), uv)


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
