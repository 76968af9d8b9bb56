"""A head's frames: linear blendshapes from sparse deltas, and each frame's surface."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.errors import InputError
from facerig.heads import Head, Shapes, deform, load_head, surface


def quad_head() -> Head:
    """A unit square of two triangles, its UVs split at a seam down one edge (vertex 1 has
    two render vertices), with two shapes."""
    positions = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    faces = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    return Head(
        positions=positions, faces=faces,
        vertex_source=np.array([0, 1, 2, 3], np.int32),
        uv=positions[:, :2].copy(), face_material=np.zeros(2, np.int32),
        materials=("skin",),
        shapes=Shapes(("up", "out"),
                      (np.array([2], np.int32), np.array([0, 3], np.int32)),
                      (np.array([[0, 0, 0.5]], np.float32),
                       np.array([[-0.25, 0, 0], [-0.25, 0, 0]], np.float32))),
        source="quad")


def test_weights_zero_give_the_neutral_exactly():
    head = quad_head()
    assert np.array_equal(deform(head, np.zeros(2)), head.positions)


def test_deformation_is_the_weighted_sum_of_the_deltas():
    head = quad_head()
    weights = np.array([0.5, -2.0], np.float32)
    dense = head.shapes.dense(len(head.positions))
    expected = head.positions + np.tensordot(weights, dense, axes=1)
    np.testing.assert_allclose(deform(head, weights), expected, rtol=1e-6)


def test_a_weight_for_each_shape_and_finite():
    head = quad_head()
    with pytest.raises(InputError, match="3 weights for 2 shapes"):
        deform(head, np.zeros(3))
    with pytest.raises(InputError, match="not finite"):
        deform(head, np.array([np.nan, 0]))


def test_the_surface_follows_the_frame():
    head = quad_head()
    flat = surface(head)
    np.testing.assert_allclose(flat.normals, [[0, 0, 1]] * 4, atol=1e-6)
    raised = surface(head, deform(head, np.array([1.0, 0.0])))
    assert raised.positions[:, 2].max() == pytest.approx(0.5)
    assert np.abs(raised.normals - flat.normals).max() > 0.1
    np.testing.assert_allclose(np.linalg.norm(raised.tangents[:, :3], axis=1), 1, atol=1e-5)
    assert np.abs((raised.tangents[:, :3] * raised.normals).sum(axis=1)).max() < 1e-5


def test_the_bundled_head_reads_without_shapes():
    head = load_head()
    assert len(head.shapes) == 0 and len(head.faces) > 10_000
    assert head.uv.shape == (len(head.vertex_source), 2)
    assert head.vertex_source.max() == len(head.positions) - 1
