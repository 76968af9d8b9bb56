"""Surface strain per triangle: exact for the analytic cases, zero for rigid motions,
independent of the triangulation and of the UV map, degenerate triangles skipped and
counted; and on the ICT-FaceKit head, where each shape folds the skin."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support.grids import grid

from facerig.errors import InputError
from facerig.heads.strain import StrainPlan, triangle_strain


def planar(matrix: np.ndarray, uv_map: np.ndarray | None = None, flip: bool = False,
           offset: np.ndarray | None = None):
    """The strain of the grid taken by ``x -> matrix @ x + offset`` (3x3), UVs
    ``uv_map @ (x, y)`` (the identity when None)."""
    positions, faces = grid(flip=flip)
    uv = positions[:, :2] @ (np.eye(2) if uv_map is None else uv_map).T
    moved = positions @ np.asarray(matrix, float).T + (0 if offset is None else offset)
    return triangle_strain(positions, moved, faces, uv[faces])


def rotation(quaternion: np.ndarray) -> np.ndarray:
    w, x, y, z = quaternion / np.linalg.norm(quaternion)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


quaternions = st.lists(st.floats(-1, 1), min_size=4, max_size=4).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 0.1)


def test_a_plane_stretched_20_percent_along_u():
    strain = planar(np.diag([1.2, 1.0, 1.0]))
    np.testing.assert_allclose(strain.stretch, np.log(1.2), atol=1e-12)
    np.testing.assert_allclose(strain.compression, 0, atol=1e-12)
    # the least stretched direction, the one folds would run across, is v
    np.testing.assert_allclose(strain.direction, np.broadcast_to([0, 1], strain.direction.shape),
                               atol=1e-9)
    assert strain.valid.all() and not strain.flipped.any() and strain.degenerate == 0


@pytest.mark.parametrize("scale", [0.5, 0.9, 1.0, 1.7])
def test_a_uniform_scale_gives_ln_s(scale):
    strain = planar(np.eye(3) * scale, offset=np.array([3.0, -1.0, 2.0]))
    np.testing.assert_allclose(strain.compression, max(0.0, -np.log(scale)), atol=1e-12)
    np.testing.assert_allclose(strain.stretch, max(0.0, np.log(scale)), atol=1e-12)


def test_a_shear_gives_the_eigenvalues_computed_by_hand():
    """x' = x + y / 2: C = [[1, 1/2], [1/2, 5/4]], eigenvalues (9/4 +- sqrt(17)/2) / 2,
    so s1 = (1/2 + sqrt(17/4)) / 2 = 1.2807764 and s2 = 1 / s1 (a shear keeps area)."""
    strain = planar(np.array([[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]))
    s1 = (0.5 + np.sqrt(17 / 4)) / 2
    assert abs(s1 - 1.2807764064) < 1e-9
    np.testing.assert_allclose(strain.stretch, np.log(s1), atol=1e-9)
    np.testing.assert_allclose(strain.compression, np.log(s1), atol=1e-9)
    # (C - l2 I) v = 0 from C's first row: v = (1/2, l2 - 1), made unit with u > 0
    l2 = 1 / s1**2
    expected = np.array([0.5, l2 - 1]) / np.hypot(0.5, l2 - 1)
    np.testing.assert_allclose(strain.direction, np.broadcast_to(expected, strain.direction.shape),
                               atol=1e-9)


@settings(max_examples=50, deadline=None)
@given(quaternion=quaternions, offset=st.lists(st.floats(-100, 100), min_size=3, max_size=3),
       seed=st.integers(0, 2**32 - 1))
def test_a_rigid_motion_gives_no_strain(quaternion, offset, seed):
    """Any rotation and translation of a bumpy mesh (not a plane) with any UVs."""
    positions, faces = grid(4)
    rng = np.random.default_rng(seed)
    positions[:, 2] = rng.uniform(-0.5, 0.5, len(positions))
    uv = positions[:, :2] / 4 + rng.uniform(-0.02, 0.02, (len(positions), 2))
    moved = positions @ rotation(quaternion).T + np.array(offset)
    strain = triangle_strain(positions, moved, faces, uv[faces])
    assert np.abs(strain.compression).max() < 1e-6 and np.abs(strain.stretch).max() < 1e-6
    assert strain.valid.all() and not strain.flipped.any()


matrices = st.lists(st.floats(-2, 2), min_size=9, max_size=9).map(
    lambda m: np.array(m).reshape(3, 3)).filter(
    lambda m: np.linalg.svd(m[:, :2], compute_uv=False)[1] > 0.2)
uv_maps = st.lists(st.floats(-2, 2), min_size=4, max_size=4).map(
    lambda m: np.array(m).reshape(2, 2)).filter(lambda m: abs(np.linalg.det(m)) > 0.2)


@settings(max_examples=60, deadline=None)
@given(matrix=matrices, uv_map=uv_maps)
def test_an_affine_map_gives_its_singular_values_on_either_triangulation(matrix, uv_map):
    """The plane z = 0 under x -> A x: F is A's first two columns, whose singular values
    (numpy's SVD, not the code under test) are the principal stretches, on every
    triangle, whichever diagonal splits the quads and whatever the UV map."""
    s1, s2 = np.linalg.svd(matrix[:, :2], compute_uv=False)
    for flip in (False, True):
        strain = planar(matrix, uv_map, flip=flip)
        np.testing.assert_allclose(strain.stretch, max(0.0, np.log(s1)), atol=1e-9)
        np.testing.assert_allclose(strain.compression, max(0.0, -np.log(s2)), atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(matrix=matrices, uv_map=uv_maps)
def test_the_direction_runs_across_the_fold_lines_in_uv(matrix, uv_map):
    """In the rest plane the compression direction is the right singular vector of s2,
    perpendicular to the stretch direction's (s1); folds run along the stretch
    direction, and in UV the direction is perpendicular to the fold lines' image."""
    _, (s1, s2), (stretch_axis, squeeze_axis) = np.linalg.svd(matrix[:, :2])
    if s1 - s2 < 1e-3 * s1:
        return  # isotropic: every direction is principal
    strain = planar(matrix, uv_map)
    rest = strain.direction @ uv_map  # back in the rest plane: M^T d, d being M^-T a
    rest /= np.linalg.norm(rest, axis=1, keepdims=True)
    np.testing.assert_allclose(rest @ stretch_axis, 0, atol=1e-9)  # perpendicular to stretch
    fold_line = uv_map @ stretch_axis  # a fold line's direction, seen in the texture
    across = np.linalg.inv(uv_map).T @ squeeze_axis  # the gradient of a fold's height
    across /= np.linalg.norm(across)
    np.testing.assert_allclose(strain.direction @ fold_line, 0, atol=1e-9)
    np.testing.assert_allclose(np.abs(strain.direction @ across), 1, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(strain.direction, axis=1), 1, atol=1e-12)
    u, v = strain.direction.T
    assert ((u > 1e-12) | ((np.abs(u) <= 1e-12) & (v > 0))).all()  # the sign: u > 0, else v > 0


def test_degenerate_triangles_are_skipped_and_counted_not_nan():
    positions, faces = grid(2)
    uv = positions[:, :2] / 2
    neutral = positions.copy()
    neutral[1] = (0.5, 0.5 + 1e-13, 0)  # triangle (0, 1, 4) a sliver along its edge 0-4
    sliver = triangle_strain(neutral, neutral * 1.5, faces, uv[faces])
    assert np.flatnonzero(~sliver.valid).tolist() == [faces.tolist().index([0, 1, 4])]
    collapsed = positions.copy()
    collapsed[[1, 2]] = collapsed[0]  # the first row of triangles loses its area
    strain = triangle_strain(positions, collapsed, faces, uv[faces])
    for s in (sliver, strain):
        assert np.isfinite(s.compression).all() and np.isfinite(s.stretch).all()
        assert np.isfinite(s.direction).all()
        assert (s.compression[~s.valid] == 0).all() and (s.direction[~s.valid] == 0).all()
    assert strain.degenerate == np.count_nonzero(np.isin(faces, [0, 1, 2]).sum(1) >= 2) == 2
    assert triangle_strain(positions, np.full_like(positions, np.nan), faces,
                           uv[faces]).degenerate == len(faces)


def test_a_triangle_without_uv_area_is_degenerate():
    positions, faces = grid(2)
    uv = positions[:, :2] / 2
    uv[4] = uv[0]  # the triangles around the centre that share corner 0 lose UV area
    strain = triangle_strain(positions, positions * 2, faces, uv[faces])
    lost = (faces == 0).any(1) & (faces == 4).any(1)
    assert np.array_equal(~strain.valid, lost)
    np.testing.assert_allclose(strain.stretch[~lost], np.log(2), atol=1e-12)


def test_a_triangle_turned_over_is_flagged():
    positions, faces = grid(2)
    moved = positions.copy()
    moved[4] = (2.2, 2.2, 0.0)  # the centre pushed past the far corner
    strain = triangle_strain(positions, moved, faces, (positions[:, :2] / 2)[faces])
    corners = moved[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    assert strain.flipped.any()
    np.testing.assert_array_equal(strain.flipped, strain.valid & (normals[:, 2] < 0))


@pytest.mark.parametrize("faces, uv, deformed, message", [
    (np.zeros((2, 4), int), np.zeros((2, 3, 2)), None, "Fx3 triangles"),
    (np.zeros((2, 3), int), np.zeros((3, 3, 2)), None, "2x3x2 corner UVs"),
    (np.full((1, 3), 9), np.zeros((1, 3, 2)), None, "outside 0..3"),
    (np.array([[0, 1, 2]]), np.zeros((1, 3, 2)), np.zeros((3, 3)), "for a mesh of"),
])
def test_bad_input_is_an_input_error(faces, uv, deformed, message):
    positions = np.eye(4, 3)
    with pytest.raises(InputError, match=message):
        StrainPlan(positions, faces, uv)(positions if deformed is None else deformed)


# The ICT-FaceKit head: centimetres, +Y up, facing +Z, the character's left at +X.

#: Each region of the left half of the face as a box, in cm, about landmarks found on the
#: mesh (the left eye's opening and the mouth's, holes in the face's surface): x and y
#: ranges of a triangle's centroid in the neutral, in front of z = 5.
REGIONS = {
    "forehead": lambda eye, mouth: ((eye.inner - 1.0, eye.outer + 0.5),
                                    (eye.top + 2.75, eye.top + 5.75)),
    "nasolabial": lambda eye, mouth: ((mouth.corner - 0.3, mouth.corner + 1.5),
                                      (mouth.middle - 0.25, mouth.middle + 2.35)),
    "crows_feet": lambda eye, mouth: ((eye.outer + 0.35, eye.outer + 2.05),
                                      (eye.middle - 1.0, eye.middle + 1.0)),
    "lower_lid": lambda eye, mouth: ((eye.inner + 0.15, eye.outer - 0.05),
                                     (eye.bottom - 1.2, eye.bottom - 0.1)),
}
#: Where each shape folds the skin: those regions must compress more than the others.
FOLDS = {"browInnerUp_L": ("forehead",), "browOuterUp_L": ("forehead",),
         "mouthSmile_L": ("nasolabial",), "cheekSquint_L": ("crows_feet", "lower_lid"),
         "eyeSquint_L": ("lower_lid",)}


class Opening:
    """The extent of a hole in the face's surface: ``inner``/``outer`` (or ``corner``)
    x, ``bottom``/``top``/``middle`` y."""

    def __init__(self, points: np.ndarray):
        (self.inner, self.bottom) = points[:, :2].min(axis=0)
        (self.outer, self.top) = points[:, :2].max(axis=0)
        self.corner, self.middle = self.outer, points[:, 1].mean()


def openings(head) -> tuple[Opening, Opening]:
    """The left eye's and the mouth's openings: the loops of the face material's boundary
    edges (edges one face triangle uses) centred at x > 0, y > 0 and at x = 0, y < 0."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    faces = head.vertex_source[head.faces[head.face_material == head.materials.index("M_Face")]]
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    boundary = unique[count == 1]
    n = len(head.positions)
    graph = coo_matrix((np.ones(len(boundary)), (boundary[:, 0], boundary[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    loops = [head.positions[np.unique(boundary[label[boundary[:, 0]] == k])]
             for k in np.unique(label[boundary[:, 0]])]
    holes = [p for p in loops if len(p) < 100]  # not the face's outer edge
    eye = next(p for p in holes if p[:, 0].mean() > 1 and p[:, 1].mean() > 0)
    mouth = next(p for p in holes if abs(p[:, 0].mean()) < 0.1 and p[:, 1].mean() < 0)
    return Opening(eye), Opening(mouth)


@pytest.fixture(scope="module")
def ict_face(ict_head):
    """The face material's strain plan on the ICT head and each region's triangles."""
    from facerig.heads.strainmaps import HeadStrainMaps

    maps = HeadStrainMaps(ict_head, 64)
    eye, mouth = openings(ict_head)
    centroid = ict_head.positions[maps.plan.faces].mean(axis=1)
    regions = {}
    for name, box in REGIONS.items():
        (x0, x1), (y0, y1) = box(eye, mouth)
        regions[name] = ((centroid[:, 0] >= x0) & (centroid[:, 0] <= x1) & (centroid[:, 1] >= y0)
                         & (centroid[:, 1] <= y1) & (centroid[:, 2] > 5))
    return maps, regions, eye, mouth


def test_the_landmarks_are_where_the_kit_puts_them(ict_face):
    """The left eye's opening is around its eyeball (M_ScleraLeft at x 1.6-4.6, y 2.1-5.2)
    and the mouth's about 3.4 cm below the nose's tip (y 0.09)."""
    _, regions, eye, mouth = ict_face
    assert 1.6 < eye.inner < eye.outer < 4.6 and 2.1 < eye.bottom < eye.top < 5.2
    assert 1.5 < mouth.corner < 3 and -4 < mouth.middle < -3
    assert all(20 < np.count_nonzero(r) < 1000 for r in regions.values())


@pytest.mark.parametrize("shape", sorted(FOLDS))
def test_each_shape_compresses_the_skin_where_it_folds(ict_face, shape):
    maps, regions, _, _ = ict_face
    strain = maps.strain(shape)
    area = maps.plan.area
    mean = {name: np.average(strain.compression[r], weights=area[r]) for name, r in regions.items()}
    folds = FOLDS[shape]
    others = max(v for name, v in mean.items() if name not in folds)
    assert min(mean[name] for name in folds) > 1.15 * others, mean
    twin = maps.strain(shape[:-2] + "_R")  # the right side's shape leaves the left side be
    assert max(np.average(twin.compression[r], weights=area[r]) for r in regions.values()) < 0.01


@pytest.mark.parametrize("shape", ["browInnerUp_L", "browOuterUp_L"])
def test_raised_brows_compress_the_forehead_vertically(ict_face, shape):
    """In UV a vertical compression lies along the gradient of the height y (the folds
    run across the brow, along the level lines of y): measured per triangle, weighted
    by area times compression."""
    maps, regions, _, _ = ict_face
    uv = maps.uv_faces.astype(float)
    height = maps.head.positions[maps.plan.faces][..., 1].astype(float)
    edges = np.stack([uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]], axis=1)
    rises = np.stack([height[:, 1] - height[:, 0], height[:, 2] - height[:, 0]], axis=1)
    up = np.linalg.solve(edges, rises[..., None])[..., 0]  # grad_uv y
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    strain = maps.strain(shape)
    forehead = regions["forehead"]
    weight = (maps.plan.area * strain.compression)[forehead]
    cosine = np.abs(np.einsum("ij,ij->i", strain.direction, up))[forehead]
    assert np.degrees(np.arccos(np.average(cosine, weights=weight))) < 15


def same_strain(kernel, reference, direction_atol: float = 1e-9) -> None:
    np.testing.assert_array_equal(kernel.valid, reference.valid)
    np.testing.assert_array_equal(kernel.flipped, reference.flipped)
    np.testing.assert_allclose(kernel.compression, reference.compression, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(kernel.stretch, reference.stretch, rtol=1e-9, atol=1e-12)
    # where the two stretches nearly tie the direction is ill-conditioned: weight by their gap
    gap = np.abs(kernel.stretch + kernel.compression)
    error = np.abs(kernel.direction - reference.direction).max(axis=1)
    assert (error * np.minimum(gap, 1) <= direction_atol).all()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), crush=st.booleans())
def test_the_kernel_matches_the_numpy_reference(seed, crush):
    rng = np.random.default_rng(seed)
    positions, faces = grid(5)
    positions[:, 2] = rng.uniform(-0.5, 0.5, len(positions))
    uv = positions[:, :2] / 5 + rng.uniform(-0.03, 0.03, (len(positions), 2))
    moved = positions + rng.normal(0, 0.3, positions.shape)
    if crush:  # some triangles degenerate, some turned over
        moved[rng.integers(0, len(positions), 4)] = moved[0]
    plan = StrainPlan(positions, faces, uv[faces])
    same_strain(plan(moved), plan.reference(moved))


def test_the_kernel_matches_the_reference_on_a_frame_of_ict(ict_head):
    from facerig.heads import deform
    from facerig.heads.strain import head_plan

    plan = head_plan(ict_head)
    weights = np.random.default_rng(17).uniform(0, 1, len(ict_head.shapes))
    frame = deform(ict_head, weights)
    kernel = plan(frame)
    assert kernel.flipped.any() and kernel.valid.all()
    same_strain(kernel, plan.reference(frame), direction_atol=1e-6)
