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


def mirrored_strip(n: int = 6) -> Head:
    """A bent strip of quads across x = 0 whose UVs mirror there (u = |x|, as a face's two
    halves share one half of the texture), one source vertex per grid point, with one
    shape that bulges the middle out of the plane."""
    xs = np.linspace(-1, 1, 2 * n + 1)
    ys = np.linspace(0, 1, 3)
    x, y = np.meshgrid(xs, ys)
    positions = np.column_stack([x.ravel(), y.ravel(), 0.2 * x.ravel() ** 2]).astype(np.float32)
    columns = len(xs)
    quads = [(r * columns + c, r * columns + c + 1, (r + 1) * columns + c + 1,
              (r + 1) * columns + c) for r in range(len(ys) - 1) for c in range(columns - 1)]
    faces = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], np.uint32)
    uv = np.column_stack([np.abs(positions[:, 0]) * 0.5, positions[:, 1]]).astype(np.float32)
    bulge = np.exp(-4 * positions[:, 0] ** 2) * 0.3
    moved = np.flatnonzero(bulge > 1e-6).astype(np.int32)
    delta = np.zeros((len(moved), 3), np.float32)
    delta[:, 2] = bulge[moved]
    return Head(positions, faces, np.arange(len(positions), dtype=np.int32), uv,
                np.zeros(len(faces), np.int32), ("skin",),
                Shapes(("bulge",), (moved,), (delta,)), "strip")


@pytest.mark.parametrize("weight", [0.0, 1.0, -1.5])
def test_tangents_keep_their_sign_across_a_mirrored_seam(weight):
    head = mirrored_strip()
    mesh = surface(head, deform(head, np.array([weight])))
    tangent, sign = mesh.tangents[:, :3], mesh.tangents[:, 3]
    np.testing.assert_allclose(np.linalg.norm(tangent, axis=1), 1, atol=1e-5)
    assert np.abs((tangent * mesh.normals).sum(axis=1)).max() < 1e-5
    # u grows with x on the right, against it on the left: the tangent follows u and the
    # sign says which half is mirrored; the seam's vertices are split, one of each
    left, right = mesh.positions[:, 0] < -1e-6, mesh.positions[:, 0] > 1e-6
    assert np.all(sign[left] == -1) and np.all(sign[right] == 1)
    assert np.all(tangent[left, 0] < 0) and np.all(tangent[right, 0] > 0)
    seam = np.abs(mesh.positions[:, 0]) < 1e-6
    assert sorted(sign[seam]) == [-1] * 3 + [1] * 3
    # triangle i is still the head's triangle i, over the split vertices
    np.testing.assert_array_equal(mesh.positions[mesh.faces],
                                  deform(head, np.array([weight]))[head.faces])


def test_the_compiled_surface_is_the_numpy_reference():
    head = mirrored_strip()
    vertices = deform(head, np.array([0.7]))
    fast, reference = head.plan(vertices), head.plan.reference(vertices)
    for name in ("positions", "normals", "uv", "tangents"):
        np.testing.assert_allclose(getattr(fast, name), getattr(reference, name), atol=2e-6)
    assert np.array_equal(fast.faces, reference.faces)


def test_vertices_at_one_place_share_a_normal_unless_a_shape_parts_them():
    """Two copies of the quad, the second's vertices at the first's places: pooled in the
    neutral, but not where a shape moves one copy alone (lips that touch)."""
    one = quad_head()
    faces = np.concatenate([one.faces, one.faces + 4])
    positions = np.concatenate([one.positions, one.positions])

    def head(shapes: Shapes) -> Head:
        return Head(positions, faces, np.arange(8, dtype=np.int32),
                    np.concatenate([one.uv, one.uv]), np.zeros(4, np.int32), ("skin",),
                    shapes, "two quads")

    assert head(Shapes.none()).normal_groups.max() == 3
    apart = head(Shapes(("open",), (np.array([6], np.int32),),
                        (np.array([[0, 0, 0.5]], np.float32),)))
    groups = apart.normal_groups
    assert groups[2] != groups[6] and groups[0] == groups[4]


def test_shape_by_shape_is_the_dense_product(monkeypatch):
    """Heads past DENSE_LIMIT add shape by shape: the same vertices."""
    import facerig.heads.head as head_module

    weights = np.array([0.25, -1.5], np.float32)
    dense = deform(quad_head(), weights)
    monkeypatch.setattr(head_module, "DENSE_LIMIT", 0)
    head = quad_head()
    assert head._blend is None
    np.testing.assert_allclose(deform(head, weights), dense, rtol=1e-7)
