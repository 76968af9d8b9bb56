"""The triangles a rig's maps cover: the face material's, in UV tile 1001."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from support.planes import plane_head, squeeze

from facerig.errors import InputError
from facerig.heads.materials import face_material_indices, face_triangles, udim_tiles


def test_tiles_are_udim_numbers_of_each_triangles_centre():
    uv = np.array([[0.2, 0.2], [0.4, 0.2], [0.3, 0.4], [1.2, 1.2], [1.4, 1.2], [1.3, 1.4],
                   [0.9, 2.1], [0.95, 2.2], [1.1, 2.3]])
    # the third triangle straddles u = 1, and its centroid (0.98, 2.2) is in tile 1021
    assert udim_tiles(uv[np.arange(9).reshape(3, 3)]).tolist() == [1001, 1012, 1021]


@pytest.mark.parametrize("materials, given, chosen", [
    (("M_Teeth", "M_Face", "face_skin"), (), [1]),   # the first named like face
    (("surface", "skin"), (), [0]),                  # "surface" is not a face: the first
    ((), (), [0]),
    (("M_Teeth", "M_Face", "M_Lips"), ("M_Lips", "M_Face"), [2, 1]),
])
def test_the_face_materials_are_those_named_else_like_face_else_the_first(materials, given,
                                                                          chosen):
    assert face_material_indices(materials, given) == chosen


def test_a_face_material_the_head_lacks_is_refused_listing_its_materials():
    with pytest.raises(InputError, match=r"--face-materials skin: the head has no such "
                                         r"material \(it has M_Face, M_Teeth\)"):
        face_material_indices(("M_Face", "M_Teeth"), ("skin",))


def test_face_triangles_are_the_face_material_in_tile_1001():
    head = plane_head({"s": squeeze(0.2, 0.3, 0.8)})
    assert face_triangles(head).all()
    # half the triangles another material, and a quarter moved to tile 1002
    material = (np.arange(len(head.faces)) % 2).astype(np.int32)
    uv = head.uv.copy()
    moved = np.unique(head.faces[: len(head.faces) // 4])
    uv[moved, 0] += 1.0
    other = replace(head, face_material=material, materials=("M_Face", "M_Teeth"), uv=uv)
    tiles = udim_tiles(uv[head.faces])
    expected = (material == 0) & (tiles == 1001)
    assert 0 < expected.sum() < len(head.faces) // 2
    assert np.array_equal(face_triangles(other), expected)
