"""The bundled demo face: a stylised head, its face-like UV layout, and the procedural skin
and wrinkle height fields the demo maps are made of (pure numpy; files are written by
``tools/make_demo_assets.py``).

UV layout: cylindrical about the vertical axis with the face centred at u = 0.5 and the
character's left (+X) at u > 0.5; ``u = 0.5 + (theta + A sin theta) / 2 pi`` gives the face
more texels than the back of the head. v grows upward with elevation, from the bottom of the
neck (v = 0) to the crown (v = 1), through knots that give the face and the front of the neck
about as many texels per unit length as u does (fewer to the neck base and under the jaw).
The mesh is
displaced in UV space around the same :data:`LANDMARKS` the wrinkle maps use, so each
wrinkle sits on its feature. Heights are in UV units (slopes ``h_u = dh/du``,
``h_v = dh/dv``); texel (row, col) lies at ``u = (col + 0.5) / W``, ``v = 1 - (row + 0.5) / H``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import trimesh
from scipy import ndimage
from scipy.interpolate import PchipInterpolator

from facerig.errors import InputError
from facerig.maps.colour import linear_to_srgb, srgb_to_linear
from facerig.maps.ramps import smoothstep

__all__ = [
    "FACE_WINDOW",
    "face_crop",
    "LANDMARKS",
    "LAYERS",
    "METAHUMAN_MAPS",
    "METAHUMAN_MASKS",
    "REGIONS",
    "Region",
    "HEAD_SCALE",
    "HeadMesh",
    "uv_to_direction",
    "head_mesh",
    "face_region",
    "region_mask",
    "wrinkle_height",
    "crease_albedo",
    "skin_height",
    "skin_albedo",
    "metahuman_masks",
]

#: Landmark UV positions (u, v) of the layout; _L is the character's left (u > 0.5).
#: The square of the UV layout that frames the face: left u, top v, side (u 0.12..0.88,
#: v 0.1..0.86).
FACE_WINDOW = (0.12, 0.86, 0.76)


def face_crop(image: np.ndarray) -> np.ndarray:
    """The :data:`FACE_WINDOW` of a square map in this UV layout (rows grow downward)."""
    size = image.shape[0]
    u0, v1, side = FACE_WINDOW
    r0, c0, n = int((1.0 - v1) * size), int(u0 * size), int(side * size)
    return image[r0:r0 + n, c0:c0 + n]


LANDMARKS: dict[str, tuple[float, float]] = {
    "crown": (0.5, 1.0),
    "hairline": (0.5, 0.84),
    "forehead": (0.5, 0.765),
    "brow_L": (0.6, 0.69), "brow_R": (0.4, 0.69),
    "glabella": (0.5, 0.675),
    "eye_L": (0.6, 0.635), "eye_R": (0.4, 0.635),
    "eye_inner_L": (0.548, 0.633), "eye_inner_R": (0.452, 0.633),
    "eye_outer_L": (0.652, 0.637), "eye_outer_R": (0.348, 0.637),
    "nose_bridge": (0.5, 0.615),
    "nose_tip": (0.5, 0.53),
    "nose_wing_L": (0.536, 0.522), "nose_wing_R": (0.464, 0.522),
    "subnasale": (0.5, 0.505),
    "temple_L": (0.73, 0.7), "temple_R": (0.27, 0.7),
    "cheek_L": (0.61, 0.555), "cheek_R": (0.39, 0.555),
    "mouth": (0.5, 0.455),
    "mouth_corner_L": (0.556, 0.455), "mouth_corner_R": (0.444, 0.455),
    "chin": (0.5, 0.37),
    "jaw_L": (0.7, 0.42), "jaw_R": (0.3, 0.42),
    "ear_L": (0.869, 0.6), "ear_R": (0.131, 0.6),
    "neck": (0.5, 0.19),
    "neck_base": (0.5, 0.07),
}

#: The wrinkle layers of the demo rig, in the contract's order.
LAYERS: tuple[str, ...] = (
    "forehead_raise", "brow_furrow", "crows_feet_L", "crows_feet_R", "nose_wrinkle",
    "nasolabial_L", "nasolabial_R", "lip_purse", "chin", "neck",
)

#: MetaHuman-style wrinkle maps: the regions whose heights each one sums.
METAHUMAN_MAPS: dict[str, tuple[str, ...]] = {
    "wm1": ("forehead_raise",),
    "wm2": ("brow_furrow", "nose_wrinkle", "crows_feet_L", "crows_feet_R",
            "squint_inner_L", "squint_inner_R"),
    "wm3": ("cheek_raise_L", "cheek_raise_R", "nasolabial_L", "nasolabial_R",
            "mouth_stretch_L", "mouth_stretch_R"),
}

#: Packed MetaHuman mask files: their R, G, B, A channel names.
METAHUMAN_MASKS: dict[str, tuple[str, str, str, str]] = {
    "masks_wm1": ("browsRaiseInner_L", "browsRaiseInner_R",
                  "browsRaiseOuter_L", "browsRaiseOuter_R"),
    "masks_wm2a": ("browsDown_L", "browsDown_R", "noseWrinkler_L", "noseWrinkler_R"),
    "masks_wm2b": ("squintInner_L", "squintInner_R", "squintOuter_L", "squintOuter_R"),
    "masks_wm3a": ("cheekRaiseInner_L", "cheekRaiseInner_R",
                   "cheekRaiseOuter_L", "cheekRaiseOuter_R"),
    "masks_wm3b": ("smile_L", "smile_R", "mouthStretch_L", "mouthStretch_R"),
}

#: Metres per model unit: the crown-to-chin height is about 0.23 m.
HEAD_SCALE = 0.12

# u = 0.5 + (theta + _U_STRETCH sin theta) / 2 pi; below 1 so the mapping stays monotonic.
_U_STRETCH = 0.75
_CRANIUM = (0.80, 1.08, 0.95)  # ellipsoid semi-axes x, y, z (model units)
_JAW_TAPER = 0.3  # the lower face narrows by this fraction
_NECK = {"z": -0.12, "radius": 0.5, "top": -0.4, "bottom": -1.65}
_NECK_BLEND = 0.08  # smooth-union width where head meets neck


def _gauss(u: np.ndarray, v: np.ndarray, centre: tuple[float, float], su: float,
           sv: float) -> np.ndarray:
    return np.exp(-(((u - centre[0]) / su) ** 2 + ((v - centre[1]) / sv) ** 2))


# ---------------------------------------------------------------- head shape and UV mapping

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
        + 0.08 * _gauss(u, v, lm["nose_tip"], 0.024, 0.018)
    muzzle = 0.05 * _gauss(u, v, (0.5, 0.465), 0.085, 0.05)
    lips = 0.055 * _gauss(u, v, (0.5, 0.468), 0.045, 0.011) \
        + 0.06 * _gauss(u, v, (0.5, 0.442), 0.04, 0.012) \
        - 0.035 * _gauss(u, v, lm["mouth"], 0.055, 0.0035)
    out += muzzle + lips + 0.08 * _gauss(u, v, lm["chin"], 0.04, 0.03) \
        - 0.02 * _gauss(u, v, (0.5, 0.405), 0.04, 0.007) \
        + 0.025 * _gauss(u, v, (0.5, 0.215), 0.03, 0.03)  # laryngeal prominence
    for s in ("L", "R"):
        out += -0.13 * _gauss(u, v, lm[f"eye_{s}"], 0.062, 0.045) \
            + 0.095 * _gauss(u, v, lm[f"eye_{s}"], 0.045, 0.026) \
            + 0.055 * _gauss(u, v, lm[f"cheek_{s}"], 0.05, 0.04) \
            + 0.07 * _gauss(u, v, lm[f"nose_wing_{s}"], 0.015, 0.012) \
            + 0.16 * _gauss(u, v, lm[f"ear_{s}"], 0.028, 0.05) \
            - 0.03 * _gauss(u, v, lm[f"temple_{s}"], 0.035, 0.05)
    return out


def _surface(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    d = uv_to_direction(u, v)
    return d * (_base_radius(d) + _relief(u, v))[..., None] * HEAD_SCALE


@dataclass(frozen=True)
class HeadMesh:
    """A triangle mesh with one UV and one normal per vertex (float64 arrays, int64 faces)."""

    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    normals: np.ndarray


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
    ring = _surface(uu, vv)
    bottom, top = _surface(np.array([0.5, 0.5]), np.array([0.0, 1.0]))

    # Welded topology: grid (rows - 1) x columns (the seam column folds onto column 0), then poles.
    grid = np.arange((rows - 1) * columns).reshape(rows - 1, columns)
    south, north = grid.size, grid.size + 1
    a, b = grid[:-1], np.roll(grid, -1, axis=1)[:-1]
    c, d = np.roll(grid, -1, axis=1)[1:], grid[1:]
    quads = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                            np.stack([a, c, d], -1).reshape(-1, 3)])
    ring_lo, ring_hi = grid[0], grid[-1]
    caps_lo = np.stack([np.full(columns, south), np.roll(ring_lo, -1), ring_lo], -1)
    caps_hi = np.stack([ring_hi, np.roll(ring_hi, -1), np.full(columns, north)], -1)
    welded_faces = np.concatenate([quads, caps_lo, caps_hi])
    welded_vertices = np.concatenate([ring[:, :-1].reshape(-1, 3), [bottom, top]])
    welded = trimesh.Trimesh(welded_vertices, welded_faces, process=False)
    welded_normals = np.asarray(welded.vertex_normals)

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
    welded_of_split = np.concatenate([
        np.concatenate([grid, grid[:, :1]], axis=1).reshape(-1),
        np.full(columns, south), np.full(columns, north),
    ])
    return HeadMesh(vertices, faces.astype(np.int64), uv, welded_normals[welded_of_split])


# ---------------------------------------------------------------- regions and masks

@dataclass(frozen=True)
class Region:
    """A soft ellipse in UV (rotated by ``angle`` degrees), optionally with an elliptic hole.

    The mask is 1 inside ``1 - edge`` of the ellipse's normalised radius and falls to 0 at 1.
    """

    centre: tuple[float, float]
    radii: tuple[float, float]
    angle: float = 0.0
    edge: float = 0.5
    hole: tuple[float, float] | None = None  # inner radii, the same soft edge inward

    def mask(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        cu, cv = self.centre
        a = np.radians(self.angle)
        x = (u - cu) * np.cos(a) + (v - cv) * np.sin(a)
        y = -(u - cu) * np.sin(a) + (v - cv) * np.cos(a)
        rho = np.hypot(x / self.radii[0], y / self.radii[1])
        out = 1.0 - smoothstep(rho, 1.0 - self.edge, 1.0)
        if self.hole is not None:
            inner = np.hypot(x / self.hole[0], y / self.hole[1])
            out = out * smoothstep(inner, 1.0, 1.0 + self.edge)
        return out


def _mirror(region: Region) -> Region:
    return Region((1.0 - region.centre[0], region.centre[1]), region.radii, -region.angle,
                  region.edge, region.hole)


_LEFT_REGIONS = {
    "crows_feet": Region((0.685, 0.628), (0.042, 0.052), edge=0.55),
    "nasolabial": Region((0.558, 0.484), (0.07, 0.024), angle=-70.0, edge=0.6),
    "squint_inner": Region((0.592, 0.6), (0.05, 0.016), angle=-6.0, edge=0.6),
    "cheek_raise": Region((0.615, 0.568), (0.06, 0.026), angle=-12.0, edge=0.6),
    "mouth_stretch": Region((0.583, 0.415), (0.024, 0.038), angle=15.0, edge=0.6),
}

#: Every wrinkle region of the layout: the LAYERS and the extra MetaHuman ones.
REGIONS: dict[str, Region] = {
    **{f"{name}_{side}": region if side == "L" else _mirror(region)
       for name, region in _LEFT_REGIONS.items() for side in ("L", "R")},
    "forehead_raise": Region((0.5, 0.768), (0.165, 0.055), edge=0.5),
    "brow_furrow": Region(LANDMARKS["glabella"], (0.03, 0.036), edge=0.6),
    "nose_wrinkle": Region((0.5, 0.606), (0.045, 0.026), edge=0.6),
    "lip_purse": Region(LANDMARKS["mouth"], (0.095, 0.058), edge=0.35, hole=(0.055, 0.022)),
    "chin": Region((0.5, 0.378), (0.055, 0.04), edge=0.5),
    "neck": Region((0.5, 0.175), (0.16, 0.055), edge=0.5),
}


def face_region(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """1 inside the face region (forehead to chin, temple to temple, and the front of the
    neck, which every wrinkle region lies within), 0 outside (float64, binary)."""
    face = np.hypot((u - 0.5) / 0.27, (v - 0.59) / 0.30)
    neck = (np.abs((u - 0.5) / 0.2) ** 4 + np.abs((v - 0.2) / 0.12) ** 4) ** 0.25
    return (np.minimum(face, neck) < 1.0).astype(np.float64)


def region_mask(name: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The soft mask (0..1) of a wrinkle region named in :data:`REGIONS`."""
    if name not in REGIONS:
        raise InputError(f"unknown wrinkle region {name!r}; expected one of {', '.join(REGIONS)}")
    return REGIONS[name].mask(u, v)


def _left(u: np.ndarray) -> np.ndarray:
    """Weight of the character's left half; the right half is 1 minus it."""
    return smoothstep(u, 0.49, 0.51)


def metahuman_masks(u: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray]:
    """The packed HxWx4 mask of each :data:`METAHUMAN_MASKS` file.

    Each layer region is split into left/right (and inner/outer) parts that sum back to it.
    """
    left = _left(u)
    side = np.abs(u - 0.5)
    brow_inner = 1.0 - smoothstep(side, 0.04, 0.08)
    cheek_inner = 1.0 - smoothstep(side, 0.095, 0.125)
    forehead = region_mask("forehead_raise", u, v)
    furrow = region_mask("brow_furrow", u, v)
    nose = region_mask("nose_wrinkle", u, v)
    channels = {
        "masks_wm1": (forehead * brow_inner * left, forehead * brow_inner * (1 - left),
                      forehead * (1 - brow_inner) * left, forehead * (1 - brow_inner) * (1 - left)),
        "masks_wm2a": (furrow * left, furrow * (1 - left), nose * left, nose * (1 - left)),
        "masks_wm2b": tuple(region_mask(n, u, v) for n in
                            ("squint_inner_L", "squint_inner_R", "crows_feet_L", "crows_feet_R")),
        "masks_wm3a": tuple(region_mask(f"cheek_raise_{s}", u, v) * part
                            for part in (cheek_inner, 1 - cheek_inner) for s in ("L", "R")),
        "masks_wm3b": tuple(region_mask(n, u, v) for n in
                            ("nasolabial_L", "nasolabial_R", "mouth_stretch_L", "mouth_stretch_R")),
    }
    return {name: np.stack(parts, axis=-1) for name, parts in channels.items()}


# ---------------------------------------------------------------- wrinkle height fields

# The largest |f'| of the crease profile f(x) = -(1 - x^2) exp(-x^2 / 2), at x = 0.742.
_PROFILE_PEAK_SLOPE = 1.3756


def _crease(distance: np.ndarray, width: float, slope: float) -> np.ndarray:
    """A skin crease across ``distance`` (UV): a valley between two low bulges, with no net
    height, whose steepest slope is ``slope``."""
    x = distance / width
    return -(slope * width / _PROFILE_PEAK_SLOPE) * (1.0 - x * x) * np.exp(-0.5 * x * x)


def _hash(index: np.ndarray, salt: float) -> np.ndarray:
    """A repeatable pseudo-random value in 0..1 per integer ``index``."""
    return np.modf(np.abs(np.sin(index * 12.9898 + salt * 78.233)) * 43758.5453)[0]


def _fan(u: np.ndarray, v: np.ndarray, centre: tuple[float, float], count: int,
         aspect: float, width: float, slope: float, salt: float) -> np.ndarray:
    """``count`` creases radiating from ``centre`` all round (in a metric stretched by
    ``aspect`` in v), each of its own strength; the region's mask picks the ones shown."""
    x, y = u - centre[0], (v - centre[1]) * aspect
    r = np.hypot(x, y)
    phase = np.arctan2(y, x) * count / (2.0 * np.pi)
    nearest = np.round(phase)
    distance = (phase - nearest) * (2.0 * np.pi / count) * r
    return _crease(distance, width, slope) * (0.45 + 0.55 * _hash(nearest, salt))


def _lines(offset: np.ndarray, levels: tuple[float, ...], width: float, slope: float,
           along: np.ndarray, salt: float) -> np.ndarray:
    """Parallel creases where ``offset`` equals each level, their strength varying with
    ``along`` (a phase in radians) so that they fade in and out like real lines."""
    out = np.zeros_like(offset)
    for k, level in enumerate(levels):
        strength = 0.6 + 0.4 * np.cos(along * (1.0 + 0.4 * _hash(np.float64(k), salt)) + 6.0 * k)
        out += _crease(offset - level, width, slope) * strength
    return out


def _crows_feet(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    corner = LANDMARKS["eye_outer_L"]
    reach = np.hypot(u - corner[0], v - corner[1])
    return _fan(u, v, corner, 34, 1.0, 0.0032, 0.9, 1.0) * smoothstep(reach, 0.006, 0.018)


def _nasolabial(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    start = np.array(LANDMARKS["nose_wing_L"]) + (0.012, 0.004)
    end = np.array(LANDMARKS["mouth_corner_L"]) + (0.022, -0.022)
    axis = (end - start) / np.linalg.norm(end - start)
    length = np.linalg.norm(end - start)
    du, dv = u - start[0], v - start[1]
    s = (du * axis[0] + dv * axis[1]) / length
    t = du * axis[1] - dv * axis[0]  # positive towards the cheek (outward, +u)
    d = t - 0.009 * 4.0 * s * (1.0 - s)
    fold = _crease(d, 0.0045, 1.1) + 0.0025 * np.exp(-(((d - 0.009) / 0.007) ** 2))
    return fold * smoothstep(s, -0.15, 0.1) * (1.0 - smoothstep(s, 0.9, 1.2))


def _squint_inner(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    eye = LANDMARKS["eye_L"]
    around = np.hypot((u - eye[0]) * 0.6, v - eye[1])  # rings that follow the lower lid
    return _lines(around, (0.034, 0.041), 0.0028, 0.7, u * 60, 2.0)


def _cheek_raise(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    tilt = v + 0.35 * (u - 0.5)
    return _lines(tilt, (0.595, 0.607, 0.619, 0.631), 0.0028, 0.6, u * 60, 3.0)


def _mouth_stretch(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    slant = u - 0.25 * (v - 0.415)
    return _lines(slant, (0.574, 0.583, 0.592), 0.003, 0.7, v * 60, 4.0)


def _forehead(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    arch = v + 0.6 * (u - 0.5) ** 2 + 0.0025 * np.sin(2.0 * np.pi * 6.0 * u)
    return _lines(arch, (0.737, 0.756, 0.775, 0.794, 0.811), 0.0042, 1.0, u * 40, 5.0)


def _brow_furrow(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    side = np.abs(u - 0.5) - 0.12 * (v - LANDMARKS["glabella"][1])
    return _lines(side, (0.009, 0.02), 0.0036, 1.0, v * 60, 6.0)


def _nose_wrinkle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    chevron = v + 0.9 * np.hypot(u - 0.5, 0.004)
    return _lines(chevron, (0.62, 0.63, 0.64), 0.0028, 0.8, u * 80, 7.0)


def _lip_purse(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return _fan(u, v, LANDMARKS["mouth"], 44, 1.7, 0.0026, 0.75, 8.0)


def _chin(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Dimpling (peau d'orange) from a fixed set of pits, and the mentolabial crease."""
    rng = np.random.default_rng(20240404)
    centres = rng.uniform((0.44, 0.34), (0.56, 0.41), size=(90, 2))
    sizes = rng.uniform(0.003, 0.006, size=90)
    pits = np.zeros_like(u)
    for (cu, cv), s in zip(centres, sizes):
        pits -= 0.45 * s * _gauss(u, v, (cu, cv), s, s)
    crease = _crease(v - 0.402 + 3.0 * (u - 0.5) ** 2, 0.004, 0.8)
    return pits + crease


def _neck(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    curve = v - 0.9 * (u - 0.5) ** 2 + 0.002 * np.sin(2.0 * np.pi * 5.0 * u)
    return _lines(curve, (0.145, 0.172, 0.2), 0.005, 0.9, u * 30, 9.0)


_LEFT_PATTERNS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "crows_feet": _crows_feet,
    "nasolabial": _nasolabial,
    "squint_inner": _squint_inner,
    "cheek_raise": _cheek_raise,
    "mouth_stretch": _mouth_stretch,
}
_PATTERNS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "forehead_raise": _forehead,
    "brow_furrow": _brow_furrow,
    "nose_wrinkle": _nose_wrinkle,
    "lip_purse": _lip_purse,
    "chin": _chin,
    "neck": _neck,
}


def _pattern(name: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    if name in _PATTERNS:
        return _PATTERNS[name](u, v)
    base, side = name[:-2], name[-1]
    return _LEFT_PATTERNS[base](u if side == "L" else 1.0 - u, v)


def wrinkle_height(name: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The crease height field (UV units) of a region at full strength, zero outside it.

    The creases are faded in by the inner part of the region's mask, so they stop a few
    texels short of where the mask reaches zero.
    """
    mask = region_mask(name, u, v)
    return _pattern(name, u, v) * smoothstep(mask, 0.25, 0.9)


_CREASE_TINT = np.array([0.75, 1.0, 1.0])  # creases darken less in red: they look warmer


def crease_albedo(height: np.ndarray, strength: float = 0.45) -> np.ndarray:
    """An sRGB multiply map (HxWx3): white where the height is >= 0, darker in the valleys.

    The darkening is linear in the crease's depth relative to its deepest texel.
    """
    depth = np.clip(-height, 0.0, None)
    deepest = depth.max()
    cavity = depth / deepest if deepest > 0 else depth
    return linear_to_srgb(1.0 - strength * cavity[..., None] * _CREASE_TINT)


# ---------------------------------------------------------------- base skin

def skin_height(size: int, seed: int = 7) -> np.ndarray:
    """Base skin relief (UV units, HxW): pores, fine criss-cross lines, subtle unevenness.

    Pores and lines are texel-scale detail, so they are drawn in texels at every size.
    """
    rng = np.random.default_rng(seed)
    texel = 1.0 / size
    pores = (rng.random((size, size)) < 0.05) * rng.uniform(0.25, 0.7, (size, size))
    relief = -ndimage.gaussian_filter(pores, 0.75, mode="wrap") * 2.0 * np.pi * 0.75 ** 2
    for angle in (35.0, -40.0, 100.0):
        seeds = (rng.random((size, size)) < 0.003) * 1.0
        kernel = _line_kernel(angle, length=9.0, width=0.6)
        relief -= 0.3 * ndimage.convolve(seeds, kernel, mode="wrap")
    for sigma, amount in ((4.0, 2.0), (24.0, 30.0)):
        noise = rng.standard_normal((size, size))
        relief += amount * ndimage.gaussian_filter(noise, sigma, mode="wrap")
    return relief * texel


def _line_kernel(angle: float, *, length: float, width: float) -> np.ndarray:
    """A normalised anti-aliased line segment (texels) for drawing fine lines by convolution."""
    half = int(np.ceil(length / 2 + 2 * width))
    y, x = np.mgrid[-half:half + 1, -half:half + 1].astype(np.float64)
    a = np.radians(angle)
    along = x * np.cos(a) + y * np.sin(a)
    across = -x * np.sin(a) + y * np.cos(a)
    ends = 1.0 - smoothstep(np.abs(along), length / 2 - 1.5, length / 2)
    kernel = np.exp(-0.5 * (across / width) ** 2) * ends
    return kernel / kernel.max()


_SKIN = srgb_to_linear([0.87, 0.67, 0.57])
_LIPS = srgb_to_linear([0.74, 0.40, 0.40])
_FLUSH = srgb_to_linear([0.85, 0.52, 0.48])
_FRECKLE = srgb_to_linear([0.62, 0.42, 0.30])
_MOLE = srgb_to_linear([0.36, 0.22, 0.16])
_HAIR = srgb_to_linear([0.22, 0.15, 0.11])
_BROW = srgb_to_linear([0.30, 0.20, 0.14])
_SCLERA = srgb_to_linear([0.88, 0.86, 0.84])
_IRIS = srgb_to_linear([0.30, 0.42, 0.50])


def _paint(image: np.ndarray, colour: np.ndarray, amount: np.ndarray) -> None:
    image += (colour - image) * np.clip(amount, 0.0, 1.0)[..., None]


def _spots(u: np.ndarray, v: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Coverage (0..1) of round soft spots; each is drawn only in its own neighbourhood."""
    size = u.shape[0]
    out = np.zeros_like(u)
    for (cu, cv), r in zip(centres, radii):
        c0, r0 = int(cu * size), int((1.0 - cv) * size)
        reach = int(np.ceil(3 * r * size)) + 1
        rows = slice(max(r0 - reach, 0), r0 + reach + 1)
        cols = slice(max(c0 - reach, 0), c0 + reach + 1)
        d = np.hypot(u[rows, cols] - cu, v[rows, cols] - cv) / r
        out[rows, cols] = np.maximum(out[rows, cols], 1.0 - smoothstep(d, 0.6, 1.3))
    return out


def skin_albedo(u: np.ndarray, v: np.ndarray, seed: int = 11) -> np.ndarray:
    """Base colour (sRGB, HxWx3): skin tone with flushed cheeks, nose and ears, lips,
    painted eyes and brows, short hair, freckles across the nose and cheeks, and moles."""
    rng = np.random.default_rng(seed)
    lm = LANDMARKS
    image = np.broadcast_to(_SKIN, u.shape + (3,)).copy()
    mottle = ndimage.gaussian_filter(rng.standard_normal(u.shape), u.shape[0] / 128, mode="wrap")
    image *= (1.0 + 0.03 * mottle / max(mottle.std(), 1e-12))[..., None]
    flush = 0.5 * _gauss(u, v, lm["nose_tip"], 0.03, 0.03) \
        + 0.3 * _gauss(u, v, lm["mouth"], 0.09, 0.05)
    for s in ("L", "R"):
        flush += 0.55 * _gauss(u, v, lm[f"cheek_{s}"], 0.06, 0.05) \
            + 0.6 * _gauss(u, v, lm[f"ear_{s}"], 0.03, 0.05)
        eye = lm[f"eye_{s}"]
        socket = _gauss(u, v, eye, 0.06, 0.04)
        image *= (1.0 - 0.12 * socket[..., None] * np.array([0.8, 1.0, 0.9]))
        opening = np.hypot((u - eye[0]) / 0.05, (v - eye[1]) / 0.02)
        _paint(image, _SCLERA, 1.0 - smoothstep(opening, 0.85, 1.05))
        iris = np.hypot(u - eye[0], (v - eye[1]) * 1.25) / 0.017
        _paint(image, _IRIS, (1.0 - smoothstep(iris, 0.85, 1.0)) * (opening < 1.0))
        _paint(image, np.zeros(3), (1.0 - smoothstep(iris, 0.3, 0.42)) * (opening < 1.0))
        brow_curve = v - (0.694 - 2.2 * (np.abs(u - 0.5) - 0.1) ** 2)
        brow = np.exp(-((brow_curve / 0.008) ** 2)) * smoothstep(np.abs(u - 0.5), 0.035, 0.055) \
            * (1.0 - smoothstep(np.abs(u - 0.5), 0.14, 0.17)) * ((u > 0.5) == (s == "L"))
        _paint(image, _BROW, 0.85 * brow)
        nostril = (0.5 + 0.6 * (lm[f"nose_wing_{s}"][0] - 0.5), lm["subnasale"][1] + 0.007)
        _paint(image, _MOLE, 0.9 * _gauss(u, v, nostril, 0.007, 0.004))
    _paint(image, _FLUSH, 0.45 * flush)
    lips = 1.0 - smoothstep(np.hypot((u - 0.5) / 0.052, (v - 0.456) / 0.021), 0.8, 1.05)
    _paint(image, _LIPS, lips)
    hairline = 0.84 - 0.32 * smoothstep(np.abs(u - 0.5), 0.24, 0.42)
    _paint(image, _HAIR, smoothstep(v, hairline, hairline + 0.02))
    count = 320
    centre = np.array([0.5, 0.57])
    freckles = centre + rng.normal(size=(count, 2)) * (0.07, 0.03)
    freckle = _spots(u, v, freckles, rng.uniform(0.0012, 0.0028, count))
    _paint(image, _FRECKLE, 0.55 * freckle)
    moles = rng.uniform((0.32, 0.12), (0.68, 0.8), size=(14, 2))
    _paint(image, _MOLE, 0.8 * _spots(u, v, moles, rng.uniform(0.0025, 0.0045, 14)))
    return linear_to_srgb(image)
