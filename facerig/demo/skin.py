"""The demo's base skin: relief (pores, fine lines) and colour (tone, flush, freckles)."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from facerig.demo.layout import LANDMARKS, gauss
from facerig.maps.colour import linear_to_srgb, srgb_to_linear
from facerig.maps.ramps import smoothstep

__all__ = ["skin_height", "skin_albedo"]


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
    flush = 0.5 * gauss(u, v, lm["nose_tip"], 0.03, 0.03) \
        + 0.3 * gauss(u, v, lm["mouth"], 0.09, 0.05)
    for s in ("L", "R"):
        flush += 0.55 * gauss(u, v, lm[f"cheek_{s}"], 0.06, 0.05) \
            + 0.6 * gauss(u, v, lm[f"ear_{s}"], 0.03, 0.05)
        eye = lm[f"eye_{s}"]
        socket = gauss(u, v, eye, 0.06, 0.04)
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
        _paint(image, _MOLE, 0.9 * gauss(u, v, nostril, 0.007, 0.004))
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
