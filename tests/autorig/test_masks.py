"""Region masks drawn into UV space, and mask overlap."""

from __future__ import annotations

import numpy as np
import pytest
from support.planes import plane_head, squeeze

from facerig.autorig.masks import corner_values, draw_mask, face_raster, mask_iou
from facerig.autorig.regions import face_strain, find_regions


def test_a_strip_region_is_drawn_on_the_strips_texels():
    strain = face_strain(plane_head({"squeeze_L": squeeze(0.6, 0.7, 0.8)}))
    (region,) = find_regions(strain)
    image = draw_mask(strain, face_raster(strain, 80), region.mask)
    u = (np.arange(80) + 0.5) / 80
    inside = (u > 0.6 + 1 / 40) & (u < 0.7 - 1 / 40)  # a grid cell in from the strip's edges
    outside = (u < 0.6 - 1 / 40) | (u > 0.7 + 1 / 40)
    assert image.shape == (80, 80)
    np.testing.assert_array_equal(image[:, inside], 1.0)
    np.testing.assert_array_equal(image[:, outside], 0.0)


def test_corner_values_average_the_triangles_around_each_vertex():
    strain = face_strain(plane_head({"s": squeeze(0.2, 0.3, 0.8)}))
    faces = strain.plan.faces
    np.testing.assert_allclose(corner_values(strain, np.full(len(faces), 0.25)), 0.25)
    values = np.zeros(len(faces))
    values[0] = 1.0  # the corner triangle (0, 1, 42) of the grid
    corners = corner_values(strain, values)
    # vertex 0 has two triangles of equal area round it, one of them the lit one
    assert corners[0, 0] == pytest.approx(0.5)


def test_mask_iou_cuts_each_mask_at_half_its_maximum():
    a = np.array([1.0, 0.6, 0.4, 0.0])
    b = np.array([0.0, 2.0, 2.0, 0.4])
    assert mask_iou(a, b) == pytest.approx(1 / 3)  # {0, 1} and {1, 2}
    assert mask_iou(a, a) == 1.0
    assert mask_iou(np.zeros(3), np.zeros(3)) == 0.0
