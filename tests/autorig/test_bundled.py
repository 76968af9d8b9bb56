"""The rig fitted to the bundled head from its own shapes, held to the hand-written
configs/arkit52.yaml (the numbers docs/autorig.md reports, from tools/autorig_report.py).

The bundled shapes fold the skin where the hand masks are painted, so every hand layer
finds its region at the goal's overlap; the poses agree within 0.1 except where the hand
rig shapes its response by taste (remap, gamma, ease)."""

from __future__ import annotations

import pytest
from support.paths import ROOT

from facerig.autorig.build import autorig
from facerig.autorig.compare import match_layers, pose_weights
from facerig.rig import load_rig

#: The overlap the task asks of each layer the bundled take drives.
GOAL = 0.6
#: hand layer: (fitted layer matched by mask IoU, IoU floor with both cut at 0.5)
MATCHES = {
    "forehead_raise": ("browInnerUp_fold", GOAL), "brow_furrow": ("browDown_fold", GOAL),
    "crows_feet_L": ("cheekSquint_fold_L", GOAL), "crows_feet_R": ("cheekSquint_fold_R", GOAL),
    "nose_wrinkle": ("noseSneer_fold", GOAL), "nasolabial_L": ("mouthSmile_fold_L", GOAL),
    "nasolabial_R": ("mouthSmile_fold_R", GOAL), "chin": ("mouthShrugLower_fold", GOAL),
    "neck": ("mouthStretch_fold", GOAL), "lip_purse": ("mouthPucker_fold", GOAL),
}
#: (pose, hand layer) where the hand rig's own shaping parts the two by more than 0.1:
#: the crow's feet's remap from 0.2 and gamma 1.5 (a linear strain reaches 0.67 at a
#: cheek squint of 0.7), the forehead's ease (0.9 at 0.8), the nose's gain 1.25 (0.5 at a
#: sneer of 0.4) and the nasolabial's ease of the upper lip's raise, which folds no
#: nasolabial skin on this head
DIFFER = {("joy", "crows_feet_L"), ("joy", "crows_feet_R"), ("sadness", "forehead_raise"),
          ("anger", "nose_wrinkle"), ("disgust", "nasolabial_L"), ("disgust", "nasolabial_R")}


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


def test_the_weights_agree_at_every_pose_but_where_the_hand_rig_shapes_them(rigs):
    table = pose_weights(*rigs, match_layers(*rigs))
    for pose, rows in table.items():
        for hand, theirs, ours in rows:
            if (pose, hand) not in DIFFER:
                assert ours == pytest.approx(theirs, abs=0.1), (pose, hand)
    assert all(a == b == 0 for _, a, b in table["neutral"])
