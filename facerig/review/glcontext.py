"""One headless OpenGL context: pyrender's offscreen EGL platform, with its known defects
handled and a missing driver reported with the packages that provide it.

EGL must be chosen before PyOpenGL is first imported (``PYOPENGL_PLATFORM=egl``): that is
Mesa's CPU driver (llvmpipe) on a machine without a GPU, the GPU's driver where there is one
(``EGL_DEVICE_ID`` picks among several).
"""

from __future__ import annotations

import os

import numpy as np

from facerig.errors import FacerigError

__all__ = ["INSTALL_HINT", "pyrender_module", "GLContext"]

INSTALL_HINT = (
    "headless OpenGL is not available ({reason}); install it with "
    "`apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libxrender1` "
    "or run ./run.sh setup"
)


def pyrender_module():
    """pyrender, imported on the EGL platform, patched for numpy 2.

    pyrender 0.1.45 computes mesh bounds with ``np.infty``, which numpy 2 removed; the alias
    is restored (it is ``np.inf``) so scenes built by callers of pyrender keep working.
    """
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if not hasattr(np, "infty"):
        np.infty = np.inf
    try:
        import pyrender
    except (ImportError, OSError) as exc:
        raise FacerigError(INSTALL_HINT.format(reason=exc)) from exc
    return pyrender


class GLContext:
    """An EGL context of its own, current while its renderer draws (one per renderer).

    It is made by pyrender's EGL platform (the one its ``OffscreenRenderer`` uses: device by
    ``EGL_DEVICE_ID``, GL 4.1 core profile), without the renderer around it, whose ``delete``
    calls ``eglTerminate`` on the display every context of the process shares: closing one
    renderer would break every other. Closing here destroys this context alone.
    """

    def __init__(self) -> None:
        pyrender_module()
        try:
            from pyrender.platforms import egl

            device = egl.get_device_by_index(int(os.environ.get("EGL_DEVICE_ID", "0")))
            self._platform = egl.EGLPlatform(16, 16, device=device)
            self._platform.init_context()
        except Exception as exc:  # EGL reports missing drivers with assorted exception types
            raise FacerigError(INSTALL_HINT.format(reason=exc)) from exc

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
