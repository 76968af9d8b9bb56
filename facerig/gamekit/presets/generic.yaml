# The neutral preset: OpenGL green, PNG, three-channel normals, masks packed four at a
# time in stack order, every layer sharing a normal map grouped together.
description: any engine; OpenGL normals, PNG files, no size rules
convention: gl
format: png
bits: 8
dither: true
power_of_two: false
size: null            # null keeps the rig's size; a number resizes (it must divide it)
mips: false
toksvig: false
roughness: 0.5        # base roughness where the rig has no roughness map (Toksvig only)
normal_channels: 3    # 2: X and Y only, B written 0 (BC5-ready)
dds: []               # kinds written as DDS too: normal (BC5), colour (BC1), mask (BC3)
groups: by_map        # or a mapping group -> [layer, ...]
masks: auto           # or a mapping texture -> [up to four layers, R G B A]
fps: 30
shaders: [glsl]
names:
  base_normal: "{rig}_base_normal"
  base_albedo: "{rig}_base_albedo"
  base_roughness: "{rig}_base_roughness"
  wrinkle_normal: "{rig}_{group}_normal"
  wrinkle_layer: "{rig}_{group}_layer"
  wrinkle_albedo: "{rig}_{group}_albedo"
  masks: "{rig}_{masks}"
  manifest: "{rig}_masks.json"
  pose_normal: "{rig}_pose_{pose}_normal"
  pose_albedo: "{rig}_pose_{pose}_albedo"
  curves: "{rig}_{take}_curves"
  shader: "{rig}_wrinkles"
  mip: "{name}_mip{level}"
