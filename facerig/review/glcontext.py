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
    """An EGL context made current for as long as it is open (one per renderer).

    pyrender's offscreen renderer creates the context (device choice, GL 4.1 core profile);
    drawing goes to framebuffers of the caller's own, so pyrender's default framebuffer
    size is irrelevant.
    """

    def __init__(self) -> None:
        pyrender = pyrender_module()
        try:
            self._offscreen = pyrender.OffscreenRenderer(16, 16)
        except Exception as exc:  # EGL reports missing drivers with assorted exception types
            raise FacerigError(INSTALL_HINT.format(reason=exc)) from exc
        self.make_current()

    def make_current(self) -> None:
        self._offscreen._platform.make_current()

    def close(self) -> None:
        if self._offscreen is not None:
            self._offscreen.delete()
            self._offscreen = None
