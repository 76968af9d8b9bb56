"""The layers' maps in few textures: grouped where no two layers of a group differ under
their masks, each layer's maps exact where its mask is on, masks four to a texture, and
two-channel files made what Blender reads."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from facerig.blender.textures import pack_textures
from facerig.io.images import read_image, write_image
from facerig.io.mapfiles import read_normals
from facerig.maps.normals import encode
from facerig.rig.parse import load_rig

from support.engine import tilted


def _two_layer_rig(folder: Path, layer_channels: int, mask_channels: int) -> Path:
    rng = np.random.default_rng(5)
    write_image(folder / "base.png", encode(tilted(rng, (8, 8), 0.3)))
    write_image(folder / "layer.png", encode(tilted(rng, (8, 8), 0.3))[..., :layer_channels])
    write_image(folder / "mask.png", rng.random((8, 8, mask_channels), np.float32))
    (folder / "rig.yaml").write_text(
        "name: two\nbase: {normal: base.png}\nlayers:\n"
        "  - {name: a, maps: {normal: layer.png}, mask: {file: mask.png, channel: 1}, weight: 1}\n")
    return folder / "rig.yaml"


def test_a_two_channel_normal_map_gets_its_z_and_a_grey_alpha_masks_second_is_its_alpha(
        tmp_path: Path) -> None:
    """Blender reads a two-channel file as grey and alpha: the textures are three or four."""
    rig = load_rig(_two_layer_rig(tmp_path, 2, 2))
    packed = pack_textures(rig)
    layer = packed.plan.layers[0]
    normal = packed.textures[layer.normal].pixels
    np.testing.assert_allclose(normal * 2 - 1, read_normals(tmp_path / "layer.png"), atol=1e-6)
    texture, channel = layer.mask
    np.testing.assert_array_equal(packed.textures[texture].pixels[..., channel],
                                  read_image(tmp_path / "mask.png")[..., 1])
    assert packed.textures[texture].pixels.shape[2] in (1, 3, 4)


def test_layers_share_a_group_only_where_their_masks_do_not_clash(tmp_path: Path) -> None:
    rng = np.random.default_rng(6)
    write_image(tmp_path / "base.png", encode(tilted(rng, (8, 8), 0.3)))
    for name in ("p", "q"):
        write_image(tmp_path / f"{name}.png", encode(tilted(rng, (8, 8), 0.5)))
    left, right, all_ = (np.zeros((8, 8), np.float32) for _ in range(3))
    left[:, :4], right[:, 4:], all_[:] = 1, 0.5, 0.25
    for name, mask in (("left", left), ("right", right), ("all", all_)):
        write_image(tmp_path / f"{name}.png", mask)
    (tmp_path / "rig.yaml").write_text(
        "name: g\nbase: {normal: base.png}\nlayers:\n"
        "  - {name: a, maps: {normal: p.png}, mask: left.png, weight: 1}\n"
        "  - {name: b, maps: {normal: q.png}, mask: right.png, weight: 1}\n"
        "  - {name: c, maps: {normal: q.png}, mask: all.png, weight: 1}\n"
        "  - {name: d, maps: {normal: p.png}, mask: all.png, weight: 1}\n")
    packed = pack_textures(load_rig(tmp_path / "rig.yaml"))
    groups = [layer.normal for layer in packed.plan.layers]
    # a and b are apart; c clashes with a on the left, d with b and c on the right
    assert groups[0] == groups[1] and len(set(groups)) == 3
    assert groups[2] != groups[0] and groups[3] not in (groups[0], groups[2])
    assert packed.plan.layers[2].mask == packed.plan.layers[3].mask  # one file, one channel
