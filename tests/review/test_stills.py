"""Rendering through real pyrender on headless EGL: framing, turning, textures, normal maps."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from facerig.errors import InputError
from facerig.maps.normals import FLAT, normalize
from facerig.review.stills import BACKGROUND, render_views

SIZE = 96


def with_uv(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Planar UVs from x and y, so any test mesh can carry a texture."""
    lo, hi = mesh.bounds[0, :2], mesh.bounds[1, :2]
    uv = (mesh.vertices[:, :2] - lo) / (hi - lo)
    mesh.visual = trimesh.visual.TextureVisuals(uv=uv)
    return mesh


def quad() -> trimesh.Trimesh:
    vertices = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=float)
    mesh = trimesh.Trimesh(vertices, [[0, 1, 2], [0, 2, 3]], process=False)
    mesh.visual = trimesh.visual.TextureVisuals(uv=[[0, 0], [1, 0], [1, 1], [0, 1]])
    return mesh


def grey(size: int = 8) -> np.ndarray:
    return np.full((size, size, 3), 0.5, np.float32)


def covered(image: np.ndarray) -> np.ndarray:
    return np.abs(image - np.array(BACKGROUND)).max(axis=-1) > 0.02


def test_a_sphere_fills_the_disc_the_framing_predicts():
    sphere = with_uv(trimesh.creation.icosphere(subdivisions=4, radius=1.0))
    (image,) = render_views(sphere, grey(), size=SIZE, margin=1.25)
    assert image.shape == (SIZE, SIZE, 3) and image.dtype == np.float32
    # orthographic view spanning +-1.25 radii: the disc covers pi / (4 * 1.25^2) of it
    assert covered(image).mean() == pytest.approx(np.pi / (4 * 1.25**2), rel=0.03)


def test_turning_shows_the_other_side():
    bar = with_uv(trimesh.creation.box(extents=(2.0, 0.5, 0.5)))
    front, side = render_views(bar, grey(), yaws=(0, 90), size=SIZE)
    # the bar is 2 long in x: seen from +Z it spans 4x the width it shows from +X
    assert width(front) / width(side) == pytest.approx(4.0, rel=0.1)


def width(image: np.ndarray) -> int:
    return int(covered(image).any(axis=0).sum())


def test_texture_rows_run_top_down_as_in_the_image():
    albedo = np.zeros((8, 8, 3), np.float32)
    albedo[:4, :, 0] = 1.0  # top rows red
    albedo[4:, :, 2] = 1.0  # bottom rows blue
    (image,) = render_views(quad(), albedo, size=SIZE, margin=1.5)
    top, bottom = image[SIZE // 2 - 20, SIZE // 2], image[SIZE // 2 + 20, SIZE // 2]
    assert top[0] > 3 * top[2] and bottom[2] > 3 * bottom[0]


def tilted(x: float, y: float) -> np.ndarray:
    return np.broadcast_to(normalize(np.array([x, y, 1.0])), (8, 8, 3)).copy()


def brightness(normals: np.ndarray | None) -> float:
    (image,) = render_views(quad(), grey(), normals=normals, size=SIZE, margin=1.5)
    return float(image[SIZE // 2 - 10 : SIZE // 2 + 10, SIZE // 2 - 10 : SIZE // 2 + 10].mean())


def test_normal_map_is_read_in_the_opengl_convention():
    flat = brightness(np.broadcast_to(FLAT, (8, 8, 3)).copy())
    assert flat == pytest.approx(brightness(None), abs=0.01)
    # the key light comes from the upper left (the fill from the right): a normal tilted
    # up (+Y, green) is lit more than one tilted down, one tilted left (-X, red) more than
    # one tilted right; a swapped or flipped channel reverses the order
    assert brightness(tilted(0, 0.6)) > brightness(tilted(0, -0.6)) + 0.05
    assert brightness(tilted(-0.6, 0)) > brightness(tilted(0.6, 0)) + 0.03


def test_a_mesh_without_uvs_is_refused():
    with pytest.raises(InputError, match="UV"):
        render_views(trimesh.creation.box(), grey(), size=16)


def test_closing_one_renderer_leaves_another_drawing():
    from facerig.review.framing import frame_mesh
    from facerig.review.renderer import Renderer
    from facerig.heads import head_of_trimesh, surface

    mesh = surface(head_of_trimesh(with_uv(trimesh.creation.icosphere(subdivisions=2))))
    framing = frame_mesh(mesh.positions, "head")
    first, second = Renderer(mesh, 32), Renderer(mesh, 32)
    before = first.render(framing)
    second.close()
    after = first.render(framing)
    first.close()
    assert covered(before).mean() > 0.3
    np.testing.assert_array_equal(before, after)
