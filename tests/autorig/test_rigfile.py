"""The fitted rig's text: paths relative to it, comments on what was fitted, and a file
the real parser reads back as written."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from facerig.autorig.gains import Driver, Term
from facerig.autorig.regions import Region
from facerig.autorig.rigfile import FittedLayer, rig_text, write_rig
from facerig.io.images import write_image
from facerig.rig import load_rig


def _layer(tmp_path, name, terms, combine="sum", gamma=1.0, pair=None):
    normal = write_image(tmp_path / "maps" / "wm1.png", np.full((8, 8, 3), [0.5, 0.5, 1.0]))
    mask = write_image(tmp_path / "rig_masks" / f"{name}.png", np.ones((8, 8)), bits=16)
    region = Region(name, "L", tuple(s for t in terms for s in t.shapes), np.ones(2))
    return FittedLayer(region, Driver(terms, combine, gamma, pair), normal, mask,
                       "chosen by test")


def test_the_rig_reads_back_as_written(tmp_path):
    (tmp_path / "maps").mkdir()
    (tmp_path / "rig_masks").mkdir()
    smile = Term("mouthSmileLeft", ("mouthSmile_L",), 1.0, 0.25)
    cheek = Term("cheekRaiser_L", ("cheekRaiser_L",), 0.4, 0.1)
    layers = [_layer(tmp_path, "mouthSmile_fold_L", (smile, cheek), "max", 1.2)]
    base = tmp_path / "maps" / "wm1.png"
    head = tmp_path / "heads" / "face.glb"
    path = write_rig(tmp_path / "rig.yaml", "rig", head, base, layers,
                     custom_inputs=("cheekRaiser_L",))
    text = path.read_text()
    assert "head: heads/face.glb" in text
    assert "mask: rig_masks/mouthSmile_fold_L.png" in text
    assert "# mean compression at full strength: mouthSmileLeft 0.2500, cheekRaiser_L " \
           "0.1000 (gain 0.4); combined by max" in text
    rig = load_rig(path)
    (layer,) = rig.layers
    assert layer.tension.gain == pytest.approx(4.0)
    assert rig.poses == {"mouthSmileLeft": {"mouthSmileLeft": 1.0}}
    at = {"mouthSmileLeft": 0.5, "cheekRaiser_L": 1.0}
    assert rig.evaluate(at)["mouthSmile_fold_L"][0] == pytest.approx(max(0.5, 0.4) ** 1.2)


def test_a_pair_of_twins_that_sets_the_scale_is_said_with_every_gain(tmp_path):
    (tmp_path / "maps").mkdir()
    (tmp_path / "rig_masks").mkdir()
    left = Term("browDownLeft", ("browDown_L",), 0.5, 0.1)
    right = Term("browDownRight", ("browDown_R",), 0.5, 0.1)
    layers = [_layer(tmp_path, "browDown_fold", (left, right), "sum", pair=0.2)]
    path = write_rig(tmp_path / "rig.yaml", "rig", tmp_path / "face.glb",
                     tmp_path / "maps" / "wm1.png", layers)
    assert "# mean compression at full strength: browDownLeft 0.1000 (gain 0.5), " \
           "browDownRight 0.1000 (gain 0.5), the twins together 0.2000, which sets the scale" \
           in path.read_text()
    (layer,) = load_rig(path).layers
    assert layer.tension.gain == pytest.approx(5.0)


def test_names_that_yaml_would_misread_are_quoted(tmp_path):
    text = rig_text(tmp_path / "rig.yaml", "yes", tmp_path / "on.glb", tmp_path / "1.5", [])
    assert yaml.safe_load(text.replace("layers:\n", "")) | {"poses": None} == {
        "name": "yes", "method": "compound", "convention": "gl", "head": "on.glb",
        "base": {"normal": "1.5"}, "poses": None}
