"""Which triangles wear the rig's maps: the face material's, in tile 1001. Measured on real
renders: a strongly tilted normal map changes a mapped quad and leaves a plain one (another
material, or UVs in tile 1002) as flat as with no map at all."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.errors import InputError
from facerig.heads.surface import tangent_mesh
from facerig.maps.normals import normalize
from facerig.review.framing import Framing
from facerig.review.paint import PLAIN_GREY, paint
from facerig.review.renderer import Renderer

SIZE = 64
VIEW = Framing(np.zeros(3), 1.0, 1.5)
TILTED = normalize(np.array([[[0.6, 0.0, 0.8]]], np.float32))
FLAT = np.array([[[0.0, 0.0, 1.0]]], np.float32)


def two_quads(right_offset=(0.0, 0.0)):
    """Quads side by side over -1..1 (left x < 0, right x > 0), each with UVs 0..1 shifted
    by its offset: two triangles each, faces 0-1 left, 2-3 right."""
    xy = np.array([[-1, -1], [0, -1], [0, 1], [-1, 1]], float)
    positions = np.vstack([xy, xy + [1, 0]])
    uv = np.vstack([xy + [1, 1], xy + [1, 1]]) / [1, 2]
    uv[4:] += right_offset
    faces = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    return tangent_mesh(np.column_stack([positions, np.zeros(8)]), faces, uv), uv, faces


def _halves(mesh, plan, normal):
    with Renderer(mesh, SIZE, paint=plan) as renderer:
        renderer.set_maps(normal=normal, albedo=np.full((1, 1, 3), 0.45))
        image = renderer.render(VIEW)
    return image[8:-8, 4:SIZE // 2 - 4], image[8:-8, SIZE // 2 + 4:-4]


@pytest.mark.parametrize("offset,materials,face", [((1.0, 0.0), ("M_Face",), ()),
                                                   ((0.0, 0.0), ("M_Face", "M_Teeth"), ())])
def test_a_plain_part_ignores_the_normal_map(offset, materials, face):
    mesh, uv, faces = two_quads(offset)
    plan = paint(mesh.uv, mesh.faces, np.array([0, 0, len(materials) - 1, len(materials) - 1]),
                 materials, face)
    assert plan.mapped.tolist() == [True, True, False, False]
    left_tilted, right_tilted = _halves(mesh, plan, TILTED)
    left_flat, right_flat = _halves(mesh, plan, FLAT)
    assert np.abs(left_tilted - left_flat).mean() > 0.05  # the face wears its map
    assert np.array_equal(right_tilted, right_flat)  # the plain part never samples it


def test_the_named_face_materials_wear_the_maps_and_a_missing_one_is_refused():
    mesh, _, _ = two_quads()
    materials = ("M_Skin", "M_Head")
    assert paint(mesh.uv, mesh.faces, np.array([0, 0, 1, 1]), materials).mapped.tolist() == [
        True, True, False, False]  # no name like face: the first
    plan = paint(mesh.uv, mesh.faces, np.array([0, 0, 1, 1]), materials, ["M_Head"])
    assert plan.mapped.tolist() == [False, False, True, True]
    assert plan.colours[0].tolist() == pytest.approx(PLAIN_GREY)
    with pytest.raises(InputError, match="--face-materials M_Eye: the head has no such "
                                         "material \\(it has M_Skin, M_Head\\)"):
        paint(mesh.uv, mesh.faces, np.array([0, 0, 1, 1]), materials, ["M_Eye"])


def test_a_head_all_in_tile_1001_draws_as_without_a_paint():
    mesh, _, _ = two_quads()
    plan = paint(mesh.uv, mesh.faces, np.zeros(4, np.int32), ("M_Face",))
    assert not plan.plain
    assert all(np.array_equal(a, b) for a, b in zip(_halves(mesh, plan, TILTED),
                                                    _halves(mesh, None, TILTED)))
