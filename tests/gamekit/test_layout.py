"""Wrinkle groups and mask packing: MetaHuman's groups and per-map textures from its
committed config, and layers that share a mask sharing its packed channel."""

from __future__ import annotations

import json

import numpy as np

from facerig.gamekit import plan_prepare, run_prepare
from facerig.gamekit.masks import unpack_mask
from facerig.io.images import read_image
from facerig.io.mapfiles import read_mask

from support.gamekit import CONFIG, make_rig
from support.paths import ROOT


def test_the_metahuman_config_checks_clean_with_metahuman_s_groups_and_packing():
    plan = plan_prepare(ROOT / "configs/prepare/metahuman_unreal.yaml")
    groups, textures = plan.layout.groups, plan.layout.textures
    assert {g: len(layers) for g, layers in groups.items()} == {"wm1": 19, "wm2": 10, "wm3": 12}
    # 37 masks, four to a texture per wrinkle map; the lips wm1 and wm3 share on their own
    assert {t: len(layers) for t, layers in textures.items()} == {
        "wm1_1": 4, "wm1_2": 4, "wm1_3": 4, "wm1_4": 3, "wm1_wm3_1": 4,
        "wm2_1": 4, "wm2_2": 4, "wm2_3": 2, "wm3_1": 4, "wm3_2": 4}
    assert textures["wm1_wm3_1"] == ("wm1_lips_UL", "wm1_lips_UR", "wm1_lips_DL", "wm1_lips_DR")
    assert plan.layout.channel_of("wm3_lips_DL") == plan.layout.channel_of("wm1_lips_DL") == (
        "wm1_wm3_1", 2)
    assert "T_metahuman_wm1_N.dds" in plan.files and "CT_metahuman_demo.csv" in plan.files
    assert "T_metahuman_Masks_wm1_wm3_1_M.tga" in plan.files


def test_layers_sharing_a_mask_share_its_channel_under_every_packing(tmp_path):
    """cheek_R reads brow_R's mask (masks_brow.png G): packed once, listed for both."""
    rig = make_rig(tmp_path)
    rig.write_text(rig.read_text().replace("mask: cheek_R_mask.png",
                                           "mask: {file: masks_brow.png, channel: G}"))
    for masks, texture in (("auto", "masks1"), ("by_group", "brow_cheek_1")):
        config = tmp_path / f"{masks}.yaml"
        config.write_text(CONFIG.format(extra=f"masks: {masks}\n").replace("output: out",
                                                                          f"output: {masks}"))
        plan = plan_prepare(config)
        channel = plan.layout.channel_of("brow_R")
        assert plan.layout.channel_of("cheek_R") == channel and channel[0] == texture
        assert sum(len(t) for t in plan.layout.textures.values()) == 3  # three distinct masks
        run_prepare(plan)
        data = json.loads((tmp_path / masks / "tiny_masks.json").read_text())
        assert data["layers"]["cheek_R"] | {"group": 0} == data["layers"]["brow_R"] | {"group": 0}
        packed = read_image(tmp_path / masks / data["layers"]["cheek_R"]["file"])
        assert np.array_equal(unpack_mask(packed, data["layers"]["cheek_R"]),
                              read_mask(tmp_path / "masks_brow.png", "G"))
    assert plan_prepare(config).layout.textures == {"brow_1": ("brow_L",),
                                                    "brow_cheek_1": ("brow_R",),
                                                    "cheek_1": ("cheek_L",)}
