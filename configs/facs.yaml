# FACS action units driving the same ten wrinkle layers as arkit52.yaml. Units are
# written AU<n> (both sides) or AU<n>_L / AU<n>_R (one side, the character's); any case
# and leading zeros are accepted (au04_l is AU4_L). Values are intensities 0..1
# (A..E = 0.2, 0.4, 0.6, 0.8, 1.0). Paths are relative to this file.
name: facs
method: compound
convention: gl
base:
  normal: ../maps/base_normal.png
  albedo: ../maps/base_albedo.png

drivers:
  # A unit scored on both sides or on one: the larger counts for that side.
  outer_brow_raise: {max: [AU2, {sum: [AU2_L, AU2_R], gain: 0.5}]}
  brow_lower: {max: [AU4, AU4_L, AU4_R]}
  cheek_raise_L: {max: [AU6, AU6_L]}
  cheek_raise_R: {max: [AU6, AU6_R]}
  lid_tighten_L: {max: [AU7, AU7_L]}
  lid_tighten_R: {max: [AU7, AU7_R]}
  lip_corner_pull_L: {max: [AU12, AU12_L]}
  lip_corner_pull_R: {max: [AU12, AU12_R]}
  # Signed: positive as the lips pucker or funnel (compress), negative as they stretch.
  mouth_width: {sum: [{max: [AU18, AU22]}, {input: AU20, gain: -1}]}

layers:  # stack order, coarse to fine
  - name: forehead_raise          # AU1 inner and AU2 outer brow raiser (frontalis)
    maps: {normal: ../maps/layers/forehead_raise_normal.png, albedo: ../maps/layers/forehead_raise_albedo.png}
    mask: ../maps/masks/forehead_raise.png
    weight: {max: [AU1, outer_brow_raise], ease: true}
  - name: brow_furrow             # AU4 brow lowerer (corrugator, procerus), a little of AU9
    maps: {normal: ../maps/layers/brow_furrow_normal.png, albedo: ../maps/layers/brow_furrow_albedo.png}
    mask: ../maps/masks/brow_furrow.png
    weight:
      max: [brow_lower, {input: AU9, gain: 0.4}]
      remap: {from: [0.1, 0.9], to: [0, 1]}
  - name: crows_feet_L            # AU6 cheek raiser and AU7 lid tightener (orbicularis oculi)
    maps: {normal: ../maps/layers/crows_feet_L_normal.png, albedo: ../maps/layers/crows_feet_L_albedo.png}
    mask: ../maps/masks/crows_feet_L.png
    weight: {max: [cheek_raise_L, {input: lid_tighten_L, gain: 0.6}], remap: {from: [0.2, 1.0]}, gamma: 1.5}
  - name: crows_feet_R
    maps: {normal: ../maps/layers/crows_feet_R_normal.png, albedo: ../maps/layers/crows_feet_R_albedo.png}
    mask: ../maps/masks/crows_feet_R.png
    weight: {max: [cheek_raise_R, {input: lid_tighten_R, gain: 0.6}], remap: {from: [0.2, 1.0]}, gamma: 1.5}
  - name: nose_wrinkle            # AU9 nose wrinkler (nasalis)
    maps: {normal: ../maps/layers/nose_wrinkle_normal.png, albedo: ../maps/layers/nose_wrinkle_albedo.png}
    mask: ../maps/masks/nose_wrinkle.png
    weight: {input: AU9, gain: 1.25, clamp: [0, 1]}
  - name: nasolabial_L            # AU12 lip corner puller, AU6 and AU10 upper lip raiser deepen it
    maps: {normal: ../maps/layers/nasolabial_L_normal.png, albedo: ../maps/layers/nasolabial_L_albedo.png}
    mask: ../maps/masks/nasolabial_L.png
    weight:
      sum: [{input: lip_corner_pull_L, gain: 0.8}, {input: cheek_raise_L, gain: 0.3}, {input: AU10, gain: 0.3}]
      clamp: [0, 1]
      ease: true
  - name: nasolabial_R
    maps: {normal: ../maps/layers/nasolabial_R_normal.png, albedo: ../maps/layers/nasolabial_R_albedo.png}
    mask: ../maps/masks/nasolabial_R.png
    weight:
      sum: [{input: lip_corner_pull_R, gain: 0.8}, {input: cheek_raise_R, gain: 0.3}, {input: AU10, gain: 0.3}]
      clamp: [0, 1]
      ease: true
  - name: lip_purse               # AU18 lip pucker, AU22 funneler: the compress side of mouth_width
    maps: {normal: ../maps/layers/lip_purse_normal.png, albedo: ../maps/layers/lip_purse_albedo.png}
    mask: ../maps/masks/lip_purse.png
    weight: {input: mouth_width, side: positive, curve: [[0, 0], [0.3, 0.1], [1, 1]]}
  - name: chin                    # AU17 chin raiser (mentalis), AU24 lip pressor
    maps: {normal: ../maps/layers/chin_normal.png, albedo: ../maps/layers/chin_albedo.png}
    mask: ../maps/masks/chin.png
    weight: {max: [AU17, {input: AU24, gain: 0.7}]}
  - name: neck                    # AU21 neck tightener; AU20 lip stretcher (the stretch side)
    maps: {normal: ../maps/layers/neck_normal.png, albedo: ../maps/layers/neck_albedo.png}
    mask: ../maps/masks/neck.png
    weight:
      max: [AU21, {input: mouth_width, side: negative}, {input: AU15, gain: 0.4}]
      gamma: 0.8

poses:  # Ekman and Friesen's EMFACS prototypes
  neutral: {}
  joy: {AU6: 0.8, AU12: 1.0}
  anger: {AU4: 1.0, AU5: 0.6, AU7: 0.8, AU23: 0.8, AU24: 0.6}
  surprise: {AU1: 1.0, AU2: 1.0, AU5: 0.6, AU26: 0.7}
  sadness: {AU1: 0.8, AU4: 0.5, AU15: 0.8, AU17: 0.5}
  disgust: {AU9: 1.0, AU10: 0.6, AU15: 0.4, AU17: 0.3}
  fear: {AU1: 1.0, AU2: 0.6, AU4: 0.4, AU5: 1.0, AU7: 0.4, AU20: 0.8, AU26: 0.5}
  contempt: {AU12_R: 0.6, AU14_R: 0.6}
  pucker: {AU18: 1.0, AU22: 0.4}
