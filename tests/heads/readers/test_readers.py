"""The head registry: a folder or a file by its extension, options only where they apply."""

from __future__ import annotations

import pytest
from support.heads import NEUTRAL, folder_of, shape_text

from facerig.errors import InputError
from facerig.heads import load_head
from facerig.heads.readers import READERS


def test_every_format_is_one_of_the_registry(tmp_path):
    assert set(READERS) == {".obj", ".ply", ".glb", ".gltf"}
    with pytest.raises(InputError, match=r"unknown head format '\.fbx'.*\.obj, \.ply, \.glb"):
        path = tmp_path / "head.fbx"
        path.write_text("")
        load_head(path)


def test_missing_and_misplaced_options_are_told_apart(tmp_path):
    with pytest.raises(InputError, match="head does not exist"):
        load_head(tmp_path / "nowhere.obj")
    obj = tmp_path / "n.obj"
    obj.write_text(NEUTRAL)
    with pytest.raises(InputError, match=r"the option 'neutral' does not apply to this format \(OBJ mesh\)"):
        load_head(obj, neutral="n")
    folder = folder_of(tmp_path, {"rest.obj": NEUTRAL, "up.obj": shape_text({3: (0, 2, 0)})})
    assert load_head(folder, neutral="rest.obj").shapes.names == ("up",)
