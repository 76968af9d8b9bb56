# MetaHuman's animated maps, as Epic's MetaHuman-DNA-Calibration lays them out: three
# wrinkle maps over 37 single-region masks (head_<zone>_msk), 41 zones (19 on wm1, 10 on
# wm2, 12 on wm3; the four lips_* masks serve both wm1 and wm3), and one driver per zone
# named as MetaHuman's multiplier (head_wm1_normal_head_wm1_blink_L), driven here from the
# ARKit blendshapes a Live Link Face capture streams. Each zone is one layer, named
# <map>_<zone> (wm1_blink_L, wm1_lips_UL, wm3_lips_UL); layers are in MetaHuman's zone order.
#
# What facerig does not mirror:
# - The maps and masks are the procedural demo face's (maps/metahuman, written by
#   tools/make_demo_assets.py), not a MetaHuman head's: the zones lie where the demo face
#   has the feature, and the wrinkle maps hold its creases.
# - MetaHuman's multipliers come from its RigLogic solver over the DNA's 200-odd
#   CTRL_expressions controls; here each is an expression over ARKit's 52 inputs, so zones
#   ARKit cannot tell apart (purse_UL..DR, chinRaise_L/R, both lips sides) move together.
# - MetaHuman drives colour (head_cm1_color_*, blood flow) apart from the normals; a
#   facerig layer's albedo shares its normal's weight.
# - MetaHuman's head_wm*_normal maps are whole expressions that the shader lerps to; a
#   facerig layer is a detail map compounded over the base (method: compound).
# Prepared for Unreal (configs/prepare/metahuman_unreal.yaml) the groups are wm1..wm3 (one
# per map) and the masks pack four to an RGBA texture per map, the shared lips in one of
# their own. Paths are relative to this file.
name: metahuman
method: compound
convention: gl
base:
  normal: ../maps/base_normal.png
  albedo: ../maps/base_albedo.png

drivers:
  # helpers (not MetaHuman multipliers)
  squint_L: {max: [eyeSquintLeft, {input: cheekSquintLeft, gain: 0.8}]}
  squint_R: {max: [eyeSquintRight, {input: cheekSquintRight, gain: 0.8}]}
  pursed: {max: [mouthPucker, {input: mouthFunnel, gain: 0.6}]}
  # wm1: 19 zones
  head_wm1_normal_head_wm1_blink_L: eyeBlinkLeft
  head_wm1_normal_head_wm1_blink_R: eyeBlinkRight
  head_wm1_normal_head_wm1_browsRaiseInner_L: {input: browInnerUp, ease: true}
  head_wm1_normal_head_wm1_browsRaiseInner_R: {input: browInnerUp, ease: true}
  head_wm1_normal_head_wm1_browsRaiseOuter_L: {input: browOuterUpLeft, ease: true}
  head_wm1_normal_head_wm1_browsRaiseOuter_R: {input: browOuterUpRight, ease: true}
  head_wm1_normal_head_wm1_squintInner_L: {max: [eyeSquintLeft, {input: eyeBlinkLeft, gain: 0.3}]}
  head_wm1_normal_head_wm1_squintInner_R: {max: [eyeSquintRight, {input: eyeBlinkRight, gain: 0.3}]}
  head_wm1_normal_head_wm1_chinRaise_L: {input: mouthShrugLower, ease: true}
  head_wm1_normal_head_wm1_chinRaise_R: {input: mouthShrugLower, ease: true}
  head_wm1_normal_head_wm1_jawOpen: {input: jawOpen, remap: {from: [0.2, 1.0]}}
  head_wm1_normal_head_wm1_purse_UL: pursed
  head_wm1_normal_head_wm1_purse_UR: pursed
  head_wm1_normal_head_wm1_purse_DL: pursed
  head_wm1_normal_head_wm1_purse_DR: pursed
  head_wm1_normal_head_wm13_lips_UL: {max: [mouthPucker, mouthRollUpper]}
  head_wm1_normal_head_wm13_lips_UR: {max: [mouthPucker, mouthRollUpper]}
  head_wm1_normal_head_wm13_lips_DL: {max: [mouthPucker, mouthRollLower]}
  head_wm1_normal_head_wm13_lips_DR: {max: [mouthPucker, mouthRollLower]}
  # wm2: 10 zones
  head_wm2_normal_head_wm2_browsDown_L: {input: browDownLeft, remap: {from: [0.1, 0.9]}}
  head_wm2_normal_head_wm2_browsDown_R: {input: browDownRight, remap: {from: [0.1, 0.9]}}
  head_wm2_normal_head_wm2_browsLateral_L: {input: browDownLeft, remap: {from: [0.3, 1.0]}}
  head_wm2_normal_head_wm2_browsLateral_R: {input: browDownRight, remap: {from: [0.3, 1.0]}}
  head_wm2_normal_head_wm2_noseWrinkler_L: {input: noseSneerLeft, gain: 1.25, clamp: [0, 1]}
  head_wm2_normal_head_wm2_noseWrinkler_R: {input: noseSneerRight, gain: 1.25, clamp: [0, 1]}
  head_wm2_normal_head_wm2_mouthStretch_L: {input: mouthStretchLeft, curve: [[0, 0], [0.3, 0.1], [1, 1]]}
  head_wm2_normal_head_wm2_mouthStretch_R: {input: mouthStretchRight, curve: [[0, 0], [0.3, 0.1], [1, 1]]}
  head_wm2_normal_head_wm2_neckStretch_L: {max: [{input: mouthStretchLeft, gain: 0.6}, {input: mouthFrownLeft, gain: 0.7}]}
  head_wm2_normal_head_wm2_neckStretch_R: {max: [{input: mouthStretchRight, gain: 0.6}, {input: mouthFrownRight, gain: 0.7}]}
  # wm3: 12 zones
  head_wm3_normal_head_wm3_cheekRaiseInner_L: {input: cheekSquintLeft, ease: true}
  head_wm3_normal_head_wm3_cheekRaiseInner_R: {input: cheekSquintRight, ease: true}
  head_wm3_normal_head_wm3_cheekRaiseOuter_L: {max: [cheekSquintLeft, {input: mouthSmileLeft, gain: 0.6}]}
  head_wm3_normal_head_wm3_cheekRaiseOuter_R: {max: [cheekSquintRight, {input: mouthSmileRight, gain: 0.6}]}
  head_wm3_normal_head_wm3_cheekRaiseUpper_L: {input: squint_L, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  head_wm3_normal_head_wm3_cheekRaiseUpper_R: {input: squint_R, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  head_wm3_normal_head_wm3_smile_L: {sum: [{input: mouthSmileLeft, gain: 0.8}, {input: mouthUpperUpLeft, gain: 0.3}], clamp: [0, 1], ease: true}
  head_wm3_normal_head_wm3_smile_R: {sum: [{input: mouthSmileRight, gain: 0.8}, {input: mouthUpperUpRight, gain: 0.3}], clamp: [0, 1], ease: true}
  head_wm3_normal_head_wm13_lips_UL: {max: [{input: mouthSmileLeft, gain: 0.7}, mouthStretchLeft]}
  head_wm3_normal_head_wm13_lips_UR: {max: [{input: mouthSmileRight, gain: 0.7}, mouthStretchRight]}
  head_wm3_normal_head_wm13_lips_DL: {max: [{input: mouthSmileLeft, gain: 0.7}, mouthStretchLeft]}
  head_wm3_normal_head_wm13_lips_DR: {max: [{input: mouthSmileRight, gain: 0.7}, mouthStretchRight]}

layers:  # MetaHuman's zone order
  # wm1
  - name: wm1_blink_L
    maps: &wm1 {normal: ../maps/metahuman/wm1_normal.png, albedo: ../maps/metahuman/wm1_albedo.png}
    mask: ../maps/metahuman/masks/head_wm1_blink_L_msk.png
    weight: head_wm1_normal_head_wm1_blink_L
  - name: wm1_blink_R
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_blink_R_msk.png
    weight: head_wm1_normal_head_wm1_blink_R
  - name: wm1_browsRaiseInner_L
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_browsRaiseInner_L_msk.png
    weight: head_wm1_normal_head_wm1_browsRaiseInner_L
  - name: wm1_browsRaiseInner_R
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_browsRaiseInner_R_msk.png
    weight: head_wm1_normal_head_wm1_browsRaiseInner_R
  - name: wm1_browsRaiseOuter_L
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_browsRaiseOuter_L_msk.png
    weight: head_wm1_normal_head_wm1_browsRaiseOuter_L
  - name: wm1_browsRaiseOuter_R
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_browsRaiseOuter_R_msk.png
    weight: head_wm1_normal_head_wm1_browsRaiseOuter_R
  - name: wm1_squintInner_L
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_squintInner_L_msk.png
    weight: head_wm1_normal_head_wm1_squintInner_L
  - name: wm1_squintInner_R
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_squintInner_R_msk.png
    weight: head_wm1_normal_head_wm1_squintInner_R
  - name: wm1_chinRaise_L
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_chinRaise_L_msk.png
    weight: head_wm1_normal_head_wm1_chinRaise_L
  - name: wm1_chinRaise_R
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_chinRaise_R_msk.png
    weight: head_wm1_normal_head_wm1_chinRaise_R
  - name: wm1_jawOpen
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_jawOpen_msk.png
    weight: head_wm1_normal_head_wm1_jawOpen
  - name: wm1_purse_UL
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_purse_UL_msk.png
    weight: head_wm1_normal_head_wm1_purse_UL
  - name: wm1_purse_UR
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_purse_UR_msk.png
    weight: head_wm1_normal_head_wm1_purse_UR
  - name: wm1_purse_DL
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_purse_DL_msk.png
    weight: head_wm1_normal_head_wm1_purse_DL
  - name: wm1_purse_DR
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm1_purse_DR_msk.png
    weight: head_wm1_normal_head_wm1_purse_DR
  - name: wm1_lips_UL
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm13_lips_UL_msk.png
    weight: head_wm1_normal_head_wm13_lips_UL
  - name: wm1_lips_UR
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm13_lips_UR_msk.png
    weight: head_wm1_normal_head_wm13_lips_UR
  - name: wm1_lips_DL
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm13_lips_DL_msk.png
    weight: head_wm1_normal_head_wm13_lips_DL
  - name: wm1_lips_DR
    maps: *wm1
    mask: ../maps/metahuman/masks/head_wm13_lips_DR_msk.png
    weight: head_wm1_normal_head_wm13_lips_DR
  # wm2
  - name: wm2_browsDown_L
    maps: &wm2 {normal: ../maps/metahuman/wm2_normal.png, albedo: ../maps/metahuman/wm2_albedo.png}
    mask: ../maps/metahuman/masks/head_wm2_browsDown_L_msk.png
    weight: head_wm2_normal_head_wm2_browsDown_L
  - name: wm2_browsDown_R
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_browsDown_R_msk.png
    weight: head_wm2_normal_head_wm2_browsDown_R
  - name: wm2_browsLateral_L
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_browsLateral_L_msk.png
    weight: head_wm2_normal_head_wm2_browsLateral_L
  - name: wm2_browsLateral_R
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_browsLateral_R_msk.png
    weight: head_wm2_normal_head_wm2_browsLateral_R
  - name: wm2_noseWrinkler_L
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_noseWrinkler_L_msk.png
    weight: head_wm2_normal_head_wm2_noseWrinkler_L
  - name: wm2_noseWrinkler_R
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_noseWrinkler_R_msk.png
    weight: head_wm2_normal_head_wm2_noseWrinkler_R
  - name: wm2_mouthStretch_L
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_mouthStretch_L_msk.png
    weight: head_wm2_normal_head_wm2_mouthStretch_L
  - name: wm2_mouthStretch_R
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_mouthStretch_R_msk.png
    weight: head_wm2_normal_head_wm2_mouthStretch_R
  - name: wm2_neckStretch_L
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_neckStretch_L_msk.png
    weight: head_wm2_normal_head_wm2_neckStretch_L
  - name: wm2_neckStretch_R
    maps: *wm2
    mask: ../maps/metahuman/masks/head_wm2_neckStretch_R_msk.png
    weight: head_wm2_normal_head_wm2_neckStretch_R
  # wm3
  - name: wm3_cheekRaiseInner_L
    maps: &wm3 {normal: ../maps/metahuman/wm3_normal.png, albedo: ../maps/metahuman/wm3_albedo.png}
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseInner_L_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseInner_L
  - name: wm3_cheekRaiseInner_R
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseInner_R_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseInner_R
  - name: wm3_cheekRaiseOuter_L
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseOuter_L_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseOuter_L
  - name: wm3_cheekRaiseOuter_R
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseOuter_R_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseOuter_R
  - name: wm3_cheekRaiseUpper_L
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseUpper_L_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseUpper_L
  - name: wm3_cheekRaiseUpper_R
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_cheekRaiseUpper_R_msk.png
    weight: head_wm3_normal_head_wm3_cheekRaiseUpper_R
  - name: wm3_smile_L
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_smile_L_msk.png
    weight: head_wm3_normal_head_wm3_smile_L
  - name: wm3_smile_R
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm3_smile_R_msk.png
    weight: head_wm3_normal_head_wm3_smile_R
  - name: wm3_lips_UL
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm13_lips_UL_msk.png
    weight: head_wm3_normal_head_wm13_lips_UL
  - name: wm3_lips_UR
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm13_lips_UR_msk.png
    weight: head_wm3_normal_head_wm13_lips_UR
  - name: wm3_lips_DL
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm13_lips_DL_msk.png
    weight: head_wm3_normal_head_wm13_lips_DL
  - name: wm3_lips_DR
    maps: *wm3
    mask: ../maps/metahuman/masks/head_wm13_lips_DR_msk.png
    weight: head_wm3_normal_head_wm13_lips_DR

poses:  # Ekman's basic expressions as ARKit values
  neutral: {}
  joy: {mouthSmileLeft: 1, mouthSmileRight: 1, cheekSquintLeft: 0.7, cheekSquintRight: 0.7,
        eyeSquintLeft: 0.4, eyeSquintRight: 0.4}
  anger: {browDownLeft: 1, browDownRight: 1, noseSneerLeft: 0.4, noseSneerRight: 0.4,
          eyeSquintLeft: 0.5, eyeSquintRight: 0.5, mouthPressLeft: 0.5, mouthPressRight: 0.5}
  surprise: {browInnerUp: 1, browOuterUpLeft: 1, browOuterUpRight: 1, eyeWideLeft: 0.8,
             eyeWideRight: 0.8, jawOpen: 0.6}
  sadness: {browInnerUp: 0.8, mouthFrownLeft: 0.7, mouthFrownRight: 0.7, mouthShrugLower: 0.5}
  disgust: {noseSneerLeft: 1, noseSneerRight: 1, mouthUpperUpLeft: 0.7, mouthUpperUpRight: 0.7,
            browDownLeft: 0.4, browDownRight: 0.4}
  fear: {browInnerUp: 1, browDownLeft: 0.3, browDownRight: 0.3, eyeWideLeft: 1, eyeWideRight: 1,
         mouthStretchLeft: 0.8, mouthStretchRight: 0.8}
  kiss: {mouthPucker: 1, mouthFunnel: 0.4, eyeBlinkLeft: 0.6, eyeBlinkRight: 0.6}
  smirk_L: {mouthSmileLeft: 0.8, cheekSquintLeft: 0.4}
