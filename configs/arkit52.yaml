# ARKit's 52 blendshapes (as Live Link Face and Apple's face tracking write them) driving
# the ten demo wrinkle layers. Input names may be written camelCase (browInnerUp),
# PascalCase (BrowInnerUp) or as Apple's raw strings (browInnerUp, eyeBlink_L).
# Paths are relative to this file. Check it with: facerig validate configs/arkit52.yaml
name: arkit52
method: compound
convention: gl
base:
  normal: ../maps/base_normal.png
  albedo: ../maps/base_albedo.png

drivers:
  # Named intermediate values: layers and other drivers refer to them by name.
  brow_outer_up: {sum: [browOuterUpLeft, browOuterUpRight], gain: 0.5}
  # The squint that bunches the skin at the outer eye corner: lid, cheek and a full smile.
  squint_L: {max: [eyeSquintLeft, {input: cheekSquintLeft, gain: 0.8}, {input: mouthSmileLeft, gain: 0.5}]}
  squint_R: {max: [eyeSquintRight, {input: cheekSquintRight, gain: 0.8}, {input: mouthSmileRight, gain: 0.5}]}
  # Signed: positive as the lips purse (compress), negative as the mouth stretches wide.
  mouth_width:
    sum:
      - {max: [mouthPucker, mouthFunnel]}
      - {max: [mouthStretchLeft, mouthStretchRight], gain: -1}

layers:  # stack order, coarse to fine
  - name: forehead_raise          # frontalis: horizontal forehead lines
    maps: {normal: ../maps/layers/forehead_raise_normal.png, albedo: ../maps/layers/forehead_raise_albedo.png}
    mask: ../maps/masks/forehead_raise.png
    weight: {max: [browInnerUp, brow_outer_up], ease: true}
  - name: brow_furrow             # corrugator and procerus: the glabella "11" lines
    maps: {normal: ../maps/layers/brow_furrow_normal.png, albedo: ../maps/layers/brow_furrow_albedo.png}
    mask: ../maps/masks/brow_furrow.png
    weight:
      max: [browDownLeft, browDownRight, {max: [noseSneerLeft, noseSneerRight], gain: 0.4}]
      remap: {from: [0.1, 0.9], to: [0, 1]}
  - name: crows_feet_L            # orbicularis oculi, character's left
    maps: {normal: ../maps/layers/crows_feet_L_normal.png, albedo: ../maps/layers/crows_feet_L_albedo.png}
    mask: ../maps/masks/crows_feet_L.png
    weight: {input: squint_L, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  - name: crows_feet_R
    maps: {normal: ../maps/layers/crows_feet_R_normal.png, albedo: ../maps/layers/crows_feet_R_albedo.png}
    mask: ../maps/masks/crows_feet_R.png
    weight: {input: squint_R, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  - name: nose_wrinkle            # nasalis: bunny lines on the nose bridge
    maps: {normal: ../maps/layers/nose_wrinkle_normal.png, albedo: ../maps/layers/nose_wrinkle_albedo.png}
    mask: ../maps/masks/nose_wrinkle.png
    weight: {max: [noseSneerLeft, noseSneerRight], gain: 1.25, clamp: [0, 1]}
  - name: nasolabial_L            # zygomaticus and levator: the smile fold
    maps: {normal: ../maps/layers/nasolabial_L_normal.png, albedo: ../maps/layers/nasolabial_L_albedo.png}
    mask: ../maps/masks/nasolabial_L.png
    weight:
      sum: [{input: mouthSmileLeft, gain: 0.8}, {input: cheekSquintLeft, gain: 0.3}, {input: mouthUpperUpLeft, gain: 0.3}]
      clamp: [0, 1]
      ease: true
  - name: nasolabial_R
    maps: {normal: ../maps/layers/nasolabial_R_normal.png, albedo: ../maps/layers/nasolabial_R_albedo.png}
    mask: ../maps/masks/nasolabial_R.png
    weight:
      sum: [{input: mouthSmileRight, gain: 0.8}, {input: cheekSquintRight, gain: 0.3}, {input: mouthUpperUpRight, gain: 0.3}]
      clamp: [0, 1]
      ease: true
  - name: lip_purse               # orbicularis oris: smoker's lines; the compress side of mouth_width
    maps: {normal: ../maps/layers/lip_purse_normal.png, albedo: ../maps/layers/lip_purse_albedo.png}
    mask: ../maps/masks/lip_purse.png
    weight: {input: mouth_width, side: positive, curve: [[0, 0], [0.3, 0.1], [1, 1]]}
  - name: chin                    # mentalis: the pitted "orange peel" chin
    maps: {normal: ../maps/layers/chin_normal.png, albedo: ../maps/layers/chin_albedo.png}
    mask: ../maps/masks/chin.png
    weight: {max: [mouthShrugLower, {sum: [mouthPressLeft, mouthPressRight], gain: 0.35}]}
  - name: neck                    # platysma bands: the stretch side of mouth_width, and frowns
    maps: {normal: ../maps/layers/neck_normal.png, albedo: ../maps/layers/neck_albedo.png}
    mask: ../maps/masks/neck.png
    weight:
      max: [{input: mouth_width, side: negative}, {sum: [mouthFrownLeft, mouthFrownRight], gain: 0.4}]
      gamma: 0.8

poses:  # Ekman's basic expressions as ARKit values
  neutral: {}
  joy: {mouthSmileLeft: 1, mouthSmileRight: 1, cheekSquintLeft: 0.7, cheekSquintRight: 0.7,
        eyeSquintLeft: 0.4, eyeSquintRight: 0.4}
  anger: {browDownLeft: 1, browDownRight: 1, noseSneerLeft: 0.4, noseSneerRight: 0.4,
          eyeSquintLeft: 0.5, eyeSquintRight: 0.5, mouthPressLeft: 0.7, mouthPressRight: 0.7}
  surprise: {browInnerUp: 1, browOuterUpLeft: 1, browOuterUpRight: 1, eyeWideLeft: 0.8,
             eyeWideRight: 0.8, jawOpen: 0.6}
  sadness: {browInnerUp: 0.8, mouthFrownLeft: 0.7, mouthFrownRight: 0.7, mouthShrugLower: 0.6}
  disgust: {noseSneerLeft: 1, noseSneerRight: 1, mouthUpperUpLeft: 0.7, mouthUpperUpRight: 0.7,
            browDownLeft: 0.4, browDownRight: 0.4, mouthShrugLower: 0.3}
  fear: {browInnerUp: 1, browDownLeft: 0.3, browDownRight: 0.3, eyeWideLeft: 1, eyeWideRight: 1,
         mouthStretchLeft: 0.8, mouthStretchRight: 0.8}
  pucker: {mouthPucker: 1, mouthFunnel: 0.4}
