"""Headless OpenGL for every stage that draws: one EGL context per user, made by pyrender's
EGL platform with its known defects handled, and a missing driver reported with the
packages that provide it.

EGL must be chosen before PyOpenGL is first imported (``PYOPENGL_PLATFORM=egl``): that is
Mesa's CPU driver (llvmpipe) on a machine without a GPU, the GPU's driver where there is one
(``EGL_DEVICE_ID`` picks among several). The review renderer and gamekit's GLSL runner both
open their contexts here.

May import, of facerig: ``errors`` only. pyrender and PyOpenGL are imported inside the
functions that need them.
"""

from __future__ import annotations

import os
from types import ModuleType

import numpy as np

from facerig.errors import FacerigError, MissingBackend

__all__ = ["FEATURE", "GLContext", "link_program"]

#: What a missing driver or pyrender is reported as being needed for.
FEATURE = "headless rendering"


def _pyrender() -> ModuleType:
    """pyrender, imported on the EGL platform, patched for numpy 2.

    pyrender 0.1.45 computes mesh bounds with ``np.infty``, which numpy 2 removed; the alias
    is restored (it is ``np.inf``) so scenes built by callers of pyrender keep working.
    """
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if not hasattr(np, "infty"):
        np.infty = np.inf
    try:
        import pyrender
    except ImportError as exc:
        raise MissingBackend(FEATURE, "pyrender", exc) from exc
    except OSError as exc:  # the GL libraries PyOpenGL loads are missing
        raise MissingBackend(FEATURE, "OpenGL", exc) from exc
    return pyrender


class GLContext:
    """An EGL context of its own, current after it is made and made current again before
    each use (one per renderer; several live side by side).

    It is made by pyrender's EGL platform (the one its ``OffscreenRenderer`` uses: device by
    ``EGL_DEVICE_ID``, GL 4.1 core profile), without the renderer around it, whose ``delete``
    calls ``eglTerminate`` on the display every context of the process shares: closing one
    renderer would break every other. Closing here destroys this context alone. It has no
    window surface: draw into framebuffers of your own.
    """

    def __init__(self) -> None:
        _pyrender()
        try:
            from pyrender.platforms import egl

            device = egl.get_device_by_index(int(os.environ.get("EGL_DEVICE_ID", "0")))
            self._platform = egl.EGLPlatform(16, 16, device=device)
            self._platform.init_context()
        except Exception as exc:  # EGL reports missing drivers with assorted exception types
            raise MissingBackend(FEATURE, "OpenGL", str(exc) or type(exc).__name__) from exc
        import OpenGL.GL

        #: PyOpenGL's ``OpenGL.GL``, imported once the platform is chosen.
        self.gl = OpenGL.GL

    def make_current(self) -> None:
        self._platform.make_current()

    def close(self) -> None:
        if self._platform is None:
            return
        from OpenGL import EGL

        display = self._platform._egl_display
        EGL.eglMakeCurrent(display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
        EGL.eglDestroyContext(display, self._platform._egl_context)
        self._platform = None

    def __enter__(self) -> GLContext:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()


def link_program(gl: ModuleType, vertex: str, fragment: str, *,
                 error: type[FacerigError] = FacerigError) -> int:
    """A linked GLSL program of ``vertex`` and ``fragment`` sources in the current context;
    ``error`` (with the driver's log) when either does not compile or they do not link."""
    shaders = []
    for source, kind in ((vertex, gl.GL_VERTEX_SHADER), (fragment, gl.GL_FRAGMENT_SHADER)):
        shader = gl.glCreateShader(kind)
        gl.glShaderSource(shader, source)
        gl.glCompileShader(shader)
        if not gl.glGetShaderiv(shader, gl.GL_COMPILE_STATUS):
            log = gl.glGetShaderInfoLog(shader)
            raise error(f"GLSL does not compile: {log.decode(errors='replace')}")
        shaders.append(shader)
    program = gl.glCreateProgram()
    for shader in shaders:
        gl.glAttachShader(program, shader)
    gl.glLinkProgram(program)
    if not gl.glGetProgramiv(program, gl.GL_LINK_STATUS):
        log = gl.glGetProgramInfoLog(program)
        raise error(f"GLSL does not link: {log.decode(errors='replace')}")
    for shader in shaders:
        gl.glDeleteShader(shader)
    return program
