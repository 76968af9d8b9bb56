"""The ICT-FaceKit head (test data beside the repository, unpacked once; skipped where
absent) driven by a take's curves through the renderer: ``jawOpen`` at 1 changes the render
around the mouth and not on the forehead; both blinks at 1 close the eyes. Measured on
pixel regions found from the head's own vertices as the camera projects them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support.heads import ICT_ARCHIVE, unpack_ict

from facerig.engine import Compositor
from facerig.heads import load_head
from facerig.io.bundled import BUNDLED_RIG
from facerig.review.frames import FixedSource, Shot, Take
from facerig.review.framing import frame_mesh
from facerig.review.motion import Motion, take_weights
from facerig.review.sinks import Kept
from facerig.review.turntable import play
from facerig.rig import load_rig
from facerig.rig.weights import load_curves, rig_weights

SIZE = 160
#: neutral at frame 0, the jaw open at frame 1, both eyes shut at frame 2 (ARKit spellings)
TAKE = """
tangent: step
channels:
  jawOpen: {keys: [{frame: 0, value: 0}, {frame: 1, value: 1}, {frame: 2, value: 0}]}
  eyeBlinkLeft: {keys: [{frame: 0, value: 0}, {frame: 2, value: 1}]}
  EyeBlinkRight: {keys: [{frame: 0, value: 0}, {frame: 2, value: 1}]}
  browInnerUp: {keys: [{frame: 0, value: 0}]}
"""


@pytest.fixture(scope="module")
def renders(tmp_path_factory: pytest.TempPathFactory):
    folder = unpack_ict(tmp_path_factory.mktemp("ict"))
    if folder is None:
        pytest.skip(f"the ICT-FaceKit head is not here ({ICT_ARCHIVE} is absent)")
    head = load_head(folder)
    keys = Path(tmp_path_factory.mktemp("take")) / "take.yaml"
    keys.write_text(TAKE)
    rig, curves = load_rig(BUNDLED_RIG), load_curves(keys, 24.0)
    take = Take.from_rig(rig, rig_weights(rig, curves, 24.0, frames=np.arange(3)), "take",
                         24.0, curves)
    weights, notes = take_weights(head, take)
    assert weights is not None and not any("inputs with no shape" in n for n in notes)
    maps = Compositor(take.stack)({})
    kept = Kept()
    motion = Motion(head, weights)
    play(FixedSource(maps["normal"], maps["albedo"], count=3), [kept], mesh=motion,
         shot=Shot(size=SIZE, turn=0.0))
    return head, motion, kept.images


def _project(motion: Motion, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of ``positions`` in a face-framed render at yaw 0."""
    framing = frame_mesh(motion.neutral.positions, "face")
    col = ((positions[:, 0] - framing.centre[0]) / framing.half + 1) / 2 * SIZE
    row = (1 - (positions[:, 1] - framing.centre[1]) / framing.half) / 2 * SIZE
    return row, col


def _box(motion, positions) -> tuple[slice, slice]:
    row, col = _project(motion, positions)
    return (slice(max(0, int(row.min())), int(row.max()) + 1),
            slice(max(0, int(col.min())), int(col.max()) + 1))


def _regions(head, motion):
    """The mouth (face vertices jawOpen moves over 3 mm), the forehead (the front of the
    face's top 8 %) and each eye's centre (7x7 px about the front of its iris)."""
    material = np.full(len(head.positions), -1)
    material[head.vertex_source[head.faces].ravel()] = np.repeat(head.face_material, 3)
    face = np.flatnonzero(material == head.materials.index("M_Face"))
    jaw = head.shapes.names.index("jawOpen")
    moved = head.shapes.indices[jaw][np.linalg.norm(head.shapes.deltas[jaw], axis=1) > 0.3]
    mouth = _box(motion, head.positions[np.intersect1d(moved, face)])
    front = face[head.positions[face, 2] > np.percentile(head.positions[face, 2], 40)]
    top = front[head.positions[front, 1] > np.percentile(head.positions[front, 1], 92)]
    forehead = _box(motion, head.positions[top])
    eyes = []
    for name in ("M_IrisLeft", "M_IrisRight"):
        iris = np.flatnonzero(material == head.materials.index(name))
        ahead = iris[head.positions[iris, 2] > np.percentile(head.positions[iris, 2], 80)]
        row, col = (int(v.mean()) for v in _project(motion, head.positions[ahead]))
        eyes.append((slice(row - 3, row + 4), slice(col - 3, col + 4)))
    return mouth, forehead, eyes


def _change(a: np.ndarray, b: np.ndarray, region) -> float:
    return float(np.abs(a[region] - b[region]).mean())


def test_jaw_open_changes_the_mouth_and_not_the_forehead(renders):
    head, motion, (neutral, jaw, _) = renders
    mouth, forehead, _ = _regions(head, motion)
    assert _change(jaw, neutral, mouth) > 0.03
    assert _change(jaw, neutral, forehead) < _change(jaw, neutral, mouth) / 50


def test_both_blinks_close_the_eyes(renders):
    head, motion, (neutral, _, shut) = renders
    mouth, forehead, eyes = _regions(head, motion)
    for eye in eyes:
        # open: the eyeball's plain grey-white (R = B); shut: the lid's skin (red over blue)
        open_rgb, shut_rgb = neutral[eye].reshape(-1, 3).mean(0), shut[eye].reshape(-1, 3).mean(0)
        assert open_rgb[0] - open_rgb[2] < 0.08, open_rgb
        assert shut_rgb[0] - shut_rgb[2] > 0.15, shut_rgb
    assert _change(shut, neutral, forehead) < 0.005
    assert _change(shut, neutral, mouth) < 0.005
