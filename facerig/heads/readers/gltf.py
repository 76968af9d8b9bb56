"""glTF 2.0 heads (``.gltf``, ``.glb``): every triangle mesh of the default scene, placed
by its nodes, with its morph targets as shapes.

The document is read by the curve reader's :class:`~facerig.curves.readers.gltf
.GltfDocument` (GLB chunks, data URIs and external buffers, ``KHR_mesh_quantization``'s
integer and normalized accessors, sparse accessors, ``EXT_meshopt_compression``), and
targets are named where it names them (:func:`~facerig.curves.readers.gltf
.mesh_target_names`). Positions and target deltas are taken through each node's world
matrix (quantized meshes are scaled back by their node, as gltfpack writes them); UVs
through the material's ``KHR_texture_transform``, then flipped to facerig's v up. Targets
of one name on several meshes (a face and its teeth) are one shape. Textures are not
read: the rig gives the maps (``KHR_texture_basisu`` ones are reported as skipped).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from facerig.curves.readers.gltf import GltfDocument, mesh_target_names
from facerig.errors import InputError
from facerig.heads.head import Head, Shapes
from facerig.heads.limits import MAX_HEAD_FILE, MAX_VERTICES, check_delta_budget
from facerig.heads.names import check_distinct
from facerig.io.files import read_bytes

__all__ = ["read_gltf"]

_TRIANGLES = 4
#: Required extensions that change the geometry and that this reader does not decode.
_UNREAD = {"KHR_draco_mesh_compression": "Draco-compressed geometry",
           "EXT_mesh_gpu_instancing": "GPU instancing"}


def _quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _local(doc: GltfDocument, node: dict[str, Any], where: str) -> np.ndarray:
    """A node's 4x4 matrix: its ``matrix`` (column-major), or T * R * S."""
    def numbers(key: str, size: int, default: list[float]) -> np.ndarray:
        value = doc.member(node, key, list, where, default)
        if len(value) != size or not all(isinstance(v, (int, float)) for v in value):
            raise doc.error(f"{where}: {key} is not {size} numbers")
        return np.array(value, np.float64)

    if "matrix" in node:
        return numbers("matrix", 16, []).reshape(4, 4).T
    matrix = np.eye(4)
    matrix[:3, :3] = _quaternion_matrix(*numbers("rotation", 4, [0, 0, 0, 1])) * numbers(
        "scale", 3, [1, 1, 1])
    matrix[:3, 3] = numbers("translation", 3, [0, 0, 0])
    return matrix


def _mesh_nodes(doc: GltfDocument) -> list[tuple[int, int, np.ndarray]]:
    """``(node, mesh, world matrix)`` of every node with a mesh in the default scene (every
    root node where the file has no scene), in the order the scene is walked."""
    nodes = doc.items("nodes")
    scenes = doc.items("scenes")
    if scenes:
        scene = doc.item("scenes", doc.json.get("scene", 0), "the document")
        roots = doc.member(scene, "nodes", list, "the scene", [])
    else:
        children = {c for n in nodes if isinstance(n, dict) for c in n.get("children", [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    found, stack, visited = [], [(root, np.eye(4)) for root in reversed(roots)], set()
    while stack:
        index, parent = stack.pop()
        node = doc.item("nodes", index, "the scene")
        if index in visited:
            raise doc.error(f"node {index} is reached twice: the node tree has a cycle")
        visited.add(index)
        world = parent @ _local(doc, node, f"node {index}")
        if "mesh" in node:
            found.append((index, node["mesh"], world))
        children = doc.member(node, "children", list, f"node {index}", [])
        stack += [(child, world) for child in reversed(children)]
    return found


def _uv_transform(doc: GltfDocument, primitive: dict[str, Any], uv: np.ndarray) -> np.ndarray:
    """UVs through the ``KHR_texture_transform`` of the material's texture (gltfpack
    scales quantized UVs back this way), then flipped from glTF's v down to v up."""
    if "material" in primitive:
        material = doc.item("materials", primitive["material"], "a primitive")
        infos = [material.get("pbrMetallicRoughness", {}).get("baseColorTexture"),
                 material.get("normalTexture")]
        for info in infos:
            transform = (info.get("extensions", {}).get("KHR_texture_transform")
                         if isinstance(info, dict) else None)
            if isinstance(transform, dict):
                offset = np.array(transform.get("offset", [0, 0]), np.float64)
                scale = np.array(transform.get("scale", [1, 1]), np.float64)
                angle = float(transform.get("rotation", 0.0))
                c, s = np.cos(angle), np.sin(angle)
                uv = (uv * scale) @ np.array([[c, -s], [s, c]]) + offset
                break
    return np.column_stack([uv[:, 0], 1.0 - uv[:, 1]])


def _triangles(doc: GltfDocument, primitive: dict[str, Any], count: int, where: str
               ) -> np.ndarray:
    """A triangle primitive's corners (Tx3), each within its ``count`` vertices."""
    indices = (doc.accessor(primitive["indices"], f"{where} indices").astype(np.int64)
               .reshape(-1) if "indices" in primitive else np.arange(count))
    if len(indices) % 3 or (len(indices) and (indices.min() < 0 or indices.max() >= count)):
        raise doc.error(f"{where}: {len(indices)} indices for {count} vertices; expected "
                        f"whole triangles within them")
    return indices.reshape(-1, 3)


def _material_name(doc: GltfDocument, primitive: dict[str, Any]) -> str:
    if "material" not in primitive:
        return "default"
    index = primitive["material"]
    name = doc.item("materials", index, "a primitive").get("name")
    return name if isinstance(name, str) and name else f"material{index}"


def _check_extensions(doc: GltfDocument, report: Callable[[str], None] | None) -> None:
    required = doc.member(doc.json, "extensionsRequired", list, "the document", [])
    unread = [name for name in required if name in _UNREAD]
    if unread:
        raise doc.error(f"needs {unread[0]} ({_UNREAD[unread[0]]}), which facerig does not "
                        f"decode; export the head without it")
    used = doc.member(doc.json, "extensionsUsed", list, "the document", [])
    if "KHR_texture_basisu" in used and report is not None:
        report(f"{doc.source}: its KHR_texture_basisu (KTX2) textures are skipped; the rig "
               f"gives the maps")


def read_gltf(path: str | os.PathLike, *, report: Callable[[str], None] | None = None
              ) -> Head:
    """The triangle meshes of a glTF file's default scene as one head, their morph
    targets as shapes; ``report`` receives what was skipped."""
    path = Path(path)
    data = read_bytes(path, "glTF file", limit=MAX_HEAD_FILE)
    doc = GltfDocument(data, str(path), lambda uri: read_bytes(path.parent / uri,
                                                               "glTF buffer",
                                                               limit=MAX_HEAD_FILE))
    _check_extensions(doc, report)
    positions, uvs, faces, face_material = [], [], [], []
    materials: list[str] = []
    shapes: dict[str, tuple[list[np.ndarray], list[np.ndarray]]] = {}
    offset = stored = 0
    skipped = 0
    blocks: dict[tuple[Any, ...], tuple[int, int, bool]] = {}

    def _add_faces(triangles: np.ndarray, start: int, material: str) -> None:
        if material not in materials:
            materials.append(material)
        faces.append(triangles + start)
        face_material.append(np.full(len(triangles), materials.index(material), np.int32))

    for node_index, mesh_index, world in _mesh_nodes(doc):
        mesh = doc.item("meshes", mesh_index, f"node {node_index}")
        names, repeated = mesh_target_names(doc, mesh_index, f"node {node_index}")
        if repeated:
            raise doc.error(f"mesh {mesh_index}: a morph target is named twice; each shape "
                            f"needs a name of its own")
        linear = world[:3, :3]
        for p, primitive in enumerate(doc.member(mesh, "primitives", list, f"mesh {mesh_index}")):
            where = f"mesh {mesh_index} primitive {p}"
            if not isinstance(primitive, dict):
                raise doc.error(f"{where} is not an object")
            if primitive.get("mode", _TRIANGLES) != _TRIANGLES:
                skipped += 1
                continue
            attributes = doc.member(primitive, "attributes", dict, where)
            if "POSITION" not in attributes:
                raise doc.error(f"{where} has no POSITION")
            targets = doc.member(primitive, "targets", list, where, [])
            # primitives that share their vertices (one per material) share them here too
            block = (node_index, attributes.get("POSITION"), attributes.get("TEXCOORD_0"),
                     json.dumps(targets, sort_keys=True))
            shared = blocks.get(block)
            if shared is not None:
                start, count, flip = shared
                triangles = _triangles(doc, primitive, count, where)
                _add_faces(triangles[:, [0, 2, 1]] if flip else triangles, start,
                           _material_name(doc, primitive))
                continue
            local = doc.accessor(attributes["POSITION"], f"{where} POSITION")
            if "TEXCOORD_0" not in attributes:
                raise doc.error(f"{where} has no UV coordinates (TEXCOORD_0), so the normal "
                                f"and albedo maps cannot be placed on it; export it with UVs")
            count = len(local)
            if offset + count > MAX_VERTICES:
                raise doc.error(f"more than {MAX_VERTICES:,} vertices, past the limit a head "
                                f"may have")
            uv = doc.accessor(attributes["TEXCOORD_0"], f"{where} TEXCOORD_0")
            if len(uv) != count:
                raise doc.error(f"{where}: {len(uv)} UVs for {count} vertices; expected one "
                                f"each")
            flip = bool(np.linalg.det(linear) < 0)  # a mirroring node turns the winding over
            blocks[block] = (offset, count, flip)
            triangles = _triangles(doc, primitive, count, where)
            _add_faces(triangles[:, [0, 2, 1]] if flip else triangles, offset,
                       _material_name(doc, primitive))
            positions.append(local[:, :3] @ linear.T + world[:3, 3])
            uvs.append(_uv_transform(doc, primitive, uv[:, :2]))
            if targets and len(targets) != len(names):
                raise doc.error(f"{where}: {len(targets)} morph targets where the mesh names "
                                f"{len(names)}")
            for t, target in enumerate(targets):
                if not isinstance(target, dict) or "POSITION" not in target:
                    continue
                delta = doc.accessor(target["POSITION"], f"{where} target {t}")[:, :3] @ linear.T
                if len(delta) != count:
                    raise doc.error(f"{where} target {t}: {len(delta)} deltas for {count} "
                                    f"vertices")
                moved = np.flatnonzero(np.any(delta != 0, axis=1))
                stored = check_delta_budget(stored + len(moved), str(path))
                at, values = shapes.setdefault(names[t], ([], []))
                at.append((moved + offset).astype(np.int32))
                values.append(delta[moved].astype(np.float32))
            offset += count
    if not positions:
        raise doc.error("holds no triangle mesh in its scene")
    check_distinct(list(shapes), str(path))
    if skipped and report is not None:
        report(f"{path}: {skipped} primitives of points or lines are skipped")
    return Head(
        positions=np.concatenate(positions).astype(np.float32),
        faces=np.concatenate(faces).astype(np.uint32),
        vertex_source=np.arange(offset, dtype=np.int32),
        uv=np.concatenate(uvs).astype(np.float32),
        face_material=np.concatenate(face_material),
        materials=tuple(materials),
        shapes=Shapes(tuple(shapes), tuple(np.concatenate(a) for a, _ in shapes.values()),
                      tuple(np.concatenate(d) for _, d in shapes.values())),
        source=str(path),
    )
