"""Take inputs to head shapes: any spelling, split halves, what is left over on each side."""

from __future__ import annotations

import pytest

from facerig.curves.names import ARKIT_BLENDSHAPES, ROTATIONS, apple_raw_name, livelink_name
from facerig.errors import InputError
from facerig.heads.names import check_distinct, match_shapes

# ICT-FaceKit's shapes: ARKit's with _L/_R, two split in halves, tongueOut missing, four extra
ICT = tuple(sorted(
    {apple_raw_name(n) for n in ARKIT_BLENDSHAPES} - {"browInnerUp", "cheekPuff", "tongueOut"}
    | {"browInnerUp_L", "browInnerUp_R", "cheekPuff_L", "cheekPuff_R", "cheekRaiser_L",
       "cheekRaiser_R", "PupilDilate_L", "PupilDilate_R"}))


def test_a_live_link_take_drives_the_ict_head():
    take = [livelink_name(n) for n in ARKIT_BLENDSHAPES] + list(ROTATIONS)
    match = match_shapes(ICT, take)
    drivers = dict(zip(match.shapes, match.drivers))
    assert len(ICT) == 57
    assert drivers["eyeBlink_L"] == "EyeBlinkLeft" and drivers["jawOpen"] == "JawOpen"
    assert drivers["browInnerUp_L"] == drivers["browInnerUp_R"] == "BrowInnerUp"
    assert drivers["cheekPuff_R"] == "CheekPuff"
    assert match.unmatched_shapes == ("PupilDilate_L", "PupilDilate_R", "cheekRaiser_L",
                                      "cheekRaiser_R")
    assert match.unmatched_inputs == ("TongueOut",)  # rotations are no head's shapes
    notes = match.notes("ict")
    assert len(notes) == 2 and "4 shapes no input drives" in notes[0] and "TongueOut" in notes[1]


def test_spellings_and_case_do_not_matter():
    match = match_shapes(("EyeBlinkLeft", "mouthsmile_r", "JAWOPEN", "cheekRaiser_L"),
                         ["eyeBlink_L", "mouthSmileRight", "jawOpen", "CheekRaiser_L"])
    assert match.drivers == ("eyeBlink_L", "mouthSmileRight", "jawOpen", "CheekRaiser_L")
    assert match.unmatched_shapes == () and match.unmatched_inputs == ()


def test_a_whole_shape_takes_its_own_input_before_halves():
    match = match_shapes(("browInnerUp", "browInnerUp_L"), ["browInnerUp"])
    assert match.drivers == ("browInnerUp", "browInnerUp")


def test_shapes_the_rig_drives_are_neither_matched_nor_missing():
    match = match_shapes(("jawOpen", "lipsTogether"), ["jawOpen"], overridden=["lipsTogether"])
    assert match.drivers == ("jawOpen", None)
    assert match.by_rig == ("lipsTogether",) and match.unmatched_shapes == ()


def test_two_shapes_of_one_input_are_refused():
    with pytest.raises(InputError, match=r"'eyeBlink_L' is named twice \(a.obj and b.obj\)"):
        check_distinct(["eyeBlink_L", "jawOpen", "EyeBlinkLeft"], "head", ["a.obj", "c", "b.obj"])
    check_distinct(["browInnerUp_L", "browInnerUp_R", "cheekRaiser_L"], "head")
