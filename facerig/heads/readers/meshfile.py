"""One mesh file without blendshapes, read with trimesh (PLY; and any ``trimesh`` mesh or
scene a caller holds): UVs required, every position and UV finite (a NaN would draw
nothing and say nothing), each part's material kept."""

from __future__ import annotations

import os

import numpy as np

from facerig.errors import InputError
from facerig.heads.head import Head, Shapes

__all__ = ["check_finite", "head_of_trimesh", "read_meshfile"]


def check_finite(source: str, positions: np.ndarray, uv: np.ndarray) -> None:
    """Refuse a position or UV that is NaN or infinite, naming the first."""
    for what, values in (("vertex position", positions), ("UV", uv)):
        bad = np.flatnonzero(~np.isfinite(values).all(axis=1))
        if bad.size:
            first = ", ".join(f"{value:g}" for value in values[bad[0]])
            raise InputError(f"{source}: the {what} of vertex {bad[0]} is not finite ({first}; "
                             f"{bad.size} of {len(values)} vertices are not); a mesh's "
                             f"positions and UVs are finite numbers")


def _material_name(part, index: int) -> str:
    material = getattr(getattr(part, "visual", None), "material", None)
    name = getattr(material, "name", None)
    return name if isinstance(name, str) and name else f"material{index}"


def head_of_trimesh(mesh, source: str = "the mesh") -> Head:
    """A :class:`Head` without shapes of a ``trimesh.Trimesh`` or ``Scene`` (each part's
    material kept, transforms applied), one source vertex per vertex (those at one place
    share a normal: :attr:`Head.normal_groups`). One without UVs, or with a value that is
    not finite, is refused naming ``source``."""
    parts = mesh.dump() if hasattr(mesh, "dump") else [mesh]
    parts = [part for part in parts if len(getattr(part, "faces", ()))]
    if not parts:
        raise InputError(f"{source}: holds no triangles")
    positions, uvs, faces, materials, face_material = [], [], [], [], []
    offset = 0
    for part in parts:
        uv = getattr(part.visual, "uv", None) if part.visual is not None else None
        if uv is None or len(uv) != len(part.vertices):
            raise InputError(f"{source}: the mesh has no UV coordinates, so its normal and "
                             f"albedo maps cannot be placed on it; export it with UVs (OBJ "
                             f"vt, glTF TEXCOORD_0, PLY s/t)")
        name = _material_name(part, len(materials))
        if name not in materials:
            materials.append(name)
        positions.append(np.asarray(part.vertices, np.float64))
        uvs.append(np.asarray(uv, np.float64))
        faces.append(np.asarray(part.faces, np.int64) + offset)
        face_material.append(np.full(len(part.faces), materials.index(name), np.int32))
        offset += len(part.vertices)
    vertices, uv = np.concatenate(positions), np.concatenate(uvs)
    check_finite(source, vertices, uv)
    return Head(
        positions=vertices.astype(np.float32),
        faces=np.concatenate(faces).astype(np.uint32),
        vertex_source=np.arange(len(vertices), dtype=np.int32),
        uv=uv.astype(np.float32),
        face_material=np.concatenate(face_material),
        materials=tuple(materials),
        shapes=Shapes.none(),
        source=source,
    )


def read_meshfile(path: str | os.PathLike) -> Head:
    """Read one mesh file with trimesh, every part kept, as a head without shapes."""
    import trimesh

    try:
        mesh = trimesh.load(str(path), process=False)
    except Exception as exc:  # trimesh raises assorted types for unreadable files
        raise InputError(f"{path}: exists but cannot be read as a mesh ({exc})") from exc
    return head_of_trimesh(mesh, str(path))
