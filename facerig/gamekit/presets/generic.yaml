# The neutral preset: every setting at its default (`facerig presets --settings` lists
# them): OpenGL green, 8-bit PNG, three-channel normals, one group per normal map, masks
# packed four to a texture in stack order, a GLSL snippet.
description: any engine; OpenGL normals, PNG files, no size rules
