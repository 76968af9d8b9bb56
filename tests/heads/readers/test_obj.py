"""OBJ heads: polygons triangulated, materials kept, seams split, shapes held to the
neutral's topology, and every bad file named with its line."""

from __future__ import annotations

import numpy as np
import pytest
from support.heads import NEUTRAL, folder_of, shape_text

from facerig.errors import InputError
from facerig.heads import deform, load_head
from facerig.heads.readers.obj import read_obj, read_obj_folder

def test_polygons_become_fans_with_their_materials(tmp_path):
    path = tmp_path / "n.obj"
    path.write_text(NEUTRAL)
    head = read_obj(path)
    assert head.positions.shape == (7, 3)
    assert len(head.faces) == 2 + 3 and head.materials == ("skin", "lips")
    assert head.face_material.tolist() == [0, 0, 1, 1, 1]
    # vertex 2 (index 2) has two UVs (vt 3 and vt 8): two render vertices
    assert np.bincount(head.vertex_source).tolist() == [1, 1, 2, 1, 1, 1, 1]
    triangles = head.vertex_source[head.faces]
    assert triangles.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 6], [1, 6, 2]]
    np.testing.assert_allclose(head.uv[head.faces[4]], [[0.5, 0], [0.75, 1], [0.6, 1]])


def test_a_folder_reads_each_shape_sparsely(tmp_path):
    folder = folder_of(tmp_path, {
        "generic_neutral_mesh.obj": NEUTRAL,
        "jawOpen.obj": shape_text({0: (0, -0.5, 0), 1: (1, -0.25, 0)}),
        "smile_L.obj": shape_text({6: (1.5, 1.75, 0.25)}),
    })
    head = load_head(folder)
    assert head.shapes.names == ("jawOpen", "smile_L")
    assert [i.tolist() for i in head.shapes.indices] == [[0, 1], [6]]
    np.testing.assert_allclose(head.shapes.deltas[0], [[0, -0.5, 0], [0, -0.25, 0]])
    moved = deform(head, np.array([1.0, 2.0]))
    np.testing.assert_allclose(moved[6], [1.5, 2.0, 0.5])
    assert np.array_equal(deform(head, np.zeros(2)), head.positions)


def test_the_neutral_may_be_named(tmp_path):
    folder = folder_of(tmp_path, {"rest.obj": NEUTRAL,
                                  "up.obj": shape_text({3: (0, 2, 0)})})
    with pytest.raises(InputError, match="none of its OBJ files is named"):
        read_obj_folder(folder)
    head = load_head(folder, neutral="rest")
    assert head.shapes.names == ("up",)


def test_negative_indices_count_back_from_the_records_before_the_face(tmp_path):
    path = tmp_path / "relative.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf -3/-3 -2/-2 -1/-1\n"
                    "v 5 5 5\nv 6 5 5\nv 5 6 5\nf -3/1 -2/2 -1/3\n")
    head = read_obj(path)
    assert head.vertex_source[head.faces].tolist() == [[0, 1, 2], [3, 4, 5]]


@pytest.mark.parametrize("text, message", [
    (NEUTRAL.replace("v 1 1 0", "v 1 nan 0"), r"n\.obj:5: the position of vertex 2 is not finite"),
    (NEUTRAL.replace("vt 0.5 1", "vt inf 1"), r"n\.obj:12: the UV of vertex 2 is not finite"),
    (NEUTRAL.replace("v 2 1 0", "v 2 one 0"), r"n\.obj:8: a v record that is not 3 numbers"),
    (NEUTRAL.replace("f 1/1 2/2 3/3 4/4", "f 1/1 2/2 9/3 4/4"),
     r"n\.obj:19: vertex index 9 is past the 7 vertices"),
    (NEUTRAL.replace("f 1/1 2/2 3/3 4/4", "f 1 2 3 4"), r"n\.obj:19: a face corner without UV"),
    (NEUTRAL.replace("f 1/1 2/2 3/3 4/4", "f 1/1 2/2"), r"n\.obj:19: a face of 2 corners"),
])
def test_a_bad_neutral_is_named_at_its_line(tmp_path, text, message):
    path = tmp_path / "n.obj"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        read_obj(path)


@pytest.mark.parametrize("shape, message", [
    (NEUTRAL.replace("v 1.5 1.5 0\n", ""),
     r"bad\.obj: 6 vertices, where the neutral .*generic_neutral_mesh\.obj has 7"),
    (NEUTRAL.replace("f 2/2 5/5 6/6 7/7 3/8", "f 2/2 5/5 6/6 3/8"),
     r"bad\.obj:21: face 2 joins other vertices than face 2 of the neutral "
     r"\(.*generic_neutral_mesh\.obj:21\)"),
    (NEUTRAL + "f 1/1 2/2 3/3\n",
     r"bad\.obj: 3 faces, where the neutral .*generic_neutral_mesh\.obj has 2"),
    (shape_text({4: (2, float("nan"), 0)}), r"bad\.obj:7: the position of vertex 4 is not finite"),
])
def test_a_shape_off_the_neutral_names_both_files(tmp_path, shape, message):
    folder = folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL, "bad.obj": shape})
    with pytest.raises(InputError, match=message):
        read_obj_folder(folder)


def test_a_shape_named_twice_is_refused(tmp_path):
    folder = folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL,
                                  "jawOpen.obj": shape_text({0: (0, -1, 0)}),
                                  "JawOpen.OBJ": shape_text({0: (0, -2, 0)})})
    with pytest.raises(InputError,
                       match=r"the shape 'JawOpen' is named twice \(JawOpen.OBJ and jawOpen.obj\)"):
        read_obj_folder(folder)


def test_the_same_faces_written_otherwise_are_the_same(tmp_path):
    respaced = shape_text({0: (0, -1, 0)}).replace("f 1/1 2/2 3/3 4/4",
                                                   "f  1/1/1 2/2/1 3/3/1 4/4/1")
    folder = folder_of(tmp_path, {"generic_neutral_mesh.obj": NEUTRAL, "down.obj": respaced})
    assert read_obj_folder(folder).shapes.indices[0].tolist() == [0]


def test_crlf_normals_and_groups_change_nothing(tmp_path):
    plain, other = tmp_path / "plain.obj", tmp_path / "other.obj"
    plain.write_text(NEUTRAL)
    text = NEUTRAL.replace("f 1/1 2/2 3/3 4/4", "o part\ng g1\ns 1\nvn 0 0 1\n"
                                                "f 1/1/1 2/2/1 3/3/1 4/4/1")
    other.write_bytes(text.replace("f 2/2 5/5 6/6 7/7 3/8", "f 2/2/1 5/5/1 6/6/1 7/7/1 3/8/1")
                      .replace("\n", "\r\n").encode())
    a, b = read_obj(plain), read_obj(other)
    for name in ("positions", "faces", "vertex_source", "uv", "face_material"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.materials == b.materials == ("skin", "lips")
