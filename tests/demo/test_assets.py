"""The bundled demo face: the generator's determinism, and the committed maps/ against
the asset contract (sizes, depths, masks inside the face region, layers flat outside
their masks, the mesh's UVs, each wrinkle in its place in the UV layout, the head's
blendshapes in head.glb as the generator makes them now)."""

from __future__ import annotations

import importlib.util
import json
import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import trimesh

from facerig.demo import head, layout, shapes
from facerig.heads import load_head
from facerig.heads.head import Head, deform
from facerig.io.bundled import BUNDLED_HEAD_SHAPES
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask
from facerig.paper.testmaps import uv_grid

from support.paths import ROOT


MAPS = ROOT / "maps"
SIZE = 1024
STEP16 = 1.0 / 65535
STEP8 = 1.0 / 255
LM = layout.LANDMARKS


def _tool():
    path = ROOT / "tools" / "make_demo_assets.py"
    spec = importlib.util.spec_from_file_location("make_demo_assets", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _files(folder: Path) -> dict[str, bytes]:
    paths = sorted(p for p in folder.rglob("*") if p.is_file())
    return {str(p.relative_to(folder)): p.read_bytes() for p in paths}


def _centroid(mask: np.ndarray) -> tuple[float, float]:
    u, v = uv_grid(mask.shape[0])
    w = mask / mask.sum()
    return float((w * u).sum()), float((w * v).sum())


def _at(image: np.ndarray, uv: tuple[float, float]) -> np.ndarray:
    size = image.shape[0]
    return image[int((1.0 - uv[1]) * size), int(uv[0] * size)]


def _flat_outside(encoded: np.ndarray, covered: np.ndarray) -> None:
    """Encoded normals equal (0, 0, 1) within 16-bit quantisation wherever ``covered`` is False."""
    outside = encoded[~covered]
    assert outside.size, "the mask covers the whole map"
    assert np.abs(outside[:, :2] - 0.5).max() <= STEP16
    assert outside[:, 2].min() >= 1.0 - STEP16


def _tilted_texels(encoded: np.ndarray, degrees: float) -> int:
    n = encoded * 2.0 - 1.0
    return int((n[..., 2] < np.cos(np.radians(degrees))).sum())


# ---------------------------------------------------------------- the generator

def test_generator_is_deterministic_and_keeps_the_contract_at_small_sizes(tmp_path: Path) -> None:
    tool = _tool()
    first, second = tmp_path / "a", tmp_path / "b"
    tool.write_assets(first, 128, mesh_columns=48, mesh_rows=40)
    assert tool.main(["--out", str(second), "--size", "128"]) == 0
    a, b = _files(first), _files(second)
    for mesh in ("head.obj", "head.glb"):  # the CLI writes the full-resolution mesh
        a.pop(mesh), b.pop(mesh)
    assert sorted(a) == sorted(b) and a == b
    tool.write_assets(second, 128, mesh_columns=48, mesh_rows=40)
    assert _files(first) == _files(second)
    expected = {f"layers/{n}_{kind}.png" for n in layout.LAYERS for kind in ("normal", "albedo")}
    expected |= {f"masks/{n}.png" for n in layout.LAYERS}
    assert expected <= set(a)
    # At 128 texels the soft edges are a texel or two wide; layers must still stop at their masks.
    for name in layout.LAYERS:
        mask = read_mask(first / "masks" / f"{name}.png")
        _flat_outside(read_image(first / "layers" / f"{name}_normal.png"), mask > 0)
        assert np.all(read_image(first / "layers" / f"{name}_albedo.png")[mask == 0] == 1.0)


def test_generator_refuses_a_size_too_small(tmp_path: Path) -> None:
    tool = _tool()
    assert tool.main(["--out", str(tmp_path), "--size", "8"]) == 2
    assert not any(tmp_path.iterdir())


# ---------------------------------------------------------------- the committed maps

@pytest.fixture(scope="module")
def region() -> np.ndarray:
    return read_mask(MAPS / "face_region.png")


@pytest.fixture(scope="module")
def masks() -> dict[str, np.ndarray]:
    return {name: read_mask(MAPS / "masks" / f"{name}.png") for name in layout.LAYERS}


@pytest.fixture(scope="module")
def packed() -> dict[str, np.ndarray]:
    """MetaHuman's 37 single-region masks, by name (``wm1_blink_L``)."""
    return {name: read_mask(MAPS / "metahuman" / "masks" / f"head_{name}_msk.png")
            for name in layout.METAHUMAN_MASKS}


def test_every_file_of_the_contract_is_there_at_its_size_and_depth(
    disk_format: Callable[[Path], str],
) -> None:
    depth = {"face_region.png": ("uint8", 1), "base_normal.png": ("uint16", 3),
             "base_albedo.png": ("uint8", 3)}
    for name in layout.LAYERS:
        depth[f"layers/{name}_normal.png"] = ("uint16", 3)
        depth[f"layers/{name}_albedo.png"] = ("uint8", 3)
        depth[f"masks/{name}.png"] = ("uint8", 1)
    for wm in ("wm1", "wm2", "wm3"):
        depth[f"metahuman/{wm}_normal.png"] = ("uint16", 3)
        depth[f"metahuman/{wm}_albedo.png"] = ("uint8", 3)
    for name in layout.METAHUMAN_MASKS:
        depth[f"metahuman/masks/head_{name}_msk.png"] = ("uint8", 1)
    for relative, (fmt, channels) in depth.items():
        path = MAPS / relative
        assert disk_format(path) == fmt, relative
        assert read_image(path).shape == (SIZE, SIZE, channels), relative
    assert (MAPS / "head.obj").is_file() and (MAPS / "head.glb").is_file()
    total = sum(p.stat().st_size for p in MAPS.rglob("*") if p.is_file())
    assert total < 30e6


def test_face_region_is_binary_and_holds_the_face_landmarks(region: np.ndarray) -> None:
    assert set(np.unique(region)) == {0.0, 1.0}
    for name, uv in LM.items():
        inside = _at(region, uv) == 1.0
        assert inside == (name not in ("crown", "ear_L", "ear_R", "neck_base")), name


def test_every_mask_lies_inside_the_face_region(
    region: np.ndarray, masks: dict[str, np.ndarray], packed: dict[str, np.ndarray]
) -> None:
    for name, mask in masks.items():
        assert mask.max() == 1.0 and 0 < mask[(mask > 0) & (mask < 1)].size, name  # soft edges
        assert np.all(region[mask > 0] == 1.0), name
    for name, mask in packed.items():
        assert mask.max() > 0.9 and np.all(region[mask > 0] == 1.0), name


def test_each_layer_is_flat_outside_its_mask_and_creased_inside(
    masks: dict[str, np.ndarray],
) -> None:
    for name, mask in masks.items():
        normal = read_image(MAPS / "layers" / f"{name}_normal.png")
        _flat_outside(normal, mask > 0)
        assert _tilted_texels(normal, 15) > 150, name
        albedo = read_image(MAPS / "layers" / f"{name}_albedo.png")
        assert np.all(albedo[mask == 0] == 1.0), name
        assert albedo.min() < 0.85, name  # its creases darken
        assert np.all(albedo[..., 0] >= albedo[..., 2] - STEP8), name  # and warm, not blue


def test_metahuman_maps_are_flat_outside_their_zones_masks(packed: dict[str, np.ndarray]) -> None:
    for wm, zones in layout.METAHUMAN_ZONES.items():
        covered = np.zeros((SIZE, SIZE), dtype=bool)
        for zone in zones:
            covered |= packed[layout.metahuman_mask(wm, zone)] > 0
        normal = read_image(MAPS / "metahuman" / f"{wm}_normal.png")
        _flat_outside(normal, covered)
        assert _tilted_texels(normal, 15) > 300, wm
        assert np.all(read_image(MAPS / "metahuman" / f"{wm}_albedo.png")[~covered] == 1.0), wm


def test_metahuman_maps_hold_the_layers_of_their_regions() -> None:
    for wm, layer in (("wm1", "forehead_raise"), ("wm1", "chin"), ("wm2", "brow_furrow"),
                      ("wm2", "neck"), ("wm3", "crows_feet_L"), ("wm3", "nasolabial_R")):
        wmap = read_image(MAPS / "metahuman" / f"{wm}_normal.png")
        mask = read_mask(MAPS / "masks" / f"{layer}.png") > 0.5
        part = read_image(MAPS / "layers" / f"{layer}_normal.png")
        # Regions that touch add heights, so compare where this layer's mask is solid and alone.
        assert np.median(np.abs(wmap[mask] - part[mask])) <= STEP16, (wm, layer)


def test_metahuman_masks_split_the_layer_masks_left_right_inner_outer_and_by_quadrant(
    masks: dict[str, np.ndarray], packed: dict[str, np.ndarray]
) -> None:
    def close(names: list[str], whole: np.ndarray) -> None:
        total = sum(packed[n] for n in names)
        assert np.abs(total - whole).max() <= len(names) * STEP8 / 2 + 1e-6, names

    close([f"wm1_browsRaise{p}_{s}" for p in ("Inner", "Outer") for s in "LR"],
          masks["forehead_raise"])
    close(["wm2_browsDown_L", "wm2_browsDown_R"], masks["brow_furrow"])
    close(["wm2_noseWrinkler_L", "wm2_noseWrinkler_R"], masks["nose_wrinkle"])
    close(["wm1_chinRaise_L", "wm1_chinRaise_R"], masks["chin"])
    close(["wm2_neckStretch_L", "wm2_neckStretch_R"], masks["neck"])
    close([f"wm1_purse_{q}" for q in ("UL", "UR", "DL", "DR")], masks["lip_purse"])
    close(["wm3_cheekRaiseUpper_L"], masks["crows_feet_L"])
    close(["wm3_smile_R"], masks["nasolabial_R"])
    for name, mask in packed.items():
        if name == "wm1_jawOpen":
            assert abs(_centroid(mask)[0] - 0.5) < 1e-3
            continue
        u, v = _centroid(mask)
        assert (u > 0.5) == name.endswith(("_L", "L")), name
        mirror = name[:-1] + ("R" if name.endswith("L") else "L")
        assert np.abs(mask - packed[mirror][:, ::-1]).max() <= STEP8 + 1e-6, name
        if name[-2] in "UD":  # the mouth's quadrants: upper above the mouth's line
            assert (v > LM["mouth"][1]) == (name[-2] == "U"), name
    for inner, outer in (("wm1_browsRaiseInner_L", "wm1_browsRaiseOuter_L"),
                         ("wm3_cheekRaiseInner_L", "wm3_cheekRaiseOuter_L")):
        assert _centroid(packed[inner])[0] < _centroid(packed[outer])[0]


def test_left_and_right_layers_mirror_each_other(masks: dict[str, np.ndarray]) -> None:
    for left in ("crows_feet_L", "nasolabial_L"):
        right = left[:-1] + "R"
        assert np.abs(masks[left] - masks[right][:, ::-1]).max() <= STEP8 + 1e-6
        nl = read_image(MAPS / "layers" / f"{left}_normal.png")
        nr = read_image(MAPS / "layers" / f"{right}_normal.png")[:, ::-1]
        # Mirroring u flips the sign of the slope along u: red mirrors about 0.5.
        assert np.abs(nl[..., 0] - (1.0 - nr[..., 0])).max() <= 2 * STEP16
        assert np.abs(nl[..., 1:] - nr[..., 1:]).max() <= 2 * STEP16


def test_each_wrinkle_sits_in_its_place_in_the_layout(masks: dict[str, np.ndarray]) -> None:
    c = {name: _centroid(mask) for name, mask in masks.items()}
    # Vertical order, top to bottom, and the midline regions centred.
    order = ["forehead_raise", "brow_furrow", "nose_wrinkle", "nasolabial_L", "lip_purse",
             "chin", "neck"]
    heights = [c[name][1] for name in order]
    assert heights == sorted(heights, reverse=True)
    for name in ("forehead_raise", "brow_furrow", "nose_wrinkle", "lip_purse", "chin", "neck"):
        assert abs(c[name][0] - 0.5) < 0.005, name
    assert c["forehead_raise"][1] > LM["brow_L"][1] + 0.04
    assert (masks["forehead_raise"][uv_grid(SIZE)[1] < LM["brow_L"][1]] == 0).all()
    assert LM["eye_L"][1] < c["brow_furrow"][1] < LM["forehead"][1]
    assert LM["nose_tip"][1] < c["nose_wrinkle"][1] < LM["glabella"][1]
    assert c["neck"][1] < LM["chin"][1] - 0.1
    for side, sign in (("L", 1), ("R", -1)):
        # Crow's feet beyond the outer eye corner, at eye height.
        assert sign * (c[f"crows_feet_{side}"][0] - LM[f"eye_outer_{side}"][0]) > 0.01
        assert abs(c[f"crows_feet_{side}"][1] - LM[f"eye_{side}"][1]) < 0.02
        # The nasolabial fold runs from beside the nose wing to beside the mouth corner.
        u, v = c[f"nasolabial_{side}"]
        assert sign * (u - 0.5) > sign * (LM[f"nose_wing_{side}"][0] - 0.5)
        assert LM[f"mouth_corner_{side}"][1] < v < LM[f"nose_wing_{side}"][1]
        assert _at(masks[f"nasolabial_{side}"], LM[f"eye_{side}"]) == 0.0
    assert _at(masks["lip_purse"], LM["mouth"]) == 0.0  # the lips themselves are left alone
    assert _at(masks["lip_purse"], (0.5, LM["mouth"][1] + 0.035)) > 0.9  # the upper lip's skin
    assert _at(masks["brow_furrow"], LM["glabella"]) == 1.0
    assert _at(masks["chin"], LM["chin"]) == 1.0
    assert _at(masks["neck"], LM["neck"]) == 1.0


def test_layout_json_records_the_landmarks() -> None:
    record = json.loads((MAPS / "layout.json").read_text())
    assert record["size"] == SIZE
    assert {k: tuple(v) for k, v in record["landmarks"].items()} == LM
    assert record["layers"] == list(layout.LAYERS)


def test_base_maps_hold_pores_and_skin_colour() -> None:
    base = read_image(MAPS / "base_normal.png") * 2.0 - 1.0
    assert np.abs(np.linalg.norm(base, axis=-1) - 1.0).max() < 1e-3
    tilt = np.degrees(np.arccos(np.clip(base[..., 2], -1, 1)))
    assert 2.0 < np.median(tilt) < 15.0 and np.percentile(tilt, 99.9) < 45.0
    # Pores are pits: small dark dots under a light from any side, so slopes point every way.
    assert (base[..., 0] > 0.1).mean() > 0.05 and (base[..., 0] < -0.1).mean() > 0.05
    albedo = read_image(MAPS / "base_albedo.png")
    for name in ("cheek_L", "cheek_R", "forehead", "chin", "neck"):
        r, g, b = _at(albedo, LM[name])
        assert r > g > b and r > 0.6, name
    assert _at(albedo, (0.5, 0.456))[0] > 1.4 * _at(albedo, (0.5, 0.456))[1]  # red lips


# ---------------------------------------------------------------- the mesh

@pytest.fixture(scope="module")
def mesh() -> trimesh.Trimesh:
    return trimesh.load(MAPS / "head.obj", process=False)


def test_mesh_uvs_cover_every_face(mesh: trimesh.Trimesh) -> None:
    uv = mesh.visual.uv
    assert uv.shape == (len(mesh.vertices), 2)
    assert uv.min() >= 0.0 and uv.max() <= 1.0
    tri = uv[mesh.faces]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area = (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / 2
    assert area.min() > 0.0  # every face has UV area, wound the same way as in 3D
    # Together they tile the unit square once, less the half of each pole band left uncovered
    # where a band's triangles meet their pole.
    bands = len(np.unique(uv[:, 1])) - 1
    assert area.sum() == pytest.approx(1.0 - 1.0 / bands, abs=1e-6)
    assert mesh.area_faces.min() > 0.0


def test_mesh_is_closed_outward_and_oriented_as_the_contract_says(mesh: trimesh.Trimesh) -> None:
    welded = mesh.copy()
    welded.merge_vertices(merge_tex=True, merge_norm=True)
    assert welded.is_watertight and welded.volume > 0
    normals = mesh.vertex_normals
    assert np.abs(np.linalg.norm(normals, axis=1) - 1.0).max() < 1e-3
    assert (np.einsum("ij,ij->i", normals, mesh.vertices) > 0).all()
    v, uv = mesh.vertices, mesh.visual.uv
    nose = np.argmax(v[:, 2])  # faces +Z: the nose tip is the frontmost point
    assert np.hypot(*(uv[nose] - LM["nose_tip"])) < 0.02
    crown = np.argmax(v[:, 1])  # +Y up
    assert uv[crown][1] > 0.97 and uv[np.argmin(v[:, 1])][1] < 0.1
    assert (uv[v[:, 0] > 1e-4, 0] > 0.5).all() and (uv[v[:, 0] < -1e-4, 0] < 0.5).all()
    ear = np.argmax(v[:, 0])  # the character's left ear sticks out furthest along +X
    assert np.hypot(*(uv[ear] - LM["ear_L"])) < 0.05


def test_mesh_relief_follows_the_landmarks(mesh: trimesh.Trimesh) -> None:
    """Features stand out where the layout puts them: eyes sunk, nose and chin forward."""
    uv, depth = mesh.visual.uv, mesh.vertices[:, 2]

    def z(name: str) -> float:
        return float(depth[np.argmin(np.hypot(*(uv - LM[name]).T))])

    assert z("nose_tip") > z("nose_bridge") > z("eye_L")
    assert z("cheek_L") > z("eye_L") and z("brow_L") > z("eye_L")
    assert abs(z("eye_L") - z("eye_R")) < 1e-3


# ---------------------------------------------------------------- the head's blendshapes

_DTYPES = {5125: "<u4", 5126: "<f4"}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def _read_glb(data: bytes) -> tuple[dict, bytes]:
    """A GLB's JSON and BIN chunks, read here from the specification (glTF 2.0, 4.4)."""
    magic, version, length = struct.unpack_from("<4sII", data)
    assert (magic, version, length) == (b"glTF", 2, len(data))
    size, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    doc = json.loads(data[20:20 + size])
    bin_size, bin_kind = struct.unpack_from("<I4s", data, 20 + size)
    assert bin_kind == b"BIN\0"
    return doc, data[28 + size:28 + size + bin_size]


def _accessor(doc: dict, blob: bytes, index: int) -> np.ndarray:
    """An accessor's values, with sparse substitution (zeros where it has no buffer view)."""
    acc = doc["accessors"][index]
    shape = (acc["count"], _WIDTH[acc["type"]])

    def read(view: int, dtype: str, count: int, width: int, offset: int = 0) -> np.ndarray:
        bv = doc["bufferViews"][view]
        start = bv.get("byteOffset", 0) + offset
        return np.frombuffer(blob, dtype, count * width, start).reshape(count, width)

    values = (read(acc["bufferView"], _DTYPES[acc["componentType"]], *shape)
              if "bufferView" in acc else np.zeros(shape, np.float32)).copy()
    if "sparse" in acc:
        sp = acc["sparse"]
        at = read(sp["indices"]["bufferView"], _DTYPES[sp["indices"]["componentType"]],
                  sp["count"], 1)[:, 0]
        values[at] = read(sp["values"]["bufferView"], "<f4", sp["count"], shape[1])
    return values


@pytest.fixture(scope="module")
def glb() -> tuple[dict, bytes]:
    return _read_glb((MAPS / "head.glb").read_bytes())


@pytest.fixture(scope="module")
def demo_mesh() -> head.HeadMesh:
    return head.head_mesh(192, 160)  # what write_assets writes by default


def test_committed_head_glb_is_what_the_generator_makes_now(demo_mesh: head.HeadMesh) -> None:
    made = _tool().head_glb(demo_mesh, shapes.head_shapes(demo_mesh))
    assert made == (MAPS / "head.glb").read_bytes(), \
        "maps/head.glb is stale: run tools/make_demo_assets.py"


def test_head_glb_holds_the_head_and_a_named_target_per_shape(
    glb: tuple[dict, bytes], demo_mesh: head.HeadMesh, mesh: trimesh.Trimesh,
) -> None:
    doc, blob = glb
    assert doc["asset"]["version"] == "2.0" and len(doc["meshes"]) == 1
    gmesh = doc["meshes"][0]
    assert gmesh["extras"]["targetNames"] == list(shapes.SHAPE_NAMES)
    assert gmesh["weights"] == [0.0] * len(shapes.SHAPE_NAMES)
    (prim,) = gmesh["primitives"]
    attrs = prim["attributes"]
    positions = _accessor(doc, blob, attrs["POSITION"])
    assert np.array_equal(positions, demo_mesh.vertices.astype(np.float32))
    assert np.abs(positions - mesh.vertices).max() < 1e-5  # head.obj: the same head
    uv = _accessor(doc, blob, attrs["TEXCOORD_0"])
    assert np.array_equal(uv[:, 1], (1.0 - demo_mesh.uv[:, 1]).astype(np.float32))  # v down
    normals = _accessor(doc, blob, attrs["NORMAL"])
    assert np.abs(np.linalg.norm(normals, axis=1) - 1).max() < 1e-5
    tangents = _accessor(doc, blob, attrs["TANGENT"])  # one per vertex: none split
    assert tangents.shape == (len(positions), 4) and set(np.unique(tangents[:, 3])) == {1.0}
    assert np.abs(np.linalg.norm(tangents[:, :3], axis=1) - 1).max() < 1e-5
    assert np.abs(np.einsum("ij,ij->i", tangents[:, :3], normals)).max() < 1e-5
    faces = _accessor(doc, blob, prim["indices"]).reshape(-1, 3)
    assert np.array_equal(faces, demo_mesh.faces)
    # Every target's POSITION and NORMAL deltas are sparse, and its bounds are exact.
    for target in prim["targets"]:
        for key in ("POSITION", "NORMAL"):
            acc = doc["accessors"][target[key]]
            assert "bufferView" not in acc and acc["sparse"]["count"] < len(positions) / 4
        delta = _accessor(doc, blob, target["POSITION"])
        acc = doc["accessors"][target["POSITION"]]
        assert acc["min"] == delta.min(axis=0).tolist() and acc["max"] == delta.max(axis=0).tolist()
    # trimesh (which Blender-like loaders resemble) reads the same neutral head.
    loaded = trimesh.load(MAPS / "head.glb", force="mesh", process=False)
    assert np.array_equal(np.asarray(loaded.vertices, np.float32), positions)
    assert np.array_equal(np.asarray(loaded.faces), faces)


def test_head_glb_deforms_as_the_generator_at_random_weights(
    glb: tuple[dict, bytes], demo_mesh: head.HeadMesh,
) -> None:
    doc, blob = glb
    (prim,) = doc["meshes"][0]["primitives"]
    positions = _accessor(doc, blob, prim["attributes"]["POSITION"])
    targets = np.stack([_accessor(doc, blob, t["POSITION"]) for t in prim["targets"]])
    made = shapes.head_shapes(demo_mesh)
    n = len(positions)
    generated = Head(positions, demo_mesh.faces.astype(np.uint32), np.arange(n, dtype=np.int32),
                     demo_mesh.uv.astype(np.float32), np.zeros(len(demo_mesh.faces), np.int32),
                     ("face",), made, "generator")
    rng = np.random.default_rng(16)
    for weights in (rng.random(len(made)), rng.random(len(made)) * (rng.random(len(made)) < 0.3)):
        ours = positions + np.einsum("s,svk->vk", weights.astype(np.float32), targets)
        assert np.abs(ours - deform(generated, weights)).max() < 2e-7  # float32 rounding


def test_facerigs_gltf_reader_reads_head_glb_as_the_generator_made_it(
    demo_mesh: head.HeadMesh,
) -> None:
    read = load_head(BUNDLED_HEAD_SHAPES)
    made = shapes.head_shapes(demo_mesh)
    assert read.shapes.names == made.names
    assert np.array_equal(read.positions[read.vertex_source], demo_mesh.vertices.astype(np.float32))
    assert np.abs(read.uv - demo_mesh.uv).max() < 1e-7  # flipped back to v up
    for name, ours, theirs in zip(made.names, made.deltas, read.shapes.deltas):
        assert ours.shape == theirs.shape, name  # as sparse as the generator made it
    rng = np.random.default_rng(7)
    for weights in (rng.random(len(made)), np.zeros(len(made))):
        expected = demo_mesh.vertices.astype(np.float32) + np.einsum(
            "s,svk->vk", weights.astype(np.float32), made.dense(len(demo_mesh.vertices)))
        assert np.abs(deform(read, weights)[read.vertex_source] - expected).max() < 2e-7
    assert np.array_equal(deform(read, np.zeros(len(made))), read.positions)
