"""The demo head: its shape in model units and the mesh with its UV layout
(:mod:`facerig.demo.layout`), displaced around the landmarks the wrinkle maps use."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from facerig.demo.layout import LANDMARKS, gauss
from facerig.errors import InputError
from facerig.maps.ramps import smoothstep

__all__ = ["HEAD_SCALE", "HeadMesh", "uv_to_direction", "surface_at", "welded_normals", "head_mesh"]

#: Metres per model unit: the crown-to-chin height is about 0.23 m.
HEAD_SCALE = 0.12

# u = 0.5 + (theta + _U_STRETCH sin theta) / 2 pi; below 1 so the mapping stays monotonic.
_U_STRETCH = 0.75
_CRANIUM = (0.80, 1.08, 0.95)  # ellipsoid semi-axes x, y, z (model units)
_JAW_TAPER = 0.3  # the lower face narrows by this fraction
_NECK = {"z": -0.12, "radius": 0.5, "top": -0.4, "bottom": -1.65}
_NECK_BLEND = 0.08  # smooth-union width where head meets neck


def _direction(theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Unit direction at azimuth ``theta`` (0 faces +Z, +pi/2 is +X) and elevation ``phi``."""
    c = np.cos(phi)
    return np.stack([c * np.sin(theta), np.sin(phi), c * np.cos(theta)], axis=-1)


def _base_radius(d: np.ndarray) -> np.ndarray:
    """Distance from the head centre to the undisplaced surface along unit directions ``d``.

    The smooth union of a cranium ellipsoid (narrowing towards the jaw) and a neck cylinder
    with a flat base; both are star-shaped about the centre, so their union is too.
    """
    dx, dy, dz = d[..., 0], d[..., 1], d[..., 2]
    ax = _CRANIUM[0] * (1.0 - _JAW_TAPER * np.clip(-dy, 0.0, 1.0) ** 1.5)
    head = 1.0 / np.sqrt((dx / ax) ** 2 + (dy / _CRANIUM[1]) ** 2 + (dz / _CRANIUM[2]) ** 2)
    zc, r = _NECK["z"], _NECK["radius"]
    q = dx * dx + dz * dz
    root = np.sqrt((dz * zc) ** 2 + q * (r * r - zc * zc))
    side = (r * r - zc * zc) / np.maximum(root - dz * zc, 1e-12)
    cap = np.where(dy < 0, _NECK["bottom"] / np.minimum(dy, -1e-12), np.inf)
    neck = np.minimum(side, cap)
    neck = np.where(neck * dy < _NECK["top"], neck, 0.0)
    h = np.clip(0.5 + 0.5 * (head - neck) / _NECK_BLEND, 0.0, 1.0)
    return neck + (head - neck) * h + _NECK_BLEND * h * (1.0 - h)


# Elevation (degrees) of the front profile's features and the v each is given; v(phi) is
# the monotone cubic through them: neck base, neck top, under the jaw, chin, eyes, hairline.
_PROFILE_KNOTS = (
    (-90.0, -78.0, -71.0, -50.0, 5.0, 45.0, 90.0),
    (0.0, 0.07, 0.27, 0.34, 0.635, 0.84, 1.0),
)
_PHI_OF_V = PchipInterpolator(_PROFILE_KNOTS[1], np.radians(_PROFILE_KNOTS[0]))


def _theta_of_u(u: np.ndarray) -> np.ndarray:
    """Invert ``u = 0.5 + (theta + A sin theta) / 2 pi`` by Newton's method (A < 1: monotonic)."""
    target = 2.0 * np.pi * (np.asarray(u, dtype=np.float64) - 0.5)
    theta = target / (1.0 + _U_STRETCH)
    for _ in range(12):
        theta -= (theta + _U_STRETCH * np.sin(theta) - target) / (1.0 + _U_STRETCH * np.cos(theta))
    return theta


def uv_to_direction(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The unit direction from the head centre that texture coordinate (u, v) maps to."""
    return _direction(_theta_of_u(u), _PHI_OF_V(np.asarray(v, dtype=np.float64)))


def _relief(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Radial displacement (model units) of the facial features, placed by LANDMARKS."""
    lm = LANDMARKS
    side = np.abs(u - 0.5)
    out = 0.07 * np.exp(-((v - 0.69 + 1.2 * (side - 0.1) ** 2) / 0.018) ** 2) \
        * (1.0 - smoothstep(side, 0.13, 0.2))  # brow ridge
    tip, root = lm["nose_tip"][1], lm["nose_bridge"][1] + 0.03
    along = np.clip((root - v) / (root - tip), 0.0, 1.0)  # 0 at the root, 1 at the tip
    nose_height = (0.04 + 0.15 * along ** 1.6) * smoothstep(v, lm["subnasale"][1], tip) \
        * (1.0 - smoothstep(v, root - 0.02, root + 0.01))
    nose_width = 0.011 + 0.016 * along
    out += nose_height * np.exp(-((side / nose_width) ** 2)) \
        + 0.08 * gauss(u, v, lm["nose_tip"], 0.024, 0.018)
    muzzle = 0.05 * gauss(u, v, (0.5, 0.465), 0.085, 0.05)
    lips = 0.055 * gauss(u, v, (0.5, 0.468), 0.045, 0.011) \
        + 0.06 * gauss(u, v, (0.5, 0.442), 0.04, 0.012) \
        - 0.035 * gauss(u, v, lm["mouth"], 0.055, 0.0035)
    out += muzzle + lips + 0.08 * gauss(u, v, lm["chin"], 0.04, 0.03) \
        - 0.02 * gauss(u, v, (0.5, 0.405), 0.04, 0.007) \
        + 0.025 * gauss(u, v, (0.5, 0.215), 0.03, 0.03)  # laryngeal prominence
    for s in ("L", "R"):
        out += -0.13 * gauss(u, v, lm[f"eye_{s}"], 0.062, 0.045) \
            + 0.095 * gauss(u, v, lm[f"eye_{s}"], 0.045, 0.026) \
            + 0.055 * gauss(u, v, lm[f"cheek_{s}"], 0.05, 0.04) \
            + 0.07 * gauss(u, v, lm[f"nose_wing_{s}"], 0.015, 0.012) \
            + 0.16 * gauss(u, v, lm[f"ear_{s}"], 0.028, 0.05) \
            - 0.03 * gauss(u, v, lm[f"temple_{s}"], 0.035, 0.05)
    return out


def surface_at(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The neutral head's surface point (metres) at texture coordinates (u, v)."""
    d = uv_to_direction(u, v)
    return d * (_base_radius(d) + _relief(u, v))[..., None] * HEAD_SCALE


@dataclass(frozen=True)
class HeadMesh:
    """A triangle mesh with one UV and one normal per vertex (float64 arrays, int64 faces);
    ``welded`` numbers each vertex's place on the welded surface, where the copies a seam
    or a pole splits are one."""

    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    normals: np.ndarray
    welded: np.ndarray


def _welded_normals(welded: np.ndarray, faces: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    import trimesh  # for its vertex normals; kept off the import of the demo package

    first = np.unique(welded, return_index=True)[1]  # each welded vertex's first copy
    tm = trimesh.Trimesh(vertices[first], welded[faces], process=False)
    return np.asarray(tm.vertex_normals)[welded]


def welded_normals(mesh: HeadMesh, vertices: np.ndarray) -> np.ndarray:
    """Unit vertex normals of ``mesh`` moved to ``vertices``, averaged over the welded
    surface as :func:`head_mesh`'s are, so they stay smooth across seams and poles."""
    return _welded_normals(mesh.welded, mesh.faces, vertices)


def head_mesh(columns: int = 256, rows: int = 192) -> HeadMesh:
    """The demo head: +Y up, facing +Z, the character's left at +X, in metres.

    A ``columns`` x ``rows`` grid over UV space; the seam at the back (u = 0 = 1) and the
    two poles (neck base, crown) are split so every vertex has one UV, and each pole
    triangle gets its own pole vertex at the middle of its edge's u, so no face has zero
    UV area. Normals are averaged over the welded surface, so they are smooth across seams.
    """
    if columns < 3 or rows < 3:
        raise InputError(f"head mesh needs at least 3 columns and 3 rows, got {columns}x{rows}")
    u = np.linspace(0.0, 1.0, columns + 1)
    v = np.linspace(0.0, 1.0, rows + 1)[1:-1]
    uu, vv = np.meshgrid(u, v)  # (rows - 1) x (columns + 1)
    ring = surface_at(uu, vv)
    bottom, top = surface_at(np.array([0.5, 0.5]), np.array([0.0, 1.0]))

    # Split copy: a seam column with u = 1 and one pole vertex per cap triangle.
    split = np.arange((rows - 1) * (columns + 1)).reshape(rows - 1, columns + 1)
    first_pole = split.size
    south_ids = first_pole + np.arange(columns)
    north_ids = first_pole + columns + np.arange(columns)
    a, b, c, d = split[:-1, :-1], split[:-1, 1:], split[1:, 1:], split[1:, :-1]
    faces = np.concatenate([
        np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3),
        np.stack([south_ids, split[0, 1:], split[0, :-1]], -1),
        np.stack([split[-1, :-1], split[-1, 1:], north_ids], -1),
    ])
    mid_u = 0.5 * (u[:-1] + u[1:])
    uv = np.concatenate([
        np.stack([uu, vv], -1).reshape(-1, 2),
        np.stack([mid_u, np.zeros(columns)], -1), np.stack([mid_u, np.ones(columns)], -1),
    ])
    vertices = np.concatenate([ring.reshape(-1, 3), np.repeat([bottom], columns, 0),
                               np.repeat([top], columns, 0)])
    # Welded numbering: the seam column folds onto column 0, each pole's copies onto one.
    grid = np.arange((rows - 1) * columns).reshape(rows - 1, columns)
    welded = np.concatenate([
        np.concatenate([grid, grid[:, :1]], axis=1).reshape(-1),
        np.full(columns, grid.size), np.full(columns, grid.size + 1),
    ])
    faces = faces.astype(np.int64)
    return HeadMesh(vertices, faces, uv, _welded_normals(welded, faces, vertices), welded)
