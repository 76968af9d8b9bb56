"""The rig fitted to the bundled head from its own shapes, held to the hand-written
configs/arkit52.yaml (the numbers docs/autorig.md reports, from tools/autorig_report.py).

The hand masks are painted where the wrinkle maps were drawn, not where the bundled shapes
compress the skin, so the overlap is low (the goal of 0.6 is not reached); these floors
hold what the fit finds, and the layers a single shape drives agree at its poses."""

from __future__ import annotations

import pytest
from support.paths import ROOT

from facerig.autorig.build import autorig
from facerig.autorig.compare import match_layers, pose_weights
from facerig.rig import load_rig

#: hand layer: (fitted layer matched by mask IoU, IoU floor with both cut at 0.5)
MATCHES = {
    "forehead_raise": ("browInnerUp_fold", 0.10), "brow_furrow": ("eyeBlink_fold_L", 0.04),
    "crows_feet_L": ("eyeBlink_fold_L2", 0.09), "crows_feet_R": ("eyeBlink_fold_R2", 0.09),
    "nose_wrinkle": ("noseSneer_fold_R", 0.05), "nasolabial_L": ("mouthSmile_fold_L", 0.12),
    "nasolabial_R": ("mouthSmile_fold_R", 0.12), "lip_purse": ("mouthPucker_fold", 0.30),
    "chin": ("mouthPucker_fold", 0.04), "neck": ("jawOpen_fold", 0.0),
}
#: (pose, hand layer) where the two rigs' weights agree within 0.1
AGREE = [("joy", "nasolabial_L"), ("joy", "nasolabial_R"), ("surprise", "forehead_raise"),
         ("fear", "forehead_raise"), ("disgust", "nose_wrinkle"), ("pucker", "lip_purse")]


@pytest.fixture(scope="module")
def rigs(tmp_path_factory):
    path = tmp_path_factory.mktemp("autorig") / "rig.yaml"
    autorig(ROOT / "maps" / "head.glb", path, size=256)
    return load_rig(path), load_rig(ROOT / "configs" / "arkit52.yaml")


def test_each_hand_layer_is_matched_and_overlaps_at_least_as_measured(rigs):
    matches = {m.hand: m for m in match_layers(*rigs)}
    assert {hand: m.fitted for hand, m in matches.items()} == {
        hand: fitted for hand, (fitted, _) in MATCHES.items()}
    for hand, (_, floor) in MATCHES.items():
        assert matches[hand].iou >= floor, hand


def test_layers_one_shape_drives_agree_at_its_poses(rigs):
    table = pose_weights(*rigs, match_layers(*rigs))
    for pose, hand in AGREE:
        (row,) = [r for r in table[pose] if r[0] == hand]
        assert row[1] == pytest.approx(row[2], abs=0.1), (pose, hand)
    assert all(a == b == 0 for _, a, b in table["neutral"])
