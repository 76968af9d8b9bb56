"""autorig on the real ICT-FaceKit head (centimetres, +Y up, facing +Z, the character's
left at +X; skipped where absent): with no wrinkle maps it synthesises fold maps, its rig
validates, and the layers that forehead lines, frown lines, nasolabial folds and crow's
feet need lie where the shapes that make them act."""

from __future__ import annotations

import numpy as np
import pytest
from support.bake import run

from facerig.autorig.build import autorig


@pytest.fixture(scope="module")
def fitted(ict_folder, tmp_path_factory):
    path = tmp_path_factory.mktemp("ict_rig") / "ict.yaml"
    return path, autorig(ict_folder, path, size=64)


def _centre(head, mask):
    """The mask-weighted centre of a per-triangle mask, in the head's coordinates."""
    corners = head.positions[head.vertex_source[head.faces]].mean(axis=1)
    return (corners * mask[:, None]).sum(axis=0) / mask.sum()


def _layer_of(layers, shape, side=None):
    """The layer that ``shape`` drives with the largest gain, of ``side`` where given."""
    driven = [(t.gain, layer) for layer in layers for t in layer.driver.terms
              if shape in t.shapes and (side is None or layer.region.side == side)]
    return max(driven, key=lambda item: item[0])[1]


def test_the_rig_validates_and_its_maps_are_synthesised(fitted, capsys):
    path, layers = fitted
    code, _, err = run(capsys, "validate", path)
    assert code == 0, err
    assert all(layer.chosen == "folds synthesised from the strain" for layer in layers)


def test_the_folds_lie_where_the_shapes_act(fitted, ict_head):
    _, layers = fitted
    head = ict_head
    sclera = np.isin(head.face_material, [head.materials.index("M_ScleraLeft")])
    eye = head.positions[head.vertex_source[head.faces[sclera]]].reshape(-1, 3).mean(axis=0)
    forehead = _centre(head, _layer_of(layers, "browInnerUp_L").region.mask)
    frown = _centre(head, _layer_of(layers, "browDown_L", "L").region.mask)
    crows = _centre(head, _layer_of(layers, "cheekSquint_L", "L").region.mask)
    smile = _centre(head, _layer_of(layers, "mouthSmile_L", "L").region.mask)
    assert forehead[1] > eye[1] + 2 and abs(forehead[0]) < 2  # above the brows, midline
    assert frown[1] > eye[1] and 0 < frown[0] < eye[0] + 2  # above the left eye
    assert crows[0] > eye[0] and abs(crows[1] - eye[1]) < 3  # beside the left eye
    assert smile[1] < eye[1] - 3 and smile[0] > 0  # below it, on the left cheek
