"""Write the bundled demo face: head mesh and its blendshapes, skin maps, wrinkle layers, masks, MetaHuman maps and masks.

    .venv/bin/python tools/make_demo_assets.py --out maps --size 1024 --preview docs/assets.png

Deterministic: the same arguments write the same bytes. The layout is documented in
``facerig.demo.layout.LANDMARKS`` and ``facerig.demo.regions.REGIONS``, written to
``<out>/layout.json``. ``head.glb`` is the head with the ARKit blendshapes of
``facerig.demo.shapes`` as named morph targets; it is packed with pygltflib (the ``test``
extra), which the asset tool alone needs.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import trimesh
from trimesh.exchange.obj import export_obj

from facerig.demo import creases, head, layout, regions, shapes, skin
from facerig.demo.layout import face_crop
from facerig.maps.blend import blend_stack
from facerig.maps.normals import from_heights
from facerig.review.contactsheet import Card, contact_sheet
from facerig.errors import InputError
from facerig.heads import deform, load_head
from facerig.heads.head import Shapes
from facerig.heads.surface import tangent_mesh
from facerig.io.files import atomic_target, ensure_folder, write_text
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals
from facerig.review.stills import render_views
from facerig.review.mapviews import diffuse, encoded_rgb
from facerig.paper.testmaps import uv_grid

__all__ = ["head_glb", "write_assets", "preview", "main"]

_OBJ_DIGITS = 5
_FLOAT, _UINT32 = 5126, 5125  # glTF component types
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963


def _write_mesh(path: Path, mesh: head.HeadMesh) -> None:
    visual = trimesh.visual.TextureVisuals(uv=mesh.uv)
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, vertex_normals=mesh.normals,
                         visual=visual, process=False)
    text = export_obj(tm, include_normals=True, include_color=False, include_texture=True,
                      write_texture=False, digits=_OBJ_DIGITS, header="facerig demo head")
    write_text(path, text)


def head_glb(mesh: head.HeadMesh, shapes: Shapes) -> bytes:
    """The head as a GLB (glTF 2.0 binary): one mesh with POSITION, NORMAL, TANGENT
    (MikkTSpace, as facerig draws it) and TEXCOORD_0, the skin maps beside it as its
    material's textures, and one morph target per shape, named in ``mesh.extras.targetNames``
    (where three.js and Blender read them), at weight 0. Each target's POSITION and NORMAL
    deltas are sparse accessors: only the vertices a shape moves, and those whose normals
    it turns, are stored."""
    import pygltflib as gl  # the asset tool's own dependency

    blob = bytearray()
    views: list[gl.BufferView] = []
    accessors: list[gl.Accessor] = []

    def view(data: np.ndarray, target: int | None = None) -> int:
        views.append(gl.BufferView(buffer=0, byteOffset=len(blob), byteLength=data.nbytes,
                                   target=target))
        blob.extend(np.ascontiguousarray(data).tobytes())  # 4-byte values: aligned
        return len(views) - 1

    def accessor(data: np.ndarray, kind: str, *, target: int | None = _ARRAY_BUFFER,
                 bounds: bool = False) -> int:
        accessors.append(gl.Accessor(
            bufferView=view(data, target), componentType=_FLOAT if data.dtype == np.float32
            else _UINT32, count=len(data), type=kind,
            min=data.min(axis=0).tolist() if bounds else None,
            max=data.max(axis=0).tolist() if bounds else None))
        return len(accessors) - 1

    def sparse(delta: np.ndarray, *, bounds: bool) -> int:
        """A VEC3 accessor of ``delta`` (Nx3 float32) holding only its nonzero rows."""
        at = np.flatnonzero(delta.any(axis=1)).astype(np.uint32)
        accessors.append(gl.Accessor(
            byteOffset=None, componentType=_FLOAT, count=len(delta), type="VEC3",
            min=delta.min(axis=0).tolist() if bounds else None,
            max=delta.max(axis=0).tolist() if bounds else None,
            sparse=gl.Sparse(count=len(at),
                             indices=gl.AccessorSparseIndices(bufferView=view(at),
                                                              componentType=_UINT32),
                             values=gl.AccessorSparseValues(bufferView=view(delta[at])))))
        return len(accessors) - 1

    positions = mesh.vertices.astype(np.float32)
    normals = mesh.normals.astype(np.float32)
    uv = np.stack([mesh.uv[:, 0], 1.0 - mesh.uv[:, 1]], axis=1).astype(np.float32)  # glTF: v down
    # No UV triangle is mirrored, so the tangents split no vertex.
    tangents = tangent_mesh(mesh.vertices, mesh.faces, mesh.uv, normals=mesh.normals).tangents
    attributes = gl.Attributes(POSITION=accessor(positions, "VEC3", bounds=True),
                               NORMAL=accessor(normals, "VEC3"), TANGENT=accessor(tangents, "VEC4"),
                               TEXCOORD_0=accessor(uv, "VEC2"))
    indices = accessor(mesh.faces.reshape(-1).astype(np.uint32), "SCALAR",
                       target=_ELEMENT_ARRAY_BUFFER)
    targets = []
    for delta in shapes.dense(len(positions)):
        moved = head.welded_normals(mesh, mesh.vertices + delta).astype(np.float32)
        targets.append(gl.Attributes(POSITION=sparse(delta, bounds=True),
                                     NORMAL=sparse(moved - normals, bounds=False)))
    primitive = gl.Primitive(attributes=attributes, indices=indices, material=0,
                             targets=targets)
    textures = [gl.Texture(sampler=0, source=i) for i in range(2)]
    material = gl.Material(
        name="face", normalTexture=gl.NormalMaterialTexture(index=1),
        pbrMetallicRoughness=gl.PbrMetallicRoughness(
            baseColorTexture=gl.TextureInfo(index=0), metallicFactor=0.0, roughnessFactor=0.55))
    gltf = gl.GLTF2(
        asset=gl.Asset(generator="facerig tools/make_demo_assets.py", version="2.0"),
        scene=0, scenes=[gl.Scene(nodes=[0])], nodes=[gl.Node(mesh=0, name="head")],
        meshes=[gl.Mesh(name="head", primitives=[primitive], weights=[0.0] * len(shapes),
                        extras={"targetNames": list(shapes.names)})],
        materials=[material], textures=textures,
        samplers=[gl.Sampler(magFilter=9729, minFilter=9987, wrapS=10497, wrapT=33071)],
        images=[gl.Image(uri="base_albedo.png"), gl.Image(uri="base_normal.png")],
        accessors=accessors, bufferViews=views, buffers=[gl.Buffer(byteLength=len(blob))])
    gltf.set_binary_blob(bytes(blob))
    return b"".join(gltf.save_to_bytes())


def _write_bytes(path: Path, data: bytes) -> None:
    with atomic_target(path) as tmp:
        tmp.write_bytes(data)


def _layout_record(size: int) -> dict:
    return {
        "size": size,
        "uv": "u = 0.5 + (theta + 0.75 sin theta) / 2 pi around the head (face at u = 0.5, "
              "character's left at u > 0.5); v from the neck base (0) to the crown (1)",
        "landmarks": {name: list(uv) for name, uv in layout.LANDMARKS.items()},
        "regions": {
            name: {"centre": list(r.centre), "radii": list(r.radii), "angle": r.angle,
                   "edge": r.edge, "hole": None if r.hole is None else list(r.hole)}
            for name, r in regions.REGIONS.items()
        },
        "layers": list(layout.LAYERS),
        "metahuman": {"maps": {k: list(v) for k, v in layout.METAHUMAN_MAPS.items()},
                      "zones": {k: list(v) for k, v in layout.METAHUMAN_ZONES.items()},
                      "masks": [f"masks/head_{name}_msk.png" for name in layout.METAHUMAN_MASKS]},
    }


def _write_layer(folder: Path, stem: str, height: np.ndarray, region: np.ndarray) -> None:
    write_normals(folder / f"{stem}_normal.png", from_heights(height, region), bits=16)
    albedo = creases.crease_albedo(height * (region > 0))
    write_image(folder / f"{stem}_albedo.png", albedo, bits=8, colorspace="sRGB")


def write_assets(out: Path, size: int, *, mesh_columns: int = 192, mesh_rows: int = 160) -> dict:
    """Write every demo asset under ``out``; return the layout record (also layout.json)."""
    if size < 16:
        raise InputError(f"--size {size}: expected at least 16 texels")
    for folder in (out, out / "layers", out / "masks", out / "metahuman", out / "metahuman" / "masks"):
        ensure_folder(folder)
    u, v = uv_grid(size)
    write_image(out / "face_region.png", regions.face_region(u, v), bits=8)
    write_normals(out / "base_normal.png",
                  from_heights(skin.skin_height(size)), bits=16)
    write_image(out / "base_albedo.png", skin.skin_albedo(u, v), bits=8, colorspace="sRGB")
    heights = {name: creases.wrinkle_height(name, u, v) for name in regions.REGIONS}
    for name in layout.LAYERS:
        mask = regions.region_mask(name, u, v)
        write_image(out / "masks" / f"{name}.png", mask, bits=8)
        _write_layer(out / "layers", name, heights[name], np.round(mask * 255))
    masks = regions.metahuman_masks(u, v)
    for name, mask in masks.items():
        write_image(out / "metahuman" / "masks" / f"head_{name}_msk.png", mask, bits=8)
    for wm, parts in layout.METAHUMAN_MAPS.items():
        covered = np.zeros_like(u)
        for zone in layout.METAHUMAN_ZONES[wm]:
            covered = np.maximum(covered, np.round(masks[layout.metahuman_mask(wm, zone)] * 255))
        _write_layer(out / "metahuman", wm, sum(heights[r] for r in parts), covered)
    mesh = head.head_mesh(mesh_columns, mesh_rows)
    _write_mesh(out / "head.obj", mesh)
    _write_bytes(out / "head.glb", head_glb(mesh, shapes.head_shapes(mesh)))
    record = _layout_record(size)
    write_text(out / "layout.json", json.dumps(record, indent=1) + "\n")
    return record


def _outlined(image: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """``image`` (RGB, or grey HxW) with the mask's 0.5 contour drawn in yellow."""
    out = np.array(image, dtype=np.float32, copy=True)
    if out.ndim == 2:
        out = np.repeat(out[..., None], 3, axis=2)
    inside = mask > 0.5
    out[inside ^ np.roll(inside, 1, 0) | inside ^ np.roll(inside, 1, 1)] = (1.0, 0.85, 0.1)
    return out


def _coloured(masks: list[np.ndarray]) -> np.ndarray:
    """A viewable picture of many masks: each tinted by a hue of its own, summed."""
    hues = np.arange(len(masks)) * 0.618034 % 1.0
    palette = 0.5 + 0.5 * np.cos(2 * np.pi * (hues[:, None] + np.array([0.0, 1 / 3, 2 / 3])))
    return np.clip(sum(m[..., None] * c for m, c in zip(masks, palette)), 0, 1)


def preview(out: Path, path: Path, *, tile: int = 256) -> Path:
    """A contact sheet of the written assets: the head, the base maps, every layer (lit, with
    its mask's outline) and mask, the MetaHuman maps and packed masks, and some of the
    head's blendshapes."""
    albedo = read_image(out / "base_albedo.png")[..., :3]
    region = read_mask(out / "face_region.png")
    base = read_normals(out / "base_normal.png")
    size = albedo.shape[0]
    marks = np.array(albedo, copy=True)
    dot = max(size // 256, 1)
    for cu, cv in layout.LANDMARKS.values():
        r, c = int((1 - cv) * (size - 1)), int(cu * (size - 1))
        marks[max(r - dot, 0):r + dot + 1, max(c - dot, 0):c + dot + 1] = (0.1, 0.9, 0.2)
    layers = [read_normals(out / "layers" / f"{n}_normal.png") for n in layout.LAYERS]
    masks = [read_mask(out / "masks" / f"{n}.png") for n in layout.LAYERS]
    creases = np.prod([read_image(out / "layers" / f"{n}_albedo.png")[..., :3]
                       for n in layout.LAYERS], axis=0)
    cards = [
        Card("head.obj (front, three-quarter, side) with base_albedo and base_normal", render_views(
            trimesh.load(out / "head.obj", process=False), albedo, normals=base,
            yaws=(0, 35, 90), size=tile * 2)),
        Card("base_albedo with landmarks and face_region; base_normal; base_normal lit", [
            _outlined(marks, region), encoded_rgb(base), diffuse(base)]),
        Card("face: every layer compounded over the base (lit); layer albedo over base albedo", [
            face_crop(diffuse(blend_stack(base, layers, "compound"))),
            face_crop(albedo * creases)]),
    ]
    for start in range(0, len(layout.LAYERS), 5):
        names = layout.LAYERS[start:start + 5]
        group = range(start, start + len(names))
        cards.append(Card(f"layers, lit, with mask outline: {', '.join(names)}", [
            face_crop(_outlined(diffuse(layers[i]), masks[i])) for i in group]))
        cards.append(Card("their masks", [face_crop(masks[i]) for i in group]))
    cards.append(Card("metahuman wm1, wm2, wm3 normal maps, lit", [
        face_crop(diffuse(read_normals(out / "metahuman" / f"{wm}_normal.png")))
        for wm in layout.METAHUMAN_MAPS]))
    cards.append(Card("metahuman masks of wm1, wm2, wm3, each mask in a colour of its own", [
        face_crop(_coloured([read_mask(out / "metahuman" / "masks" / f"head_{m}_msk.png")
                             for m in dict.fromkeys(layout.metahuman_mask(wm, z) for z in zones)]))
        for wm, zones in layout.METAHUMAN_ZONES.items()]))
    cards += _shape_cards(out / "head.glb", albedo, base, tile)
    sheet = contact_sheet(cards, columns=1, tile=tile)
    return write_image(path, sheet, bits=8, colorspace="sRGB")


#: The shapes the contact sheet shows on head.glb, a card of five each.
_SHOWN = ("browInnerUp", "browDownLeft", "eyeBlinkLeft", "eyeSquintLeft", "noseSneerLeft",
          "mouthSmileLeft", "mouthFrownLeft", "jawOpen", "mouthPucker", "mouthFunnel")


def _shape_cards(glb: Path, albedo: np.ndarray, base: np.ndarray, tile: int) -> list[Card]:
    """head.glb as facerig reads it, each of :data:`_SHOWN` at weight 1 (the face, from a
    little to the character's left)."""
    head_file = load_head(glb)
    faces = head_file.faces.astype(np.int64)
    views = {}
    for name in _SHOWN:
        weights = np.zeros(len(head_file.shapes))
        weights[head_file.shape_index(name)] = 1.0
        posed = deform(head_file, weights)[head_file.vertex_source]
        tm = trimesh.Trimesh(posed, faces, visual=trimesh.visual.TextureVisuals(uv=head_file.uv),
                             process=False)
        view = render_views(tm, albedo, normals=base, yaws=(25,), size=tile * 2)[0]
        views[name] = view[tile * 2 // 5:tile * 7 // 5, tile // 2:tile * 3 // 2]  # the face
    return [Card(f"head.glb at weight 1: {', '.join(group)}", [views[n] for n in group])
            for group in (_SHOWN[:5], _SHOWN[5:])]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("maps"), help="output folder (maps)")
    parser.add_argument("--size", type=int, default=1024, help="map size in texels (1024)")
    parser.add_argument("--preview", type=Path, help="also write a contact sheet PNG here")
    args = parser.parse_args(argv)
    try:
        start = time.perf_counter()
        write_assets(args.out, args.size)
        print(f"wrote {args.out} at {args.size}x{args.size} in {time.perf_counter() - start:.1f} s")
        if args.preview is not None:
            start = time.perf_counter()
            preview(args.out, args.preview)
            print(f"wrote {args.preview} in {time.perf_counter() - start:.1f} s")
    except InputError as exc:
        print(f"facerig ERROR: make_demo_assets: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
