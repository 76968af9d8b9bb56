"""glTF heads: meshes placed by their nodes, morph targets as shapes by the names the
curve reader gives them, what gltfpack writes (three.js's facecap.glb), and bad files."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import numpy as np
import pytest
from support.heads import FACECAP, MORPH_STRESS

from facerig.curves.readers import read_curves
from facerig.errors import InputError
from facerig.heads import deform, load_head, surface
from facerig.heads.readers.gltf import read_gltf

QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
UV = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)  # glTF's v down
INDICES = np.array([0, 1, 2, 0, 2, 3], np.uint16)


def gltf(path: Path, *, targets: list[np.ndarray] = (), names: list[str] | None = None,
         node: dict | None = None, positions: np.ndarray = QUAD, uv: bool = True,
         required: list[str] = ()) -> Path:
    """A one-quad glTF with ``targets`` (4x3 deltas each), its data in a data: URI."""
    blobs = [positions.astype("<f4").tobytes(), UV.astype("<f4").tobytes(),
             INDICES.astype("<u2").tobytes() + b"\0\0"]
    blobs += [t.astype("<f4").tobytes() for t in targets]
    views, data = [], b""
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)})
        data += blob
    accessors = [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                 {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                 {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]
    accessors += [{"bufferView": 3 + i, "componentType": 5126, "count": 4, "type": "VEC3"}
                  for i in range(len(targets))]
    attributes = {"POSITION": 0, **({"TEXCOORD_0": 1} if uv else {})}
    primitive = {"attributes": attributes, "indices": 2, "material": 0}
    if targets:
        primitive["targets"] = [{"POSITION": 3 + i} for i in range(len(targets))]
    mesh = {"primitives": [primitive], **({"extras": {"targetNames": names}} if names else {})}
    document = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, **(node or {})}], "meshes": [mesh],
        "materials": [{"name": "skin"}], "accessors": accessors, "bufferViews": views,
        "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64,"
                     + base64.b64encode(data).decode()}],
        **({"extensionsRequired": list(required), "extensionsUsed": list(required)}
           if required else {}),
    }
    path.write_text(json.dumps(document))
    return path


def test_targets_are_shapes_named_as_the_curves_name_them(tmp_path):
    up = np.zeros((4, 3), np.float32)
    up[2, 2] = 0.5
    head = load_head(gltf(tmp_path / "q.gltf", targets=[up, -up], names=["jawOpen", "mouthClose"]))
    assert head.shapes.names == ("jawOpen", "mouthClose") and head.materials == ("skin",)
    assert [i.tolist() for i in head.shapes.indices] == [[2], [2]]
    np.testing.assert_allclose(head.uv, [[0, 0], [1, 0], [1, 1], [0, 1]])  # v up
    np.testing.assert_allclose(deform(head, np.array([1.0, 0.5]))[2], [1, 1, 0.25])
    unnamed = load_head(gltf(tmp_path / "u.gltf", targets=[up]))
    assert unnamed.shapes.names == ("target0",)


def test_nodes_place_the_mesh_and_its_deltas(tmp_path):
    up = np.zeros((4, 3), np.float32)
    up[2] = [0, 0, 1]
    node = {"translation": [10, 0, 0], "rotation": [0, 0.7071068, 0, 0.7071068],
            "scale": [2, 2, 2]}  # 90 degrees about +Y: +Z turns to +X
    head = load_head(gltf(tmp_path / "n.gltf", targets=[up], names=["push"], node=node))
    np.testing.assert_allclose(head.positions[1], [10, 0, -2], atol=1e-6)
    np.testing.assert_allclose(head.shapes.deltas[0], [[2, 0, 0]], atol=1e-6)
    mirrored = load_head(gltf(tmp_path / "m.gltf", node={"scale": [-1, 1, 1]}))
    assert surface(mirrored).normals[0, 2] == pytest.approx(1.0)  # still facing +Z


@pytest.mark.parametrize("make, message", [
    (lambda p: gltf(p, uv=False), "has no UV coordinates"),
    (lambda p: gltf(p, positions=np.where(QUAD == 1, np.nan, QUAD)),
     "accessor 0: item 1 is not a finite number"),
    (lambda p: gltf(p, targets=[np.zeros((4, 3))] * 2, names=["a", "a"]), "named twice"),
    (lambda p: gltf(p, required=["KHR_draco_mesh_compression"]),
     "needs KHR_draco_mesh_compression"),
])
def test_bad_files_are_refused_by_name(tmp_path, make, message):
    with pytest.raises(InputError, match=message):
        read_gltf(make(tmp_path / "bad.gltf"))


@pytest.mark.skipif(not FACECAP.is_file(), reason=f"three.js's facecap.glb is not here ({FACECAP})")
def test_facecap_reads_with_its_52_arkit_shapes_and_plays_its_animation():
    notes: list[str] = []
    head = load_head(FACECAP, report=notes.append)
    assert len(head.shapes) == 52 and "KHR_texture_basisu" in notes[0]
    assert {"browInnerUp", "eyeBlink_L", "jawOpen", "mouthSmile_R", "tongueOut"} <= set(
        head.shapes.names)
    assert head.positions.shape == (4_368, 3) and len(head.faces) == 8_042
    assert head.uv.min() >= 0 and head.uv.max() <= 1
    jaw = head.shape_index("jawOpen")
    weights = np.zeros(52)
    weights[jaw] = 1
    drop = deform(head, weights) - head.positions
    assert drop[:, 1].min() < -0.05 * np.ptp(head.positions[:, 1])  # the chin goes down
    curves = read_curves(FACECAP)
    assert set(curves) == set(head.shapes.names)


@pytest.mark.skipif(not MORPH_STRESS.is_file(), reason=f"no MorphStressTest here ({MORPH_STRESS})")
def test_a_gltf_with_an_external_buffer_reads_its_eight_keys():
    """Khronos's MorphStressTest: a .gltf beside its .bin, 8 targets named on the mesh."""
    head = load_head(MORPH_STRESS)
    assert head.shapes.names == tuple(f"Key {n}" for n in range(1, 9))
    assert head.materials == ("Base", "TestMaterial") and head.positions.shape == (1_528, 3)
    for s in range(8):
        weights = np.eye(8)[s]
        assert np.abs(deform(head, weights) - head.positions).max() > 0.01
