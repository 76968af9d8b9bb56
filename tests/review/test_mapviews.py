"""Pictures of flat maps (facerig.review.mapviews): the raking light's direction by hand,
Lambert shading with its ambient floor and clip, the heat map's black-red-yellow-white
ramp, and a normal map's encoded colours."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.review.mapviews import diffuse, encoded_rgb, heatmap, raking_light


@pytest.mark.parametrize("azimuth, elevation, expected", [
    (0, 0, (1, 0, 0)), (90, 0, (0, 1, 0)), (180, 0, (-1, 0, 0)), (0, 90, (0, 0, 1)),
    (45, 45, (0.5, 0.5, np.sqrt(0.5))),
])
def test_raking_light_by_hand(azimuth, elevation, expected):
    light = raking_light(azimuth, elevation)
    assert light.dtype == np.float32
    np.testing.assert_allclose(light, expected, atol=1e-6)


@settings(max_examples=30, deadline=None)
@given(azimuth=st.floats(-720, 720), elevation=st.floats(-90, 90))
def test_raking_light_is_unit_length(azimuth, elevation):
    assert np.linalg.norm(raking_light(azimuth, elevation)) == pytest.approx(1, abs=1e-6)


def test_the_default_light_rakes_from_the_upper_left_low():
    x, y, z = raking_light()
    assert x < 0 < y and x == pytest.approx(-y) and z == pytest.approx(np.sin(np.radians(25)))


def test_diffuse_is_ambient_plus_albedo_times_the_clipped_cosine():
    up = np.array([0, 0, 1], np.float32)
    normals = np.array([[[0, 0, 1], [0, 0, -1], [np.sqrt(0.5), 0, np.sqrt(0.5)]]], np.float32)
    shade = diffuse(normals, up)
    assert shade.shape == (1, 3) and shade.dtype == np.float32
    np.testing.assert_allclose(shade[0], [0.04 + 0.85, 0.04, 0.04 + 0.85 * np.sqrt(0.5)],
                               atol=1e-6)
    # bright enough to clip at 1
    np.testing.assert_allclose(diffuse(normals[:, :1], up, albedo=2.0), [[1.0]])
    np.testing.assert_allclose(diffuse(normals[:, 1:2], up, ambient=0.2), [[0.2]])


def test_diffuse_defaults_to_the_raking_light():
    normals = np.broadcast_to(raking_light(), (2, 2, 3))
    np.testing.assert_allclose(diffuse(normals), 0.89, atol=1e-6)


@pytest.mark.parametrize("error, colour", [
    (0.0, (0, 0, 0)), (1.0, (1, 0, 0)), (2.0, (1, 1, 0)), (3.0, (1, 1, 1)),
    (1.5, (1, 0.5, 0)), (9.0, (1, 1, 1)), (-1.0, (0, 0, 0)),
])
def test_heatmap_ramp_by_hand(error, colour):
    # limit 3: a third of it is full red, two thirds yellow, the limit and past it white
    np.testing.assert_allclose(heatmap(np.array([[error]]), 3.0)[0, 0], colour, atol=1e-6)


def test_heatmap_keeps_the_shape_and_is_monotone():
    error = np.linspace(0, 5, 200).reshape(10, 20)
    image = heatmap(error, 4.0)
    assert image.shape == (10, 20, 3)
    flat = image.reshape(-1, 3)
    assert (np.diff(flat, axis=0) >= 0).all()


def test_encoded_rgb_is_the_lilac_picture_clipped_to_0_1():
    normals = np.array([[[0, 0, 1], [1, 0, 0], [0, -1, 0], [0, 0, 3]]], np.float32)
    np.testing.assert_allclose(encoded_rgb(normals)[0],
                               [[0.5, 0.5, 1], [1, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 1]])
