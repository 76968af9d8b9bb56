"""The renderer's normal mapping against the Lambert term computed in numpy, on flat quads
whose UV layouts (plain, rotated, mirrored at a seam) fix the tangent frame by hand."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.io.mapfiles import read_normals, write_normals
from facerig.maps.colour import linear_to_srgb
from facerig.maps.normals import normalize
from facerig.review.framing import Framing
from facerig.review.lights import single_light
from facerig.review.renderer import Renderer
from facerig.heads.surface import tangent_mesh

SIZE = 128
MAP = 256
LIGHT = normalize(np.array([-0.55, 0.4, 0.45]))
WHOLE_QUAD = Framing(np.zeros(3), 1.0, 1.5)  # the view spans x, y in -1..1

# each layout maps the quad's (x, y) to (u, v) by u, v = A @ (x, y) + b, per half (x < 0, x >= 0)
PLAIN = ((np.eye(2) / 2, (0.5, 0.5)),) * 2
ROTATED = ((np.array([[0.0, 0.5], [-0.5, 0.0]]), (0.5, 0.5)),) * 2  # a quarter turn
MIRRORED = ((np.diag([-0.5, 0.5]), (0.5, 0.5)), (np.diag([0.5, 0.5]), (0.5, 0.5)))  # at x = 0


def quad(layout) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two halves of the square -1..1 sharing the vertices on x = 0, UVs from ``layout``."""
    xy = np.array([[-1, -1], [0, -1], [1, -1], [-1, 1], [0, 1], [1, 1]], dtype=float)
    faces = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
    uv = np.empty((6, 2))
    for index, (x, y) in enumerate(xy):
        # a vertex on the seam takes the UV both halves agree on
        matrix, offset = layout[int(x > 0)]
        uv[index] = matrix @ (x, y) + offset
    return np.column_stack([xy, np.zeros(6)]), faces, uv


def bumps(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unit normals of h = 0.05 sin(4 pi u) cos(2 pi v) + 0.02 v (slopes up to ~0.6)."""
    h_u = 0.05 * 4 * np.pi * np.cos(4 * np.pi * u) * np.cos(2 * np.pi * v)
    h_v = -0.05 * 2 * np.pi * np.sin(4 * np.pi * u) * np.sin(2 * np.pi * v) + 0.02
    return normalize(np.stack([-h_u, -h_v, np.ones_like(u)], axis=-1))


def texel_centres(size: int) -> tuple[np.ndarray, np.ndarray]:
    """u, v of each texel centre of a square map (row 0 is the top, v = 1)."""
    centres = (np.arange(size) + 0.5) / size
    return np.meshgrid(centres, centres[::-1])


def expected(layout) -> np.ndarray:
    """sRGB of the Lambert term of the bumps seen through the hand-derived tangent frame."""
    x, y = np.meshgrid(-1 + (np.arange(SIZE) + 0.5) * 2 / SIZE,
                       1 - (np.arange(SIZE) + 0.5) * 2 / SIZE)
    shade = np.empty((SIZE, SIZE))
    for half, (matrix, offset) in enumerate(layout):
        inside = (x > 0) == bool(half)
        u = matrix[0, 0] * x + matrix[0, 1] * y + offset[0]
        v = matrix[1, 0] * x + matrix[1, 1] * y + offset[1]
        n = bumps(u, v)
        # tangent, bitangent: dP/du, dP/dv made unit (the columns of A's inverse, in xy)
        inverse = np.linalg.inv(matrix)
        tangent, bitangent = (np.array([*column / np.linalg.norm(column), 0.0])
                              for column in inverse.T)
        world = n[..., :1] * tangent + n[..., 1:2] * bitangent + n[..., 2:] * [0, 0, 1]
        shade[inside] = np.clip(world @ LIGHT, 0, None)[inside]
    return linear_to_srgb(shade.astype(np.float32))


def render_quad(layout, normal_map: np.ndarray, lights=single_light(LIGHT)) -> np.ndarray:
    positions, faces, uv = quad(layout)
    with Renderer(tangent_mesh(positions, faces, uv), SIZE, lights=lights) as r:
        r.set_maps(normal=normal_map, albedo=np.ones((4, 4, 3), np.float32))
        return r.render(WHOLE_QUAD)[..., 0]


@pytest.mark.parametrize("layout", [PLAIN, ROTATED, MIRRORED], ids=["plain", "rotated", "mirrored"])
def test_lit_quad_matches_numpy_lambert_within_two_grey_levels(layout):
    image = render_quad(layout, bumps(*texel_centres(MAP)))
    levels = np.abs(np.rint(image * 255) - np.rint(expected(layout) * 255))
    assert levels.max() <= 2, f"{int(levels.max())} grey levels off at {np.unravel_index(levels.argmax(), levels.shape)}"
    # the bumps really swing the shading, so a wrong frame would show
    assert np.ptp(image) > 0.3


def test_a_frame_that_ignores_the_mirror_would_be_caught():
    """The mirrored layout's truth differs from the plain layout's by far more than 2 levels."""
    difference = np.abs(expected(MIRRORED) - expected(PLAIN)) * 255
    assert difference.max() > 40


# a tilt towards -x growing across u, under a strong light grazing from -x: tiny slopes,
# steep shading, so a map cut to 8 bits shows a few wide bands
RAMP_TILT = 0.06
RAMP_LIGHT = normalize(np.array([-1.0, 0.0, 0.1]))
RAMP_INTENSITY = 4.0


def ramp(u: np.ndarray) -> np.ndarray:
    return normalize(np.stack([-RAMP_TILT * u, np.zeros_like(u), np.ones_like(u)], axis=-1))


def test_a_16_bit_gradient_renders_without_8_bit_banding(tmp_path):
    lights = single_light(RAMP_LIGHT, RAMP_INTENSITY)
    levels = {}
    for bits in (16, 8):
        path = write_normals(tmp_path / f"ramp{bits}.png", ramp(texel_centres(MAP)[0]), bits=bits)
        image = render_quad(PLAIN, read_normals(path), lights)
        levels[bits] = len(np.unique(np.rint(image[SIZE // 2] * 255)))
    # the levels the numpy shading of the exact ramp spans along one row
    u = (np.arange(SIZE) + 0.5) / SIZE
    truth = np.rint(linear_to_srgb(np.clip(RAMP_INTENSITY * ramp(u) @ RAMP_LIGHT, 0, 1)) * 255)
    assert levels[16] >= 0.9 * len(np.unique(truth)) > 25
    # an 8-bit map holds only about RAMP_TILT * 127.5 codes across the ramp (filtering
    # between texels adds a few): the same ramp cut to 8 bits shows wide bands
    assert levels[16] >= 2 * levels[8], levels
