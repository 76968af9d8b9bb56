# The same rig for Godot 4: OpenGL normals, PNG, groups by wrinkle map, masks packed in
# stack order, two-channel normals and a .gdshader plus GLSL.
rig: ../metahuman.yaml
preset: godot
output: ../../out/prepared/metahuman_godot
size: 256
normal_channels: 2
