"""The paper's test maps: checked against geometry derived here, independently."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from facerig.paper.compare import angular_error
from facerig.errors import InputError
from facerig.paper.testmaps import TestGeometry, make_test_maps, uv_grid

SIZE = 128
G = TestGeometry()


@pytest.fixture(scope="module")
def maps():
    return make_test_maps(SIZE)


def bowl(u, v):
    """The indentation, re-derived: h = -D (1 - r^2/R^2)^2, and its normal."""
    r2 = (u - 0.5) ** 2 + (v - 0.5) ** 2
    k = np.clip(1 - r2 / G.bowl_radius**2, 0, None)
    h = -G.bowl_depth * k**2
    dh_dr2 = 2 * G.bowl_depth * k / G.bowl_radius**2  # d h / d (r^2)
    h_u, h_v = dh_dr2 * 2 * (u - 0.5), dh_dr2 * 2 * (v - 0.5)
    n = np.stack([-h_u, -h_v, np.ones_like(u)], -1)
    return h, n / np.linalg.norm(n, axis=-1, keepdims=True)


def cross_height(u, v):
    x, y = np.abs(u - 0.5), np.abs(v - 0.5)
    w, length = G.arm_half_width, G.arm_half_length
    d = np.maximum(np.minimum(w - y, length - x), np.minimum(w - x, length - y))
    t = np.clip(d / G.bevel_width, 0, 1)
    return G.cross_height * (3 * t**2 - 2 * t**3)


def test_maps_are_unit_float32_facing_out(maps):
    for n in (maps.base, maps.cross, maps.truth, maps.undesired):
        assert n.dtype == np.float32 and n.shape == (SIZE, SIZE, 3)
        np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1, atol=1e-6)
        assert (n[..., 2] > 0).all()


def test_base_is_the_indentation_normal(maps):
    u, v = uv_grid(SIZE)
    _, expected = bowl(u, v)
    assert angular_error(maps.base, expected).max() < 1e-3


def test_uv_grid_v_points_to_row_zero():
    u, v = uv_grid(4)
    assert u[0, 0] == pytest.approx(0.125) and v[0, 0] == pytest.approx(0.875)
    assert v[-1, 0] < v[0, 0] and u[0, -1] > u[0, 0]


def test_indentation_tilts_towards_its_centre(maps):
    # the left rim of a concave bowl faces right (+X), the top rim faces down (-Y)
    row, col = SIZE // 2, int(SIZE * (0.5 - G.bowl_radius / 2))
    assert maps.base[row, col, 0] > 0.2
    assert maps.base[int(SIZE * (0.5 - G.bowl_radius / 2)), SIZE // 2, 1] < -0.2


def test_truth_outside_the_cross_is_the_base(maps):
    outside = ~maps.cross_region
    assert angular_error(maps.truth[outside], maps.base[outside]).max() < 1e-3


def test_truth_on_the_plateau_follows_the_base(maps):
    # a surface offset by a constant distance along its normal keeps its normals
    u, v = uv_grid(SIZE)
    plateau = cross_height(u, v) >= G.cross_height * (1 - 1e-9)
    assert plateau.sum() > 100
    assert angular_error(maps.truth[plateau], maps.base[plateau]).max() < 1e-2


def test_truth_beyond_the_indentation_is_the_cross(maps):
    u, v = uv_grid(SIZE)
    flat = ((u - 0.5) ** 2 + (v - 0.5) ** 2 > G.bowl_radius**2 * 1.01) & maps.cross_region
    assert flat.sum() > 50
    assert angular_error(maps.truth[flat], maps.cross[flat]).max() < 1e-3


def test_truth_matches_a_triangulated_displaced_surface(maps):
    """Build the displaced surface as a fine trimesh around bevel texels on the bowl's slope."""
    u, v = uv_grid(SIZE)
    h, n = bowl(u, v)
    slope = np.linalg.norm(n[..., :2], axis=-1)
    bevel = maps.cross_region & (maps.cross[..., 2] < 0.9) & (slope > 0.2)
    rows, cols = np.nonzero(bevel)
    picks = np.linspace(0, rows.size - 1, 12).astype(int)
    step = 1e-4
    for row, col in zip(rows[picks], cols[picks]):
        offsets = np.arange(-2, 3) * step
        gu, gv = np.meshgrid(u[row, col] + offsets, v[row, col] + offsets)
        gh, gn = bowl(gu, gv)
        points = np.stack([gu, gv, gh], -1) + cross_height(gu, gv)[..., None] * gn
        vertices = points.reshape(-1, 3)
        index = np.arange(25).reshape(5, 5)
        a, b, c, d = index[:-1, :-1], index[:-1, 1:], index[1:, :-1], index[1:, 1:]
        faces = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3),
                                np.stack([a, d, c], -1).reshape(-1, 3)])
        mesh = trimesh.Trimesh(vertices, faces, process=False)
        normal = mesh.vertex_normals[12]
        normal = normal if normal[2] > 0 else -normal
        assert angular_error(maps.truth[row, col], normal) < 0.05


def test_undesired_keeps_the_cross_unaffected(maps):
    region = maps.cross_region
    np.testing.assert_array_equal(maps.undesired[region], maps.cross[region])
    np.testing.assert_array_equal(maps.undesired[~region], maps.base[~region])


@pytest.mark.parametrize("size", [8, 15, 64.0, "64"])
def test_bad_sizes_are_refused(size):
    with pytest.raises(InputError, match="size"):
        make_test_maps(size)


def test_a_test_map_past_the_size_limit_is_refused_before_any_work():
    with pytest.raises(InputError, match="from 16 to 4096 .*got 100000"):
        make_test_maps(100000)
