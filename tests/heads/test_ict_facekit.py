"""The ICT-FaceKit head (26,719 vertices, 57 expression OBJs, 12 materials, UDIM tiles),
read as a folder of OBJ files and deformed, held to sums taken from its files directly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support.heads import LIVELINK

from facerig.curves.readers import read_curves
from facerig.heads import deform, surface
from facerig.heads.frames import shape_weights
from facerig.rig.weights import curve_frames

MATERIALS = ("M_Face", "M_BackHead", "M_GumsTongue", "M_Teeth", "M_ScleraLeft", "M_IrisLeft",
             "M_ScleraRight", "M_IrisRight", "M_LacrimalFluid", "M_EyeBlend", "M_EyeOcclusion",
             "M_EyeLashes")


def vertices_of(path: Path) -> np.ndarray:
    """An OBJ file's ``v`` records, read line by line (not by the reader under test)."""
    rows = [line.split()[1:4] for line in path.read_text().splitlines() if line.startswith("v ")]
    return np.array(rows, dtype=np.float64)


def test_the_whole_head_is_read(ict_head, ict_folder):
    head = ict_head
    assert head.positions.shape == (26_719, 3)
    assert len(head.shapes) == 57
    assert set(head.shapes.names) == {p.stem for p in ict_folder.glob("*.obj")} - {
        "generic_neutral_mesh"}
    assert head.materials == MATERIALS
    assert len(head.uv) == 28_911  # one render vertex per vt: the seams split
    tiles = 1001 + np.floor(head.uv[:, 0]).astype(int) + 10 * np.floor(head.uv[:, 1]).astype(int)
    assert set(np.unique(tiles)) == set(range(1001, 1008))
    face = head.face_material == MATERIALS.index("M_Face")
    face_tiles = np.unique(tiles[head.faces[face].reshape(-1)])
    assert face_tiles.tolist() == [1001]
    # 26,384 polygons (548 triangles, 25,836 quads) make 52,220 triangles
    assert len(head.faces) == 548 + 2 * 25_836


def test_weights_zero_give_the_neutral_exactly(ict_head, ict_folder):
    neutral = vertices_of(ict_folder / "generic_neutral_mesh.obj").astype(np.float32)
    assert np.array_equal(deform(ict_head, np.zeros(57)), neutral)


def test_deformation_is_the_sum_of_the_shape_files(ict_head, ict_folder):
    rng = np.random.default_rng(16)
    weights = rng.uniform(-0.2, 1.0, len(ict_head.shapes))
    neutral = vertices_of(ict_folder / "generic_neutral_mesh.obj")
    expected = neutral.copy()
    for name, weight in zip(ict_head.shapes.names, weights):
        expected += weight * (vertices_of(ict_folder / f"{name}.obj") - neutral)
    got = deform(ict_head, weights)
    assert got.dtype == np.float32
    assert np.abs(got - expected).max() / np.abs(expected).max() < 1e-6


def test_one_shape_moves_its_own_region(ict_head, ict_folder):
    """``jawOpen`` lowers the chin by centimetres and the forehead hardly at all; the
    sparse deltas hold exactly the vertices the file moves."""
    s = ict_head.shape_index("jawOpen")
    neutral = vertices_of(ict_folder / "generic_neutral_mesh.obj")
    moved = vertices_of(ict_folder / "jawOpen.obj") - neutral
    assert np.array_equal(ict_head.shapes.indices[s], np.flatnonzero(np.any(moved != 0, 1)))
    weights = np.zeros(57)
    weights[s] = 1
    shift = deform(ict_head, weights) - ict_head.positions
    face = neutral[:9409]  # the kit's face region
    forehead = face[:, 1] > np.percentile(face[:, 1], 90)
    drop = -shift[:9409, 1].min()
    assert drop > 3.0  # centimetres
    assert np.abs(shift[:9409][forehead]).max() < 0.05 * drop


@pytest.mark.parametrize("seed", [0, 1])
def test_each_frame_has_unit_tangents_in_its_surface(ict_head, seed):
    weights = np.random.default_rng(seed).uniform(0, 1, 57)
    mesh = surface(ict_head, deform(ict_head, weights))
    tangent = mesh.tangents[:, :3]
    np.testing.assert_allclose(np.linalg.norm(tangent, axis=1), 1, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1, atol=1e-5)
    assert np.abs((tangent * mesh.normals).sum(axis=1)).max() < 1e-5
    assert set(np.unique(mesh.tangents[:, 3])) <= {-1.0, 1.0}
    reference = ict_head.plan.reference(deform(ict_head, weights))
    np.testing.assert_allclose(mesh.tangents, reference.tangents, atol=1e-5)
    np.testing.assert_allclose(mesh.normals, reference.normals, atol=1e-5)


@pytest.mark.skipif(not LIVELINK.is_dir(), reason=f"no real Live Link takes here ({LIVELINK})")
def test_a_real_take_closes_both_eyes_where_it_blinks(ict_head):
    take = next(LIVELINK.glob("*alex_rom_3.csv"))
    curves = read_curves(take)
    frames = curve_frames(curves, 24.0)
    table = shape_weights(ict_head.shapes.names, curves, 24.0, frames)
    left, right = (ict_head.shape_index(f"eyeBlink_{side}") for side in "LR")
    both = np.minimum(table.weights[:, left], table.weights[:, right])
    frame = int(np.argmax(both))
    assert both[frame] > 0.8
    np.testing.assert_allclose(table.weights[frame, left],
                               curves["EyeBlinkLeft"].evaluate(frames[frame] / 24.0), rtol=1e-6)
    moved = deform(ict_head, table.weights[frame]) - ict_head.positions
    for s in (left, right):  # each lid's most moved vertex closes by about the take's amount
        deltas = ict_head.shapes.deltas[s]
        most = int(np.argmax(np.abs(deltas[:, 1])))
        lid = ict_head.shapes.indices[s][most]
        assert moved[lid, 1] / deltas[most, 1] > 0.8 * both[frame]
