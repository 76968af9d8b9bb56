"""The UV rasteriser: texel centres owned by exactly one triangle, values on their own
texels, coverage that matches the area, padding only near the islands."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.errors import InputError
from facerig.heads.uvraster import UVRaster, pad_seams, rasterise, texel_triangles


def checker(n: int, origin: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """n x n square cells over a unit tile, each split along its rising diagonal: cell
    (i along u, j along v) holds triangle 2(i n + j) below the diagonal, the next above."""
    triangles = []
    for i in range(n):
        for j in range(n):
            a, b = (i / n, j / n), ((i + 1) / n, j / n)
            c, d = ((i + 1) / n, (j + 1) / n), (i / n, (j + 1) / n)
            triangles += [(a, b, c), (a, c, d)]
    return np.array(triangles) + np.array(origin)


def centres(height: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Each texel centre's (u, v) in tile 1001, by the convention's formula."""
    rows, cols = np.mgrid[0:height, 0:width]
    return (cols + 0.5) / width, 1 - (rows + 0.5) / height


def test_a_checker_puts_each_triangle_value_on_its_own_texels():
    n, height, width = 4, 16, 24  # no texel centre on a diagonal
    values = np.arange(2 * n * n, dtype=float) * 10
    image, coverage = rasterise(checker(n), values, (height, width))
    u, v = centres(height, width)
    i, j = np.floor(u * n).astype(int), np.floor(v * n).astype(int)
    above = (v * n - j) > (u * n - i)
    assert coverage.all()
    assert image.shape == (height, width) and image.dtype == np.float32
    np.testing.assert_array_equal(image, values[2 * (i * n + j) + above])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), size=st.integers(8, 40))
def test_every_texel_centre_belongs_to_exactly_one_triangle(seed, size):
    """A mesh tiling the whole tile, its inner vertices on texel centres and texel edges,
    so many centres lie on shared edges and vertices."""
    n = 4
    rng = np.random.default_rng(seed)
    grid = np.stack(np.meshgrid(np.arange(n + 1) / n, np.arange(n + 1) / n, indexing="ij"), -1)
    jitter = rng.uniform(-0.2, 0.2, grid.shape) / n
    jitter[[0, -1], :, 0] = jitter[:, [0, -1], 1] = 0  # the border stays on the tile's
    grid = np.round((grid + jitter) * 2 * size) / (2 * size)
    triangles = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = grid[i, j], grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]
            triangles += [(a, b, c), (a, c, d)] if (i + j) % 2 else [(a, b, d), (b, c, d)]
    raster = UVRaster(np.array(triangles), size, pad=0)
    assert raster.coverage.all()
    assert raster.overlapping.tolist() == []


@settings(max_examples=40, deadline=None)
@given(corners=st.lists(st.tuples(st.floats(0.02, 0.98), st.floats(0.02, 0.98)),
                        min_size=3, max_size=3))
def test_coverage_matches_the_triangle_area(corners):
    size = 64
    triangle = np.array([corners])
    (x0, y0), (x1, y1), (x2, y2) = corners
    area = 0.5 * abs((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) * size * size
    perimeter = sum(np.hypot(*np.subtract(corners[k], corners[k - 1])) for k in range(3)) * size
    owner, _ = texel_triangles(triangle, size)
    assert abs(np.count_nonzero(owner == 0) - area) <= perimeter + 1


def test_a_large_layout_covers_its_area_to_a_fraction_of_a_percent():
    """A disc of radius 0.4 in 96 triangles, at 512: within the polygon's area."""
    angles = np.linspace(0, 2 * np.pi, 97)
    ring = 0.5 + 0.4 * np.column_stack([np.cos(angles), np.sin(angles)])
    fan = np.array([[(0.5, 0.5), ring[k], ring[k + 1]] for k in range(96)])
    owner, _ = texel_triangles(fan, 512)
    polygon = 0.5 * 96 * 0.4**2 * np.sin(2 * np.pi / 96) * 512**2
    assert abs(np.count_nonzero(owner >= 0) / polygon - 1) < 2e-3


def test_corner_values_interpolate_linearly_to_the_texel_centres():
    n, height, width = 3, 30, 20
    uv = checker(n)
    linear = lambda u, v: 2.0 + 3.0 * u - 5.0 * v  # noqa: E731 - exact for barycentrics
    values = np.stack([linear(uv[..., 0], uv[..., 1]), -linear(uv[..., 0], uv[..., 1])], -1)
    image, coverage = rasterise(uv, values, (height, width), corners=True)
    u, v = centres(height, width)
    assert coverage.all() and image.shape == (height, width, 2)
    np.testing.assert_allclose(image[..., 0], linear(u, v), atol=1e-5)
    np.testing.assert_allclose(image[..., 1], -linear(u, v), atol=1e-5)
    owner, barycentric = texel_triangles(uv, (height, width))
    np.testing.assert_allclose(barycentric.sum(-1), 1, atol=1e-6)
    assert (barycentric >= -1e-6).all()


def test_padding_gives_only_near_texels_the_nearest_value():
    rng = np.random.default_rng(3)
    coverage = np.zeros((20, 24), bool)
    coverage[6:12, 5:15] = True
    image = np.where(coverage, rng.uniform(1, 2, coverage.shape), 0.0)
    padded = pad_seams(image, coverage, 3)
    rows, cols = np.mgrid[0:20, 0:24]
    near_r, near_c = np.clip(rows, 6, 11), np.clip(cols, 5, 14)  # the rectangle's nearest
    distance = np.hypot(rows - near_r, cols - near_c)
    expected = np.where(distance <= 3, image[near_r, near_c], 0.0)
    np.testing.assert_array_equal(padded, expected)
    assert np.count_nonzero(padded) == np.count_nonzero(distance <= 3)


def test_drawn_values_are_padded_across_the_gap_between_islands():
    """Two islands a few texels apart: each gap texel takes the nearer island's value."""
    left = np.array([[(0.0, 0.0), (0.25, 0.0), (0.25, 1.0)], [(0.0, 0.0), (0.25, 1.0), (0.0, 1.0)]])
    right = left + (0.5, 0.0)
    image, coverage = rasterise(np.concatenate([left, right]), np.array([1.0, 1, 2, 2]),
                                (8, 32), pad=4)
    assert coverage[:, :8].all() and coverage[:, 16:24].all() and not coverage[:, 8:16].any()
    np.testing.assert_array_equal(image[:, 8:12], 1)
    np.testing.assert_array_equal(image[:, 12:16], 2)
    np.testing.assert_array_equal(image[:, 24:28], 2)
    np.testing.assert_array_equal(image[:, 28:], 0)


def test_a_tile_draws_only_its_own_uvs():
    uv = np.concatenate([checker(2), checker(2, origin=(1.0, 1.0))])  # tiles 1001 and 1012
    values = np.repeat([1.0, 2.0], 8)
    for tile, value in ((1001, 1.0), (1012, 2.0)):
        image, coverage = rasterise(uv, values, 8, tile)
        assert coverage.all() and (image == value).all()
    image, coverage = rasterise(uv, values, 8, 1002)
    assert not coverage.any() and not image.any()


def test_overlapping_uvs_are_named_and_the_lowest_triangle_keeps_the_texel():
    square = checker(1)  # triangles 0 and 1
    small = np.array([[(0.6, 0.1), (0.9, 0.1), (0.9, 0.4)]])  # inside triangle 0
    raster = UVRaster(np.concatenate([square, small]), 32)
    assert raster.overlapping.tolist() == [0, 2]
    assert not (raster.triangle == 2).any()


def test_degenerate_and_non_finite_triangles_cover_nothing():
    uv = np.array([[(0.1, 0.1), (0.5, 0.5), (0.9, 0.9)],  # collinear
                   [(0.1, 0.1), (np.nan, 0.5), (0.9, 0.1)]])
    owner, _ = texel_triangles(uv, 32)
    assert (owner == -1).all()


@pytest.mark.parametrize("call, message", [
    (lambda: texel_triangles(checker(1), 8, tile=1000), "tile 1000"),
    (lambda: texel_triangles(checker(1), 0), "size 0: expected a texel count 1 to 16384"),
    (lambda: texel_triangles(checker(1), (8, 20000)), "size (8, 20000)"),
    (lambda: texel_triangles(np.zeros((2, 3)), 8), "Fx3x2"),
    (lambda: rasterise(checker(1), np.zeros(3), 8), "(F,) or (F, C)"),
    (lambda: rasterise(checker(1), np.zeros(2), 8, corners=True), "(F, 3) or (F, 3, C)"),
    (lambda: pad_seams(np.zeros((4, 4)), np.zeros((4, 5), bool), 2), "coverage"),
])
def test_bad_arguments_are_input_errors(call, message):
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        call()
