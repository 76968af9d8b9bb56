"""A rig fitted to a flat OBJ head and written: the real parser reads it, its weights
follow the squeezes, its masks and maps lie beside it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.planes import squeeze, write_plane

from facerig.autorig.build import autorig
from facerig.autorig.regions import RegionParams
from facerig.autorig.tension import centroid_mask
from facerig.errors import InputError
from facerig.heads import load_head
from facerig.heads.strain import head_plan
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask, read_normals, write_normals
from facerig.maps.normals import from_slopes
from facerig.rig import load_rig

SHAPES = {"cheekSquint_L": squeeze(0.6, 0.7, 0.8), "cheekSquint_R": squeeze(0.3, 0.4, 0.8),
          "sneer": squeeze(0.6, 0.7, 0.9)}


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    return write_plane(tmp_path_factory.mktemp("plane") / "head", SHAPES)


def test_a_head_without_maps_gets_fold_maps_and_a_rig_that_validates(head, tmp_path):
    layers = autorig(head, tmp_path / "rig.yaml", size=64)
    rig = load_rig(tmp_path / "rig.yaml")
    assert [layer.name for layer in rig.layers] == ["cheekSquint_fold_L", "cheekSquint_fold_R"]
    assert rig.custom_inputs == {"sneer": (0.0, 1.0)}
    weights = rig.evaluate({"cheekSquintLeft": 1.0})
    assert weights["cheekSquint_fold_L"][0] == pytest.approx(1.0)
    assert weights["cheekSquint_fold_R"][0] == 0.0
    # sneer squeezes the left strip by ln 0.9 / ln 0.8 as much, and adds to the squint
    gain = round(math.log(0.9) / math.log(0.8), 3)
    assert rig.evaluate({"sneer": 1.0})["cheekSquint_fold_L"][0] == pytest.approx(
        gain ** layers[0].driver.gamma)
    mask = read_mask(tmp_path / "rig_masks" / "cheekSquint_fold_L.png")
    # the tension gain is 1 over the mean compression under the mask as written (read at
    # triangle centroids, as tension mode reads it): -ln 0.8 on the strip, 0 beside it
    head_mesh = load_head(head)
    weight = centroid_mask(head_mesh, mask) * head_plan(head_mesh).area
    u_centre = head_mesh.uv[head_mesh.faces][:, :, 0].mean(axis=1)
    strip = (u_centre > 0.6) & (u_centre < 0.7)
    mean = -math.log(0.8) * weight[strip].sum() / weight.sum()
    assert rig.layers[0].tension.gain == pytest.approx(1 / mean, rel=1e-3)
    u = (np.arange(64) + 0.5) / 64
    assert mask[:, (u > 0.63) & (u < 0.67)].min() == 1.0
    assert mask[:, (u < 0.55) | (u > 0.75)].max() == 0.0
    folds = read_normals(tmp_path / "rig_maps" / "cheekSquint_fold_L_normal.png")
    inside = folds[:, (u > 0.63) & (u < 0.67)]
    # folds inside, running across the squeeze (along v): their slopes point along u
    assert np.abs(inside[..., 0]).max() > 0.01
    assert np.abs(inside[..., 0]).mean() > 3 * np.abs(inside[..., 1]).mean()
    assert np.abs(folds[:, u < 0.5] - [0, 0, 1]).max() < 1e-4  # flat outside
    assert read_image(tmp_path / "rig_maps" / "base_normal.png").shape == (64, 64, 3)


def _bumpy(path, columns):
    h_u = np.zeros((32, 32))
    h_u[:, columns] = 0.3 * np.sin(np.arange(32) * 0.9)[:, None]
    write_normals(path, from_slopes(h_u, np.zeros_like(h_u)))
    return path


def test_each_layer_wears_the_map_with_detail_under_its_mask(head, tmp_path):
    right = _bumpy(tmp_path / "wm1.png", slice(8, 14))  # u 0.25..0.44
    left = _bumpy(tmp_path / "wm2.png", slice(18, 24))  # u 0.56..0.75
    autorig(head, tmp_path / "rig.yaml", wrinkles=[right, left])
    rig = load_rig(tmp_path / "rig.yaml")
    assert {layer.name: layer.maps["normal"].path.name for layer in rig.layers} == {
        "cheekSquint_fold_L": "wm2.png", "cheekSquint_fold_R": "wm1.png"}
    (tmp_path / "choices.yaml").write_text("cheekSquint_fold_L: wm1.png\n")
    autorig(head, tmp_path / "rig.yaml", wrinkles=[right, left], choices=tmp_path / "choices.yaml")
    assert load_rig(tmp_path / "rig.yaml").layers[0].maps["normal"].path.name == "wm1.png"


def test_maps_of_another_size_are_refused(head, tmp_path):
    wm = _bumpy(tmp_path / "wm1.png", slice(0, 4))
    with pytest.raises(InputError, match="--size 64: the maps given are 32x32"):
        autorig(head, tmp_path / "rig.yaml", wrinkles=[wm], size=64)


def test_choices_without_wrinkle_maps_are_refused(head, tmp_path):
    (tmp_path / "choices.yaml").write_text("cheekSquint_fold_L: wm1.png\n")
    with pytest.raises(InputError, match="choices pick among wrinkle maps; give them with "
                                         "--wrinkles"):
        autorig(head, tmp_path / "rig.yaml", size=32, choices=tmp_path / "choices.yaml")


def test_a_region_shortened_by_under_five_percent_makes_no_layer(tmp_path):
    """A strip shortened to 0.97 (3 %, past the 2 % a shape's peak needs) is told and left
    out, as its gain would be about 33; one shortened to 0.94 (6 %) makes its layer."""
    head = write_plane(tmp_path / "head", {"weak": squeeze(0.6, 0.7, 0.97),
                                           "firm": squeeze(0.2, 0.3, 0.94)})
    lines: list[str] = []
    autorig(head, tmp_path / "rig.yaml", size=32, report=lines.append)
    assert [layer.name for layer in load_rig(tmp_path / "rig.yaml").layers] == ["firm_fold_R"]
    [told] = [line for line in lines if line.startswith("left out")]
    assert "weak_fold_L (" in told and "firm" not in told
    assert not (tmp_path / "rig_masks" / "weak_fold_L.png").exists()
    autorig(head, tmp_path / "all.yaml", size=32, regions=RegionParams(min_mean=0.02))
    assert sorted(layer.name for layer in load_rig(tmp_path / "all.yaml").layers) == [
        "firm_fold_R", "weak_fold_L"]
    weak = write_plane(tmp_path / "weak", {"weak": squeeze(0.6, 0.7, 0.97)})
    with pytest.raises(InputError, match="no region is shortened by 5% or more"):
        autorig(weak, tmp_path / "none.yaml", size=32)
