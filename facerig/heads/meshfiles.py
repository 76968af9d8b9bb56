"""One frame of a head as a mesh file, for other renderers and for checking: OBJ, PLY or
GLB by extension (:data:`WRITERS`), each written atomically (a temporary beside it, then
moved into place). Every format keeps the UVs (v up in OBJ and PLY, flipped to glTF's v
down in GLB) and the materials: OBJ by ``usemtl``, PLY as a face property named in its
header comments, GLB as one primitive per material. Faces are the head's triangles.
"""

from __future__ import annotations

import io
import json
import os
import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np

from facerig.errors import InputError
from facerig.heads.head import Head
from facerig.io.files import atomic_target

__all__ = ["WRITERS", "check_mesh_path", "write_mesh"]


def _obj(handle: io.BufferedWriter, head: Head, vertices: np.ndarray) -> None:
    """Source vertices as ``v``, render vertices' UVs as ``vt``, triangles by material."""
    handle.write(b"# written by facerig: one frame of a deforming head\n")
    np.savetxt(handle, vertices, fmt="v %.9g %.9g %.9g")
    np.savetxt(handle, head.uv, fmt="vt %.9g %.9g")
    corners = np.stack([head.vertex_source[head.faces] + 1, head.faces + 1], axis=-1)
    for m, material in enumerate(head.materials):
        chosen = corners[head.face_material == m].reshape(-1, 6)
        if len(chosen):
            handle.write(f"usemtl {material}\n".encode())
            np.savetxt(handle, chosen, fmt="f %d/%d %d/%d %d/%d")


def _ply(handle: io.BufferedWriter, head: Head, vertices: np.ndarray) -> None:
    """Binary PLY of the render vertices (x y z s t) and triangles with their material."""
    materials = "".join(f"comment material {m} {name}\n" for m, name in enumerate(head.materials))
    handle.write((f"ply\nformat binary_little_endian 1.0\ncomment written by facerig\n"
                  f"{materials}element vertex {len(head.uv)}\nproperty float x\n"
                  f"property float y\nproperty float z\nproperty float s\nproperty float t\n"
                  f"element face {len(head.faces)}\nproperty list uchar uint vertex_indices\n"
                  f"property int material\nend_header\n").encode())
    rows = np.column_stack([vertices[head.vertex_source], head.uv]).astype("<f4")
    handle.write(rows.tobytes())
    face = np.zeros(len(head.faces), [("n", "u1"), ("v", "<u4", 3), ("m", "<i4")])
    face["n"], face["v"], face["m"] = 3, head.faces, head.face_material
    handle.write(face.tobytes())


def _glb(handle: io.BufferedWriter, head: Head, vertices: np.ndarray) -> None:
    """A GLB of one mesh, a primitive per material: the render vertices' positions and
    UVs (glTF's v down), no textures."""
    positions = np.ascontiguousarray(vertices[head.vertex_source], "<f4")
    uv = np.column_stack([head.uv[:, 0], 1.0 - head.uv[:, 1]]).astype("<f4")
    blobs = [positions.tobytes(), uv.tobytes()]
    accessors = [
        {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
         "min": positions.min(axis=0).tolist(), "max": positions.max(axis=0).tolist()},
        {"bufferView": 1, "componentType": 5126, "count": len(uv), "type": "VEC2"},
    ]
    primitives = []
    for m in range(len(head.materials)):
        indices = np.ascontiguousarray(head.faces[head.face_material == m], "<u4")
        if not len(indices):
            continue
        blobs.append(indices.tobytes())
        accessors.append({"bufferView": len(blobs) - 1, "componentType": 5125,
                          "count": indices.size, "type": "SCALAR"})
        primitives.append({"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                           "indices": len(accessors) - 1, "material": m, "mode": 4})
    views, binary = [], b""
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(blob)})
        binary += blob + b"\0" * (-len(blob) % 4)
    document = {
        "asset": {"version": "2.0", "generator": "facerig"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": primitives}],
        "materials": [{"name": name} for name in head.materials],
        "buffers": [{"byteLength": len(binary)}], "bufferViews": views, "accessors": accessors,
    }
    text = json.dumps(document, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    handle.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + 8 + len(binary)))
    handle.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
    handle.write(struct.pack("<II", len(binary), 0x004E4942) + binary)


#: Mesh writers by lower-case extension.
WRITERS: dict[str, Callable[[io.BufferedWriter, Head, np.ndarray], None]] = {
    ".obj": _obj, ".ply": _ply, ".glb": _glb,
}


def check_mesh_path(path: str | os.PathLike) -> str:
    """The extension of a mesh file to write, refused unless a writer has it."""
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        raise InputError(f"{path}: cannot write a mesh as {suffix or '(no extension)'!r}; "
                         f"expected one of {', '.join(WRITERS)}")
    return suffix


def write_mesh(path: str | os.PathLike, head: Head, vertices: np.ndarray) -> Path:
    """Write ``head`` with its source ``vertices`` (Vx3) to ``path``, atomically."""
    writer = WRITERS[check_mesh_path(path)]
    vertices = np.asarray(vertices, np.float32)
    if vertices.shape != head.positions.shape:
        raise InputError(f"{path}: {vertices.shape} vertices for a head of "
                         f"{head.positions.shape}")
    with atomic_target(path) as tmp, open(tmp, "wb") as handle:
        writer(handle, head, vertices)
    return Path(path)
