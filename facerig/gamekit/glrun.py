"""Run a generated GLSL snippet on a full-screen quad, headless, and read back its output.

The context is one of :mod:`facerig.gl` (EGL), closed alone; the snippet's entry point is called
with ``uv`` at each texel centre of a float framebuffer the size of the textures, which
are sampled nearest, so every pixel read back is the snippet evaluated at one texel.
This is how the tests hold the run-time shader to the offline frame.
"""

from __future__ import annotations

import ctypes
from collections.abc import Mapping

import numpy as np

from facerig.errors import FacerigError, InputError
from facerig.gl import GLContext, link_program

__all__ = ["run_glsl", "rgba"]

_VERTEX = """#version 330 core
const vec2 corners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
void main() { gl_Position = vec4(corners[gl_VertexID], 0.0, 1.0); }
"""

_FRAGMENT = """#version 330 core
{snippet}
uniform vec2 facerig_size;
out vec4 facerig_out;
void main() {{
    vec2 uv = gl_FragCoord.xy / facerig_size;
    facerig_out = vec4({entry}(uv), 1.0);
}}
"""


def rgba(pixels: np.ndarray) -> np.ndarray:
    """An HxW or HxWxC image as HxWx4 float32, as a shader samples it: missing channels
    0, alpha 1."""
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[..., None]
    out = np.zeros((*pixels.shape[:2], 4), np.float32)
    out[..., 3] = 1.0
    out[..., :min(4, pixels.shape[2])] = pixels[..., :4]
    return out


def _texture(gl, unit: int, pixels: np.ndarray) -> int:
    texels = rgba(pixels)
    name = gl.glGenTextures(1)
    gl.glActiveTexture(gl.GL_TEXTURE0 + unit)
    gl.glBindTexture(gl.GL_TEXTURE_2D, name)
    for parameter in (gl.GL_TEXTURE_MIN_FILTER, gl.GL_TEXTURE_MAG_FILTER):
        gl.glTexParameteri(gl.GL_TEXTURE_2D, parameter, gl.GL_NEAREST)
    gl.glTexImage2D(gl.GL_TEXTURE_2D, 0, gl.GL_RGBA32F, texels.shape[1], texels.shape[0], 0,
                    gl.GL_RGBA, gl.GL_FLOAT, np.ascontiguousarray(texels))
    return name


def run_glsl(snippet: str, entry: str, textures: Mapping[str, np.ndarray],
             uniforms: Mapping[str, float]) -> np.ndarray:
    """``entry(uv)`` (a function returning vec3) of ``snippet`` at every texel: HxWx3 float32.

    ``textures`` maps sampler uniforms to HxWxC arrays (values as sampled, row 0 first),
    all of one size; ``uniforms`` maps float uniforms to values.
    """
    shapes = {array.shape[:2] for array in textures.values()}
    if len(shapes) != 1:
        raise InputError(f"textures differ in size: {sorted(shapes)}")
    height, width = shapes.pop()
    with GLContext() as context:
        gl = context.gl
        program = link_program(gl, _VERTEX, _FRAGMENT.format(snippet=snippet, entry=entry),
                               error=InputError)
        gl.glUseProgram(program)
        for unit, (name, pixels) in enumerate(textures.items()):
            _texture(gl, unit, pixels)
            gl.glUniform1i(gl.glGetUniformLocation(program, name), unit)
        for name, value in uniforms.items():
            gl.glUniform1f(gl.glGetUniformLocation(program, name), float(value))
        gl.glUniform2f(gl.glGetUniformLocation(program, "facerig_size"), width, height)
        target = gl.glGenTextures(1)
        gl.glActiveTexture(gl.GL_TEXTURE0 + len(textures))
        gl.glBindTexture(gl.GL_TEXTURE_2D, target)
        gl.glTexImage2D(gl.GL_TEXTURE_2D, 0, gl.GL_RGBA32F, width, height, 0, gl.GL_RGBA,
                        gl.GL_FLOAT, None)
        framebuffer = gl.glGenFramebuffers(1)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)
        gl.glFramebufferTexture2D(gl.GL_FRAMEBUFFER, gl.GL_COLOR_ATTACHMENT0, gl.GL_TEXTURE_2D,
                                  target, 0)
        if gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER) != gl.GL_FRAMEBUFFER_COMPLETE:
            raise FacerigError("the float framebuffer is incomplete on this OpenGL")
        gl.glViewport(0, 0, width, height)
        gl.glBindVertexArray(gl.glGenVertexArrays(1))
        gl.glDisable(gl.GL_BLEND)
        gl.glDisable(gl.GL_DEPTH_TEST)
        gl.glDrawArrays(gl.GL_TRIANGLE_STRIP, 0, 4)
        out = np.empty((height, width, 4), np.float32)
        gl.glReadPixels(0, 0, width, height, gl.GL_RGBA, gl.GL_FLOAT,
                        out.ctypes.data_as(ctypes.c_void_p))
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, 0)
        return out[..., :3]
