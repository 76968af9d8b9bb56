# Unreal Engine with MetaHuman-style wrinkle maps: DirectX green, Unreal's texture
# prefixes and suffixes (T_, _N, _BC, _M, _R), TGA, power-of-two sizes, one group per
# wrinkle map and each map's region masks packed four to an RGBA texture of its own (the
# MetaHuman rig's 37 masks in 10 textures: wm1 4, wm2 3, wm3 2, the lips wm1 and wm3 share 1).
description: Unreal Engine, MetaHuman wm1..wm3; DirectX normals, power-of-two TGA, HLSL
inherit: generic
convention: dx
format: tga
power_of_two: true
normal_channels: 3
shaders: [hlsl]
fps: 30
groups: by_map        # one group per wrinkle map: wm1, wm2, wm3 for the MetaHuman rig
masks: by_group       # per wrinkle map, four to a texture; shared masks (lips) on their own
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
