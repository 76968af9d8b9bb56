"""The demo's wrinkle height fields (UV units), one per layer, and their multiply albedo."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from facerig.demo.layout import LANDMARKS, gauss
from facerig.demo.regions import region_mask
from facerig.maps.colour import linear_to_srgb
from facerig.maps.ramps import smoothstep

__all__ = ["wrinkle_height", "crease_albedo"]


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
        pits -= 0.45 * s * gauss(u, v, (cu, cv), s, s)
    crease = _crease(v - 0.402 + 3.0 * (u - 0.5) ** 2, 0.004, 0.8)
    return pits + crease


def _neck(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    curve = v - 0.9 * (u - 0.5) ** 2 + 0.002 * np.sin(2.0 * np.pi * 5.0 * u)
    return _lines(curve, (0.145, 0.172, 0.2), 0.005, 0.9, u * 30, 9.0)


def _eyelid(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The folds of a closed upper lid: arcs that follow the lid above the eye."""
    eye = LANDMARKS["eye_L"]
    around = np.hypot((u - eye[0]) * 0.55, v - eye[1])
    return _lines(around, (0.011, 0.016, 0.021), 0.0022, 0.6, u * 70, 10.0)


def _brow_lateral(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Short slanted lines above the outer brow as the brows pull down and in."""
    slant = u + 0.6 * (v - 0.697)
    return _lines(slant, (0.64, 0.652, 0.664), 0.0028, 0.7, v * 70, 11.0)


def _lips(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Fine vertical lines across both lips, as they purse."""
    return _fan(u, v, LANDMARKS["mouth"], 90, 3.0, 0.0018, 0.6, 12.0)


def _lips_stretch(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Long shallow lines along the lips, as a smile stretches them."""
    offset = np.abs(v - LANDMARKS["mouth"][1]) + 2.0 * (u - 0.5) ** 2
    return _lines(offset, (0.008, 0.014), 0.0022, 0.5, u * 90, 13.0)


def _jaw_open(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The folds under the chin as the jaw opens."""
    curve = v - 1.2 * (u - 0.5) ** 2
    return _lines(curve, (0.28, 0.296), 0.0045, 0.8, u * 30, 14.0)


_LEFT_PATTERNS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "crows_feet": _crows_feet,
    "nasolabial": _nasolabial,
    "squint_inner": _squint_inner,
    "cheek_raise": _cheek_raise,
    "mouth_stretch": _mouth_stretch,
    "eyelid": _eyelid,
    "brow_lateral": _brow_lateral,
}
_PATTERNS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "forehead_raise": _forehead,
    "brow_furrow": _brow_furrow,
    "nose_wrinkle": _nose_wrinkle,
    "lip_purse": _lip_purse,
    "chin": _chin,
    "neck": _neck,
    "jaw_open": _jaw_open,
    "lips": _lips,
    "lips_stretch": _lips_stretch,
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
