"""The demo head's blendshapes: one for each ARKit input the bundled takes and rigs drive,
named as ARKit names them, each moving its own region by a plausible amount and the right
way, Left and Right exact mirrors, sparse, and no triangle turned over at weight 1."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest

from facerig.curves.names import canonical_arkit
from facerig.demo import head, shapes
from facerig.demo.layout import LANDMARKS
from facerig.heads.head import Head, deform, surface

from support.paths import ROOT

MM = 1e-3
#: The shapes the task of the demo face asks for at the least, by ARKit name.
REQUIRED = {
    "browInnerUp", "browDownLeft", "browDownRight", "browOuterUpLeft", "browOuterUpRight",
    "eyeSquintLeft", "eyeSquintRight", "cheekSquintLeft", "cheekSquintRight",
    "eyeBlinkLeft", "eyeBlinkRight", "noseSneerLeft", "noseSneerRight",
    "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "jawOpen", "mouthPucker", "mouthFunnel",
}


@pytest.fixture(scope="module")
def mesh() -> head.HeadMesh:
    return head.head_mesh(192, 160)  # the committed head's resolution


@pytest.fixture(scope="module")
def made(mesh: head.HeadMesh):
    return shapes.head_shapes(mesh)


@pytest.fixture(scope="module")
def demo_head(mesh: head.HeadMesh, made) -> Head:
    n = len(mesh.vertices)
    return Head(mesh.vertices.astype(np.float32), mesh.faces.astype(np.uint32),
                np.arange(n, dtype=np.int32), mesh.uv.astype(np.float32),
                np.zeros(len(mesh.faces), np.int32), ("face",), made, "demo head")


def point(name: str) -> np.ndarray:
    u, v = LANDMARKS[name]
    return head.surface_at(np.array([u]), np.array([v]))[0]


def moved(mesh: head.HeadMesh, made, name: str) -> tuple[np.ndarray, np.ndarray]:
    """The neutral positions of the vertices shape ``name`` moves, and their deltas."""
    s = made.names.index(name)
    return mesh.vertices[made.indices[s]], made.deltas[s].astype(np.float64)


def driven_inputs() -> set[str]:
    """The ARKit inputs the bundled takes move (a sample above 0) or the bundled rigs read."""
    found: set[str] = set()
    for take in sorted((ROOT / "configs" / "performances").glob("*.csv")):
        rows = list(csv.reader(take.open()))
        header, body = rows[0], [r for r in rows[1:] if len(r) == len(rows[0])]
        for column, name in enumerate(header):
            if canonical_arkit(name) and any(float(r[column]) > 0 for r in body):
                found.add(canonical_arkit(name))
    anim = (ROOT / "configs" / "performances" / "demo.anim").read_text()
    found |= {canonical_arkit(n) for n in re.findall(r"^anim (\w+)", anim, re.M)
              if canonical_arkit(n)}
    for rig in sorted((ROOT / "configs").glob("*.yaml")):
        words = set(re.findall(r"[A-Za-z_]\w*", rig.read_text()))
        found |= {canonical_arkit(w) for w in words if canonical_arkit(w)}
    return found


def test_every_driven_arkit_shape_is_there_named_as_arkit_names_it() -> None:
    driven = driven_inputs()
    assert REQUIRED <= driven
    assert set(shapes.SHAPE_NAMES) == driven
    assert all(canonical_arkit(name) == name for name in shapes.SHAPE_NAMES)
    # The bundled take's PascalCase columns reach the shapes by name.
    header = next(csv.reader((ROOT / "configs" / "performances" / "demo.csv").open()))
    assert {canonical_arkit(c) for c in header} >= set(shapes.SHAPE_NAMES)


def test_shapes_are_sparse_float32_and_move_what_they_list(mesh, made) -> None:
    assert made.names == shapes.SHAPE_NAMES
    for name, at, delta in zip(made.names, made.indices, made.deltas):
        assert at.dtype == np.int32 and delta.dtype == np.float32 and delta.shape == (len(at), 3)
        assert np.all(np.diff(at) > 0), name
        assert np.all(delta.any(axis=1)), name  # only the vertices it moves
        assert 0 < len(at) < len(mesh.vertices) / 4, name


def test_weight_zero_is_the_neutral_exactly(demo_head: Head, made) -> None:
    assert np.array_equal(deform(demo_head, np.zeros(len(made))), demo_head.positions)


#: Where each kind of shape may move: the neutral's y (metres) between two landmark
#: heights, offsets in mm; the character's side is checked for every Left and Right shape.
REGIONS: dict[str, tuple[str, float, str, float]] = {
    # nothing below the eyes' lower margin; the frontalis' gather fades onto the scalp
    "brow": ("eye_L", -8.0, "hairline", 25.0),
    "eyeBlink": ("eye_L", -12.0, "brow_L", 0.0),
    "eyeLook": ("nose_tip", 0.0, "forehead", 0.0),
    "eyeSquint": ("nose_tip", 0.0, "brow_L", 0.0),
    "eyeWide": ("nose_tip", 0.0, "forehead", 0.0),
    "cheekSquint": ("mouth", 0.0, "brow_L", 0.0),
    "noseSneer": ("mouth", 0.0, "brow_L", 0.0),  # the bridge's lines reach between the eyes
    # platysma: a frown or a stretch gathers the front of the neck, above its base
    "mouthFrown": ("neck_base", 0.0, "eye_L", 0.0),
    "mouthStretch": ("neck_base", 0.0, "eye_L", 0.0),
    # mentalis: the lower lip's shrug and press bunch the chin, to its underside
    "mouthShrugLower": ("chin", -25.0, "eye_L", 0.0),
    "mouthPress": ("chin", -25.0, "eye_L", 0.0),
    "mouth": ("chin", -10.0, "eye_L", 0.0),  # nothing at or above the eyes
    "jawOpen": ("neck_base", -200.0, "nose_tip", 0.0),  # nothing above the nose
}


@pytest.mark.parametrize("name", shapes.SHAPE_NAMES)
def test_each_shape_moves_only_its_region_and_side(mesh, made, name: str) -> None:
    where, _ = moved(mesh, made, name)
    low, low_mm, high, high_mm = next(r for k, r in REGIONS.items() if name.startswith(k))
    y = where[:, 1]
    assert y.min() >= point(low)[1] + low_mm * MM, name
    assert y.max() <= point(high)[1] + high_mm * MM, name
    if name.endswith("Left"):  # the character's left is +X (u > 0.5)
        assert where[:, 0].min() > 0, name
    elif name.endswith("Right"):
        assert where[:, 0].max() < 0, name
    if name.startswith("eyeBlink"):
        eye = point("eye_L" if name.endswith("Left") else "eye_R")
        assert np.abs(where[:, 0] - eye[0]).max() < 25 * MM


@pytest.mark.parametrize("name", shapes.SHAPE_NAMES)
def test_each_shape_moves_a_plausible_amount(mesh, made, name: str) -> None:
    _, delta = moved(mesh, made, name)
    largest = np.linalg.norm(delta, axis=1).max()
    assert 1 * MM < largest < 30 * MM, (name, largest)


def face_normals(faces: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit face normals and twice the areas of ``faces`` over positions ``p``."""
    p = p.astype(np.float64)
    c = np.cross(p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]])
    area = np.linalg.norm(c, axis=1)
    return c / area[:, None], area


def nearest(mesh: head.HeadMesh, uv: tuple[float, float]) -> int:
    return int(np.argmin(np.hypot(*(mesh.uv - uv).T)))


def test_shapes_move_the_way_their_names_say(mesh, made) -> None:
    def delta_at(name: str, uv: tuple[float, float]) -> np.ndarray:
        s = made.names.index(name)
        full = made.dense(len(mesh.vertices))[s]
        return full[nearest(mesh, uv)].astype(np.float64) / MM  # mm

    brow, corner = LANDMARKS["brow_L"], LANDMARKS["mouth_corner_L"]
    assert delta_at("browInnerUp", (0.55, brow[1]))[1] > 4
    assert delta_at("browOuterUpLeft", (0.63, brow[1]))[1] > 4
    assert delta_at("browDownLeft", (0.57, brow[1]))[1] < -3
    assert delta_at("browDownLeft", (0.57, brow[1]))[0] < 0  # the inner brow pulls in
    smile = delta_at("mouthSmileLeft", corner)
    assert smile[0] > 2 and smile[1] > 2  # the corner goes out and up
    assert delta_at("mouthFrownLeft", corner)[1] < -2
    mouth = LANDMARKS["mouth"]
    # the skin round the lips gathers towards them, beside the corners and above and below
    assert delta_at("mouthPucker", (corner[0] + 0.012, corner[1]))[0] < -2
    assert delta_at("mouthPucker", (mouth[0], mouth[1] + 0.032))[1] < -2
    assert delta_at("mouthPucker", (mouth[0], mouth[1] - 0.032))[1] > 2
    assert np.abs(delta_at("mouthPucker", mouth)).max() < 0.1  # and the lips keep still
    assert delta_at("jawOpen", LANDMARKS["chin"])[1] < -15  # the chin drops
    assert np.abs(delta_at("jawOpen", (0.5, LANDMARKS["mouth"][1] + 0.013))).max() < 0.1
    assert delta_at("noseSneerLeft", LANDMARKS["nose_wing_L"])[1] > 2
    assert delta_at("cheekSquintLeft", LANDMARKS["cheek_L"])[1] > 2
    assert delta_at("eyeLookOutLeft", LANDMARKS["eye_L"])[0] > 2
    assert delta_at("eyeLookInLeft", LANDMARKS["eye_L"])[0] < -2


def test_a_blink_closes_the_upper_lid_over_the_painted_eye(mesh, made) -> None:
    half_u, half_v = shapes.EYE_OPENING
    for side in ("Left", "Right"):
        eye = LANDMARKS["eye_L" if side == "Left" else "eye_R"]
        s = made.names.index(f"eyeBlink{side}")
        closed = mesh.vertices + made.dense(len(mesh.vertices))[s]
        for across in (-0.5, 0.0, 0.5):
            u = eye[0] + across * half_u
            reach = np.sqrt(1 - across ** 2) * half_v  # the opening's margins at this u
            upper, lower = nearest(mesh, (u, eye[1] + reach)), nearest(mesh, (u, eye[1] - reach))
            # The upper margin comes down to within a sixth of the opening of the lower one.
            gap = closed[upper, 1] - closed[lower, 1]
            opening = mesh.vertices[upper, 1] - mesh.vertices[lower, 1]
            assert -0.05 * opening < gap < opening / 6, (side, across)
    # The painted opening is where the generator paints it (facerig.demo.skin).
    from facerig.demo.skin import skin_albedo

    eye = LANDMARKS["eye_L"]
    u = np.array([[eye[0], eye[0], eye[0] + 0.9 * half_u, eye[0]]])
    v = np.array([[eye[1] + 0.8 * half_v, eye[1] + 1.3 * half_v, eye[1], eye[1] - 1.3 * half_v]])
    sclera, lid, corner, below = skin_albedo(u, v)[0]
    assert sclera.min() > 0.8 and corner.min() > 0.8  # white of the eye
    assert lid[2] < 0.8 * lid[0] and below[2] < 0.8 * below[0]  # skin


def test_left_and_right_shapes_are_exact_mirrors(mesh, made) -> None:
    mirror = shapes.mirror_vertices(mesh.uv)
    assert np.array_equal(mirror[mirror], np.arange(len(mirror)))
    assert np.array_equal(mesh.vertices[mirror].astype(np.float32) * np.float32([-1, 1, 1]),
                          mesh.vertices.astype(np.float32))
    dense = made.dense(len(mesh.vertices))
    flip = np.float32([-1, 1, 1])
    for s, name in enumerate(made.names):
        twin = name.replace("Left", "Right") if "Left" in name else name.replace("Right", "Left")
        other = dense[made.names.index(twin)]
        assert np.array_equal(dense[s], (other * flip)[mirror]), name  # midline: itself
        if twin != name:
            assert not np.array_equal(dense[s], other), name


@pytest.mark.parametrize("name", shapes.SHAPE_NAMES)
def test_no_triangle_turns_over_or_collapses_at_weight_one(demo_head: Head, made,
                                                           name: str) -> None:
    weights = np.zeros(len(made))
    weights[made.names.index(name)] = 1.0
    faces = demo_head.faces.astype(np.int64)
    n0, a0 = face_normals(faces, demo_head.positions)
    posed = deform(demo_head, weights)
    n1, a1 = face_normals(faces, posed)
    assert (a1 / a0).min() > 0.05, name  # the blink squeezes the opening to about 10 %
    assert np.einsum("ij,ij->i", n0, n1).min() > 0.3, name  # none turns past 73 degrees
    # The render surface of the posed head: unit normals facing the way the faces do.
    drawn = surface(demo_head, posed)
    assert np.abs(np.linalg.norm(drawn.normals, axis=1) - 1).max() < 1e-4
    corner = drawn.normals[faces].sum(axis=1)
    assert (np.einsum("ij,ij->i", corner, n1) > 0).all(), name


@pytest.mark.parametrize("take", ["demo.csv", "demo.anim"])
def test_the_bundled_takes_never_turn_a_face_over(demo_head: Head, made, take: str) -> None:
    """Shapes combine as the takes drive them (a blink with a squint, a smile with a
    cheek squint): every frame keeps its triangles the right way round."""
    from facerig.rig.weights import load_curves

    curves = {canonical_arkit(name): c for name, c in
              load_curves(ROOT / "configs" / "performances" / take, 24).items()}
    seconds = np.arange(0.0, max(c.end for c in curves.values() if c is not None), 1 / 12)
    driven = [(s, curves[name]) for s, name in enumerate(made.names) if name in curves]
    assert len(driven) >= 20
    faces = demo_head.faces.astype(np.int64)
    n0, a0 = face_normals(faces, demo_head.positions)
    for t in seconds:
        weights = np.zeros(len(made))
        for s, curve in driven:
            weights[s] = curve.evaluate(np.array([t]))[0]
        n1, a1 = face_normals(faces, deform(demo_head, weights))
        assert (a1 / a0).min() > 0.04 and np.einsum("ij,ij->i", n0, n1).min() > 0.3, t
