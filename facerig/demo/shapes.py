"""The demo head's blendshapes: ARKit's expressions, made procedurally like the rest of the face.

One shape for each ARKit input that the bundled takes move or the bundled rigs read
(:data:`SHAPE_NAMES`, 37 of the 52), named as ARKit names them. Each is a smooth field on
the neutral head of :mod:`facerig.demo.head` (metres, +Y up, facing +Z, the character's left
at +X), placed by the landmarks of :data:`~facerig.demo.layout.LANDMARKS`:

- most shapes are sums of *terms*: a gaussian of the distance from a point near a landmark
  (metres, one width per axis, cut smoothly to 0 at two and a half widths, its axes turned
  where a fold runs slanted) that slides the skin along the surface, gathers it towards
  the point and pushes it along the normal;
- each muscle's shape folds the skin where its wrinkles lie, the wrinkle regions of
  :data:`~facerig.demo.regions.REGIONS`: a gather compresses the skin by about
  ``-ln(1 - gather * g)``, so its widths put the compression's half maximum on the region's
  (the frontalis gathers the forehead up and down, the corrugator the glabella across, the
  orbicularis oculi the outer eye corner, the nasalis the nose bridge, the zygomaticus the
  skin across the nasolabial line, the orbicularis oris the skin round the lips, the
  mentalis the chin, the platysma the front of the neck), and where a region takes several
  inputs each gathers it about as much as the hand-written rig weighs it;
- a blink slides the upper lid down over the painted eye opening (:data:`EYE_OPENING`) to
  its lower margin, a monotone map of the eye's UV rows, so the lid never folds;
- ``jawOpen`` rotates the lower face about the jaw hinge, fading across the lips, the cheeks
  and under the chin.

Left shapes move only the character's left (x > 0); each Right shape is its Left one
mirrored vertex for vertex and the midline shapes are made symmetric, so the two sides
mirror exactly. Deltas are sparse: each shape keeps only the vertices it moves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from facerig.curves.names import ARKIT_BLENDSHAPES
from facerig.demo.head import HeadMesh, surface_at
from facerig.demo.layout import LANDMARKS
from facerig.heads.head import Shapes
from facerig.maps.ramps import smoothstep

__all__ = ["SHAPE_NAMES", "EYE_OPENING", "JAW_HINGE", "JAW_ANGLE", "mirror_vertices",
           "head_shapes"]

_MM = 1e-3
#: Half width and half height (UV) of the eye opening that facerig.demo.skin paints.
EYE_OPENING = (0.05, 0.02)
#: The jaw's hinge (metres, on the midline, below and in front of the ears) and the angle
#: (degrees) jawOpen turns the lower face about it.
JAW_HINGE = (0.0, -12 * _MM, 8 * _MM)
JAW_ANGLE = 14.0
#: A Left shape rises from 0 at x = 0 to full at this x: narrow, so a fold both sides make
#: (the glabella, the nose bridge, the neck) thins only on the midline's row of vertices.
_MIDLINE_FADE = 3 * _MM


@dataclass(frozen=True)
class _Term:
    """A gaussian of the distance from the surface point ``offset`` (mm, across and up the
    face) from landmark ``at``, ``widths`` wide (mm, x y z). It slides the skin ``slide`` mm
    along the surface there (across and up), gathers the fraction ``gather`` of each
    point's offset (across and up) back towards the point, and pushes ``push`` mm along
    the surface's normal there. A ``hole`` (mm, half across and half up) is an ellipse round
    the point where the gather does not act, rising to full over ``hole_edge`` of its
    radius outside it: the skin inside keeps still and the ring round it takes the fold."""

    at: str
    widths: tuple[float, float, float]
    offset: tuple[float, float] = (0.0, 0.0)
    slide: tuple[float, float] = (0.0, 0.0)
    gather: tuple[float, float] = (0.0, 0.0)
    push: float = 0.0
    angle: float = 0.0
    hole: tuple[float, float] | None = None
    hole_edge: float = 0.5


_T = _Term
#: Left shapes (each mirrored into its Right twin) and midline shapes, by ARKit name.
_LEFT: dict[str, tuple[_Term, ...]] = {
    "eyeLookInLeft": (_T("eye_L", (11, 7, 15), slide=(-4, 0)),),
    "eyeLookOutLeft": (_T("eye_L", (11, 7, 15), slide=(4, 0)),),
    # the lower lid rises; the outer eye corner gathers, less than in a cheek squint
    "eyeSquintLeft": (_T("eye_L", (16, 6, 20), offset=(0, -9), slide=(0, 3)),
                      _T("eye_L", (18, 7, 20), offset=(0, -15), push=1.2),
                      _T("eye_outer_L", (12, 9.5, 20), offset=(13.6, -3),
                         gather=(0.22, 0.22))),
    "eyeWideLeft": (_T("eye_L", (17, 6, 20), offset=(0, 10), slide=(0, 3)),),
    # zygomaticus: the corner goes up and out, the nasolabial fold gathers across its line
    "mouthSmileLeft": (_T("mouth_corner_L", (18, 16, 20), slide=(2.5, 2.5)),
                       _T("mouth_corner_L", (18, 12, 20), offset=(0.8, 10.7), angle=-70,
                          gather=(0, 0.45)),
                       _T("cheek_L", (16, 14, 25), offset=(0, -12), slide=(0, 2),
                          push=2.5)),
    # platysma: the corner goes down and the neck gathers across (vertical bands)
    "mouthFrownLeft": (_T("mouth_corner_L", (13, 11, 20), slide=(1, -4)),
                       _T("neck", (20, 5.5, 30), offset=(0, -2.5), gather=(0.27, 0))),
    "mouthDimpleLeft": (_T("mouth_corner_L", (11, 9, 20), offset=(3, -3), slide=(2.5, 0)),
                        _T("mouth_corner_L", (7, 7, 15), offset=(4, 0), push=-1.5)),
    "mouthStretchLeft": (_T("mouth_corner_L", (14, 12, 20), slide=(4, -2)),
                         _T("neck", (20, 5.5, 30), offset=(0, -2.5), gather=(0.3, 0))),
    # mentalis: the left half of the chin bunches as the lips press
    "mouthPressLeft": (_T("mouth_corner_L", (11, 9, 15), offset=(-8, 0),
                          gather=(0, 0.25), push=-1.2),
                       _T("chin", (14, 15, 20), offset=(0, 4.2), gather=(0.21, 0.21))),
    "mouthUpperUpLeft": (_T("mouth", (11, 8, 15), offset=(11, 6), slide=(0, 3.5)),),
    # corrugator: the brow comes down and the glabella gathers across ("11" lines)
    "browDownLeft": (_T("glabella", (16, 10, 20), gather=(0.45, 0)),
                     _T("brow_L", (16, 9, 30), offset=(-8, 3), slide=(-2, -6.5), push=1)),
    "browOuterUpLeft": (_T("brow_L", (16, 11, 30), offset=(12, 0), slide=(0, 7)),),
    # orbicularis oculi: the cheek rises and the outer eye corner gathers (crow's feet)
    "cheekSquintLeft": (_T("cheek_L", (18, 14, 25), offset=(5, 5), slide=(0, 2.5),
                           push=2),
                        _T("eye_outer_L", (12, 9.5, 20), offset=(13.6, -3),
                           gather=(0.4, 0.4))),
    # nasalis: the wing rises and the nose bridge gathers (bunny lines)
    "noseSneerLeft": (_T("nose_wing_L", (11, 10, 15), slide=(0, 3), push=0.8),
                      _T("nose_bridge", (13, 7.2, 20), offset=(0, -3.9), gather=(0.3, 0.3))),
}
_MIDLINE: dict[str, tuple[_Term, ...]] = {
    "mouthFunnel": (_T("mouth", (24, 16, 25), gather=(0.2, 0), push=4),
                    _T("mouth", (14, 6, 15), offset=(0, 6), slide=(0, 1.5)),
                    _T("mouth", (14, 6, 15), offset=(0, -6), slide=(0, -1.5))),
    # orbicularis oris: the skin round the lips gathers towards them (lip lines); the lips
    # themselves (the hole, nearly the painted lips' size) keep still, so the ring folds
    "mouthPucker": (_T("mouth", (28, 18, 25), gather=(0.45, 0.45), hole=(20, 8)),),
    "mouthRollLower": (_T("mouth", (20, 6, 20), offset=(0, -7), slide=(0, 1), push=-2.5),),
    "mouthRollUpper": (_T("mouth", (20, 6, 20), offset=(0, 7), slide=(0, -1), push=-2.5),),
    # mentalis: the chin bunches and juts forward
    "mouthShrugLower": (_T("chin", (14, 15, 20), offset=(0, 4.2), gather=(0.3, 0.3),
                           push=1.5),),
    # frontalis: the inner brows rise and the forehead gathers up and down (its lines)
    "browInnerUp": (_T("forehead", (42, 22, 40), offset=(0, 2), gather=(0, 0.3)),
                    *(_T("glabella", (14, 11, 30), offset=(side, 6), slide=(0, 5))
                      for side in (-15, 15))),
}
_BLINK = "eyeBlinkLeft"
_JAW = "jawOpen"


def _arkit_order() -> tuple[str, ...]:
    lefts = (*_LEFT, _BLINK)
    made = {*lefts, *(n.replace("Left", "Right") for n in lefts), *_MIDLINE, _JAW}
    return tuple(name for name in ARKIT_BLENDSHAPES if name in made)


#: The demo head's shapes, in ARKit's order.
SHAPE_NAMES: tuple[str, ...] = _arkit_order()


def mirror_vertices(uv: np.ndarray) -> np.ndarray:
    """For each vertex, the vertex at its mirror image across the midline (UV (1 - u, v));
    the demo head is symmetric, so this pairs its halves exactly."""
    key = np.round(np.asarray(uv, np.float64) * 1e6).astype(np.int64)
    ids = {(a, b): i for i, (a, b) in enumerate(key.tolist())}
    return np.array([ids[(1_000_000 - a, b)] for a, b in key.tolist()], np.int64)


def _falloff(offset: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """A gaussian of the scaled distance, cut smoothly to 0 between 2 and 2.5 widths."""
    q2 = ((offset / widths) ** 2).sum(axis=-1)
    return np.exp(-q2) * (1.0 - smoothstep(q2, 4.0, 6.25))


def _frame(uv: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The surface point (metres) at ``uv`` (2,), its metres per UV unit along u and v, and
    its unit tangents across (along u) and up, and normal, as the rows of a 3x3 frame."""
    u, v, h = np.array([uv[0]]), np.array([uv[1]]), 1e-6
    su = (surface_at(u + h, v) - surface_at(u - h, v))[0] / (2 * h)
    sv = (surface_at(u, v + h) - surface_at(u, v - h))[0] / (2 * h)
    normal = np.cross(su, sv)
    normal /= np.linalg.norm(normal)
    across = su / np.linalg.norm(su)
    frame = np.stack([across, np.cross(normal, across), normal])
    return surface_at(u, v)[0], np.hypot.reduce([su, sv], axis=1), frame


def _terms(mesh: HeadMesh, terms: tuple[_Term, ...], *, sided: bool) -> np.ndarray:
    """The move (Nx3 metres) of ``terms``: each a smooth field of its point's frame (slide
    along its tangents, gather towards it in its tangent plane, push along its normal),
    so the move's gradient stays small and no triangle turns over, however sharp the
    features it carries (the lips' crease is narrower than the mesh's rows)."""
    move = np.zeros_like(mesh.vertices)
    for t in terms:
        landmark = np.array(LANDMARKS[t.at])
        centre, _, frame = _frame(landmark + np.array(t.offset) * _MM / _frame(landmark)[1])
        turn = np.eye(3)
        turn[:2, :2] = [[np.cos(np.radians(t.angle)), np.sin(np.radians(t.angle))],
                        [-np.sin(np.radians(t.angle)), np.cos(np.radians(t.angle))]]
        frame = turn @ frame  # its across and up turned by the angle; the normal kept
        g = _falloff((mesh.vertices - centre) @ turn.T, np.array(t.widths) * _MM)[:, None]
        offset = (centre - mesh.vertices) @ frame[:2].T
        local = offset * np.array(t.gather)
        if t.hole is not None:
            rho = np.hypot(*(offset / (np.array(t.hole) * _MM)).T)
            local *= smoothstep(rho, 1.0, 1.0 + t.hole_edge)[:, None]
        local += np.array(t.slide) * _MM
        move += g * (local @ frame[:2] + t.push * _MM * frame[2])
    if sided:
        move *= smoothstep(mesh.vertices[:, 0], 0.0, _MIDLINE_FADE)[:, None]
    return move


def _ease_ramp(x: np.ndarray, a: float, b: float, ease: float) -> np.ndarray:
    """0 below ``a``, 1 above ``b``: a straight rise with quadratic ends ``ease`` wide, so
    its steepest slope is the least a C1 ramp can have, ``1 / (b - a - ease)``."""
    def f(y: np.ndarray) -> np.ndarray:
        return 0.5 * np.maximum(y, 0.0) ** 2

    rise = f(x - a) - f(x - a - ease) - f(x - b + ease) + f(x - b)
    return rise / (ease * (b - a - ease))


#: A closed eye keeps this fraction of the opening's height: the rows inside it compress
#: to it, and no more, so none crosses the next.
_SQUEEZE = 0.08
_LID_EASE = 0.3  # half heights over which the lid's motion sets in and levels off


def _blink(mesh: HeadMesh, eye: tuple[float, float]) -> np.ndarray:
    """The UV shift (Nx2) that closes the upper lid over the eye at ``eye``.

    In the opening's own units (s across, t up; its margins at t = +-sqrt(1 - s^2)) each
    row moves down by a ramp that rises straight across the opening, with a slope of
    ``1 - _SQUEEZE``, levels off just above it and falls back to 0 below the brow; t is
    scaled to the opening's height at s, so the lid closes from corner to corner.
    """
    half_u, half_v = EYE_OPENING
    e = _LID_EASE
    s = (mesh.uv[:, 0] - eye[0]) / half_u
    t = (mesh.uv[:, 1] - eye[1]) / half_v
    across = 1.0 - smoothstep(np.abs(s), 0.8, 1.15)
    height = np.sqrt(np.clip(1.0 - (s / 1.2) ** 2, 0.08, 1.0))
    tau = t / height
    ramp = _ease_ramp(tau, -1.0 - e, 1.0 + e, e) * (1.0 - smoothstep(tau, 1.0 + e, 2.7))
    shift = np.zeros_like(mesh.uv)
    shift[:, 1] = -(1.0 - _SQUEEZE) * (2.0 + e) * height * across * ramp * half_v
    return shift


def _jaw(mesh: HeadMesh) -> np.ndarray:
    """The move (Nx3 metres) of jawOpen: each vertex turned ``JAW_ANGLE`` about the hinge's
    x axis, in proportion to how much of the lower face it is (1 below the lips, fading
    across the mouth's line, upwards over the cheeks, under the chin and towards the ears)."""
    u, v = mesh.uv[:, 0], mesh.uv[:, 1]
    side = np.abs(u - 0.5)
    out = smoothstep(side, 0.05, 0.3)
    line = LANDMARKS["mouth"][1] - 0.001 + 0.008 * out
    width = 0.008 + 0.025 * out
    weight = (1.0 - smoothstep(v, line - width / 2, line + width / 2)) \
        * smoothstep(v, 0.24, 0.34) * (1.0 - smoothstep(side, 0.25, 0.36))
    a = np.radians(JAW_ANGLE)
    rot = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    hinge = np.array(JAW_HINGE)
    turned = (mesh.vertices - hinge) @ rot.T + hinge
    return weight[:, None] * (turned - mesh.vertices)


def _delta(mesh: HeadMesh, shift: np.ndarray, move: np.ndarray) -> np.ndarray:
    """Each vertex's offset (Nx3 metres) to the surface point at its UV + ``shift``, then
    moved by ``move``; exactly 0 where both are."""
    delta = np.zeros_like(mesh.vertices)
    at = np.flatnonzero(shift.any(axis=1) | move.any(axis=1))
    uv = mesh.uv[at] + shift[at]
    delta[at] = surface_at(uv[:, 0], uv[:, 1]) - surface_at(mesh.uv[at, 0], mesh.uv[at, 1]) \
        + move[at]
    return delta


def _shape(mesh: HeadMesh, name: str) -> np.ndarray:
    """The delta (Nx3 metres, float64) of a Left, midline or jaw shape."""
    if name == _JAW:
        return _delta(mesh, np.zeros_like(mesh.uv), _jaw(mesh))
    if name == _BLINK:
        return _delta(mesh, _blink(mesh, LANDMARKS["eye_L"]), np.zeros_like(mesh.vertices))
    move = _terms(mesh, (_LEFT | _MIDLINE)[name], sided=name in _LEFT)
    return _delta(mesh, np.zeros_like(mesh.uv), move)


def head_shapes(mesh: HeadMesh) -> Shapes:
    """Every shape of :data:`SHAPE_NAMES` on ``mesh`` (the demo head at any resolution),
    sparse: each keeps the vertices it moves, with their float32 deltas in metres."""
    mirror = mirror_vertices(mesh.uv)
    flip = np.array([-1.0, 1.0, 1.0])
    made: dict[str, np.ndarray] = {}
    for name in SHAPE_NAMES:
        if name.endswith("Right"):
            continue
        delta = _shape(mesh, name)
        if name.endswith("Left"):
            made[name] = delta
            made[name.replace("Left", "Right")] = (delta * flip)[mirror]
        else:
            made[name] = 0.5 * (delta + (delta * flip)[mirror])
    indices, deltas = [], []
    for name in SHAPE_NAMES:
        delta = made[name].astype(np.float32)
        at = np.flatnonzero(delta.any(axis=1)).astype(np.int32)
        indices.append(at)
        deltas.append(delta[at])
    return Shapes(SHAPE_NAMES, tuple(indices), tuple(deltas))
