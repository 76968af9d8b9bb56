# The same rig for Godot 4: OpenGL normals, PNG, groups by wrinkle map, the 37 masks packed
# four to a texture in stack order (10 textures), two-channel normals and a .gdshader plus GLSL.
rig: ../metahuman.yaml
preset: godot
output: ../../out/prepared/metahuman_godot
size: 256
normal_channels: 2
