"""MikkTSpace-style tangents: in the surface, along dP/du, split where UVs mirror."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from facerig.heads.surface import tangent_mesh, vertex_normals


def grid(n: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """An n x n grid of quads in the plane z = 0, two counter-clockwise triangles each."""
    x, y = np.meshgrid(np.arange(n + 1, dtype=float), np.arange(n + 1, dtype=float))
    positions = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    i = np.arange(n)
    corner = (i[None, :] + (n + 1) * i[:, None]).ravel()
    faces = np.concatenate([
        np.column_stack([corner, corner + 1, corner + n + 2]),
        np.column_stack([corner, corner + n + 2, corner + n + 1]),
    ])
    return positions, faces


@settings(max_examples=40, deadline=None)
@given(angle=st.floats(0, 2 * np.pi), scale=st.floats(0.2, 5), mirror=st.booleans(),
       shear=st.floats(-0.5, 0.5))
def test_a_planar_grid_gets_the_tangent_its_uv_map_implies(angle, scale, mirror, shear):
    positions, faces = grid()
    c, s = np.cos(angle), np.sin(angle)
    matrix = scale * np.array([[c, -s], [s, c]]) @ np.array([[1, shear], [0, 1]])
    if mirror:
        matrix = matrix @ np.diag([-1.0, 1.0])
    uv = positions[:, :2] @ matrix.T
    mesh = tangent_mesh(positions, faces, uv)
    # dP/du is the first column of the inverse map, made unit; w is the UV orientation
    dp_du = np.linalg.inv(matrix)[:, 0]
    expected = np.array([*dp_du / np.linalg.norm(dp_du), 0.0])
    np.testing.assert_allclose(mesh.tangents[:, :3], np.broadcast_to(expected, (len(mesh.uv), 3)),
                               atol=1e-5)
    assert np.all(mesh.tangents[:, 3] == (-1.0 if mirror else 1.0))
    assert len(mesh.positions) == len(positions)  # nothing to split


def test_mirrored_halves_split_the_vertices_on_their_seam():
    positions, faces = grid(2)  # x = 0, 1, 2: the seam is the column x = 1
    uv = np.column_stack([np.abs(positions[:, 0] - 1), positions[:, 1]])
    mesh = tangent_mesh(positions, faces, uv)
    assert len(mesh.positions) == len(positions) + 3  # the seam's 3 vertices, twice
    for face, original in zip(mesh.faces, faces):
        np.testing.assert_array_equal(mesh.positions[face], positions[original])
        left = positions[original][:, 0].mean() < 1
        # the left half runs u towards -x (mirrored), the right half towards +x
        np.testing.assert_allclose(mesh.tangents[face, :3], [[-1 if left else 1, 0, 0]] * 3,
                                   atol=1e-6)
        assert np.all(mesh.tangents[face, 3] == (-1 if left else 1))


def test_tangents_lie_in_the_surface_of_a_curved_mesh():
    import trimesh

    sphere = trimesh.creation.uv_sphere(count=(16, 16))
    uv = np.column_stack([np.arctan2(sphere.vertices[:, 1], sphere.vertices[:, 0]) / (2 * np.pi),
                          sphere.vertices[:, 2]])
    mesh = tangent_mesh(sphere.vertices, sphere.faces, uv)
    np.testing.assert_allclose(np.linalg.norm(mesh.tangents[:, :3], axis=1), 1, atol=1e-5)
    assert np.abs((mesh.tangents[:, :3] * mesh.normals).sum(axis=1)).max() < 1e-5


def test_smooth_normals_ignore_uv_splits():
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=2)
    count = len(sphere.vertices)
    faces = sphere.faces.copy()
    # faces on the -x side use copies of their vertices, as a loader splits them at a seam
    far = sphere.vertices[faces].mean(axis=1)[:, 0] < 0
    faces[far] += count
    doubled = np.concatenate([sphere.vertices, sphere.vertices])
    normals = vertex_normals(doubled, faces)
    whole = vertex_normals(sphere.vertices, sphere.faces)
    used = np.unique(faces)
    np.testing.assert_allclose(normals[used], whole[used % count], atol=1e-6)
    # and on a sphere the smooth normal is the radius
    np.testing.assert_allclose(whole, sphere.vertices / np.linalg.norm(sphere.vertices, axis=1,
                                                                       keepdims=True), atol=0.02)
