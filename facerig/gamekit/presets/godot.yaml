# Godot 4: OpenGL green (Godot's convention), power-of-two PNG, a .gdshader.
description: Godot 4; OpenGL normals, power-of-two PNG, .gdshader
inherit: generic
convention: gl
power_of_two: true
shaders: [glsl, gdshader]
