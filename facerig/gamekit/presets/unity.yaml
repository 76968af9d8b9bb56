# Unity: OpenGL green (Unity's convention), power-of-two textures, PNG with mips on import.
description: Unity (URP/HDRP); OpenGL normals, power-of-two PNG
inherit: generic
convention: gl
power_of_two: true
shaders: [glsl, hlsl]
names:
  base_normal: "T_{rig}_Normal"
  base_albedo: "T_{rig}_BaseColor"
  base_roughness: "T_{rig}_Roughness"
  wrinkle_normal: "T_{rig}_{group}_Normal"
  wrinkle_layer: "T_{rig}_{group}_Layer"
  wrinkle_albedo: "T_{rig}_{group}_BaseColor"
  masks: "T_{rig}_{masks}"
