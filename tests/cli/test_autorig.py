"""``facerig autorig``: a flat OBJ head in, a rig that ``validate`` passes out; bad input
refused with exit 2 and nothing written."""

from __future__ import annotations

import numpy as np
import pytest
from support.bake import run
from support.planes import squeeze, write_plane

from facerig.io.mapfiles import read_normals, write_normals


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


def test_region_and_fold_settings_reach_the_fit(tmp_path, capsys):
    """``--regions min_mean=0.02`` keeps a strip shortened by 3 %, which the default leaves
    out; ``--folds depth=0`` synthesises flat maps where the default folds the skin."""
    head = write_plane(tmp_path / "head", {"browDown_L": squeeze(0.6, 0.7, 0.8),
                                           "sneer": squeeze(0.1, 0.2, 0.97)})

    def fit(name: str, *options: str) -> str:
        code, _, err = run(capsys, "autorig", head, "-o", tmp_path / f"{name}.yaml",
                           "--size", "32", *options)
        assert code == 0, err
        return err

    assert "left out, folding under 5%" in fit("plain") and \
        not (tmp_path / "plain_masks" / "sneer_fold_R.png").exists()
    assert "left out" not in fit("kept", "--regions", "min_mean=0.02")
    assert (tmp_path / "kept_masks" / "sneer_fold_R.png").exists()
    fit("flat", "--folds", "depth=0")
    folded = read_normals(tmp_path / "plain_maps" / "browDown_fold_L_normal.png")
    flat = read_normals(tmp_path / "flat_maps" / "browDown_fold_L_normal.png")
    assert np.abs(folded[..., :2]).max() > 0.05
    assert np.abs(flat[..., :2]).max() < 1e-4
    with pytest.raises(SystemExit) as caught:
        run(capsys, "autorig", head, "-o", tmp_path / "bad.yaml", "--folds", "width=2")
    assert caught.value.code == 2
    assert "--folds: no setting 'width'; expected one of spacing," in capsys.readouterr().err
