"""A head that moves: the renderer's vertex buffer rewritten in place draws exactly what a
renderer made for that surface draws; a turntable's frames follow the shape weights, its
split panel keeps the neutral, and a head that cannot move renders still and says why."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.heads import Head, Shapes, deform, surface
from facerig.io.bundled import BUNDLED_RIG
from facerig.review.frames import FixedSource, Shot, Take
from facerig.review.framing import Framing
from facerig.review.motion import Motion, take_weights
from facerig.review.renderer import Renderer
from facerig.review.turntable import play
from facerig.rig import load_rig
from facerig.rig.weights import load_curves, rig_weights

SIZE = 64
VIEW = Framing(np.zeros(3), 1.2, 2.0)


def grid_head(shape_names=("jawOpen",)) -> Head:
    """A 9x9 grid in z = 0 over -1..1, UVs 0..1; each shape lifts the lower half by 0.4
    towards the camera, tilting its rows."""
    n = 9
    x, y = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    positions = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)]).astype(np.float32)
    quads = [(r * n + c, r * n + c + 1, (r + 1) * n + c + 1, (r + 1) * n + c)
             for r in range(n - 1) for c in range(n - 1)]
    faces = np.array([(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads],
                     np.uint32)
    lower = np.flatnonzero(positions[:, 1] < 0).astype(np.int32)
    delta = np.zeros((len(lower), 3), np.float32)
    delta[:, 2] = 0.4 * -positions[lower, 1]
    shapes = Shapes(tuple(shape_names), (lower,) * len(shape_names), (delta,) * len(shape_names))
    return Head(positions, faces, np.arange(n * n, dtype=np.int32),
                (positions[:, :2] * 0.5 + 0.5).astype(np.float32),
                np.zeros(len(faces), np.int32), ("M_Face",), shapes, "grid")


def test_a_surface_rewritten_in_place_draws_as_a_fresh_renderer_does():
    head = grid_head()
    moved = surface(head, deform(head, np.array([1.0])))
    with Renderer(surface(head), SIZE) as renderer:
        still = renderer.render(VIEW, yaw=20)
        renderer.set_surface(moved)
        rewritten = renderer.render(VIEW, yaw=20)
    with Renderer(moved, SIZE) as fresh:
        expected = fresh.render(VIEW, yaw=20)
    assert np.array_equal(rewritten, expected)
    assert np.abs(rewritten - still).max() > 0.05  # the lifted half shades otherwise


def test_a_surface_of_another_vertex_count_is_refused():
    head = grid_head()
    other = surface(grid_head(), None)
    with Renderer(surface(head), SIZE) as renderer:
        from dataclasses import replace

        with pytest.raises(Exception, match="vertices for a renderer of 81"):
            renderer.set_surface(replace(other, positions=other.positions[:10]))


class Frames:
    """A sink that keeps every frame."""

    def __init__(self):
        self.frames = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None

    def add(self, frame):
        self.frames.append(frame)


def _images(motion, count, shot=Shot(size=SIZE, turn=0.0, frame="head")):
    sink = Frames()
    play(FixedSource(np.array([[[0.0, 0.0, 1.0]]], np.float32), count=count), [sink],
         mesh=motion, shot=shot)
    return [frame.image for frame in sink.frames]


def test_frames_follow_the_shape_weights_and_weight_zero_is_the_still_head():
    head = grid_head()
    weights = np.array([[0.0], [1.0], [0.0]], np.float32)
    moving = _images(Motion(head, weights), 3)
    still = _images(Motion(head), 3)
    assert np.array_equal(moving[0], still[0]) and np.array_equal(moving[2], still[2])
    lower, upper = slice(SIZE // 2 + 4, SIZE), slice(0, SIZE // 3)  # upper: above y = 0.25
    assert np.abs(moving[1][lower] - still[1][lower]).max() > 0.05
    assert np.array_equal(moving[1][upper], still[1][upper])


@pytest.fixture(scope="module")
def take(tmp_path_factory: pytest.TempPathFactory) -> Take:
    """The bundled rig over three frames of a take that drives browInnerUp only."""
    keys = tmp_path_factory.mktemp("take") / "take.yaml"
    keys.write_text("channels:\n  browInnerUp: {keys: [{frame: 0, value: 1}]}\n")
    rig, curves = load_rig(BUNDLED_RIG), load_curves(keys, 24.0)
    return Take.from_rig(rig, rig_weights(rig, curves, 24.0, frames=np.arange(3)), "take",
                         24.0, curves)


def test_a_head_without_shapes_or_undriven_renders_still_and_says_why(take):
    head = grid_head()
    assert take_weights(head, take) == (
        None, ["the take drives none of the 1 shapes of grid: the head renders still"])
    bare = Head(*[getattr(head, f) for f in ("positions", "faces", "vertex_source", "uv",
                                             "face_material", "materials")],
                Shapes.none(), "bare")
    assert take_weights(bare, take) == (None, ["bare has no shapes: the head renders still"])
    assert not Motion(bare, np.ones((3, 0))).moving


def test_a_driven_shape_takes_its_curve_on_the_takes_frames(take):
    weights, notes = take_weights(grid_head(("browInnerUp_L", "jawOpen")), take)
    assert weights.tolist() == [[1.0, 0.0]] * 3
    assert notes == ["grid: 1 shapes no input drives, held at 0: jawOpen"]
