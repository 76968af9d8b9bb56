# A MetaHuman-style face: three wrinkle maps (wm1 brow raise; wm2 brow lower, nose and
# squint; wm3 cheek raise, smile and mouth stretch) and packed RGBA region masks. Every
# region is one layer: its wrinkle map's normal and albedo, one channel of a mask file.
# The wrinkle maps are named once as YAML anchors (&wm1) and reused (*wm1). Inputs are
# ARKit's blendshapes, as a Live Link Face capture streams them to a MetaHuman.
# Paths are relative to this file.
name: metahuman
method: compound
convention: gl
base:
  normal: ../maps/base_normal.png
  albedo: ../maps/base_albedo.png

drivers:
  squint_L: {max: [eyeSquintLeft, {input: cheekSquintLeft, gain: 0.8}]}
  squint_R: {max: [eyeSquintRight, {input: cheekSquintRight, gain: 0.8}]}

layers:  # stack order, coarse to fine
  # wm1, masks_wm1.png: R browsRaiseInner_L, G browsRaiseInner_R, B browsRaiseOuter_L, A browsRaiseOuter_R
  - name: browsRaiseInner_L
    maps: &wm1 {normal: ../maps/metahuman/wm1_normal.png, albedo: ../maps/metahuman/wm1_albedo.png}
    mask: {file: ../maps/metahuman/masks_wm1.png, channel: R}
    weight: {input: browInnerUp, ease: true}
  - name: browsRaiseInner_R
    maps: *wm1
    mask: {file: ../maps/metahuman/masks_wm1.png, channel: G}
    weight: {input: browInnerUp, ease: true}
  - name: browsRaiseOuter_L
    maps: *wm1
    mask: {file: ../maps/metahuman/masks_wm1.png, channel: B}
    weight: {input: browOuterUpLeft, ease: true}
  - name: browsRaiseOuter_R
    maps: *wm1
    mask: {file: ../maps/metahuman/masks_wm1.png, channel: A}
    weight: {input: browOuterUpRight, ease: true}
  # wm2, masks_wm2a.png: R browsDown_L, G browsDown_R, B noseWrinkler_L, A noseWrinkler_R
  - name: browsDown_L
    maps: &wm2 {normal: ../maps/metahuman/wm2_normal.png, albedo: ../maps/metahuman/wm2_albedo.png}
    mask: {file: ../maps/metahuman/masks_wm2a.png, channel: R}
    weight: {input: browDownLeft, remap: {from: [0.1, 0.9]}}
  - name: browsDown_R
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2a.png, channel: G}
    weight: {input: browDownRight, remap: {from: [0.1, 0.9]}}
  - name: noseWrinkler_L
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2a.png, channel: B}
    weight: {input: noseSneerLeft, gain: 1.25, clamp: [0, 1]}
  - name: noseWrinkler_R
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2a.png, channel: A}
    weight: {input: noseSneerRight, gain: 1.25, clamp: [0, 1]}
  # wm2, masks_wm2b.png: R squintInner_L, G squintInner_R, B squintOuter_L, A squintOuter_R
  - name: squintInner_L
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2b.png, channel: R}
    weight: {max: [eyeSquintLeft, {input: eyeBlinkLeft, gain: 0.3}]}
  - name: squintInner_R
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2b.png, channel: G}
    weight: {max: [eyeSquintRight, {input: eyeBlinkRight, gain: 0.3}]}
  - name: squintOuter_L
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2b.png, channel: B}
    weight: {input: squint_L, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  - name: squintOuter_R
    maps: *wm2
    mask: {file: ../maps/metahuman/masks_wm2b.png, channel: A}
    weight: {input: squint_R, remap: {from: [0.2, 1.0]}, gamma: 1.5}
  # wm3, masks_wm3a.png: R cheekRaiseInner_L, G cheekRaiseInner_R, B cheekRaiseOuter_L, A cheekRaiseOuter_R
  - name: cheekRaiseInner_L
    maps: &wm3 {normal: ../maps/metahuman/wm3_normal.png, albedo: ../maps/metahuman/wm3_albedo.png}
    mask: {file: ../maps/metahuman/masks_wm3a.png, channel: R}
    weight: {input: cheekSquintLeft, ease: true}
  - name: cheekRaiseInner_R
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3a.png, channel: G}
    weight: {input: cheekSquintRight, ease: true}
  - name: cheekRaiseOuter_L
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3a.png, channel: B}
    weight: {max: [cheekSquintLeft, {input: mouthSmileLeft, gain: 0.6}]}
  - name: cheekRaiseOuter_R
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3a.png, channel: A}
    weight: {max: [cheekSquintRight, {input: mouthSmileRight, gain: 0.6}]}
  # wm3, masks_wm3b.png: R smile_L, G smile_R, B mouthStretch_L, A mouthStretch_R
  - name: smile_L
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3b.png, channel: R}
    weight: {sum: [{input: mouthSmileLeft, gain: 0.8}, {input: mouthUpperUpLeft, gain: 0.3}], clamp: [0, 1], ease: true}
  - name: smile_R
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3b.png, channel: G}
    weight: {sum: [{input: mouthSmileRight, gain: 0.8}, {input: mouthUpperUpRight, gain: 0.3}], clamp: [0, 1], ease: true}
  - name: mouthStretch_L
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3b.png, channel: B}
    weight: {input: mouthStretchLeft, curve: [[0, 0], [0.3, 0.1], [1, 1]]}
  - name: mouthStretch_R
    maps: *wm3
    mask: {file: ../maps/metahuman/masks_wm3b.png, channel: A}
    weight: {input: mouthStretchRight, curve: [[0, 0], [0.3, 0.1], [1, 1]]}

poses:  # Ekman's basic expressions as ARKit values
  neutral: {}
  joy: {mouthSmileLeft: 1, mouthSmileRight: 1, cheekSquintLeft: 0.7, cheekSquintRight: 0.7,
        eyeSquintLeft: 0.4, eyeSquintRight: 0.4}
  anger: {browDownLeft: 1, browDownRight: 1, noseSneerLeft: 0.4, noseSneerRight: 0.4,
          eyeSquintLeft: 0.5, eyeSquintRight: 0.5}
  surprise: {browInnerUp: 1, browOuterUpLeft: 1, browOuterUpRight: 1, eyeWideLeft: 0.8,
             eyeWideRight: 0.8, jawOpen: 0.6}
  sadness: {browInnerUp: 0.8, mouthFrownLeft: 0.7, mouthFrownRight: 0.7}
  disgust: {noseSneerLeft: 1, noseSneerRight: 1, mouthUpperUpLeft: 0.7, mouthUpperUpRight: 0.7,
            browDownLeft: 0.4, browDownRight: 0.4}
  fear: {browInnerUp: 1, browDownLeft: 0.3, browDownRight: 0.3, eyeWideLeft: 1, eyeWideRight: 1,
         mouthStretchLeft: 0.8, mouthStretchRight: 0.8}
  smirk_L: {mouthSmileLeft: 0.8, cheekSquintLeft: 0.4}
