# Unreal Engine with MetaHuman-style wrinkle maps: DirectX green, Unreal's texture
# prefixes and suffixes (T_, _N, _BC, _M, _R), TGA, power-of-two sizes, BC5 normals, and
# MetaHuman's three wrinkle maps with their packed region masks.
description: Unreal Engine, MetaHuman wm1..wm3; DirectX normals, power-of-two TGA, HLSL
inherit: generic
convention: dx
format: tga
power_of_two: true
normal_channels: 3
shaders: [hlsl]
fps: 30
groups:
  wm1: [browsRaiseInner_L, browsRaiseInner_R, browsRaiseOuter_L, browsRaiseOuter_R]
  wm2: [browsDown_L, browsDown_R, noseWrinkler_L, noseWrinkler_R,
        squintInner_L, squintInner_R, squintOuter_L, squintOuter_R]
  wm3: [cheekRaiseInner_L, cheekRaiseInner_R, cheekRaiseOuter_L, cheekRaiseOuter_R,
        smile_L, smile_R, mouthStretch_L, mouthStretch_R]
masks:
  wm1: [browsRaiseInner_L, browsRaiseInner_R, browsRaiseOuter_L, browsRaiseOuter_R]
  wm2a: [browsDown_L, browsDown_R, noseWrinkler_L, noseWrinkler_R]
  wm2b: [squintInner_L, squintInner_R, squintOuter_L, squintOuter_R]
  wm3a: [cheekRaiseInner_L, cheekRaiseInner_R, cheekRaiseOuter_L, cheekRaiseOuter_R]
  wm3b: [smile_L, smile_R, mouthStretch_L, mouthStretch_R]
names:
  base_normal: "T_{rig}_N"
  base_albedo: "T_{rig}_BC"
  base_roughness: "T_{rig}_R"
  wrinkle_normal: "T_{rig}_{group}_N"
  wrinkle_layer: "T_{rig}_{group}_Layer_N"
  wrinkle_albedo: "T_{rig}_{group}_BC"
  masks: "T_{rig}_Masks_{masks}_M"
  manifest: "{rig}_WrinkleMasks.json"
  pose_normal: "T_{rig}_{pose}_N"
  pose_albedo: "T_{rig}_{pose}_BC"
  curves: "CT_{rig}_{take}"
  shader: "{rig}_Wrinkles"
