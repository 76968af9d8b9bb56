"""One headless GL context module for every stage that draws: contexts live side by side,
closing one (as the GLSL runner does after each run) leaves every other drawing."""

from __future__ import annotations

import numpy as np

from facerig.gamekit.glrun import run_glsl
from facerig.gl import GLContext
from facerig.review.framing import Framing
from facerig.review.renderer import Renderer
from facerig.heads.surface import tangent_mesh

_SNIPPET = ("uniform sampler2D facerig_in;\n"
            "vec3 twice(vec2 uv) { return 2.0 * texture(facerig_in, uv).rgb; }")


def _square():
    positions = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float64)
    uv = (positions[:, :2] + 1) / 2
    return tangent_mesh(positions, np.array([[0, 1, 2], [0, 2, 3]]), uv)


def test_a_glsl_run_leaves_a_renderer_drawing():
    """The runner opened and deleted a pyrender OffscreenRenderer, whose delete terminates
    the EGL display every context shares: the renderer's next frame failed."""
    framing = Framing(np.zeros(3), 1.2, 1.5)
    with Renderer(_square(), 32, samples=0) as renderer:
        before = renderer.render(framing)
        pixels = np.random.default_rng(1).random((4, 5, 3)).astype(np.float32)
        out = run_glsl(_SNIPPET, "twice", {"facerig_in": pixels}, {})
        np.testing.assert_allclose(out, 2 * pixels, rtol=1e-6)
        np.testing.assert_array_equal(renderer.render(framing), before)


def test_closing_one_context_leaves_the_other_current_and_drawing():
    first, second = GLContext(), GLContext()
    gl = first.gl
    second.close()
    second.close()  # twice is harmless
    first.make_current()
    gl.glClearColor(0.25, 0.5, 0.75, 1.0)
    framebuffer = gl.glGenFramebuffers(1)
    gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)
    colour = gl.glGenRenderbuffers(1)
    gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, colour)
    gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, gl.GL_RGBA32F, 2, 2)
    gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, gl.GL_COLOR_ATTACHMENT0,
                                 gl.GL_RENDERBUFFER, colour)
    gl.glClear(gl.GL_COLOR_BUFFER_BIT)
    pixels = np.empty((2, 2, 4), np.float32)
    gl.glReadPixels(0, 0, 2, 2, gl.GL_RGBA, gl.GL_FLOAT, pixels)
    np.testing.assert_array_equal(pixels[0, 0], [0.25, 0.5, 0.75, 1.0])
    first.close()


def test_without_pyrender_a_context_names_it_and_its_install_command():
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-c", "import sys; sys.modules['pyrender'] = None; "
                          "from facerig.gl import GLContext; GLContext()"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 1
    assert run.stderr.rstrip().splitlines()[-1] == (
        "facerig.errors.MissingBackend: headless rendering needs pyrender, which is not "
        "available (import of pyrender halted; None in sys.modules); install it with "
        "`pip install pyrender`")
