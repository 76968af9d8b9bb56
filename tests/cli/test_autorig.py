"""``facerig autorig``: a flat OBJ head in, a rig that ``validate`` passes out; bad input
refused with exit 2 and nothing written."""

from __future__ import annotations

import numpy as np
from support.bake import run
from support.planes import squeeze, write_plane

from facerig.io.mapfiles import write_normals


def test_autorig_writes_a_rig_that_validates(tmp_path, capsys):
    head = write_plane(tmp_path / "head", {"browDown_L": squeeze(0.6, 0.7, 0.8)})
    code, _, err = run(capsys, "autorig", head, "-o", tmp_path / "out" / "rig.yaml",
                       "--size", "32")
    assert code == 0, err
    assert "browDown_fold_L: browDownLeft -> browDown_fold_L_normal.png" in err
    code, out, err = run(capsys, "validate", tmp_path / "out" / "rig.yaml")
    assert code == 0, err
    assert "browDown_fold_L" in out


def test_a_choices_file_naming_no_layer_is_refused_and_nothing_is_written(tmp_path, capsys):
    head = write_plane(tmp_path / "head", {"browDown_L": squeeze(0.6, 0.7, 0.8)})
    write_normals(tmp_path / "wm1.png", np.dstack([np.zeros((32, 32, 2)), np.ones((32, 32))]))
    choices = tmp_path / "choices.yaml"
    choices.write_text("forehead: wm1.png\n")
    code, _, err = run(capsys, "autorig", head, "-o", tmp_path / "out" / "rig.yaml",
                       "--wrinkles", tmp_path / "wm1.png", "--choices", choices)
    assert code == 2
    assert "facerig ERROR: autorig: " in err and "no layer 'forehead'" in err
    assert not (tmp_path / "out" / "rig.yaml").exists()
