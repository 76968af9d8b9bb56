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

__all__ = ["WRITERS", "check_mesh_path", "mesh_writer", "write_mesh"]


Writer = Callable[[io.BufferedWriter, np.ndarray], None]


def _text(rows: np.ndarray, fmt: str) -> bytes:
    out = io.BytesIO()
    np.savetxt(out, rows, fmt=fmt)
    return out.getvalue()


def _obj(head: Head) -> Writer:
    """Source vertices as ``v``, render vertices' UVs as ``vt``, triangles by material;
    all but the ``v`` records are the same every frame, formatted once."""
    corners = np.stack([head.vertex_source[head.faces] + 1, head.faces + 1], axis=-1)
    faces = b""
    for m, material in enumerate(head.materials):
        chosen = corners[head.face_material == m].reshape(-1, 6)
        if len(chosen):
            faces += f"usemtl {material}\n".encode() + _text(chosen, "f %d/%d %d/%d %d/%d")
    fixed = _text(head.uv, "vt %.9g %.9g") + faces

    def write(handle: io.BufferedWriter, vertices: np.ndarray) -> None:
        handle.write(b"# written by facerig: one frame of a deforming head\n")
        handle.write(_text(vertices, "v %.9g %.9g %.9g"))
        handle.write(fixed)
    return write


def _ply(head: Head) -> Writer:
    """Binary PLY of the render vertices (x y z s t) and triangles with their material."""
    materials = "".join(f"comment material {m} {name}\n" for m, name in enumerate(head.materials))
    header = (f"ply\nformat binary_little_endian 1.0\ncomment written by facerig\n"
              f"{materials}element vertex {len(head.uv)}\nproperty float x\n"
              f"property float y\nproperty float z\nproperty float s\nproperty float t\n"
              f"element face {len(head.faces)}\nproperty list uchar uint vertex_indices\n"
              f"property int material\nend_header\n").encode()
    face = np.zeros(len(head.faces), [("n", "u1"), ("v", "<u4", 3), ("m", "<i4")])
    face["n"], face["v"], face["m"] = 3, head.faces, head.face_material
    faces = face.tobytes()

    def write(handle: io.BufferedWriter, vertices: np.ndarray) -> None:
        handle.write(header)
        handle.write(np.column_stack([vertices[head.vertex_source], head.uv]).astype("<f4")
                     .tobytes())
        handle.write(faces)
    return write


def _glb(head: Head) -> Writer:
    """A GLB of one mesh, a primitive per material: the render vertices' positions and
    UVs (glTF's v down), no textures."""
    uv = np.column_stack([head.uv[:, 0], 1.0 - head.uv[:, 1]]).astype("<f4")
    fixed = [uv.tobytes()]
    primitives = []
    for m in range(len(head.materials)):
        indices = np.ascontiguousarray(head.faces[head.face_material == m], "<u4")
        if len(indices):
            fixed.append(indices.tobytes())
            primitives.append({"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                               "indices": len(fixed), "material": m, "mode": 4})
    counts = [len(uv)] + [len(blob) // 4 for blob in fixed[1:]]

    def write(handle: io.BufferedWriter, vertices: np.ndarray) -> None:
        positions = np.ascontiguousarray(vertices[head.vertex_source], "<f4")
        accessors = [{"bufferView": 0, "componentType": 5126, "count": len(positions),
                      "type": "VEC3", "min": positions.min(axis=0).tolist(),
                      "max": positions.max(axis=0).tolist()},
                     {"bufferView": 1, "componentType": 5126, "count": counts[0],
                      "type": "VEC2"}]
        accessors += [{"bufferView": 1 + i, "componentType": 5125, "count": count,
                       "type": "SCALAR"} for i, count in enumerate(counts[1:], 1)]
        views, binary = [], b""
        for blob in (positions.tobytes(), *fixed):
            views.append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(blob)})
            binary += blob + b"\0" * (-len(blob) % 4)
        document = {
            "asset": {"version": "2.0", "generator": "facerig"},
            "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": primitives}],
            "materials": [{"name": name} for name in head.materials],
            "buffers": [{"byteLength": len(binary)}], "bufferViews": views,
            "accessors": accessors,
        }
        text = json.dumps(document, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        handle.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(text) + 8 + len(binary)))
        handle.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
        handle.write(struct.pack("<II", len(binary), 0x004E4942) + binary)
    return write


#: Mesh writers by lower-case extension: each takes a head and gives the function that
#: writes one frame of it (what every frame shares prepared once).
WRITERS: dict[str, Callable[[Head], Writer]] = {".obj": _obj, ".ply": _ply, ".glb": _glb}


def check_mesh_path(path: str | os.PathLike) -> str:
    """The extension of a mesh file to write, refused unless a writer has it."""
    suffix = Path(path).suffix.lower()
    if suffix not in WRITERS:
        raise InputError(f"{path}: cannot write a mesh as {suffix or '(no extension)'!r}; "
                         f"expected one of {', '.join(WRITERS)}")
    return suffix


def mesh_writer(path: str | os.PathLike, head: Head) -> Callable[[Path, np.ndarray], Path]:
    """A function writing ``head`` at given source vertices (Vx3) to a path of ``path``'s
    type, atomically; what every frame shares is prepared once."""
    write = WRITERS[check_mesh_path(path)](head)

    def write_frame(target: Path, vertices: np.ndarray) -> Path:
        vertices = np.asarray(vertices, np.float32)
        if vertices.shape != head.positions.shape:
            raise InputError(f"{target}: {vertices.shape} vertices for a head of "
                             f"{head.positions.shape}")
        with atomic_target(target) as tmp, open(tmp, "wb") as handle:
            write(handle, vertices)
        return Path(target)
    return write_frame


def write_mesh(path: str | os.PathLike, head: Head, vertices: np.ndarray) -> Path:
    """Write ``head`` with its source ``vertices`` (Vx3) to ``path``, atomically."""
    return mesh_writer(path, head)(Path(path), vertices)
