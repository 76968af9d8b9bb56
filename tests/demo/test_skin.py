"""The demo's base skin (facerig.demo.skin): relief and colour the same for a seed and
different for another; the relief in UV units (the same texel-scale detail at every
size), pores pitting it, and tileable across both seams; the colour in sRGB 0..1 with the
lips, hair, pupils and sclera painted where the layout puts them."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.demo.layout import LANDMARKS
from facerig.demo.skin import skin_albedo, skin_height
from facerig.paper.testmaps import uv_grid

SIZE = 256


@pytest.fixture(scope="module")
def albedo():
    u, v = uv_grid(SIZE)
    return u, v, skin_albedo(u, v)


def _at(image, u, v, point):
    """The texel nearest UV ``point``."""
    index = np.unravel_index(np.argmin(np.hypot(u - point[0], v - point[1])), u.shape)
    return image[index]


def test_the_relief_is_fixed_by_its_seed():
    a, b = skin_height(64), skin_height(64)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (64, 64) and np.isfinite(a).all()
    assert not np.allclose(a, skin_height(64, seed=8))


def test_the_relief_is_in_uv_units():
    # drawn in texels, scaled by one texel: twice the size, half the heights
    small, large = skin_height(128), skin_height(256)
    ratio = np.std(small) / np.std(large)
    assert 1.3 < ratio < 3, ratio  # 1 were it not scaled by the texel
    assert np.abs(large).max() < 0.05  # a fraction of the map, not texels


def test_the_relief_tiles_across_both_seams():
    h = skin_height(SIZE)
    inside = np.abs(np.diff(h, axis=1)).mean()
    across_u = np.abs(h[:, 0] - h[:, -1]).mean()
    across_v = np.abs(h[0] - h[-1]).mean()
    assert across_u < 2 * inside and across_v < 2 * np.abs(np.diff(h, axis=0)).mean()


def test_pores_pit_the_relief():
    # the fine detail (relief less its blur) has its long tail downwards: pits, not bumps
    from scipy import ndimage

    h = skin_height(SIZE)
    fine = h - ndimage.gaussian_filter(h, 3, mode="wrap")
    assert np.percentile(fine, 0.5) < -1.3 * np.percentile(fine, 99.5)


def test_the_colour_is_fixed_by_its_seed_and_in_0_1(albedo):
    u, v, image = albedo
    assert image.shape == (SIZE, SIZE, 3)
    assert image.min() >= 0 and image.max() <= 1
    small_u, small_v = uv_grid(64)
    np.testing.assert_array_equal(skin_albedo(small_u, small_v), skin_albedo(small_u, small_v))
    assert not np.allclose(skin_albedo(small_u, small_v), skin_albedo(small_u, small_v, seed=3))


def test_features_are_painted_where_the_layout_puts_them(albedo):
    u, v, image = albedo
    lips = _at(image, u, v, (0.5, 0.456))
    np.testing.assert_allclose(lips, [0.74, 0.40, 0.40], atol=0.02)
    hair = _at(image, u, v, (0.5, 0.97))
    np.testing.assert_allclose(hair, [0.22, 0.15, 0.11], atol=0.02)
    for side in ("L", "R"):
        eye = LANDMARKS[f"eye_{side}"]
        assert _at(image, u, v, eye).max() < 0.15  # the pupil
        sclera = _at(image, u, v, (eye[0] + 0.035, eye[1]))
        assert sclera.min() > 0.7 and np.ptp(sclera) < 0.1  # white, not skin-coloured
    cheek = _at(image, u, v, (0.5, 0.3))  # the chin: skin, red over green over blue
    assert cheek[0] > cheek[1] > cheek[2]
