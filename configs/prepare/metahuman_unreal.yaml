# The MetaHuman rig prepared for Unreal: DirectX normals, TGA, one group per wrinkle map
# (wm1 19 zones, wm2 10, wm3 12) and its 37 region masks packed four to an RGBA texture per
# map (10 textures; the lips masks wm1 and wm3 share in one of their own), 512x512 with
# mips, BC5/BC1/BC7 DDS beside the TGA files, the demo take as a curve table at 30 fps, two
# poses and an HLSL snippet.
# Paths are relative to this file. Check it with: facerig prepare --check configs/prepare/metahuman_unreal.yaml
rig: ../metahuman.yaml
preset: unreal
output: ../../out/prepared/metahuman_unreal
take: ../performances/demo.csv
poses: [joy, anger]
size: 512
mips: true
dds: [normal, colour, mask]
