# The MetaHuman-style rig prepared for Unreal: DirectX normals, TGA, MetaHuman's wm1..wm3
# groups and packed masks (the preset's), 512x512 with mips, BC5/BC1/BC3 DDS beside the
# TGA files, the demo take as a curve table at 30 fps, two poses and an HLSL snippet.
# Paths are relative to this file. Check it with: facerig prepare --check configs/prepare/metahuman_unreal.yaml
rig: ../metahuman.yaml
preset: unreal
output: ../../out/prepared/metahuman_unreal
take: ../performances/demo.csv
poses: [joy, anger]
size: 512
mips: true
dds: [normal, colour, mask]
